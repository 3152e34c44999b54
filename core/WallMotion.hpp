#pragma once
/// \file
/// \brief Prescribed and free motions of walls: trivially copyable structs with device-callable
/// pose(t) (mesh/body coordinates to world) and velocity_at(world point, t).
///
/// Conventions. A pose maps a body point b to the world point x = rotate(rotation, b) + translation.
/// A wall's mesh is given in its body frame, which is the world frame at rest: every motion's
/// pose is the identity when nothing has moved yet (zero time, zero angle). Motions are rigid, so
/// each one is summed up at time t by RigidKinematics: the pose, the angular velocity omega and
/// one reference point o (moving with the wall) with its velocity; a world point p of the wall
/// moves at v(p) = v_o + omega x (p - o). Angles in radians, angular speeds in rad/s (the case
/// parser turns "616 rpm" into rad/s), positive about the axis by the right-hand rule.
///
/// Cone crusher (MATERIALS_AND_CASES.md): the mantle mesh is built around the vertical axis +z
/// (e.g. make_frustum_mesh, outward normals) and placed in the world at rest; the pivot lies on
/// that axis 171.8 mm below the cone base. Gyration{fixed_axis +z, pivot, inclination 0.5 deg,
/// precession_speed 616 rpm = 64.51 rad/s, eccentric_offset 0} tilts the mantle's own axis 0.5 deg
/// from +z about the pivot towards the azimuth d(t) (the closed side), and d(t) turns about +z at
/// 616 rpm. The stated eccentric throw of 1.5 mm is the horizontal offset of the axis at the cone
/// base that this tilt produces (0.1718 m * tan 0.5 deg = 1.499 mm), so no extra offset is added.
/// The cone also spins freely about its own axis: GyrationWithFreeSpin with I = 1.304 kg m2,
/// world = gyration(t) o spin(psi) o mesh.

#include <stdexcept>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace oredem {

/// \brief A rigid placement: body point b -> rotate(rotation, b) + translation.
struct Pose {
  Quat rotation;
  Vec3 translation;
  /// \brief The world position of body point \p b.
  KOKKOS_INLINE_FUNCTION Vec3 apply(const Vec3& b) const { return rotate(rotation, b) + translation; }
};

/// \brief Pose and velocity field of a rigid motion at one instant.
struct RigidKinematics {
  Pose pose;
  Vec3 omega;            ///< angular velocity (world), rad/s
  Vec3 origin;           ///< a world point moving with the wall
  Vec3 origin_velocity;  ///< its velocity, m/s
  /// \brief Velocity of the wall's material at world point \p p.
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p) const { return origin_velocity + cross(omega, p - origin); }
};

/// \brief No motion.
struct FixedMotion {
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double) const { return {}; }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Translation at constant velocity: translation(t) = velocity * t.
struct ConstantVelocityTranslation {
  Vec3 velocity;
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    RigidKinematics k;
    k.pose.translation = t * velocity;
    k.origin = k.pose.translation;
    k.origin_velocity = velocity;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Translation given as a piecewise-linear table of (time, translation) knots, times
/// strictly increasing. Before the first knot the wall holds the first translation, after the
/// last one the last, at rest; in [t_k, t_k+1) it moves at the slope of that segment.
struct TabulatedTranslation {
  static constexpr int max_knots = 32;
  int num_knots = 0;
  double time[max_knots] = {};
  Vec3 translation[max_knots] = {};

  /// \brief Host: builds the table; throws std::invalid_argument when it is empty, longer than
  /// max_knots, of unequal lengths or not strictly increasing in time.
  static TabulatedTranslation from_table(const std::vector<double>& times, const std::vector<Vec3>& translations) {
    if (times.empty() || times.size() != translations.size())
      throw std::invalid_argument("TabulatedTranslation: need as many translations as times, at least one");
    if (times.size() > std::size_t(max_knots))
      throw std::invalid_argument("TabulatedTranslation: at most " + std::to_string(max_knots) + " knots, got " +
                                  std::to_string(times.size()));
    TabulatedTranslation m;
    m.num_knots = static_cast<int>(times.size());
    for (int k = 0; k < m.num_knots; ++k) {
      if (k > 0 && !(times[k] > times[k - 1]))
        throw std::invalid_argument("TabulatedTranslation: times must increase strictly (knot " + std::to_string(k) + ")");
      m.time[k] = times[k];
      m.translation[k] = translations[k];
    }
    return m;
  }

  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    RigidKinematics k;
    if (num_knots == 0) return k;
    if (!(t >= time[0])) {
      k.pose.translation = translation[0];
    } else if (!(t < time[num_knots - 1])) {
      k.pose.translation = translation[num_knots - 1];
    } else {
      int lo = 0, hi = num_knots - 1;  // time[lo] <= t < time[hi]
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (time[mid] <= t)
          lo = mid;
        else
          hi = mid;
      }
      const double dt = time[hi] - time[lo];
      k.origin_velocity = (translation[hi] - translation[lo]) / dt;
      k.pose.translation = translation[lo] + (t - time[lo]) * k.origin_velocity;
    }
    k.origin = k.pose.translation;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Rotation about the fixed line through \p point along unit \p axis, angle
/// initial_angle + angular_speed * t (a rotor: 1098 rpm = 115.0 rad/s).
struct AxisRotation {
  Vec3 point;
  Vec3 axis{0, 0, 1};  ///< unit
  double angular_speed = 0;
  double initial_angle = 0;

  /// \brief Host: normalises the axis; throws std::invalid_argument for a zero axis.
  static AxisRotation make(const Vec3& point, const Vec3& axis, double angular_speed, double initial_angle = 0) {
    if (!(norm(axis) > 0)) throw std::invalid_argument("AxisRotation: zero axis");
    return {point, normalized(axis), angular_speed, initial_angle};
  }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    RigidKinematics k;
    k.pose.rotation = Quat::from_axis_angle(axis, initial_angle + angular_speed * t);
    k.pose.translation = point - rotate(k.pose.rotation, point);
    k.omega = angular_speed * axis;
    k.origin = point;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Gyration (eccentric, precessing tilt) about a fixed axis.
///
/// Geometry: the wall's mesh has its own axis along the unit \p fixed_axis a through \p pivot P
/// at rest. At time t the tilt azimuth is d(t) = cos(phi) e1 + sin(phi) e2, phi = initial_phase
/// + precession_speed * t, with e1 = \p reference (unit, perpendicular to a) and e2 = a x e1.
/// The wall is turned by \p inclination about the line through P along a x d(t), which tilts its
/// own axis to n(t) = cos(inclination) a + sin(inclination) d(t) (so a point of the axis at height h
/// above P moves h sin(inclination) towards d: the closed side), and then shifted by
/// eccentric_offset * d(t) (an eccentric throw perpendicular to a; 0 for a pure tilt). The
/// rotation is R(t) = A(phi) R_tilt(0) A(phi)^-1, A = rotation about a: the wall wobbles without
/// turning with the eccentric, and omega = precession_speed * (a - n(t)). With inclination 0 and
/// an offset it is a circular translation (an eccentric without tilt).
struct Gyration {
  Vec3 pivot;
  Vec3 fixed_axis{0, 0, 1};  ///< a, unit
  Vec3 reference{1, 0, 0};   ///< e1, unit, perpendicular to a: the tilt azimuth at phase 0
  double inclination = 0;    ///< rad
  double precession_speed = 0;
  double initial_phase = 0;
  double eccentric_offset = 0;  ///< m

  /// \brief Host: normalises a, takes e1 from \p reference (its a-component removed) or, when it is
  /// zero, from perpendicular_frame-like rules (the world axis least aligned with a). Throws
  /// std::invalid_argument for a zero axis or a reference along it.
  static Gyration make(const Vec3& pivot, const Vec3& fixed_axis, double inclination, double precession_speed,
                       double eccentric_offset = 0, double initial_phase = 0, const Vec3& reference = Vec3{}) {
    Gyration g;
    if (!(norm(fixed_axis) > 0)) throw std::invalid_argument("Gyration: zero fixed axis");
    g.pivot = pivot;
    g.fixed_axis = normalized(fixed_axis);
    Vec3 r = reference;
    if (!(norm(r) > 0)) {
      int axis = 0;
      for (int d = 1; d < 3; ++d)
        if (math::fabs(g.fixed_axis[d]) < math::fabs(g.fixed_axis[axis])) axis = d;
      r = Vec3{};
      r[axis] = 1;
    }
    const Vec3 w = r - dot(r, g.fixed_axis) * g.fixed_axis;
    if (!(norm(w) > 1e-12 * norm(r))) throw std::invalid_argument("Gyration: reference direction along the fixed axis");
    g.reference = normalized(w);
    g.inclination = inclination;
    g.precession_speed = precession_speed;
    g.initial_phase = initial_phase;
    g.eccentric_offset = eccentric_offset;
    return g;
  }
  /// \brief The tilt azimuth d(t) (unit, perpendicular to a).
  KOKKOS_INLINE_FUNCTION Vec3 azimuth(double t) const {
    const double phi = initial_phase + precession_speed * t;
    return math::cos(phi) * reference + math::sin(phi) * cross(fixed_axis, reference);
  }
  /// \brief The wall's own axis n(t) (unit).
  KOKKOS_INLINE_FUNCTION Vec3 own_axis(double t) const {
    return math::cos(inclination) * fixed_axis + math::sin(inclination) * azimuth(t);
  }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    const Vec3 d = azimuth(t);
    RigidKinematics k;
    k.pose.rotation = Quat::from_axis_angle(cross(fixed_axis, d), inclination);
    k.origin = pivot + eccentric_offset * d;  // where the pivot is carried
    k.pose.translation = k.origin - rotate(k.pose.rotation, pivot);
    k.omega = precession_speed * (fixed_axis - rotate(k.pose.rotation, fixed_axis));
    k.origin_velocity = (eccentric_offset * precession_speed) * cross(fixed_axis, d);
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Rotation about the wall's own axis driven by the contact torque about it: state angle
/// and angular_speed, moment of inertia about the axis. The pose is the rotation by `angle` about
/// the line through \p point along unit \p axis (the state, not t, decides it).
struct FreeSpin {
  Vec3 point;
  Vec3 axis{0, 0, 1};  ///< unit
  double moment_of_inertia = 1;  ///< kg m2, about the axis
  double angle = 0;              ///< rad
  double angular_speed = 0;      ///< rad/s

  /// \brief Host: normalises the axis; throws std::invalid_argument for a zero axis or a
  /// non-positive moment of inertia.
  static FreeSpin make(const Vec3& point, const Vec3& axis, double moment_of_inertia, double angle = 0,
                       double angular_speed = 0) {
    if (!(norm(axis) > 0)) throw std::invalid_argument("FreeSpin: zero axis");
    if (!(moment_of_inertia > 0)) throw std::invalid_argument("FreeSpin: moment of inertia must be positive");
    return {point, normalized(axis), moment_of_inertia, angle, angular_speed};
  }
  /// \brief Advances the state over \p dt under \p torque about the axis (N m, right-hand rule
  /// about the current axis): speed += torque / I dt, angle += the mean of the old and new speeds
  /// * dt (exact for a constant torque: angle = 0.5 torque / I t^2 from rest).
  KOKKOS_INLINE_FUNCTION void advance(double torque, double dt) {
    const double w0 = angular_speed;
    angular_speed += torque / moment_of_inertia * dt;
    angle += 0.5 * (w0 + angular_speed) * dt;
  }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double) const {
    RigidKinematics k;
    k.pose.rotation = Quat::from_axis_angle(axis, angle);
    k.pose.translation = point - rotate(k.pose.rotation, point);
    k.omega = angular_speed * axis;
    k.origin = point;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Gyration about the pivot and free spin about the wall's own axis at the same time:
/// world = gyration(t) o spin(angle) o mesh, the spin about the body line through the pivot
/// along the fixed axis (the mantle's axis at rest). omega = precession_speed (a - n) +
/// angular_speed n; the spin's world axis is n(t) through the carried pivot.
struct GyrationWithFreeSpin {
  Gyration gyration;
  FreeSpin spin;  ///< point = gyration.pivot, axis = gyration.fixed_axis (body frame)

  /// \brief Host: the spin axis is the gyration's fixed axis through its pivot.
  static GyrationWithFreeSpin make(const Gyration& g, double moment_of_inertia, double angle = 0,
                                   double angular_speed = 0) {
    return {g, FreeSpin::make(g.pivot, g.fixed_axis, moment_of_inertia, angle, angular_speed)};
  }
  KOKKOS_INLINE_FUNCTION void advance(double torque, double dt) { spin.advance(torque, dt); }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    const RigidKinematics g = gyration.kinematics(t);
    const RigidKinematics s = spin.kinematics(t);
    RigidKinematics k;
    k.pose.rotation = g.pose.rotation * s.pose.rotation;
    k.pose.translation = g.pose.apply(s.pose.translation);
    k.origin = g.origin;  // the carried pivot, on the spin axis
    k.origin_velocity = g.origin_velocity;
    k.omega = g.omega + rotate(g.pose.rotation, s.omega);
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief When a wall takes part in contacts: on_time <= t < off_time (the hexagonal ring of
/// the bed tests is switched off 5 ms before impact; a plate removed between drops).
struct ActiveWindow {
  double on_time;
  double off_time;
  KOKKOS_INLINE_FUNCTION bool active(double t) const { return on_time <= t && t < off_time; }
};

/// \brief Which motion a WallMotion holds.
enum class MotionKind : int {
  fixed,
  constant_velocity,
  tabulated_translation,
  rotation,
  gyration,
  free_spin,
  gyration_free_spin,
  composed  ///< two prescribed motions of different kinds, one after the other (see WallMotion::compose, compose_kinematics)
};

/// \brief The motion that carries a body through \p inner first and then through \p outer: world
/// = outer(t) o inner(t) o mesh. Pose R = R_o R_i, T = R_o T_i + T_o; angular velocity
/// w_o + R_o w_i; the reference point is inner's carried by outer, o = P_o(o_i), moving at
/// v_o(o) + R_o v_i(o_i) (differentiate P_o(P_i(b)) in time).
KOKKOS_INLINE_FUNCTION RigidKinematics compose_kinematics(const RigidKinematics& inner, const RigidKinematics& outer) {
  RigidKinematics k;
  k.pose.rotation = outer.pose.rotation * inner.pose.rotation;
  k.pose.translation = outer.pose.apply(inner.pose.translation);
  k.omega = outer.omega + rotate(outer.pose.rotation, inner.omega);
  k.origin = outer.pose.apply(inner.origin);
  k.origin_velocity = outer.velocity_at(k.origin) + rotate(outer.pose.rotation, inner.origin_velocity);
  return k;
}

/// \brief Any one wall motion (a tagged record of the kinds above; trivially copyable, so it lives
/// in a device View). Prescribed motions run on the motion time tau = t - start_time; before
/// start_time the wall holds its tau = 0 pose at rest. The free-spin state is not time-driven:
/// it changes only through advance(), which is the caller's to call (typically every step,
/// before the walls are moved to the next time).
struct WallMotion {
  MotionKind kind = MotionKind::fixed;
  double start_time = 0;
  ConstantVelocityTranslation constant_velocity;
  TabulatedTranslation table;
  AxisRotation rotation;
  Gyration gyration;
  FreeSpin spin;  ///< free_spin, and the spin of gyration_free_spin
  /// composed: the kinds of the two records above that it applies, inner (to the mesh) first.
  MotionKind inner = MotionKind::fixed, outer = MotionKind::fixed;

  static WallMotion fixed() { return {}; }
  static WallMotion translation(const Vec3& velocity, double start_time = 0) {
    WallMotion m;
    m.kind = MotionKind::constant_velocity;
    m.constant_velocity.velocity = velocity;
    m.start_time = start_time;
    return m;
  }
  static WallMotion translation_table(const std::vector<double>& times, const std::vector<Vec3>& translations,
                                      double start_time = 0) {
    WallMotion m;
    m.kind = MotionKind::tabulated_translation;
    m.table = TabulatedTranslation::from_table(times, translations);
    m.start_time = start_time;
    return m;
  }
  static WallMotion axis_rotation(const AxisRotation& r, double start_time = 0) {
    WallMotion m;
    m.kind = MotionKind::rotation;
    m.rotation = r;
    m.start_time = start_time;
    return m;
  }
  static WallMotion gyrating(const Gyration& g, double start_time = 0) {
    WallMotion m;
    m.kind = MotionKind::gyration;
    m.gyration = g;
    m.start_time = start_time;
    return m;
  }
  static WallMotion free_spinning(const FreeSpin& s) {
    WallMotion m;
    m.kind = MotionKind::free_spin;
    m.spin = s;
    return m;
  }
  static WallMotion gyrating_and_spinning(const GyrationWithFreeSpin& gs, double start_time = 0) {
    WallMotion m;
    m.kind = MotionKind::gyration_free_spin;
    m.gyration = gs.gyration;
    m.spin = gs.spin;
    m.start_time = start_time;
    return m;
  }

  /// \brief Whether \p k is a prescribed motion that compose() accepts.
  static bool composable(MotionKind k) {
    return k == MotionKind::constant_velocity || k == MotionKind::tabulated_translation || k == MotionKind::rotation ||
           k == MotionKind::gyration;
  }
  /// \brief \p a, then \p b: world = b(t) o a(t) o mesh (e.g. a rotor turning about its own axis,
  /// \p a, on a frame that moves, \p b). Both must be prescribed motions (translation by velocity
  /// or table, rotation, gyration) of different kinds, started at the same time (one record of each
  /// kind is stored); the result starts at their start time. Throws std::invalid_argument
  /// otherwise. A free spin composes only with a gyration (gyrating_and_spinning).
  static WallMotion compose(const WallMotion& a, const WallMotion& b) {
    if (!composable(a.kind) || !composable(b.kind))
      throw std::invalid_argument(
          "only prescribed motions compose (translation, rotation, gyration; a free spin composes with a gyration "
          "as gyration_free_spin)");
    if (a.kind == b.kind) throw std::invalid_argument("the two composed motions must be of different kinds");
    if (a.start_time != b.start_time) throw std::invalid_argument("the two composed motions must start at the same time");
    WallMotion m = a;
    switch (b.kind) {
      case MotionKind::constant_velocity: m.constant_velocity = b.constant_velocity; break;
      case MotionKind::tabulated_translation: m.table = b.table; break;
      case MotionKind::rotation: m.rotation = b.rotation; break;
      default: m.gyration = b.gyration; break;
    }
    m.kind = MotionKind::composed;
    m.inner = a.kind;
    m.outer = b.kind;
    return m;
  }

  /// \brief True for the kinds with a free-spin state.
  KOKKOS_INLINE_FUNCTION bool has_free_spin() const {
    return kind == MotionKind::free_spin || kind == MotionKind::gyration_free_spin;
  }
  /// \brief Advances the free-spin state (no-op for the other kinds).
  KOKKOS_INLINE_FUNCTION void advance_free_spin(double torque_about_axis, double dt) {
    if (has_free_spin()) spin.advance(torque_about_axis, dt);
  }

  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    const double tau0 = t - start_time;
    const bool started = tau0 >= 0;
    const double tau = started ? tau0 : 0.0;
    RigidKinematics k;
    switch (kind) {
      case MotionKind::fixed: break;
      case MotionKind::constant_velocity:
      case MotionKind::tabulated_translation:
      case MotionKind::rotation:
      case MotionKind::gyration: k = prescribed(kind, tau); break;
      case MotionKind::composed: k = compose_kinematics(prescribed(inner, tau), prescribed(outer, tau)); break;
      case MotionKind::free_spin: return spin.kinematics(t);
      case MotionKind::gyration_free_spin: {
        if (started) return GyrationWithFreeSpin{gyration, spin}.kinematics(tau);
        // Before the start: the gyration holds its tau = 0 pose at rest, the spin is still free.
        GyrationWithFreeSpin held{gyration, spin};
        held.gyration.precession_speed = 0;
        return held.kinematics(0.0);
      }
    }
    if (!started) {
      k.omega = Vec3{};
      k.origin_velocity = Vec3{};
    }
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }

  /// \brief The kinematics of this record's prescribed motion of kind \p k at motion time \p tau.
  KOKKOS_INLINE_FUNCTION RigidKinematics prescribed(MotionKind k, double tau) const {
    switch (k) {
      case MotionKind::constant_velocity: return constant_velocity.kinematics(tau);
      case MotionKind::tabulated_translation: return table.kinematics(tau);
      case MotionKind::rotation: return rotation.kinematics(tau);
      case MotionKind::gyration: return gyration.kinematics(tau);
      default: return {};
    }
  }

  /// \brief The world line of the free-spin axis at time t (point and unit direction): torques
  /// about it drive advance_free_spin. Zero direction for kinds without free spin.
  KOKKOS_INLINE_FUNCTION void spin_axis(double t, Vec3& point, Vec3& direction) const {
    point = Vec3{};
    direction = Vec3{};
    if (kind == MotionKind::free_spin) {
      point = spin.point;
      direction = spin.axis;
    } else if (kind == MotionKind::gyration_free_spin) {
      const RigidKinematics k = kinematics(t);
      point = k.origin;
      direction = rotate(k.pose.rotation, spin.axis);
    }
  }
};

}  // namespace oredem

#pragma once
/// \file
/// \brief Gyration of a wall: the precessing tilt (and eccentric throw) of a cone crusher's mantle.
///
/// Case file: `type: gyration`, speed (precession) "616 rpm", inclination "0.5 deg", axis
/// (default +z), pivot (default origin), offset (eccentric, default 0 m), phase (default 0 deg).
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

#include "core/motions/Motion.hpp"

namespace oredem {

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
  static constexpr const char* type = "gyration";
  static constexpr bool prescribed = true;
  static constexpr bool timed = true;
  static constexpr bool free_spin = false;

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
  static std::vector<std::string> keys() { return {"speed", "inclination", "axis", "pivot", "offset", "phase"}; }
  static Gyration read(const MotionReader& in) {
    return make(in.vector_or("pivot", Quantity::length, Vec3{}), in.direction_or("axis", Vec3{0, 0, 1}),
                in.quantity("inclination", Quantity::angle), in.quantity("speed", Quantity::angular_velocity),
                in.quantity_or("offset", Quantity::length, 0.0), in.quantity_or("phase", Quantity::angle, 0.0));
  }
};

}  // namespace oredem

#pragma once
/// \file
/// \brief What every wall motion shares: a rigid pose, the kinematics of an instant, their
/// composition, and the reader a motion takes its case-file keys from.
///
/// Conventions. A pose maps a body point b to the world point x = rotate(rotation, b) + translation.
/// A wall's mesh is given in its body frame, which is the world frame at rest: every motion's
/// pose is the identity when nothing has moved yet (zero time, zero angle). Motions are rigid, so
/// each one is summed up at an instant by RigidKinematics: the pose, the angular velocity omega and
/// one reference point o (moving with the wall) with its velocity; a world point p of the wall
/// moves at v(p) = v_o + omega x (p - o). Angles in radians, angular speeds in rad/s (the case
/// parser turns "616 rpm" into rad/s), positive about the axis by the right-hand rule.
///
/// A motion is a trivially copyable struct in its own file of core/motions/, listed once in
/// WallMotionList (core/WallMotion.hpp). Its interface:
///
///     static constexpr const char* type = "rotation";  // the case file's `motion: { type: ... }`
///     static constexpr bool prescribed = true;  // a function of the motion time alone: held at
///                                               // its tau = 0 pose, at rest, before start_time,
///                                               // and composable with another prescribed motion
///     static constexpr bool timed = true;       // takes the case key start_time (prescribed
///                                               // motions do; a motion that is not prescribed
///                                               // and timed sees tau < 0 before its start)
///     static constexpr bool free_spin = false;  // carries a FreeSpin state driven by the wall's
///                                               // torque about an axis (see FreeSpin.hpp)
///     KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double tau) const;  // tau = t - start_time
///     static std::vector<std::string> keys();   // host: its case keys besides type, start_time
///     static Rotation read(const MotionReader& in);  // host: built from those keys
///
/// and, where free_spin is true:
///
///     KOKKOS_INLINE_FUNCTION FreeSpin& spin_state();  (and const)
///     KOKKOS_INLINE_FUNCTION void spin_axis(double tau, Vec3& point, Vec3& direction) const;
///
/// A new motion is that file plus its line in WallMotionList; WallMotion (the record a wall and
/// the device hold), the case file, the checkpoint and the wall store need nothing else.

#include <string>
#include <utility>
#include <vector>

#include "core/Units.hpp"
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

/// \brief One row of a table in time: a time and a vector (a translation table's knot).
struct TimedVector {
  double time;
  Vec3 value;
};

/// \brief Where a motion reads its parameters (host). The case file's reader (io/CaseFile.cpp)
/// implements it over one `motion:` map, so that every error names the file, the line and the
/// key; quantities arrive in SI units. Each getter is asked for one of the motion's keys().
class MotionReader {
 public:
  virtual ~MotionReader() = default;
  /// \brief Whether the key is given.
  virtual bool has(const std::string& key) const = 0;
  /// \brief A required quantity (fails where it is missing, of the wrong dimension or out of \p bound).
  virtual double quantity(const std::string& key, Quantity q, Bound bound = Bound::any) const = 0;
  /// \brief An optional quantity, \p fallback where it is not given.
  virtual double quantity_or(const std::string& key, Quantity q, double fallback, Bound bound = Bound::any) const = 0;
  /// \brief A required vector [x, y, z] of quantities.
  virtual Vec3 vector(const std::string& key, Quantity q) const = 0;
  /// \brief An optional vector, \p fallback where it is not given.
  virtual Vec3 vector_or(const std::string& key, Quantity q, const Vec3& fallback) const = 0;
  /// \brief An optional direction, normalised (a zero one fails), \p fallback where it is not given.
  virtual Vec3 direction_or(const std::string& key, const Vec3& fallback) const = 0;
  /// \brief A required table of rows [t, x, y, z]: a time, then a vector of quantity \p q; times
  /// non-negative and strictly increasing, between \p min_rows and \p max_rows rows.
  virtual std::vector<TimedVector> time_table(const std::string& key, Quantity q, int min_rows, int max_rows) const = 0;
  /// \brief Fails at \p key (at the motion itself where the key is not given), with \p message.
  [[noreturn]] virtual void fail(const std::string& key, const std::string& message) const = 0;
};

}  // namespace oredem

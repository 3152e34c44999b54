#pragma once
/// \file
/// \brief Free rotation of a wall about its own axis, driven by the contact torque about it.
///
/// Case file: `type: free_spin`, moment_of_inertia "1.304 kg m2", axis (default +z), point
/// (default origin), speed (initial, default 0 rpm). Its state (angle, speed) is the one part of a
/// wall's motion a checkpoint keeps.

#include <stdexcept>

#include "core/motions/Motion.hpp"

namespace oredem {

/// \brief Rotation about the wall's own axis driven by the contact torque about it: state angle
/// and angular_speed, moment of inertia about the axis. The pose is the rotation by `angle` about
/// the line through \p point along unit \p axis (the state, not t, decides it).
struct FreeSpin {
  static constexpr const char* type = "free_spin";
  static constexpr bool prescribed = false;
  static constexpr bool timed = false;
  static constexpr bool free_spin = true;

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
  KOKKOS_INLINE_FUNCTION FreeSpin& spin_state() { return *this; }
  KOKKOS_INLINE_FUNCTION const FreeSpin& spin_state() const { return *this; }
  /// \brief The world line of the spin axis (torques about it drive advance).
  KOKKOS_INLINE_FUNCTION void spin_axis(double, Vec3& p, Vec3& direction) const {
    p = point;
    direction = axis;
  }

  static std::vector<std::string> keys() { return {"moment_of_inertia", "axis", "point", "speed"}; }
  static FreeSpin read(const MotionReader& in) {
    return make(in.vector_or("point", Quantity::length, Vec3{}), in.direction_or("axis", Vec3{0, 0, 1}),
                in.quantity("moment_of_inertia", Quantity::moment_of_inertia, Bound::positive), 0.0,
                in.quantity_or("speed", Quantity::angular_velocity, 0.0));
  }
};

}  // namespace oredem

#pragma once
/// \file
/// \brief Rotation of a wall about a fixed line (a rotor).
///
/// Case file: `type: rotation`, speed "60 rpm", axis (default +z), point (default origin),
/// angle (initial, default 0 deg).

#include <stdexcept>

#include "core/motions/Motion.hpp"

namespace oredem {

/// \brief Rotation about the fixed line through \p point along unit \p axis, angle
/// initial_angle + angular_speed * t (a rotor: 1098 rpm = 115.0 rad/s).
struct AxisRotation {
  static constexpr const char* type = "rotation";
  static constexpr bool prescribed = true;
  static constexpr bool timed = true;
  static constexpr bool free_spin = false;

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

  static std::vector<std::string> keys() { return {"speed", "axis", "point", "angle"}; }
  static AxisRotation read(const MotionReader& in) {
    return make(in.vector_or("point", Quantity::length, Vec3{}), in.direction_or("axis", Vec3{0, 0, 1}),
                in.quantity("speed", Quantity::angular_velocity), in.quantity_or("angle", Quantity::angle, 0.0));
  }
};

}  // namespace oredem

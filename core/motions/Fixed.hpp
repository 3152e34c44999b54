#pragma once
/// \file
/// \brief The wall that does not move (the default motion).

#include "core/motions/Motion.hpp"

namespace oredem {

/// \brief No motion: the mesh stays where it is written.
struct FixedMotion {
  static constexpr const char* type = "fixed";
  static constexpr bool prescribed = true;
  static constexpr bool timed = false;
  static constexpr bool free_spin = false;

  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double) const { return {}; }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }

  static std::vector<std::string> keys() { return {}; }
  static FixedMotion read(const MotionReader&) { return {}; }
};

}  // namespace oredem

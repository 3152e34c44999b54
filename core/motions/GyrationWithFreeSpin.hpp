#pragma once
/// \file
/// \brief A cone crusher's mantle: gyration about the pivot with free spin about its own axis.
///
/// Case file: `type: gyration_free_spin`, the gyration's keys (Gyration.hpp) plus
/// moment_of_inertia "1.304 kg m2" and spin_speed (initial, default 0 rpm), and start_time.

#include "core/motions/FreeSpin.hpp"
#include "core/motions/Gyration.hpp"

namespace oredem {

/// \brief Gyration about the pivot and free spin about the wall's own axis at the same time:
/// world = gyration(t) o spin(angle) o mesh, the spin about the body line through the pivot
/// along the fixed axis (the mantle's axis at rest). omega = precession_speed (a - n) +
/// angular_speed n; the spin's world axis is n(t) through the carried pivot. Before its start
/// (tau < 0) the gyration holds its tau = 0 pose at rest while the spin stays free.
struct GyrationWithFreeSpin {
  static constexpr const char* type = "gyration_free_spin";
  static constexpr bool prescribed = false;
  static constexpr bool timed = true;
  static constexpr bool free_spin = true;

  Gyration gyration;
  FreeSpin spin;  ///< point = gyration.pivot, axis = gyration.fixed_axis (body frame)

  /// \brief Host: the spin axis is the gyration's fixed axis through its pivot.
  static GyrationWithFreeSpin make(const Gyration& g, double moment_of_inertia, double angle = 0,
                                   double angular_speed = 0) {
    return {g, FreeSpin::make(g.pivot, g.fixed_axis, moment_of_inertia, angle, angular_speed)};
  }
  KOKKOS_INLINE_FUNCTION void advance(double torque, double dt) { spin.advance(torque, dt); }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double tau) const {
    if (!(tau >= 0)) {
      GyrationWithFreeSpin held{gyration, spin};
      held.gyration.precession_speed = 0;
      return held.kinematics(0.0);
    }
    const RigidKinematics g = gyration.kinematics(tau);
    const RigidKinematics s = spin.kinematics(tau);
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

  KOKKOS_INLINE_FUNCTION FreeSpin& spin_state() { return spin; }
  KOKKOS_INLINE_FUNCTION const FreeSpin& spin_state() const { return spin; }
  /// \brief The spin axis in the world: n(tau) through the carried pivot.
  KOKKOS_INLINE_FUNCTION void spin_axis(double tau, Vec3& point, Vec3& direction) const {
    const RigidKinematics k = kinematics(tau);
    point = k.origin;
    direction = rotate(k.pose.rotation, spin.axis);
  }

  static std::vector<std::string> keys() {
    std::vector<std::string> k = Gyration::keys();
    k.insert(k.end(), {"moment_of_inertia", "spin_speed"});
    return k;
  }
  static GyrationWithFreeSpin read(const MotionReader& in) {
    return make(Gyration::read(in), in.quantity("moment_of_inertia", Quantity::moment_of_inertia, Bound::positive), 0.0,
                in.quantity_or("spin_speed", Quantity::angular_velocity, 0.0));
  }
};

}  // namespace oredem

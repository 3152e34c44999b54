#pragma once
/// \file
/// \brief Time integration of one rigid body: translation by symplectic (semi-implicit) Euler,
/// rotation with the full body-frame inertia. Angular momentum L is advanced by the torque, then
/// the orientation by an implicit-midpoint rotation q' = exp(dt w_mid / 2) q, with
/// w = R I^-1 R^T L evaluated at the midpoint orientation (fixed-point iterated to 1e-15, at most 4 passes). Torque-free
/// bodies keep L exactly and their energy to second order, and precess correctly
/// (the intermediate-axis flip).

#include "core/Math.hpp"
#include "core/Vec3.hpp"

namespace oredem {

/// \brief Unit quaternion of the rotation vector \p theta (axis theta/|theta|, angle |theta|).
KOKKOS_INLINE_FUNCTION Quat quat_from_rotation_vector(const Vec3& theta) {
  const double a2 = norm2(theta);
  if (a2 < 1e-4) {
    // |theta| < 1e-2 (a DEM step turns a body by far less): the Taylor series of cos(a/2) and
    // sin(a/2)/a to a^4, whose first omitted terms are below a^6/46080 < 2.2e-17, i.e. exact to
    // round-off, with no sqrt, sin or cos (they were a sixth of a sphere bed's step).
    const double c = 1.0 - a2 / 8.0 + a2 * a2 / 384.0;
    const double s = 0.5 - a2 / 48.0 + a2 * a2 / 3840.0;
    return {c, s * theta.x, s * theta.y, s * theta.z};
  }
  const double angle = math::sqrt(a2);
  const double s = math::sin(0.5 * angle) / angle;
  return {math::cos(0.5 * angle), s * theta.x, s * theta.y, s * theta.z};
}

/// \brief World-frame angular velocity of a body with principal inertia \p inertia (body frame),
/// orientation \p q and world-frame angular momentum \p L.
KOKKOS_INLINE_FUNCTION Vec3 angular_velocity_from_momentum(const Quat& q, const Vec3& inertia, const Vec3& L) {
  const Vec3 lb = rotate_inverse(q, L);
  return rotate(q, Vec3{lb.x / inertia.x, lb.y / inertia.y, lb.z / inertia.z});
}

/// \brief World-frame angular momentum R I R^T w.
KOKKOS_INLINE_FUNCTION Vec3 angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& w) {
  const Vec3 wb = rotate_inverse(q, w);
  return rotate(q, Vec3{wb.x * inertia.x, wb.y * inertia.y, wb.z * inertia.z});
}

/// \brief Rotational kinetic energy 1/2 w . (R I R^T w).
KOKKOS_INLINE_FUNCTION double rotational_energy(const Quat& q, const Vec3& inertia, const Vec3& w) {
  return 0.5 * dot(w, angular_momentum(q, inertia, w));
}

/// \brief Advances a body's translation: v += (F/m + g) dt, x += v dt.
KOKKOS_INLINE_FUNCTION void advance_translation(Vec3& x, Vec3& v, const Vec3& force, double mass, const Vec3& gravity,
                                                double dt) {
  v += dt * (force / mass + gravity);
  x += dt * v;
}

/// \brief Advances a body's rotation under torque \p torque (world frame) over \p dt.
/// \p w is the world-frame angular velocity (in and out), \p q the orientation (in and out).
KOKKOS_INLINE_FUNCTION void advance_rotation(Quat& q, Vec3& w, const Vec3& torque, const Vec3& inertia, double dt) {
  if (inertia.x == inertia.y && inertia.y == inertia.z) {
    // Isotropic body (sphere, cube, regular polyhedra): w = L / I whatever the orientation, so
    // the rotation over the step is exactly exp(dt w).
    w += (dt / inertia.x) * torque;
    q = normalized(quat_from_rotation_vector(dt * w) * q);
    return;
  }
  const Vec3 L = angular_momentum(q, inertia, w) + dt * torque;
  const Quat q0 = q;
  Quat q1 = quat_from_rotation_vector(dt * angular_velocity_from_momentum(q0, inertia, L)) * q0;
  // Fixed point: each pass shrinks the error by about |w| dt, so slow bodies (a settled bed:
  // |w| dt ~ 1e-6) converge in one or two passes; stop when a pass changes q by under 1e-15,
  // after at most 4 passes.
  for (int it = 0; it < 4; ++it) {
    const Quat qm = normalized(Quat{q0.w + q1.w, q0.x + q1.x, q0.y + q1.y, q0.z + q1.z});
    const Quat next = quat_from_rotation_vector(dt * angular_velocity_from_momentum(qm, inertia, L)) * q0;
    const double change = math::fabs(next.w - q1.w) + math::fabs(next.x - q1.x) + math::fabs(next.y - q1.y) +
                          math::fabs(next.z - q1.z);
    q1 = next;
    if (change < 1e-15) break;
  }
  q = normalized(q1);
  w = angular_velocity_from_momentum(q, inertia, L);
}

}  // namespace oredem

#pragma once
/// \file
/// \brief Time integration of one rigid body: translation by symplectic (semi-implicit) Euler,
/// rotation with the full body-frame inertia. Angular momentum L is advanced by the torque, then
/// the orientation by an implicit-midpoint rotation q' = exp(dt w_mid / 2) q, with
/// w = R I^-1 R^T L evaluated at the midpoint orientation (fixed-point iterated until a pass
/// changes q by under 1e-15 or the next one provably by under 1e-16, at most 4 passes).
/// Torque-free bodies keep L exactly and their energy to second order, and precess correctly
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
    // round-off, with no sqrt, sin or cos (which cost a sixth of a sphere bed's step: bench/RESULTS.md).
    // (Multiplications by the reciprocals: divisions by 48, 384, 3840 were on the integrator's
    // dependency chain.)
    constexpr double r8 = 1.0 / 8, r384 = 1.0 / 384, r48 = 1.0 / 48, r3840 = 1.0 / 3840;
    const double c = 1.0 - a2 * r8 + (a2 * a2) * r384;
    const double s = 0.5 - a2 * r48 + (a2 * a2) * r3840;
    return {c, s * theta.x, s * theta.y, s * theta.z};
  }
  const double angle = math::sqrt(a2);
  const double s = math::sin(0.5 * angle) / angle;
  return {math::cos(0.5 * angle), s * theta.x, s * theta.y, s * theta.z};
}

/// \brief p v p* for a quaternion p of any norm: |p|^2 times the rotation of v by p / |p|.
KOKKOS_INLINE_FUNCTION constexpr Vec3 rotate_scaled(const Quat& p, const Vec3& v) {
  const Vec3 u = p.vec();
  return (p.w * p.w - dot(u, u)) * v + (2.0 * dot(u, v)) * u + (2.0 * p.w) * cross(u, v);
}

/// \brief World-frame angular momentum R I R^T w.
KOKKOS_INLINE_FUNCTION Vec3 angular_momentum(const Quat& q, const Vec3& inertia, const Vec3& w) {
  const Vec3 wb = rotate_inverse(q, w);
  return rotate(q, Vec3{wb.x * inertia.x, wb.y * inertia.y, wb.z * inertia.z});
}

/// \brief World-frame angular velocity R I^-1 R^T L of a body with orientation \p q, world-frame
/// angular momentum \p L and the reciprocals \p inverse_inertia of its principal moments (body
/// frame): the map of angular_momentum with I^-1 for I.
KOKKOS_INLINE_FUNCTION Vec3 angular_velocity_from_momentum(const Quat& q, const Vec3& inverse_inertia, const Vec3& L) {
  return angular_momentum(q, inverse_inertia, L);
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

/// \brief |a - b| summed over the four components: how much a pass of advance_rotation's fixed
/// point changed the orientation.
KOKKOS_INLINE_FUNCTION double quat_change(const Quat& a, const Quat& b) {
  return math::fabs(a.w - b.w) + math::fabs(a.x - b.x) + math::fabs(a.y - b.y) + math::fabs(a.z - b.z);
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
  const Vec3 inv_inertia{1.0 / inertia.x, 1.0 / inertia.y, 1.0 / inertia.z};
  const Quat q0 = q;
  Quat q1 = quat_from_rotation_vector(dt * angular_velocity_from_momentum(q0, inv_inertia, L)) * q0;
  // A bound of the pass's contraction: turning the orientation by d changes w by at most
  // 2 |d| |L| / I_min, and the midpoint turns by half of q1's change, so the next pass changes q
  // by at most dt |L| / I_min times this pass's change. Once that is below round-off (1e-16),
  // another pass would not change q: most bodies of a bed stop after the first pass.
  const double contraction = dt * norm(L) * math::max(inv_inertia.x, math::max(inv_inertia.y, inv_inertia.z));
  // Fixed point: each pass shrinks the error by about |w| dt, so slow bodies (a settled bed:
  // |w| dt ~ 1e-6) converge in one or two passes; stop when a pass changes q by under 1e-15,
  // or when the next one provably would not change it (`contraction`), after at most 4 passes.
  // The midpoint orientation q0 + q1 is not normalised: its rotation is applied as
  // p v p* / |p|^2 (rotate_scaled), the scale taken out at the end, so that the square root and
  // divisions of a normalisation are off the pass's dependency chain (the pass is latency-bound:
  // it is a good part of a box bed's step: bench/RESULTS.md).
  // q1 is the first pass from q0 itself (the midpoint of q0 and q0 is q0), so the bound holds for
  // it too: when the next pass provably changes q1 by under 1e-16, no pass is needed.
  for (int it = quat_change(q1, q0) * contraction < 1e-16 ? 4 : 0; it < 4; ++it) {
    const Quat qm{q0.w + q1.w, q0.x + q1.x, q0.y + q1.y, q0.z + q1.z};
    const double m2 = qm.w * qm.w + qm.x * qm.x + qm.y * qm.y + qm.z * qm.z;
    const double unscale = 1.0 / (m2 * m2);
    const Vec3 lb = rotate_scaled(conj(qm), L);
    const Vec3 wm = unscale * rotate_scaled(qm, Vec3{lb.x * inv_inertia.x, lb.y * inv_inertia.y, lb.z * inv_inertia.z});
    const Quat next = quat_from_rotation_vector(dt * wm) * q0;
    const double change = quat_change(next, q1);
    q1 = next;
    if (change < 1e-15 || change * contraction < 1e-16) break;
  }
  q = normalized(q1);
  w = angular_velocity_from_momentum(q, inv_inertia, L);
}

}  // namespace oredem

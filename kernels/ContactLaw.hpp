#pragma once
/// \file
/// \brief The contact law of spec section 7: hysteretic linear spring normal force (Walton &
/// Braun, eqs. 3.29-3.33) and a linear spring tangential force with a Coulomb limit (3.34-3.36).
/// Pure device functions on one contact's history; the loop that applies them lives elsewhere.

#include "core/Material.hpp"
#include "core/Math.hpp"
#include "core/Vec3.hpp"
#include "kernels/ConvexContact.hpp"
#include "kernels/SimplexCache.hpp"

namespace oredem {

/// \brief What a contact carries from one step to the next (keyed by the pair's identity).
struct ContactHistory {
  double normal_force = 0;  ///< F_n of the previous step, N (>= 0)
  double overlap = 0;       ///< s_n of the previous step, m
  Vec3 tangential_force;    ///< F_t of the previous step (world frame), N
  Vec3 normal;              ///< contact normal of the previous step (warm start of the narrow phase)
  int sliding = 0;          ///< 1 if the contact slid on the previous step
  SimplexCache simplex;     ///< polyhedron pair: a tetrahedron of A - B around the origin (the next warm start)
};

/// \brief Whether \p h is the history of a pair without contact on its last step (as
/// ParticlePairForces::no_contact writes it, or zero): no force, overlap or slip to carry.
KOKKOS_INLINE_FUNCTION bool history_apart(const ContactHistory& h) {
  return h.overlap == 0 && h.normal_force == 0 && h.sliding == 0 && h.tangential_force.x == 0 &&
         h.tangential_force.y == 0 && h.tangential_force.z == 0;
}

/// \brief Stiffnesses of one contact: K_c from the two sides in series, and K_d = K_c / eps^2.
struct ContactStiffness {
  double k_i = 0;  ///< K_c,i = Y_i d_i of side i, N/m
  double k_j = 0;  ///< K_c,j of side j (a wall uses Y_wall d_i), N/m
  double kc = 0;   ///< loading stiffness, eq. (3.31)
  double kd = 0;   ///< unloading stiffness, eq. (3.32)
};

/// \brief K_c = K_i K_j / (K_i + K_j) and K_d = K_c / eps^2 (eqs. 3.31-3.33).
KOKKOS_INLINE_FUNCTION ContactStiffness contact_stiffness(double young_i, double size_i, double young_j, double size_j,
                                                          double restitution) {
  ContactStiffness k;
  k.k_i = young_i * size_i;
  k.k_j = young_j * size_j;
  k.kc = k.k_i * k.k_j / (k.k_i + k.k_j);
  k.kd = k.kc / (restitution * restitution);
  return k;
}

/// \brief The hysteretic linear spring normal force (Walton & Braun), eqs. (3.29)-(3.30).
struct HystereticLinearSpring {
  /// \brief Normal force at overlap \p s given the previous step's overlap and force.
  ///
  /// Loading (ds >= 0): F = min(K_c s, F_prev + K_d ds). Unloading (ds < 0):
  /// F = max(F_prev + K_d ds, 0.001 K_c s). Never negative; zero when s <= 0.
  KOKKOS_INLINE_FUNCTION static double normal_force(double s, double s_prev, double f_prev, double kc, double kd) {
    if (s <= 0) return 0.0;
    const double ds = s - s_prev;
    double f;
    if (ds >= 0)
      f = math::min(kc * s, f_prev + kd * ds);
    else
      f = math::max(f_prev + kd * ds, 0.001 * kc * s);
    return math::max(f, 0.0);
  }
};

/// \brief Linear tangential spring with a Coulomb limit, eqs. (3.34)-(3.36).
struct CoulombTangentialSpring {
  /// \brief Tangential force from the previous one (already rotated into the current tangent
  /// plane), the tangential displacement increment \p dst (relative displacement of the
  /// surfaces of j with respect to i along the tangent plane, this step), stiffness K_t and the
  /// Coulomb bound. \p sliding is set when the bound is active. The static coefficient applies
  /// while sticking, the dynamic one while sliding (the state of the previous step decides).
  KOKKOS_INLINE_FUNCTION static Vec3 force(const Vec3& ft_prev, const Vec3& dst, double kt, double fn, double mu_static,
                                           double mu_dynamic, int was_sliding, int& sliding) {
    const Vec3 trial = ft_prev - kt * dst;
    const double mag = norm(trial);
    const double mu = was_sliding ? mu_dynamic : mu_static;
    const double bound = mu * fn;
    if (mag <= bound || mag == 0.0) {
      // Sticking; a contact that was sliding and whose trial force falls under the dynamic
      // bound sticks again.
      sliding = 0;
      return trial;
    }
    sliding = 1;
    // Sliding: limited by the dynamic coefficient.
    const double limit = mu_dynamic * fn;
    return (limit / mag) * trial;
  }
};

/// \brief The part of \p v in the plane perpendicular to the unit normal \p n.
KOKKOS_INLINE_FUNCTION Vec3 tangential_part(const Vec3& v, const Vec3& n) { return v - dot(v, n) * n; }

/// \brief Rotates the previous tangential force into the current tangent plane, keeping its
/// magnitude (the contact frame turns with the pair).
KOKKOS_INLINE_FUNCTION Vec3 rotate_tangential_force(const Vec3& ft_prev, const Vec3& n) {
  const double mag = norm(ft_prev);
  if (mag == 0.0) return Vec3{};
  const Vec3 t = tangential_part(ft_prev, n);
  const double tm = norm(t);
  return tm > 0 ? (mag / tm) * t : Vec3{};
}

/// \brief Elastic energy stored in side i's own spring of a contact carrying normal force fn:
/// F_n^2 / (2 K_c,i) (spec section 3: springs in series split the energy by stiffness).
KOKKOS_INLINE_FUNCTION double spring_energy(double fn, double k_side) { return fn * fn / (2.0 * k_side); }

/// \brief What every law does after its normal force \p fn: the tangential force (the previous
/// one turned into the current tangent plane, less \p kt times the step's tangential displacement
/// dt v_rel,t, within Coulomb's limit at \p fn), then the history for the next step, which keeps
/// \p fn_state as the normal force (the law's own normal state: the hysteretic spring's F_n,
/// Hertz's elastic part). Returns the force on side j, fn n + F_t.
KOKKOS_INLINE_FUNCTION Vec3 tangential_force_and_history(const ContactGeometry& g, const Vec3& v_rel, double dt,
                                                         double kt, double fn, double fn_state,
                                                         const MaterialPairProperties& props, ContactHistory& h) {
  const Vec3 n = g.normal;
  const Vec3 dst = dt * tangential_part(v_rel, n);
  int sliding = 0;
  const Vec3 ft = CoulombTangentialSpring::force(rotate_tangential_force(h.tangential_force, n), dst, kt, fn,
                                                 props.static_friction, props.dynamic_friction, h.sliding, sliding);
  h.normal_force = fn_state;
  h.overlap = g.spring_overlap();
  h.tangential_force = ft;
  h.normal = n;
  h.sliding = sliding;
  h.simplex = g.simplex;
  return fn * n + ft;
}

}  // namespace oredem

#pragma once
/// \file
/// \brief Damage from a stressing event that does not break the particle, eqs. (3.19)-(3.20) of
/// shared/spec/BREAKAGE_MODEL.md (Tavares & King 2002), callable on host and device.
///
/// (3.20) is implicit in D*: with r = Ek/E and g = gamma,
///     f(D) = D - H(D),   H(D) = [2g / (2g + 5 - 5D) * r]^(2g/5).
/// For 0 < r < 1, f(0) < 0 and f(1) = 1 - r^(2g/5) > 0, and the root in [0, 1) is unique. H is
/// increasing, so H(0) <= D*: the solver starts there and runs a Newton iteration kept inside a
/// bracket [lo, hi] that every evaluation shrinks by the sign of f; a step that would leave the
/// bracket (or stalls) is replaced by bisection. For r >= 1 there is no root: the event breaks
/// the particle.

#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief The outcome of solving (3.20).
struct DamageResult {
  double damage = 0;       ///< D* in [0, 1); 1 when the event breaks the particle
  bool converged = false;  ///< true when D* was found to the tolerance (false when \p breaks)
  bool breaks = false;     ///< Ek >= E: the event reached the fracture energy, (3.20) has no root
  int iterations = 0;      ///< function evaluations used
};

/// \brief Maximum iterations of the damage solver (a guard: the solver needs about 5-10, up to
/// ~60 when it falls back on bisection all the way).
inline constexpr int kDamageMaxIterations = 200;

/// \brief Relative tolerance on D* of the damage solver.
inline constexpr double kDamageTolerance = 1e-15;

/// \brief The right-hand side of (3.20), H(D) = [2g/(2g+5-5D) r]^(2g/5), r = Ek/E.
KOKKOS_INLINE_FUNCTION double damage_rhs(double d_star, double energy_ratio, double gamma) {
  return math::pow(2.0 * gamma / (2.0 * gamma + 5.0 - 5.0 * d_star) * energy_ratio, 0.4 * gamma);
}

/// \brief Solves (3.20) for D* given r = Ek/E (peak specific strain energy of the event over the
/// particle's current fracture energy) and the damage constant gamma. r <= 0 gives D* = 0; r >= 1
/// (or NaN) returns breaks = true, damage = 1, converged = false.
KOKKOS_INLINE_FUNCTION DamageResult solve_damage(double energy_ratio, double gamma) {
  DamageResult res;
  if (!(energy_ratio < 1.0)) {
    res.damage = 1.0;
    res.breaks = true;
    return res;
  }
  if (!(energy_ratio > 0.0)) {
    res.converged = true;
    return res;
  }
  const double ex = 0.4 * gamma;  // 2 gamma / 5
  double lo = 0.0, hi = 1.0;
  double d = damage_rhs(0.0, energy_ratio, gamma);  // H(0) <= D*
  for (int it = 1; it <= kDamageMaxIterations; ++it) {
    res.iterations = it;
    const double den = 2.0 * gamma + 5.0 - 5.0 * d;
    const double h = math::pow(2.0 * gamma / den * energy_ratio, ex);
    const double f = d - h;
    if (f == 0.0) {
      res.damage = d;
      res.converged = true;
      return res;
    }
    if (f < 0.0)
      lo = d;
    else
      hi = d;
    const double fp = 1.0 - 2.0 * gamma * h / den;  // f'(D)
    double next = (fp > 0.0) ? d - f / fp : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = next - d;
    d = next;
    if (math::fabs(step) <= kDamageTolerance * d || hi - lo <= kDamageTolerance * lo) {
      res.damage = d;
      res.converged = true;
      return res;
    }
  }
  res.damage = d;
  return res;
}

/// \brief E_n = E_{n-1} (1 - D*), eq. (3.19): the fracture energy after a non-breaking event.
KOKKOS_INLINE_FUNCTION double damaged_fracture_energy(double fracture_energy, double damage) {
  return fracture_energy * (1.0 - damage);
}

/// \brief The fracture energy (J/kg) after an event of peak specific energy \p ek (J/kg) on a
/// particle of fracture energy \p fracture_energy, (3.19)-(3.20). Returns 0 when the event breaks it
/// (ek >= E): callers decide breakage before damage.
KOKKOS_INLINE_FUNCTION double fracture_energy_after_event(double fracture_energy, double ek, double gamma) {
  const DamageResult r = solve_damage(ek / fracture_energy, gamma);
  return r.breaks ? 0.0 : damaged_fracture_energy(fracture_energy, r.damage);
}

}  // namespace oredem::breakage

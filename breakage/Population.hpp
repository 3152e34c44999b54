#pragma once
/// \file
/// \brief Population results of the analytical model (spec section 5) used to verify the
/// simulation: same-size particles hit once at Ek, and hit n times at the same Ek.
///
/// Repeated impacts, Tavares, computed exactly: a particle of initial fracture energy E0 survives
/// the first impact iff E0 > Ecrit_1 = Ek; after it its fracture energy is g(E0) = E0 (1 -
/// D*(Ek/E0)), an increasing map of (Ek, inf) onto (0, inf) (g -> 0 as E0 -> Ek, g ~ E0 for large
/// E0). So it survives n impacts iff E0 > Ecrit_n, where g(Ecrit_n) = Ecrit_{n-1}, and the
/// cumulative fraction broken after n impacts is P0(Ecrit_n). Ecrit_n is found by bisection in
/// ln E0. Ab-t10 is deterministic in E_cum = n max(0, Ek - E_min): P(E_cum) of (3.39).

#include "breakage/AbT10.hpp"
#include "breakage/Damage.hpp"
#include "breakage/FractureEnergy.hpp"
#include "breakage/Progeny.hpp"
#include "breakage/TavaresModel.hpp"
#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief Fraction of particles of size d (m) broken by one impact at Ek (J/kg): P0(Ek), eq. (3.7).
KOKKOS_INLINE_FUNCTION double single_impact_fraction_broken(const TavaresParameters& p, double d, double ek) {
  return fracture_energy_cdf(p, ek, d);
}

/// \brief t-values (percent) of the particles broken by one impact at Ek: returns t10 of (3.23)
/// with (3.25) and writes t_n, n = tn_ratio(k), of (3.26) into \p tn[kNumTn].
KOKKOS_INLINE_FUNCTION double single_impact_t_values(const TavaresParameters& p, double d, double ek,
                                                     double* tn) {
  const double t10 = ufrj_t10(p, ek, d);
  for (int k = 0; k < kNumTn; ++k) tn[k] = tn_from_t10(p, k, t10);
  return t10;
}

/// \brief g(E0) = E0 (1 - D*(Ek/E0)): the fracture energy after one non-breaking impact at Ek
/// of a particle of fracture energy E0 > Ek (0 for E0 <= Ek).
KOKKOS_INLINE_FUNCTION double once_damaged_fracture_energy(double e0, double ek, double gamma) {
  return e0 > ek ? fracture_energy_after_event(e0, ek, gamma) : 0.0;
}

/// \brief The initial fracture energy E0 > Ek with g(E0) = \p target (J/kg), by bisection in
/// ln E0 to a relative 1e-15; \p ok is false when no bracket was found or the root is off.
KOKKOS_INLINE_FUNCTION double critical_fracture_energy(double ek, double gamma, double target, bool& ok) {
  ok = false;
  if (!(target > 0.0) || !(ek > 0.0)) return ek;
  double lo = math::log(ek);
  double hi = math::log(ek + 2.0 * target);
  int grow = 0;
  while (once_damaged_fracture_energy(math::exp(hi), ek, gamma) <= target) {
    hi += 1.0;
    if (++grow > 200) return ek;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-15 * math::fabs(hi) + 1e-300; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (once_damaged_fracture_energy(math::exp(mid), ek, gamma) < target)
      lo = mid;
    else
      hi = mid;
  }
  const double e0 = math::exp(0.5 * (lo + hi));
  ok = math::fabs(once_damaged_fracture_energy(e0, ek, gamma) - target) <= 1e-9 * target;
  return e0;
}

/// \brief Cumulative fraction broken after 1..n impacts at Ek (J/kg) of particles of size d (m),
/// Tavares, exact (file comment): writes P0(Ecrit_i) into \p cumulative_broken[i-1] and, when
/// \p critical_energy is not null, Ecrit_i into it. Returns false when a root was not found.
KOKKOS_INLINE_FUNCTION bool repeated_impact_broken(const TavaresModel& model, double d, double ek, int n,
                                                   double* cumulative_broken, double* critical_energy = nullptr) {
  bool all_ok = true;
  double ecrit = ek;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      bool ok = false;
      ecrit = critical_fracture_energy(ek, model.params.gamma, ecrit, ok);
      all_ok = all_ok && ok;
    }
    cumulative_broken[i] = fracture_energy_cdf(model.params, ecrit, d);
    if (critical_energy) critical_energy[i] = ecrit;
  }
  return all_ok;
}

/// \brief Cumulative fraction broken after 1..n impacts of particles of size d (m) whose impact
/// energies vary from impact to impact, \p ek[0..n-1] (J/kg), Tavares, exact: a particle of initial
/// fracture energy E0 survives impact k iff its fracture energy then, F_{k-1}(E0) (F_0 = E0,
/// F_j = g_j(F_{j-1}) with g_j the damage of impact j), exceeds ek[k-1]. Each F_j increases with E0,
/// so that holds iff E0 > h_k, the E0 with F_{k-1}(E0) = ek[k-1], found back from ek[k-1] through
/// g_{k-1}^-1, ..., g_1^-1 (critical_fracture_energy). It survives impacts 1..k iff E0 > c_k =
/// max(h_1..h_k): writes P0(c_k) into \p cumulative_broken[k-1]. With equal energies this is
/// repeated_impact_broken (h_k increases, c_k = h_k = Ecrit_k). Returns false when a root was not
/// found. O(n^2) bisections.
KOKKOS_INLINE_FUNCTION bool varying_impacts_broken(const TavaresModel& model, double d, const double* ek, int n,
                                                   double* cumulative_broken) {
  bool all_ok = true;
  double c = 0.0;
  for (int k = 0; k < n; ++k) {
    double h = ek[k];
    for (int j = k - 1; j >= 0; --j) {
      bool ok = false;
      h = critical_fracture_energy(ek[j], model.params.gamma, h, ok);
      all_ok = all_ok && ok;
    }
    c = math::max(c, h);
    cumulative_broken[k] = fracture_energy_cdf(model.params, c, d);
  }
  return all_ok;
}

/// \brief Cumulative fraction broken after 1..n impacts at Ek of particles of size d, Ab-t10:
/// P(i max(0, Ek - E_min)) into \p cumulative_broken[i-1], and E_cum into \p cumulative_energy.
KOKKOS_INLINE_FUNCTION bool repeated_impact_broken(const AbT10Model& model, double d, double ek, int n,
                                                   double* cumulative_broken, double* cumulative_energy = nullptr) {
  double e_cum = 0.0;
  for (int i = 0; i < n; ++i) {
    e_cum = ab_t10_accumulate(model.params, e_cum, ek, d);
    cumulative_broken[i] = ab_t10_breakage_probability(model.params, e_cum, d);
    if (cumulative_energy) cumulative_energy[i] = e_cum;
  }
  return true;
}

/// \brief Cumulative fraction broken after 1..n impacts of particles of size d (m) whose impact
/// energies vary from impact to impact, \p ek[0..n-1] (J/kg), Ab-t10: E_cum after impact k is the
/// sum over j <= k of max(0, ek[j] - E_min) (3.41), and the fraction broken is P(E_cum) of (3.39)
/// (the conditional probabilities of the impacts compose to it). Always true.
KOKKOS_INLINE_FUNCTION bool varying_impacts_broken(const AbT10Model& model, double d, const double* ek, int n,
                                                   double* cumulative_broken) {
  double e_cum = 0.0;
  for (int k = 0; k < n; ++k) {
    e_cum = ab_t10_accumulate(model.params, e_cum, ek[k], d);
    cumulative_broken[k] = ab_t10_breakage_probability(model.params, e_cum, d);
  }
  return true;
}

}  // namespace oredem::breakage

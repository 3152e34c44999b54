#pragma once
/// \file
/// \brief The Ab-t10 breakage model, eqs. (3.39)-(3.42) of shared/spec/BREAKAGE_MODEL.md, as free
/// functions and as AbT10Model, which has the same member functions as TavaresModel
/// (breakage/TavaresModel.hpp) so loops can take either as a template parameter.
///
/// The state of a particle is its cumulative specific energy E_cum (J/kg), 0 when it is created.
/// An event of peak specific energy Ek adds max(0, Ek - E_min(d)) to it (3.41); the probability
/// that a particle has broken once its E_cum reaches a value is (3.39). The probability that a
/// particle that survived up to E_cum breaks in the event that brings it to E_cum' is therefore
/// the conditional one, 1 - exp(-S (d/d_ref) (E_cum' - E_cum)).

#include "breakage/Parameters.hpp"
#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief E_min(d) = E_min,ref d_ref / d (J/kg), eq. (3.42).
KOKKOS_INLINE_FUNCTION double ab_t10_min_energy(const AbT10Parameters& p, double d) {
  return p.e_min_ref * p.d_ref / d;
}

/// \brief E_cum after an event of peak \p ek (J/kg) on a particle of size d (m), eq. (3.41).
KOKKOS_INLINE_FUNCTION double ab_t10_accumulate(const AbT10Parameters& p, double e_cum, double ek, double d) {
  return e_cum + math::max(0.0, ek - ab_t10_min_energy(p, d));
}

/// \brief P = 1 - exp(-S (d/d_ref) E_cum), the probability of having broken, eq. (3.39).
KOKKOS_INLINE_FUNCTION double ab_t10_breakage_probability(const AbT10Parameters& p, double e_cum, double d) {
  return -math::expm1(-p.S * (d / p.d_ref) * e_cum);
}

/// \brief t10 = M [1 - exp(-S (d/d_ref) E_cum)] (percent), eq. (3.40).
KOKKOS_INLINE_FUNCTION double ab_t10_t10(const AbT10Parameters& p, double e_cum, double d) {
  return p.M * ab_t10_breakage_probability(p, e_cum, d);
}

/// \brief The Ab-t10 model behind the common breakage-model interface (state = E_cum, J/kg).
struct AbT10Model {
  AbT10Parameters params;

  /// \brief The state of a new particle: E_cum = 0 (\p u is unused; the model draws nothing).
  KOKKOS_INLINE_FUNCTION double initial_state(double /*d*/, double /*u*/) const { return 0.0; }

  /// \brief Probability that a fresh particle of size d breaks in one event of peak \p ek.
  KOKKOS_INLINE_FUNCTION double fresh_breakage_probability(double d, double ek) const {
    return ab_t10_breakage_probability(params, ab_t10_accumulate(params, 0.0, ek, d), d);
  }

  /// \brief Probability that a particle in \p state (that has not broken yet) breaks in an event
  /// of peak \p ek: the conditional probability (P(E_cum') - P(E_cum)) / (1 - P(E_cum)).
  KOKKOS_INLINE_FUNCTION double breakage_probability(double state, double d, double ek) const {
    return -math::expm1(-params.S * (d / params.d_ref) * (ab_t10_accumulate(params, state, ek, d) - state));
  }

  /// \brief Whether the event breaks the particle, for a uniform \p u in (0, 1).
  KOKKOS_INLINE_FUNCTION bool breaks(double state, double d, double ek, double u) const {
    return u < breakage_probability(state, d, ek);
  }

  /// \brief t10 (percent) of a breakage in that event: (3.40) at the updated E_cum.
  KOKKOS_INLINE_FUNCTION double t10(double state, double d, double ek) const {
    return ab_t10_t10(params, ab_t10_accumulate(params, state, ek, d), d);
  }

  /// \brief The state after an event that did not break the particle, (3.41).
  KOKKOS_INLINE_FUNCTION double state_after_event(double state, double d, double ek) const {
    return ab_t10_accumulate(params, state, ek, d);
  }
};

}  // namespace oredem::breakage

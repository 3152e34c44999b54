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
///
/// In the DEM (AbT10Model::on_step, run by kernels/BreakageTrigger.hpp) the model decides at the
/// END of each stressing event (E_cs rose above min_specific_energy and fell below it again):
/// E_cum' = E_cum + max(0, peak - E_min(d)) from the event's peak E_cs, then the particle breaks
/// with the conditional probability above, drawn from a uniform that depends only on the run's
/// breakage seed, the particle's id and its E_cum before the event (event_uniform: E_cum grows at
/// every event that can break the particle, so each such event gets its own draw, the same on
/// any thread count). E_cum' is stored whether it breaks or not, and the progeny of a breakage is
/// t10 of (3.40) at E_cum' with t_n of (3.26) (its own alpha_n, beta_n). Deciding at the event's
/// end is the model's own reading: (3.39)-(3.40) are functions of the energy of whole events, and
/// (3.40) is the fineness of the event's whole product (the fragments of an ended event are not
/// re-broken by it). The cost: a particle under a load that never falls below
/// min_specific_energy (a packed, loaded bed) does not break until the load falls; choose
/// min_specific_energy above the quasi-static load, as for the Tavares damage (spec section 9).
/// The state lives in the particle store's `fracture_energy` slot (the model's state slot). A
/// particle the fragmenter cannot cut keeps its E_cum' and is marked unbreakable at its size, as
/// for Tavares (spec section 3).

#include <cstdint>
#include <cstring>

#include "breakage/FractureEnergy.hpp"
#include "breakage/Parameters.hpp"
#include "breakage/StressingEvent.hpp"
#include "breakage/Progeny.hpp"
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

/// \brief The uniform in (0, 1) of the Ab-t10 draw at the end of an event of particle \p key.id
/// whose E_cum before the event is \p e_cum: counter_uniform of the id under a seed mixed
/// (SplitMix64) from the run's seed and the bits of E_cum, so it is reproducible from the seed and
/// independent of threads and order.
KOKKOS_INLINE_FUNCTION double event_uniform(const ParticleDrawKey& key, double e_cum) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &e_cum, sizeof bits);
  std::uint64_t z = bits + 0xA0761D6478BD642Full;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  return counter_uniform(key.seed ^ z, key.id);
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

  /// \brief The DEM trigger (breakage/TavaresModel.hpp lists the interface; the file comment says
  /// why the decision is at the end of an event): the event's peak is followed while it lasts; at
  /// its end E_cum' is stored and the particle breaks when event_uniform < the conditional
  /// probability. An event whose peak stays below E_min(d) adds nothing and draws nothing.
  KOKKOS_INLINE_FUNCTION bool on_step(double ecs, double d, const ParticleDrawKey& key, double& state,
                                      double& event_peak, int& in_event) const {
    if (!stressing_event_ended(ecs, params.min_specific_energy, event_peak, in_event)) return false;
    const double e_cum = state;
    state = state_after_event(e_cum, d, event_peak);
    return state > e_cum && breaks(e_cum, d, event_peak, event_uniform(key, e_cum));
  }

  /// \brief The progeny of a particle that broke with E_cum' = \p state: t10 of (3.40) at it, t_n
  /// of (3.26) with the model's own alpha_n, beta_n.
  KOKKOS_INLINE_FUNCTION ProgenyDistribution progeny(double state, double d) const {
    return make_progeny_distribution(params, d, ab_t10_t10(params, state, d));
  }

  /// \brief r_b.
  KOKKOS_INLINE_FUNCTION double min_breakage_ratio() const { return params.min_breakage_ratio; }
};

}  // namespace oredem::breakage

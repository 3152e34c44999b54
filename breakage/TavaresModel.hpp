#pragma once
/// \file
/// \brief The Tavares (UFRJ) model behind the common breakage-model interface, shared with
/// AbT10Model (breakage/AbT10.hpp): a struct of parameters with the same member functions, so a
/// loop is a template over the model and the choice is made at compile time (no virtuals).
///
/// The interface (all KOKKOS_INLINE_FUNCTION const members, \p d the particle size in m, \p ek
/// the peak specific strain energy of a stressing event in J/kg, \p state one double per particle):
///   initial_state(d, u)                 state of a new particle from a uniform u in (0, 1)
///   fresh_breakage_probability(d, ek)   probability that a new particle breaks in one event
///   breakage_probability(state, d, ek)  probability that a particle in \p state breaks in it
///   breaks(state, d, ek, u)             the draw: u < breakage_probability (or deterministic)
///   t10(state, d, ek)                   t10 (percent) of a breakage in that event
///   state_after_event(state, d, ek)     the state after an event that did not break it
/// and, for the DEM (kernels/BreakageTrigger.hpp, engine/stages/Breakage.cpp):
///   on_step(ecs, d, key, state, event_peak, in_event)  the model's device trigger, once a step per
///                                       particle with its specific strain energy ecs: keeps the
///                                       event bookkeeping (an event starts when ecs rises above
///                                       the model's min_specific_energy, ends when it falls below),
///                                       updates \p state (its damage rule), returns true when the
///                                       particle breaks on this step
///   progeny(state, d)                   the progeny distribution of a particle that broke in \p state
///   min_breakage_ratio()                r_b: the primary progeny is cut at r_b d
/// For Tavares the state is the particle's current fracture energy E (J/kg): it breaks when
/// ek >= E, deterministically, with t10 from (3.43) (= (3.44) at ek = E); a non-breaking event
/// damages it by (3.19)-(3.20). In the DEM it breaks on the step E_cs reaches E, with the
/// primary progeny (3.44); the damage is applied at the end of an event without breakage.
/// The list of models is breakage/BreakageModels.hpp.

#include "breakage/Damage.hpp"
#include "breakage/FractureEnergy.hpp"
#include "breakage/Parameters.hpp"
#include "breakage/Progeny.hpp"
#include "breakage/StressingEvent.hpp"

namespace oredem::breakage {

/// \brief The Tavares model behind the common breakage-model interface (state = fracture energy, J/kg).
struct TavaresModel {
  TavaresParameters params;

  /// \brief A new particle's fracture energy: the inverse CDF of (3.7) at \p u.
  KOKKOS_INLINE_FUNCTION double initial_state(double d, double u) const {
    return fracture_energy_quantile(params, u, d);
  }

  /// \brief P0(ek, d), eq. (3.7).
  KOKKOS_INLINE_FUNCTION double fresh_breakage_probability(double d, double ek) const {
    return fracture_energy_cdf(params, ek, d);
  }

  /// \brief 1 when ek reaches the particle's fracture energy \p state, else 0.
  KOKKOS_INLINE_FUNCTION double breakage_probability(double state, double /*d*/, double ek) const {
    return ek >= state ? 1.0 : 0.0;
  }

  /// \brief ek >= state (\p u is unused: the draw was made when the particle was created).
  KOKKOS_INLINE_FUNCTION bool breaks(double state, double /*d*/, double ek, double /*u*/) const {
    return ek >= state;
  }

  /// \brief t10 = A [1 - exp(-b' ek / E)], eq. (3.43).
  KOKKOS_INLINE_FUNCTION double t10(double state, double /*d*/, double ek) const {
    return discrete_t10(params, ek / state);
  }

  /// \brief E (1 - D*(ek/E)), eqs. (3.19)-(3.20); 0 when ek >= E (that event breaks it).
  KOKKOS_INLINE_FUNCTION double state_after_event(double state, double /*d*/, double ek) const {
    return fracture_energy_after_event(state, ek, params.gamma);
  }

  /// \brief The DEM trigger (interface above): breaks on the step E_cs >= E (a breakage, never a
  /// damage, spec section 2); at the end of an event without breakage, damage (3.19)-(3.20) from
  /// the event's peak. \p key is unused (nothing is drawn after the particle's creation).
  KOKKOS_INLINE_FUNCTION bool on_step(double ecs, double /*d*/, const ParticleDrawKey& /*key*/, double& state,
                                      double& event_peak, int& in_event) const {
    const double energy = state;
    if (ecs >= energy) {
      if (!in_event || ecs > event_peak) event_peak = ecs;
      in_event = 0;
      return true;
    }
    if (stressing_event_ended(ecs, params.min_specific_energy, event_peak, in_event))
      state = fracture_energy_after_event(energy, event_peak, params.gamma);
    return false;
  }

  /// \brief The primary progeny (3.44) + (3.26) at size d: every primary breakage has the same
  /// normalized progeny (spec section 3), whatever \p state.
  KOKKOS_INLINE_FUNCTION ProgenyDistribution progeny(double /*state*/, double d) const {
    return make_progeny_distribution(params, d, primary_t10(params));
  }

  /// \brief r_b.
  KOKKOS_INLINE_FUNCTION double min_breakage_ratio() const { return params.min_breakage_ratio; }
};

}  // namespace oredem::breakage

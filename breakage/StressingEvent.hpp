#pragma once
/// \file
/// \brief The stressing event of spec section 2, which every breakage model's trigger follows: an
/// event starts when a particle's specific strain energy E_cs rises above the material's minimum
/// specific energy and ends when it falls below it again; its peak is what damage (Tavares) or
/// accumulation (Ab-t10) is computed from, once, at its end.

#include <Kokkos_Core.hpp>

namespace oredem::breakage {

/// \brief Advances the event of one particle by a step of strain energy \p ecs (J/kg): \p event_peak
/// follows the event's largest E_cs (and keeps an ended event's peak), \p in_event whether one is
/// running. True on the step the event ends.
KOKKOS_INLINE_FUNCTION bool stressing_event_ended(double ecs, double threshold, double& event_peak, int& in_event) {
  if (in_event) {
    if (ecs < threshold) {
      in_event = 0;
      return true;
    }
    if (ecs > event_peak) event_peak = ecs;
  } else if (ecs > threshold) {
    in_event = 1;
    event_peak = ecs;
  }
  return false;
}

}  // namespace oredem::breakage

#pragma once
/// \file
/// \brief The breakage trigger of a step (spec shared/spec/BREAKAGE_MODEL.md sections 2-3), run
/// after the contact forces, which wrote each particle's specific strain energy E_cs
/// (kernels/StrainEnergy.hpp); then the material's breakage model's own trigger (its `on_step`, chosen by
/// breakage::visit_breakage_model, breakage/BreakageModels.hpp): stressing events (start when E_cs
/// rises above the model's min_specific_energy, end when it falls below it), the model's damage
/// rule and its breakage decision. Tavares: damage (3.19)-(3.20) from the event's peak at the end
/// of an event without breakage, breakage on the step E_cs >= E. Ab-t10: at the end of each event,
/// E_cum accumulates (3.41) and the particle breaks with the conditional probability of (3.39),
/// drawn from (breakage seed, id, E_cum) (breakage/AbT10.hpp).
///
/// Unbreakable materials, particles flagged unbreakable_at_size and particles smaller than the
/// run's breakage_min_size neither break nor take damage (their E_cs is still computed). A
/// particle that breaks is flagged `broken` and marked in `queued` for this step;
/// BreakageQueueFill turns the marks into the list of slots, in slot order (deterministic).

#include <Kokkos_Core.hpp>

#include "breakage/BreakageModels.hpp"
#include "core/Material.hpp"
#include "core/Types.hpp"
#include "kernels/ContactForces.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLaws.hpp"
#include "kernels/NeighborList.hpp"

namespace oredem {

/// \brief One thread per particle slot: event bookkeeping, damage and breakage marks from the E_cs
/// the contact-force pass wrote (kernels/StrainEnergy.hpp); a reduction that counts the slots
/// marked.
struct BreakageTrigger {
  using value_type = int;
  Kokkos::View<const int*, MemorySpace> alive, material;
  Kokkos::View<const double*, MemorySpace> mass, size;
  Kokkos::View<const MaterialProperties*, MemorySpace> materials;
  Kokkos::View<const double*, MemorySpace> strain_energy;
  Kokkos::View<double*, MemorySpace> fracture_energy, event_peak;
  Kokkos::View<int*, MemorySpace> in_event, broken;
  Kokkos::View<const int*, MemorySpace> unbreakable_at_size;
  Kokkos::View<int*, MemorySpace> queued;  ///< 1: broke on this step
  double min_size = 0;                     ///< m: smaller particles never break
  Kokkos::View<const std::int64_t*, MemorySpace> id;  ///< particle ids, for the models' draws
  std::uint64_t seed = 0;                             ///< the run's breakage seed

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int& count) const {
    queued(i) = 0;
    if (!alive(i) || !(mass(i) > 0)) return;
    const MaterialProperties& mat = materials(material(i));
    if (!breakage::is_breakable(mat.model) || broken(i) || unbreakable_at_size(i) || size(i) < min_size) return;
    const double ecs = strain_energy(i);
    const breakage::ParticleDrawKey key{seed, static_cast<std::uint64_t>(id(i))};
    double state = fracture_energy(i), peak = event_peak(i);
    int event = in_event(i);
    bool breaks = false;
    breakage::visit_breakage_model(mat, [&](const auto& model) {
      breaks = model.on_step(ecs, size(i), key, state, peak, event);
    });
    fracture_energy(i) = state;
    event_peak(i) = peak;
    in_event(i) = event;
    if (breaks) {
      broken(i) = 1;
      queued(i) = 1;
      ++count;
    }
  }
};

/// \brief Exclusive scan of the breakage marks: writes the queued slots in slot order.
struct BreakageQueueFill {
  using value_type = int;
  Kokkos::View<const int*, MemorySpace> queued;
  Kokkos::View<int*, MemorySpace> queue;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int& offset, const bool final) const {
    if (!queued(i)) return;
    if (final) queue(offset) = i;
    ++offset;
  }
};

}  // namespace oredem

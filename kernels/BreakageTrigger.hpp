#pragma once
/// \file
/// \brief The breakage trigger of a step (spec shared/spec/BREAKAGE_MODEL.md sections 2-3), run
/// after the contact forces: per particle, its specific strain energy
///     E_cs,i = ( sum over its contacts c of F_n,c^2 / (2 K_c,i) ) / m_i,   K_c,i = Y_i d_i
/// with the hysteretic linear law, or with any law the energy its contacts store on the particle's
/// side (the law's add_stored_energy, kernels/ContactLaws.hpp), summed in the fixed order of its
/// full particle row, then its wall row (no atomics: bit-reproducible); then the material's breakage model's own trigger (its `on_step`, chosen by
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

/// \brief One thread per particle slot: E_cs, event bookkeeping, damage, breakage marks.
struct BreakageTrigger {
  Kokkos::View<const int*, MemorySpace> alive, material;
  Kokkos::View<const double*, MemorySpace> mass, size;
  Kokkos::View<const MaterialProperties*, MemorySpace> materials;
  PairIncidenceList full;  ///< particle-particle pairs of each particle
  Kokkos::View<const ContactHistory*, MemorySpace> pp_history;
  /// PairArrays::touching of the particle pairs: 0 exactly where the history is the no-contact
  /// form (normal force 0), so only the others' histories are read. A bed of fragments has about
  /// three candidates per contact, and those scattered 80-byte loads were 4% of its step.
  Kokkos::View<const unsigned char*, MemorySpace> pp_touching;
  NeighborList walls;  ///< particle-triangle pairs of each particle
  Kokkos::View<const Vec3*, MemorySpace> pw_force;
  Kokkos::View<const ContactHistory*, MemorySpace> pw_history;
  Kokkos::View<double*, MemorySpace> fracture_energy, event_peak, strain_energy;
  Kokkos::View<int*, MemorySpace> in_event, broken;
  Kokkos::View<const int*, MemorySpace> unbreakable_at_size;
  Kokkos::View<int*, MemorySpace> queued;  ///< 1: broke on this step
  double min_size = 0;                     ///< m: smaller particles never break
  Kokkos::View<const std::int64_t*, MemorySpace> id;  ///< particle ids, for the models' draws
  std::uint64_t seed = 0;                             ///< the run's breakage seed
  /// false when every material pair in use has the hysteretic linear law: then each contact adds
  /// F_n^2 and no pair's law is looked up (the members below are not read).
  bool other_laws = false;
  Kokkos::View<const MaterialPairProperties**, MemorySpace> pairs;
  Kokkos::View<const int*, MemorySpace> triangle_wall, wall_material;

  /// \brief Adds contact \p h of particle i (side \p own, material \p mi) with a side \p other of
  /// material \p mo to \p sum, by their pair's law.
  KOKKOS_INLINE_FUNCTION void add_energy(const ContactHistory& h, const ContactSide& own, int mi, const ContactSide& other,
                                         int mo, StoredEnergySum& sum) const {
    const MaterialPairProperties& pp = pairs(mi, mo);
    visit_contact_law(pp.law, [&](auto law) { law.add_stored_energy(h, own, other, pp, sum); });
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    queued(i) = 0;
    if (!alive(i) || !(mass(i) > 0)) {
      strain_energy(i) = 0;
      return;
    }
    const MaterialProperties mat = materials(material(i));
    const double k_own = mat.young_modulus * size(i);  // K_c,i = Y_i d_i
    StoredEnergySum sum;
    const int mi = material(i);
    const ContactSide own = other_laws ? particle_side(mat, size(i), mass(i)) : ContactSide{};
    for (int n = 0; n < full.numNeighbor(i); ++n) {
      const int pair = full.getPair(i, n);
      if (!pp_touching(pair)) continue;  // normal force 0: adds nothing
      const ContactHistory& h = pp_history(pair);
      if (!other_laws) {
        sum.force_squared += h.normal_force * h.normal_force;
        continue;
      }
      const int j = full.getNeighbor(i, n), mj = material(j);
      add_energy(h, own, mi, particle_side(materials(mj), size(j), mass(j)), mj, sum);
    }
    for (int n = 0; n < walls.numNeighbor(i); ++n) {
      const int pair = walls.getPair(i, n);
      // Only pairs in contact carry a force (and a history).
      const Vec3 f = pw_force(pair);
      if (f.x == 0 && f.y == 0 && f.z == 0) continue;
      const ContactHistory& h = pw_history(pair);
      if (!other_laws) {
        sum.force_squared += h.normal_force * h.normal_force;
        continue;
      }
      const int mw = wall_material(triangle_wall(walls.getNeighbor(i, n)));
      add_energy(h, own, mi, wall_side(materials(mw), size(i)), mw, sum);
    }
    const double ecs = other_laws ? (sum.force_squared / (2.0 * k_own) + sum.energy) / mass(i)
                                  : sum.force_squared / (2.0 * k_own) / mass(i);
    strain_energy(i) = ecs;
    if (!breakage::is_breakable(mat.model) || broken(i) || unbreakable_at_size(i) || size(i) < min_size) return;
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

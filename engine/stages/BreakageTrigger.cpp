// Stage `breakage_trigger`: each particle's specific strain energy from its contacts, its model's
// stressing events, damage and breakage decision (kernels/BreakageTrigger.hpp), and the queue of
// the particles that broke.
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/BreakageTrigger.hpp"

namespace oredem {

using engine_detail::Policy;

void Simulation::trigger_breakage() {
  if (!strain_energy_wanted()) {
    // Nothing can break: no E_cs, event or damage to follow (about 6% of a settled bed's step).
    queue_size_ = 0;
    return;
  }
  const int n = particles_.num_slots();
  if (static_cast<int>(queued_.extent(0)) < n) {
    queued_ = Kokkos::View<int*, MemorySpace>("oredem::breakage_queued", n);
    queue_ = Kokkos::View<int*, MemorySpace>("oredem::breakage_queue", n);
  }
  BreakageTrigger trigger{particles_.alive, particles_.material, particles_.mass, particles_.size, materials_,
                          particles_.strain_energy, particles_.fracture_energy, particles_.event_peak,
                          particles_.in_event, particles_.broken, particles_.unbreakable_at_size, queued_,
                          settings_.breakage_min_size, particles_.id, settings_.breakage_seed};
  int count = 0;
  Kokkos::parallel_reduce("oredem::breakage_trigger", Policy(0, n), trigger, count);
  ++host_syncs_;
  if (count > 0) Kokkos::parallel_scan("oredem::breakage_queue_fill", Policy(0, n), BreakageQueueFill{queued_, queue_});
  queue_size_ = count;
  breakage_events_ += count;
}

}  // namespace oredem

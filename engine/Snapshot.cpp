// What a checkpoint holds of the engine beyond particles, shapes and walls (SimulationSnapshot),
// and the restart from it: the touching contacts' history keyed by identity, carried into the
// rebuilt lists by the rebuild's own remap (kernels/ContactHistory.hpp).
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"

namespace oredem {

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.time = time_;
  s.timestep = dt_;
  s.skin = skin_;
  Kokkos::deep_copy(s.absorbed, absorbed_);
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  pp_contacts_.contacts_with_history(s.pp_keys, s.pp_history);
  pw_contacts_.contacts_with_history(s.pw_keys, s.pw_history);
  for (int w = 0; w < walls_.num_walls(); ++w) s.wall_spins.push_back(walls_.spin_state(w));
  s.wall_reports = wall_reports();
  s.breakage_events = breakage_events_;
  s.breakage_log = breakage_log_;
  s.fines = fines_;
  if (fresh_pending_) {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), fresh_);
    for (int i = 0; i < static_cast<int>(h.extent(0)); ++i)
      if (h(i)) s.fresh_slots.push_back(i);
    if (!handover_budget_.empty()) {
      auto hp = Kokkos::create_mirror_view_and_copy(HostSpace(), handover_parent_);
      for (int i : s.fresh_slots) s.handover_parent.push_back(hp(i));
      s.handover_budget = handover_budget_;
    }
  }
  return s;
}

void Simulation::restore(const SimulationSnapshot& s) {
  if (!lists_built_) throw std::logic_error("Simulation::restore: call prepare() first");
  if (static_cast<int>(s.wall_spins.size()) != walls_.num_walls() ||
      static_cast<int>(s.wall_reports.size()) != walls_.num_walls())
    throw std::invalid_argument("restore: the checkpoint has " + std::to_string(s.wall_spins.size()) +
                                " walls, the case " + std::to_string(walls_.num_walls()));
  time_ = s.time;
  dt_ = s.timestep;
  skin_ = s.skin;
  Kokkos::deep_copy(absorbed_, s.absorbed);
  steps_ = s.steps;
  breakage_events_ = s.breakage_events;
  breakage_log_ = s.breakage_log;
  fines_ = s.fines;
  queue_size_ = 0;
  for (int w = 0; w < walls_.num_walls(); ++w)
    if (walls_.wall(w).motion.has_free_spin()) walls_.set_spin_state(w, s.wall_spins[w]);
  if (walls_.num_walls() > 0) {
    auto h = Kokkos::create_mirror_view(wall_reports_);
    for (int w = 0; w < walls_.num_walls(); ++w) h(w) = s.wall_reports[w];
    Kokkos::deep_copy(wall_reports_, h);
  }
  walls_.update(time_);
  broad_ = BroadPhase(skin_, broad_.capacity());
  lists_built_ = false;  // the build below keeps the checkpoint's skin
  build_lists();
  rebuilds_ = s.rebuilds;
  mark_fresh(s.fresh_slots);
  handover_budget_ = s.handover_budget;
  if (!handover_budget_.empty()) set_handover(s.fresh_slots, s.handover_parent);
  // The checkpoint's contacts, by key, through the remap a rebuild uses.
  const Kokkos::pair<int, int> slots(0, particles_.num_slots());
  const Kokkos::View<const std::int64_t*, MemorySpace> slot_id = Kokkos::subview(particles_.id, slots);
  pp_contacts_.restore(broad_.particle_pairs(), keyed_contacts(s.pp_keys, s.pp_history, slot_id, true));
  pw_contacts_.restore(broad_.wall_pairs(), keyed_contacts(s.pw_keys, s.pw_history, slot_id, false));
}

}  // namespace oredem

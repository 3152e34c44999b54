// What a checkpoint holds of the engine beyond particles, shapes and walls (SimulationSnapshot),
// and the restart from it: the touching contacts' history keyed by identity, carried into the
// rebuilt lists by the rebuild's own remap (kernels/ContactHistory.hpp).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/DeviceCopy.hpp"
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

using engine_detail::Policy;

namespace detail {

// Host copies of the contacts of one list that carry history: the touching ones, and the
// separated ones whose narrow-phase axis (the warm start of the next step) is kept.
void contacts_with_history(const Kokkos::View<ContactKey*, MemorySpace>& keys, const PairArrays& pairs,
                       std::vector<ContactKey>& out_keys, std::vector<ContactHistory>& out_history) {
  auto k = Kokkos::create_mirror_view_and_copy(HostSpace(), keys);
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), pairs.history);
  out_keys.clear();
  out_history.clear();
  for (std::size_t p = 0; p < k.extent(0); ++p) {
    if (k(p).a < 0) continue;  // a free slot
    if (!(h(p).overlap > 0) && norm2(h(p).normal) == 0) continue;
    out_keys.push_back(k(p));
    out_history.push_back(h(p));
  }
}

}  // namespace detail

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.time = time_;
  s.timestep = dt_;
  s.skin = skin_;
  Kokkos::deep_copy(s.absorbed, absorbed_);
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  detail::contacts_with_history(pp_keys_, pp_, s.pp_keys, s.pp_history);
  detail::contacts_with_history(pw_keys_, pw_, s.pw_keys, s.pw_history);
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
  auto ids = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(particles_.id, slots));
  const std::vector<std::int64_t> slot_id(ids.data(), ids.data() + ids.extent(0));
  const KeyedContacts pp = keyed_contacts(s.pp_keys, s.pp_history, slot_id, true);
  const KeyedContacts pw = keyed_contacts(s.pw_keys, s.pw_history, slot_id, false);
  remap_contact_history(pp.rows, pp.keys, pp.history, broad_.particle_pairs(), pp_keys_, pp_.history, pp_.touching);
  remap_contact_history(pw.rows, pw.keys, pw.history, broad_.wall_pairs(), pw_keys_, pw_.history, pw_.touching);
}

}  // namespace oredem

// What a checkpoint holds of the engine beyond particles, shapes and walls (SimulationSnapshot),
// and the restart from it: the touching contacts' history keyed by identity.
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

// History of the pairs of a fresh list from keyed host data (binary search in sorted keys).
void assign_history(const std::vector<ContactKey>& keys, const std::vector<ContactHistory>& history,
                    const Kokkos::View<ContactKey*, MemorySpace>& pair_keys, const PairArrays& pairs) {
  std::vector<int> order(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto less = [](const ContactKey& x, const ContactKey& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); };
  std::sort(order.begin(), order.end(), [&](int x, int y) { return less(keys[x], keys[y]); });
  std::vector<ContactKey> sorted_keys(keys.size());
  std::vector<ContactHistory> sorted_history(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted_keys[i] = keys[order[i]];
    sorted_history[i] = history[order[i]];
  }
  auto d_keys = to_device("oredem::restore_keys", sorted_keys);
  auto d_history = to_device("oredem::restore_history", sorted_history);
  const int n = static_cast<int>(sorted_keys.size());
  auto out = pairs.history;
  Kokkos::parallel_for(
      "oredem::restore_contact_history", Policy(0, static_cast<int>(pair_keys.extent(0))), KOKKOS_LAMBDA(const int p) {
        const ContactKey k = pair_keys(p);
        int lo = 0, hi = n;
        while (lo < hi) {
          const int mid = (lo + hi) / 2;
          const ContactKey m = d_keys(mid);
          if (m.a < k.a || (m.a == k.a && m.b < k.b))
            lo = mid + 1;
          else
            hi = mid;
        }
        out(p) = (lo < n && d_keys(lo) == k) ? d_history(lo) : ContactHistory{};
      });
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
  detail::assign_history(s.pp_keys, s.pp_history, pp_keys_, pp_);
  detail::assign_history(s.pw_keys, s.pw_history, pw_keys_, pw_);
  pp_.mark_touching_from_history();
}

}  // namespace oredem

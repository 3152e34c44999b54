// What a checkpoint holds of the engine beyond particles, shapes and walls (SimulationSnapshot),
// and the restart from it: the touching contacts' history keyed by identity, carried into the
// rebuilt lists by the rebuild's own remap (kernels/ContactHistory.hpp).
#include <sstream>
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
  for (const InletState& st : inlets_) {
    s.inlet_progress.push_back(st.progress);
    s.inlet_streams.push_back(st.stream.save_state());
    std::ostringstream placement;
    placement << st.placement;
    s.inlet_placements.push_back(placement.str());
    std::vector<std::int64_t> shapes;
    for (const auto& [key, id] : st.shapes) shapes.insert(shapes.end(), {key.first, key.second, id});
    s.inlet_shapes.push_back(shapes);
  }
  s.discharges = discharges_;
  s.crossings = crossings_;
  s.initial_mass = initial_mass_;
  s.fed_mass = fed_mass_;
  s.discharged_mass = discharged_mass_;
  s.lost_mass = lost_mass_;
  if (has_domain_) s.domain = {domain_.lo.x, domain_.lo.y, domain_.lo.z, domain_.hi.x, domain_.hi.y, domain_.hi.z};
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
  restore_feed(s);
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

void Simulation::restore_feed(const SimulationSnapshot& s) {
  if (s.inlet_progress.size() != inlets_.size() || s.inlet_streams.size() != inlets_.size() ||
      s.inlet_placements.size() != inlets_.size() || s.inlet_shapes.size() != inlets_.size())
    throw std::invalid_argument("restore: the checkpoint has " + std::to_string(s.inlet_progress.size()) +
                                " inlets, the case " + std::to_string(inlets_.size()));
  for (std::size_t k = 0; k < inlets_.size(); ++k) {
    InletState& st = inlets_[k];
    st.progress = s.inlet_progress[k];
    st.stream.restore_state(s.inlet_streams[k]);
    std::istringstream placement(s.inlet_placements[k]);
    placement >> st.placement;
    if (!placement) throw std::invalid_argument("restore: inlet '" + st.spec.name + "': a malformed placement state");
    st.shapes.clear();
    const std::vector<std::int64_t>& t = s.inlet_shapes[k];
    if (t.size() % 3 != 0) throw std::invalid_argument("restore: inlet '" + st.spec.name + "': malformed shape entries");
    for (std::size_t j = 0; j < t.size(); j += 3) {
      if (t[j] < 0 || t[j] >= static_cast<std::int64_t>(st.units.size()) || t[j + 2] < 0 ||
          t[j + 2] >= shapes_.num_shapes())
        throw std::invalid_argument("restore: inlet '" + st.spec.name + "': a shape entry that the checkpoint lacks");
      st.shapes[{static_cast<int>(t[j]), t[j + 1]}] = static_cast<int>(t[j + 2]);
    }
  }
  discharges_ = s.discharges;
  crossings_ = s.crossings;
  lost_count_ = 0;
  for (const DischargeRecord& r : discharges_) lost_count_ += r.outlet < 0 ? 1 : 0;
  initial_mass_ = s.initial_mass;
  initial_mass_set_ = !s.initial_mass.empty();
  fed_mass_ = s.fed_mass;
  discharged_mass_ = s.discharged_mass;
  lost_mass_ = s.lost_mass;
  // The domain the run had (an automatic one was taken from the particles at its start).
  if (s.domain.size() == 6) set_domain({{s.domain[0], s.domain[1], s.domain[2]}, {s.domain[3], s.domain[4], s.domain[5]}});
}

}  // namespace oredem

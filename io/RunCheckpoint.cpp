#include "io/RunCheckpoint.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace oredem {

namespace {

/// Each output's progress is the int64 array of this prefix and its name.
const std::string kOutputPrefix = "run_output_progress_";

template <class T>
void add_records(CheckpointExtras& x, const std::string& name, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable<T>::value, "checkpoint records must be trivially copyable");
  x.add_bytes(name, v.data(), v.size() * sizeof(T));
}

template <class T>
std::vector<T> records(const CheckpointExtras& x, const std::string& name) {
  const std::vector<std::uint8_t>& b = x.bytes(name);
  if (b.size() % sizeof(T) != 0)
    throw std::runtime_error("checkpoint array " + name + " has a size that is not a whole record");
  std::vector<T> v(b.size() / sizeof(T));
  if (!v.empty()) std::memcpy(static_cast<void*>(v.data()), b.data(), b.size());
  return v;
}

}  // namespace

CheckpointExtras run_checkpoint_extras(const SimulationSnapshot& s, const RunProgress& run, const std::string& case_name) {
  CheckpointExtras x;
  x.add_doubles("simulation_time_timestep_skin_absorbed", std::vector<double>{s.time, s.timestep, s.skin, s.absorbed});
  x.add_int64s("simulation_steps_rebuilds", std::vector<std::int64_t>{s.steps, s.rebuilds});
  x.add_int64s("simulation_breakage_events", std::vector<std::int64_t>{s.breakage_events});
  add_records(x, "contact_pp_keys", s.pp_keys);
  add_records(x, "contact_pp_history", s.pp_history);
  add_records(x, "contact_pw_keys", s.pw_keys);
  add_records(x, "contact_pw_history", s.pw_history);
  add_records(x, "wall_spins", s.wall_spins);
  add_records(x, "wall_reports", s.wall_reports);
  add_records(x, "breakage_log", s.breakage_log);
  add_records(x, "tracked_fines", s.fines);
  x.add_ints("fresh_fragment_slots", s.fresh_slots);
  if (!s.handover_budget.empty()) {  // fragment_inheritance stored_energy, between a breakage and the next force pass
    x.add_ints("fresh_fragment_handover_parent", s.handover_parent);
    x.add_doubles("fresh_fragment_handover_budget", s.handover_budget);
  }
  // Feed and discharge (engine/Feed.hpp).
  add_records(x, "inlet_progress", s.inlet_progress);
  for (std::size_t k = 0; k < s.inlet_progress.size(); ++k) {
    x.add_bytes("inlet_stream_" + std::to_string(k), s.inlet_streams[k].data(), s.inlet_streams[k].size());
    x.add_bytes("inlet_placement_" + std::to_string(k), s.inlet_placements[k].data(), s.inlet_placements[k].size());
    x.add_int64s("inlet_shapes_" + std::to_string(k), s.inlet_shapes[k]);
  }
  add_records(x, "discharge_records", s.discharges);
  add_records(x, "sensor_crossings", s.crossings);
  x.add_doubles("mass_initial", s.initial_mass);
  x.add_doubles("mass_fed", s.fed_mass);
  x.add_doubles("mass_discharged", s.discharged_mass);
  x.add_doubles("mass_lost", s.lost_mass);
  x.add_doubles("domain", s.domain);
  x.add_int64s("run_output_frames", std::vector<std::int64_t>{run.frames});
  for (const auto& [name, progress] : run.outputs)
    x.add_int64s(kOutputPrefix + name, std::vector<std::int64_t>(progress.begin(), progress.end()));
  x.add_bytes("run_case_name", case_name.data(), case_name.size());
  return x;
}

SimulationSnapshot run_snapshot_from(const CheckpointExtras& x, RunProgress& run, const std::string& path) {
  try {
    SimulationSnapshot s;
    const auto& d = x.doubles("simulation_time_timestep_skin_absorbed");
    const auto& i = x.int64s("simulation_steps_rebuilds");
    if (d.size() != 4 || i.size() != 2) throw std::runtime_error(path + ": malformed run state");
    run = RunProgress{};
    if (x.has_int64s("run_frames_walls_rows")) {
      // Written before the outputs were a list: particle frames (one per output frame), wall
      // frames and series rows.
      const auto& r = x.int64s("run_frames_walls_rows");
      if (r.size() != 3) throw std::runtime_error(path + ": malformed run state");
      run.frames = r[0];
      run.outputs["frames"] = {r[0], r[1]};
      run.outputs["series"] = {r[2]};
    } else {
      const auto& f = x.int64s("run_output_frames");
      if (f.size() != 1) throw std::runtime_error(path + ": malformed run state");
      run.frames = f[0];
      for (const auto& [name, values] : x.all_int64s())
        if (name.rfind(kOutputPrefix, 0) == 0)
          run.outputs[name.substr(kOutputPrefix.size())] = std::vector<long long>(values.begin(), values.end());
    }
    s.time = d[0];
    s.timestep = d[1];
    s.skin = d[2];
    s.absorbed = d[3];
    s.steps = i[0];
    s.rebuilds = static_cast<int>(i[1]);
    // Checkpoints written before the breakage trigger have no breakage counter: none happened.
    if (x.has_int64s("simulation_breakage_events")) {
      const auto& b = x.int64s("simulation_breakage_events");
      if (b.size() != 1) throw std::runtime_error(path + ": malformed breakage counter");
      s.breakage_events = b[0];
    }
    s.pp_keys = records<ContactKey>(x, "contact_pp_keys");
    s.pp_history = records<ContactHistory>(x, "contact_pp_history");
    s.pw_keys = records<ContactKey>(x, "contact_pw_keys");
    s.pw_history = records<ContactHistory>(x, "contact_pw_history");
    s.wall_spins = records<FreeSpin>(x, "wall_spins");
    s.wall_reports = records<WallReport>(x, "wall_reports");
    // Checkpoints written before fragments were reinserted have no breakage log and no fines.
    if (x.has_bytes("breakage_log")) s.breakage_log = records<BreakageRecord>(x, "breakage_log");
    if (x.has_bytes("tracked_fines")) s.fines = records<FinesRecord>(x, "tracked_fines");
    if (x.has_ints("fresh_fragment_slots")) s.fresh_slots = x.ints("fresh_fragment_slots");
    if (x.has_doubles("fresh_fragment_handover_budget")) {
      s.handover_budget = x.doubles("fresh_fragment_handover_budget");
      s.handover_parent = x.ints("fresh_fragment_handover_parent");
      if (s.handover_parent.size() != s.fresh_slots.size()) throw std::runtime_error(path + ": malformed fragment hand-over");
    }
    // Checkpoints written before feed and discharge have none: no inlet, nothing left, and
    // the ledger starts from the particles of the restart.
    if (x.has_bytes("inlet_progress")) {
      s.inlet_progress = records<InletProgress>(x, "inlet_progress");
      for (std::size_t k = 0; k < s.inlet_progress.size(); ++k) {
        const auto& stream = x.bytes("inlet_stream_" + std::to_string(k));
        const auto& placement = x.bytes("inlet_placement_" + std::to_string(k));
        s.inlet_streams.emplace_back(stream.begin(), stream.end());
        s.inlet_placements.emplace_back(placement.begin(), placement.end());
        s.inlet_shapes.push_back(x.int64s("inlet_shapes_" + std::to_string(k)));
      }
      s.discharges = records<DischargeRecord>(x, "discharge_records");
      s.crossings = records<CrossingRecord>(x, "sensor_crossings");
      s.initial_mass = x.doubles("mass_initial");
      s.fed_mass = x.doubles("mass_fed");
      s.discharged_mass = x.doubles("mass_discharged");
      s.lost_mass = x.doubles("mass_lost");
      s.domain = x.doubles("domain");
    }
    return s;
  } catch (const std::out_of_range& e) {
    throw std::runtime_error(path + " is not a checkpoint of oredem run (" + e.what() + ")");
  }
}

}  // namespace oredem

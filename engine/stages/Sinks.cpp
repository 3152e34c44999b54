// Stage `sinks`: the particles whose centres entered an outlet, or left the domain, are recorded
// and removed (the lists patched, as after a breakage); the centres that crossed a sensor plane
// are recorded. The device flags the slots (kernels/Sinks.hpp) and counts them: one read of a
// count by the host per step where there are outlets or sensors, every kMaxCheckInterval steps
// where there is only a domain (a lost particle is rare, and a late removal changes nothing else).
#include <chrono>

#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/Sinks.hpp"

namespace oredem {

using engine_detail::Policy;

void Simulation::discharge_particles() {
  const bool every_step = !outlets_host_.empty() || !sensors_host_.empty();
  if (!every_step && !(has_domain_ && steps_ % kMaxCheckInterval == 0)) return;
  const int n = particles_.num_slots();
  if (n == 0) return;
  if (static_cast<int>(exit_code_.extent(0)) < n) {
    exit_code_ = Kokkos::View<int*, MemorySpace>("oredem::sink_exit", particles_.capacity());
    sink_crossed_ = Kokkos::View<int*, MemorySpace>("oredem::sink_crossed", particles_.capacity());
  }
  // The step the integrator took (a breakage on this step may have shortened dt_ since), and the
  // fragments made on it.
  SinkFlags flags{particles_.position, particles_.velocity, particles_.alive, outlets_, sensors_,
                  domain_, has_domain_ ? 1 : 0, integrated_dt_,
                  fresh_pending_ ? fresh_ : Kokkos::View<int*, MemorySpace>(), exit_code_, sink_crossed_};
  int count = 0;
  Kokkos::parallel_reduce("oredem::sink_flags", Policy(0, n), flags, count);
  ++host_syncs_;
  if (count == 0) return;

  Kokkos::View<SinkEvent*, MemorySpace> events("oredem::sink_events", count);
  Kokkos::parallel_scan("oredem::sink_gather", Policy(0, n),
                        SinkGather{exit_code_, sink_crossed_, particles_.material, particles_.group, particles_.mass,
                                   particles_.size, particles_.id, particles_.origin, particles_.position,
                                   particles_.velocity, events});
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), events);
  const int nm = static_cast<int>(library_.materials.size());
  for (auto* v : {&discharged_mass_, &lost_mass_}) v->resize(nm, 0.0);
  std::vector<int> removed;
  for (int k = 0; k < count; ++k) {
    const SinkEvent& e = h(k);
    const int generation = e.id == e.origin ? 0 : 1;
    for (int s = 0; s < static_cast<int>(sensors_host_.size()); ++s)
      for (const int dir : {1, -1})
        if (e.crossed & (1 << (2 * s + (dir > 0 ? 0 : 1))))
          crossings_.push_back({time_, s, dir, e.material, e.group, e.mass, e.size, e.id, e.origin, generation});
    if (e.exit == 0) continue;
    DischargeRecord r;
    r.time = time_;
    r.outlet = e.exit == SinkFlags::kLostExit ? -1 : e.exit - 1;
    r.material = e.material;
    r.group = e.group;
    r.mass = e.mass;
    r.size = e.size;
    r.id = e.id;
    r.origin = e.origin;
    r.generation = generation;
    r.position = e.x;
    r.velocity = e.v;
    discharges_.push_back(r);
    if (r.outlet < 0) {
      lost_mass_[e.material] += e.mass;
      if (lost_count_++ == 0)
        warnings_.push_back("particle " + std::to_string(e.id) + " left the domain at t = " + std::to_string(time_) +
                            " s and was removed as lost (a gap in the walls, or a numerical escape); every loss is "
                            "counted in series.csv (lost_mass_kg) and listed in discharge.csv");
    } else {
      discharged_mass_[e.material] += e.mass;
    }
    removed.push_back(e.slot);
  }
  if (removed.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  particles_.remove(removed);
  build_lists(removed);  // patched (or rebuilt where the broad phase refuses a patch)
  list_update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace oredem

// Host cost of breakage: BM_Breakage/<N>/<per_step>. A lattice of N shape-#1 copper-ore
// particles (5 mm, not touching, no gravity); each iteration sets the fracture energy of
// per_step of them to zero (E_cs >= E holds at once) and runs one step, in which they are queued,
// copied to the host, cut by breakage::cut_parent (x_min = d/15: about 20 cells a parent) and
// their fragments reinserted, patched into the lists (or the lists rebuilt where a patch is
// refused). The timed region is that step; the counters split it:
//   ms_per_breakage      host seconds of the replacement (Simulation::breakage_host_seconds: the
//                        queue transfer, cutting, shape and particle upload, list update) per
//                        broken particle; the budget (issue 4) is 2 ms for 20 fragments
//   list_ms_per_step     of that, the list update (patch or build, pair rows, keys, history
//                        remap; Simulation::list_update_seconds) per timed step
//   patches, rebuilds    list patches and full builds made during the timed steps
//   cells_per_breakage   fragments + fines cells made per broken particle
//   step_ms_no_breakage  the same step with nothing breaking (the DEM part of a step)
//   rebuild_ms           one neighbour-list build of the final system (what each replacement
//                        would cost without the patch)
// Google Benchmark appends "/iterations:N/manual_time" to the names.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

namespace {

using namespace oredem;
using Clock = std::chrono::steady_clock;

MaterialLibrary copper_ore() { return test::copper_ore_library(5e8, 1e11); }

void breakage_step(benchmark::State& state, int n, int per_step) {
  constexpr double d = 0.005;
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.breakage_seed = 17;
  set.breakage_min_size = d / 15;
  Simulation sim(copper_ore(), set);
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(p, d);
  const int shape = sim.shapes().add(p);
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  std::vector<ParticleSpec> specs;
  for (int k = 0; k < n; ++k) {
    ParticleSpec s;
    s.shape = shape;
    s.position = 1.6 * d * Vec3{double(k % side), double((k / side) % side), double(k / (side * side))};
    specs.push_back(s);
  }
  const std::vector<int> slots = sim.add_particles(specs);
  sim.prepare();
  sim.step(1);

  // The DEM step alone, for comparison.
  const auto t0 = Clock::now();
  sim.step(5);
  Kokkos::fence();
  const double step_ms = 1e3 * std::chrono::duration<double>(Clock::now() - t0).count() / 5;

  std::size_t next = 0;  // next original to break (originals keep their slots until they break)
  double host_seconds = 0;
  long long broken = 0, cells = 0;
  const double list_seconds_before = sim.list_update_seconds();
  const int patches_before = sim.list_patches(), rebuilds_before = sim.rebuilds();
  long long timed_steps = 0;
  for (auto _ : state) {
    std::vector<int> chosen;
    for (int k = 0; k < per_step && next < slots.size(); ++k) chosen.push_back(slots[next++]);
    for (int slot : chosen) Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, slot), 0.0);
    const std::size_t log_before = sim.breakage_log().size();
    const double host_before = sim.breakage_host_seconds();
    Kokkos::fence();
    const auto start = Clock::now();
    sim.step(1);
    Kokkos::fence();
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - start).count());
    host_seconds += sim.breakage_host_seconds() - host_before;
    ++timed_steps;
    for (std::size_t r = log_before; r < sim.breakage_log().size(); ++r) {
      ++broken;
      cells += sim.breakage_log()[r].fragments + sim.breakage_log()[r].fines;
    }
  }
  const double list_seconds = sim.list_update_seconds() - list_seconds_before;
  const int patches = sim.list_patches() - patches_before, rebuilds = sim.rebuilds() - rebuilds_before;
  // One neighbour-list build of the final system (what a replacement costs without the patch).
  Kokkos::fence();
  const auto r0 = Clock::now();
  sim.build_lists();
  Kokkos::fence();
  state.counters["rebuild_ms"] = 1e3 * std::chrono::duration<double>(Clock::now() - r0).count();
  state.counters["ms_per_breakage"] = broken ? 1e3 * host_seconds / broken : 0.0;
  state.counters["list_ms_per_step"] = timed_steps ? 1e3 * list_seconds / timed_steps : 0.0;
  state.counters["patches"] = patches;
  state.counters["rebuilds"] = rebuilds;
  state.counters["cells_per_breakage"] = broken ? double(cells) / broken : 0.0;
  state.counters["step_ms_no_breakage"] = step_ms;
  state.counters["particles_after"] = sim.particles().num_alive();
}

/// BM_Breakage/<N>/<per_step>: N in {1000, 10000}, one or ten breakages per step.
[[maybe_unused]] const bool registered = [] {
  for (int n : {1000, 10000})
    for (int per_step : {1, 10}) {
      const std::string name = "BM_Breakage/" + std::to_string(n) + "/" + std::to_string(per_step);
      benchmark::RegisterBenchmark(name.c_str(), [n, per_step](benchmark::State& state) { breakage_step(state, n, per_step); })
          ->UseManualTime()
          ->Iterations(20)
          ->Unit(benchmark::kMillisecond);
    }
  return true;
}();

}  // namespace

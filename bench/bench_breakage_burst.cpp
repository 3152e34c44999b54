// Breakage at crusher rates: BM_BreakageBurst/<N>/<k>. A bed of N shape-#1 copper-ore particles
// (5 mm, Tavares parameters of copper ore, Y = 1e7 Pa as in BM_SettledBed) in which k particles
// break in one step, N in {1e4, 1e5}, k in {1, 10, 100, 1000}.
//
// The bed, made cheaply (a bed settled by falling takes 20000+ steps at 1e4 and far more at 1e5):
// the particles on a cubic lattice of pitch kPitch x their bounding diameter (random orientations,
// no initial velocity), so that bounding spheres overlap and neighbouring polyhedra touch where
// their orientations make them, inside an open steel box just wider than the lattice, under
// gravity; then kRelaxSteps untimed steps, after each of which every velocity and spin is set to
// zero (a quench: the overlaps push the particles apart a little at a time instead of throwing
// them), and kFreeSteps free steps. OREDEM_BURST_RELAX_STEPS overrides kRelaxSteps. At 1e4 this
// gives about 17 candidate pairs and 5 touching pairs per particle (a settled bed: about 3.6
// touching). Nothing breaks while it relaxes: every particle's fracture energy is set to +inf,
// and again after each burst (fragments included).
//
// Each iteration: kPlainSteps plain steps (nothing breaks; their mean is step_ms_plain), then k
// originals not broken yet (a fixed shuffle of the lattice, drawn from a seed) get fracture energy
// 0 and one step runs (the timed region, its time step_ms_with_burst): the k parents are queued,
// gathered and copied to the host, cut on the host threads in parallel (breakage::cut_parent,
// x_min = d/15: about 20-26 cells a parent), their fragments inserted in one batch and patched
// into the lists (or the lists rebuilt where the broad phase refuses a patch).
// Counters (means over the iterations):
//   host_ms_per_breakage    Simulation::breakage_host_seconds() of the burst step over the
//                           parents cut (gather, copy, cuts, shape and particle upload, lists)
//   host_ms_per_20_cells    the same per 20 cells made (fragments + fines): the budget
//                           is 2 ms per 20-fragment breakage
//   step_ms_plain           a step with nothing breaking
//   step_ms_with_burst      the step with the burst of k breakages
//   host_ms_per_breakage_without_lists   the host time less the list update, per parent cut
//                           (gather, copy, cuts, shape and particle upload)
//   list_ms_per_burst       of the host time, the list update (patch or build, pair rows, keys,
//                           history remap: Simulation::list_update_seconds) per burst step
//   patches, rebuilds       list patches and full builds made by the burst steps
//   cells_per_breakage, breakages_per_burst, particles_after, relax_steps
//   pairs_per_particle, contacts_per_particle   candidate and touching particle pairs per
//                           particle, twice the pairs over the particles, after the last burst
// Google Benchmark appends "/iterations:I/manual_time" to the names: filter on
// 'BM_BreakageBurst/<N>/<k>/'.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

namespace {

using namespace oredem;
using Clock = std::chrono::steady_clock;

constexpr double kSieveSize = 0.005;  ///< m
constexpr double kPitch = 0.8;        ///< lattice pitch over the bounding diameter
constexpr int kRelaxSteps = 100;      ///< untimed steps before the first iteration
constexpr int kPlainSteps = 3;        ///< plain steps per iteration
constexpr int kFreeSteps = 20;        ///< steps after the quenched relaxation, before the first iteration

int relax_steps() {
  const char* env = std::getenv("OREDEM_BURST_RELAX_STEPS");
  if (env == nullptr) return kRelaxSteps;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(env, &end, 10);
  if (end == env || *end != '\0' || errno != 0 || v < 0 || v > 1000000L) {
    std::fprintf(stderr, "oredem-bench: OREDEM_BURST_RELAX_STEPS='%s': expected an integer from 0 to 1000000\n", env);
    std::exit(2);
  }
  return static_cast<int>(v);
}

MaterialLibrary soft_copper_ore() { return test::copper_ore_library(1e7, 1e9); }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void never_break(Simulation& sim) {
  const int n = sim.particles().num_slots();
  Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, Kokkos::pair<int, int>(0, n)),
                    std::numeric_limits<double>::infinity());
}

void quench(Simulation& sim) {
  const Kokkos::pair<int, int> slots(0, sim.particles().num_slots());
  Kokkos::deep_copy(Kokkos::subview(sim.particles().velocity, slots), Vec3{});
  Kokkos::deep_copy(Kokkos::subview(sim.particles().angular_velocity, slots), Vec3{});
}

void breakage_burst(benchmark::State& state, int n, int k) {
  SimulationSettings set;
  set.breakage_seed = 23;
  set.breakage_min_size = kSieveSize / 15;
  Simulation sim(soft_copper_ore(), set);
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(p, kSieveSize);
  const int shape = sim.shapes().add(p);

  // The lattice in its box.
  const double r = sim.shapes().host_accessor().bounding_radius(shape);
  const double pitch = 2.0 * kPitch * r;
  const int nx = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)))));
  const double hx = 0.5 * nx * pitch + 0.5 * r;
  const int nz = (n + nx * nx - 1) / (nx * nx);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ParticleSpec> specs;
  specs.reserve(n);
  for (int m = 0; m < n; ++m) {
    const int ix = m % nx, iy = (m / nx) % nx, iz = m / (nx * nx);
    ParticleSpec s;
    s.shape = shape;
    s.position = Vec3{-0.5 * nx * pitch + (ix + 0.5) * pitch, -0.5 * nx * pitch + (iy + 0.5) * pitch, r + iz * pitch};
    s.orientation = Quat::from_axis_angle(Vec3{u(rng), u(rng), u(rng) + 1e-3}, M_PI * u(rng));
    specs.push_back(s);
  }
  // Room for the bursts' fragments (about 40 cells a parent): the store grows by doubling, and a
  // doubling in a timed burst (a copy of every particle) would be charged to that breakage.
  sim.particles().reserve(n + 48 * k * 6);
  const std::vector<int> slots = sim.add_particles(specs);
  sim.add_fixed_wall(test::open_box(hx, hx, (nz + 2) * pitch), 1);
  sim.prepare();
  never_break(sim);
  // Relaxed by quenching: after every step each velocity and spin is set to zero, so the
  // overlaps of the lattice push the particles apart a little at a time instead of throwing them.
  const int relax = relax_steps();
  for (int s = 0; s < relax; ++s) {
    sim.step(1);
    quench(sim);
  }
  sim.step(kFreeSteps);
  never_break(sim);

  // The order in which originals break: a shuffle of the lattice.
  std::vector<int> order = slots;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  std::size_t next = 0;

  double plain_seconds = 0, burst_seconds = 0, host_seconds = 0, list_seconds = 0;
  long long plain_steps = 0, bursts = 0, broken = 0, cells = 0;
  std::int64_t plain_syncs = 0;
  int patches = 0, rebuilds = 0;
  for (auto _ : state) {
    Kokkos::fence();
    const std::int64_t syncs_before = sim.host_syncs();
    const auto p0 = Clock::now();
    sim.step(kPlainSteps);
    Kokkos::fence();
    plain_seconds += seconds_since(p0);
    plain_steps += kPlainSteps;
    plain_syncs += sim.host_syncs() - syncs_before;

    std::vector<int> chosen;
    while (static_cast<int>(chosen.size()) < k && next < order.size()) chosen.push_back(order[next++]);
    if (static_cast<int>(chosen.size()) < k) {
      state.SkipWithError("not enough unbroken originals left for another burst");
      break;
    }
    {
      Kokkos::View<int*, HostSpace> h("bench::burst_slots_host", chosen.size());
      for (std::size_t c = 0; c < chosen.size(); ++c) h(c) = chosen[c];
      auto d = Kokkos::create_mirror_view_and_copy(MemorySpace(), h);
      auto e = sim.particles().fracture_energy;
      Kokkos::parallel_for(
          "bench::burst_fracture_energy", Kokkos::RangePolicy<ExecutionSpace>(0, static_cast<int>(chosen.size())),
          KOKKOS_LAMBDA(const int c) { e(d(c)) = 0.0; });
    }
    const std::size_t log_before = sim.breakage_log().size();
    const double host_before = sim.breakage_host_seconds(), list_before = sim.list_update_seconds();
    const int patches_before = sim.list_patches(), rebuilds_before = sim.rebuilds();
    Kokkos::fence();
    const auto b0 = Clock::now();
    sim.step(1);
    Kokkos::fence();
    const double t = seconds_since(b0);
    state.SetIterationTime(t);
    burst_seconds += t;
    ++bursts;
    host_seconds += sim.breakage_host_seconds() - host_before;
    list_seconds += sim.list_update_seconds() - list_before;
    patches += sim.list_patches() - patches_before;
    rebuilds += sim.rebuilds() - rebuilds_before;
    for (std::size_t q = log_before; q < sim.breakage_log().size(); ++q) {
      const BreakageRecord& rec = sim.breakage_log()[q];
      if (!rec.cut) continue;
      ++broken;
      cells += rec.fragments + rec.fines;
    }
    never_break(sim);
  }
  if (bursts == 0) return;
  state.counters["host_ms_per_breakage"] = broken ? 1e3 * host_seconds / broken : 0.0;
  state.counters["host_ms_per_20_cells"] = cells ? 1e3 * host_seconds / cells * 20 : 0.0;
  state.counters["host_ms_per_breakage_without_lists"] = broken ? 1e3 * (host_seconds - list_seconds) / broken : 0.0;
  state.counters["step_ms_plain"] = 1e3 * plain_seconds / plain_steps;
  // Blocking host reads per plain step: a bed that can break reads the breakage queue's count
  // every step.
  state.counters["host_syncs_per_step"] = static_cast<double>(plain_syncs) / plain_steps;
  state.counters["step_ms_with_burst"] = 1e3 * burst_seconds / bursts;
  state.counters["list_ms_per_burst"] = 1e3 * list_seconds / bursts;
  state.counters["patches"] = patches;
  state.counters["rebuilds"] = rebuilds;
  state.counters["breakages_per_burst"] = static_cast<double>(broken) / bursts;
  state.counters["cells_per_breakage"] = broken ? static_cast<double>(cells) / broken : 0.0;
  state.counters["particles_after"] = sim.particles().num_alive();
  state.counters["relax_steps"] = relax;
  // The bed after the bursts: candidate pairs and touching pairs per particle.
  const int alive = sim.particles().num_alive();
  int touching = 0;
  const auto t = sim.particle_pair_arrays().touching;
  Kokkos::parallel_reduce(
      "bench::touching_pairs", Kokkos::RangePolicy<ExecutionSpace>(0, static_cast<int>(t.extent(0))),
      KOKKOS_LAMBDA(const int q, int& c) { c += t(q) ? 1 : 0; }, touching);
  const PairList pairs = sim.broad_phase().particle_pairs();
  int used = 0;
  Kokkos::parallel_reduce(
      "bench::used_pairs", Kokkos::RangePolicy<ExecutionSpace>(0, pairs.num_pairs()),
      KOKKOS_LAMBDA(const int q, int& c) { c += pairs.used(q) ? 1 : 0; }, used);
  state.counters["pairs_per_particle"] = alive ? 2.0 * used / alive : 0.0;
  state.counters["contacts_per_particle"] = alive ? 2.0 * touching / alive : 0.0;
}

/// BM_BreakageBurst/<N>/<k>: N in {1e4, 1e5}, k in {1, 10, 100, 1000}; fewer iterations for the
/// large bursts (each adds about 25 k particles to the bed).
[[maybe_unused]] const bool registered = [] {
  for (int n : {10000, 100000})
    for (int k : {1, 10, 100, 1000}) {
      const std::string name = "BM_BreakageBurst/" + std::to_string(n) + "/" + std::to_string(k);
      benchmark::RegisterBenchmark(name.c_str(), [n, k](benchmark::State& state) { breakage_burst(state, n, k); })
          ->UseManualTime()
          ->Iterations(k >= 1000 ? 2 : k >= 100 ? 3 : 5)
          ->Unit(benchmark::kMillisecond);
    }
  return true;
}();

}  // namespace

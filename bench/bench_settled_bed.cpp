// Step cost of a settled bed: BM_SettledBed/<shape>/<N>, shape in {shape1, box8, sphere}, N in
// {1000, 10000, 100000}. Each benchmark builds the lattice bed of tests/testing/Fixtures.hpp (ore
// Y = 1e7 Pa, steel walls Y = 1e9 Pa, restitution 0.3, friction 0.5, sieve size 5 mm), lets it
// fall and settle untimed, then times whole steps (broad-phase checks and rebuilds, narrow
// phase and contact law, force sums, integration) between two fences.
//
// Settling (untimed): chunks of kSettleChunk steps until the kinetic energy, after passing its
// peak, is below 5% of that peak, or until the step cap (settle_cap below; the 1e5 beds get a
// reduced cap, so they are timed while still falling: see counters ke_over_peak, settle_steps).
// Google Benchmark appends "/iterations:5/manual_time" to the names: filter on
// 'BM_SettledBed/<shape>/<N>/'. Environment: OREDEM_BENCH_SETTLE_CAP (steps) replaces the settle
// cap, OREDEM_BENCH_STEPS the timed steps per iteration; the end of each settle is printed on
// stderr. bench/reference/liggghts/ times the sphere bed in LIGGGHTS for comparison.
// Counters: particle_steps_per_s (N x timed steps / timed seconds), contacts_per_particle (twice
// the touching particle pairs over N, found after the timed region by a separate skin-0 broad
// phase and narrow phase sweep: the simulation does not expose its own contact count; wall
// contacts are not counted), particle_steps_per_s_best (the fastest iteration), load1 (the larger
// one-minute load average before and after the timed steps), settle_steps, ke_over_peak (kinetic energy after the timed steps
// over its peak during the fall), rebuilds_per_1000_steps (timed region), dt_us.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "kernels/NarrowPhase.hpp"
#include "kernels/NeighborList.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

namespace {

using namespace oredem;

constexpr int kSettleChunk = 250;        ///< steps between kinetic-energy checks while settling
constexpr double kSettledFraction = 0.05;  ///< settled: kinetic energy below this fraction of its peak
constexpr double kSieveSize = 0.005;     ///< m

/// The integer in environment variable \p name, or \p fallback when it is not set. A value that is
/// not an integer from \p min to 1e9 stops the program with a message (not a silent default).
int env_count(const char* name, int min, int fallback) {
  const char* env = std::getenv(name);
  if (env == nullptr) return fallback;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(env, &end, 10);
  if (end == env || *end != '\0' || errno != 0 || v < min || v > 1000000000L) {
    std::fprintf(stderr, "oredem-bench: %s='%s': expected an integer from %d to 1000000000\n", name, env, min);
    std::exit(2);
  }
  return static_cast<int>(v);
}

/// Step cap of the untimed settle (dt is 4 to 7 us, so 40000 steps are about 0.2 s of physical
/// time): 40000 steps for 1e3 particles (they settle in 13000 to 25000), 80000 for 1e4 (spheres
/// settle in 14000, shape1 in 23000, box8 in 32000; a cap of 20000 left the two polyhedron beds
/// still falling, with a quarter of a settled bed's contacts), 2000 for 1e5 (the fall is not
/// over: the 1e5 figures are those of a bed still compacting).
/// OREDEM_BENCH_SETTLE_CAP overrides it for every size.
int settle_cap(int n) {
  return env_count("OREDEM_BENCH_SETTLE_CAP", 0, n >= 100000 ? 2000 : n >= 10000 ? 80000 : 40000);
}

/// Timed steps per benchmark iteration: about 1e5 to 2e5 particle-steps.
/// OREDEM_BENCH_STEPS overrides it for every size (a longer timed region, e.g. to profile a
/// settled bed with `perf record -D`, the settle left out by the delay).
int steps_per_iteration(int n) {
  return env_count("OREDEM_BENCH_STEPS", 1, n >= 100000 ? 4 : n >= 10000 ? 20 : 200);
}

/// One-minute load average of the machine (Linux; -1 elsewhere): other processes on the cores
/// make the OpenMP barriers of every kernel slow, so the figures say what the load was.
double load_average() {
  std::ifstream f("/proc/loadavg");
  double load = -1;
  f >> load;
  return f ? load : -1.0;
}

double kinetic_energy(const Simulation& sim) {
  const EnergyReport e = sim.energies();
  return e.translational + e.rotational;
}

/// Touching particle pairs now (bounding-sphere candidates without skin, then the narrow phase).
long long touching_pairs(Simulation& sim) {
  ParticleStore& p = sim.particles();
  const int n = p.num_slots();
  const DeviceShapeAccessor shapes = sim.shapes().device_accessor();
  Kokkos::View<double*, MemorySpace> radius(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string("bench::radius")), n);
  auto shape = p.shape;
  auto alive = p.alive;
  Kokkos::parallel_for(
      "bench::bounding_radii", Kokkos::RangePolicy<ExecutionSpace>(0, n),
      KOKKOS_LAMBDA(const int i) { radius(i) = alive(i) ? shapes.bounding_radius(shape(i)) : -1.0; });
  BroadPhase broad(0.0);
  broad.build(p.position, radius, p.alive, Kokkos::View<Triangle*, MemorySpace>());
  const PairList list = broad.particle_pairs();
  auto x = p.position;
  auto q = p.orientation;
  long long touching = 0;
  Kokkos::parallel_reduce(
      "bench::touching_pairs", Kokkos::RangePolicy<ExecutionSpace>(0, list.num_pairs()),
      KOKKOS_LAMBDA(const int pair, long long& sum) {
        const int i = list.rows(pair), j = list.neighbors(pair);
        const ContactGeometry g = narrow_phase(shapes.view(shape(i)), x(i), q(i), shapes.view(shape(j)), x(j), q(j));
        if (g.touching) ++sum;
      },
      touching);
  return touching;
}

void settled_bed(benchmark::State& state, const std::string& shape_kind, int n) {
  const int steps = steps_per_iteration(n);  // first: a bad OREDEM_BENCH_STEPS stops before the settle
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), SimulationSettings{});
  const int shape = test::add_bed_shape(sim, shape_kind, kSieveSize);
  double hx = 0, hz = 0;
  test::lattice_bed(sim, shape, n, 42, hx, hz);
  sim.prepare();

  // Untimed settle.
  const int cap = settle_cap(n);
  double peak = 0, ke = 0;
  int settle_steps = 0;
  bool falling_off = false;
  while (settle_steps < cap) {
    sim.step(kSettleChunk);
    settle_steps += kSettleChunk;
    ke = kinetic_energy(sim);
    if (ke > peak) peak = ke;
    if (ke < peak) falling_off = true;
    if (falling_off && ke < kSettledFraction * peak) break;
  }
  const int rebuilds_before = sim.rebuilds();
  const std::int64_t syncs_before = sim.host_syncs(), late_before = sim.late_rebuilds();
  // On stderr, so that a profiler's delay (perf record -D) can be set to leave the settle out.
  std::fprintf(stderr, "%s/%d: settled after %d steps; timed steps start\n", shape_kind.c_str(), n, settle_steps);

  // Timed: whole steps between fences.
  double seconds = 0, fastest = 0;
  long long timed_steps = 0;
  const double load_before = load_average();
  for (auto _ : state) {
    Kokkos::Profiling::pushRegion("bench::timed_steps");
    Kokkos::fence();
    Kokkos::Timer timer;
    sim.step(steps);
    Kokkos::fence();
    const double t = timer.seconds();
    Kokkos::Profiling::popRegion();
    seconds += t;
    fastest = timed_steps == 0 ? t : std::fmin(fastest, t);
    timed_steps += steps;
    state.SetIterationTime(t);
  }

  state.counters["particle_steps_per_s"] = static_cast<double>(n) * static_cast<double>(timed_steps) / seconds;
  state.counters["particle_steps_per_s_best"] = static_cast<double>(n) * steps / fastest;  // fastest iteration
  state.counters["load1"] = std::fmax(load_before, load_average());
  state.counters["contacts_per_particle"] = 2.0 * static_cast<double>(touching_pairs(sim)) / n;
  state.counters["settle_steps"] = settle_steps;
  state.counters["ke_over_peak"] = peak > 0 ? kinetic_energy(sim) / peak : 0.0;
  state.counters["rebuilds_per_1000_steps"] = 1000.0 * (sim.rebuilds() - rebuilds_before) / static_cast<double>(timed_steps);
  state.counters["dt_us"] = 1e6 * sim.timestep();
  // Blocking reads of device results by the host per step (target under 0.1), and the lists'
  // checks that found the lists outrun between two checks (0 when the look-ahead held).
  state.counters["host_syncs_per_step"] = static_cast<double>(sim.host_syncs() - syncs_before) / static_cast<double>(timed_steps);
  state.counters["late_rebuilds"] = static_cast<double>(sim.late_rebuilds() - late_before);
}

/// Registers every shape and size with the exact names BM_SettledBed/<shape>/<N>. The
/// iteration count is fixed so that each benchmark builds and settles its bed once.
bool register_settled_beds() {
  for (const char* shape : {"shape1", "box8", "sphere"}) {
    for (int n : {1000, 10000, 100000}) {
      const std::string name = std::string("BM_SettledBed/") + shape + "/" + std::to_string(n);
      const std::string kind = shape;
      benchmark::RegisterBenchmark(name.c_str(), [kind, n](benchmark::State& state) { settled_bed(state, kind, n); })
          ->UseManualTime()
          ->Iterations(5)
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}

const bool registered = register_settled_beds();

}  // namespace

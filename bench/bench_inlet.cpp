// Cost of feed and discharge.
//
// BM_Inlet/<count>/<fill %>: one insertion of <count> spheres (sieve size 5 mm, material 0 of
// tests/testing/Fixtures.hpp) by a box inlet of 0.1 m a side inside an open box, into an empty
// region (fill 0) or one that random sequential placement has already filled with spheres to
// <fill %> of the 38 % it can reach (untimed, by a first inlet). Timed: one insertion
// (Simulation::feed_inlet and the lists' patch, as the stage runs them: the obstacles
// gathered on the device and copied, the host placement, the insertion, the patch). Counters: seconds_per_1000 (time per 1000
// particles placed), placed.
//
// BM_FeedSteady/<N>: the steady cost of an inlet plus an outlet in a run of N spheres: a lattice
// bed falling into an open box, with an outlet below the floor that nothing reaches and a box
// inlet above the bed feeding 200 particles/s. Timed (manual): the stages `sinks` and `sources`
// of each of 200 steps (called as the step calls them); counter step_seconds is the whole step's
// time over the same steps, and fraction the one over the other (target: at most 0.05).
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>

#include <chrono>
#include <cmath>

#include "core/FeedComposition.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

namespace {

using namespace oredem;
using Clock = std::chrono::steady_clock;

constexpr double kSize = 0.005;  ///< m

/// A box inlet of spheres of size kSize feeding \p count particles at once at time 0 (its
/// schedule starts at -1 s at count/s).
Inlet box_inlet(const std::string& name, const Vec3& lo, const Vec3& hi, double count, std::uint64_t seed) {
  const FeedSizeDistribution sizes = FeedSizeDistribution::from_size_classes({{0.95 * kSize, 1.05 * kSize, 1.0}});
  FeedComposition composition(sizes, {{"ore", 0, 2930, 1.0}}, {{"sphere", 0, M_PI / 6, 1.0}});
  Inlet in{name, {}, {}, composition, {FeedPrototype{true, {}}}, {}, 0, true, seed, 0};
  in.geometry.kind = InletArea::box;
  in.geometry.box_min = lo;
  in.geometry.box_max = hi;
  in.schedule.by_count = true;
  in.schedule.rate = count;
  in.schedule.start_time = -1;
  in.schedule.total = count;
  in.schedule.interval = 1e9;  // once
  return in;
}

void BM_Inlet(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const double fill = 0.01 * static_cast<double>(state.range(1));
  const Vec3 lo{-0.05, -0.05, 0.01}, hi{0.05, 0.05, 0.11};
  const double sphere = M_PI / 6 * kSize * kSize * kSize;
  const int prefill = static_cast<int>(fill * 0.38 * 1e-3 / sphere);
  double seconds = 0;
  long long placed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), SimulationSettings{});
    sim.add_fixed_wall(test::open_box(0.06, 0.06, 0.12), 1);
    if (prefill > 0) sim.add_inlet(box_inlet("prefill", lo, hi, prefill, 7));
    sim.add_inlet(box_inlet("timed", lo, hi, count, 11));
    sim.prepare();
    if (prefill > 0) sim.build_lists(sim.feed_inlet(0));
    Kokkos::fence();
    state.ResumeTiming();
    const auto start = Clock::now();
    sim.build_lists(sim.feed_inlet(sim.num_inlets() - 1));  // what the stage does for one inlet
    Kokkos::fence();
    seconds += std::chrono::duration<double>(Clock::now() - start).count();
    placed += sim.inlet_progress(sim.num_inlets() - 1).fed_count;
  }
  state.counters["placed"] = static_cast<double>(placed) / state.iterations();
  state.counters["seconds_per_1000"] = 1000 * seconds / std::max<long long>(1, placed);
}
BENCHMARK(BM_Inlet)->Args({1000, 0})->Args({1000, 50})->Args({10000, 0})->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_FeedSteady(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), SimulationSettings{});
  const int shape = sim.shapes().add_sphere(0.5 * kSize);
  double hx = 0, hz = 0;
  test::lattice_bed(sim, shape, n, 3, hx, hz);
  Inlet in = box_inlet("feed", {-0.5 * hx, -0.5 * hx, hz + 0.01}, {0.5 * hx, 0.5 * hx, hz + 0.03}, 1e9, 5);
  in.schedule.rate = 200;
  in.schedule.start_time = 0;
  in.schedule.interval = 0;
  sim.add_inlet(in);
  OutletGeometry below;
  below.kind = OutletRegion::half_space;
  below.point = {0, 0, -0.05};
  below.normal = {0, 0, -1};
  sim.add_outlet("below", below);
  sim.prepare();
  sim.step(500);  // the inlet's first insertions, the bed falling
  double feed = 0, step = 0;
  for (auto _ : state) {
    for (int k = 0; k < 200; ++k) {
      const auto t0 = Clock::now();
      sim.update_lists();
      sim.compute_forces();
      sim.trigger_breakage();
      sim.integrate();
      sim.update_walls();
      sim.advance_clock();
      sim.break_particles();
      Kokkos::fence();
      const auto t1 = Clock::now();
      sim.discharge_particles();
      sim.feed_particles();
      Kokkos::fence();
      const auto t2 = Clock::now();
      feed += std::chrono::duration<double>(t2 - t1).count();
      step += std::chrono::duration<double>(t2 - t0).count();
    }
    state.SetIterationTime(feed);
  }
  state.counters["step_seconds"] = step / (200.0 * state.iterations());
  state.counters["feed_seconds"] = feed / (200.0 * state.iterations());
  state.counters["fraction"] = feed / step;
  state.counters["particles"] = sim.particles().num_alive();
}
BENCHMARK(BM_FeedSteady)->Arg(10000)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

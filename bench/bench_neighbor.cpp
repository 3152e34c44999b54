// Broad-phase build time per particle (kernels/NeighborList.hpp): 1e4 and 1e5 particles,
// monodisperse and 25:1 polydisperse (log-uniform radii), packing fraction 0.5 by sphere volume.
#include <benchmark/benchmark.h>

#include <Kokkos_Core.hpp>

#include <cmath>
#include <random>
#include <string>

#include "kernels/NeighborList.hpp"

namespace {

using namespace oredem;

struct BenchScene {
  Kokkos::View<Vec3*, MemorySpace> x;
  Kokkos::View<double*, MemorySpace> r;
  Kokkos::View<Triangle*, MemorySpace> triangles;
  double skin = 0;
};

BenchScene make_scene(int n, double ratio) {
  std::mt19937_64 rng(12345u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BenchScene s;
  s.x = Kokkos::View<Vec3*, MemorySpace>("bench::x", n);
  s.r = Kokkos::View<double*, MemorySpace>("bench::r", n);
  auto xh = Kokkos::create_mirror_view(s.x);
  auto rh = Kokkos::create_mirror_view(s.r);
  const double r_min = 1e-3;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    rh(i) = r_min * std::pow(ratio, u(rng));
    volume += 4.0 / 3.0 * math::pi * rh(i) * rh(i) * rh(i);
  }
  const double side = std::cbrt(volume / 0.5);
  for (int i = 0; i < n; ++i) xh(i) = Vec3{side * u(rng), side * u(rng), side * u(rng)};
  Kokkos::deep_copy(s.x, xh);
  Kokkos::deep_copy(s.r, rh);
  s.skin = 0.2 * r_min;
  return s;
}

void BM_NeighborBuild(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double ratio = static_cast<double>(state.range(1));
  const BenchScene s = make_scene(n, ratio);
  BroadPhase broad(s.skin);
  broad.build(s.x, s.r, Kokkos::View<int*, MemorySpace>(), s.triangles);  // warm-up: capacity settles
  double total = 0;
  for (auto _ : state) {
    Kokkos::fence();
    Kokkos::Timer timer;
    broad.build(s.x, s.r, Kokkos::View<int*, MemorySpace>(), s.triangles);
    Kokkos::fence();
    const double t = timer.seconds();
    total += t;
    state.SetIterationTime(t);
  }
  state.counters["particles_per_s"] = benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ns_per_particle"] = 1e9 * total / (static_cast<double>(state.iterations()) * n);
  state.counters["pairs_per_particle"] = static_cast<double>(broad.particle_pairs().num_pairs()) / n;
  state.counters["candidates_per_particle"] = static_cast<double>(broad.stats().particle_candidates) / n;
  state.counters["levels"] = broad.stats().particle_levels;
}

}  // namespace

BENCHMARK(BM_NeighborBuild)
    ->ArgNames({"n", "ratio"})
    ->Args({10000, 1})
    ->Args({10000, 25})
    ->Args({100000, 1})
    ->Args({100000, 25})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

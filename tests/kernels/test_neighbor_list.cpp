// Broad phase (kernels/NeighborList.hpp) against O(N^2) brute force on the host.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kernels/NeighborList.hpp"
#include "tests/kernels/test_broad_phase_scene.hpp"

using namespace oredem;
using namespace oredem::test;

namespace {

/// n particles, radii log-uniform over [r_min, ratio * r_min] (or, with \p big_fraction > 0,
/// that fraction of radius ratio * r_min among fines of r_min), uniform in a cube sized so that
/// the spheres fill \p fraction of it (overlaps allowed); some dead slots (alive 0, radius 0 or
/// negative); random triangles of many sizes plus two faces of the cube and a degenerate one.
Scene random_scene(int n, double ratio, double fraction, unsigned seed, int num_triangles = 0, double big_fraction = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const double r_min = 1e-3;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    const double r = big_fraction > 0 ? (u(rng) < big_fraction ? ratio * r_min : r_min) : r_min * std::pow(ratio, u(rng));
    s.r.push_back(r);
    volume += 4.0 / 3.0 * math::pi * r * r * r;
  }
  const double side = std::cbrt(volume / fraction);
  for (int i = 0; i < n; ++i) s.x.push_back({side * u(rng), side * u(rng), side * u(rng)});
  s.alive.assign(n, 1);
  for (int i = 0; i < n; ++i) {
    const double d = u(rng);
    if (d < 0.06) s.alive[i] = 0;
    else if (d < 0.08) s.r[i] = 0.0;
    else if (d < 0.09) s.r[i] = -1.0;
  }
  s.skin = 0.2 * r_min;
  for (int t = 0; t < num_triangles; ++t) {
    const Vec3 c{side * u(rng), side * u(rng), side * u(rng)};
    const double size = r_min * std::pow(200.0, u(rng)) * 0.2;  // 0.2 r_min .. 40 r_min
    auto corner = [&] { return c + size * Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}; };
    const Vec3 a = corner(), b = corner(), cc = corner();
    s.tris.push_back(make_triangle(a, b, cc));
  }
  if (num_triangles > 0) {  // two faces of the cube, and a degenerate (collinear) triangle
    const Vec3 o{0, 0, 0}, ex{side, 0, 0}, ey{0, side, 0}, exy{side, side, 0};
    s.tris.push_back(make_triangle(o, ex, exy));
    s.tris.push_back(make_triangle(o, exy, ey));
    s.tris.push_back(make_triangle(Vec3{0, 0, 0.5 * side}, Vec3{side, side, 0.5 * side}, Vec3{0.5 * side, 0.5 * side, 0.5 * side}));
  }
  return s;
}

/// Checks every list of \p bp against brute force for the scene.
void check_against_brute_force(const Scene& s, const BroadPhase& bp) {
  const int n = static_cast<int>(s.x.size());
  const int nt = static_cast<int>(s.tris.size());
  // Half list and particle-triangle list equal to brute force; the full list and the triangle
  // side as the invariants require (both sides of the half list with the pair index of each
  // entry; the transpose with the entry index), rows sorted.
  const auto half = half_rows(bp);
  REQUIRE(static_cast<int>(half.size()) == n);
  CHECK(half == brute_pairs(s));
  CHECK(triangle_rows(bp) == brute_triangles(s));
  REQUIRE(bp.triangle_particles().num_rows() == nt);
  check_invariants(bp);
}

long long total_pairs(const std::vector<std::vector<int>>& rows) {
  long long c = 0;
  for (const auto& r : rows) c += static_cast<long long>(r.size());
  return c;
}

}  // namespace

TEST_CASE("broad phase equals brute force on polydisperse sets (25:1) with dead slots", "[kernels][neighbor]") {
  struct Case {
    const char* name;
    int n;
    double ratio, fraction;
    unsigned seed;
    double big_fraction;
  };
  const Case cases[] = {{"dense poly", 3000, 25.0, 0.6, 1u, 0.0},
                        {"sparse poly", 3000, 25.0, 0.01, 2u, 0.0},
                        {"dense mono", 2000, 1.0, 0.5, 3u, 0.0},
                        {"medium poly", 2500, 25.0, 0.2, 4u, 0.0},
                        {"few big among many fines", 4000, 25.0, 0.5, 5u, 0.002}};
  for (const Case& c : cases) {
    SECTION(c.name) {
      const Scene s = random_scene(c.n, c.ratio, c.fraction, c.seed, 300, c.big_fraction);
      const DeviceScene d(s);
      BroadPhase bp(s.skin);
      bp.build(d.x, d.r, d.alive, d.tris);
      check_against_brute_force(s, bp);
      const long long pairs = total_pairs(brute_pairs(s));
      const long long wall_pairs = total_pairs(brute_triangles(s));
      INFO("pairs " << pairs << ", particle-triangle pairs " << wall_pairs);
      CHECK(pairs > 0);
      CHECK(wall_pairs > 0);
      CHECK(bp.stats().alive > 0);
      CHECK(bp.stats().particle_levels == (c.ratio > 1 ? 6 : 1));
    }
  }
}

TEST_CASE("broad phase: a big particle in a shell of fines (long rows, heapsort path)", "[kernels][neighbor]") {
  std::mt19937_64 rng(31u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const double r_min = 1e-3, big = 25 * r_min;
  s.skin = 0.2 * r_min;
  s.x.push_back({0, 0, 0});
  s.r.push_back(big);
  while (s.x.size() < 2500) {
    const Vec3 p{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    const double d = norm(p);
    if (d > 0.5 || d == 0) continue;
    s.x.push_back((big + 0.5 * r_min + 4 * r_min * u(rng)) / d * p);
    s.r.push_back(r_min * (1 + 0.2 * u(rng)));
  }
  s.alive.assign(s.x.size(), 1);
  // A wall mesh around it: a coarse box face and a fine strip of small triangles.
  const double a = big + 2 * r_min;
  s.tris.push_back(make_triangle({-a, -a, -a}, {a, -a, -a}, {a, a, -a}));
  for (int k = 0; k < 100; ++k) {
    const double x0 = -a + 2 * a * k / 100.0, x1 = -a + 2 * a * (k + 1) / 100.0;
    s.tris.push_back(make_triangle({x0, -r_min, big + 1.5 * r_min}, {x1, -r_min, big + 1.5 * r_min}, {x1, r_min, big + 1.5 * r_min}));
  }
  const DeviceScene d(s);
  BroadPhase bp(s.skin);
  bp.build(d.x, d.r, d.alive, d.tris);
  check_against_brute_force(s, bp);
  CHECK(host_rows(bp.particle_full()).neighbors[0].size() > 200);      // the big particle's row
  CHECK(host_rows(bp.triangle_particles()).neighbors[0].size() > 24);  // the coarse face's particles
}

TEST_CASE("broad phase without an alive view and without triangles", "[kernels][neighbor]") {
  Scene s = random_scene(1500, 25.0, 0.3, 7u, 0);
  s.alive.assign(s.x.size(), 1);  // radius <= 0 still marks dead slots
  const DeviceScene d(s);
  BroadPhase bp(s.skin);
  bp.build(d.x, d.r, Kokkos::View<int*, MemorySpace>(), d.tris);
  check_against_brute_force(s, bp);
  CHECK(bp.wall_pairs().num_pairs() == 0);
  CHECK(bp.triangle_particles().num_rows() == 0);

  SECTION("an empty set gives empty lists") {
    const Scene e;
    const DeviceScene de(e);
    BroadPhase empty(1e-3);
    empty.build(de.x, de.r, de.alive, de.tris);
    CHECK(empty.particle_full().num_rows() == 0);
    CHECK(empty.particle_pairs().num_pairs() == 0);
  }
}

TEST_CASE("broad phase refill path: capacity 1 overflows, the lists are still exact", "[kernels][neighbor]") {
  const Scene s = random_scene(2000, 25.0, 0.4, 11u, 200);
  const DeviceScene d(s);
  BroadPhase bp(s.skin, 1);
  REQUIRE(bp.capacity() == 1);
  bp.build(d.x, d.r, d.alive, d.tris);
  CHECK(bp.stats().refills > 0);
  CHECK(bp.capacity() > 1);
  check_against_brute_force(s, bp);
  // The grown capacity fits the next build of the same state: no refill, same lists.
  const auto first = to_vector(bp.particle_pairs().neighbors);
  bp.build(d.x, d.r, d.alive, d.tris);
  CHECK(bp.stats().refills == 0);
  CHECK(to_vector(bp.particle_pairs().neighbors) == first);
  check_against_brute_force(s, bp);
  // Forcing it again with set_capacity.
  bp.set_capacity(1);
  bp.build(d.x, d.r, d.alive, d.tris);
  CHECK(bp.stats().refills > 0);
  check_against_brute_force(s, bp);
}

TEST_CASE("broad phase rebuild criterion (Verlet skin)", "[kernels][neighbor]") {
  Scene s = random_scene(800, 25.0, 0.2, 21u, 50);
  const double skin = s.skin;
  const int i = [&] {
    for (int k = 0; k < static_cast<int>(s.x.size()); ++k)
      if (live(s, k)) return k;
    return -1;
  }();
  const int dead = [&] {
    for (int k = 0; k < static_cast<int>(s.x.size()); ++k)
      if (s.alive[k] == 0 && s.r[k] > 0) return k;
    return -1;
  }();
  REQUIRE(i >= 0);
  REQUIRE(dead >= 0);
  BroadPhase bp(skin);
  {
    const DeviceScene d(s);
    CHECK(bp.needs_rebuild(d.x, d.r, d.alive, d.tris));  // nothing built yet
    bp.build(d.x, d.r, d.alive, d.tris);
    CHECK_FALSE(bp.needs_rebuild(d.x, d.r, d.alive, d.tris));
  }
  auto check = [&](const Scene& changed) {
    const DeviceScene d(changed);
    return bp.needs_rebuild(d.x, d.r, d.alive, d.tris);
  };
  const Vec3 dir = normalized(Vec3{1, 2, -2});
  Scene m = s;
  // Every particle moves a little less than skin/2 (the last one in index order too, so the
  // Max reduction must see all threads' values).
  for (auto& x : m.x) x += 0.49 * skin * dir;
  CHECK_FALSE(check(m));
  m = s;
  m.x.back() += 0.51 * skin * dir;
  if (live(s, static_cast<int>(s.x.size()) - 1)) CHECK(check(m));
  m = s;
  m.x[i] += 0.51 * skin * dir;
  CHECK(check(m));
  m = s;
  m.x[dead] += 100.0 * skin * dir;  // a dead slot may move anywhere
  CHECK_FALSE(check(m));
  m = s;
  m.r[i] *= 1.01;  // a radius changed
  CHECK(check(m));
  m = s;
  m.alive[i] = 0;  // a particle died
  CHECK(check(m));
  m = s;
  m.alive[dead] = 1;  // a slot came alive
  CHECK(check(m));
  m = s;
  m.x.push_back(Vec3{});  // the count changed
  m.r.push_back(1e-3);
  m.alive.push_back(1);
  CHECK(check(m));
  m = s;
  for (auto& t : m.tris) {  // walls move rigidly by less than skin/2
    t.a += 0.49 * skin * dir;
    t.b += 0.49 * skin * dir;
    t.c += 0.49 * skin * dir;
  }
  CHECK_FALSE(check(m));
  m = s;
  m.tris[3].b += 0.51 * skin * dir;  // one wall vertex moves more
  CHECK(check(m));
}

TEST_CASE("broad phase scaling: candidates per particle stay bounded as N grows", "[kernels][neighbor]") {
  // Same packing fraction, 8 times more particles: the grid entries looked at per live particle
  // (an internal counter, not a time) must not grow with N, for mono- and polydisperse sets.
  struct Mix {
    double ratio, big_fraction;
  };
  for (const Mix mix : {Mix{1.0, 0.0}, Mix{25.0, 0.0}, Mix{25.0, 0.002}}) {
    const double ratio = mix.ratio;
    double per_particle[2] = {0, 0};
    const int sizes[2] = {2000, 16000};
    for (int k = 0; k < 2; ++k) {
      const Scene s = random_scene(sizes[k], ratio, 0.3, 100u + k, 0, mix.big_fraction);
      const DeviceScene d(s);
      BroadPhase bp(s.skin);
      bp.build(d.x, d.r, d.alive, d.tris);
      per_particle[k] = static_cast<double>(bp.stats().particle_candidates) / bp.stats().alive;
    }
    INFO("ratio " << ratio << ", big fraction " << mix.big_fraction << ": candidates per particle " << per_particle[0] << " at 2000, " << per_particle[1]
                  << " at 16000");
    CHECK(per_particle[1] < 1.25 * per_particle[0]);
    CHECK(per_particle[1] < (ratio > 1 ? 400.0 : 150.0));
  }
}

TEST_CASE("broad phase lists drive a deterministic per-particle sum on the device", "[kernels][neighbor]") {
  // The documented pattern: one value per pair slot, then each particle sums its pairs in the
  // fixed order of its full row; compared with the same sum on the host.
  const Scene s = random_scene(2000, 25.0, 0.5, 41u, 100);
  const DeviceScene d(s);
  BroadPhase bp(s.skin);
  bp.build(d.x, d.r, d.alive, d.tris);
  const PairList half = bp.particle_pairs();
  const PairIncidenceList full = bp.particle_full();
  const PairIncidenceList wall = bp.particle_triangles();
  const PairIncidenceList wall_side = bp.triangle_particles();
  const int n = full.num_rows();
  const int nt = wall_side.num_rows();
  Kokkos::View<Vec3*, MemorySpace> pair_force("pair_force", half.num_pairs());
  Kokkos::parallel_for(
      "test::pair_forces", Kokkos::RangePolicy<ExecutionSpace>(0, half.num_pairs()), KOKKOS_LAMBDA(const int p) {
        if (!half.used(p)) return;
        const int i = half.rows(p), j = half.neighbors(p);
        // A value whose sum depends on the order (z) but with no room for contraction into
        // FMAs, so host and device (also CUDA) agree bitwise.
        pair_force(p) = Vec3{static_cast<double>(i), static_cast<double>(j), 1.0 / (1.0 + i + j)};
      });
  Kokkos::View<Vec3*, MemorySpace> force("force", n);
  Kokkos::View<double*, MemorySpace> wall_load("wall_load", nt);
  Kokkos::parallel_for(
      "test::sum_forces", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int i) {
        Vec3 f{};
        for (int m = 0; m < full.num_neighbors(i); ++m) {
          const int j = full.neighbor(i, m);
          f += (i < j ? 1.0 : -1.0) * pair_force(full.pair_index(i, m));
        }
        force(i) = f;
      });
  Kokkos::parallel_for(
      "test::sum_wall", Kokkos::RangePolicy<ExecutionSpace>(0, nt), KOKKOS_LAMBDA(const int t) {
        double load = 0;
        for (int m = 0; m < wall_side.num_neighbors(t); ++m) {
          const int i = wall_side.neighbor(t, m);
          const int e = wall.find(i, t);  // t's entry in the particle's row: the same pair
          load += e >= 0 && wall.pairs(e) == wall_side.pair_index(t, m) ? 1.0 + 1e-3 * (i + (e - wall.begin(i)) % 7) : 1e9;
        }
        wall_load(t) = load;
      });
  auto force_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), force);
  auto load_h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wall_load);
  // Host: the same sums, pairs in ascending neighbour order, from brute force.
  const auto pairs = brute_pairs(s);
  std::vector<std::vector<int>> nb(n);
  for (int i = 0; i < n; ++i)
    for (int j : pairs[i]) {
      nb[i].push_back(j);
      nb[j].push_back(i);
    }
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    std::sort(nb[i].begin(), nb[i].end());
    Vec3 f{};
    for (int j : nb[i]) {
      const int a = std::min(i, j), b = std::max(i, j);
      const Vec3 fa{static_cast<double>(a), static_cast<double>(b), 1.0 / (1.0 + a + b)};
      f += (i < j ? 1.0 : -1.0) * fa;
    }
    if (!(f.x == force_h(i).x && f.y == force_h(i).y && f.z == force_h(i).z)) ++mismatches;
  }
  CHECK(mismatches == 0);
  // Wall side: pair p of triangle t's m-th particle i is the pair of i's entry for t, its m-th.
  const auto tri_rows = brute_triangles(s);
  std::vector<double> load(nt, 0.0);
  for (int i = 0; i < n; ++i)
    for (size_t m = 0; m < tri_rows[i].size(); ++m) {
      const int t = tri_rows[i][m];
      load[t] += 1.0 + 1e-3 * (i + static_cast<int>(m) % 7);
    }
  int wall_mismatches = 0;
  for (int t = 0; t < nt; ++t)
    if (load[t] != load_h(t)) ++wall_mismatches;
  CHECK(wall_mismatches == 0);
}

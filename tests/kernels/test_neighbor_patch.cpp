// BroadPhase::patch (kernels/NeighborList.hpp): fragments inserted into the lists instead of a
// rebuild. Checked against O(N^2) brute force on the reference state (the untouched particles at
// the positions of the last build, the changed slots at their current ones), against a build
// over that state (the same arrays), and against the contact guarantee: while needs_rebuild() is
// false, no pair of touching bounding spheres (nor sphere-triangle) is missing.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kernels/NeighborList.hpp"
#include "tests/kernels/test_broad_phase_scene.hpp"

using namespace oredem;
using namespace oredem::test;

namespace {

/// n particles, radii r_min 25^(u^3) (u uniform: from r_min to 25 r_min, most of them small, so
/// that new particles meet particles of every level), in a cube filled to \p fraction, a few dead
/// slots; random triangles of many sizes and two faces of the cube.
Scene random_scene(int n, double fraction, unsigned seed, int num_triangles) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const double r_min = 1e-3;
  double volume = 0;
  for (int i = 0; i < n; ++i) {
    const double r = r_min * std::pow(25.0, std::pow(u(rng), 3));
    s.r.push_back(r);
    volume += 4.0 / 3.0 * math::pi * r * r * r;
  }
  const double side = std::cbrt(volume / fraction);
  for (int i = 0; i < n; ++i) s.x.push_back({side * u(rng), side * u(rng), side * u(rng)});
  s.alive.assign(n, 1);
  for (int i = 0; i < n; ++i)
    if (u(rng) < 0.05) s.alive[i] = 0;
  s.skin = 0.2 * r_min;
  for (int t = 0; t < num_triangles; ++t) {
    const Vec3 c{side * u(rng), side * u(rng), side * u(rng)};
    const double size = r_min * std::pow(200.0, u(rng)) * 0.2;
    auto corner = [&] { return c + size * Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5}; };
    const Vec3 a = corner(), b = corner(), cc = corner();
    s.tris.push_back(make_triangle(a, b, cc));
  }
  const Vec3 o{0, 0, 0}, ex{side, 0, 0}, ey{0, side, 0}, exy{side, side, 0};
  s.tris.push_back(make_triangle(o, ex, exy));
  s.tris.push_back(make_triangle(o, exy, ey));
  return s;
}

/// Pairs of \p expected missing from \p got (rows of the same length or \p got shorter).
long long missing(const Rows& expected, const Rows& got) {
  long long m = 0;
  for (size_t i = 0; i < expected.size(); ++i)
    for (int j : expected[i])
      if (i >= got.size() || !std::binary_search(got[i].begin(), got[i].end(), j)) ++m;
  return m;
}

/// Breaks \p count live particles of \p now (chosen at random, radius 2 r_min to \p max_parent_radius:
/// the fragments of the biggest ones scan so many fine cells that the patch gives way to a build):
/// each becomes 1 to 20 fragments inside its sphere, radii 0.03 to 0.5 of the parent's (so some
/// are smaller than the smallest particle of the last build); the first fragment takes the
/// parent's slot, the others the lowest dead slots, then new slots at the end, as the particle
/// store does. Returns the changed slots.
std::vector<int> break_some(Scene& now, int count, std::mt19937_64& rng, double max_parent_radius = 8e-3) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = static_cast<int>(now.x.size());
  std::vector<int> parents;
  std::set<int> chosen;
  while (static_cast<int>(parents.size()) < count) {
    const int i = static_cast<int>(u(rng) * n);
    if (i >= n || !live(now, i) || chosen.count(i) || now.r[i] > max_parent_radius || now.r[i] < 2e-3) continue;
    chosen.insert(i);
    parents.push_back(i);
  }
  std::vector<int> free_slots;  // dead slots, lowest first, then the parents'
  for (int i = 0; i < n; ++i)
    if (!live(now, i) && now.r[i] > 0) free_slots.push_back(i);
  std::vector<int> changed;
  for (int p : parents) {
    const Vec3 xp = now.x[p];
    const double rp = now.r[p];
    now.alive[p] = 0;
    changed.push_back(p);
    const int fragments = 1 + static_cast<int>(u(rng) * 20);
    for (int f = 0; f < fragments; ++f) {
      const double rf = rp * (0.03 + 0.47 * u(rng));
      Vec3 d;
      do d = Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      while (norm(d) > 0.5);
      const Vec3 xf = xp + 2.0 * (rp - rf) * d;
      int slot;
      if (f == 0) {
        slot = p;
      } else if (!free_slots.empty()) {
        slot = free_slots.front();
        free_slots.erase(free_slots.begin());
      } else {
        slot = static_cast<int>(now.x.size());
        now.x.emplace_back();
        now.r.push_back(0);
        now.alive.push_back(0);
      }
      now.x[slot] = xf;
      now.r[slot] = rf;
      now.alive[slot] = 1;
      changed.push_back(slot);
    }
  }
  return changed;
}

/// The reference state of a patched broad phase: \p ref for the untouched slots, \p now for the
/// changed ones (and for the slots beyond the reference's); \p ref's triangles.
Scene reference_state(const Scene& ref, const Scene& now, const std::vector<int>& changed) {
  Scene r = now;
  r.tris = ref.tris;
  const std::set<int> c(changed.begin(), changed.end());
  for (size_t i = 0; i < ref.x.size() && i < now.x.size(); ++i)
    if (!c.count(static_cast<int>(i))) r.x[i] = ref.x[i];
  return r;
}

/// Moves every particle of \p s by a random vector of length < \p max_move, every triangle by one
/// rigid move of length \p wall_move.
Scene jiggled(const Scene& s, double max_move, double wall_move, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene m = s;
  for (auto& x : m.x) {
    Vec3 d;
    do d = Vec3{2 * u(rng) - 1, 2 * u(rng) - 1, 2 * u(rng) - 1};
    while (norm(d) > 1 || norm(d) == 0);
    x += (max_move * u(rng)) * normalized(d);
  }
  const Vec3 w = wall_move * normalized(Vec3{1, -2, 0.5});
  for (auto& t : m.tris) {
    t.a += w;
    t.b += w;
    t.c += w;
  }
  return m;
}

/// Pairs and particle-triangle pairs whose bounding spheres touch in \p s (contacts that the
/// lists must hold).
std::pair<Rows, Rows> touching(const Scene& s) {
  Scene t = s;
  t.skin = 0;
  return {brute_pairs(t), brute_triangles(t)};
}

}  // namespace

TEST_CASE("broad phase patch: fragments inserted into the lists equal a build over the reference state",
          "[kernels][neighbor][patch]") {
  Scene ref = random_scene(3000, 0.5, 71u, 200);
  std::mt19937_64 rng(9);
  BroadPhase bp(ref.skin);
  {
    const DeviceScene d(ref);
    bp.build(d.x, d.r, d.alive, d.tris);
  }
  // The particles and walls move within the skin (no rebuild due), then 40 particles break.
  Scene now = jiggled(ref, 0.45 * ref.skin, 0.3 * ref.skin, rng);
  const std::vector<int> changed = break_some(now, 60, rng);
  REQUIRE(now.x.size() > ref.x.size());  // some fragments beyond the last build's slots
  const Scene expected_state = reference_state(ref, now, changed);

  // The lists as they were miss pairs of the new state: the comparison below can fail.
  CHECK(missing(brute_pairs(expected_state), half_rows(bp)) > 0);

  {
    const DeviceScene d(now);
    REQUIRE(bp.patch(d.x, d.r, d.alive, d.tris, changed));
    CHECK_FALSE(bp.needs_rebuild(d.x, d.r, d.alive, d.tris));
  }
  CHECK(bp.patches_since_build() == 1);
  CHECK(bp.inserted_since_build() > 40);
  const Rows expected = brute_pairs(expected_state);
  CHECK(half_rows(bp) == expected);
  CHECK(triangle_rows(bp) == brute_triangles(expected_state));
  check_invariants(bp);
  // ... the same rows as a build over the reference state (the slots of the pairs may differ:
  // those that last keep theirs).
  {
    const DeviceScene d(expected_state);
    BroadPhase fresh(ref.skin);
    fresh.build(d.x, d.r, d.alive, d.tris);
    CHECK(host_rows(bp.particle_full()).neighbors == host_rows(fresh.particle_full()).neighbors);
    CHECK(host_rows(bp.particle_triangles()).neighbors == host_rows(fresh.particle_triangles()).neighbors);
    CHECK(host_rows(bp.triangle_particles()).neighbors == host_rows(fresh.triangle_particles()).neighbors);
  }

  SECTION("a second patch breaks fragments of the first and untouched particles") {
    Scene later = now;
    std::vector<int> changed2 = break_some(later, 30, rng);
    // Also one fragment of the first patch, for sure.
    const int f = changed.back();
    later.alive[f] = 0;
    changed2.push_back(f);
    std::vector<int> all = changed;
    all.insert(all.end(), changed2.begin(), changed2.end());
    // Reference: the first patch's slots at their patch-time positions, the second's now.
    Scene state2 = reference_state(ref, later, all);
    const std::set<int> second(changed2.begin(), changed2.end());
    for (int c : changed)
      if (!second.count(c)) state2.x[c] = now.x[c];
    const DeviceScene d(later);
    REQUIRE(bp.patch(d.x, d.r, d.alive, d.tris, changed2));
    CHECK(bp.patches_since_build() == 2);
    CHECK(half_rows(bp) == brute_pairs(state2));
    CHECK(triangle_rows(bp) == brute_triangles(state2));
    check_invariants(bp);
  }

  SECTION("while no rebuild is due, no touching pair is missing") {
    // Every particle moves from its reference by less than skin/2, walls by up to skin/2.
    int draws = 0;
    for (int k = 0; k < 6; ++k) {
      Scene moved = jiggled(expected_state, 0.499 * ref.skin, (k % 2 ? 0.499 : 0.2) * ref.skin, rng);
      const DeviceScene d(moved);
      if (bp.needs_rebuild(d.x, d.r, d.alive, d.tris)) continue;
      ++draws;
      const auto [pairs, walls] = touching(moved);
      CHECK(missing(pairs, half_rows(bp)) == 0);
      CHECK(missing(walls, triangle_rows(bp)) == 0);
    }
    CHECK(draws == 6);
    // The worst case: pairs of the reference state just inside the candidate distance pushed
    // straight at each other by 0.499 skin each now touch, and are listed.
    Scene pushed = expected_state;
    const Rows cand = brute_pairs(expected_state);
    std::vector<int> moved(pushed.x.size(), 0);
    int pushed_pairs = 0;
    for (size_t i = 0; i < cand.size(); ++i)
      for (int j : cand[i]) {
        if (moved[i] || moved[j]) continue;
        const Vec3 dij = expected_state.x[j] - expected_state.x[i];
        const double gap = norm(dij) - expected_state.r[i] - expected_state.r[j];
        if (!(gap > 0.95 * ref.skin)) continue;
        const Vec3 e = normalized(dij);
        pushed.x[i] += 0.499 * ref.skin * e;
        pushed.x[j] -= 0.499 * ref.skin * e;
        moved[i] = moved[j] = 1;
        ++pushed_pairs;
      }
    CHECK(pushed_pairs > 10);
    const DeviceScene d(pushed);
    REQUIRE_FALSE(bp.needs_rebuild(d.x, d.r, d.alive, d.tris));
    const auto [pairs, walls] = touching(pushed);
    CHECK(missing(pairs, half_rows(bp)) == 0);
    CHECK(missing(walls, triangle_rows(bp)) == 0);
  }
}

TEST_CASE("broad phase patch: refused (lists unchanged) where a build is needed", "[kernels][neighbor][patch]") {
  const Scene ref = random_scene(1500, 0.3, 72u, 50);
  std::mt19937_64 rng(3);
  BroadPhase bp(ref.skin);
  {
    const DeviceScene d(ref);
    CHECK_FALSE(bp.patch(d.x, d.r, d.alive, d.tris, {0}));  // nothing built yet
    bp.build(d.x, d.r, d.alive, d.tris);
  }
  const Rows before = half_rows(bp);
  Scene now = ref;
  const std::vector<int> changed = break_some(now, 5, rng);
  auto refused = [&](const Scene& s, const std::vector<int>& c) {
    const DeviceScene d(s);
    const bool ok = bp.patch(d.x, d.r, d.alive, d.tris, c);
    return !ok && half_rows(bp) == before && bp.patches_since_build() == 0;
  };
  SECTION("a rebuild is due: an untouched particle moved more than skin/2") {
    Scene m = now;
    int i = 0;
    while (!live(m, i) || std::find(changed.begin(), changed.end(), i) != changed.end()) ++i;
    m.x[i] += Vec3{0.51 * ref.skin, 0, 0};
    CHECK(refused(m, changed));
  }
  SECTION("a wall vertex moved more than skin/2") {
    Scene m = now;
    m.tris[2].c += Vec3{0, 0.51 * ref.skin, 0};
    CHECK(refused(m, changed));
  }
  SECTION("a slot changed that was not declared") {
    std::vector<int> c = changed;
    c.pop_back();
    CHECK(refused(now, c));
  }
  SECTION("triangles were added") {
    Scene m = now;
    m.tris.push_back(m.tris[0]);
    CHECK(refused(m, changed));
  }
  SECTION("a new particle so big that its queries of the fine levels cost more than a build") {
    Scene m = now;
    const int c = changed.back();
    m.r[c] = 400 * ref.r[0];
    CHECK(refused(m, changed));
  }
  SECTION("the declared changes are accepted, also an empty set") {
    const DeviceScene d(ref);
    CHECK(bp.patch(d.x, d.r, d.alive, d.tris, {}));
    CHECK(half_rows(bp) == before);
    const DeviceScene dn(now);
    CHECK(bp.patch(dn.x, dn.r, dn.alive, dn.tris, changed));
    CHECK(half_rows(bp) == brute_pairs(reference_state(ref, now, changed)));
  }
}

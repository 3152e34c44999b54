// Narrow phase on random convex hulls: exact brute force (separating axes over every face
// normal and edge-pair direction), dense-direction bound, separation after the push-out,
// symmetry, and a 1e5-pair sweep on the default execution space compared with the host.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kernels/NarrowPhase.hpp"
#include "test_narrow_phase_shapes.hpp"

using namespace oredem;
using test::HostShape;

namespace {

struct Pose {
  Vec3 xa, xb;
  Quat qa, qb;
};

/// B placed in a random direction from A at a distance between `lo` and `hi` times the sum of
/// the bounding radii (both scaled by `scale_b` for size ratios).
Pose random_pose(const HostShape& a, const HostShape& b, std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi), p(-10, 10);
  Pose s;
  s.xa = Vec3{p(rng), p(rng), p(rng)};
  s.qa = test::random_quat(rng);
  s.qb = test::random_quat(rng);
  s.xb = s.xa + u(rng) * (a.bounding_radius() + b.bounding_radius()) * test::random_unit(rng);
  return s;
}

/// Fibonacci sphere directions.
std::vector<Vec3> dense_directions(int n) {
  std::vector<Vec3> d;
  const double golden = math::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z);
    d.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  return d;
}

HostShape scaled(HostShape s, double k) {
  for (Vec3& v : s.vertices) v *= k;
  for (double& o : s.offsets) o *= k;
  return s;
}

}  // namespace

TEST_CASE("narrow phase: random hulls match the exact separating-axis brute force", "[narrow_phase][random]") {
  std::mt19937_64 rng(2024);
  const std::vector<Vec3> dirs = dense_directions(4000);
  struct Pair {
    HostShape a, b;
    int poses;
  };
  std::vector<Pair> pairs;
  for (int k = 0; k < 6; ++k) pairs.push_back({test::make_random_hull(8, rng), test::make_random_hull(8, rng), 300});
  for (int k = 0; k < 3; ++k) pairs.push_back({test::make_random_hull(25, rng), test::make_random_hull(25, rng), 60});
  pairs.push_back({test::make_random_hull(4, rng), test::make_random_hull(6, rng), 300});       // tetra - octa-ish
  pairs.push_back({scaled(test::make_random_hull(12, rng), 0.2), test::make_random_hull(25, rng), 200});  // 5:1
  int touching = 0, deep = 0;
  for (const Pair& pr : pairs) {
    const ConvexShapeView va = pr.a.view(), vb = pr.b.view();
    const double L = va.bounding_radius + vb.bounding_radius;
    for (int k = 0; k < pr.poses; ++k) {
      const Pose s = random_pose(pr.a, pr.b, rng, 0.05, 1.0);
      const ContactGeometry g = narrow_phase(va, s.xa, s.qa, vb, s.xb, s.qb);
      Vec3 sat_n;
      const double sat = test::sat_mtd(pr.a, s.xa, s.qa, pr.b, s.xb, s.qb, &sat_n);
      CAPTURE(k, sat, g.overlap, L);
      if (sat < -1e-9 * L) {
        CHECK_FALSE(g.touching);
        continue;
      }
      if (sat < 1e-9 * L) continue;  // within round-off of touching: either answer is right
      REQUIRE(g.touching);
      ++touching;
      if (sat > 0.2 * L) ++deep;
      CHECK(g.overlap == Approx(sat).margin(1e-9 * L));
      CHECK(std::abs(norm(g.normal) - 1) < 1e-12);
      // The reported normal realises the reported overlap.
      CHECK(test::support_overlap(pr.a, s.xa, s.qa, pr.b, s.xb, s.qb, g.normal) ==
            Approx(g.overlap).margin(1e-9 * L));
      // No dense direction gives less.
      double dense = 1e300;
      for (const Vec3& n : dirs) dense = std::min(dense, test::support_overlap(pr.a, s.xa, s.qa, pr.b, s.xb, s.qb, n));
      CHECK(g.overlap <= dense + 1e-12 * L);
      // Pushing B out by overlap + epsilon separates, by overlap - epsilon does not.
      const double eps = 1e-7 * L;
      CHECK(test::sat_mtd(pr.a, s.xa, s.qa, pr.b, s.xb + (g.overlap + eps) * g.normal, s.qb) < 0);
      CHECK(test::sat_mtd(pr.a, s.xa, s.qa, pr.b, s.xb + (g.overlap - eps) * g.normal, s.qb) > 0);
      CHECK_FALSE(narrow_phase(va, s.xa, s.qa, vb, s.xb + (g.overlap + eps) * g.normal, s.qb).touching);
      // The point lies between the surfaces: within both bodies' support slabs along the normal.
      const double ha = test::support_world(pr.a, s.xa, s.qa, g.normal);
      CHECK(dot(g.point, g.normal) == Approx(ha - 0.5 * g.overlap).margin(1e-9 * L));
    }
  }
  CHECK(touching > 1000);
  CHECK(deep > 100);
}

TEST_CASE("narrow phase: swapping A and B flips the normal only", "[narrow_phase][random]") {
  std::mt19937_64 rng(99);
  const HostShape a = test::make_random_hull(25, rng), b = test::make_random_hull(8, rng);
  int touching = 0;
  for (int k = 0; k < 2000; ++k) {
    const Pose s = random_pose(a, b, rng, 0.05, 1.0);
    const ContactGeometry g = narrow_phase(a.view(), s.xa, s.qa, b.view(), s.xb, s.qb);
    const ContactGeometry m = narrow_phase(b.view(), s.xb, s.qb, a.view(), s.xa, s.qa);
    REQUIRE(g.touching == m.touching);
    if (!g.touching) continue;
    ++touching;
    CHECK(g.overlap == m.overlap);
    CHECK(g.normal.x == -m.normal.x);
    CHECK(g.normal.y == -m.normal.y);
    CHECK(g.normal.z == -m.normal.z);
    CHECK(norm(g.point - m.point) == 0);
    CHECK(g.feature_a == m.feature_b);
    CHECK(g.feature_b == m.feature_a);
  }
  CHECK(touching > 500);
}

TEST_CASE("narrow phase: a support search climbing the edge graph finds the farthest vertex from any start",
          "[narrow_phase][random]") {
  // The climb (support_index_climb) against the scan of every vertex (support_index): the same
  // height along random directions, from every start vertex, on a box (quad faces: degree 3) and
  // random hulls of 8 to 60 vertices; and support_index_from, which climbs on shapes of
  // climb_min_vertices or more and scans where the shape is small, the adjacency missing or the
  // start out of range.
  std::mt19937_64 rng(41);
  std::vector<HostShape> shapes{test::make_box(0.5, 0.3, 0.2)};
  for (int n : {8, 25, 60}) shapes.push_back(test::make_random_hull(n, rng));
  int compared = 0, climbed = 0;
  for (const HostShape& shape : shapes) {
    const ConvexShapeView v = shape.view();
    REQUIRE(v.vertex_neighbor_offsets != nullptr);
    for (int k = 0; k < 300; ++k) {
      const Vec3 d = test::random_unit(rng);
      const int best = convex_detail::support_index(v, d);
      for (int start = 0; start < v.num_vertices; ++start) {
        const int found = convex_detail::support_index_climb(v, d, start);
        CAPTURE(v.num_vertices, k, start);
        CHECK(dot(v.vertices[found], d) == dot(v.vertices[best], d));
        ++compared;
        if (found != start) ++climbed;
        const int from = convex_detail::support_index_from(v, d, start);
        CHECK(dot(v.vertices[from], d) == dot(v.vertices[best], d));
        if (v.num_vertices < convex_detail::climb_min_vertices) CHECK(from == best);
      }
    }
    ConvexShapeView bare = v;
    bare.vertex_neighbor_offsets = nullptr;
    const Vec3 d = test::random_unit(rng);
    CHECK(convex_detail::support_index_from(bare, d, 1) == convex_detail::support_index(v, d));
    CHECK(convex_detail::support_index_from(v, d, v.num_vertices) == convex_detail::support_index(v, d));
    CHECK(convex_detail::support_index_from(v, d, -1) == convex_detail::support_index(v, d));
  }
  CHECK(compared > 20000);
  CHECK(climbed > compared / 2);  // most starts are not the answer: the climb is exercised
}

TEST_CASE("narrow phase: the last step's simplex as warm start gives the cold answer", "[narrow_phase][random]") {
  // A touching pair moved by a DEM step (1e-5 of its size and rotations of 1e-5 rad) and by
  // larger moves (up to 3% of its size): with the previous result's simplex the overlap and
  // normal are the cold ones and the separating-axis brute force's, whether the cached
  // tetrahedron still encloses the origin (GJK skipped: the result hands the same cache back) or
  // not (GJK from scratch). Any cache of valid indices is a set of points of A - B, so a stale or
  // swapped one can cost time but not the answer: garbage caches are checked too.
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> sym(-1, 1);
  struct Pair {
    HostShape a, b;
  };
  std::vector<Pair> pairs;
  for (int k = 0; k < 3; ++k) pairs.push_back({test::make_random_hull(25, rng), test::make_random_hull(25, rng)});
  for (int k = 0; k < 3; ++k) pairs.push_back({test::make_random_hull(8, rng), test::make_random_hull(25, rng)});
  const auto small_turn = [&](double angle) {
    return Quat::from_axis_angle(test::random_unit(rng), angle * sym(rng));
  };
  int compared = 0, kept = 0, renewed = 0, flipped_order = 0, small_moves = 0, small_kept = 0;
  for (const Pair& pr : pairs) {
    const ConvexShapeView va = pr.a.view(), vb = pr.b.view();
    const double L = va.bounding_radius + vb.bounding_radius;
    SimplexCache other_pose;
    for (int k = 0; k < 400; ++k) {
      Pose s = random_pose(pr.a, pr.b, rng, 0.3, 0.95);
      if (k % 8 == 0) s.xb.x = s.xa.x + 1e-9 * L * sym(rng);  // the canonical order may flip with the move
      const ContactGeometry before = narrow_phase(va, s.xa, s.qa, vb, s.xb, s.qb);
      if (!before.touching) continue;
      REQUIRE(before.simplex.n == 4);
      const double move = k % 4 == 3 ? 0.03 : 1e-5;
      Pose t = s;
      t.xb = s.xb + move * L * test::random_unit(rng);
      t.xa = s.xa + move * L * test::random_unit(rng);
      t.qa = small_turn(move) * s.qa;
      t.qb = small_turn(move) * s.qb;
      if (convex_detail::lex_less(s.xb, s.xa) != convex_detail::lex_less(t.xb, t.xa)) ++flipped_order;
      SimplexCache garbage;
      garbage.n = 4;  // all points vertex 0 minus vertex 0: flat, refused
      SimplexCache out_of_range = before.simplex;
      out_of_range.a[2] = 200;  // beyond A's vertices: refused
      const ContactGeometry cold = narrow_phase(va, t.xa, t.qa, vb, t.xb, t.qb, before.normal);
      const double sat = test::sat_mtd(pr.a, t.xa, t.qa, pr.b, t.xb, t.qb);
      if (std::abs(sat) < 1e-9 * L) continue;  // within round-off of touching: either answer is right
      const SimplexCache swapped_cache = swapped(before.simplex);
      // The cache of another pose of the pair: points of A - B, mostly not around the origin.
      const SimplexCache* caches[] = {&before.simplex, &garbage, &out_of_range, &swapped_cache, &other_pose};
      for (const SimplexCache* c : caches) {
        const SimplexCache& cache = *c;
        const ContactGeometry warm = narrow_phase(va, t.xa, t.qa, vb, t.xb, t.qb, before.normal, cache);
        CAPTURE(k, move, sat, L);
        REQUIRE(warm.touching == cold.touching);
        REQUIRE(warm.touching == (sat > 0));
        if (!warm.touching) continue;
        ++compared;
        CHECK(warm.overlap == Approx(cold.overlap).margin(1e-9 * L));
        CHECK(warm.overlap == Approx(sat).margin(1e-9 * L));
        CHECK(test::support_overlap(pr.a, t.xa, t.qa, pr.b, t.xb, t.qb, warm.normal) ==
              Approx(warm.overlap).margin(1e-9 * L));
        CHECK(warm.simplex.n == 4);
        if (&cache == &before.simplex) {
          const bool same = std::equal(warm.simplex.a, warm.simplex.a + 4, cache.a) &&
                            std::equal(warm.simplex.b, warm.simplex.b + 4, cache.b);
          (same ? kept : renewed)++;
          if (move < 1e-4) {
            ++small_moves;
            if (same) ++small_kept;
          }
        }
      }
      other_pose = before.simplex;
    }
  }
  CHECK(compared > 2000);
  CHECK(kept > 500);     // GJK skipped
  CHECK(renewed > 20);   // and the larger moves exercise the fall-back
  // A DEM step's move keeps the origin inside the tetrahedron nearly always (it can lie within
  // the move of a face).
  CHECK(small_kept > 0.9 * small_moves);
  CHECK(flipped_order > 10);
}

TEST_CASE("narrow phase: 1e5 random pose pairs on the default execution space", "[narrow_phase][random][device]") {
  using Exec = Kokkos::DefaultExecutionSpace;
  using Mem = Exec::memory_space;
  std::mt19937_64 rng(5);
  std::vector<HostShape> hosts;
  for (int k = 0; k < 4; ++k) hosts.push_back(test::make_random_hull(k % 2 ? 25 : 8, rng));
  hosts.push_back(scaled(test::make_random_hull(10, rng), 0.1));
  std::vector<test::DeviceShape<Mem>> dev;
  for (const HostShape& h : hosts) dev.emplace_back(h);
  const int ns = static_cast<int>(hosts.size());
  Kokkos::View<ConvexShapeView*, Mem> shapes("test::shapes", ns);
  {
    auto h = Kokkos::create_mirror_view(shapes);
    for (int k = 0; k < ns; ++k) h(k) = dev[k].shape;
    Kokkos::deep_copy(shapes, h);
  }
  const int n = 100000;
  Kokkos::View<Pose*, Mem> poses("test::poses", n);
  Kokkos::View<int* [2], Mem> which("test::which", n);
  auto hp = Kokkos::create_mirror_view(poses);
  auto hw = Kokkos::create_mirror_view(which);
  std::uniform_int_distribution<int> pick(0, ns - 1);
  for (int i = 0; i < n; ++i) {
    hw(i, 0) = pick(rng);
    hw(i, 1) = pick(rng);
    // Shallow (distance near the sum of radii) and deep (down to 2% of it) overlaps.
    hp(i) = random_pose(hosts[hw(i, 0)], hosts[hw(i, 1)], rng, i % 2 ? 0.02 : 0.5, i % 2 ? 0.6 : 1.0);
  }
  Kokkos::deep_copy(poses, hp);
  Kokkos::deep_copy(which, hw);
  Kokkos::View<ContactGeometry*, Mem> out("test::contacts", n);
  Kokkos::parallel_for(
      "test::narrow_phase_sweep", Kokkos::RangePolicy<Exec>(0, n), KOKKOS_LAMBDA(const int i) {
        const Pose s = poses(i);
        out(i) = narrow_phase(shapes(which(i, 0)), s.xa, s.qa, shapes(which(i, 1)), s.xb, s.qb);
      });
  auto ho = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  int touching = 0, bad = 0;
  for (int i = 0; i < n; ++i) {
    const ContactGeometry& g = ho(i);
    if (!g.touching) continue;
    ++touching;
    const double L = hosts[hw(i, 0)].bounding_radius() + hosts[hw(i, 1)].bounding_radius();
    const HostShape &a = hosts[hw(i, 0)], &b = hosts[hw(i, 1)];
    // Finite, positive, unit normal, and the normal realises the overlap (a flipped or wrong
    // normal would give a different support overlap).
    const bool ok = math::is_finite(g.overlap) && g.overlap > 0 && g.overlap < L && std::abs(norm(g.normal) - 1) < 1e-12 &&
                    math::is_finite(g.point.x + g.point.y + g.point.z) &&
                    std::abs(test::support_overlap(a, hp(i).xa, hp(i).qa, b, hp(i).xb, hp(i).qb, g.normal) - g.overlap) <
                        1e-9 * L;
    if (!ok) {
      if (bad < 5)
        WARN("bad " << i << " overlap " << g.overlap << " L " << L << " |n| " << norm(g.normal) << " sat "
                    << test::sat_mtd(hosts[hw(i, 0)], hp(i).xa, hp(i).qa, hosts[hw(i, 1)], hp(i).xb, hp(i).qb));
      ++bad;
    }
  }
  CHECK(bad == 0);
  CHECK(touching > n / 2);
  // A sample against the host and against the exact brute force.
  for (int i = 0; i < n; i += 997) {
    const Pose& s = hp(i);
    const HostShape &a = hosts[hw(i, 0)], &b = hosts[hw(i, 1)];
    const ContactGeometry h = narrow_phase(a.view(), s.xa, s.qa, b.view(), s.xb, s.qb);
    const double L = a.bounding_radius() + b.bounding_radius();
    CAPTURE(i);
    REQUIRE(h.touching == ho(i).touching);
    if (!h.touching) continue;
    CHECK(ho(i).overlap == Approx(h.overlap).margin(1e-12 * L));
    CHECK(norm(ho(i).normal - h.normal) < 1e-9);
    CHECK(ho(i).overlap == Approx(test::sat_mtd(a, s.xa, s.qa, b, s.xb, s.qb)).margin(1e-9 * L));
  }
}

TEST_CASE("narrow phase: random polyhedra against wall triangles", "[narrow_phase][wall][random]") {
  std::mt19937_64 rng(11);
  const HostShape a = test::make_random_hull(25, rng);
  const ConvexShapeView va = a.view();
  const Triangle t = test::make_triangle({-3, -3, 0}, {3, -3, 0}, {0, 3, 0});
  std::uniform_real_distribution<double> u(-1, 1);
  int face = 0, rim = 0;
  for (int k = 0; k < 20000; ++k) {
    const Quat q = test::random_quat(rng);
    const Vec3 x{3 * u(rng), 3 * u(rng), 0.01 + 0.99 * std::abs(u(rng))};
    for (int sharp : {0, 7}) {
      const ContactGeometry g = narrow_phase_wall(va, x, q, t, sharp);
      // Lowest point below the plane: the face-contact depth.
      const double depth = test::support_world(a, x, q, Vec3{0, 0, -1});
      if (!g.touching) continue;
      CAPTURE(k, sharp, g.overlap, depth);
      REQUIRE(math::is_finite(g.overlap));
      CHECK(g.overlap > 0);
      CHECK(g.overlap <= depth + 1e-12);
      CHECK(std::abs(norm(g.normal) - 1) < 1e-12);
      CHECK(g.normal.z <= 1e-9);  // never out of the wall
      if (feature::type_of(g.feature_b) == feature::face && g.normal.z == -1) {
        ++face;
        CHECK(g.overlap == Approx(depth).margin(1e-12));
      } else {
        ++rim;
        CHECK(sharp == 7);
      }
    }
  }
  CHECK(face > 1000);
  CHECK(rim > 100);
}

// Host fragmenter: Laguerre cells of seed spheres partition a convex parent.
#include <catch2/catch.hpp>

#include "breakage/fragmenter/Fragmenter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace fr = oredem::fragmenter;

namespace {

fr::Polyhedron box(double x0, double y0, double z0, double x1, double y1, double z1) {
  fr::Polyhedron p;
  p.vertices = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  p.faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  return p;
}

// 25 vertices: a 12-gon prism (radius 1, height 1.2, slightly twisted top) with an apex above.
fr::Polyhedron prism_with_apex() {
  const int m = 12;
  const double pi = std::acos(-1.0);
  fr::Polyhedron p;
  for (int k = 0; k < m; ++k) {
    const double t = 2.0 * pi * k / m;
    p.vertices.push_back({std::cos(t), std::sin(t), 0.0});
  }
  for (int k = 0; k < m; ++k) {
    const double t = 2.0 * pi * k / m;
    p.vertices.push_back({0.9 * std::cos(t), 0.9 * std::sin(t), 1.2});
  }
  p.vertices.push_back({0.05, -0.03, 1.9});
  std::vector<int> bottom;
  for (int k = m - 1; k >= 0; --k) bottom.push_back(k);
  p.faces.push_back(bottom);
  for (int k = 0; k < m; ++k) {
    const int k1 = (k + 1) % m;
    p.faces.push_back({k, k1, m + k1, m + k});
    p.faces.push_back({m + k, m + k1, 2 * m});
  }
  return p;
}

double parent_volume(const fr::Polyhedron& p) {
  double v;
  fr::Point c;
  fr::volume_centroid(p.vertices, p.faces, v, c);
  return v;
}

double extent(const fr::Polyhedron& p) {
  double e = 0.0;
  for (const auto& a : p.vertices)
    for (const auto& b : p.vertices)
      e = std::max(e, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
  return e;
}

double max_signed_distance(const std::vector<fr::Plane>& planes, const fr::Point& x) {
  double s = -1e300;
  for (const auto& pl : planes)
    s = std::max(s, pl.n[0] * x[0] + pl.n[1] * x[1] + pl.n[2] * x[2] - pl.d);
  return s;
}

fr::Polyhedron as_poly(const fr::Cell& c) { return {c.vertices, c.faces}; }

// Progeny-like sizes that fill the parent's volume (sphere of diameter d ~ cell of volume d^3).
std::vector<double> sizes_for(const fr::Polyhedron& parent, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  std::vector<double> s(count);
  double sum3 = 0.0;
  for (double& x : s) {
    x = u(rng);
    sum3 += x * x * x;
  }
  const double scale = std::cbrt(parent_volume(parent) / sum3);
  for (double& x : s) x *= scale;
  return s;
}

void check_partition(const fr::Polyhedron& parent, const std::vector<fr::Cell>& cells, int points) {
  const double vp = parent_volume(parent);
  const double tol = 1e-9 * extent(parent);
  const auto parent_planes = fr::face_planes(parent);
  double sum = 0.0;
  std::vector<std::vector<fr::Plane>> planes;
  for (const auto& c : cells) {
    REQUIRE(c.volume > 0.0);
    double v;
    fr::Point g;
    fr::volume_centroid(c.vertices, c.faces, v, g);
    // Recomputed from the absolute coordinates (the fragmenter computes it centred on the parent,
    // more precisely when the parent is far from the origin).
    CHECK(v == Approx(c.volume).epsilon(1e-9));
    sum += c.volume;
    planes.push_back(fr::face_planes(as_poly(c)));
    REQUIRE(planes.back().size() == c.faces.size());
    // Convex, closed, inside the parent.
    for (const auto& x : c.vertices) {
      CHECK(max_signed_distance(planes.back(), x) <= tol);
      CHECK(max_signed_distance(parent_planes, x) <= tol);
    }
    CHECK(max_signed_distance(planes.back(), c.centroid) < 0.0);
    // Every edge is shared by exactly two faces, in opposite directions (closed 2-manifold).
    std::vector<std::pair<int, int>> edges;
    for (const auto& f : c.faces)
      for (std::size_t k = 0; k < f.size(); ++k) edges.emplace_back(f[k], f[(k + 1) % f.size()]);
    std::sort(edges.begin(), edges.end());
    CHECK(std::adjacent_find(edges.begin(), edges.end()) == edges.end());
    for (const auto& e : edges)
      CHECK(std::binary_search(edges.begin(), edges.end(), std::make_pair(e.second, e.first)));
  }
  CHECK(std::fabs(sum - vp) <= 1e-10 * vp);

  // Random points in the parent lie in exactly one cell.
  fr::Point lo = parent.vertices[0], hi = lo;
  for (const auto& v : parent.vertices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int inside = 0, bad = 0;
  for (int t = 0; t < points; ++t) {
    const fr::Point x{lo[0] + u(rng) * (hi[0] - lo[0]), lo[1] + u(rng) * (hi[1] - lo[1]),
                      lo[2] + u(rng) * (hi[2] - lo[2])};
    const bool in_parent = max_signed_distance(parent_planes, x) < 0.0;
    int owners = 0;
    for (const auto& pl : planes) owners += max_signed_distance(pl, x) < 0.0 ? 1 : 0;
    if (in_parent) {
      ++inside;
      bad += owners == 1 ? 0 : 1;
    } else {
      bad += owners == 0 ? 0 : 1;
    }
  }
  CHECK(inside > points / 4);
  CHECK(bad == 0);
}

}  // namespace

TEST_CASE("clip: a unit cube cut by x <= 0.3 is a 0.3 x 1 x 1 box", "[fragmenter]") {
  const auto c = fr::clip(box(0, 0, 0, 1, 1, 1), {{1.0, 0.0, 0.0}, 0.3});
  double v;
  fr::Point g;
  fr::volume_centroid(c.vertices, c.faces, v, g);
  CHECK(c.vertices.size() == 8);
  CHECK(c.faces.size() == 6);
  CHECK(v == Approx(0.3).epsilon(1e-14));
  CHECK(g[0] == Approx(0.15).epsilon(1e-14));
  CHECK(g[1] == Approx(0.5).epsilon(1e-14));
  // A diagonal cut through a vertex region: a corner tetrahedron of volume 1/48.
  const auto t = fr::clip(box(0, 0, 0, 1, 1, 1), {{1.0, 1.0, 1.0}, 0.5});
  fr::volume_centroid(t.vertices, t.faces, v, g);
  CHECK(t.vertices.size() == 4);
  CHECK(v == Approx(0.5 * 0.5 * 0.5 / 6.0).epsilon(1e-14));
  CHECK(fr::clip(box(0, 0, 0, 1, 1, 1), {{1.0, 0.0, 0.0}, -0.1}).faces.empty());
  CHECK(fr::clip(box(0, 0, 0, 1, 1, 1), {{1.0, 0.0, 0.0}, 1.0}).faces.size() == 6);
}

TEST_CASE("laguerre_cells: a cube cut by two equal seeds gives two half-cubes exactly", "[fragmenter]") {
  const auto cube = box(0, 0, 0, 1, 1, 1);
  const auto cells = fr::laguerre_cells(cube, {{0.25, 0.5, 0.5}, {0.75, 0.5, 0.5}}, {0.2, 0.2});
  REQUIRE(cells.size() == 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(cells[i].seed == i);
    CHECK(cells[i].volume == 0.5);
    CHECK(cells[i].vertices.size() == 8);
    CHECK(cells[i].faces.size() == 6);
    CHECK(cells[i].centroid[0] == Approx(0.25 + 0.5 * i).epsilon(1e-15));
    for (const auto& v : cells[i].vertices) {
      CHECK(v[0] >= 0.5 * i);
      CHECK(v[0] <= 0.5 + 0.5 * i);
    }
  }
  // Unequal weights move the plane: |x - p|^2 - r^2 equal at x = 0.5 + (r0^2 - r1^2) / (2 * 0.5).
  const auto shifted = fr::laguerre_cells(cube, {{0.25, 0.5, 0.5}, {0.75, 0.5, 0.5}}, {0.3, 0.2});
  REQUIRE(shifted.size() == 2);
  CHECK(shifted[0].volume == Approx(0.5 + (0.09 - 0.04)).epsilon(1e-14));
  check_partition(cube, cells, 20000);
}

TEST_CASE("laguerre_cells: a hidden seed owns no cell", "[fragmenter]") {
  const auto cube = box(0, 0, 0, 1, 1, 1);
  // Seed 2 at the middle with a tiny weight lies inside the power cells of two big seeds.
  const auto cells = fr::laguerre_cells(
      cube, {{0.2, 0.5, 0.5}, {0.8, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.9, 0.1}, {0.5, 0.1, 0.9}},
      {0.5, 0.5, 0.01, 0.1, 0.1});
  for (const auto& c : cells) CHECK(c.seed != 2);
  check_partition(cube, cells, 20000);
}

TEST_CASE("fragment: cells partition the parent (volume, convexity, no overlap)", "[fragmenter]") {
  const auto parent = prism_with_apex();
  REQUIRE(parent.vertices.size() == 25);
  for (int count : {2, 20, 100}) {
    CAPTURE(count);
    const auto cells = fr::fragment(parent, sizes_for(parent, count, 7), 12345);
    CHECK(cells.size() >= static_cast<std::size_t>(count) * 8 / 10);
    CHECK(cells.size() <= static_cast<std::size_t>(count));
    check_partition(parent, cells, count == 20 ? 100000 : 20000);
  }
  const auto cube_cells = fr::fragment(box(-1, -2, 0, 1, 2, 0.5), sizes_for(box(-1, -2, 0, 1, 2, 0.5), 30, 3), 1);
  check_partition(box(-1, -2, 0, 1, 2, 0.5), cube_cells, 20000);
}

TEST_CASE("fragment: a parent far from the origin is cut as precisely", "[fragmenter]") {
  auto parent = prism_with_apex();
  for (auto& v : parent.vertices) {
    v[0] = 0.01 * v[0] + 1000.0;
    v[1] = 0.01 * v[1] - 500.0;
    v[2] = 0.01 * v[2] + 250.0;
  }
  const auto cells = fr::fragment(parent, sizes_for(parent, 20, 9), 4);
  CHECK(cells.size() >= 16);
  check_partition(parent, cells, 20000);
}

TEST_CASE("laguerre_cells: degenerate and irregular seed sets still partition the parent", "[fragmenter]") {
  const auto cube = box(0, 0, 0, 1, 1, 1);
  // A regular 3x3x3 grid of equal seeds: cospherical seeds, planes through shared edges.
  std::vector<fr::Point> grid;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) grid.push_back({(i + 0.5) / 3, (j + 0.5) / 3, (k + 0.5) / 3});
  const auto g = fr::laguerre_cells(cube, grid, std::vector<double>(grid.size(), 0.1));
  REQUIRE(g.size() == 27);
  for (const auto& c : g) CHECK(c.volume == Approx(1.0 / 27).epsilon(1e-13));
  check_partition(cube, g, 20000);
  // Coplanar seeds (a 2-D regular triangulation), duplicates, and seeds outside the parent.
  const auto flat = fr::laguerre_cells(cube, {{0.2, 0.2, 0.5}, {0.8, 0.3, 0.5}, {0.5, 0.9, 0.5}, {0.5, 0.9, 0.5}},
                                       {0.1, 0.2, 0.1, 0.1});
  CHECK(flat.size() == 3);
  check_partition(cube, flat, 20000);
  const auto outside = fr::laguerre_cells(cube, {{-1.0, 0.5, 0.5}, {0.5, 0.5, 0.5}, {3.0, 3.0, 3.0}, {0.5, 0.5, 0.7}},
                                          {0.1, 0.1, 0.1, 0.1});
  check_partition(cube, outside, 20000);
  // Many seeds with sizes spread over a factor of 20, centres anywhere in the parent.
  const auto parent = prism_with_apex();
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.0, 1.0);
  std::vector<fr::Point> centres;
  std::vector<double> radii;
  const auto planes = fr::face_planes(parent);
  while (centres.size() < 400) {
    const fr::Point x{u(rng), u(rng), 1.0 + u(rng)};
    if (max_signed_distance(planes, x) > 0.0) continue;
    centres.push_back(x);
    radii.push_back(0.01 + 0.19 * s(rng) * s(rng));
  }
  const auto many = fr::laguerre_cells(parent, centres, radii);
  CHECK(many.size() > 100);
  check_partition(parent, many, 20000);
}

TEST_CASE("pack_seed_spheres: inside the parent, non-overlapping when loose, reproducible", "[fragmenter]") {
  const auto parent = prism_with_apex();
  const auto planes = fr::face_planes(parent);
  const std::vector<double> radii = {0.3, 0.1, 0.2, 0.1, 0.15};
  const auto c = fr::pack_seed_spheres(parent, radii, 42);
  REQUIRE(c.size() == radii.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    CHECK(max_signed_distance(planes, c[i]) <= -radii[i]);
    for (std::size_t j = 0; j < i; ++j)
      CHECK(std::hypot(c[i][0] - c[j][0], c[i][1] - c[j][1], c[i][2] - c[j][2]) >= radii[i] + radii[j]);
  }
  CHECK(fr::pack_seed_spheres(parent, radii, 42) == c);
  CHECK(fr::pack_seed_spheres(parent, radii, 43) != c);
  // Too dense to avoid overlap: still inside the parent.
  const auto dense = fr::pack_seed_spheres(parent, std::vector<double>(200, 0.3), 5);
  for (const auto& x : dense) CHECK(max_signed_distance(planes, x) <= 0.0);
}

TEST_CASE("fragment: reproducible for a seed", "[fragmenter]") {
  const auto parent = prism_with_apex();
  const auto sizes = sizes_for(parent, 20, 11);
  const auto a = fr::fragment(parent, sizes, 777);
  const auto b = fr::fragment(parent, sizes, 777);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].seed == b[i].seed);
    CHECK(a[i].vertices == b[i].vertices);
    CHECK(a[i].faces == b[i].faces);
    CHECK(a[i].volume == b[i].volume);
  }
  const auto c = fr::fragment(parent, sizes, 778);
  bool differs = c.size() != a.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].vertices != c[i].vertices;
  CHECK(differs);
}

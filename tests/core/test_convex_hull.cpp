// Convex hull: degenerate inputs (duplicates, interior, coplanar points), random clouds, Platonic solids.
#include <catch2/catch.hpp>

#include <random>

#include "core/ConvexPolyhedron.hpp"
#include "core/ShapeGenerators.hpp"

using namespace oredem;

namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Quat{g(rng), g(rng), g(rng), g(rng)});
}

/// Euler, manifold edges and, spelled out, outward planes: n.x <= d + eps for every vertex.
void require_valid(const ConvexPolyhedron& p, const std::vector<Vec3>& inputs) {
  const double eps = 1e-9 * p.bounding_box_diagonal();
  INFO(p.check());
  REQUIRE(p.check().empty());
  REQUIRE(p.num_vertices() - p.num_edges() + p.num_faces() == 2);
  for (int f = 0; f < p.num_faces(); ++f) {
    REQUIRE(norm(p.face_normals[f]) == Approx(1).epsilon(1e-14));
    for (const Vec3& v : p.vertices) REQUIRE(dot(p.face_normals[f], v) <= p.face_offsets[f] + eps);
    for (const Vec3& x : inputs) REQUIRE(dot(p.face_normals[f], x) <= p.face_offsets[f] + eps);
    // Counter-clockwise from outside: the loop's Newell normal points along n.
    const auto& loop = p.faces[f];
    Vec3 n{};
    for (std::size_t i = 0; i < loop.size(); ++i) n += cross(p.vertices[loop[i]], p.vertices[loop[(i + 1) % loop.size()]]);
    REQUIRE(dot(n, p.face_normals[f]) > 0);
  }
}

}  // namespace

TEST_CASE("hull of a cube's corners with interior, duplicate, face and edge points", "[core][hull]") {
  std::vector<Vec3> pts;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) pts.push_back({0.5 * i - 1, 0.5 * j - 1, 0.5 * k - 1});  // 5x5x5 lattice
  const std::vector<Vec3> corners(pts.begin(), pts.begin() + 8);
  pts.insert(pts.end(), pts.begin(), pts.begin() + 40);  // duplicates
  std::mt19937_64 rng(7);
  std::shuffle(pts.begin(), pts.end(), rng);
  for (const Quat& q : {Quat{}, random_rotation(rng)}) {
    std::vector<Vec3> p = pts;
    for (Vec3& v : p) v = rotate(q, v) + Vec3{3, -2, 1};
    const ConvexPolyhedron hull = convex_hull(p);
    CHECK(hull.num_vertices() == 8);
    CHECK(hull.num_edges() == 12);
    CHECK(hull.num_faces() == 6);
    for (const auto& f : hull.faces) CHECK(f.size() == 4);
    for (const Vec3& v : hull.vertices) CHECK(norm(rotate_inverse(q, v - Vec3{3, -2, 1})) == Approx(std::sqrt(3.0)));
    require_valid(hull, p);
  }
}

TEST_CASE("hull of random point clouds satisfies Euler's formula with outward faces", "[core][hull]") {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 4 + static_cast<int>(rng() % 400);
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) {
      Vec3 x = trial % 3 == 0 ? Vec3{u(rng), u(rng), u(rng)} : Vec3{g(rng), 0.3 * g(rng), 2 * g(rng)};
      if (trial % 3 == 2) x = normalized(x);  // all points on a sphere: all are vertices
      pts.push_back(1e-3 * x);                 // millimetre-sized, like particles
    }
    const ConvexPolyhedron hull = convex_hull(pts);
    INFO("trial " << trial << ", " << n << " points");
    require_valid(hull, pts);
    if (trial % 3 == 2) CHECK(hull.num_vertices() == n);
  }
}

TEST_CASE("flat or tiny inputs are rejected", "[core][hull]") {
  CHECK_THROWS_AS(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.3, 0.2, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(convex_hull({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}), std::invalid_argument);
}

TEST_CASE("Platonic solids have their vertex, edge and face counts", "[core][hull]") {
  struct Expected {
    RegularPolyhedron kind;
    int v, e, f, sides;
  };
  for (const Expected& x : {Expected{RegularPolyhedron::tetrahedron, 4, 6, 4, 3}, Expected{RegularPolyhedron::cube, 8, 12, 6, 4},
                            Expected{RegularPolyhedron::octahedron, 6, 12, 8, 3},
                            Expected{RegularPolyhedron::dodecahedron, 20, 30, 12, 5},
                            Expected{RegularPolyhedron::icosahedron, 12, 30, 20, 3}}) {
    const ConvexPolyhedron p = make_regular_polyhedron(x.kind, 0.7);
    CHECK(p.num_vertices() == x.v);
    CHECK(p.num_edges() == x.e);
    CHECK(p.num_faces() == x.f);
    for (const auto& face : p.faces) CHECK(static_cast<int>(face.size()) == x.sides);
    for (const auto& e : p.edges) CHECK(norm(p.vertices[e[0]] - p.vertices[e[1]]) == Approx(0.7).epsilon(1e-14));
    require_valid(p, p.vertices);
  }
}

TEST_CASE("transform moves vertices and planes together", "[core][hull]") {
  std::mt19937_64 rng(3);
  ConvexPolyhedron p = make_box(1, 2, 3);
  p.transform(random_rotation(rng), {0.5, -7, 2});
  p.scale(0.01);
  REQUIRE(p.check().empty());
}

TEST_CASE("noisy input (a float mesh far from the origin) still gives a valid hull", "[core][hull]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 5; ++trial) {
    const Quat q = random_rotation(rng);
    std::vector<Vec3> pts;
    for (int i = 0; i < 8; ++i) pts.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    for (int i = 0; i < 3000; ++i) {  // points on the faces and edges
      Vec3 x{u(rng), u(rng), u(rng)};
      x[i % 3] = (i / 3) % 2;
      if (i % 7 == 0) x[(i + 1) % 3] = (i / 5) % 2;
      pts.push_back(x);
    }
    // Rounded to float at 1000 m from the origin: noise about 6e-5, far above 1e-7 of the size.
    for (Vec3& x : pts) {
      const Vec3 y = rotate(q, x) + Vec3{1e3, -2e3, 5e2};
      x = {static_cast<float>(y.x), static_cast<float>(y.y), static_cast<float>(y.z)};
    }
    const ConvexPolyhedron fine = convex_hull(pts, 1e-7);
    INFO(fine.check(1e-4));
    CHECK(fine.check(1e-4).empty());
    const ConvexPolyhedron coarse = convex_hull(pts, 1e-4);  // a tolerance above the noise
    CHECK(coarse.num_vertices() == 8);
    CHECK(coarse.num_faces() == 6);
    CHECK(coarse.check(1e-3).empty());
  }
}

// Sieve size (BREAKAGE_MODEL.md section 8): analytic cases and brute force over angles.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/ShapeGenerators.hpp"
#include "core/SieveSize.hpp"

using namespace oredem;

namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Quat{g(rng), g(rng), g(rng), g(rng)});
}

double brute_force_square(const std::vector<Point2>& pts, int samples) {
  double best = 1e300;
  for (int i = 0; i < samples; ++i) {
    const double a = 0.5 * math::pi * i / samples;
    best = std::min(best, std::max(width_2d(pts, a), width_2d(pts, a + 0.5 * math::pi)));
  }
  return best;
}

}  // namespace

TEST_CASE("enclosing squares of simple planar sets", "[core][sieve]") {
  // Rectangle w x h: min(w, (w + h)/sqrt 2) (turning by 45 degrees wins for thin rectangles).
  for (double h : {1.0, 0.3, 0.1}) {
    const std::vector<Point2> rect{{0, 0}, {1, 0}, {1, h}, {0, h}, {0.5, 0.5 * h}};
    CHECK(min_enclosing_square(rect).side == Approx(std::min(1.0, (1 + h) / std::sqrt(2.0))).epsilon(1e-14));
  }
  CHECK(min_enclosing_square({{0, 0}, {2, 0}}).side == Approx(std::sqrt(2.0)).epsilon(1e-14));
  // Regular hexagon of side s: 2 s cos(15 deg), at no edge direction (15 degrees off).
  std::vector<Point2> hex;
  for (int k = 0; k < 6; ++k) hex.push_back({std::cos(k * math::pi / 3), std::sin(k * math::pi / 3)});
  const EnclosingSquare sq = min_enclosing_square(hex);
  CHECK(sq.side == Approx(2 * std::cos(math::pi / 12)).epsilon(1e-14));
}

TEST_CASE("sieve size of a cube, a box and a sphere", "[core][sieve]") {
  std::mt19937_64 rng(5);
  // Cube of side a: the longest direction is a body diagonal; the projection is a regular
  // hexagon of side a sqrt(2/3), whose smallest square has side 2 a sqrt(2/3) cos 15 deg =
  // a (1 + 1/sqrt 3), about 1.577 a (not a: the spec's definition, not the face-on passage).
  const double a = 0.0055;
  ConvexPolyhedron cube = make_box(a, a, a);
  CHECK(sieve_size(cube) == Approx(a * (1 + 1 / std::sqrt(3.0))).epsilon(1e-12));
  cube.transform(random_rotation(rng), {1, 2, 3});
  CHECK(sieve_size(cube) == Approx(a * (1 + 1 / std::sqrt(3.0))).epsilon(1e-12));

  // Box lx > ly > lz: the projection perpendicular to the diagonal d is the zonogon of the three
  // projected edges, of width lx|u.x| + ly|u.y| + lz|u.z| along a unit u perpendicular to d.
  const double lx = 3, ly = 2, lz = 1;
  const Vec3 d = normalized(Vec3{lx, ly, lz});
  const Vec3 u0 = normalized(cross(d, Vec3{0, 0, 1})), v0 = cross(d, u0);
  auto width = [&](double t) {
    const Vec3 u = std::cos(t) * u0 + std::sin(t) * v0;
    return lx * std::abs(u.x) + ly * std::abs(u.y) + lz * std::abs(u.z);
  };
  auto f = [&](double t) { return std::max(width(t), width(t + 0.5 * math::pi)); };
  const int n = 200000;
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (f(0.5 * math::pi * i / n) < f(0.5 * math::pi * best / n)) best = i;
  double lo = 0.5 * math::pi * (best - 1) / n, hi = 0.5 * math::pi * (best + 1) / n;  // golden section
  const double r = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 100; ++it) {
    const double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  const double expected = f(0.5 * (lo + hi));
  ConvexPolyhedron box = make_box(lx, ly, lz);
  CHECK(sieve_size(box) == Approx(expected).epsilon(1e-10));
  box.transform(random_rotation(rng), {-1, 0, 4});
  CHECK(sieve_size(box) == Approx(expected).epsilon(1e-10));

  CHECK(sphere_sieve_size(0.004) == 0.008);
}

TEST_CASE("the exact enclosing square agrees with brute force over 10000 angles", "[core][sieve]") {
  std::mt19937_64 rng(31);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 40);
    std::vector<Point2> pts;
    for (int i = 0; i < n; ++i) pts.push_back({g(rng), (trial % 2 ? 0.2 : 1.0) * g(rng)});
    const EnclosingSquare sq = min_enclosing_square(pts);
    const double brute = brute_force_square(pts, 10000);
    double diameter = 0;
    for (const Point2& p : pts)
      for (const Point2& q : pts) diameter = std::max(diameter, std::hypot(p[0] - q[0], p[1] - q[1]));
    INFO("trial " << trial);
    CHECK(sq.side <= brute + 1e-12);
    CHECK(brute - sq.side <= diameter * 0.5 * math::pi / 10000);
    CHECK(std::max(width_2d(pts, sq.angle), width_2d(pts, sq.angle + 0.5 * math::pi)) == Approx(sq.side).epsilon(1e-14));
  }
}

TEST_CASE("sieve size of generated shapes agrees with brute force", "[core][sieve]") {
  for (int number = 1; number <= 4; ++number) {
    const ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(number), 3);
    // Brute force in 3D: longest vertex pair, projection, 10000 angles.
    Vec3 axis;
    double longest = 0;
    for (const Vec3& x : p.vertices)
      for (const Vec3& y : p.vertices)
        if (norm(x - y) > longest) {
          longest = norm(x - y);
          axis = normalized(x - y);
        }
    const Vec3 u = normalized(cross(axis, std::abs(axis.z) < 0.9 ? Vec3{0, 0, 1} : Vec3{1, 0, 0})), v = cross(axis, u);
    std::vector<Point2> pts;
    for (const Vec3& x : p.vertices) pts.push_back({dot(x, u), dot(x, v)});
    const double brute = brute_force_square(pts, 10000);
    const double s = sieve_size(p);
    CHECK(s <= brute + 1e-12);
    CHECK(brute - s <= longest * 0.5 * math::pi / 10000);
    CHECK(s < longest);
    ConvexPolyhedron scaled = p;
    scale_to_sieve_size(scaled, 0.0055);
    CHECK(sieve_size(scaled) == Approx(0.0055).epsilon(1e-12));
  }
}

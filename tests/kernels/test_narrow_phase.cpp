// Narrow phase on cases with known answers: cube pairs face-face, edge-edge, vertex-face;
// polyhedron against wall triangles; spheres against closed forms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "kernels/NarrowPhase.hpp"
#include "test_narrow_phase_shapes.hpp"

using namespace oredem;
using test::HostShape;

namespace {

constexpr double tight = 1e-12;  // absolute, for unit-size shapes

bool near(const Vec3& a, const Vec3& b, double tol) { return norm(a - b) <= tol; }

/// Checks the contact and its mirror (A and B swapped) against the expected values.
void check_pair(const ConvexShapeView& a, const Vec3& xa, const Quat& qa, const ConvexShapeView& b, const Vec3& xb,
                const Quat& qb, double overlap, const Vec3& normal, double tol = tight) {
  const ContactGeometry c = narrow_phase(a, xa, qa, b, xb, qb);
  REQUIRE(c.touching);
  CHECK(c.overlap == Approx(overlap).margin(tol));
  CHECK(near(c.normal, normal, tol));
  const ContactGeometry m = narrow_phase(b, xb, qb, a, xa, qa);
  REQUIRE(m.touching);
  CHECK(m.overlap == c.overlap);
  CHECK(near(m.normal, -c.normal, 0.0));
  CHECK(near(m.point, c.point, 0.0));
  CHECK(m.feature_a == c.feature_b);
  CHECK(m.feature_b == c.feature_a);
}

const double s2 = std::sqrt(2.0), s3 = std::sqrt(3.0);

}  // namespace

TEST_CASE("narrow phase: feature codes pack type and index", "[narrow_phase]") {
  const int code = feature::encode(feature::edge, 11);
  CHECK(feature::type_of(code) == feature::edge);
  CHECK(feature::index_of(code) == 11);
  CHECK(feature::type_of(feature::encode(feature::none, 0)) == feature::none);
}

TEST_CASE("narrow phase: unit cubes face to face, aligned and offset", "[narrow_phase]") {
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  for (double delta : {1e-9, 1e-6, 1e-3, 0.05, 0.2, 0.4}) {
    for (const Vec3 offset : {Vec3{0, 0, 0}, Vec3{0.3, 0.2, 0}, Vec3{-0.45, 0.1, 0}}) {
      CAPTURE(delta, offset.x, offset.y);
      const Vec3 xa{0.1, -0.2, 0.3};
      const Vec3 xb = xa + offset + Vec3{0, 0, 1 - delta};
      check_pair(c, xa, Quat{}, c, xb, Quat{}, delta, {0, 0, 1});
      const ContactGeometry g = narrow_phase(c, xa, Quat{}, c, xb, Quat{});
      // Mid-way between A's top (z = 0.5) and B's bottom (z = 0.5 - delta), inside both faces.
      CHECK(g.point.z - xa.z == Approx(0.5 - 0.5 * delta).margin(tight));
      CHECK(g.point.x - xa.x >= std::max(-0.5, offset.x - 0.5) - tight);
      CHECK(g.point.x - xa.x <= std::min(0.5, offset.x + 0.5) + tight);
      CHECK(g.point.y - xa.y >= std::max(-0.5, offset.y - 0.5) - tight);
      CHECK(g.point.y - xa.y <= std::min(0.5, offset.y + 0.5) + tight);
      CHECK(g.feature_a == feature::encode(feature::face, 1));  // +z face of A
      CHECK(g.feature_b == feature::encode(feature::face, 0));  // -z face of B
    }
  }
  SECTION("the same pair rotated and moved as a whole gives the same overlap and rotated normal") {
    std::mt19937_64 rng(7);
    for (int k = 0; k < 50; ++k) {
      const Quat q = test::random_quat(rng);
      const Vec3 t{0.3 * k, -1.0, 2.5};
      const Vec3 xb = t + rotate(q, Vec3{0.3, 0.2, 0.9});
      check_pair(c, t, q, c, xb, q, 0.1, rotate(q, Vec3{0, 0, 1}), 1e-12);
    }
  }
}

TEST_CASE("narrow phase: cubes edge to edge", "[narrow_phase]") {
  // A turned 45 deg about y: its top is an edge along y at height sqrt(2)/2. B turned 45 deg
  // about x: its bottom is an edge along x at depth sqrt(2)/2. Crossing edges: overlap along z is
  // sqrt(2) - h for centres h apart.
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  const Quat qa = Quat::from_axis_angle({0, 1, 0}, math::pi / 4);
  const Quat qb = Quat::from_axis_angle({1, 0, 0}, math::pi / 4);
  for (double delta : {1e-8, 1e-4, 0.01, 0.1, 0.3}) {
    CAPTURE(delta);
    const Vec3 xa{1, 2, 3}, xb = xa + Vec3{0.05, -0.1, s2 - delta};
    check_pair(c, xa, qa, c, xb, qb, delta, {0, 0, 1}, 1e-12);
    const ContactGeometry g = narrow_phase(c, xa, qa, c, xb, qb);
    CHECK(feature::type_of(g.feature_a) == feature::edge);
    CHECK(feature::type_of(g.feature_b) == feature::edge);
    // The edges cross at (x_a, y_b): mid-way point there, at A's top minus delta / 2.
    CHECK(near(g.point, xa + Vec3{0, -0.1, s2 / 2 - delta / 2}, 1e-12));
  }
  // Skew edges: B also turned about z by 30 deg (edges at 60 deg): still exactly sqrt(2) - h.
  const Quat qb2 = Quat::from_axis_angle({0, 0, 1}, math::pi / 6) * qb;
  check_pair(c, Vec3{}, qa, c, Vec3{0.02, 0.03, s2 - 0.02}, qb2, 0.02, {0, 0, 1}, 1e-12);
  // Separated by 1e-9: not touching either way.
  CHECK_FALSE(narrow_phase(c, Vec3{}, qa, c, Vec3{0, 0, s2 + 1e-9}, qb).touching);
  CHECK_FALSE(narrow_phase(c, Vec3{0, 0, s2 + 1e-9}, qb, c, Vec3{}, qa).touching);
}

TEST_CASE("narrow phase: cube corner down onto a face", "[narrow_phase]") {
  // Turn the body diagonal (1,1,1) onto -z: the lowest corner is sqrt(3)/2 below the centre.
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const HostShape slab = test::make_box(2, 2, 0.5);
  const Vec3 diag = normalized(Vec3{1, 1, 1});
  const Vec3 down{0, 0, -1};
  const Quat q = Quat::from_axis_angle(cross(diag, down), std::acos(dot(diag, down)));
  REQUIRE(near(rotate(q, Vec3{0.5, 0.5, 0.5}), Vec3{0, 0, -s3 / 2}, 1e-15));
  for (double delta : {1e-9, 1e-5, 0.01, 0.1, 0.25}) {
    CAPTURE(delta);
    const Vec3 xs{0.2, 0.3, -0.5};  // slab top at z = 0
    const Vec3 xc{0.1, -0.4, s3 / 2 - delta};
    check_pair(cube.view(), xc, q, slab.view(), xs, Quat{}, delta, down, 1e-12);
    const ContactGeometry g = narrow_phase(cube.view(), xc, q, slab.view(), xs, Quat{});
    CHECK(near(g.point, Vec3{0.1, -0.4, -delta / 2}, 1e-12));
    CHECK(g.feature_a == feature::encode(feature::vertex, 7));
    CHECK(g.feature_b == feature::encode(feature::face, 1));
  }
}

TEST_CASE("narrow phase: nearly parallel faces, a cube tilted by 1e-10 to 0.01 rad on a slab", "[narrow_phase]") {
  // A unit cube (half-size 0.5) turned by theta about x stands on a slab (half-sizes 2, 2, 0.5,
  // top at z = 0.5) with its lowest edge delta into it. Exact answer: the overlap is delta along
  // +z (the slab's face). The other candidate, along the cube's tilted bottom normal, is about
  // delta + 1.5 theta deeper (the wide slab projects far along a tilted axis), so for theta =
  // 1e-10 the two differ by 1.5e-10: the overlap's tolerance, 1e-11 (EPA stops at a support gap of
  // 1e-12 of R_A + R_B = 3.7), tells them apart. The point is mid-way along the normal, on the
  // cube's lowest edge (y = -0.5 cos theta + 0.5 sin theta from its centre, theta > 0).
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const HostShape slab = test::make_box(2, 2, 0.5);
  const Vec3 xs{0.1, 0.2, 0.0};
  const auto centre = [&](double theta, double delta) {
    const double t = std::fabs(theta);
    return Vec3{0.3, -0.4, 0.5 + 0.5 * std::cos(t) + 0.5 * std::sin(t) - delta};
  };
  for (double theta : {1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 0.01, -1e-10, -1e-6, -0.01}) {
    for (double delta : {1e-9, 1e-6, 1e-3, 0.05}) {
      CAPTURE(theta, delta);
      const Quat q = Quat::from_axis_angle({1, 0, 0}, theta);
      const Vec3 xc = centre(theta, delta);
      check_pair(slab.view(), xs, Quat{}, cube.view(), xc, q, delta, {0, 0, 1}, 1e-11);
      const ContactGeometry g = narrow_phase(slab.view(), xs, Quat{}, cube.view(), xc, q);
      const double edge_y = (theta > 0 ? -1.0 : 1.0) * (0.5 * std::cos(theta) - 0.5 * std::fabs(std::sin(theta)));
      CHECK(g.point.z == Approx(0.5 - 0.5 * delta).margin(1e-11));
      CHECK(g.point.y - xc.y == Approx(edge_y).margin(1e-9 + 2 * delta * std::fabs(theta)));
      CHECK(std::fabs(g.point.x - xc.x) <= 0.5 + 1e-12);
      CHECK(g.feature_a == feature::encode(feature::face, 1));  // the slab's +z face
    }
  }
  SECTION("rocking from one edge through face on face to the other, warm-started step to step") {
    // The force kernel's path: each evaluation starts from the last one's normal and tetrahedron.
    // The tilt runs from 0.01 down to 0, through it and on to -0.01, 2001 poses at delta = 1e-4.
    Vec3 guess;
    SimplexCache cache;
    double worst_overlap = 0, worst_normal = 0;
    for (int k = 0; k <= 2000; ++k) {
      const double theta = 0.01 * std::pow(1.0 - k / 1000.0, 3);
      const Quat q = Quat::from_axis_angle({1, 0, 0}, theta);
      const ContactGeometry g =
          narrow_phase(slab.view(), xs, Quat{}, cube.view(), centre(theta, 1e-4), q, guess, cache, false);
      REQUIRE(g.touching);
      worst_overlap = std::fmax(worst_overlap, std::fabs(g.overlap - 1e-4));
      worst_normal = std::fmax(worst_normal, norm(g.normal - Vec3{0, 0, 1}));
      guess = g.normal;
      cache = g.simplex;
    }
    INFO("worst overlap error " << worst_overlap << ", worst normal error " << worst_normal);
    CHECK(worst_overlap < 1e-11);
    CHECK(worst_normal < 1e-9);
  }
}

TEST_CASE("narrow phase: separated pairs do not touch", "[narrow_phase]") {
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  CHECK_FALSE(narrow_phase(c, Vec3{}, Quat{}, c, Vec3{0, 0, 1 + 1e-9}, Quat{}).touching);
  CHECK_FALSE(narrow_phase(c, Vec3{}, Quat{}, c, Vec3{0, 0, 1}, Quat{}).touching);  // exactly touching
  CHECK_FALSE(narrow_phase(c, Vec3{}, Quat{}, c, Vec3{5, 0, 0}, Quat{}).touching);  // bounding spheres apart
  // Bounding spheres overlap but corners miss: diagonal neighbour turned 45 deg about z.
  const Quat qz = Quat::from_axis_angle({0, 0, 1}, math::pi / 4);
  CHECK_FALSE(narrow_phase(c, Vec3{}, Quat{}, c, Vec3{0.5 + s2 / 2 + 1e-6, 0, 0}, qz).touching);
  CHECK(narrow_phase(c, Vec3{}, Quat{}, c, Vec3{0.5 + s2 / 2 - 1e-6, 0, 0}, qz).touching);
  const ContactGeometry g = narrow_phase(c, Vec3{}, Quat{}, c, Vec3{0.5 + s2 / 2 - 1e-6, 0, 0}, qz);
  CHECK(g.overlap == Approx(1e-6).margin(1e-14));
  CHECK(near(g.normal, {1, 0, 0}, 1e-12));
  CHECK(g.feature_a == feature::encode(feature::face, 5));
  CHECK(feature::type_of(g.feature_b) == feature::edge);
}

TEST_CASE("narrow phase: warm start gives the same answer", "[narrow_phase]") {
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  const Quat qa = Quat::from_axis_angle({0, 1, 0}, 0.3), qb = Quat::from_axis_angle({1, 1, 0}, 0.7);
  const Vec3 xb{0.2, 0.1, 0.95};
  const ContactGeometry cold = narrow_phase(c, Vec3{}, qa, c, xb, qb);
  REQUIRE(cold.touching);
  for (const Vec3 guess : {cold.normal, Vec3{1, 0, 0}, Vec3{0, 0, -1}}) {
    const ContactGeometry warm = narrow_phase(c, Vec3{}, qa, c, xb, qb, guess);
    REQUIRE(warm.touching);
    CHECK(warm.overlap == Approx(cold.overlap).margin(1e-13));
    CHECK(near(warm.normal, cold.normal, 1e-12));
  }
}

TEST_CASE("narrow phase: a pair warm-started step to step while sliding keeps the exact contact", "[narrow_phase]") {
  // As in a DEM run, each evaluation gets the previous one's normal and simplex. The warm start
  // is the last closest face of A - B and a point behind it: here a triangle of a flat face of
  // A - B (face on face: the difference of two squares; edge on edge: a parallelogram), which
  // the origin's projection leaves as the pair slides. The cache is then refused (the origin
  // leaves the tetrahedron too) or EPA's start is replaced by GJK's; either way the point must
  // be the exact one (inside the overlap patch; at the crossing of the edges), never one
  // clamped to the cached triangle, and the depth and normal exact.
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  const double delta = 1e-3;
  SECTION("face on face") {
    const Vec3 xa{0.1, -0.2, 0.3};
    ContactGeometry last = narrow_phase(c, xa, Quat{}, c, xa + Vec3{-0.9, -0.6, 1 - delta}, Quat{});
    int steps = 0;
    for (double u = -0.9; u <= 0.9; u += 0.0137, ++steps) {
      const Vec3 offset{u, 0.6 * u + 0.05 * std::sin(20 * u), 1 - delta};
      const Vec3 xb = xa + offset;
      const ContactGeometry g = narrow_phase(c, xa, Quat{}, c, xb, Quat{}, last.normal, last.simplex, false);
      CAPTURE(u);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(delta).margin(tight));
      CHECK(near(g.normal, {0, 0, 1}, tight));
      CHECK(g.point.z - xa.z == Approx(0.5 - 0.5 * delta).margin(tight));
      CHECK(g.point.x - xa.x >= std::max(-0.5, offset.x - 0.5) - tight);
      CHECK(g.point.x - xa.x <= std::min(0.5, offset.x + 0.5) + tight);
      CHECK(g.point.y - xa.y >= std::max(-0.5, offset.y - 0.5) - tight);
      CHECK(g.point.y - xa.y <= std::min(0.5, offset.y + 0.5) + tight);
      CHECK(g.simplex.n == 4);
      last = g;
    }
    CHECK(steps > 100);
  }
  SECTION("edge on edge") {
    // As in "cubes edge to edge": A's top edge along y, B's bottom edge along x; they cross at
    // (x_a, y_b), whatever the offset along the edges.
    const Quat qa = Quat::from_axis_angle({0, 1, 0}, math::pi / 4);
    const Quat qb = Quat::from_axis_angle({1, 0, 0}, math::pi / 4);
    const Vec3 xa{1, 2, 3};
    ContactGeometry last = narrow_phase(c, xa, qa, c, xa + Vec3{-0.4, -0.45, s2 - delta}, qb);
    int steps = 0;
    for (double u = -0.4; u <= 0.4; u += 0.0071, ++steps) {
      const Vec3 xb = xa + Vec3{u, -1.1 * u, s2 - delta};
      const ContactGeometry g = narrow_phase(c, xa, qa, c, xb, qb, last.normal, last.simplex, false);
      CAPTURE(u);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(delta).margin(tight));
      CHECK(near(g.normal, {0, 0, 1}, tight));
      CHECK(near(g.point, xa + Vec3{0, -1.1 * u, s2 / 2 - delta / 2}, 1e-12));
      last = g;
    }
    CHECK(steps > 100);
  }
}

TEST_CASE("narrow phase: a separated pair returns a separating direction to warm-start with", "[narrow_phase]") {
  std::mt19937_64 rng(17);
  const HostShape a = test::make_random_hull(25, rng), b = test::make_random_hull(12, rng);
  int separated = 0;
  for (int k = 0; k < 500; ++k) {
    const Quat qa = test::random_quat(rng), qb = test::random_quat(rng);
    const Vec3 xa{1, 2, 3}, xb = xa + (0.7 + 0.3 * (k % 10) / 10.0) * 2 * test::random_unit(rng);
    const ContactGeometry g = narrow_phase(a.view(), xa, qa, b.view(), xb, qb);
    if (g.touching || norm(xb - xa) >= a.bounding_radius() + b.bounding_radius()) continue;
    ++separated;
    REQUIRE(std::abs(norm(g.normal) - 1) < 1e-12);
    // h_A(n) + h_B(-n) < 0: the plane normal to n separates them.
    CHECK(test::support_overlap(a, xa, qa, b, xb, qb, g.normal) < 0);
    const ContactGeometry w = narrow_phase(a.view(), xa, qa, b.view(), xb, qb, g.normal);
    CHECK_FALSE(w.touching);
  }
  CHECK(separated > 50);
}

TEST_CASE("narrow phase: polyhedron against a wall triangle", "[narrow_phase][wall]") {
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  const Triangle t = test::make_triangle({-4, -4, 0}, {4, -4, 0}, {0, 4, 0});
  const Vec3 down{0, 0, -1};
  SECTION("face on") {
    for (double delta : {1e-9, 1e-4, 0.1, 0.4}) {
      const ContactGeometry g = narrow_phase_wall(c, Vec3{0.3, -0.2, 0.5 - delta}, Quat{}, t);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(delta).margin(tight));
      CHECK(near(g.normal, down, 0.0));
      CHECK(near(g.point, Vec3{0.3, -0.2, -delta / 2}, tight));
      CHECK(g.feature_a == feature::encode(feature::face, 0));
      CHECK(g.feature_b == feature::encode(feature::face, 0));
    }
    // The spring overlap is the soft-max of the corner depths: a flat face within
    // soft_depth_tol R log 4 = 1.2e-7 of the plane already touches (with that small overlap).
    CHECK_FALSE(narrow_phase_wall(c, Vec3{0.3, -0.2, 0.5 + 1e-6}, Quat{}, t).touching);
    const ContactGeometry hover = narrow_phase_wall(c, Vec3{0.3, -0.2, 0.5 + 1e-8}, Quat{}, t);
    REQUIRE(hover.touching);
    CHECK(hover.spring_overlap() ==
          Approx(-1e-8 + convex_detail::soft_depth_tol * c.bounding_radius * std::log(4.0)).margin(1e-15));
    // A particle behind the wall (centre below the plane) does not touch it.
    CHECK_FALSE(narrow_phase_wall(c, Vec3{0.3, -0.2, -0.2}, Quat{}, t).touching);
  }
  SECTION("edge on") {
    const Quat q = Quat::from_axis_angle({1, 0, 0}, math::pi / 4);
    for (double delta : {1e-9, 1e-3, 0.2}) {
      const ContactGeometry g = narrow_phase_wall(c, Vec3{0.1, 0.2, s2 / 2 - delta}, q, t);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(delta).margin(tight));
      CHECK(near(g.normal, down, 0.0));
      CHECK(near(g.point, Vec3{0.1, 0.2, -delta / 2}, tight));
      CHECK(feature::type_of(g.feature_a) == feature::edge);
    }
  }
  SECTION("vertex on") {
    const Vec3 diag = normalized(Vec3{1, 1, 1});
    const Quat q = Quat::from_axis_angle(cross(diag, down), std::acos(dot(diag, down)));
    for (double delta : {1e-9, 1e-3, 0.2}) {
      const ContactGeometry g = narrow_phase_wall(c, Vec3{-0.5, 0.5, s3 / 2 - delta}, q, t);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(delta).margin(tight));
      CHECK(near(g.normal, down, 0.0));
      CHECK(near(g.point, Vec3{-0.5, 0.5, -delta / 2}, tight));
      CHECK(g.feature_a == feature::encode(feature::vertex, 7));
    }
  }
  SECTION("tilted face: the spring is compressed by the soft-max of the corner depths") {
    // The bottom face tilted by 0.01 rad about y, its corners sunk by 0.01 -+ 0.5 sin 0.01: the
    // two deeper corners tie, 0.01 deeper than the others (10^5 tau): overlap and spring overlap
    // are their depth (the spring overlap plus tau log 2), the point is above their midpoint.
    const double a = 0.01, delta = 0.01;
    const Quat q = Quat::from_axis_angle({0, 1, 0}, a);
    const Vec3 x{0.3, -0.2, 0.5 * std::cos(a) - delta};
    const ContactGeometry g = narrow_phase_wall(c, x, q, t);
    REQUIRE(g.touching);
    const double tau = convex_detail::soft_depth_tol * c.bounding_radius;
    const Vec3 deep_mid = x + rotate(q, Vec3{0.5, 0, -0.5});
    CHECK(g.overlap == Approx(delta + 0.5 * std::sin(a)).margin(tight));
    CHECK(g.spring_overlap() == Approx(g.overlap + tau * std::log(2.0)).margin(tight));
    CHECK(near(g.point, Vec3{deep_mid.x, deep_mid.y, -0.5 * g.overlap}, tight));
    CHECK(near(g.normal, down, 0.0));
  }
  SECTION("a face rocking by less than tau keeps its spring overlap to second order") {
    // Tilts of 1e-10 rad move the corners by up to 7e-11, well inside tau = 8.7e-8: the soft-max
    // is the mean depth plus tau log 4, up to (7e-11)^2 / (2 tau) = 3e-14; the point moves from
    // the face centre towards the deeper corners by about 0.5 (7e-11 / tau) = 4e-4 (the rocking
    // face's restoring torque).
    const double tau = convex_detail::soft_depth_tol * c.bounding_radius;
    const double delta = 1e-4;
    for (double a : {-1e-10, 1e-10}) {
      const Vec3 axis = normalized(Vec3{1, 2, 0});
      const Quat q = Quat::from_axis_angle(axis, a);
      const ContactGeometry g = narrow_phase_wall(c, Vec3{0.3, -0.2, 0.5 - delta}, q, t);
      REQUIRE(g.touching);
      CHECK(g.spring_overlap() == Approx(delta + tau * std::log(4.0)).margin(1e-13));
      const Vec3 shift = g.point - Vec3{0.3, -0.2, -0.5 * g.overlap};
      const Vec3 deeper = cross(a * axis, Vec3{0, 0, 1});  // the side the tilt lowers
      CHECK(std::fabs(shift.z) < 1e-15);
      CHECK(norm(shift) < 1e-3);
      CHECK(dot(shift, deeper) > 0.9 * norm(shift) * norm(deeper));
    }
  }
  SECTION("near the triangle edge: the contact belongs to the triangle under the patch centre") {
    // The edge from (4,-4) to (0,4); a cube straddling it, centre just inside or just outside.
    const Vec3 edge_mid{2, 0, 0};
    const Vec3 out = normalized(Vec3{2, 1, 0});  // outward edge normal in the plane
    const ContactGeometry in = narrow_phase_wall(c, edge_mid - 0.01 * out + Vec3{0, 0, 0.45}, Quat{}, t);
    REQUIRE(in.touching);
    CHECK(in.overlap == Approx(0.05).margin(tight));
    CHECK(near(in.normal, down, 0.0));
    CHECK_FALSE(narrow_phase_wall(c, edge_mid + 0.01 * out + Vec3{0, 0, 0.45}, Quat{}, t).touching);
  }
  SECTION("a flat wall of coplanar triangles acts as one plane") {
    // Square [-4,4]^2 split along its diagonal; cubes (flat, turned, tilted) swept across it.
    const Triangle t1 = test::make_triangle({-4, -4, 0}, {4, -4, 0}, {4, 4, 0});
    const Triangle t2 = test::make_triangle({-4, -4, 0}, {4, 4, 0}, {-4, 4, 0});
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    for (int k = 0; k < 2000; ++k) {
      const Quat q = (k % 3 == 0) ? Quat::from_axis_angle({0, 0, 1}, u(rng)) : test::random_quat(rng);
      const double low = -std::min({rotate(q, {0.5, 0.5, 0.5}).z, rotate(q, {-0.5, 0.5, 0.5}).z,
                                    rotate(q, {0.5, -0.5, 0.5}).z, rotate(q, {-0.5, -0.5, 0.5}).z,
                                    rotate(q, {0.5, 0.5, -0.5}).z, rotate(q, {-0.5, 0.5, -0.5}).z,
                                    rotate(q, {0.5, -0.5, -0.5}).z, rotate(q, {-0.5, -0.5, -0.5}).z});
      const double delta = 0.001 + 0.1 * (u(rng) + 0.6);
      const double s = u(rng);
      const Vec3 x{s + u(rng) * 0.1, s - u(rng) * 0.1, low - delta};
      const ContactGeometry g1 = narrow_phase_wall(c, x, q, t1), g2 = narrow_phase_wall(c, x, q, t2);
      CAPTURE(k);
      REQUIRE(int(g1.touching) + int(g2.touching) == 1);
      const ContactGeometry& g = g1.touching ? g1 : g2;
      CHECK(near(g.normal, down, 0.0));
      CHECK(g.overlap == Approx(delta).margin(1e-12));
    }
  }
  SECTION("rim contacts only on sharp edges, never pointing out of the wall") {
    // Triangle with edge 0 from (-4,-4) to (4,-4) flagged sharp; a cube overhanging that edge by
    // eps, sunk by delta: the rim contact takes the shorter way out.
    const double delta = 0.01;
    for (double eps : {0.003, 0.03}) {
      const Vec3 x{0.0, -4 - 0.5 + eps, 0.5 - delta};
      CHECK_FALSE(narrow_phase_wall(c, x, Quat{}, t).touching);
      const ContactGeometry g = narrow_phase_wall(c, x, Quat{}, t, 1);
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(std::min(eps, delta)).margin(1e-12));
      CHECK(near(g.normal, eps < delta ? Vec3{0, 1, 0} : down, 1e-12));
      CHECK(g.feature_b == (eps < delta ? feature::encode(feature::edge, 0) : feature::encode(feature::face, 0)));
      CHECK_FALSE(narrow_phase_wall(c, x, Quat{}, t, 2).touching);  // another edge flagged
    }
  }
}

TEST_CASE("narrow phase: spheres against closed forms", "[narrow_phase][sphere]") {
  ConvexShapeView sa, sb;
  sa.kind = sb.kind = ShapeKind::sphere;
  sa.radius = sa.bounding_radius = 0.3;
  sb.radius = sb.bounding_radius = 0.5;
  SECTION("sphere - sphere") {
    const Vec3 xa{1, 2, 3}, d = normalized(Vec3{1, -2, 0.5});
    const ContactGeometry g = narrow_phase(sa, xa, Quat{}, sb, xa + 0.7 * d, Quat{});
    REQUIRE(g.touching);
    CHECK(g.overlap == Approx(0.1).margin(1e-15));
    CHECK(near(g.normal, d, 1e-15));
    CHECK(near(g.point, xa + 0.25 * d, 1e-15));
    const ContactGeometry m = narrow_phase(sb, xa + 0.7 * d, Quat{}, sa, xa, Quat{});
    CHECK(near(m.normal, -d, 1e-15));
    CHECK(near(m.point, g.point, 1e-15));
    CHECK_FALSE(narrow_phase(sa, xa, Quat{}, sb, xa + 0.8 * d, Quat{}).touching);
  }
  const HostShape cube = test::make_box(0.5, 0.5, 0.5);
  const ConvexShapeView c = cube.view();
  const Quat q = Quat::from_axis_angle({1, 2, 3}, 0.8);
  const Vec3 xc{-1, 0.5, 2};
  auto world = [&](const Vec3& v) { return xc + rotate(q, v); };
  SECTION("polyhedron - sphere: face, edge, vertex regions and centre inside") {
    struct Case {
      Vec3 centre;  // body frame of the cube
      double overlap;
      Vec3 normal;  // body frame
      int type;
    };
    const double r = sb.radius;
    const Case cases[] = {
        {{0.1, 0.2, 0.5 + 0.4}, r - 0.4, {0, 0, 1}, feature::face},
        {{0.1, 0.5 + 0.3, 0.5 + 0.3}, r - 0.3 * s2, normalized(Vec3{0, 1, 1}), feature::edge},
        {{0.7, 0.7, 0.7}, r - 0.2 * s3, normalized(Vec3{1, 1, 1}), feature::vertex},
        {{0.1, 0.2, 0.4}, r + 0.1, {0, 0, 1}, feature::face},
    };
    for (const Case& k : cases) {
      const ContactGeometry g = narrow_phase(c, xc, q, sb, world(k.centre), Quat{});
      REQUIRE(g.touching);
      CHECK(g.overlap == Approx(k.overlap).margin(1e-14));
      CHECK(near(g.normal, rotate(q, k.normal), 1e-14));
      CHECK(feature::type_of(g.feature_a) == k.type);
      CHECK(feature::type_of(g.feature_b) == feature::none);
      // Mid-way between the cube's surface point and the sphere's deepest point.
      const Vec3 surface = world(k.centre) - (r - k.overlap) * rotate(q, k.normal);
      CHECK(near(g.point, surface - 0.5 * k.overlap * rotate(q, k.normal), 1e-14));
      const ContactGeometry m = narrow_phase(sb, world(k.centre), Quat{}, c, xc, q);
      CHECK(m.overlap == g.overlap);
      CHECK(near(m.normal, -g.normal, 0.0));
      CHECK(m.feature_b == g.feature_a);
    }
    CHECK_FALSE(narrow_phase(c, xc, q, sb, world({0.7, 0.7, 0.7 + 0.3}), Quat{}).touching);
    CHECK_FALSE(narrow_phase(c, xc, q, sb, world({0.1, 0.2, 1.0 + 1e-9}), Quat{}).touching);
  }
  SECTION("sphere - triangle: face, sharp edge and vertex, one-sided") {
    const Triangle t = test::make_triangle({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
    const double r = sa.radius;
    const ContactGeometry f = narrow_phase_wall(sa, {0.5, 0.5, 0.2}, Quat{}, t);
    REQUIRE(f.touching);
    CHECK(f.overlap == Approx(0.1).margin(1e-15));
    CHECK(near(f.normal, {0, 0, -1}, 0.0));
    CHECK(near(f.point, {0.5, 0.5, 0.05}, 1e-15));
    CHECK_FALSE(narrow_phase_wall(sa, {0.5, 0.5, -0.2}, Quat{}, t).touching);  // behind
    // Beside edge 0 (y = 0): only when flagged sharp.
    const Vec3 xe{1.0, -0.1, 0.2};
    CHECK_FALSE(narrow_phase_wall(sa, xe, Quat{}, t).touching);
    const ContactGeometry e = narrow_phase_wall(sa, xe, Quat{}, t, 1);
    REQUIRE(e.touching);
    CHECK(e.overlap == Approx(r - std::sqrt(0.05)).margin(1e-15));
    CHECK(near(e.normal, normalized(Vec3{0, 0.1, -0.2}), 1e-15));
    CHECK(e.feature_b == feature::encode(feature::edge, 0));
    // Beyond vertex 0: active when edge 0 or edge 2 is sharp.
    const Vec3 xv{-0.1, -0.1, 0.1};
    CHECK_FALSE(narrow_phase_wall(sa, xv, Quat{}, t, 2).touching);
    const ContactGeometry v = narrow_phase_wall(sa, xv, Quat{}, t, 4);
    REQUIRE(v.touching);
    CHECK(v.overlap == Approx(r - std::sqrt(0.03)).margin(1e-15));
    CHECK(v.feature_b == feature::encode(feature::vertex, 0));
  }
}

// A wall face contact must be energy-consistent: the contact law compresses its spring by
// spring_overlap() and applies the force along the normal at `point`, so the work the bodies do
// on the spring, F (n . v(point)) dt, equals the spring's own F ds only if spring_overlap()
// changes at the rate n . v(point) under every rigid motion of the particle. A spring overlap
// that changes faster than the point approaches stores energy that nobody supplied (the drop
// weight squeezes, cases/verification/driver/Verification.cpp, reached 1.6 times the weight's
// energy that way).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "kernels/NarrowPhase.hpp"
#include "test_narrow_phase_shapes.hpp"

using namespace oredem;
using test::HostShape;

namespace {

// The pose of a body moving rigidly with velocity v and angular velocity w (world frame, about
// the centre x) for time dt.
void advance(const Vec3& x, const Quat& q, const Vec3& v, const Vec3& w, double dt, Vec3& x1, Quat& q1) {
  x1 = x + dt * v;
  const double a = norm(w) * dt;
  q1 = a != 0 ? Quat::from_axis_angle(w / norm(w), a) * q : q;
}

// Relative mismatch between the spring overlap's rate (central differences) and the approach
// rate of the contact point, -(wall normal) . v(point), for one pose and rigid motion.
// Returns -1 when the contact is not a face contact at all three poses.
double rate_mismatch(const ConvexShapeView& s, const Vec3& x, const Quat& q, const Triangle& t, const Vec3& v,
                     const Vec3& w, double h) {
  Vec3 xp, xm;
  Quat qp, qm;
  advance(x, q, v, w, h, xp, qp);
  advance(x, q, v, w, -h, xm, qm);
  const ContactGeometry g = narrow_phase_wall(s, x, q, t);
  const ContactGeometry gp = narrow_phase_wall(s, xp, qp, t);
  const ContactGeometry gm = narrow_phase_wall(s, xm, qm, t);
  if (!g.touching || !gp.touching || !gm.touching) return -1;
  if (feature::type_of(g.feature_b) != feature::face) return -1;
  const double rate = (gp.spring_overlap() - gm.spring_overlap()) / (2 * h);
  const double approach = dot(g.normal, v + cross(w, g.point - x));
  const double scale = norm(v) + norm(w) * s.bounding_radius;
  return std::fabs(rate - approach) / scale;
}

}  // namespace

TEST_CASE("wall face contact: the spring overlap changes at the rate the contact point approaches",
          "[narrow_phase][wall][energy]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Triangle t = test::make_triangle({-5, -5, 0}, {5, -5, 0}, {0, 5, 0});
  const double h = 1e-7;

  SECTION("random 25-vertex hulls sunk 1-10% of their radius, random rigid motions") {
    // Tilted patches of several submerged vertices at different depths: the configurations a
    // squeezed particle rocks through. (The depth-weighted spring overlap sum d^2 / sum d at the
    // depth-weighted centroid, used before, missed the rate by more than 1e-5 in 1447 of these
    // 3000 poses, by up to 85%.)
    const HostShape a = test::make_random_hull(25, rng);
    const ConvexShapeView s = a.view();
    int checked = 0;
    double worst = 0;
    for (int k = 0; k < 3000; ++k) {
      const Quat q = test::random_quat(rng);
      const double depth = (0.01 + 0.09 * std::fabs(u(rng))) * s.bounding_radius;
      const double low = test::support_world(a, Vec3{}, q, Vec3{0, 0, -1});
      const Vec3 x{0.5 * u(rng), 0.5 * u(rng), low - depth};
      const Vec3 v{u(rng), u(rng), u(rng)}, w{u(rng), u(rng), u(rng)};
      const double m = rate_mismatch(s, x, q, t, v, w, h);
      if (m < 0) continue;
      ++checked;
      worst = std::max(worst, m);
    }
    INFO("face contacts checked " << checked << ", worst relative mismatch " << worst);
    CHECK(checked > 2000);
    CHECK(worst < 1e-5);
  }

  SECTION("a cube resting on a face, rocking and sliding") {
    // The four bottom corners tie: the soft-max spring overlap is smooth there and its rate is
    // the approach of the face centre.
    const HostShape cube = test::make_box(0.5, 0.5, 0.5);
    const ConvexShapeView s = cube.view();
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
      const Quat q = Quat::from_axis_angle({0, 0, 1}, u(rng));
      const Vec3 x{u(rng), u(rng), 0.5 - 1e-4};
      const Vec3 v{u(rng), u(rng), u(rng)}, w{u(rng), u(rng), u(rng)};
      // The corners move by ~1e-9 in the difference, well inside tau = 8.7e-8.
      const double m = rate_mismatch(s, x, q, t, v, w, 1e-9);
      REQUIRE(m >= 0);
      worst = std::max(worst, m);
    }
    CHECK(worst < 1e-5);
  }
}

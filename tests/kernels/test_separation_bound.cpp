// The separation bound of kernels/SeparationBound.hpp against brute force: a pair that the bound
// keeps apart is apart along the axis that separated it, whatever the bodies did since (random
// walks of translations and rotations until the bound lets go); and the bound is not loose
// enough to be vacuous (walks end in a retest), nor could it leave out the rotation term (a bound
// of the translations alone keeps pairs apart that touch along the axis: the test would see it).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "kernels/NarrowPhase.hpp"
#include "kernels/SeparationBound.hpp"
#include "test_narrow_phase_shapes.hpp"

using namespace oredem;
using test::HostShape;

TEST_CASE("separation bound: the trial-axis gap is the gap of the projections", "[narrow_phase][separation]") {
  std::mt19937_64 rng(5);
  const HostShape a = test::make_box(0.5, 0.4, 0.3), b = test::make_random_hull(25, rng);
  const ConvexShapeView va = a.view(), vb = b.view();
  std::uniform_real_distribution<double> u(0.4, 1.0);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 xa = Vec3{0.1, -0.2, 0.3}, xb = xa + u(rng) * (a.bounding_radius() + b.bounding_radius()) * test::random_unit(rng);
    const Quat qa = test::random_quat(rng), qb = test::random_quat(rng);
    const ContactGeometry first = contact_polyhedra(va, xa, qa, vb, xb, qb);
    if (first.touching) {
      CHECK(first.separation == 0);
      continue;
    }
    // GJK's separating direction as the next step's trial axis: the trial test separates along it.
    const ContactGeometry g = contact_polyhedra(va, xa, qa, vb, xb, qb, first.normal);
    REQUIRE(!g.touching);
    const double overlap = test::support_overlap(a, xa, qa, b, xb, qb, first.normal);
    const double L = a.bounding_radius() + b.bounding_radius();
    if (overlap < 0) {
      CHECK(g.separation == Approx(-overlap).epsilon(0).margin(1e-13 * L));  // the margin alone
      ++checked;
    } else {
      CHECK(g.separation == 0);  // touching within the tolerance along the axis: no gap to keep
    }
    // The same pair the other way round: the same gap.
    const ContactGeometry swapped = contact_polyhedra(vb, xb, qb, va, xa, qa, -first.normal);
    CHECK(swapped.separation == g.separation);
  }
  CHECK(checked > 500);
}

TEST_CASE("separation bound: a pair it keeps apart is apart along its axis (random walks)", "[narrow_phase][separation]") {
  std::mt19937_64 rng(11);
  // A compact box, an elongated box (its ends sweep far when it turns) and a 25-vertex hull.
  const std::vector<HostShape> shapes{test::make_box(0.5, 0.4, 0.3), test::make_box(1.0, 0.15, 0.15),
                                      test::make_random_hull(25, rng)};
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int kept = 0, let_go = 0, walks = 0, translation_only_wrong = 0, rotation_steps = 0;
  for (int w = 0; w < 3000; ++w) {
    const HostShape& a = shapes[w % 3];
    const HostShape& b = shapes[(w / 3) % 3];
    const ConvexShapeView va = a.view(), vb = b.view();
    const double ra = a.bounding_radius(), rb = b.bounding_radius();
    Vec3 xa{0, 0, 0}, xb = (0.5 + 0.5 * u01(rng)) * (ra + rb) * test::random_unit(rng);
    Quat qa = test::random_quat(rng), qb = test::random_quat(rng);
    const ContactGeometry first = contact_polyhedra(va, xa, qa, vb, xb, qb);
    if (first.touching) continue;
    const Vec3 axis = first.normal;
    const ContactGeometry g = contact_polyhedra(va, xa, qa, vb, xb, qb, axis);
    if (!(g.separation > 0)) continue;
    ++walks;
    std::int64_t path_a = 0, path_b = 0, tpath_a = 0, tpath_b = 0;  // tpath: translations only
    const std::int64_t horizon = separation_horizon(g.separation, path_a, path_b);
    // Each walk moves the bodies steadily (so that its path is about its displacement and the
    // bodies do come together): A along a direction near the axis, B against it, each turning about
    // an axis of its own; by translations, turns, or both, steps of the order of a tenth of the gap.
    const int mode = w % 7 < 2 ? 0 : w % 7 < 5 ? 1 : 2;  // 0 translate, 1 turn, 2 both
    const double step = 0.1 * g.separation * (0.5 + u01(rng));
    const Vec3 dir_a = normalized(axis + 0.5 * test::random_unit(rng)), dir_b = -normalized(axis + 0.5 * test::random_unit(rng));
    const Vec3 turn_a = test::random_unit(rng), turn_b = test::random_unit(rng);
    bool released = false;
    for (int s = 0; s < 200; ++s) {
      const Vec3 xa0 = xa, xb0 = xb;
      const Quat qa0 = qa, qb0 = qb;
      if (mode != 1) {
        xa += step * dir_a;
        xb += step * dir_b;
      }
      if (mode != 0) {
        qa = normalized(Quat::from_axis_angle(turn_a, step / ra) * qa);
        qb = normalized(Quat::from_axis_angle(turn_b, step / rb) * qb);
      }
      path_a += path_units_up(motion_bound(xa, qa, xa0, qa0, ra));
      path_b += path_units_up(motion_bound(xb, qb, xb0, qb0, rb));
      tpath_a += path_units_up(norm(xa - xa0));
      tpath_b += path_units_up(norm(xb - xb0));
      const double overlap = test::support_overlap(a, xa, qa, b, xb, qb, axis);  // brute force, every vertex
      if (still_apart(horizon, tpath_a, tpath_b) && overlap >= 0) {
        ++translation_only_wrong;
        break;
      }
      if (released) continue;
      if (!still_apart(horizon, path_a, path_b)) {
        ++let_go;
        released = true;
        continue;
      }
      ++kept;
      rotation_steps += mode != 0;
      INFO("walk " << w << " step " << s << ": overlap along the axis " << overlap << ", gap at the start "
                   << g.separation);
      REQUIRE(overlap < 0);
      REQUIRE(!contact_polyhedra(va, xa, qa, vb, xb, qb, axis).touching);
    }
  }
  INFO(walks << " walks, " << kept << " steps kept apart (" << rotation_steps << " with turns), " << let_go
              << " let go; translations only would keep " << translation_only_wrong << " touching along the axis");
  CHECK(walks > 1000);
  CHECK(kept > 3 * walks);
  CHECK(rotation_steps > kept / 2);
  // The bound lets go: walks of steps a tenth of the gap reach it within the 200 steps.
  CHECK(let_go > 0.9 * walks);
  // Without the rotation term the bound would keep pairs apart that are not: the test sees it.
  CHECK(translation_only_wrong > 0);
}

// Damage (3.19)-(3.20): the bracketed Newton solver against mpmath roots (tests/breakage/
// BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp)
// and against the equation itself.
#include <catch2/catch.hpp>

#include <cmath>

#include "breakage/Damage.hpp"
#include "tests/breakage/BreakageReference.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;
using oredem::breakage::test::rel_diff;

namespace {
// (3.20) residual written here independently of the library.
double residual(double D, double r, double g) { return D - std::pow(2 * g / (2 * g + 5 - 5 * D) * r, 2 * g / 5); }
}  // namespace

TEST_CASE("damage D* matches mpmath roots of (3.20)", "[breakage][damage]") {
  for (const auto& row : reference::kDamage) {
    const DamageResult res = solve_damage(row[1], row[0]);
    INFO("gamma " << row[0] << " Ek/E " << row[1] << " ref " << row[2] << " got " << res.damage);
    CHECK(res.converged);
    CHECK_FALSE(res.breaks);
    // relative 1e-12 (the conditioning near Ek/E = 1 costs a few digits: dD/dr ~ 1/(1-D))
    CHECK(rel_diff(res.damage, row[2]) < 1e-12);
  }
}

TEST_CASE("damage D* satisfies (3.20) to 1e-12 over Ek/E up to 0.9999 and gamma 2.5-10", "[breakage][damage]") {
  int worst_iterations = 0;
  for (double g = 2.5; g <= 10.0 + 1e-12; g += 0.25) {
    for (int i = 1; i <= 400; ++i) {
      const double r = i < 400 ? i / 400.0 * 0.9999 : 0.9999;
      const DamageResult res = solve_damage(r, g);
      INFO("gamma " << g << " Ek/E " << r);
      REQUIRE(res.converged);
      CHECK(res.damage >= 0.0);
      CHECK(res.damage < 1.0);
      CHECK(std::fabs(residual(res.damage, r, g)) < 1e-12);
      worst_iterations = std::max(worst_iterations, res.iterations);
    }
  }
  CHECK(worst_iterations < kDamageMaxIterations);
}

TEST_CASE("damage converges near Ek/E = 1 and signals breakage at and above it", "[breakage][damage]") {
  for (double g : {2.5, 5.0, 10.0}) {
    double prev = 0.0;
    for (double eps : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14}) {
      const double r = 1.0 - eps;
      const DamageResult res = solve_damage(r, g);
      INFO("gamma " << g << " 1 - Ek/E " << eps);
      CHECK(res.converged);
      CHECK(std::fabs(residual(res.damage, r, g)) < 1e-12);
      CHECK(res.damage > prev);  // D* grows toward 1 as Ek/E -> 1
      prev = res.damage;
    }
    CHECK(prev > 0.999);
    for (double r : {1.0, 1.5, 1e10}) {
      const DamageResult res = solve_damage(r, g);
      CHECK(res.breaks);
      CHECK_FALSE(res.converged);
    }
    const DamageResult none = solve_damage(0.0, g);
    CHECK(none.damage == 0.0);
    CHECK(none.converged);
    CHECK_FALSE(none.breaks);
  }
  CHECK(solve_damage(std::nan(""), 5.0).breaks);
}

TEST_CASE("damage is monotone in Ek/E and decreasing in gamma; E_n = E_{n-1}(1 - D)", "[breakage][damage]") {
  for (double r : {0.1, 0.5, 0.9, 0.99}) {
    const double d25 = solve_damage(r, 2.5).damage;
    const double d5 = solve_damage(r, 5.0).damage;
    const double d10 = solve_damage(r, 10.0).damage;
    CHECK(d25 > d5);  // larger gamma: less damage below the fracture energy
    CHECK(d5 > d10);
    CHECK(solve_damage(r + 0.001, 5.0).damage > d5);
  }
  CHECK(damaged_fracture_energy(100.0, 0.25) == 75.0);
  const double e1 = fracture_energy_after_event(80.0, 40.0, 5.0);
  const double d = solve_damage(0.5, 5.0).damage;
  CHECK(e1 == Approx(80.0 * (1 - d)).epsilon(1e-15));
  CHECK(fracture_energy_after_event(80.0, 80.0, 5.0) == 0.0);  // that event breaks it
}

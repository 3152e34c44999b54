// The regularized incomplete beta function against mpmath's betainc over the (alpha, beta) of
// the four ores (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "breakage/IncompleteBeta.hpp"
#include "tests/breakage/BreakageReference.hpp"

using namespace oredem::breakage;

TEST_CASE("incomplete beta matches mpmath to 1e-10 for every ore's (alpha, beta)", "[breakage][beta]") {
  double worst = 0.0;
  for (const auto& row : reference::kIncompleteBeta) {
    const double v = incomplete_beta(row[0], row[1], row[2]);
    INFO("a " << row[0] << " b " << row[1] << " x " << row[2] << " ref " << row[3] << " got " << v);
    CHECK(std::fabs(v - row[3]) < 1e-10);
    if (row[3] > 1e-300) CHECK(std::fabs(v - row[3]) / row[3] < 1e-9);  // small values keep their digits too
    worst = std::max(worst, std::fabs(v - row[3]));
  }
  WARN("worst absolute error of I_x(a,b): " << worst);
}

TEST_CASE("incomplete beta: limits, symmetry and closed forms", "[breakage][beta]") {
  CHECK(incomplete_beta(0.5, 2.0, 0.0) == 0.0);
  CHECK(incomplete_beta(0.5, 2.0, -0.1) == 0.0);
  CHECK(incomplete_beta(0.5, 2.0, 1.0) == 1.0);
  CHECK(incomplete_beta(0.5, 2.0, 1.5) == 1.0);
  for (double x : {1e-6, 0.01, 0.3, 0.5, 0.77, 0.999}) {
    for (double a : {0.08, 0.5, 1.0, 1.92}) {
      for (double b : {0.22, 1.0, 3.0, 13.87}) {
        INFO("a " << a << " b " << b << " x " << x);
        CHECK(incomplete_beta(a, b, x) + incomplete_beta(b, a, 1.0 - x) == Approx(1.0).margin(1e-13));
      }
    }
    CHECK(incomplete_beta(1.0, 1.0, x) == Approx(x).epsilon(1e-14));                        // uniform
    CHECK(incomplete_beta(2.0, 1.0, x) == Approx(x * x).epsilon(1e-13));                    // x^2
    CHECK(incomplete_beta(1.0, 3.0, x) == Approx(-std::expm1(3.0 * std::log1p(-x))).epsilon(1e-13));
    CHECK(incomplete_beta(0.5, 0.5, x) == Approx(2.0 / M_PI * std::asin(std::sqrt(x))).epsilon(1e-13));  // arcsine
  }
  // monotone in x
  double prev = 0.0;
  for (int i = 1; i < 1000; ++i) {
    const double v = incomplete_beta(0.19, 7.78, i / 1000.0);
    CHECK(v >= prev);
    prev = v;
  }
}

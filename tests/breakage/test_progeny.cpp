// Progeny: t10 forms (3.43), (3.44), the UFRJ t10 (3.23) with E50b (3.25), t_n (3.26), and the
// cumulative progeny distribution, against mpmath (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "breakage/FractureEnergy.hpp"
#include "breakage/Population.hpp"
#include "breakage/Progeny.hpp"
#include "tests/breakage/BreakageReference.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;
using oredem::breakage::test::ore_parameters;
using oredem::breakage::test::rel_diff;

TEST_CASE("primary and discrete t10 (3.43)-(3.44)", "[breakage][progeny]") {
  for (int ore = 0; ore < test::kNumOres; ++ore) {
    const TavaresParameters p = ore_parameters(ore);
    CHECK(rel_diff(primary_t10(p), p.A * (1.0 - std::exp(-p.b_prime))) < 1e-14);
    CHECK(discrete_t10(p, 1.0) == primary_t10(p));
    CHECK(rel_diff(discrete_t10(p, 3.7), p.A * (1.0 - std::exp(-p.b_prime * 3.7))) < 1e-14);
    CHECK(discrete_t10(p, 0.0) == 0.0);
    CHECK(discrete_t10(p, 1e9) == Approx(p.A).epsilon(1e-15));
  }
}

TEST_CASE("UFRJ single impact: P0, E50b (3.25), t10 (3.23), tn (3.26) match mpmath", "[breakage][progeny]") {
  for (const auto& row : reference::kUfrj) {
    TavaresParameters p = ore_parameters(static_cast<int>(row[0]));
    const double d = row[1], ek = row[3];
    p.e_max = row[2];
    INFO("ore " << row[0] << " d " << d << " Emax " << p.e_max << " Ek " << ek);
    CHECK(rel_diff(single_impact_fraction_broken(p, d, ek), row[4]) < 1e-12);
    CHECK(rel_diff(broken_median_fracture_energy(p, ek, d), row[5]) < 1e-12);
    double tn[kNumTn];
    const double t10 = single_impact_t_values(p, d, ek, tn);
    CHECK(rel_diff(t10, row[6]) < 1e-12);
    CHECK(rel_diff(ufrj_t10(p, ek, d), row[6]) < 1e-12);
    for (int k = 0; k < kNumTn; ++k) {
      INFO("n = " << tn_ratio(k));
      CHECK(std::fabs(tn[k] - row[7 + k]) < 1e-8);  // percent: I_x to 1e-10
    }
  }
}

TEST_CASE("E50b = E50 when P0(Ek) = 1, and the limit P0 -> 0", "[breakage][progeny]") {
  TavaresParameters p = ore_parameters(0);
  const double d = 5.5e-3;
  const double e50 = median_fracture_energy(p, d);
  CHECK(fracture_energy_cdf(p, 1e9, d) == 1.0);
  CHECK(broken_median_fracture_energy(p, 1e9, d) == Approx(e50).epsilon(1e-15));
  p.e_max = 2000.0;  // beyond the toughest particle: the median at that size, E50 Emax/(Emax+E50)
  CHECK(broken_median_fracture_energy(p, 2500.0, d) == Approx(e50 * 2000.0 / (2000.0 + e50)).epsilon(1e-15));
  CHECK(ufrj_t10(p, 2500.0, d) == Approx(discrete_t10(p, 2500.0 / (e50 * 2000.0 / (2000.0 + e50)))).epsilon(1e-14));
  p.e_max = 0.0;
  CHECK(ufrj_t10(p, 0.0, d) == primary_t10(p));
  CHECK(ufrj_t10(p, 1e-12, d) == primary_t10(p));                              // P0 underflows to 0
  CHECK(ufrj_t10(p, 1e-3, d) == Approx(primary_t10(p)).epsilon(0.1));          // and tends to it
  // t10 increases with Ek
  double prev = 0.0;
  for (double ek = 10.0; ek < 1e5; ek *= 1.5) {
    const double t = ufrj_t10(p, ek, d);
    CHECK(t > prev);
    prev = t;
  }
}

TEST_CASE("progeny distribution matches the mpmath interpolation, is monotone, 100 at d", "[breakage][progeny]") {
  for (const auto& row : reference::kProgeny) {
    const TavaresParameters p = ore_parameters(static_cast<int>(row[0]));
    const ProgenyDistribution dist = make_progeny_distribution(p, 37.5e-3, row[1]);
    INFO("ore " << row[0] << " t10 " << row[1] << " size " << row[2]);
    CHECK(std::fabs(dist.cumulative_passing(row[2]) - row[3]) < 1e-8);
  }
  for (int ore = 0; ore < test::kNumOres; ++ore) {
    const TavaresParameters p = ore_parameters(ore);
    for (double t10 : {0.5, 5.0, 20.0, 45.0, 67.0}) {
      const double d = 20e-3;
      const ProgenyDistribution dist = make_progeny_distribution(p, d, t10);
      CHECK(dist.cumulative_passing(d) == 100.0);
      CHECK(dist.cumulative_passing(2 * d) == 100.0);
      CHECK(dist.cumulative_passing(d / 10) == Approx(t10).epsilon(1e-14));
      CHECK(dist.cumulative_passing(0.0) == 0.0);
      CHECK(dist.cumulative_passing(d * 1e-9) < dist.cumulative_passing(d / 75));
      CHECK(dist.tail_exponent >= kMinProgenyTailExponent);
      double prev = 100.0;
      for (double s = d; s > d * 1e-6; s /= 1.01) {
        const double v = dist.cumulative_passing(s);
        CHECK(v <= prev + 1e-12);
        prev = v;
      }
      for (int k = 1; k < ProgenyDistribution::kNumPoints; ++k) CHECK(dist.passing[k] <= dist.passing[k - 1]);
    }
  }
}

TEST_CASE("truncated progeny distribution is renormalized above the minimum size", "[breakage][progeny]") {
  const TavaresParameters p = ore_parameters(0);
  const double d = 37.5e-3;
  const ProgenyDistribution dist = make_progeny_distribution(p, d, 20.0);
  const double x = d / 20.0;  // r_b = 1/20
  const TruncatedProgenyDistribution t = truncate_progeny(dist, x);
  CHECK(t.cumulative_passing(x * 0.999) == 0.0);
  CHECK(t.cumulative_passing(x) == Approx(0.0).margin(1e-12));
  CHECK(t.cumulative_passing(d) == 100.0);
  const double px = dist.cumulative_passing(x);
  for (double s : {d / 1.3, d / 3.0, d / 10.0, d / 15.0}) {
    CHECK(t.cumulative_passing(s) == Approx(100.0 * (dist.cumulative_passing(s) - px) / (100.0 - px)).epsilon(1e-14));
    // the mass ratio between two sizes above x is unchanged by the renormalization
    CHECK((100.0 - t.cumulative_passing(s)) / (100.0 - t.cumulative_passing(d / 1.2)) ==
          Approx((100.0 - dist.cumulative_passing(s)) / (100.0 - dist.cumulative_passing(d / 1.2))).epsilon(1e-12));
  }
  const TruncatedProgenyDistribution all = truncate_progeny(dist, 2 * d);  // nothing above x
  CHECK(all.cumulative_passing(3 * d) == 100.0);
  CHECK(all.cumulative_passing(d) == 0.0);
}

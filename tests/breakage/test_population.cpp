// Population results of the analytical model (spec section 5): the exact cumulative fraction
// broken after repeated impacts against mpmath (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp)
// and against a Monte Carlo population damaged impact by impact.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "breakage/Population.hpp"
#include "tests/breakage/BreakageReference.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;
using oredem::breakage::test::ore_parameters;

namespace {

constexpr int kImpacts = 20;

// Monte Carlo through the common model interface: n particles of size d, each given its initial
// state from a uniform, hit kImpacts times at ek; returns the cumulative fraction broken after
// each impact.
template <class Model>
std::vector<double> monte_carlo(const Model& m, double d, double ek, int n, std::uint64_t seed) {
  std::vector<int> broken_at(kImpacts, 0);
  for (int i = 0; i < n; ++i) {
    double state = m.initial_state(d, counter_uniform(seed, static_cast<std::uint64_t>(i)));
    for (int k = 0; k < kImpacts; ++k) {
      const double u = counter_uniform(seed + 1, static_cast<std::uint64_t>(i) * kImpacts + k);
      if (m.breaks(state, d, ek, u)) {
        ++broken_at[k];
        break;
      }
      state = m.state_after_event(state, d, ek);
    }
  }
  std::vector<double> cum(kImpacts);
  int total = 0;
  for (int k = 0; k < kImpacts; ++k) {
    total += broken_at[k];
    cum[k] = static_cast<double>(total) / n;
  }
  return cum;
}

// (3.20) solved here independently of the library: Newton from D = 0. f(D) = D - H(D) is concave
// and increasing near the root for gamma >= 2.5, so the iterates rise monotonically to it.
double explicit_damage(double r, double g) {
  double D = 0.0;
  for (int it = 0; it < 200; ++it) {
    const double den = 2 * g + 5 - 5 * D;
    const double h = std::pow(2 * g / den * r, 2 * g / 5);
    const double step = (D - h) / (1 - 2 * g * h / den);
    D -= step;
    if (std::fabs(step) < 1e-14) break;
  }
  return D;
}

// Monte Carlo for Tavares written out explicitly: E0 drawn from P0, then impact by impact: breaks
// when Ek >= E, else E <- E (1 - D*(Ek/E)) with the damage solved above.
std::vector<double> explicit_tavares_monte_carlo(const TavaresParameters& p, double d, double ek, int n,
                                                 std::uint64_t seed) {
  std::vector<double> cum(kImpacts, 0.0);
  for (int i = 0; i < n; ++i) {
    double e = fracture_energy_quantile(p, counter_uniform(seed, static_cast<std::uint64_t>(i)), d);
    for (int k = 0; k < kImpacts; ++k) {
      if (ek >= e) {
        for (int j = k; j < kImpacts; ++j) cum[j] += 1.0 / n;
        break;
      }
      e *= 1.0 - explicit_damage(ek / e, p.gamma);
    }
  }
  return cum;
}

TavaresModel model_for(int ore, double gamma) {
  TavaresModel m{ore_parameters(ore)};
  m.params.gamma = gamma;
  return m;
}

}  // namespace

TEST_CASE("repeated impacts: exact cumulative broken matches mpmath (copper, limestone #1, gamma 2.5-10)",
          "[breakage][population]") {
  for (const auto& row : reference::kRepeatedImpacts) {
    const TavaresModel m = model_for(static_cast<int>(row[0]), row[3]);
    double cum[kImpacts], ecrit[kImpacts];
    REQUIRE(repeated_impact_broken(m, row[1], row[2], kImpacts, cum, ecrit));
    for (int k = 0; k < kImpacts; ++k) {
      INFO("ore " << row[0] << " Ek " << row[2] << " gamma " << row[3] << " impact " << k + 1);
      CHECK(std::fabs(cum[k] - row[4 + k]) < 1e-10);
      if (k > 0) CHECK(ecrit[k] > ecrit[k - 1]);
    }
  }
}

TEST_CASE("repeated impacts: the once-damaged map E0 -> E0(1 - D(Ek/E0)) is increasing", "[breakage][population]") {
  for (double gamma : {2.5, 5.0, 5.4, 10.0}) {
    for (double ek : {9.4, 85.6}) {
      double prev = 0.0;
      for (int i = 1; i <= 4000; ++i) {
        const double e0 = ek * std::pow(1e4, i / 4000.0);
        const double g = once_damaged_fracture_energy(e0, ek, gamma);
        INFO("gamma " << gamma << " Ek " << ek << " E0 " << e0);
        CHECK(g > prev);
        CHECK(g <= e0);
        prev = g;
      }
    }
  }
}

TEST_CASE("repeated impacts: exact result agrees with a 1e5-particle Monte Carlo within 0.01", "[breakage][population]") {
  struct Case {
    int ore;
    double d, ek;
  };
  const Case cases[] = {{0, 37.5e-3, 85.6}, {2, 37.5e-3, 9.4}};
  for (const Case& c : cases) {
    const TavaresModel m = model_for(c.ore, ore_parameters(c.ore).gamma);
    double exact[kImpacts];
    REQUIRE(repeated_impact_broken(m, c.d, c.ek, kImpacts, exact));
    const std::vector<double> mc = explicit_tavares_monte_carlo(m.params, c.d, c.ek, 100000, 2024 + c.ore);
    // the same population through the library's common model interface
    const std::vector<double> mc_interface = monte_carlo(m, c.d, c.ek, 100000, 2024 + c.ore);
    for (int k = 0; k < kImpacts; ++k) {
      INFO(test::kOreNames[c.ore] << " impact " << k + 1 << " exact " << exact[k] << " MC " << mc[k]
                                  << " MC (interface) " << mc_interface[k]);
      CHECK(std::fabs(exact[k] - mc[k]) < 0.01);
      CHECK(std::fabs(exact[k] - mc_interface[k]) < 0.01);
    }
    // the test can fail: without damage the Monte Carlo stays at P0(Ek) after the first impact
    CHECK(exact[kImpacts - 1] - exact[0] > 0.1);
  }
}

TEST_CASE("impacts at varying energies: equal energies give repeated_impact_broken, varying ones a Monte Carlo",
          "[breakage][population]") {
  const double d = 37.5e-3;
  for (int ore : {0, 2}) {
    const TavaresModel m = model_for(ore, ore_parameters(ore).gamma);
    const double ek = ore == 0 ? 85.6 : 9.4;
    double same[kImpacts], exact[kImpacts], energies[kImpacts];
    for (double& e : energies) e = ek;
    REQUIRE(varying_impacts_broken(m, d, energies, kImpacts, same));
    REQUIRE(repeated_impact_broken(m, d, ek, kImpacts, exact));
    for (int k = 0; k < kImpacts; ++k) CHECK(same[k] == Approx(exact[k]).epsilon(1e-12));
    // Energies that vary (a weak impact after a strong one does nothing, a strong one after weak
    // ones breaks the damaged particles): against the explicit process, E0 drawn, damaged impact by
    // impact, 1e5 particles (standard error at most 0.0016).
    for (int k = 0; k < kImpacts; ++k) energies[k] = ek * (0.4 + 0.9 * ((k * 7) % 11) / 10.0);
    double varying[kImpacts];
    REQUIRE(varying_impacts_broken(m, d, energies, kImpacts, varying));
    std::vector<double> mc(kImpacts, 0.0);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
      double e = fracture_energy_quantile(m.params, counter_uniform(7000 + ore, static_cast<std::uint64_t>(i)), d);
      for (int k = 0; k < kImpacts; ++k) {
        if (energies[k] >= e) {
          for (int j = k; j < kImpacts; ++j) mc[j] += 1.0 / n;
          break;
        }
        e *= 1.0 - explicit_damage(energies[k] / e, m.params.gamma);
      }
    }
    for (int k = 0; k < kImpacts; ++k) {
      INFO(test::kOreNames[ore] << " impact " << k + 1 << " at " << energies[k] << " J/kg: exact " << varying[k]
                                << " MC " << mc[k]);
      CHECK(std::fabs(varying[k] - mc[k]) < 0.01);
      if (k > 0) CHECK(varying[k] >= varying[k - 1]);
    }
    // Not the equal-energy curve at the mean energy: the test can tell the energies apart.
    double mean_e = 0;
    for (double e : energies) mean_e += e / kImpacts;
    double at_mean[kImpacts];
    REQUIRE(repeated_impact_broken(m, d, mean_e, kImpacts, at_mean));
    CHECK(std::fabs(at_mean[2] - varying[2]) > 0.02);
  }
}

TEST_CASE("repeated impacts: larger gamma means less damage per impact, fewer broken", "[breakage][population]") {
  // From (3.20): D* = [2g/(2g+5-5D) Ek/E]^(2g/5) with a base below 1, so a larger exponent 2g/5
  // gives a smaller D* (checked directly in test_damage.cpp): larger gamma -> less damage.
  const double d = 37.5e-3, ek = 9.4;
  double lo[kImpacts], mid[kImpacts], hi[kImpacts];
  REQUIRE(repeated_impact_broken(model_for(2, 2.5), d, ek, kImpacts, lo));
  REQUIRE(repeated_impact_broken(model_for(2, 5.4), d, ek, kImpacts, mid));
  REQUIRE(repeated_impact_broken(model_for(2, 10.0), d, ek, kImpacts, hi));
  CHECK(lo[0] == mid[0]);  // the first impact does not depend on gamma
  CHECK(mid[0] == hi[0]);
  for (int k = 1; k < kImpacts; ++k) {
    INFO("impact " << k + 1);
    CHECK(lo[k] > mid[k]);
    CHECK(mid[k] > hi[k]);
  }
}

TEST_CASE("repeated impacts, Ab-t10: exact (deterministic in E_cum) agrees with Monte Carlo", "[breakage][population]") {
  AbT10Parameters p;
  p.M = 50.0;
  p.S = 0.0125;
  p.d_ref = 10e-3;
  p.e_min_ref = 4.0;
  const AbT10Model m{p};
  const double d = 37.5e-3, ek = 3.0;
  double exact[kImpacts], ecum[kImpacts];
  REQUIRE(repeated_impact_broken(m, d, ek, kImpacts, exact, ecum));
  const double k = p.S * d / p.d_ref;
  for (int i = 0; i < kImpacts; ++i) {
    CHECK(ecum[i] == Approx((i + 1) * (ek - p.e_min_ref * p.d_ref / d)).epsilon(1e-13));
    CHECK(exact[i] == Approx(1.0 - std::exp(-k * ecum[i])).epsilon(1e-13));
  }
  const std::vector<double> mc = monte_carlo(m, d, ek, 100000, 77);
  for (int i = 0; i < kImpacts; ++i) {
    INFO("impact " << i + 1 << " exact " << exact[i] << " MC " << mc[i]);
    CHECK(std::fabs(exact[i] - mc[i]) < 0.01);
  }
}

TEST_CASE("single impact population: fraction broken and t-values", "[breakage][population]") {
  const TavaresParameters p = ore_parameters(1);
  const double d = 5.5e-3;
  const double e50 = median_fracture_energy(p, d);
  CHECK(single_impact_fraction_broken(p, d, e50) == Approx(0.5).epsilon(1e-14));
  double tn[kNumTn];
  const double t10 = single_impact_t_values(p, d, e50, tn);
  CHECK(t10 == ufrj_t10(p, e50, d));
  for (int k = 0; k < kNumTn; ++k) CHECK(tn[k] == tn_from_t10(p, k, t10));
  CHECK(tn[0] > tn[3]);  // t1.2 > t4
  CHECK(tn[3] > t10);    // t4 > t10
  CHECK(t10 > tn[4]);    // t10 > t25
}

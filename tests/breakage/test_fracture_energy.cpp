// Fracture-energy distribution (3.7)-(3.9), the normal quantile, erfinv and the samplers, against
// mpmath references (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp).
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>
#include <Kokkos_Random.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "breakage/FractureEnergy.hpp"
#include "tests/breakage/BreakageReference.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;
using oredem::breakage::test::ore_parameters;
using oredem::breakage::test::rel_diff;

TEST_CASE("median fracture energy (3.9) matches mpmath, d >> d0 and d << d0", "[breakage][fracture]") {
  for (const auto& row : reference::kMedianEnergy) {
    const TavaresParameters p = ore_parameters(static_cast<int>(row[0]));
    INFO("ore " << row[0] << " d " << row[1]);
    CHECK(rel_diff(median_fracture_energy(p, row[1]), row[2]) < 1e-13);
  }
  // d >> d0 tends to Einf, d << d0 grows as (d0/d)^phi.
  const TavaresParameters p = ore_parameters(0);
  CHECK(median_fracture_energy(p, 1e3) == Approx(p.e_inf).epsilon(1e-6));
  CHECK(median_fracture_energy(p, 1e3) > p.e_inf);
  CHECK(median_fracture_energy(p, 1e-9) / median_fracture_energy(p, 1e-8) == Approx(std::pow(10.0, p.phi)).epsilon(1e-6));
}

TEST_CASE("fracture-energy CDF (3.7)-(3.8) matches mpmath, with and without Emax", "[breakage][fracture]") {
  for (const auto& row : reference::kCdf) {
    TavaresParameters p = ore_parameters(static_cast<int>(row[0]));
    p.e_max = row[3];
    INFO("ore " << row[0] << " d " << row[1] << " E " << row[2] << " Emax " << row[3] << " ref " << row[4]);
    CHECK(rel_diff(fracture_energy_cdf(p, row[2], row[1]), row[4]) < 1e-12);
  }
}

TEST_CASE("fracture-energy CDF edge cases: E <= 0, E -> 0, E at and above Emax", "[breakage][fracture]") {
  TavaresParameters p = ore_parameters(0);
  const double d = 5.5e-3;
  CHECK(fracture_energy_cdf(p, 0.0, d) == 0.0);
  CHECK(fracture_energy_cdf(p, -1.0, d) == 0.0);
  CHECK(fracture_energy_cdf(p, 1e-300, d) == 0.0);   // underflows to exactly 0
  CHECK(fracture_energy_cdf(p, 1e-3, d) > 0.0);      // but the tail is still resolved
  CHECK(fracture_energy_cdf(p, 1e-3, d) < 1e-20);
  CHECK(fracture_energy_cdf(p, 1e12, d) == 1.0);     // P0 = 1 without truncation
  p.e_max = 1000.0;
  CHECK(fracture_energy_cdf(p, 1000.0, d) == 1.0);
  CHECK(fracture_energy_cdf(p, 1000.0 + 1e-9, d) == 1.0);
  CHECK(fracture_energy_cdf(p, 5000.0, d) == 1.0);
  CHECK(fracture_energy_cdf(p, 999.9999, d) == Approx(1.0).margin(1e-15));  // E* = 1e10: P0 rounds to 1
  CHECK(fracture_energy_cdf(p, 990.0, d) < 1.0);
  CHECK(fracture_energy_cdf(p, 990.0, d) > 0.999999);
  // truncation makes every particle weaker: P0 with Emax >= P0 without
  TavaresParameters q = ore_parameters(0);
  for (double e : {10.0, 100.0, 500.0, 900.0}) CHECK(fracture_energy_cdf(p, e, d) >= fracture_energy_cdf(q, e, d));
}

TEST_CASE("inverse CDF matches mpmath and inverts the CDF", "[breakage][fracture]") {
  for (const auto& row : reference::kInverseCdf) {
    TavaresParameters p = ore_parameters(static_cast<int>(row[0]));
    p.e_max = row[3];
    INFO("ore " << row[0] << " u " << row[2] << " Emax " << row[3]);
    const double e = fracture_energy_quantile(p, row[2], row[1]);
    CHECK(rel_diff(e, row[4]) < 1e-12);
    CHECK(rel_diff(fracture_energy_cdf(p, e, row[1]), row[2]) < 1e-9);
    if (p.e_max > 0) CHECK(e < p.e_max);
  }
  TavaresParameters p = ore_parameters(1);
  CHECK(fracture_energy_quantile(p, 0.0, 5e-3) == 0.0);
  CHECK(std::isinf(fracture_energy_quantile(p, 1.0, 5e-3)));
  p.e_max = 800.0;
  CHECK(fracture_energy_quantile(p, 1.0, 5e-3) == 800.0);
}

TEST_CASE("normal quantile and erfinv match mpmath to double precision", "[breakage][fracture]") {
  for (const auto& row : reference::kNormalQuantile) {
    INFO("p " << row[0]);
    const double x = normal_quantile(row[0]);
    if (row[0] == 0.5)
      CHECK(x == 0.0);
    else
      CHECK(rel_diff(x, row[1]) < 2e-15);
  }
  // p = 1 - 1e-10 carries only the digits the double has: the mpmath value is for that double.
  for (const auto& row : reference::kErfinv) {
    INFO("y " << row[0]);
    if (row[0] == 0.0)
      CHECK(inverse_erf(0.0) == 0.0);
    else
      CHECK(rel_diff(inverse_erf(row[0]), row[1]) < 1e-13);
  }
  CHECK(std::isinf(normal_quantile(0.0)));
  CHECK(normal_quantile(0.0) < 0);
  CHECK(std::isinf(normal_quantile(1.0)));
  CHECK(std::isfinite(normal_quantile(5e-324)));  // the smallest subnormal
  CHECK(normal_quantile(5e-324) == Approx(-38.4674).epsilon(1e-5));
  // symmetry
  for (double q : {0x1p-40, 0x1p-20, 0.0078125, 0.125, 0.25, 0.375})  // 1 - q exact
    CHECK(normal_quantile(q) == -normal_quantile(1.0 - q));
  CHECK(normal_quantile(1e-17) < -8.49);
  CHECK(normal_quantile(1.0 - 1e-17) == normal_quantile(1.0));  // 1 - 1e-17 rounds to 1
}

namespace {

// The KS distance between sorted draws and the CDF of (3.7) written here with std::erfc.
double ks_distance(std::vector<double>& e, const TavaresParameters& p, double d) {
  std::sort(e.begin(), e.end());
  const double n = static_cast<double>(e.size());
  const double m50 = p.e_inf * (1.0 + std::pow(p.d0 / d, p.phi));
  double dmax = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double es = p.e_max > 0 ? p.e_max * e[i] / (p.e_max - e[i]) : e[i];
    const double f = 0.5 * std::erfc(-std::log(es / m50) / (p.sigma * std::sqrt(2.0)));
    dmax = std::max(dmax, std::max(static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n));
  }
  return dmax;
}

}  // namespace

TEST_CASE("sampling 1e5 fracture energies reproduces P0 (KS at 1%), four ores, three sizes", "[breakage][fracture]") {
  const int n = 100000;
  const double crit = 1.628 / std::sqrt(static_cast<double>(n));
  using Pool = Kokkos::Random_XorShift64_Pool<Kokkos::DefaultHostExecutionSpace>;
  for (int ore = 0; ore < oredem::breakage::test::kNumOres; ++ore) {
    for (double d : {2.0e-3, 5.5e-3, 37.5e-3}) {
      for (double emax_factor : {0.0, 4.0}) {
        TavaresParameters p = ore_parameters(ore);
        p.e_max = emax_factor * median_fracture_energy(p, d);
        Pool pool(12345 + ore);
        auto gen = pool.get_state();
        std::vector<double> e(n);
        for (auto& x : e) x = sample_fracture_energy(p, d, gen);
        pool.free_state(gen);
        INFO(oredem::breakage::test::kOreNames[ore] << " d " << d << " Emax " << p.e_max);
        CHECK(ks_distance(e, p, d) < crit);
        if (p.e_max > 0) CHECK(e.back() < p.e_max);
      }
    }
  }
}

TEST_CASE("KS check can fail: draws of the wrong size are rejected", "[breakage][fracture]") {
  const int n = 100000;
  const TavaresParameters p = ore_parameters(0);
  std::vector<double> e(n);
  for (int i = 0; i < n; ++i) e[i] = fracture_energy_quantile(p, counter_uniform(7, i), 5.5e-3);
  CHECK(ks_distance(e, p, 5.5e-3) < 1.628 / std::sqrt(1.0 * n));
  CHECK(ks_distance(e, p, 6.5e-3) > 1.628 / std::sqrt(1.0 * n));
}

TEST_CASE("samplers are deterministic for a given seed", "[breakage][fracture]") {
  using Pool = Kokkos::Random_XorShift64_Pool<Kokkos::DefaultHostExecutionSpace>;
  const TavaresParameters p = ore_parameters(2);
  auto draw = [&](unsigned seed) {
    Pool pool(seed);
    auto gen = pool.get_state();
    std::vector<double> v(1000);
    for (auto& x : v) x = sample_fracture_energy(p, 37.5e-3, gen);
    pool.free_state(gen);
    return v;
  };
  CHECK(draw(99) == draw(99));
  CHECK(draw(99) != draw(100));

  // counter-based draws in a parallel loop equal the serial ones whatever the thread count
  const int n = 10000;
  Kokkos::View<double*, Kokkos::HostSpace> par("par", n);
  Kokkos::parallel_for("counter_draws", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>(0, n),
                       [=](int i) { par(i) = fracture_energy_quantile(p, counter_uniform(42, i), 37.5e-3); });
  Kokkos::fence();
  bool same = true;
  for (int i = 0; i < n; ++i) same = same && par(i) == fracture_energy_quantile(p, counter_uniform(42, i), 37.5e-3);
  CHECK(same);
  CHECK(counter_uniform(42, 0) != counter_uniform(43, 0));
  for (int i = 0; i < 1000; ++i) {
    const double u = counter_uniform(5, i);
    CHECK((u > 0.0 && u < 1.0));
  }
}

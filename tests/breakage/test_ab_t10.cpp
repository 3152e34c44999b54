// The Ab-t10 model (3.39)-(3.42) against mpmath (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp),
// and the compile-time interface it shares with the Tavares model.
#include <catch2/catch.hpp>

#include <cmath>

#include "breakage/AbT10.hpp"
#include "breakage/TavaresModel.hpp"
#include "tests/breakage/BreakageReference.hpp"
#include "tests/breakage/OreParameters.hpp"

using namespace oredem::breakage;
using oredem::breakage::test::rel_diff;

namespace {
AbT10Parameters reference_ab_t10() {  // the made-up parameters of the reference script
  AbT10Parameters p;
  p.M = 50.0;
  p.S = 0.0125;
  p.d_ref = 10e-3;
  p.e_min_ref = 4.0;
  return p;
}

// A generic driver: one event on a particle through the common interface; returns the new state
// or -1 when it broke (t10 written).
template <class Model>
double one_event(const Model& m, double state, double d, double ek, double u, double& t10) {
  if (m.breaks(state, d, ek, u)) {
    t10 = m.t10(state, d, ek);
    return -1.0;
  }
  return m.state_after_event(state, d, ek);
}
}  // namespace

TEST_CASE("Ab-t10 E_min, E_cum, P and t10 match mpmath", "[breakage][abt10]") {
  const AbT10Parameters p = reference_ab_t10();
  for (const auto& row : reference::kAbT10) {
    const double d = row[0], ek = row[1];
    const int n = static_cast<int>(row[2]);
    INFO("d " << d << " Ek " << ek << " n " << n);
    CHECK(rel_diff(ab_t10_min_energy(p, d), row[3]) < 1e-14);
    double e_cum = 0.0;
    for (int i = 0; i < n; ++i) e_cum = ab_t10_accumulate(p, e_cum, ek, d);
    CHECK(std::fabs(e_cum - row[4]) <= 1e-13 * std::fabs(row[4]));
    CHECK(rel_diff(ab_t10_breakage_probability(p, e_cum, d), row[5], 1e-300) < 1e-13);
    CHECK(rel_diff(ab_t10_t10(p, e_cum, d), row[6], 1e-300) < 1e-13);
  }
  CHECK(ab_t10_breakage_probability(p, 0.0, 5e-3) == 0.0);
  CHECK(ab_t10_accumulate(p, 3.0, 0.5, 5e-3) == 3.0);  // below E_min: nothing accumulates
}

TEST_CASE("Ab-t10 model: conditional probability composes to (3.39)", "[breakage][abt10]") {
  const AbT10Model m{reference_ab_t10()};
  const double d = 20e-3, ek = 30.0;
  double state = m.initial_state(d, 0.3);
  CHECK(state == 0.0);
  CHECK(m.fresh_breakage_probability(d, ek) == m.breakage_probability(0.0, d, ek));
  double survive = 1.0;
  for (int i = 0; i < 6; ++i) {
    survive *= 1.0 - m.breakage_probability(state, d, ek);
    state = m.state_after_event(state, d, ek);
    CHECK(1.0 - survive == Approx(ab_t10_breakage_probability(m.params, state, d)).epsilon(1e-13));
  }
  double t10 = 0;
  CHECK(one_event(m, 0.0, d, ek, 0.999999, t10) > 0.0);  // u above P: survives
  CHECK(one_event(m, 0.0, d, ek, 1e-9, t10) < 0.0);      // u below P: breaks
  CHECK(t10 == Approx(m.params.M * m.fresh_breakage_probability(d, ek)).epsilon(1e-14));
}

TEST_CASE("Tavares model through the same interface", "[breakage][abt10]") {
  const TavaresModel m{test::ore_parameters(0)};
  const double d = 5.5e-3;
  const double e = m.initial_state(d, 0.5);
  CHECK(e == Approx(median_fracture_energy(m.params, d)).epsilon(1e-14));
  CHECK(m.fresh_breakage_probability(d, e) == Approx(0.5).epsilon(1e-14));
  CHECK(m.breakage_probability(e, d, 0.99 * e) == 0.0);
  CHECK(m.breakage_probability(e, d, e) == 1.0);
  double t10 = 0;
  const double e1 = one_event(m, e, d, 0.5 * e, 0.0, t10);
  CHECK(e1 == Approx(e * (1.0 - solve_damage(0.5, m.params.gamma).damage)).epsilon(1e-15));
  CHECK(one_event(m, e1, d, e1, 0.9, t10) < 0.0);
  CHECK(t10 == Approx(primary_t10(m.params)).epsilon(1e-15));
}

// The Ab-t10 model (3.39)-(3.42) against mpmath (tests/breakage/BreakageReference.hpp, made by
// /usr/bin/python3 tests/reference/make_breakage_reference.py > tests/breakage/BreakageReference.hpp),
// and the compile-time interface it shares with the Tavares model.
#include <catch2/catch.hpp>

#include <cmath>

#include "breakage/AbT10.hpp"
#include "breakage/BreakageModels.hpp"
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

// The DEM side of the interface (breakage/BreakageModels.hpp): each model's trigger on_step, its
// progeny and the one switch that maps a material to its model.
namespace {
AbT10Parameters reference_ab_t10_with_tn() {
  AbT10Parameters p = reference_ab_t10();
  const TavaresParameters copper = test::ore_parameters(0);
  for (int k = 0; k < kNumTn; ++k) {
    p.alpha[k] = copper.alpha[k];
    p.beta[k] = copper.beta[k];
  }
  return p;
}
}  // namespace

TEST_CASE("Ab-t10 on_step: E_cum and the draw at the end of the event only", "[breakage][abt10]") {
  const AbT10Model m{reference_ab_t10_with_tn()};
  const double d = 20e-3;  // E_min = 2 J/kg
  const ParticleDrawKey key{77, 5};
  double state = 0, peak = 0;
  int in_event = 0;
  // An event rising to 30 J/kg and falling: nothing is decided or accumulated while it lasts.
  const double ecs[] = {0.05, 5.0, 30.0, 12.0, 0.5, 0.05};
  bool broke = false;
  for (double e : ecs) {
    const bool b = m.on_step(e, d, key, state, peak, in_event);
    if (e >= m.params.min_specific_energy) {
      CHECK_FALSE(b);
      CHECK(state == 0.0);
    }
    broke = broke || b;
  }
  CHECK(in_event == 0);
  CHECK(peak == 30.0);
  CHECK(state == ab_t10_accumulate(m.params, 0.0, 30.0, d));  // E_cum' stored, broken or not
  CHECK(broke == (event_uniform(key, 0.0) < m.breakage_probability(0.0, d, 30.0)));
  // The draw depends on the seed, the id and E_cum; an event below E_min draws nothing.
  CHECK(event_uniform({77, 5}, 0.0) != event_uniform({78, 5}, 0.0));
  CHECK(event_uniform({77, 5}, 0.0) != event_uniform({77, 6}, 0.0));
  CHECK(event_uniform({77, 5}, 0.0) != event_uniform({77, 5}, 28.0));
  const double before = state;
  for (double e : {0.5, 1.5, 0.05}) CHECK_FALSE(m.on_step(e, d, key, state, peak, in_event));
  CHECK(state == before);
  // Over many particles the end-of-event draws break the fraction (3.39) says.
  int broken = 0;
  const int n = 20000;
  for (int id = 0; id < n; ++id) {
    double s = 0, pk = 0;
    int ev = 0;
    bool b = false;
    for (double e : ecs) b = m.on_step(e, d, {3, static_cast<std::uint64_t>(id)}, s, pk, ev) || b;
    broken += b;
  }
  const double p = m.fresh_breakage_probability(d, 30.0);
  CHECK(std::fabs(broken - n * p) < 4 * std::sqrt(n * p * (1 - p)));
}

TEST_CASE("Tavares on_step: breaks on the step E_cs reaches E, damages at the end of an event", "[breakage][abt10]") {
  const TavaresModel m{test::ore_parameters(0)};
  const ParticleDrawKey key{1, 2};
  double state = 100, peak = 0;
  int in_event = 0;
  for (double e : {1.0, 40.0, 60.0, 20.0, 0.05}) CHECK_FALSE(m.on_step(e, 5e-3, key, state, peak, in_event));
  CHECK(peak == 60.0);
  CHECK(state == fracture_energy_after_event(100.0, 60.0, m.params.gamma));
  const double damaged = state;
  CHECK_FALSE(m.on_step(1.0, 5e-3, key, state, peak, in_event));
  CHECK(m.on_step(damaged, 5e-3, key, state, peak, in_event));  // E_cs = E: breaks, never damages
  CHECK(state == damaged);
  CHECK(in_event == 0);
}

TEST_CASE("progeny of each model and the model of a material", "[breakage][abt10]") {
  const double d = 20e-3;
  const AbT10Model ab{reference_ab_t10_with_tn()};
  const double e_cum = 40.0;
  const ProgenyDistribution pa = ab.progeny(e_cum, d);
  const double t10 = ab_t10_t10(ab.params, e_cum, d);
  CHECK(pa.passing[5] == t10);  // (d/10, t10)
  CHECK(pa.passing[4] == Approx(tn_from_t10(ab.params, 3, t10)));  // t4 from its own alpha, beta
  CHECK(ab.min_breakage_ratio() == 0.05);
  const TavaresModel tv{test::ore_parameters(0)};
  const ProgenyDistribution pt = tv.progeny(123.0, d);
  const ProgenyDistribution ref = make_progeny_distribution(tv.params, d, primary_t10(tv.params));
  for (int k = 0; k < ProgenyDistribution::kNumPoints; ++k) CHECK(pt.passing[k] == ref.passing[k]);

  oredem::MaterialProperties mat;
  mat.model = BreakageModelKind::ab_t10;
  mat.ab_t10 = ab.params;
  int which = 0;
  auto tell = [&](const auto& model) { which = model.initial_state(d, 0.5) == 0.0 ? 2 : 1; };
  CHECK(visit_breakage_model(mat, tell));
  CHECK(which == 2);
  mat.model = BreakageModelKind::tavares;
  mat.tavares = tv.params;
  CHECK(visit_breakage_model(mat, tell));
  CHECK(which == 1);
  mat.model = BreakageModelKind::unbreakable;
  which = 0;
  CHECK_FALSE(visit_breakage_model(mat, tell));
  CHECK(which == 0);
  CHECK_FALSE(is_breakable(BreakageModelKind::unbreakable));
  CHECK(is_breakable(BreakageModelKind::ab_t10));
}

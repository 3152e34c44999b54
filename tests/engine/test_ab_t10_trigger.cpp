// The Ab-t10 model in the DEM (spec BREAKAGE_MODEL.md section 6, breakage/AbT10.hpp): E_cum = 0 at
// insertion, accumulated by (3.41) from the peak of each stressing event, the breakage decided at
// the end of an event with the conditional probability of (3.39) from a counter-based draw
// (breakage seed, id, E_cum), a batch breaking with the frequency of (3.39), and a broken Ab-t10
// particle cut by the Laguerre fragmenter with its mass conserved (fragments + tracked fines).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "breakage/AbT10.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double kRadius = 0.005;

// Ore (material 0, Y = 1e7 Pa) following Ab-t10 with the given S and E_min at d_ref = 10 mm (the
// spheres' size); steel walls (material 1, Y = 1e9 Pa).
MaterialLibrary ab_t10_ore(double S, double e_min_ref) {
  MaterialLibrary lib = test::two_materials(1e7, 1e9, 0.5, 0.3, 0.3);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = breakage::BreakageModelKind::ab_t10;
  ore.ab_t10.M = 50.0;
  ore.ab_t10.S = S;
  ore.ab_t10.d_ref = 0.01;
  ore.ab_t10.e_min_ref = e_min_ref;
  const breakage::TavaresParameters copper = breakage::test::ore_parameters(0);
  for (int k = 0; k < breakage::kNumTn; ++k) {
    ore.ab_t10.alpha[k] = copper.alpha[k];
    ore.ab_t10.beta[k] = copper.beta[k];
  }
  ore.ab_t10.min_specific_energy = 0.01;
  return lib;
}

SimulationSettings quiet_settings() {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.breakage_seed = 4321;
  set.replace_broken = false;  // the trigger alone: a broken particle stays, flagged
  return set;
}

void add_floor(Simulation& sim, double half) {
  Wall bottom;
  bottom.name = "bottom";
  bottom.mesh = make_plane(Vec3{0, 0, 0}, Vec3{0, 0, 1}, half, half);
  bottom.motion = WallMotion::fixed();
  bottom.material = 1;
  sim.add_wall(bottom);
}

template <class V>
auto host_value(const V& v, int slot) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), v);
  return h(slot);
}

template <class V, class T>
void set_value(const V& v, int slot, T value) {
  Kokkos::deep_copy(Kokkos::subview(v, slot), value);
}

/// Steps until particle 0's stressing event has started and ended (at most \p max_steps).
bool run_one_event(Simulation& sim, int max_steps) {
  bool started = false;
  for (int s = 0; s < max_steps; ++s) {
    sim.step(1);
    const int in_event = host_value(sim.particles().in_event, 0);
    if (in_event) started = true;
    if (started && !in_event) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("Ab-t10 in the DEM: E_cum starts at 0 and accumulates (3.41) from each event's peak",
          "[breakage][trigger][abt10]") {
  // S tiny: the particle never breaks, so every event only accumulates.
  Simulation sim(ab_t10_ore(1e-12, 0.05), quiet_settings());
  const int shape = sim.shapes().add_sphere(kRadius);
  ParticleSpec s;
  s.shape = shape;
  s.position = Vec3{0.001, 0.0003, kRadius + 1e-4};
  s.velocity = Vec3{0, 0, -0.5};
  sim.add_particles({s});
  add_floor(sim, 0.02);
  sim.prepare();
  REQUIRE(host_value(sim.particles().fracture_energy, 0) == 0.0);  // E_cum of a new particle
  const breakage::AbT10Parameters p = ab_t10_ore(1e-12, 0.05).materials[0].props.ab_t10;
  const double d = host_value(sim.particles().size, 0);
  double expected = 0.0;
  const double speeds[3] = {0.5, 0.8, 0.4};
  for (int event = 0; event < 3; ++event) {
    if (event > 0) {  // back above the plate, moving down again
      set_value(sim.particles().position, 0, Vec3{0.001, 0.0003, kRadius + 1e-4});
      set_value(sim.particles().velocity, 0, Vec3{0, 0, -speeds[event]});
    }
    REQUIRE(run_one_event(sim, 5000));
    const double peak = host_value(sim.particles().event_peak, 0);
    INFO("event " << event << ": peak " << peak << " J/kg, E_min " << breakage::ab_t10_min_energy(p, d));
    CHECK(peak == Approx(0.5 * speeds[event] * speeds[event]).epsilon(0.05));  // a sphere stores ~all of it
    CHECK(peak > breakage::ab_t10_min_energy(p, d));
    expected = breakage::ab_t10_accumulate(p, expected, peak, d);
    CHECK(host_value(sim.particles().fracture_energy, 0) == expected);  // bit for bit
  }
  CHECK(expected > 0.0);
  CHECK(host_value(sim.particles().broken, 0) == 0);
  CHECK(sim.breakage_events() == 0);

  SECTION("an event below E_min adds nothing") {
    set_value(sim.particles().position, 0, Vec3{0.001, 0.0003, kRadius + 1e-4});
    set_value(sim.particles().velocity, 0, Vec3{0, 0, -0.2});  // peak about 0.02 < E_min = 0.05
    REQUIRE(run_one_event(sim, 5000));
    CHECK(host_value(sim.particles().event_peak, 0) < breakage::ab_t10_min_energy(p, d));
    CHECK(host_value(sim.particles().fracture_energy, 0) == expected);
  }
}

TEST_CASE("Ab-t10 in the DEM: a batch breaks at the end of its event with the frequency of (3.39)",
          "[breakage][trigger][abt10]") {
  // 400 spheres on a 20 x 20 lattice, each hitting the floor once at 1 m/s (E = 0.5 J/kg, stored
  // almost whole); E_min = 0.2 J/kg and S = 2.3 kg/J give P about 0.5.
  const double S = 2.3, e_min = 0.2;
  const MaterialLibrary lib = ab_t10_ore(S, e_min);
  Simulation sim(lib, quiet_settings());
  const int shape = sim.shapes().add_sphere(kRadius);
  std::vector<ParticleSpec> specs;
  constexpr int n = 400;
  for (int k = 0; k < n; ++k) {
    ParticleSpec s;
    s.shape = shape;
    s.position = Vec3{0.02 * (k % 20) - 0.19, 0.02 * (k / 20) - 0.19, kRadius + 1e-4};
    s.velocity = Vec3{0, 0, -1.0};
    specs.push_back(s);
  }
  sim.add_particles(specs);
  add_floor(sim, 0.2);
  sim.prepare();
  const int steps = static_cast<int>(0.01 / sim.timestep());  // the contact lasts well under 1 ms
  // No breakage before the events end: the decision is at the end of the event.
  bool all_ended = false;
  for (int s = 0; s < steps && !all_ended; ++s) {
    sim.step(1);
    auto in_event = test::host(sim.particles().in_event);
    auto broken = test::host(sim.particles().broken);
    auto peak = test::host(sim.particles().event_peak);
    all_ended = true;
    for (int i = 0; i < n; ++i) {
      if (broken(i)) REQUIRE(in_event(i) == 0);
      if (in_event(i) || !(peak(i) > 0)) all_ended = false;
    }
  }
  REQUIRE(all_ended);
  const breakage::AbT10Model model{lib.materials[0].props.ab_t10};
  auto broken = test::host(sim.particles().broken);
  auto peak = test::host(sim.particles().event_peak);
  auto e_cum = test::host(sim.particles().fracture_energy);
  auto id = test::host(sim.particles().id);
  auto size = test::host(sim.particles().size);
  int count = 0;
  double p_sum = 0, var = 0;
  for (int i = 0; i < n; ++i) {
    const double p = model.fresh_breakage_probability(size(i), peak(i));
    p_sum += p;
    var += p * (1 - p);
    count += broken(i);
    // E_cum' stored either way; the draw is the counter-based one of (seed, id, E_cum = 0).
    CHECK(e_cum(i) == breakage::ab_t10_accumulate(model.params, 0.0, peak(i), size(i)));
    const double u = breakage::event_uniform({4321, static_cast<std::uint64_t>(id(i))}, 0.0);
    CHECK(static_cast<bool>(broken(i)) == (u < p));
  }
  const double mean = p_sum / n;
  INFO(count << " of " << n << " broken, (3.39) at the stored peaks " << mean);
  CHECK(mean > 0.35);
  CHECK(mean < 0.65);
  CHECK(std::fabs(count - p_sum) < 4.0 * std::sqrt(var));  // 4 sigma: fails by chance 6e-5 of the time
  CHECK(sim.breakage_events() == count);
}

TEST_CASE("Ab-t10 in the DEM: a broken particle is cut by the fragmenter with its mass conserved",
          "[breakage][replacement][abt10]") {
  SimulationSettings set = quiet_settings();
  set.replace_broken = true;
  set.breakage_min_size = 0.0005;  // d/10
  // S large: the first event breaks it (P = 1 - exp(-1000 * 0.5 * 4) = 1).
  MaterialLibrary lib = ab_t10_ore(1000.0, 0.0);
  Simulation sim(lib, set);
  ConvexPolyhedron shape = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(shape, 0.005);
  ParticleSpec s;
  s.shape = sim.shapes().add(shape);
  s.position = Vec3{0.0002, -0.0001, 0.0045};
  s.orientation = normalized(Quat{0.9, 0.2, -0.3, 0.1});
  s.velocity = Vec3{0.3, -0.2, -3.0};
  sim.add_particles({s});
  sim.add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.02), 1);
  sim.prepare();
  const double parent_mass = host_value(sim.particles().mass, 0);
  for (int step = 0; step < 20000 && sim.breakage_log().empty(); ++step) sim.step(1);
  REQUIRE(sim.breakage_log().size() == 1);
  const BreakageRecord rec = sim.breakage_log()[0];
  REQUIRE(rec.cut);
  CHECK(rec.fragments >= 2);
  CHECK(rec.mass == parent_mass);
  const ParticleStore& p = sim.particles();
  auto alive = test::host(p.alive);
  auto mass = test::host(p.mass);
  auto material = test::host(p.material);
  auto state = test::host(p.fracture_energy);
  auto origin = test::host(p.origin);
  double total = 0;
  int fragments = 0;
  for (int i = 0; i < p.num_slots(); ++i) {
    if (!alive(i)) continue;
    ++fragments;
    total += mass(i);
    CHECK(material(i) == 0);
    CHECK(origin(i) == 0);
    CHECK(state(i) == 0.0);  // fresh fragments: E_cum = 0
  }
  for (const FinesRecord& f : sim.fines()) total += f.mass;
  CHECK(fragments == rec.fragments);
  CHECK(static_cast<int>(sim.fines().size()) == rec.fines);
  CHECK(std::fabs(total - parent_mass) <= 1e-12 * parent_mass);
}

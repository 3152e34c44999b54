// The breakage trigger (spec BREAKAGE_MODEL.md sections 1-3): fracture energies drawn at
// insertion, E_cs from the contact forces, breakage on the step E_cs reaches E, damage from the
// peak of an event that ends without breakage, unbreakable materials and small particles.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "breakage/Damage.hpp"
#include "breakage/FractureEnergy.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double kRadius = 0.005;

// Ore (material 0, Y = 1e7 Pa) following the Tavares model (median E about 5.5 J/kg at 10 mm),
// or unbreakable; steel walls (material 1, Y = 1e9 Pa).
MaterialLibrary breakable_ore(bool tavares = true) {
  MaterialLibrary lib = test::two_materials(1e7, 1e9, 0.5, 0.3, 0.3);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = tavares ? breakage::BreakageModelKind::tavares : breakage::BreakageModelKind::unbreakable;
  ore.tavares.e_inf = 5.0;
  ore.tavares.d0 = 0.001;
  ore.tavares.phi = 1.0;
  ore.tavares.sigma = 0.2;
  ore.tavares.gamma = 5.0;
  ore.tavares.min_specific_energy = 0.01;
  return lib;
}

SimulationSettings quiet_settings() {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.breakage_seed = 1234;
  set.replace_broken = false;  // these tests look at the trigger alone: a broken particle stays, flagged
  return set;
}

int add_sphere(Simulation& sim, const Vec3& x, const Vec3& v = Vec3{}) {
  const int shape = sim.shapes().add_sphere(kRadius);
  ParticleSpec s;
  s.shape = shape;
  s.position = x;
  s.velocity = v;
  return sim.add_particles({s})[0];
}

// A fixed bottom plate at z = 0 and, optionally, a top plate at z = top moving down at speed.
void add_plates(Simulation& sim, bool with_top, double top, double speed) {
  Wall bottom;
  bottom.name = "bottom";
  bottom.mesh = make_plane(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0.02, 0.02);
  bottom.motion = WallMotion::fixed();
  bottom.material = 1;
  sim.add_wall(bottom);
  if (!with_top) return;
  Wall lid;
  lid.name = "top";
  lid.mesh = make_plane(Vec3{0, 0, top}, Vec3{0, 0, -1}, 0.02, 0.02);
  lid.motion = WallMotion::make(Translation::at_velocity(Vec3{0, 0, -speed}));
  lid.material = 1;
  sim.add_wall(lid);
}

template <class V>
auto host_value(const V& v, int slot) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), v);
  return h(slot);
}

// A sphere resting on the bottom plate, the top plate coming down at 5 cm/s.
void crusher(Simulation& sim) {
  add_sphere(sim, Vec3{0.001, 0.0003, kRadius});
  add_plates(sim, true, 2 * kRadius + 1e-4, 0.05);
  sim.prepare();
}

}  // namespace

TEST_CASE("a particle squeezed slowly between plates breaks on the first step where E_cs reaches E",
          "[breakage][trigger]") {
  Simulation sim(breakable_ore(), quiet_settings());
  crusher(sim);
  const double e0 = host_value(sim.particles().fracture_energy, 0);
  const double m = host_value(sim.particles().mass, 0);
  const double d = host_value(sim.particles().size, 0);
  const double k_own = 1e7 * d;
  REQUIRE(std::isfinite(e0));
  REQUIRE(e0 > 0);
  int broke_at = -1;
  double last_host_ecs = 0;
  for (int s = 0; s < 20000 && broke_at < 0; ++s) {
    sim.step(1);
    // E_cs from the wall forces the test reads: one contact per plate, normal forces only.
    const std::vector<WallReport> r = sim.wall_reports();
    const double f0 = norm(r[0].force), f1 = norm(r[1].force);
    const double ecs = (f0 * f0 + f1 * f1) / (2 * k_own) / m;
    const double dev = host_value(sim.particles().strain_energy, 0);
    INFO("step " << s << ": E_cs host " << ecs << ", device " << dev << ", E " << e0);
    if (ecs > 0)
      REQUIRE(dev == Approx(ecs).epsilon(1e-9));
    else
      REQUIRE(dev == 0.0);
    const int broken = host_value(sim.particles().broken, 0);
    const std::vector<int> q = sim.breakage_queue();
    if (broken) {
      broke_at = s;
      CHECK(dev >= e0);
      CHECK(ecs >= e0 * (1 - 1e-9));
      REQUIRE(q == std::vector<int>{0});
      CHECK(sim.breakage_events() == 1);
    } else {
      REQUIRE(dev < e0);
      REQUIRE(q.empty());
      last_host_ecs = ecs;
    }
  }
  REQUIRE(broke_at > 0);
  CHECK(last_host_ecs < e0);
  // No damage before the break: the event never ended.
  CHECK(host_value(sim.particles().fracture_energy, 0) == e0);
  // Without the fragmenter the particle stays, flagged, and is not queued again.
  sim.step(5);
  CHECK(sim.breakage_queue().empty());
  CHECK(sim.breakage_events() == 1);
  CHECK(host_value(sim.particles().broken, 0) == 1);
  CHECK(host_value(sim.particles().alive, 0) == 1);
}

TEST_CASE("an event below the fracture energy damages the particle by (3.19)-(3.20) from its peak",
          "[breakage][trigger]") {
  Simulation sim(breakable_ore(), quiet_settings());
  add_sphere(sim, Vec3{0.001, 0.0003, kRadius + 1e-4}, Vec3{0, 0, -0.3});
  add_plates(sim, false, 0, 0);
  sim.prepare();
  const double e0 = host_value(sim.particles().fracture_energy, 0);
  double peak_seen = 0;
  bool started = false, ended = false;
  for (int s = 0; s < 2000 && !ended; ++s) {
    sim.step(1);
    const double dev = host_value(sim.particles().strain_energy, 0);
    peak_seen = std::max(peak_seen, dev);
    const int in_event = host_value(sim.particles().in_event, 0);
    if (in_event) started = true;
    if (started && !in_event) ended = true;
  }
  REQUIRE(started);
  REQUIRE(ended);
  const double peak = host_value(sim.particles().event_peak, 0);
  CHECK(peak == peak_seen);
  REQUIRE(peak > 0.01);
  REQUIRE(peak < e0);
  const breakage::DamageResult dmg = breakage::solve_damage(peak / e0, 5.0);
  REQUIRE(dmg.converged);
  const double expected = e0 * (1 - dmg.damage);
  const double e1 = host_value(sim.particles().fracture_energy, 0);
  INFO("E0 " << e0 << ", peak " << peak << ", D " << dmg.damage);
  CHECK(e1 < e0);
  CHECK(std::fabs(e1 - expected) <= 1e-12 * expected);
  CHECK(host_value(sim.particles().broken, 0) == 0);
  CHECK(sim.breakage_events() == 0);
}

TEST_CASE("fracture energies at insertion are reproducible and follow P0", "[breakage][trigger]") {
  auto fill = [](Simulation& sim) {
    const int shape = sim.shapes().add_sphere(kRadius);
    std::vector<ParticleSpec> specs;
    for (int k = 0; k < 2000; ++k) {
      ParticleSpec s;
      s.shape = shape;
      s.position = Vec3{0.02 * (k % 20), 0.02 * ((k / 20) % 10), 0.02 * (k / 200)};
      specs.push_back(s);
    }
    sim.add_particles(specs);
  };
  const MaterialLibrary lib = breakable_ore();
  Simulation a(lib, quiet_settings()), b(lib, quiet_settings());
  SimulationSettings other = quiet_settings();
  other.breakage_seed = 99;
  Simulation c(lib, other);
  fill(a);
  fill(b);
  fill(c);
  auto ea = Kokkos::create_mirror_view_and_copy(HostSpace(), a.particles().fracture_energy);
  auto eb = Kokkos::create_mirror_view_and_copy(HostSpace(), b.particles().fracture_energy);
  auto ec = Kokkos::create_mirror_view_and_copy(HostSpace(), c.particles().fracture_energy);
  auto id = Kokkos::create_mirror_view_and_copy(HostSpace(), a.particles().id);
  auto size = Kokkos::create_mirror_view_and_copy(HostSpace(), a.particles().size);
  const breakage::TavaresParameters& p = lib.materials[0].props.tavares;
  std::vector<double> e(2000);
  int differ = 0;
  for (int s = 0; s < 2000; ++s) {
    REQUIRE(ea(s) == eb(s));
    if (ec(s) != ea(s)) ++differ;
    REQUIRE(ea(s) == breakage::fracture_energy_quantile(p, breakage::counter_uniform(1234, id(s)), size(s)));
    e[s] = ea(s);
  }
  CHECK(differ > 1990);
  // Kolmogorov-Smirnov against P0 at the common size (1% critical value 1.63 / sqrt(n)).
  std::sort(e.begin(), e.end());
  double ks = 0;
  for (int k = 0; k < 2000; ++k) {
    const double f = breakage::fracture_energy_cdf(p, e[k], size(0));
    ks = std::max({ks, std::fabs(f - k / 2000.0), std::fabs(f - (k + 1) / 2000.0)});
  }
  CHECK(ks < 1.63 / std::sqrt(2000.0));
}

TEST_CASE("unbreakable materials and particles below the minimum size never queue", "[breakage][trigger]") {
  SECTION("unbreakable material") {
    SimulationSettings set = quiet_settings();
    set.strain_energy_always = true;  // by default nothing is computed when nothing can break
    Simulation sim(breakable_ore(false), set);
    crusher(sim);
    CHECK(std::isinf(host_value(sim.particles().fracture_energy, 0)));
    sim.step(static_cast<int>(0.03 / sim.timestep()));
    CHECK(host_value(sim.particles().strain_energy, 0) > 20.0);  // well above the ore's fracture energies
    CHECK(sim.breakage_events() == 0);
    CHECK(host_value(sim.particles().broken, 0) == 0);
  }
  SECTION("unbreakable material, default settings: the trigger does not run") {
    Simulation sim(breakable_ore(false), quiet_settings());
    crusher(sim);
    sim.step(static_cast<int>(0.03 / sim.timestep()));
    CHECK(host_value(sim.particles().strain_energy, 0) == 0.0);
    CHECK(sim.breakage_events() == 0);
  }
  SECTION("below the minimum size") {
    SimulationSettings set = quiet_settings();
    set.breakage_min_size = 0.1;
    Simulation sim(breakable_ore(), set);
    crusher(sim);
    const double e0 = host_value(sim.particles().fracture_energy, 0);
    sim.step(static_cast<int>(0.03 / sim.timestep()));
    CHECK(host_value(sim.particles().strain_energy, 0) > 20.0);
    CHECK(sim.breakage_events() == 0);
    CHECK(host_value(sim.particles().broken, 0) == 0);
    CHECK(host_value(sim.particles().fracture_energy, 0) == e0);
  }
}

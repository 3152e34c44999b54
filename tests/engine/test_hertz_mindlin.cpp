// The Hertz-Mindlin contact law (kernels/laws/HertzMindlin.hpp) against Hertz's analytical impact:
// contact time and peak force of an elastic sphere on a plate and of two spheres within 1%, the
// restitution Tsuji's damping was solved for within 2% at two impact speeds, and the strain energy
// the breakage trigger reads equal to the particle's share of the impact's kinetic energy.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "kernels/ContactLaws.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double kYoungOre = 5e8, kYoungSteel = 2e11, kNuOre = 0.25, kNuSteel = 0.3, kRadius = 0.005;
constexpr double kDensityOre = 2930;  // test::two_materials

MaterialLibrary hertz_materials(double restitution) {
  MaterialLibrary lib = test::two_materials(kYoungOre, kYoungSteel, restitution, 0.5, 0.5);
  lib.materials[0].props.poisson_ratio = kNuOre;
  lib.materials[1].props.poisson_ratio = kNuSteel;
  for (MaterialPair& p : lib.pairs) p.props.law = ContactLawKind::hertz_mindlin;
  return lib;
}

/// Hertz's impact of two elastic bodies (no damping): the largest overlap, the peak force and the
/// contact time 2 (2/5) B(2/5, 1/2) s_max / v.
struct HertzImpact {
  double s_max, peak_force, contact_time;
  HertzImpact(double e_star, double r_star, double m_star, double v) {
    const double k = 4.0 / 3.0 * e_star * std::sqrt(r_star);
    s_max = std::pow(5 * m_star * v * v / (4 * k), 0.4);
    peak_force = k * std::pow(s_max, 1.5);
    contact_time = 2.9432751843247047 * s_max / v;
  }
};

double sphere_mass() { return kDensityOre * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3); }

struct Measured {
  double contact_time = 0, peak_force = 0, rebound_speed = 0, peak_strain_energy = 0;
};

/// Steps \p sim through one contact: the steps with a force (\p force(sim) > 0, the contact's
/// duration in \p m) and the peak force, then the first step without; \p each(sim) on every step
/// of the contact.
template <class Force, class Each>
void step_through_contact(Simulation& sim, Measured& m, Force force, Each each) {
  int contact_steps = 0;
  bool touched = false;
  for (int s = 0; s < 20000; ++s) {
    sim.step();
    const double f = force(sim);
    if (f > 0) {
      touched = true;
      ++contact_steps;
      m.peak_force = std::fmax(m.peak_force, f);
      each(sim);
    } else if (touched) {
      break;
    }
  }
  m.contact_time = contact_steps * sim.timestep();
}

/// A sphere moving at \p v along -z onto a steel plate, no gravity, \p dt = t_c / 2000: the
/// contact's duration (steps with a wall force), its peak force, the speed after, and the peak
/// specific strain energy of the sphere.
Measured sphere_on_plate(double restitution, double v, double t_c) {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.timestep = t_c / 2000;
  set.strain_energy_always = true;
  Simulation sim(hertz_materials(restitution), set);
  const int shape = sim.shapes().add_sphere(kRadius);
  sim.add_fixed_wall(test::plate({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05), 1);
  ParticleSpec p;
  p.shape = shape;
  p.position = Vec3{0, 0, kRadius + 20 * v * set.timestep};
  p.velocity = Vec3{0, 0, -v};
  sim.add_particles({p});
  sim.prepare();
  Measured m;
  step_through_contact(
      sim, m, [](const Simulation& s) { return norm(s.wall_reports()[0].force); },
      [&m](const Simulation& s) {
        m.peak_strain_energy = std::fmax(m.peak_strain_energy, test::host(s.particles().strain_energy)(0));
      });
  m.rebound_speed = test::host(sim.particles().velocity)(0).z;
  return m;
}

/// Two ore spheres meeting head on at relative speed \p v (each at v/2), no gravity.
Measured sphere_on_sphere(double restitution, double v, double t_c) {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.timestep = t_c / 2000;
  Simulation sim(hertz_materials(restitution), set);
  const int shape = sim.shapes().add_sphere(kRadius);
  const double gap = 20 * v * set.timestep;
  ParticleSpec a, b;
  a.shape = b.shape = shape;
  a.position = Vec3{-kRadius - gap / 2, 0, 0};
  b.position = Vec3{kRadius + gap / 2, 0, 0};
  a.velocity = Vec3{v / 2, 0, 0};
  b.velocity = Vec3{-v / 2, 0, 0};
  sim.add_particles({a, b});
  sim.prepare();
  Measured m;
  step_through_contact(
      sim, m, [](const Simulation& s) { return norm(test::host(s.particles().force)(0)); }, [](const Simulation&) {});
  const auto vel = test::host(sim.particles().velocity);
  m.rebound_speed = vel(1).x - vel(0).x;
  return m;
}

/// One ore sphere resting on a steel plate, in \p sim (prepare() not called).
void sphere_at_rest_on_plate(Simulation& sim) {
  const int shape = sim.shapes().add_sphere(kRadius);
  sim.add_fixed_wall(test::plate({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05), 1);
  ParticleSpec p;
  p.shape = shape;
  p.position = Vec3{0, 0, 2 * kRadius};
  sim.add_particles({p});
}

double e_star_of(double ya, double nua, double yb, double nub) {
  return 1.0 / ((1 - nua * nua) / ya + (1 - nub * nub) / yb);
}

}  // namespace

TEST_CASE("hertz_mindlin: Tsuji's damping gives back the restitution it was solved for", "[hertz_mindlin]") {
  // Undamped, the integrator keeps the speed: the restitution solver itself is exact to 1e-6.
  CHECK(HertzMindlin::restitution_of_damping(0.0) == Approx(1.0).epsilon(1e-6));
  double previous = 0;
  for (double eps : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double alpha = HertzMindlin::tsuji_damping(eps);
    INFO("eps " << eps << ": alpha " << alpha);
    CHECK(HertzMindlin::restitution_of_damping(alpha) == Approx(eps).epsilon(1e-6));
    if (previous > 0) CHECK(alpha < previous);  // less damping for a livelier rebound
    previous = alpha;
  }
  CHECK(HertzMindlin::tsuji_damping(1.0) == 0.0);
}

TEST_CASE("hertz_mindlin: the normal force follows the Hertz curve, and a fresh contact rebuilds along its slope",
          "[hertz_mindlin]") {
  ContactSide ore, steel;
  ore.young = kYoungOre;
  ore.poisson = kNuOre;
  ore.density = kDensityOre;
  ore.size = 2 * kRadius;
  ore.mass = sphere_mass();
  steel.young = kYoungSteel;
  steel.poisson = kNuSteel;
  steel.size = ore.size;
  steel.wall = true;
  MaterialPairProperties pp;
  pp.law = ContactLawKind::hertz_mindlin;
  pp.static_friction = pp.dynamic_friction = 0.5;
  pp.restitution = 1;
  const double k = 4.0 / 3.0 * e_star_of(kYoungOre, kNuOre, kYoungSteel, kNuSteel) * std::sqrt(kRadius);
  ContactGeometry g;
  g.touching = true;
  g.normal = Vec3{0, 0, 1};
  ContactHistory h;
  // Loading from apart, then unloading: on the curve both ways (no damping at eps = 1).
  for (double s : {1e-6, 2e-6, 5e-6, 4e-6, 1e-6}) {
    g.overlap = s;
    const Vec3 f = HertzMindlin::force(g, Vec3{}, ore, steel, pp, 1e-7, h);
    CHECK(f.z == Approx(k * std::pow(s, 1.5)).epsilon(1e-12));
  }
  // A fragment's contact starts at zero force at its overlap, then rebuilds along the local slope
  // (3/2) k s^(1/2) until it meets the curve.
  h = ContactHistory{};
  g.overlap = 4e-6;
  h.overlap = g.overlap;
  CHECK(HertzMindlin::force(g, Vec3{}, ore, steel, pp, 1e-7, h).z == 0.0);
  g.overlap = 4.5e-6;
  const double slope_step = 1.5 * k * std::sqrt(4.5e-6) * 0.5e-6;
  CHECK(HertzMindlin::force(g, Vec3{}, ore, steel, pp, 1e-7, h).z == Approx(slope_step).epsilon(1e-12));
  g.overlap = 4.2e-6;  // unloading: back down the same slope
  CHECK(HertzMindlin::force(g, Vec3{}, ore, steel, pp, 1e-7, h).z ==
        Approx(slope_step - 1.5 * k * std::sqrt(4.2e-6) * 0.3e-6).epsilon(1e-9));
  g.overlap = 40e-6;  // far enough to meet the curve
  CHECK(HertzMindlin::force(g, Vec3{}, ore, steel, pp, 1e-7, h).z == Approx(k * std::pow(40e-6, 1.5)).epsilon(1e-12));
  // The stored energy on each side is its compliance share of (2/5) F s, and the shares add up.
  StoredEnergySum own, other;
  HertzMindlin::add_stored_energy(h, ore, steel, pp, own);
  HertzMindlin::add_stored_energy(h, steel, ore, pp, other);
  const double w = 0.4 * k * std::pow(40e-6, 2.5);  // the integral of k s^(3/2) ds
  CHECK(own.energy + other.energy == Approx(w).epsilon(1e-12));
  const double c_ore = (1 - kNuOre * kNuOre) / kYoungOre, c_steel = (1 - kNuSteel * kNuSteel) / kYoungSteel;
  CHECK(own.energy == Approx(w * c_ore / (c_ore + c_steel)).epsilon(1e-12));
  CHECK(own.force_squared == 0.0);
}

TEST_CASE("hertz_mindlin: a sphere on a plate and two spheres match Hertz's contact time and peak force",
          "[hertz_mindlin][simulation]") {
  const double m = sphere_mass();
  for (double v : {0.5, 3.0}) {
    const HertzImpact plate(e_star_of(kYoungOre, kNuOre, kYoungSteel, kNuSteel), kRadius, m, v);
    const Measured p = sphere_on_plate(1.0, v, plate.contact_time);
    INFO("plate, v " << v << " m/s: contact " << p.contact_time << " s (Hertz " << plate.contact_time << "), peak "
                     << p.peak_force << " N (Hertz " << plate.peak_force << ")");
    CHECK(p.contact_time == Approx(plate.contact_time).epsilon(0.01));
    CHECK(p.peak_force == Approx(plate.peak_force).epsilon(0.01));
    // Elastic: the sphere leaves at the speed it came (the integrator's error is O(dt / t_c)).
    CHECK(p.rebound_speed == Approx(v).epsilon(0.01));

    const HertzImpact pair(e_star_of(kYoungOre, kNuOre, kYoungOre, kNuOre), kRadius / 2, m / 2, v);
    const Measured s = sphere_on_sphere(1.0, v, pair.contact_time);
    INFO("two spheres, v " << v << " m/s: contact " << s.contact_time << " s (Hertz " << pair.contact_time
                           << "), peak " << s.peak_force << " N (Hertz " << pair.peak_force << ")");
    CHECK(s.contact_time == Approx(pair.contact_time).epsilon(0.01));
    CHECK(s.peak_force == Approx(pair.peak_force).epsilon(0.01));
  }
}

TEST_CASE("hertz_mindlin: the restitution is the one asked for, at any impact speed", "[hertz_mindlin][simulation]") {
  const double m = sphere_mass();
  for (double eps : {0.3, 0.5, 0.9}) {
    for (double v : {0.5, 3.0}) {
      const HertzImpact plate(e_star_of(kYoungOre, kNuOre, kYoungSteel, kNuSteel), kRadius, m, v);
      const Measured p = sphere_on_plate(eps, v, plate.contact_time);
      INFO("eps " << eps << ", v " << v << " m/s: plate rebound " << p.rebound_speed / v);
      CHECK(p.rebound_speed / v == Approx(eps).epsilon(0.02));
      // A damped contact is shorter and its peak lower than Hertz's elastic one.
      CHECK(p.contact_time < plate.contact_time);
      CHECK(p.peak_force < plate.peak_force);
      const HertzImpact pair(e_star_of(kYoungOre, kNuOre, kYoungOre, kNuOre), kRadius / 2, m / 2, v);
      const Measured s = sphere_on_sphere(eps, v, pair.contact_time);
      INFO("two spheres rebound " << s.rebound_speed / v);
      CHECK(s.rebound_speed / v == Approx(eps).epsilon(0.02));
    }
  }
}

TEST_CASE("hertz_mindlin: the breakage trigger reads the sphere's share of the impact energy",
          "[hertz_mindlin][simulation]") {
  // At the deepest point of an elastic impact the whole kinetic energy 1/2 m v^2 is in the contact;
  // the ore's share is its compliance's, (1 - nu^2)/E against the steel's.
  const double m = sphere_mass(), v = 2.0;
  const HertzImpact plate(e_star_of(kYoungOre, kNuOre, kYoungSteel, kNuSteel), kRadius, m, v);
  const Measured p = sphere_on_plate(1.0, v, plate.contact_time);
  const double c_ore = (1 - kNuOre * kNuOre) / kYoungOre, c_steel = (1 - kNuSteel * kNuSteel) / kYoungSteel;
  const double expected = c_ore / (c_ore + c_steel) * 0.5 * v * v;  // J/kg
  INFO("peak E_cs " << p.peak_strain_energy << " J/kg, expected " << expected);
  CHECK(p.peak_strain_energy == Approx(expected).epsilon(0.005));
}

TEST_CASE("hertz_mindlin: a pair of a material without Poisson's ratio, and stored-energy hand-over, are refused",
          "[hertz_mindlin]") {
  MaterialLibrary lib = hertz_materials(0.5);
  lib.materials[1].props.poisson_ratio = std::nan("");
  Simulation sim(lib, SimulationSettings{});
  sphere_at_rest_on_plate(sim);
  CHECK_THROWS_WITH(sim.prepare(), Catch::Contains("needs the Poisson's ratio of steel"));

  SimulationSettings handover;
  handover.fragment_inheritance = FragmentInheritance::stored_energy;
  Simulation sim2(hertz_materials(0.5), handover);
  sphere_at_rest_on_plate(sim2);
  CHECK_THROWS_WITH(sim2.prepare(), Catch::Contains("fragment_inheritance stored_energy"));
}

TEST_CASE("hertz_mindlin: the timestep rule is 3 / N_load of the particles' Rayleigh time", "[hertz_mindlin]") {
  for (int loading_steps : {15, 30}) {
    SimulationSettings set;
    set.loading_steps = loading_steps;
    Simulation sim(hertz_materials(0.5), set);
    sphere_at_rest_on_plate(sim);
    sim.prepare();
    const double shear = kYoungOre / (2 * (1 + kNuOre));
    const double rayleigh = M_PI * kRadius * std::sqrt(kDensityOre / shear) / (0.1631 * kNuOre + 0.8766);
    CHECK(sim.timestep() == Approx(3.0 / loading_steps * rayleigh).epsilon(1e-12));
  }
}

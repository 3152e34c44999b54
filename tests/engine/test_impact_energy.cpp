// Where the energy of a centred impact goes (spec BREAKAGE_MODEL.md section 3): at the peak of a
// head-on impact all the kinetic energy is in the contact spring, and a particle's own share of
// it, E_cs, is the contact energy split by stiffness (springs in series). These are the
// analytical answers the breakage verification cases build on: a face-down particle hitting a
// plate 200x stiffer stores E_cs = E K_c / K_i = E Y_w / (Y_i + Y_w) = 0.995 E; two equal spheres
// meeting head-on each store their own specific kinetic energy.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double kYoungOre = 5e8, kYoungSteel = 1e11;

MaterialLibrary tough_ore(double friction) { return test::tough_ore(kYoungOre, kYoungSteel, friction); }

// Fine timesteps: the sampled peak of a half sine with N_load steps per loading quarter is low by
// at most 1 - cos^2(pi / (4 N_load)) = 6e-5 at N_load = 100; symplectic Euler shifts the peak
// energy by O((omega dt)^2) = O(2.5e-4).
SimulationSettings fine_settings() {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.loading_steps = 100;
  set.breakage_seed = 5;
  set.replace_broken = false;
  return set;
}

// A fixed steel plate (material 1) at z = 0, facing up.
void add_plate(Simulation& sim) { sim.add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.05), 1); }

// Runs until every particle's first contact is over; returns each particle's peak E_cs.
std::vector<double> peak_strain_energy(Simulation& sim, int steps) {
  std::vector<double> peak(sim.particles().num_slots(), 0.0);
  for (int s = 0; s < steps; ++s) {
    sim.step(1);
    auto e = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().strain_energy);
    for (std::size_t i = 0; i < peak.size(); ++i) peak[i] = std::max(peak[i], e(i));
  }
  return peak;
}

}  // namespace

TEST_CASE("a face-down block hitting a stiff plate stores E_cs = E Y_w / (Y_i + Y_w) at the peak",
          "[simulation][impact_energy]") {
  for (const double friction : {0.0, 0.5}) {
    Simulation sim(tough_ore(friction), fine_settings());
    const int box = sim.shapes().add(make_box(0.01, 0.008, 0.006));
    add_plate(sim);
    const double v = 20.0;  // E = 200 J/kg
    ParticleSpec p;
    p.shape = box;
    p.material = 0;
    p.position = Vec3{0, 0, 0.003 + 1e-5};
    p.velocity = Vec3{0, 0, -v};
    sim.add_particles({p});
    sim.prepare();
    // Approach (0.5 us) plus the contact (loading + unloading, well under 100 us).
    const std::vector<double> peak = peak_strain_energy(sim, static_cast<int>(1e-4 / sim.timestep()));
    const double expected = 0.5 * v * v * kYoungSteel / (kYoungOre + kYoungSteel);
    INFO("friction " << friction << ": peak E_cs " << peak[0] << " J/kg, expected " << expected);
    CHECK(peak[0] == Approx(expected).epsilon(1e-3));
  }
}

TEST_CASE("two equal spheres meeting head-on each store their own specific kinetic energy",
          "[simulation][impact_energy]") {
  Simulation sim(tough_ore(0.5), fine_settings());
  const double r = 0.004, v = 15.0;
  const int ball = sim.shapes().add_sphere(r);
  ParticleSpec a, b;
  a.shape = b.shape = ball;
  a.material = b.material = 0;
  a.position = Vec3{-r - 1e-5, 0, 0};
  b.position = Vec3{r + 1e-5, 0, 0};
  a.velocity = Vec3{v, 0, 0};
  b.velocity = Vec3{-v, 0, 0};
  sim.add_particles({a, b});
  sim.prepare();
  const std::vector<double> peak = peak_strain_energy(sim, static_cast<int>(1e-4 / sim.timestep()));
  // K_c = K/2, all the kinetic energy m v^2 (both) in the contact at the peak, F^2/(2 K_c) = m v^2,
  // and each particle's own spring holds half of it: F^2 / (2 K) = m v^2 / 2.
  const double expected = 0.5 * v * v;
  INFO("peak E_cs " << peak[0] << ", " << peak[1] << " J/kg, expected " << expected);
  CHECK(peak[0] == Approx(expected).epsilon(1e-3));
  CHECK(peak[1] == Approx(expected).epsilon(1e-3));
}

TEST_CASE("an off-centre edge impact stores only the effective-mass share: E_cs = E K_c/K_i m_eff/m",
          "[simulation][impact_energy]") {
  // A cube of side a turned by 20 degrees about x lands on one edge, parallel to x, at a lever
  // arm h = (a / sqrt 2) sin 25 deg = 0.2988 a from the vertical through its centre. Without
  // friction the normal impulse sees the effective mass m_eff = 1 / (1/m + h^2 / I), I = m a^2 / 6,
  // so m_eff / m = 1 / (1 + 6 h^2 / a^2) = 0.651: a third of the energy stays as rotation and
  // translation at the peak. This is the off-centre share that makes random-orientation single
  // impacts break less than P0(E) says (README, verification cases). The cube spins up during the
  // contact (omega = h m_eff v / I, about 15 v/a rad/s): at 0.2 m/s it turns by 6e-4 rad before
  // the peak, which changes the lever arm by 0.13% and m_eff/m by under 0.1%; at 20 m/s it would
  // turn by 0.06 rad and store 1% less.
  Simulation sim(tough_ore(0.0), fine_settings());
  const double a = 0.008, th = 20 * M_PI / 180;
  const int cube = sim.shapes().add(make_box(a, a, a));
  add_plate(sim);
  const double v = 0.2;
  const double lowest = a / std::sqrt(2.0) * std::sin(M_PI / 4 + th);  // depth of the edge below the centre
  ParticleSpec p;
  p.shape = cube;
  p.material = 0;
  p.orientation = Quat::from_axis_angle(Vec3{1, 0, 0}, th);
  p.position = Vec3{0, 0, lowest + 1e-7};
  p.velocity = Vec3{0, 0, -v};
  sim.add_particles({p});
  sim.prepare();
  const std::vector<double> peak = peak_strain_energy(sim, static_cast<int>(1e-4 / sim.timestep()));
  const double h = a / std::sqrt(2.0) * std::cos(M_PI / 4 + th);
  const double share = 1.0 / (1.0 + 6 * h * h / (a * a));
  const double expected = 0.5 * v * v * kYoungSteel / (kYoungOre + kYoungSteel) * share;
  INFO("lever arm " << h / a << " a, m_eff/m " << share << ": peak E_cs " << peak[0] << " J/kg, expected " << expected);
  CHECK(peak[0] == Approx(expected).epsilon(1e-3));
}

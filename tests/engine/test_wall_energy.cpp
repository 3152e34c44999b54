// Moving walls drive particles: the energy balance closes, a free-spinning wall spins up and
// takes the angular momentum the particles lose; a wall's reported force, torque and power agree
// with the particles' weight and momentum and with the wall's angular velocity.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

using test::blocks_on_plate;
using test::host;
using test::particle_momenta;

/// Total mass of the live particles, kg.
double particle_mass(const Simulation& sim) {
  auto m = host(sim.particles().mass);
  auto alive = host(sim.particles().alive);
  double total = 0;
  for (int i = 0; i < sim.particles().num_slots(); ++i) total += alive(i) ? m(i) : 0.0;
  return total;
}

}  // namespace

TEST_CASE("a rotating wall: its work equals the particles' energy gain plus what contacts absorbed", "[simulation][wall]") {
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  blocks_on_plate(sim, WallMotion::make(AxisRotation::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 20.0)));
  sim.prepare();
  const EnergyReport e0 = sim.energies();
  const int steps = static_cast<int>(0.1 / sim.timestep());
  sim.step(steps);
  const EnergyReport e1 = sim.energies();
  const double gained = (e1.translational + e1.rotational + e1.potential) -
                        (e0.translational + e0.rotational + e0.potential);
  const double absorbed = e1.absorbed - e0.absorbed;
  const double work = e1.wall_work - e0.wall_work;
  INFO("wall work " << work << " J, gained " << gained << " J, absorbed " << absorbed << " J");
  // The turntable did work (friction drags the blocks round and dissipates).
  REQUIRE(work > 1e-4);
  REQUIRE(absorbed > 0);
  // Balance: the blocks fall 0.5-7 mm onto the plate first, so gravity's work is in `gained`
  // (potential energy) and in `absorbed` (the impacts). The bar, 1% of the wall's work:
  // the accounting uses the step-averaged velocities that make each particle's received work its
  // kinetic energy change under symplectic Euler, so what is left is the rotation's O(dt^2) and
  // round-off (2e-6 of the work here).
  CHECK(std::fabs(work - (gained + absorbed)) < 0.01 * work);
  // The reported power is the work's rate: a wall that turns at 20 rad/s under friction.
  const std::vector<WallReport> r = sim.wall_reports();
  REQUIRE(r.size() == 1);
  CHECK(r[0].work == Approx(e1.wall_work));
}

TEST_CASE("a rotating wall's power is its angular velocity times the torque of its contacts", "[simulation][wall]") {
  // The turntable turns about z through the world origin at 20 rad/s, so at a contact point c
  // its velocity is w x c, and the power it delivers, -sum f . (w x c) with f the force on the
  // wall, is -w . sum c x f = -20 tau_z, tau the reported torque about the origin. The two are
  // summed separately from the same contacts: equal to round-off, on every step.
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const double omega = 20.0;
  blocks_on_plate(sim, WallMotion::make(AxisRotation::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, omega)));
  sim.prepare();
  const int steps = static_cast<int>(0.05 / sim.timestep());
  int driven = 0;
  double worst = 0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const WallReport r = sim.wall_reports()[0];
    const double scale = omega * norm(r.torque);
    if (scale == 0) continue;
    ++driven;
    worst = std::fmax(worst, std::fabs(r.power + omega * r.torque.z) / scale);
    // No torque about x, y can do work on a wall turning about z: the power does not see them.
  }
  INFO("steps with contacts " << driven << " of " << steps << ", worst |P + w tau_z| / (w |tau|) " << worst);
  REQUIRE(driven > steps / 4);  // the blocks land after about 0.03 s
  CHECK(worst < 1e-12);
}

TEST_CASE("a resting pile's wall force is its weight, and the wall force is the particles' momentum change", "[simulation][wall]") {
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  blocks_on_plate(sim, WallMotion::fixed());
  sim.prepare();
  const double mass = particle_mass(sim);
  const Vec3 g = set.gravity;
  // Let the 27 blocks fall and come to rest (0.15 s), then follow a window of 0.02 s.
  sim.step(static_cast<int>(0.15 / sim.timestep()));
  Vec3 p0, l0, p1, l1;
  particle_momenta(sim, p0, l0);
  const int steps = static_cast<int>(0.02 / sim.timestep());
  const double dt = sim.timestep();
  Vec3 impulse;  // sum over the steps of the force on the wall times dt
  for (int s = 0; s < steps; ++s) {
    sim.step();
    impulse += dt * sim.wall_reports()[0].force;
  }
  particle_momenta(sim, p1, l1);
  const double T = steps * dt;
  // Newton for the particles: the plate is their only external contact and particle-particle
  // forces cancel pair by pair, so p1 - p0 = (M g - wall force) summed over the steps, exactly
  // up to round-off (symplectic Euler updates m v by dt f; 27 particles, 4500 steps).
  const Vec3 expected = mass * T * g - (p1 - p0);
  INFO("impulse on the wall " << impulse.x << ", " << impulse.y << ", " << impulse.z << " N s; M g T "
                              << mass * T * g.z << " N s; momentum change " << (p1 - p0).z << " N s; residual "
                              << norm(impulse - expected) / (mass * norm(g) * T));
  CHECK(norm(impulse - expected) < 1e-9 * mass * norm(g) * T);
  // At rest (the kinetic energy has decayed), the mean force is the weight: within 1%, which
  // bounds the pile's mean vertical acceleration by 0.01 g over the window.
  const Vec3 mean = (1.0 / T) * impulse;
  CHECK(std::fabs(mean.z - mass * g.z) < 0.01 * mass * std::fabs(g.z));
  CHECK(std::hypot(mean.x, mean.y) < 0.01 * mass * std::fabs(g.z));
}

TEST_CASE("a free-spinning wall is spun up by the particles' torque", "[simulation][wall]") {
  // The same blocks, set spinning at 20 rad/s, on a free turntable of moment of inertia I:
  // friction spins the table up until both turn together; angular momentum about z is shared.
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const double inertia = 2e-6;  // kg m2, comparable with the blocks' own
  blocks_on_plate(sim, WallMotion::make(FreeSpin::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, inertia, 0.0, 0.0)));
  {
    auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().position);
    auto v = Kokkos::create_mirror_view(sim.particles().velocity);
    auto w = Kokkos::create_mirror_view(sim.particles().angular_velocity);
    for (int i = 0; i < sim.particles().num_slots(); ++i) {
      v(i) = cross(Vec3{0, 0, 20.0}, Vec3{x(i).x, x(i).y, 0});
      w(i) = Vec3{0, 0, 20.0};
    }
    Kokkos::deep_copy(sim.particles().velocity, v);
    Kokkos::deep_copy(sim.particles().angular_velocity, w);
  }
  sim.prepare();
  REQUIRE(sim.walls().spin_state(0).angular_speed == 0.0);
  Vec3 p0, l0, p1, l1;
  particle_momenta(sim, p0, l0);
  sim.step(static_cast<int>(0.1 / sim.timestep()));
  particle_momenta(sim, p1, l1);
  const FreeSpin s = sim.walls().spin_state(0);
  INFO("turntable speed after 0.1 s: " << s.angular_speed << " rad/s; particles' L_z " << l0.z << " -> " << l1.z
                                       << " kg m2/s, table's " << inertia * s.angular_speed);
  // Spun up in the particles' sense of rotation, and not beyond their speed.
  CHECK(s.angular_speed > 0.5);
  CHECK(s.angular_speed < 20.0);
  // Angular momentum about the table's axis (z through the origin) is shared, not made: gravity
  // has no torque about z, particle-particle contacts cancel pair by pair, and a contact's force
  // acts at one point on both sides, so what the table gains (I times its speed, advanced by its
  // spin torque each step) the particles lose. Symplectic Euler keeps r x m v exact for the torque
  // at the step's positions, so the sum holds to round-off.
  CHECK(std::fabs(l1.z + inertia * s.angular_speed - l0.z) < 1e-9 * std::fabs(l0.z));
}

// Moving walls drive particles: the energy balance closes, a free-spinning wall spins up.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "kernels/Simulation.hpp"
#include "tests/dem/Fixtures.hpp"

using namespace oredem;

namespace {

// 27 small blocks on a square plate (material 1) that turns about z through the origin.
void blocks_on_plate(Simulation& sim, const WallMotion& motion) {
  const int shape = test::add_bed_shape(sim, "box8", 0.005);
  std::vector<ParticleSpec> specs;
  for (int k = 0; k < 27; ++k) {
    ParticleSpec s;
    s.shape = shape;
    s.position = Vec3{-0.012 + 0.012 * (k % 3), -0.012 + 0.012 * ((k / 3) % 3), 0.004 + 0.007 * (k / 9)};
    s.orientation = Quat::from_axis_angle(Vec3{0.3, 1, 0.2 * k}, 0.1 * k);
    specs.push_back(s);
  }
  sim.add_particles(specs);
  Wall plate;
  plate.name = "turntable";
  plate.mesh = make_plane(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0.05, 0.05);
  plate.motion = motion;
  plate.material = 1;
  sim.add_wall(plate);
}

}  // namespace

TEST_CASE("a rotating wall: its work equals the particles' energy gain plus what contacts absorbed", "[simulation][wall]") {
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  blocks_on_plate(sim, WallMotion::axis_rotation(AxisRotation::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 20.0)));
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
  // (potential energy) and in `absorbed` (the impacts): the balance holds for the total.
  CHECK(std::fabs(work - (gained + absorbed)) < 0.01 * (work + std::fabs(gained) + absorbed));
  // The reported power is the work's rate: a wall that turns at 20 rad/s under friction.
  const std::vector<WallReport> r = sim.wall_reports();
  REQUIRE(r.size() == 1);
  CHECK(r[0].work == Approx(e1.wall_work));
}

TEST_CASE("a free-spinning wall is spun up by the particles' torque", "[simulation][wall]") {
  // The same blocks, set spinning at 20 rad/s, on a free turntable of moment of inertia I:
  // friction spins the table up until both turn together; angular momentum about z is shared.
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const double inertia = 2e-6;  // kg m2, comparable with the blocks' own
  blocks_on_plate(sim, WallMotion::free_spinning(FreeSpin::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, inertia, 0.0, 0.0)));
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
  sim.step(static_cast<int>(0.1 / sim.timestep()));
  const FreeSpin s = sim.walls().spin_state(0);
  INFO("turntable speed after 0.1 s: " << s.angular_speed << " rad/s");
  // Spun up in the particles' sense of rotation, and not beyond their speed.
  CHECK(s.angular_speed > 0.5);
  CHECK(s.angular_speed < 20.0);
}

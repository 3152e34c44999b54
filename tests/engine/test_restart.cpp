// A run continued from a snapshot is bit-identical to the uninterrupted run.
#include <catch2/catch.hpp>

#include <cstring>

#include "core/WallMotion.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

struct Scene {
  Simulation sim{test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), SimulationSettings{}};
  Scene() {
    const int shape = test::add_bed_shape(sim, "shape1", 0.005, 3);
    double hx = 0, hz = 0;
    test::lattice_bed(sim, shape, 64, 7, hx, hz);
    // A free-spinning turntable under the bed keeps wall state in play.
    Wall table;
    table.name = "table";
    table.mesh = make_plane(Vec3{0, 0, 0.0005}, Vec3{0, 0, 1}, 0.5 * hx, 0.5 * hx);
    table.motion = WallMotion::make(FreeSpin::make(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 1e-6, 0.0, 3.0));
    table.material = 1;
    sim.add_wall(table);
    sim.prepare();
  }
};

template <class V>
void copy_field(const V& to, const V& from) {
  Kokkos::deep_copy(to, from);
}

std::vector<Vec3> positions(const Simulation& sim) {
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().position);
  return std::vector<Vec3>(x.data(), x.data() + sim.particles().num_slots());
}

}  // namespace

TEST_CASE("restart from a snapshot is bit-identical", "[simulation][restart]") {
  const int half = 8000;
  Scene straight;
  straight.sim.step(2 * half);

  Scene first;
  first.sim.step(half);
  const SimulationSnapshot snap = first.sim.snapshot();
  REQUIRE(!snap.pp_keys.empty());  // contacts with history are carried
  REQUIRE(!snap.pw_keys.empty());

  // A new run built the same way, its particles overwritten with the snapshot's.
  Scene second;
  ParticleStore& to = second.sim.particles();
  const ParticleStore& from = first.sim.particles();
  copy_field(to.position, from.position);
  copy_field(to.velocity, from.velocity);
  copy_field(to.angular_velocity, from.angular_velocity);
  copy_field(to.orientation, from.orientation);
  copy_field(to.force, from.force);
  copy_field(to.torque, from.torque);
  second.sim.restore(snap);
  REQUIRE(second.sim.time() == first.sim.time());
  REQUIRE(second.sim.timestep() == first.sim.timestep());
  second.sim.step(half);

  const std::vector<Vec3> a = positions(straight.sim), b = positions(second.sim);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
  CHECK(second.sim.walls().spin_state(0).angular_speed == straight.sim.walls().spin_state(0).angular_speed);
  CHECK(second.sim.energies().wall_work == straight.sim.energies().wall_work);
  // Without the contact history the continuation differs (the check above can fail).
  Scene amnesiac;
  ParticleStore& to2 = amnesiac.sim.particles();
  copy_field(to2.position, from.position);
  copy_field(to2.velocity, from.velocity);
  copy_field(to2.angular_velocity, from.angular_velocity);
  copy_field(to2.orientation, from.orientation);
  SimulationSnapshot forgetful = snap;
  forgetful.pp_keys.clear();
  forgetful.pp_history.clear();
  amnesiac.sim.restore(forgetful);
  amnesiac.sim.step(half);
  const std::vector<Vec3> c = positions(amnesiac.sim);
  CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(Vec3)) != 0);
}

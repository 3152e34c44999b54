// Contact history carried across neighbour-list rebuilds in a run (kernels/ContactHistory.hpp):
// a pile whose lists are rebuilt hundreds of times moves bit for bit as one whose lists are not.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <memory>

#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;
using test::host;

TEST_CASE("contacts keep their springs across list rebuilds: a pile's run is the same with and without them",
          "[history][simulation]") {
  // 27 blocks (test::blocks_on_plate) fall on a plate and come to rest on it and on each other:
  // particle-particle and particle-wall contacts whose tangential springs carry load (friction
  // 0.5). In run B a 28th
  // block flies far away at 8 m/s, so its displacement triggers a full rebuild of both lists every
  // few steps; in run A it stands still. Nothing touches it, so if every lasting contact's history
  // (normal force, overlap, tangential spring, slip state, GJK tetrahedron) is carried across the
  // rebuilds, the 27 blocks move bit for bit as in run A. A contact that lost its tangential
  // spring at a rebuild would restart it at zero and its blocks would slip.
  const auto run = [](double tracer_speed, int& rebuilds) {
    SimulationSettings set;
    auto sim = std::make_unique<Simulation>(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
    test::blocks_on_plate(*sim, WallMotion::fixed());
    ParticleSpec tracer;
    tracer.shape = 0;  // the blocks' shape
    tracer.position = Vec3{0.5, 0, 0.01};
    tracer.velocity = Vec3{0, tracer_speed, 0};
    sim->add_particles({tracer});
    sim->prepare();
    sim->step(static_cast<int>(0.1 / sim->timestep()));
    rebuilds = sim->rebuilds();
    return sim;
  };
  int rebuilds_a = 0, rebuilds_b = 0;
  const auto a = run(0.0, rebuilds_a);
  const auto b = run(8.0, rebuilds_b);
  INFO("rebuilds: " << rebuilds_a << " (tracer at rest), " << rebuilds_b << " (tracer at 8 m/s)");
  // 8 m/s over 0.1 s is 0.8 m: a rebuild each time the tracer has moved half the skin (0.5 mm).
  REQUIRE(rebuilds_b > rebuilds_a + 500);
  auto xa = host(a->particles().position), xb = host(b->particles().position);
  auto va = host(a->particles().velocity), vb = host(b->particles().velocity);
  auto wa = host(a->particles().angular_velocity), wb = host(b->particles().angular_velocity);
  auto qa = host(a->particles().orientation), qb = host(b->particles().orientation);
  int same = 0;
  for (int i = 0; i < 27; ++i) {
    same += xa(i).x == xb(i).x && xa(i).y == xb(i).y && xa(i).z == xb(i).z && va(i).x == vb(i).x && va(i).y == vb(i).y &&
            va(i).z == vb(i).z && wa(i).x == wb(i).x && wa(i).y == wb(i).y && wa(i).z == wb(i).z && qa(i).w == qb(i).w &&
            qa(i).x == qb(i).x && qa(i).y == qb(i).y && qa(i).z == qb(i).z;
  }
  CHECK(same == 27);
  // The blocks did land and rest on the plate and on each other (the contacts had loads to keep).
  auto za = host(a->particles().position);
  int resting = 0;
  for (int i = 0; i < 27; ++i) resting += za(i).z < 0.02 ? 1 : 0;
  CHECK(resting == 27);
  CHECK(a->energies().absorbed > 0);
}

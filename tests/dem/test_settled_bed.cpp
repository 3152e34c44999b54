// A bed of 1000 polyhedra settling in a box: energy decays, nobody escapes, runs repeat exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "kernels/Simulation.hpp"
#include "tests/dem/Fixtures.hpp"

using namespace oredem;

namespace {

struct BedResult {
  std::vector<Vec3> x;
  std::vector<double> kinetic;  ///< total kinetic energy every 1000 steps
  double hx = 0, hz = 0;
};

BedResult settle(const std::string& shape_kind, int n, int steps) {
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const int shape = test::add_bed_shape(sim, shape_kind, 0.005);
  BedResult r;
  test::lattice_bed(sim, shape, n, 42, r.hx, r.hz);
  sim.prepare();
  for (int s = 0; s < steps; s += 1000) {
    sim.step(1000);
    const EnergyReport e = sim.energies();
    r.kinetic.push_back(e.translational + e.rotational);
  }
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().position);
  r.x.assign(x.data(), x.data() + sim.particles().num_slots());
  return r;
}

}  // namespace

TEST_CASE("a settled bed of 1000 polyhedra comes to rest in its box, reproducibly", "[simulation][bed]") {
  const int steps = 30000;
  const BedResult a = settle("box8", 1000, steps);
  // Nobody left the box (a bounding radius of slack for the particles' extent).
  int outside = 0;
  for (const Vec3& x : a.x)
    if (std::fabs(x.x) > a.hx || std::fabs(x.y) > a.hx || x.z < 0 || x.z > a.hz) ++outside;
  CHECK(outside == 0);
  // The kinetic energy of the fall is dissipated: the last value is a small fraction of the peak.
  double peak = 0;
  for (double k : a.kinetic) peak = std::fmax(peak, k);
  INFO("kinetic energy: peak " << peak << " J, final " << a.kinetic.back() << " J");
  CHECK(a.kinetic.back() < 0.02 * peak);
  // Same seed, same thread count: bit-identical positions.
  const BedResult b = settle("box8", 1000, steps);
  REQUIRE(a.x.size() == b.x.size());
  CHECK(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)) == 0);
}

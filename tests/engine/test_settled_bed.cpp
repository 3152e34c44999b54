// A bed of 1000 polyhedra settling in a box: energy decays, nobody escapes, runs repeat exactly.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

struct BedResult {
  std::vector<Vec3> x;
  std::vector<double> kinetic;  ///< total kinetic energy every 1000 steps
  double hx = 0, hz = 0;
  double syncs_per_step_settled = 0;  ///< blocking host reads per step over the last 5000 steps
  std::int64_t late_rebuilds = 0;
};

BedResult settle(const std::string& shape_kind, int n, int steps) {
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const int shape = test::add_bed_shape(sim, shape_kind, 0.005);
  BedResult r;
  test::lattice_bed(sim, shape, n, 42, r.hx, r.hz);
  sim.prepare();
  std::int64_t syncs_before = 0;
  for (int s = 0; s < steps; s += 1000) {
    if (s == steps - 5000) syncs_before = sim.host_syncs();
    sim.step(1000);
    const EnergyReport e = sim.energies();
    r.kinetic.push_back(e.translational + e.rotational);
  }
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().position);
  r.x.assign(x.data(), x.data() + sim.particles().num_slots());
  r.syncs_per_step_settled = static_cast<double>(sim.host_syncs() - syncs_before) / 5000;
  r.late_rebuilds = sim.late_rebuilds();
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
  // The lists' check reads the device at most every Simulation::kMaxCheckInterval steps once the
  // bed is at rest (issue 22's target: under 0.1 blocking reads a step), and its look-ahead never
  // let a particle outrun the lists, from the fall to rest.
  INFO("host syncs per step, settled: " << a.syncs_per_step_settled);
  CHECK(a.syncs_per_step_settled < 0.1);
  CHECK(a.late_rebuilds == 0);
  // Same seed, same thread count: bit-identical positions.
  const BedResult b = settle("box8", 1000, steps);
  REQUIRE(a.x.size() == b.x.size());
  CHECK(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)) == 0);
}

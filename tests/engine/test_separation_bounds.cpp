// Separation bounds (kernels/SeparationBound.hpp) skip polyhedron pairs still apart along the
// axis that separated them. They must change no result: beds of boxes and of shape #1 falling
// into their box, run with and without them, end bit for bit in the same state, while the bounds
// keep pairs out of the narrow phase on the way.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

struct BedState {
  std::vector<Vec3> x, v, w;
  std::vector<Quat> q;
  std::int64_t most_kept_apart = 0;  ///< the largest pairs_kept_apart() seen between chunks
  std::size_t most_contacts = 0;     ///< the most particle-particle contacts seen between chunks
};

template <class T, class V>
std::vector<T> host_copy(const V& view, int n) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), view);
  return std::vector<T>(h.data(), h.data() + n);
}

BedState run_bed(const std::string& kind, bool bounds) {
  SimulationSettings set;
  set.separation_bounds = bounds;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const int shape = test::add_bed_shape(sim, kind, 0.005, 3);
  double hx = 0, hz = 0;
  test::lattice_bed(sim, shape, 216, 9, hx, hz);
  sim.prepare();
  BedState r;
  for (int chunk = 0; chunk < 20; ++chunk) {
    sim.step(1000);
    r.most_kept_apart = std::max(r.most_kept_apart, sim.pairs_kept_apart());
    r.most_contacts = std::max(r.most_contacts, sim.snapshot().pp_keys.size());
  }
  const ParticleStore& p = sim.particles();
  const int n = p.num_slots();
  r.x = host_copy<Vec3>(p.position, n);
  r.v = host_copy<Vec3>(p.velocity, n);
  r.w = host_copy<Vec3>(p.angular_velocity, n);
  r.q = host_copy<Quat>(p.orientation, n);
  return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("separation bounds change no bit of a falling polyhedron bed", "[simulation][separation]") {
  for (const std::string kind : {"box8", "shape1"}) {
    SECTION(kind) {
      const BedState with = run_bed(kind, true), without = run_bed(kind, false);
      INFO(kind << ": at most " << with.most_kept_apart << " candidate pairs kept apart by the bounds, "
                << with.most_contacts << " particle contacts");
      CHECK(with.most_kept_apart > 100);  // the bounds did skip pairs
      CHECK(with.most_contacts > 100);    // and the particles did collide
      CHECK(without.most_kept_apart == 0);
      CHECK(same_bits(with.x, without.x));
      CHECK(same_bits(with.v, without.v));
      CHECK(same_bits(with.w, without.w));
      CHECK(same_bits(with.q, without.q));
    }
  }
}

// Contact history carried across neighbour-list rebuilds (kernels/ContactHistory.hpp): a
// lasting contact keeps its springs when the lists are built again, a pair that is new, or whose
// slot now holds another particle (a new id), starts from none.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "kernels/ContactHistory.hpp"
#include "engine/Simulation.hpp"
#include "tests/dem/Fixtures.hpp"

using namespace oredem;

namespace {

template <class T>
Kokkos::View<T*, MemorySpace> device_view(const std::vector<T>& v, const char* label) {
  Kokkos::View<T*, MemorySpace> d(std::string(label), v.size());
  auto h = Kokkos::create_mirror_view(d);
  for (std::size_t k = 0; k < v.size(); ++k) h(k) = v[k];
  Kokkos::deep_copy(d, h);
  return d;
}

using test::host;

PairList make_pairs(const std::vector<int>& rows, const std::vector<int>& neighbors) {
  return PairList{device_view(rows, "test::rows"), device_view(neighbors, "test::neighbors")};
}

PairIncidenceList make_rows(const std::vector<int>& begin, const std::vector<int>& end, const std::vector<int>& neighbors,
                            const std::vector<int>& pairs) {
  return PairIncidenceList{device_view(begin, "test::begin"), device_view(end, "test::end"),
                           device_view(neighbors, "test::row_neighbors"), device_view(pairs, "test::row_pairs")};
}

/// A history that no other pair has: every field set from \p k.
ContactHistory distinct_history(int k) {
  ContactHistory h;
  h.overlap = 1e-6 * (k + 1);
  h.normal_force = 0.5 * (k + 1);
  h.tangential_force = Vec3{0.1 * k, -0.2 * k, 0.05};
  h.normal = normalized(Vec3{1.0, 0.1 * k, 0.3});
  h.sliding = k % 2;
  h.simplex.n = 4;
  for (int v = 0; v < 4; ++v) {
    h.simplex.a[v] = k + v;
    h.simplex.b[v] = 2 * k + v;
  }
  return h;
}

bool same_history(const ContactHistory& a, const ContactHistory& b) {
  bool same = a.overlap == b.overlap && a.normal_force == b.normal_force && a.sliding == b.sliding &&
              a.tangential_force.x == b.tangential_force.x && a.tangential_force.y == b.tangential_force.y &&
              a.tangential_force.z == b.tangential_force.z && a.normal.x == b.normal.x && a.normal.y == b.normal.y &&
              a.normal.z == b.normal.z && a.simplex.n == b.simplex.n;
  for (int v = 0; v < 4; ++v) same = same && a.simplex.a[v] == b.simplex.a[v] && a.simplex.b[v] == b.simplex.b[v];
  return same;
}

}  // namespace

TEST_CASE("remap_contact_history: lasting pairs keep their history, new and re-used pairs start from none",
          "[history]") {
  // Before: slots 0-3 hold ids 10-13, pairs (0,1), a free slot, (0,2), (1,3), (2,3) (as a
  // patch leaves them), and the full rows with room and a moved row (row 1 at the end).
  // After: the particle of slot 2 was removed and a new one (id 20) put in its slot; the list was
  // built again: pairs (0,1), (0,2), (0,3), (1,2), (1,3), (2,3).
  const std::vector<std::int64_t> old_ids{10, 11, 12, 13}, new_ids{10, 11, 20, 13};
  const PairList old_pairs = make_pairs({0, -1, 0, 1, 2}, {1, -1, 2, 3, 3});
  const PairIncidenceList old_rows = make_rows({0, 9, 3, 6}, {2, 11, 5, 8}, {1, 2, -1, 0, 3, -1, 1, 2, -1, 0, 3},
                                               {0, 2, -1, 2, 4, -1, 3, 4, -1, 0, 3});
  const PairList new_pairs = make_pairs({0, 0, 0, 1, 1, 2}, {1, 2, 3, 2, 3, 3});
  const auto old_id = device_view(old_ids, "test::old_id");
  const auto new_id = device_view(new_ids, "test::new_id");

  Kokkos::View<ContactKey*, MemorySpace> old_keys("test::old_keys", old_pairs.num_pairs());
  Kokkos::View<ContactKey*, MemorySpace> new_keys("test::new_keys", new_pairs.num_pairs());
  fill_contact_keys(old_pairs, old_id, true, old_keys);
  fill_contact_keys(new_pairs, new_id, true, new_keys);
  CHECK(host(old_keys)(1) == ContactKey{});  // a free slot has no key

  std::vector<ContactHistory> old_h;
  for (int k = 0; k < old_pairs.num_pairs(); ++k) old_h.push_back(distinct_history(k));
  const auto old_history = device_view(old_h, "test::old_history");
  Kokkos::View<ContactHistory*, MemorySpace> new_history("test::new_history", new_pairs.num_pairs());
  Kokkos::View<unsigned char*, MemorySpace> new_touching("test::new_touching", new_pairs.num_pairs());
  remap_contact_history(old_rows, old_keys, old_history, new_pairs, new_keys, new_history, new_touching);

  auto h = host(new_history);
  auto t = host(new_touching);
  const ContactHistory none{};
  // New pair k: (0,1) was old pair 0; (0,2) and (2,3) are the old slots' pairs with another
  // particle in slot 2 (a new id: the key differs); (0,3) and (1,2) are new; (1,3) was old pair 3.
  const int from_old[6] = {0, -1, -1, -1, 3, -1};
  for (int k = 0; k < new_pairs.num_pairs(); ++k) {
    INFO("new pair " << k);
    if (from_old[k] >= 0) {
      CHECK(same_history(h(k), old_h[from_old[k]]));
      CHECK(t(k) == 1);
    } else {
      CHECK(same_history(h(k), none));
      CHECK(t(k) == 0);
    }
  }
}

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

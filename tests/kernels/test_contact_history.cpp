// Contact history carried across neighbour-list rebuilds and restarts (kernels/ContactHistory.hpp):
// a lasting contact keeps its springs when the lists are built again, a pair that is new, or
// whose slot now holds another particle (a new id), starts from none; contacts held by key (a
// checkpoint's) find their pairs whatever slots their particles have now.
#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "kernels/ContactHistory.hpp"
#include "tests/testing/Fixtures.hpp"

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

TEST_CASE("keyed contacts: a checkpoint's contacts find their pairs after the particles moved to other slots",
          "[history]") {
  // Saved: particle pairs by ids (10, 11), (11, 13), (12, 13) and wall pairs (11, triangle 4),
  // (13, triangle 2), with distinct histories; one pair of a particle that is gone (id 99).
  // Now: ids 13, 12, 11, 10 in slots 0-3 (reversed, as a re-sort for locality would leave them),
  // so (10, 11) is now slots (3, 2): its row is slot 2 and its key is turned round.
  const std::vector<ContactKey> pp_keys{{10, 11}, {11, 13}, {12, 13}, {99, 10}};
  const std::vector<ContactKey> pw_keys{{11, 4}, {13, 2}};
  std::vector<ContactHistory> pp_h, pw_h;
  for (int k = 0; k < 4; ++k) pp_h.push_back(distinct_history(k));
  for (int k = 0; k < 2; ++k) pw_h.push_back(distinct_history(10 + k));
  const std::vector<std::int64_t> slot_id{13, 12, 11, 10};
  const auto id = device_view(slot_id, "test::slot_id");
  const KeyedContacts pp = keyed_contacts(pp_keys, pp_h, id, true);
  const KeyedContacts pw = keyed_contacts(pw_keys, pw_h, id, false);

  // The lists now: every particle pair of the four slots (lower slot first), and wall pairs of
  // slot 2 with triangles 3 and 4 and of slot 0 with triangle 2.
  const PairList pairs = make_pairs({0, 0, 0, 1, 1, 2}, {1, 2, 3, 2, 3, 3});
  const PairList walls = make_pairs({2, 2, 0}, {3, 4, 2});
  Kokkos::View<ContactKey*, MemorySpace> keys("test::keys", pairs.num_pairs()), wall_keys("test::wall_keys", walls.num_pairs());
  fill_contact_keys(pairs, id, true, keys);
  fill_contact_keys(walls, id, false, wall_keys);
  Kokkos::View<ContactHistory*, MemorySpace> h("test::h", pairs.num_pairs()), wh("test::wh", walls.num_pairs());
  Kokkos::View<unsigned char*, MemorySpace> t("test::t", pairs.num_pairs()), wt("test::wt", walls.num_pairs());
  remap_contact_history(pp.rows, pp.keys, pp.history, pairs, keys, h, t);
  remap_contact_history(pw.rows, pw.keys, pw.history, walls, wall_keys, wh, wt);

  // Slots (0,1) = ids (13,12): saved (12,13), turned round; (0,2) = (13,11): saved (11,13);
  // (2,3) = (11,10): saved (10,11); the others have none.
  const auto hh = host(h), hw = host(wh);
  const auto th = host(t);
  const int from_saved[6] = {2, 1, -1, -1, -1, 0};
  for (int p = 0; p < 6; ++p) {
    INFO("pair " << p);
    CHECK(same_history(hh(p), from_saved[p] >= 0 ? pp_h[from_saved[p]] : ContactHistory{}));
    CHECK(th(p) == (from_saved[p] >= 0 ? 1 : 0));
  }
  CHECK(same_history(hw(0), ContactHistory{}));  // (11, triangle 3): not saved
  CHECK(same_history(hw(1), pw_h[0]));           // (11, triangle 4)
  CHECK(same_history(hw(2), pw_h[1]));           // (13, triangle 2)
}

TEST_CASE("keyed contacts: thousands of saved contacts grouped on the device as a brute-force pass groups them",
          "[history]") {
  // 600 slots holding ids drawn sparsely and shuffled; 4000 distinct saved particle pairs among
  // 700 ids (some without a slot now: dropped) and 1500 wall pairs. Every kept contact must be in
  // the row of its lower slot (its key turned round where the slots are in the other order), each
  // row sorted by its other side, every history with its own key.
  std::mt19937_64 rng(7);
  std::vector<std::int64_t> ids(700);
  for (int k = 0; k < 700; ++k) ids[k] = 3 * k + 1000000007LL * (k % 5);
  std::shuffle(ids.begin(), ids.end(), rng);
  const std::vector<std::int64_t> slot_id(ids.begin(), ids.begin() + 600);
  std::map<std::int64_t, int> slot_of;
  for (int s = 0; s < 600; ++s) slot_of[slot_id[s]] = s;
  std::set<std::pair<std::int64_t, std::int64_t>> seen;
  std::vector<ContactKey> pp_keys, pw_keys;
  std::uniform_int_distribution<int> pick(0, 699), triangle(0, 49);
  while (pp_keys.size() < 4000) {
    const std::int64_t a = ids[pick(rng)], b = ids[pick(rng)];
    if (a == b || seen.count({a, b}) || seen.count({b, a})) continue;
    seen.insert({a, b});
    pp_keys.push_back({a, b});
  }
  seen.clear();
  while (pw_keys.size() < 1500) {
    const std::int64_t a = ids[pick(rng)], t = triangle(rng);
    if (seen.insert({a, t}).second) pw_keys.push_back({a, t});
  }
  std::vector<ContactHistory> pp_h, pw_h;
  for (std::size_t k = 0; k < pp_keys.size(); ++k) pp_h.push_back(distinct_history(static_cast<int>(k)));
  for (std::size_t k = 0; k < pw_keys.size(); ++k) pw_h.push_back(distinct_history(static_cast<int>(k) + 5000));
  const auto id = device_view(slot_id, "test::slot_id");

  for (const bool particles : {true, false}) {
    INFO((particles ? "particle pairs" : "wall pairs"));
    const std::vector<ContactKey>& keys = particles ? pp_keys : pw_keys;
    const std::vector<ContactHistory>& history = particles ? pp_h : pw_h;
    // Brute force: the kept contacts by (row, other side).
    std::map<std::pair<int, int>, int> expected;
    for (std::size_t c = 0; c < keys.size(); ++c) {
      const auto a = slot_of.find(keys[c].a);
      if (a == slot_of.end()) continue;
      int row = a->second, other = static_cast<int>(keys[c].b);
      if (particles) {
        const auto b = slot_of.find(keys[c].b);
        if (b == slot_of.end()) continue;
        other = b->second;
        if (other < row) std::swap(row, other);
      }
      expected[{row, other}] = static_cast<int>(c);
    }
    const KeyedContacts got = keyed_contacts(keys, history, id, particles);
    const auto begin = host(got.rows.begin), end = host(got.rows.end), neighbors = host(got.rows.neighbors);
    const auto pairs = host(got.rows.pairs);
    const auto k = host(got.keys);
    const auto h = host(got.history);
    REQUIRE(static_cast<int>(got.rows.num_rows()) == 600);
    REQUIRE(static_cast<std::size_t>(neighbors.extent(0)) == expected.size());
    std::size_t found = 0;
    int at = 0;
    for (int r = 0; r < 600; ++r) {
      REQUIRE(begin(r) == at);
      REQUIRE(end(r) >= begin(r));
      at = end(r);
      for (int e = begin(r); e < end(r); ++e) {
        if (e > begin(r)) REQUIRE(neighbors(e) > neighbors(e - 1));
        const auto x = expected.find({r, neighbors(e)});
        REQUIRE(x != expected.end());
        ++found;
        const int p = pairs(e);
        const ContactKey want = particles ? ContactKey{slot_id[r], slot_id[neighbors(e)]} : ContactKey{slot_id[r], neighbors(e)};
        CHECK(k(p) == want);
        CHECK(same_history(h(p), history[x->second]));
      }
    }
    CHECK(found == expected.size());
  }
}

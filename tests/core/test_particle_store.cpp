// The particle store: insertion, removal, slot reuse, growth, stable ids.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "core/ParticleStore.hpp"

using namespace oredem;

namespace {
ParticleInit particle(double x) {
  ParticleInit p;
  p.position = Vec3{x, 0, 0};
  p.mass = 1.0 + x;
  p.inertia = Vec3{1, 2, 3};
  p.size = 0.01;
  p.material = 2;
  return p;
}
}  // namespace

TEST_CASE("particle store: ids are stable across removal, slots are reused lowest first", "[particles]") {
  ParticleStore store(2);
  std::vector<ParticleInit> batch;
  for (int i = 0; i < 5; ++i) batch.push_back(particle(i));
  const auto slots = store.insert(batch);  // grows past the capacity of 2
  REQUIRE(slots == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(store.capacity() >= 5);
  CHECK(store.num_alive() == 5);

  store.remove({3, 1});
  CHECK(store.num_alive() == 3);
  CHECK(store.num_slots() == 5);

  const auto again = store.insert({particle(10), particle(11), particle(12)});
  CHECK(again == std::vector<int>{1, 3, 5});

  auto id = Kokkos::create_mirror_view_and_copy(HostSpace(), store.id);
  auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), store.alive);
  auto pos = Kokkos::create_mirror_view_and_copy(HostSpace(), store.position);
  auto origin = Kokkos::create_mirror_view_and_copy(HostSpace(), store.origin);
  // Survivors kept their ids and data; new particles got fresh ids 5, 6, 7.
  CHECK(id(0) == 0);
  CHECK(id(2) == 2);
  CHECK(id(4) == 4);
  CHECK(pos(4).x == 4.0);
  CHECK(id(1) == 5);
  CHECK(id(3) == 6);
  CHECK(id(5) == 7);
  CHECK(pos(3).x == 11.0);
  CHECK(origin(3) == 6);  // an original particle descends from itself
  for (int s = 0; s < 6; ++s) CHECK(alive(s) == 1);
  CHECK(store.num_alive() == 6);
}

TEST_CASE("particle store: bookkeeping restored from the device arrays", "[particles]") {
  ParticleStore store;
  store.insert({particle(0), particle(1), particle(2), particle(3)});
  store.remove({2, 0});
  ParticleStore copy(store.capacity());
  Kokkos::deep_copy(copy.alive, store.alive);
  copy.restore_bookkeeping(store.num_slots(), store.next_id());
  CHECK(copy.num_alive() == 2);
  CHECK(copy.insert({particle(9)}) == std::vector<int>{0});
  CHECK(copy.next_id() == 5);
}

TEST_CASE("particle store: ids of an empty store start where asked, and only there", "[particles]") {
  ParticleStore store;
  store.start_ids_at(1000);
  CHECK(store.next_id() == 1000);
  CHECK(store.insert({particle(0), particle(1)}) == std::vector<int>{0, 1});
  auto id = Kokkos::create_mirror_view_and_copy(HostSpace(), store.id);
  auto origin = Kokkos::create_mirror_view_and_copy(HostSpace(), store.origin);
  CHECK(id(0) == 1000);
  CHECK(id(1) == 1001);
  CHECK(origin(1) == 1001);
  CHECK(store.next_id() == 1002);
  // Once particles were added (even if all removed again), the ids cannot restart.
  store.remove({0, 1});
  CHECK_THROWS_AS(store.start_ids_at(0), std::logic_error);
  ParticleStore fresh;
  CHECK_THROWS_AS(fresh.start_ids_at(-1), std::invalid_argument);
  CHECK(fresh.next_id() == 0);
}

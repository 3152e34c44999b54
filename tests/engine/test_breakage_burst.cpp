// Breakage at crusher rates (issue 21): many particles breaking in one step, and removals, are
// patched into the lists (BroadPhase::patch) in a bed with lasting contacts.
// - After a burst of k breakages, and after removals, the patched lists equal a fresh full build
//   (half list, full list with pair indices, particle-triangle lists), and every lasting pair
//   (both slots untouched) keeps every field of its history, bit for bit; pairs of new slots start
//   with the zero history. The patch is made right after a full build and before any particle
//   moves, so the reference state the patch keeps is the current state a fresh build takes.
// - A patch whose pairs fit the grow-only storage of the per-pair arrays allocates nothing.
// - A run with bursts (parents cut on the host threads in parallel) is bit-identical on 1 and 2
//   threads: the test runs itself (a hidden case that prints a digest of the run) under
//   OMP_NUM_THREADS=1 and 2 and compares the digests.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;
using test::to_vector;

namespace {

constexpr double kSize = 0.005;  // m

MaterialLibrary copper_ore() { return test::copper_ore_library(1e7, 1e9); }

void never_break(Simulation& sim) {
  Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, Kokkos::pair<int, int>(0, sim.particles().num_slots())),
                    std::numeric_limits<double>::infinity());
}

void break_now(Simulation& sim, const std::vector<int>& slots) {
  for (int s : slots) Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, s), 0.0);
}

/// side^3 shape-#1 particles (5 mm) on a lattice of pitch 0.8 bounding diameters (random
/// orientations: bounding spheres overlap and many polyhedra touch) in an open steel box under
/// gravity, relaxed for \p relax steps with nothing breaking; a fixed skin (a full build would
/// otherwise take the fragments' smaller one).
std::unique_ptr<Simulation> bed(int side, int relax) {
  SimulationSettings set;
  set.breakage_seed = 31;
  set.breakage_min_size = kSize / 15;
  set.skin = 0.2 * kSize;
  auto sim = std::make_unique<Simulation>(copper_ore(), set);
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(p, kSize);
  const int shape = sim->shapes().add(p);
  const double r = sim->shapes().host_accessor().bounding_radius(shape);
  const double pitch = 1.6 * r;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ParticleSpec> specs;
  for (int k = 0; k < side * side * side; ++k) {
    ParticleSpec s;
    s.shape = shape;
    s.position = Vec3{(k % side - 0.5 * (side - 1)) * pitch, ((k / side) % side - 0.5 * (side - 1)) * pitch,
                      r + (k / (side * side)) * pitch};
    s.orientation = Quat::from_axis_angle(Vec3{u(rng), u(rng), u(rng) + 1e-3}, M_PI * u(rng));
    specs.push_back(s);
  }
  sim->add_particles(specs);
  const double h = 0.5 * side * pitch + 0.5 * r;
  sim->add_fixed_wall(test::open_box(h, h, (side + 2) * pitch), 1);
  sim->prepare();
  never_break(*sim);
  sim->step(relax);
  never_break(*sim);
  return sim;
}

/// Host copies of everything a list update produces, whatever the slots of the pairs: the rows
/// of the three incidence lists, and per used pair slot its key, history and touching byte.
struct Lists {
  std::vector<std::vector<int>> full, pt, tp;  ///< neighbours per row
  std::vector<std::int64_t> pp_a, pp_b, pw_a;  ///< keys: ids of the pair's slots; the particle's id
  std::vector<int> pw_b;                       ///< the triangle
  std::vector<ContactHistory> pp_history, pw_history;
  std::vector<unsigned char> pp_touching, pw_touching;
  long long inconsistent = 0;  ///< incidence entries whose pair slot is not theirs
};

Lists lists_of(const Simulation& sim) {
  const BroadPhase& b = sim.broad_phase();
  Lists l;
  const std::vector<int> pp_row = to_vector(b.particle_pairs().rows), pp_nb = to_vector(b.particle_pairs().neighbors);
  const std::vector<int> pw_row = to_vector(b.wall_pairs().rows), pw_nb = to_vector(b.wall_pairs().neighbors);
  // Rows of an incidence list, and whether each entry's pair joins the row and the neighbour.
  auto rows = [&](const PairIncidenceList& list, const std::vector<int>& first, const std::vector<int>& second, bool by_particle,
                  bool symmetric) {
    const std::vector<int> begin = to_vector(list.begin), end = to_vector(list.end), nb = to_vector(list.neighbors),
                           pr = to_vector(list.pairs);
    std::vector<std::vector<int>> out(begin.size());
    for (std::size_t i = 0; i < begin.size(); ++i)
      for (int e = begin[i]; e < end[i]; ++e) {
        out[i].push_back(nb[e]);
        const int p = pr[e], r = static_cast<int>(i), j = nb[e];
        const bool ok = symmetric ? first[p] == std::min(r, j) && second[p] == std::max(r, j)
                                  : (by_particle ? first[p] == r && second[p] == j : first[p] == j && second[p] == r);
        if (!ok) ++l.inconsistent;
      }
    return out;
  };
  l.full = rows(b.particle_full(), pp_row, pp_nb, true, true);
  l.pt = rows(b.particle_triangles(), pw_row, pw_nb, true, false);
  l.tp = rows(b.triangle_particles(), pw_row, pw_nb, false, false);
  const std::vector<std::int64_t> id = to_vector(sim.particles().id);
  const auto pp_history = to_vector(sim.particle_pair_arrays().history), pw_history = to_vector(sim.wall_pair_arrays().history);
  const auto pp_touching = to_vector(sim.particle_pair_arrays().touching), pw_touching = to_vector(sim.wall_pair_arrays().touching);
  for (std::size_t p = 0; p < pp_row.size(); ++p) {
    if (pp_row[p] < 0) continue;
    l.pp_a.push_back(id[pp_row[p]]);
    l.pp_b.push_back(id[pp_nb[p]]);
    l.pp_history.push_back(pp_history[p]);
    l.pp_touching.push_back(pp_touching[p]);
  }
  for (std::size_t p = 0; p < pw_row.size(); ++p) {
    if (pw_row[p] < 0) continue;
    l.pw_a.push_back(id[pw_row[p]]);
    l.pw_b.push_back(pw_nb[p]);
    l.pw_history.push_back(pw_history[p]);
    l.pw_touching.push_back(pw_touching[p]);
  }
  return l;
}

/// Every field of a history, bit for bit.
bool same_history(const ContactHistory& a, const ContactHistory& b) {
  auto bits = [](double x, double y) { return std::memcmp(&x, &y, sizeof(double)) == 0; };
  auto vec = [&](const Vec3& x, const Vec3& y) { return bits(x.x, y.x) && bits(x.y, y.y) && bits(x.z, y.z); };
  return bits(a.normal_force, b.normal_force) && bits(a.overlap, b.overlap) && vec(a.tangential_force, b.tangential_force) &&
         vec(a.normal, b.normal) && a.sliding == b.sliding && a.simplex.n == b.simplex.n &&
         std::memcmp(a.simplex.a, b.simplex.a, sizeof(a.simplex.a)) == 0 &&
         std::memcmp(a.simplex.b, b.simplex.b, sizeof(a.simplex.b)) == 0;
}

struct Counts {
  long long lasting = 0, lasting_touching = 0, new_pairs = 0, history_mismatch = 0, new_not_zero = 0, lost = 0;
};

/// The patched lists against the lists before the change (\p before; \p gone: ids of the
/// particles that left; ids from \p first_new_id on: the particles inserted) and against a fresh
/// full build (\p fresh).
Counts check_patch(const Lists& before, const std::vector<std::int64_t>& gone, std::int64_t first_new_id, const Lists& patched,
                   const Lists& fresh) {
  CHECK(patched.inconsistent == 0);
  CHECK(fresh.inconsistent == 0);
  CHECK(patched.full == fresh.full);
  CHECK(patched.pt == fresh.pt);
  CHECK(patched.tp == fresh.tp);
  // The same pairs, each with the same history and touching byte, bit for bit (by key: a patch
  // keeps the slots of the pairs that last, a build numbers them afresh).
  auto keyed = [](const std::vector<std::int64_t>& a, const auto& b, const std::vector<ContactHistory>& h,
                  const std::vector<unsigned char>& t) {
    std::map<std::pair<std::int64_t, std::int64_t>, std::pair<ContactHistory, unsigned char>> m;
    for (std::size_t p = 0; p < a.size(); ++p) m[{a[p], static_cast<std::int64_t>(b[p])}] = {h[p], t[p]};
    return m;
  };
  long long fresh_mismatch = 0;
  auto compare_keyed = [&](const auto& mp, const auto& mf) {
    REQUIRE(mp.size() == mf.size());
    for (const auto& [key, v] : mp) {
      const auto it = mf.find(key);
      if (it == mf.end() || !same_history(v.first, it->second.first) || v.second != it->second.second) ++fresh_mismatch;
    }
  };
  compare_keyed(keyed(patched.pp_a, patched.pp_b, patched.pp_history, patched.pp_touching),
                keyed(fresh.pp_a, fresh.pp_b, fresh.pp_history, fresh.pp_touching));
  compare_keyed(keyed(patched.pw_a, patched.pw_b, patched.pw_history, patched.pw_touching),
                keyed(fresh.pw_a, fresh.pw_b, fresh.pw_history, fresh.pw_touching));
  CHECK(fresh_mismatch == 0);

  // Lasting pairs keep their history; the others start from zero.
  Counts c;
  auto compare = [&](const std::vector<std::int64_t>& a0, const auto& b0, const std::vector<ContactHistory>& h0,
                     const std::vector<std::int64_t>& a1, const auto& b1, const std::vector<ContactHistory>& h1,
                     const std::vector<std::int64_t>& new_ids, bool second_is_particle) {
    std::map<std::pair<std::int64_t, std::int64_t>, std::size_t> old;
    for (std::size_t p = 0; p < a0.size(); ++p) old[{a0[p], static_cast<std::int64_t>(b0[p])}] = p;
    std::map<std::pair<std::int64_t, std::int64_t>, std::size_t> now;
    for (std::size_t p = 0; p < a1.size(); ++p) now[{a1[p], static_cast<std::int64_t>(b1[p])}] = p;
    auto is_new = [&](std::int64_t id) { return std::binary_search(new_ids.begin(), new_ids.end(), id); };
    auto left = [&](std::int64_t id) { return std::find(gone.begin(), gone.end(), id) != gone.end(); };
    for (const auto& [key, p] : now) {
      const auto it = old.find(key);
      if (it != old.end()) {
        ++c.lasting;
        if (!history_apart(h1[p])) ++c.lasting_touching;
        if (!same_history(h0[it->second], h1[p])) ++c.history_mismatch;
      } else {
        ++c.new_pairs;
        // A pair not there before involves a new particle.
        CHECK((is_new(key.first) || (second_is_particle && is_new(key.second))));
        if (!same_history(h1[p], ContactHistory{})) ++c.new_not_zero;
      }
    }
    // Every pair before between particles still present is still there.
    for (const auto& [key, p] : old)
      if (!left(key.first) && !(second_is_particle && left(key.second)) && !now.count(key)) ++c.lost;
  };
  std::vector<std::int64_t> new_ids;  // ids given since the lists before
  for (const std::vector<std::int64_t>* ids : {&patched.pp_a, &patched.pp_b, &patched.pw_a})
    for (std::int64_t id : *ids)
      if (id >= first_new_id) new_ids.push_back(id);
  std::sort(new_ids.begin(), new_ids.end());
  compare(before.pp_a, before.pp_b, before.pp_history, patched.pp_a, patched.pp_b, patched.pp_history, new_ids, true);
  compare(before.pw_a, before.pw_b, before.pw_history, patched.pw_a, patched.pw_b, patched.pw_history, new_ids, false);
  return c;
}

/// k originals spread over the bed (every few slots from the middle layer up).
std::vector<int> pick(const Simulation& sim, int k, int stride) {
  std::vector<int> s;
  const int n = sim.particles().num_slots();
  for (int i = n / 3; static_cast<int>(s.size()) < k && i < n; i += stride) s.push_back(i);
  return s;
}

std::vector<std::int64_t> ids_of(const Simulation& sim, const std::vector<int>& slots) {
  const std::vector<std::int64_t> id = to_vector(sim.particles().id);
  std::vector<std::int64_t> out;
  for (int s : slots) out.push_back(id[s]);
  return out;
}

/// FNV-1a over raw bytes.
void mix(std::uint64_t& h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t b = 0; b < bytes; ++b) {
    h ^= p[b];
    h *= 1099511628211ull;
  }
}

template <class V>
void mix_view(std::uint64_t& h, const V& v, int n) {
  const auto x = to_vector(v);
  mix(h, x.data(), sizeof(x[0]) * std::min<std::size_t>(n, x.size()));
}

}  // namespace

TEST_CASE("breakage burst: lists patched after a burst of k breakages equal a fresh full build, history kept",
          "[breakage][burst][patch]") {
  // k = 8 at most: in this bed of 125 the new fragments' grid queries of a larger burst cost about
  // what a build does, and the broad phase (rightly) builds instead of patching.
  const int k = GENERATE(1, 8);
  auto sim = bed(5, 150);
  sim->build_lists();  // the reference state is the current one
  break_now(*sim, pick(*sim, k, 7));
  sim->compute_forces();  // the histories of this step
  sim->trigger_breakage();
  const std::vector<int> queue = sim->breakage_queue();
  REQUIRE(static_cast<int>(queue.size()) == k);
  const std::vector<std::int64_t> gone = ids_of(*sim, queue);
  const Lists before = lists_of(*sim);
  const int patches = sim->list_patches(), builds = sim->rebuilds();
  const std::int64_t first_new_id = sim->particles().next_id();
  sim->replace_broken();
  CHECK(sim->list_patches() == patches + 1);
  CHECK(sim->rebuilds() == builds);
  const Lists patched = lists_of(*sim);
  sim->build_lists();  // a fresh full build, history remapped by key
  CHECK(sim->rebuilds() == builds + 1);
  const Lists fresh = lists_of(*sim);
  const Counts c = check_patch(before, gone, first_new_id, patched, fresh);
  INFO(k << " breakages: " << sim->particles().num_alive() << " particles, " << patched.pp_a.size() << " pairs, " << c.lasting
         << " lasting (" << c.lasting_touching << " touching), " << c.new_pairs << " new");
  CHECK(c.lasting_touching > 20);
  CHECK(c.new_pairs > 0);
  CHECK(c.history_mismatch == 0);
  CHECK(c.new_not_zero == 0);
  CHECK(c.lost == 0);
}

TEST_CASE("breakage burst: lists patched after removals equal a fresh full build, history kept, nothing reallocated",
          "[breakage][burst][patch]") {
  auto sim = bed(5, 150);
  // A burst first, so that fragments are among the removed.
  break_now(*sim, pick(*sim, 6, 11));
  sim->step(1);
  never_break(*sim);
  REQUIRE(sim->breakage_log().size() == 6);
  sim->build_lists();
  sim->compute_forces();
  const Lists before = lists_of(*sim);
  const int n = sim->particles().num_slots();
  std::vector<int> leaving;
  const std::vector<int> alive = to_vector(sim->particles().alive);
  for (int i = 3; i < n; i += 9)
    if (alive[i]) leaving.push_back(i);
  const std::vector<std::int64_t> gone = ids_of(*sim, leaving);
  const int patches = sim->list_patches(), builds = sim->rebuilds(), allocations = sim->list_array_allocations();
  sim->remove_particles(leaving);
  CHECK(sim->list_patches() == patches + 1);
  CHECK(sim->rebuilds() == builds);
  CHECK(sim->list_array_allocations() == allocations);  // fewer pairs: the storage is reused
  const Lists patched = lists_of(*sim);
  sim->build_lists();
  const Lists fresh = lists_of(*sim);
  const Counts c = check_patch(before, gone, sim->particles().next_id(), patched, fresh);
  INFO(leaving.size() << " removed: " << patched.pp_a.size() << " pairs, " << c.lasting << " lasting (" << c.lasting_touching
                      << " touching)");
  CHECK(c.lasting_touching > 20);
  CHECK(c.new_pairs == 0);
  CHECK(c.history_mismatch == 0);
  CHECK(c.lost == 0);
  CHECK(patched.pp_a.size() < before.pp_a.size());
}

TEST_CASE("breakage burst: a patch that fits the pair arrays' storage allocates nothing", "[breakage][burst][patch]") {
  auto sim = bed(5, 150);
  // Two bursts, with a full build between: the first grows the storage, the second (one
  // breakage, after removals made room) fits it.
  break_now(*sim, pick(*sim, 8, 7));
  sim->step(1);
  never_break(*sim);
  std::vector<int> leaving;
  const std::vector<int> alive = to_vector(sim->particles().alive);
  for (int i = 0; i < sim->particles().num_slots(); i += 4)
    if (alive[i]) leaving.push_back(i);
  sim->remove_particles(leaving);
  sim->build_lists();
  const int allocations = sim->list_array_allocations();
  const int patches = sim->list_patches();
  int one = -1;
  const std::vector<int> alive_now = to_vector(sim->particles().alive);
  const std::vector<std::int64_t> id = to_vector(sim->particles().id);
  for (int i = sim->particles().num_slots() - 1; i >= 0 && one < 0; --i)
    if (alive_now[i] && id[i] < 125) one = i;
  REQUIRE(one >= 0);
  break_now(*sim, {one});
  sim->step(1);
  CHECK(sim->breakage_log().size() == 9);
  CHECK(sim->list_patches() == patches + 1);
  CHECK(sim->list_array_allocations() == allocations);
}

// Hidden: prints the digest of a run with bursts (for the 1-versus-2-threads test below).
TEST_CASE("breakage burst: digest of a run with bursts", "[.][burst_digest]") {
  auto sim = bed(5, 100);
  std::uint64_t h = 1469598103934665603ull;
  for (int burst = 0; burst < 3; ++burst) {
    break_now(*sim, pick(*sim, 10, 3 + 2 * burst));
    sim->step(1);
    never_break(*sim);
    sim->step(20);
  }
  const int n = sim->particles().num_slots();
  mix_view(h, sim->particles().position, n);
  mix_view(h, sim->particles().orientation, n);
  mix_view(h, sim->particles().velocity, n);
  mix_view(h, sim->particles().angular_velocity, n);
  mix_view(h, sim->particles().id, n);
  mix_view(h, sim->particles().shape, n);
  mix_view(h, sim->particles().mass, n);
  for (const BreakageRecord& r : sim->breakage_log()) {
    mix(h, &r.parent, sizeof(r.parent));
    mix(h, &r.fragments, sizeof(r.fragments));
    mix(h, &r.fines, sizeof(r.fines));
  }
  const int shapes = sim->shapes().num_shapes();
  mix(h, &shapes, sizeof(shapes));
  std::printf("burst digest: %016llx breakages %zu particles %d\n", static_cast<unsigned long long>(h),
              sim->breakage_log().size(), sim->particles().num_alive());
  CHECK(sim->breakage_log().size() >= 25);
}

TEST_CASE("breakage burst: a run with parallel cutting is bit-identical on 1 and 2 threads", "[breakage][burst][threads]") {
  char exe[4096] = {};
  const ssize_t len = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  REQUIRE(len > 0);
  auto digest = [&](int threads) {
    const std::string cmd = "OMP_NUM_THREADS=" + std::to_string(threads) + " OMP_PROC_BIND=false '" + std::string(exe) +
                            "' '[burst_digest]' 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string line, found;
    std::array<char, 512> buf{};
    while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) {
      line = buf.data();
      if (line.rfind("burst digest: ", 0) == 0) found = line;
    }
    const int status = pclose(pipe);
    CHECK(status == 0);
    return found;
  };
  const std::string one = digest(1), two = digest(2);
  INFO("1 thread: " << one << "2 threads: " << two);
  REQUIRE(!one.empty());
  CHECK(one == two);
}

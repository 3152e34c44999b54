// The lists after a breakage (engine/stages/Breakage.cpp): the fragments are patched into the
// neighbour lists (BroadPhase::patch) instead of a rebuild. A run that patches is bit-identical to
// the same run with a full build after every breakage step, and a run restarted from a checkpoint
// taken after patches (the restart builds its lists in full) is bit-identical to the run that
// went on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "io/Checkpoint.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

// Copper ore's breakage parameters on a softened, weakened ore (as in test_breakage_replacement).
MaterialLibrary weak_ore() {
  MaterialLibrary lib = test::two_materials(1e7, 1e9, 0.5, 0.5, 0.5);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = breakage::BreakageModelKind::tavares;
  ore.tavares = breakage::test::ore_parameters(0);
  const double e_scale = 0.005;
  ore.tavares.e_inf *= e_scale;
  ore.tavares.e_max *= e_scale;
  ore.tavares.min_specific_energy = 1e-3 * e_scale;
  return lib;
}

SimulationSettings press_settings() {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, -9.81};
  set.breakage_seed = 99;
  set.breakage_min_size = 0.001;
  return set;
}

void add_walls(Simulation& sim) { test::add_box_and_press(sim, 0.03); }

/// Eight 10 mm particles of a weak ore under a press in a box: they break, and their fragments.
std::unique_ptr<Simulation> press_scene() {
  auto sim = std::make_unique<Simulation>(weak_ore(), press_settings());
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 11);
  scale_to_sieve_size(p, 0.01);
  const int shape = sim->shapes().add(p);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<ParticleSpec> specs;
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        ParticleSpec s;
        s.shape = shape;
        s.position = Vec3{(ix - 0.5) * 0.0125, (iy - 0.5) * 0.0125, 0.0065 + iz * 0.0115};
        s.orientation = normalized(Quat{u(rng), u(rng), u(rng), u(rng)});
        specs.push_back(s);
      }
  sim->add_particles(specs);
  add_walls(*sim);
  sim->prepare();
  return sim;
}

std::vector<Vec3> positions(const Simulation& sim) {
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().position);
  return std::vector<Vec3>(x.data(), x.data() + sim.particles().num_slots());
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

constexpr int kSteps = 1200;  // the press comes down about 5 mm: tens of breakage events

}  // namespace

TEST_CASE("breakage: lists patched after a breakage give the run of a full build after it",
          "[breakage][replacement][patch]") {
  auto patched = press_scene();
  auto rebuilt = press_scene();
  for (int s = 0; s < kSteps; ++s) {
    patched->step(1);
    const std::size_t before = rebuilt->breakage_log().size();
    rebuilt->step(1);
    if (rebuilt->breakage_log().size() != before) rebuilt->build_lists();  // replaces the patch by a build
  }
  INFO(patched->breakage_events() << " breakage events, " << patched->list_patches() << " patches, "
                                  << patched->rebuilds() << " builds; " << patched->particles().num_alive() << " particles");
  REQUIRE(patched->breakage_events() >= 10);
  CHECK(patched->list_patches() >= 5);
  CHECK(rebuilt->breakage_events() == patched->breakage_events());
  CHECK(same_bits(positions(*patched), positions(*rebuilt)));
  CHECK(patched->energies().absorbed == Approx(rebuilt->energies().absorbed).epsilon(1e-9));
}

TEST_CASE("breakage: a restart after patched lists is bit-identical to the run that went on",
          "[breakage][restart][patch]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "oredem_test_breakage_lists";
  fs::create_directories(dir);
  const std::string path = (dir / "checkpoint.h5").string();

  auto straight = press_scene();
  straight->step(kSteps / 2);
  const int patches_first_half = straight->list_patches();
  write_checkpoint(path, straight->particles(), straight->shapes());
  const SimulationSnapshot snap = straight->snapshot();
  straight->step(kSteps / 2);
  INFO(straight->breakage_events() << " breakage events, patches " << patches_first_half << " then "
                                   << straight->list_patches() - patches_first_half);
  REQUIRE(patches_first_half > 0);
  CHECK(straight->list_patches() > patches_first_half);

  Simulation restarted(weak_ore(), press_settings());
  read_checkpoint(path, restarted.particles(), restarted.shapes());
  add_walls(restarted);
  restarted.prepare();
  restarted.restore(snap);
  restarted.step(kSteps / 2);
  CHECK(restarted.breakage_events() == straight->breakage_events());
  CHECK(same_bits(positions(restarted), positions(*straight)));
  CHECK(restarted.energies().wall_work == straight->energies().wall_work);
  fs::remove_all(dir);
}

TEST_CASE("breakage: a full build takes the skin of the particles present, not of those at the start",
          "[breakage][skin]") {
  auto sim = press_scene();
  const double initial_skin = sim->skin();
  CHECK(initial_skin == Approx(0.2 * 0.01).epsilon(1e-12));  // 0.2 x the 10 mm particles' sieve size
  sim->step(kSteps);
  REQUIRE(sim->breakage_events() >= 10);
  sim->build_lists();  // a full build (no slots named)
  auto size = Kokkos::create_mirror_view_and_copy(HostSpace(), sim->particles().size);
  auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), sim->particles().alive);
  double smallest = 1e300;
  for (int i = 0; i < sim->particles().num_slots(); ++i)
    if (alive(i)) smallest = std::min(smallest, size(i));
  INFO("smallest particle " << smallest << " m after " << sim->breakage_events() << " breakage events");
  REQUIRE(smallest < 0.5 * 0.01);  // fragments much smaller than the parents are present
  CHECK(sim->skin() == 0.2 * smallest);
  CHECK(sim->skin() < initial_skin);
}

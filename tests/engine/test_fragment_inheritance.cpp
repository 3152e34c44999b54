// What a fragment takes over from its parent (SimulationSettings::fragment_inheritance,
// core/FragmentInheritance.hpp): none (the spec's rule: its own draw, contacts from zero force),
// damage (its draw times the parent's surviving fraction E / E0), stored_energy (the parent's
// (E_cs - E) m stored in the fragments' contacts with the parent's neighbours on their first force
// pass). One shape-#1 particle thrown at a steel plate, with its fracture energy lowered below its
// undamaged draw (as damage would have), broken and cut in each variant.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "breakage/BreakageModels.hpp"
#include "breakage/FractureEnergy.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/SieveSize.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);
}

constexpr std::uint64_t kSeed = 99;
constexpr double kSize = 0.005;
constexpr double kSurviving = 0.4;  // the parent's E / E0 before the throw


// The scale that gives particle 0 (the thrown one) an undamaged draw of 2.5 J/kg: lowered to
// 0.4 of it (1 J/kg), it breaks in a 3 m/s throw (4.5 J/kg), undamaged it would too.
double e_scale() {
  const MaterialLibrary one = test::soft_copper_ore(1.0);
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(p, kSize);
  const double d = sieve_size(p);
  const double e1 = breakage::TavaresModel{one.materials[0].props.tavares}.initial_state(d, breakage::counter_uniform(kSeed, 0));
  return 2.5 / e1;
}

struct Run {
  Simulation sim;
  double parent_e0 = 0, parent_e = 0;  // its undamaged draw and its lowered fracture energy
  explicit Run(FragmentInheritance f) : sim(test::soft_copper_ore(e_scale()), settings(f)) {
    ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), 7);
    scale_to_sieve_size(p, kSize);
    ParticleSpec s;
    s.shape = sim.shapes().add(p);
    s.material = 0;
    s.position = Vec3{0.0002, -0.0001, 0.0045};
    s.orientation = normalized(Quat{0.9, 0.2, -0.3, 0.1});
    s.velocity = Vec3{0.3, -0.2, -3.0};
    s.angular_velocity = Vec3{40, -25, 15};
    sim.add_particles({s});
    parent_e0 = host(sim.particles().fracture_energy)(0);
    parent_e = kSurviving * parent_e0;
    Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, 0), parent_e);
    sim.add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.02), 1);
    sim.prepare();
  }
  static SimulationSettings settings(FragmentInheritance f) {
    SimulationSettings set;
    set.gravity = Vec3{0, 0, 0};
    set.breakage_seed = kSeed;
    set.breakage_min_size = 0.0005;
    set.fragment_inheritance = f;
    return set;
  }
  // Steps until the particle has broken (and been replaced); returns the steps taken.
  int until_broken() {
    int step = 0;
    for (; step < 2000 && sim.breakage_log().empty(); ++step) sim.step(1);
    return step;
  }
  // The live fragments: slots.
  std::vector<int> fragments() const {
    auto alive = host(sim.particles().alive);
    std::vector<int> out;
    for (int i = 0; i < sim.particles().num_slots(); ++i)
      if (alive(i)) out.push_back(i);
    return out;
  }
  // Sum over the live particles of E_cs m (the trigger's own sum of F_n^2 / (2 K_c,i)), J.
  double stored() const {
    auto ecs = host(sim.particles().strain_energy);
    auto m = host(sim.particles().mass);
    double e = 0;
    for (int i : fragments()) e += ecs(i) * m(i);
    return e;
  }
};

}  // namespace

TEST_CASE("fragment_inheritance: none is the default, and its fragments draw their own energies and start unloaded",
          "[breakage][inheritance]") {
  CHECK(SimulationSettings{}.fragment_inheritance == FragmentInheritance::none);
  Run r(FragmentInheritance::none);
  REQUIRE(r.parent_e0 == Approx(2.5).epsilon(1e-12));
  r.until_broken();
  REQUIRE(r.sim.breakage_log().size() == 1);
  REQUIRE(r.sim.breakage_log()[0].cut);
  const MaterialProperties& ore = r.sim.materials().materials[0].props;
  auto e = host(r.sim.particles().fracture_energy);
  auto d = host(r.sim.particles().size);
  auto id = host(r.sim.particles().id);
  const std::vector<int> frags = r.fragments();
  REQUIRE(frags.size() >= 2);
  for (int i : frags)
    CHECK(e(i) == breakage::TavaresModel{ore.tavares}.initial_state(d(i), breakage::counter_uniform(kSeed, id(i))));
  r.sim.step(1);  // the fragments' first force pass: zero normal force on every contact
  REQUIRE(r.sim.breakage_log().size() == 1);
  CHECK(r.stored() == 0.0);
  CHECK(r.sim.handed_over_energy() == 0.0);
}

TEST_CASE("fragment_inheritance: damage scales each fragment's draw by the parent's E / E0", "[breakage][inheritance]") {
  Run none(FragmentInheritance::none), damaged(FragmentInheritance::damage);
  none.until_broken();
  damaged.until_broken();
  REQUIRE(damaged.sim.breakage_log().size() == 1);
  REQUIRE(damaged.sim.breakage_log()[0].cut);
  const double surviving = damaged.parent_e / damaged.parent_e0;
  REQUIRE(surviving == Approx(kSurviving).epsilon(1e-12));
  auto e_none = host(none.sim.particles().fracture_energy);
  auto e = host(damaged.sim.particles().fracture_energy);
  auto d = host(damaged.sim.particles().size);
  auto id = host(damaged.sim.particles().id);
  const MaterialProperties& ore = damaged.sim.materials().materials[0].props;
  const std::vector<int> frags = damaged.fragments();
  REQUIRE(frags == none.fragments());  // the cut does not depend on the rule
  REQUIRE(frags.size() >= 2);
  for (int i : frags) {
    const double draw = breakage::TavaresModel{ore.tavares}.initial_state(d(i), breakage::counter_uniform(kSeed, id(i)));
    CHECK(e(i) == draw * surviving);  // bit for bit
    CHECK(e(i) == Approx(kSurviving * e_none(i)).epsilon(1e-12));
  }
}

TEST_CASE("fragment_inheritance: stored_energy stores the parent's (E_cs - E) m in the fragments' contacts",
          "[breakage][inheritance]") {
  Run none(FragmentInheritance::none), handed(FragmentInheritance::stored_energy);
  none.until_broken();
  handed.until_broken();
  REQUIRE(handed.sim.breakage_log().size() == 1);
  const BreakageRecord rec = handed.sim.breakage_log()[0];
  REQUIRE(rec.cut);
  // The fragments' fracture energies are the rule none's (only their contacts differ).
  auto e_none = host(none.sim.particles().fracture_energy);
  auto e = host(handed.sim.particles().fracture_energy);
  for (int i : handed.fragments()) CHECK(e(i) == e_none(i));
  const double budget = (rec.strain_energy - handed.parent_e) * rec.mass;
  INFO("E_cs " << rec.strain_energy << " J/kg at E " << handed.parent_e << " J/kg: budget " << budget << " J");
  REQUIRE(budget > 0);
  handed.sim.step(1);  // the first force pass of the fragments
  none.sim.step(1);
  REQUIRE(handed.sim.breakage_log().size() == 1);  // no fragment broke on it
  CHECK(handed.sim.handover_budget_total() == budget);
  // Below the loading envelope (lambda < 1) exactly the budget is handed over; the trigger's own
  // E_cs of the fragments (from the contacts' forces) agrees.
  CHECK(handed.sim.handed_over_energy() == Approx(budget).epsilon(1e-12));
  CHECK(handed.stored() == Approx(budget).epsilon(1e-9));
  CHECK(none.stored() == 0.0);
  // Then the contacts follow the law: a step later the fragments still hold energy (the plate
  // keeps pushing them), where the zero start has barely begun to load.
  handed.sim.step(1);
  none.sim.step(1);
  CHECK(handed.stored() > none.stored());
}

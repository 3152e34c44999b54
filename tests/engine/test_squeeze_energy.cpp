// A frictionless squeeze creates no energy: a shape #1 particle resting on a face on a steel
// plate, crushed by a falling steel body 100 times heavier (the drop weight test of
// cases/verification/driver/Verification.cpp). The light particle rattles and tumbles between
// the two (under a load 1e5 times its weight it turns at thousands of rad/s), its wall contact
// running through tilted patches of several submerged vertices. Whatever it does, each contact's spring energy
// F^2 / (2 K_c) cannot exceed the work the bodies did on that contact, and so the particle's
// E_cs cannot exceed what the weight brought: E (K_c / K_i = 0.995) plus the gravity work of
// the fall through the overlap. The depth-weighted spring overlap of the wall face contact used
// before (sum d^2 / sum d, which did not change at the rate its contact point approached) broke
// both: peak E_cs up to 1.6 E in the CI drop weight case with the ore/steel friction set to 0.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/RestingPose.hpp"
#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double kYoungOre = 5e8, kYoungSteel = 1e11, kGravity = 9.81;

Quat random_rotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1), t2 = 2 * M_PI * u2, t3 = 2 * M_PI * u3;
  return normalized(Quat{b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)});
}

struct SqueezeResult {
  double peak_ratio = 0;    ///< peak E_cs m / (energy the weight brought, gravity included)
  double worst_excess = 0;  ///< max over steps of (spring energy - work absorbed) / (E m)
  double energy_drift = 0;  ///< |change of KE + PE + absorbed| / (E m)
  bool touched = false;     ///< the weight reached the particle
  bool turned = false;      ///< the weight was stopped and turned back (else the particle slipped out)
  double time = 0;          ///< s, when it turned (or the end)
  Vec3 weight_velocity;     ///< m/s, then
};

// One station: orientation from \p seed, E J/kg, N_load steps per loading phase.
SqueezeResult squeeze(std::uint64_t seed, double energy, int loading_steps) {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, -kGravity};
  set.loading_steps = loading_steps;
  set.breakage_seed = 3;
  set.replace_broken = false;
  Simulation sim(test::tough_ore(kYoungOre, kYoungSteel, 0.0), set);  // frictionless against steel
  ConvexPolyhedron shape = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(shape, 0.0055);
  const int ore = sim.shapes().add(shape);
  const ConvexPolyhedron body = sim.shapes().polyhedron(ore);  // body frame: centroid at the origin
  std::mt19937_64 rng(seed);
  const Quat q = resting_pose(body, Vec3{}, random_rotation(rng)).orientation;
  double lo = 1e300, hi = -1e300;
  for (const Vec3& v : body.vertices) {
    lo = std::min(lo, rotate(q, v).z);
    hi = std::max(hi, rotate(q, v).z);
  }
  const double m = 2930 * sim.shapes().frame_change(ore).volume;
  const double big = 100 * m;
  // A flat steel block 20 x 20 mm, as tall as 100 m needs.
  const double side = 0.02, height = big / (7800 * side * side);
  const int block = sim.shapes().add(make_box(side, side, height));
  sim.add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.05), 1);
  const double gap = 0.05 * 0.0055;
  const double v = std::sqrt(2 * energy * m / big);  // E m = M v^2 / 2 at the particle's top
  ParticleSpec p;
  p.shape = ore;
  p.material = 0;
  p.orientation = q;
  p.position = Vec3{0, 0, -lo};
  ParticleSpec w;
  w.shape = block;
  w.material = 1;
  w.orientation = sim.shapes().frame_change(block).rotation;
  w.position = Vec3{0, 0, hi - lo + gap + 0.5 * height} + sim.shapes().frame_change(block).centroid;
  w.velocity = Vec3{0, 0, -std::sqrt(v * v - 2 * kGravity * gap)};
  sim.add_particles({p, w});
  sim.prepare();

  const double k_own = kYoungOre * 0.0055;  // K_c,i of the particle (its sieve size is 5.5 mm)
  const double kc = contact_stiffness(kYoungOre, 0.0055, kYoungSteel, 0.0055, 0.3).kc;
  const EnergyReport e0 = sim.energies();
  const double total0 = e0.translational + e0.rotational + e0.potential + e0.absorbed;
  const double brought0 = e0.translational + e0.rotational;  // + the potential energy given up since
  SqueezeResult r;
  const int max_steps = static_cast<int>(0.01 / sim.timestep());
  for (int s = 0; s < max_steps; ++s) {
    sim.step(1);
    const double ecs = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().strain_energy)(0);
    const Vec3 vw = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().velocity)(1);
    const EnergyReport e = sim.energies();
    const double brought = brought0 + (e0.potential - e.potential);
    // Both contacts are ore/steel at the particle's size: the same K_c, so their springs hold
    // E_cs m K_i / K_c together.
    const double spring = ecs * m * k_own / kc;
    r.peak_ratio = std::max(r.peak_ratio, ecs * m / brought);
    r.worst_excess = std::max(r.worst_excess, (spring - e.absorbed) / (energy * m));
    r.energy_drift = std::max(r.energy_drift, std::fabs(e.translational + e.rotational + e.potential + e.absorbed - total0) / (energy * m));
    if (ecs > 1.0) r.touched = true;
    r.time = sim.time();
    r.weight_velocity = vw;
    if (r.touched && vw.z >= 0) {
      r.turned = true;
      break;
    }
  }
  return r;
}

}  // namespace

TEST_CASE("a frictionless squeeze between a falling weight and a plate creates no energy",
          "[simulation][impact_energy][squeeze]") {
  // Eight resting orientations at 350 J/kg, at half the production timestep (N_load = 30).
  // Tolerance 2% of E m: in continuous time the springs hold at most the work absorbed (exactly,
  // for a contact whose compression changes at the rate its point approaches; the energy brought
  // counts the gravity work through the overlap), but a tumbling particle (thousands of rad/s,
  // its vertices moving ~1e-6 m a step against overlaps of ~2e-4 m) switches its deepest vertex
  // within a step, and the step's F ds then slightly exceeds the work done. Measured: spring -
  // absorbed at most 0.0034 E m and peak E_cs m / brought at most 0.97 over these seeds; in the
  // CI drop weight case (N_load = 15, 480 stations) peak E_cs up to 1.035 E, under 1.0 at half
  // the timestep for the worst stations. With the depth-weighted spring overlap used before:
  // spring - absorbed 0.016-0.26 E m (6 of the 8 seeds above 0.02), peak up to 1.08.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const SqueezeResult r = squeeze(seed, 350.0, 30);
    INFO("seed " << seed << ": peak E_cs m / energy brought " << r.peak_ratio << ", worst spring - absorbed "
                 << r.worst_excess << " E m, energy drift " << r.energy_drift << " E m; weight "
                 << (r.turned ? "turned" : "still falling (the particle slipped out)") << " at "
                 << r.time << " s: v = (" << r.weight_velocity.x << ", " << r.weight_velocity.y << ", "
                 << r.weight_velocity.z << ") m/s");
    CHECK(r.touched);
    CHECK(r.energy_drift < 1e-4);
    CHECK(r.peak_ratio < 1.02);
    CHECK(r.worst_excess < 0.02);
  }
}

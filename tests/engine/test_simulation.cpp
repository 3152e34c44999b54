// Whole-step physics: impacts, friction, momentum, settling, reproducibility.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "core/ShapeGenerators.hpp"
#include "kernels/RigidBody.hpp"
#include "engine/Simulation.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);
}

// A cube of side a dropped flat onto a steel plate at speed v0 (gravity off, so the rebound
// speed compares directly with the impact speed).
double cube_rebound(double eps, double dt_factor) {
  // A scene with the cube: build it once to read the rule's timestep, then again with the
  // timestep scaled by dt_factor.
  auto scene = [eps](double timestep) {
    SimulationSettings set;
    set.gravity = Vec3{0, 0, 0};
    set.timestep = timestep;
    auto sim = std::make_unique<Simulation>(test::two_materials(5e8, 1e11, eps, 0.0, 0.0), set);
    const int cube = sim->shapes().add(make_box(0.01, 0.01, 0.01));
    sim->add_fixed_wall(test::plate({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05), 1);
    ParticleSpec p;
    p.shape = cube;
    p.material = 0;
    p.position = Vec3{0.0013, -0.0007, 0.0051};  // bottom face 0.1 mm above the plate
    p.velocity = Vec3{0, 0, -1.0};
    sim->add_particles({p});
    sim->prepare();
    return sim;
  };
  const double rule_dt = scene(0.0)->timestep();
  auto run = scene(rule_dt * dt_factor);
  for (int s = 0; s < 200000; ++s) {
    run->step();
    auto x = host(run->particles().position);
    auto v = host(run->particles().velocity);
    if (v(0).z > 0 && x(0).z > 0.0051) return v(0).z / 1.0;
  }
  return -1;
}

}  // namespace

TEST_CASE("a cube dropped flat on a steel plate rebounds with the restitution coefficient", "[simulation]") {
  for (double eps : {0.3, 0.6}) {
    // The 1-DOF law test bounds the discretisation error at the production step by 8%; with
    // dt/10 the restitution of the law itself (floor included, 0.3 -> 0.3014) within 1%.
    const double e_coarse = cube_rebound(eps, 1.0);
    const double e_fine = cube_rebound(eps, 0.1);
    INFO("eps " << eps << " production dt " << e_coarse << " dt/10 " << e_fine);
    CHECK(e_coarse == Approx(eps).epsilon(0.08));
    CHECK(e_fine == Approx(eps).epsilon(0.01));
  }
}

// Slides a 2 x 2 x 1 cm block resting on an incline at `deg` for 0.1 s; returns the distance
// slid and writes the down-slope acceleration measured and predicted (with the dynamic friction
// coefficient). Ore on steel: static friction mu_s, dynamic mu_d.
namespace {
double incline_slide(double deg, double& a_measured, double& a_model, double mu_s = 0.5, double mu_d = 0.5) {
  const double mu = mu_d, g = 9.81;
  {
    const double th = deg * M_PI / 180.0;
    SimulationSettings set;
    set.gravity = Vec3{0, 0, -g};
    Simulation sim(test::two_materials(5e8, 1e11, 0.3, mu_s, mu_d), set);
    const int block = sim.shapes().add(make_box(0.02, 0.02, 0.01));
    // The incline: a plane through the origin whose normal is tilted by th about y.
    const Vec3 n{std::sin(th), 0, std::cos(th)};
    const Vec3 down_slope{std::cos(th), 0, -std::sin(th)};
    sim.add_fixed_wall(test::plate({0, 0, 0}, n, down_slope, 0.5), 1);
    ParticleSpec p;
    p.shape = block;
    p.material = 0;
    p.orientation = Quat::from_axis_angle(Vec3{0, 1, 0}, th);
    // Resting on the plane at its static overlap m g cos(th) / K_c, at rest. (Dropped from zero
    // overlap it would keep vibrating: the law of spec section 7 unloads and reloads along the
    // same K_d line, so small oscillations about a loaded state are not damped.)
    p.position = 0.005 * n;
    sim.add_particles({p});
    {
      const double m = host(sim.particles().mass)(0), d = host(sim.particles().size)(0);
      const ContactStiffness k = contact_stiffness(5e8, d, 1e11, d, 0.3);
      p.position = (0.005 - m * g * std::cos(th) / k.kc) * n;
    }
    sim.particles().remove({0});
    sim.add_particles({p});
    sim.prepare();
    // Let it settle into contact (0.02 s), then measure over 0.1 s.
    const int settle = static_cast<int>(0.02 / sim.timestep());
    const int measure = static_cast<int>(0.1 / sim.timestep());
    sim.step(settle);
    const double s0 = dot(host(sim.particles().position)(0), down_slope);
    const double v0 = dot(host(sim.particles().velocity)(0), down_slope);
    sim.step(measure);
    const double s1 = dot(host(sim.particles().position)(0), down_slope);
    const double v1 = dot(host(sim.particles().velocity)(0), down_slope);
    const double t = measure * sim.timestep();
    a_measured = (v1 - v0) / t;
    a_model = g * (std::sin(th) - mu * std::cos(th));
    return s1 - s0;
  }
}

}  // namespace

TEST_CASE("a block on an incline above atan(mu) slides with a = g(sin - mu cos)", "[simulation]") {
  double a = 0, a_model = 0;
  const double slid = incline_slide(35.0, a, a_model);
  INFO("35 deg: slid " << slid << " m, a " << a << " m/s2, model " << a_model);
  CHECK(a == Approx(a_model).epsilon(0.02));
}

// Below atan(mu) the block stays put, although the start from zero tangential force leaves it
// rocking (nothing in the law of spec section 7 damps that). Two things keep the rocking from
// becoming a creep (about 7e-5 m/s without them): the face contact's spring is compressed by the
// soft-max of the corner depths, which a rock smaller than its temperature (1e-7 R) changes only
// to second order, where the deepest overlap would change to first order and unload the contact
// at each rock; and a face contact that moves to a coplanar triangle (the block sits on the
// plate's diagonal) keeps its history instead of restarting its springs from zero
// (kernels/ConvexContact.hpp, kernels/ContactForces.hpp).
TEST_CASE("a block on an incline below atan(mu) sticks", "[simulation]") {
  // 10 deg: the contact point crosses the plate's diagonal as the block rocks.
  for (double deg : {20.0, 10.0}) {
    double a = 0, a_model = 0;
    const double slid = incline_slide(deg, a, a_model);
    INFO(deg << " deg: slid " << slid << " m");
    // Sticking: only the elastic creep of the tangential spring, m g sin / K_t ~ 1e-8 m.
    CHECK(std::fabs(slid) < 1e-6);
  }
}

TEST_CASE("static and dynamic friction: a block sticks below atan(mu_s) and slides with mu_d above it", "[simulation]") {
  // The block starts with its tangential spring unloaded: as gravity's pull builds it up, the
  // undamped spring (spec section 7 has no tangential damping) overshoots to up to 2 m g sin. So a
  // block holds only while 2 sin < mu_s cos, tan < mu_s / 2, and once it slips it re-sticks only
  // if mu_d cos > sin. mu_s = 0.9, mu_d = 0.3: at 21 deg (tan 0.384) the overshoot is held
  // (0.72 < 0.84 m g) and the block sticks, though dynamic friction alone (0.28 < 0.36 m g) would
  // let it slide; at 45 deg (tan 1 > 0.9) it breaks loose and slides at g (sin - mu_d cos), not at
  // g (sin - mu_s cos) (4.9 against 0.69 m/s2).
  double a = 0, a_model = 0;
  const double stuck = incline_slide(21.0, a, a_model, 0.9, 0.3);
  INFO("21 deg: slid " << stuck << " m");
  CHECK(std::fabs(stuck) < 1e-6);
  const double slid = incline_slide(45.0, a, a_model, 0.9, 0.3);
  INFO("45 deg: slid " << slid << " m, a " << a << " m/s2, model (mu_d) " << a_model);
  CHECK(slid > 0.01);
  CHECK(a == Approx(a_model).epsilon(0.02));
}

TEST_CASE("particle-particle collisions conserve linear and angular momentum", "[simulation]") {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  Simulation sim(test::two_materials(5e8, 1e11, 0.3, 0.5, 0.5), set);
  ConvexPolyhedron shape1 = generate_particle_shape(spec_particle_shape(1), 7);
  ConvexPolyhedron shape3 = generate_particle_shape(spec_particle_shape(3), 11);
  scale_to_sieve_size(shape1, 0.01);
  scale_to_sieve_size(shape3, 0.008);
  const int s1 = sim.shapes().add(shape1);
  const int s2 = sim.shapes().add(shape3);
  ParticleSpec a, b;
  a.shape = s1;
  a.material = 0;
  a.position = Vec3{-0.012, 0.001, 0.0005};
  a.velocity = Vec3{2.0, 0.1, 0};
  a.angular_velocity = Vec3{0, 30, 10};
  a.orientation = Quat::from_axis_angle(Vec3{1, 2, 3}, 0.7);
  b.shape = s2;
  b.material = 0;
  b.position = Vec3{0.012, -0.001, 0};
  b.velocity = Vec3{-1.5, 0, 0.2};
  b.orientation = Quat::from_axis_angle(Vec3{3, -1, 1}, 1.9);
  sim.add_particles({a, b});
  sim.prepare();
  Vec3 p0, l0, p1, l1;
  test::particle_momenta(sim, p0, l0);
  double max_force = 0;
  const int steps = static_cast<int>(0.012 / sim.timestep());
  for (int s = 0; s < steps; ++s) {
    sim.step();
    max_force = std::fmax(max_force, norm(host(sim.particles().force)(0)));
  }
  test::particle_momenta(sim, p1, l1);
  REQUIRE(max_force > 0);  // they did collide
  // Equal and opposite forces at one point: momentum exact to round-off; angular momentum
  // exact for the contact torques, with the O(dt) error of the symplectic Euler position update
  // in r x p bounded by the collision's short duration.
  CHECK(norm(p1 - p0) < 1e-12 * norm(p0) + 1e-15);
  CHECK(norm(l1 - l0) < 1e-6 * norm(l0));
}

TEST_CASE("with eps = 1 and no friction a bouncing particle keeps its energy", "[simulation]") {
  for (const char* kind : {"sphere", "box8"}) {
    SimulationSettings set;
    Simulation sim(test::two_materials(1e7, 1e9, 1.0, 0.0, 0.0), set);
    const int shape = test::add_bed_shape(sim, kind, 0.005);
    sim.add_fixed_wall(test::plate({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05), 1);
    ParticleSpec p;
    p.shape = shape;
    // Box8 lies flat (its body frame is its principal frame: the thin axis is body z).
    p.position = Vec3{0.0002, -0.0001, 0.01};
    sim.add_particles({p});
    sim.prepare();
    const EnergyReport e0 = sim.energies();
    const double total0 = e0.translational + e0.rotational + e0.potential;
    // About 10 bounces of a 10 mm drop (period 2 sqrt(2 h / g) = 0.09 s).
    const int steps = static_cast<int>(0.9 / sim.timestep());
    int bounces = 0;
    double prev_vz = 0, worst = 0;
    for (int s = 0; s < steps; s += 50) {
      sim.step(50);
      const double vz = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().velocity)(0).z;
      if (prev_vz < 0 && vz > 0) ++bounces;
      prev_vz = vz;
      if (norm(Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().force)(0)) == 0) {
        const EnergyReport e = sim.energies();  // in flight: no elastic energy stored
        worst = std::fmax(worst, std::fabs(e.translational + e.rotational + e.potential - total0) / total0);
      }
    }
    INFO(kind << ": " << bounces << " bounces, worst relative energy change in flight " << worst);
    CHECK(bounces >= 8);
    // Symplectic Euler on an elastic spring: bounded energy error, O(dt) per contact.
    CHECK(worst < 0.01);
  }
}

TEST_CASE("lists' check: a particle kicked between two checks is caught as a late rebuild", "[simulation][lists]") {
  // One sphere at rest on a plate: the check interval grows to its cap. A kick right after a check
  // moves it beyond skin/2 before the next one, which must say that the lists were outrun, and
  // since when, and rebuild them.
  SimulationSettings set;
  Simulation sim(test::two_materials(1e7, 1e9, 0.3, 0.5, 0.5), set);
  const int shape = test::add_bed_shape(sim, "sphere", 0.005);
  sim.add_fixed_wall(test::plate({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.05), 1);
  ParticleSpec p;
  p.shape = shape;
  p.position = Vec3{0, 0, 0.0025};
  sim.add_particles({p});
  sim.prepare();
  sim.step(200);
  CHECK(sim.late_rebuilds() == 0);
  const std::int64_t syncs = sim.host_syncs();
  sim.step(10 * Simulation::kMaxCheckInterval);
  // At rest: one read per kMaxCheckInterval steps (and nothing else reads the device).
  CHECK(sim.host_syncs() - syncs <= 11);
  const int rebuilds = sim.rebuilds();
  // A sideways kick that crosses skin/2 in two steps.
  auto v = Kokkos::create_mirror_view_and_copy(HostSpace(), sim.particles().velocity);
  v(0) = Vec3{0.5 * sim.skin() / sim.timestep(), 0, 0};
  Kokkos::deep_copy(sim.particles().velocity, v);
  sim.step(2 * Simulation::kMaxCheckInterval);
  CHECK(sim.late_rebuilds() >= 1);
  CHECK(sim.late_rebuild_steps() >= 1);
  CHECK(sim.rebuilds() > rebuilds);
}

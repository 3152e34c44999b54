// Replacement of broken particles inside the step (spec BREAKAGE_MODEL.md sections 3-4): the
// parent is cut on the host and its fragments (plus tracked fines) replace it in one batch.
// Conservation at each replacement (mass, linear momentum, volume, to round-off), inheritance
// (velocity field, spin, material, original, class), new ids and fracture energies, contacts of
// fragments starting from zero force, and a run of more than 1000 breakage events whose total
// mass (particles + fines) never changes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <set>
#include <vector>

#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "kernels/RigidBody.hpp"
#include "engine/Simulation.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);
}


int shape1(Simulation& sim, double size, std::uint64_t seed = 7) {
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), seed);
  scale_to_sieve_size(p, size);
  return sim.shapes().add(p);
}

// One shape-#1 particle (5 mm) thrown spinning at a steel plate z = 0.
void thrown_particle(Simulation& sim, double fracture_energy) {
  ParticleSpec s;
  s.shape = shape1(sim, 0.005);
  s.material = 0;
  s.position = Vec3{0.0002, -0.0001, 0.0045};
  s.orientation = normalized(Quat{0.9, 0.2, -0.3, 0.1});
  s.velocity = Vec3{0.3, -0.2, -3.0};
  s.angular_velocity = Vec3{40, -25, 15};
  s.group = 3;
  sim.add_particles({s});
  Kokkos::deep_copy(Kokkos::subview(sim.particles().fracture_energy, 0), fracture_energy);
  sim.add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.02), 1);
  sim.prepare();
}

struct Totals {
  double mass = 0, volume = 0;
  Vec3 momentum;
};

}  // namespace

TEST_CASE("a broken particle is replaced by fragments and fines that conserve mass, momentum and volume",
          "[breakage][replacement]") {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.breakage_seed = 99;
  set.breakage_min_size = 0.0005;  // d/10
  SimulationSettings kept = set;
  kept.replace_broken = false;
  // Two identical runs: `a` keeps the broken particle (its state at the end of the breaking step
  // is what `b` cuts), `b` replaces it.
  Simulation a(test::soft_copper_ore(1.0), kept), b(test::soft_copper_ore(1.0), set);
  const double e_frac = 0.5;  // J/kg, well below the impact's 4.5 J/kg
  thrown_particle(a, e_frac);
  thrown_particle(b, e_frac);
  const double dt0 = b.timestep();
  int step = 0;
  for (; step < 2000 && b.breakage_log().empty(); ++step) {
    a.step(1);
    b.step(1);
  }
  REQUIRE(b.breakage_log().size() == 1);
  REQUIRE(a.breakage_events() == 1);
  const BreakageRecord rec = b.breakage_log()[0];
  REQUIRE(rec.cut);
  INFO("broke on step " << step << " into " << rec.fragments << " fragments and " << rec.fines << " fines cells");
  CHECK(rec.parent == 0);
  CHECK(rec.origin == 0);
  CHECK(rec.group == 3);
  CHECK(rec.strain_energy >= e_frac);
  CHECK(rec.fragments >= 2);

  // The parent as `a` has it (same state as `b` before the cut).
  auto ax = host(a.particles().position);
  auto av = host(a.particles().velocity);
  auto aw = host(a.particles().angular_velocity);
  auto am = host(a.particles().mass);
  REQUIRE(host(a.particles().broken)(0) == 1);
  const double rho = 2930;
  const double parent_mass = am(0), parent_volume = parent_mass / rho;
  const Vec3 parent_x = ax(0), parent_v = av(0), parent_w = aw(0);
  const double parent_kinetic = 0.5 * parent_mass * norm2(parent_v) +
                                rotational_energy(host(a.particles().orientation)(0), host(a.particles().inertia)(0), parent_w);
  CHECK(rec.mass == parent_mass);

  const ParticleStore& p = b.particles();
  auto alive = host(p.alive);
  auto mass = host(p.mass);
  auto vel = host(p.velocity);
  auto spin = host(p.angular_velocity);
  auto pos = host(p.position);
  auto id = host(p.id);
  auto origin = host(p.origin);
  auto group = host(p.group);
  auto material = host(p.material);
  auto size = host(p.size);
  auto shape = host(p.shape);
  auto energy = host(p.fracture_energy);
  auto orientation = host(p.orientation);
  auto inertia = host(p.inertia);
  double kinetic = 0, fines_kinetic = 0;  // the fragments' translational + rotational; the fines' kinetic_energy
  const HostShapeAccessor shapes = b.shapes().host_accessor();
  Totals t;
  std::set<std::int64_t> ids;
  Vec3 first_moment;  // sum m (x - x_parent)
  double shape_volume = 0;  // of the fragments' stored polyhedra
  int n_alive = 0;
  for (int s = 0; s < p.num_slots(); ++s) {
    if (!alive(s)) continue;
    ++n_alive;
    t.mass += mass(s);
    t.volume += mass(s) / rho;
    shape_volume += shapes.volume(shape(s));
    t.momentum += mass(s) * vel(s);
    kinetic += 0.5 * mass(s) * norm2(vel(s)) + rotational_energy(orientation(s), inertia(s), spin(s));
    first_moment += mass(s) * (pos(s) - parent_x);
    ids.insert(id(s));
    CHECK(id(s) >= 1);  // new ids (the parent was id 0)
    CHECK(origin(s) == 0);
    CHECK(group(s) == 3);
    CHECK(material(s) == 0);
    CHECK(size(s) >= set.breakage_min_size);
    // The fragment's polyhedron is its cell with vertices welded: its volume agrees with the
    // cell's exact volume (which gives the mass) to ~1e-8.
    CHECK(mass(s) == Approx(rho * shapes.volume(shape(s))).epsilon(1e-7));
    // Spin inherited; velocity = the parent's velocity field at the fragment's centroid.
    CHECK(spin(s).x == parent_w.x);
    CHECK(spin(s).y == parent_w.y);
    CHECK(spin(s).z == parent_w.z);
    const Vec3 expect = parent_v + cross(parent_w, pos(s) - parent_x);
    CHECK(norm(vel(s) - expect) <= 1e-12 * norm(parent_v));
    CHECK(std::isfinite(energy(s)));
    CHECK(energy(s) > 0);
  }
  CHECK(n_alive == rec.fragments);
  CHECK(static_cast<int>(ids.size()) == n_alive);
  REQUIRE(static_cast<int>(b.fines().size()) == rec.fines);
  for (const FinesRecord& f : b.fines()) {
    CHECK(f.size < set.breakage_min_size);
    CHECK(f.origin == 0);
    CHECK(f.parent == 0);
    CHECK(f.group == 3);
    t.mass += f.mass;
    t.volume += f.mass / rho;
    t.momentum += f.mass * f.velocity;
    CHECK(f.kinetic_energy >= 0.5 * f.mass * norm2(f.velocity));  // plus its spin
    CHECK(f.potential_energy == 0.0);                            // no gravity here
    fines_kinetic += f.kinetic_energy;
  }
  // Round-off: the cells partition the parent (volumes to ~1e-15 relative, checked at 1e-10 by
  // the fragmenter's own tests); masses are rho V of each.
  CHECK(t.mass == Approx(parent_mass).epsilon(1e-10));
  double fines_mass = 0;
  for (const FinesRecord& f : b.fines()) fines_mass += f.mass;
  CHECK(b.fines_mass() == fines_mass);
  CHECK(t.volume == Approx(parent_volume).epsilon(1e-10));
  double fines_volume = 0;
  for (const FinesRecord& f : b.fines()) fines_volume += f.mass / rho;
  CHECK(shape_volume + fines_volume == Approx(parent_volume).epsilon(1e-7));
  // Momentum: sum m_k (v + w x r_k) = M v + w x (sum m_k r_k), and sum m_k r_k = 0 (the cells'
  // centroid is the parent's) to round-off of the parent's size.
  const double scale = parent_mass * (norm(parent_v) + norm(parent_w) * 0.005);
  CHECK(norm(t.momentum - parent_mass * parent_v) <= 1e-10 * scale);
  CHECK(norm(first_moment) <= 1e-10 * parent_mass * 0.005);
  // Kinetic energy: sum_k 1/2 m_k |v + w x r_k|^2 + 1/2 w . I_k w = 1/2 M v^2 + 1/2 w . I w (the
  // cells partition the parent: parallel axes). The fragments' inertia comes from their welded
  // polyhedra (1e-8 of the cell's), so 1e-7; without the fines' motion and spin the sum would be
  // short by their share.
  CHECK(parent_kinetic > 0);
  CHECK((fines_kinetic > 0) == (rec.fines > 0));
  CHECK(kinetic + fines_kinetic == Approx(parent_kinetic).epsilon(1e-7));
  CHECK(b.fines_energy() == Approx(fines_kinetic).epsilon(1e-14));
  CHECK(b.energies().fines == b.fines_energy());
  // Smaller particles: the timestep follows them (Loading N-Steps rule).
  CHECK(b.timestep() < dt0);
  CHECK(b.timestep() == Approx(b.rule_timestep()).epsilon(1e-12));

  // The fragments still press on the plate, but their contacts start from zero force at the
  // current overlap: on the first force pass after the cut the plate feels nothing at all.
  b.step(1);
  const std::vector<WallReport> r = b.wall_reports();
  CHECK(r[0].force.x == 0.0);
  CHECK(r[0].force.y == 0.0);
  CHECK(r[0].force.z == 0.0);
  // ... and the force rebuilds on the following steps while they keep moving into it.
  double peak = 0;
  for (int k = 0; k < 20; ++k) {
    b.step(1);
    peak = std::max(peak, norm(b.wall_reports()[0].force));
  }
  CHECK(peak > 0);
}

TEST_CASE("over more than 1000 breakage events the total mass (particles + tracked fines) never changes",
          "[breakage][replacement][conservation]") {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};  // the press does the work; no time spent falling
  set.breakage_seed = 2024;
  set.breakage_min_size = 0.0015;  // fragments of 10 mm parents down to 1.5 mm
  // Weak ore (median fracture energy 1/200 of copper ore's): everything under the press breaks,
  // and fragments again, down to the minimum size.
  Simulation sim(test::soft_copper_ore(0.005), set);
  const int shape = shape1(sim, 0.01, 11);
  std::vector<ParticleSpec> specs;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        ParticleSpec s;
        s.shape = shape;
        s.material = 0;
        s.position = Vec3{(ix - 2) * 0.0125, (iy - 2) * 0.0125, 0.0065 + iz * 0.0125};
        s.orientation = normalized(Quat{u(rng), u(rng), u(rng), u(rng)});
        s.group = iz;
        specs.push_back(s);
      }
  sim.add_particles(specs);
  test::add_box_and_press(sim, 0.035);
  sim.prepare();

  auto total_mass = [&sim]() {
    auto alive = host(sim.particles().alive);
    auto mass = host(sim.particles().mass);
    double m = 0;
    for (int s = 0; s < sim.particles().num_slots(); ++s)
      if (alive(s)) m += mass(s);
    return m + sim.fines_mass();
  };
  const double m0 = total_mass();
  double worst = 0;
  int checks = 0;
  // The press comes down at 1 m/s for at most 16 ms (16 mm: to 8.5 mm above the floor).
  while (sim.time() < 0.016 && sim.breakage_events() < 1200) {
    sim.step(20);
    worst = std::max(worst, std::abs(total_mass() - m0) / m0);
    ++checks;
    if (std::getenv("OREDEM_TEST_PROGRESS") && checks % 50 == 0)
      std::fprintf(stderr, "t %g dt %g events %lld particles %d host %g s\n", sim.time(), sim.timestep(),
                   static_cast<long long>(sim.breakage_events()), sim.particles().num_alive(), sim.breakage_host_seconds());
  }
  INFO(sim.breakage_events() << " breakage events, " << sim.particles().num_alive() << " particles, "
                             << sim.fines().size() << " fines cells, host time " << sim.breakage_host_seconds()
                             << " s, t = " << sim.time() << " s, worst relative mass change " << worst);
  CHECK(sim.breakage_events() >= 1000);
  CHECK(worst <= 1e-12);
  int refused = 0;
  for (const BreakageRecord& r : sim.breakage_log()) refused += r.cut ? 0 : 1;
  CHECK(refused < static_cast<int>(sim.breakage_log().size()) / 10);
}

TEST_CASE("a cell leaving as tracked fines carries its motion, its spin and its height", "[breakage][replacement][fines]") {
  // A box cell (0.3 x 0.5 x 0.7 mm) of a parent turned by q, spinning and moving under gravity:
  // kinetic energy 1/2 m |v + w x R c|^2 + 1/2 w_b . I w_b with the box's I = m/12 diag(b^2 + c^2,
  // a^2 + c^2, a^2 + b^2) in the parent's body frame (w_b = R^T w), potential -m g . (x + R c).
  const double a = 3e-4, b = 5e-4, c = 7e-4, rho = 2930;
  const ConvexPolyhedron cell = make_box(a, b, c);
  const double volume = a * b * c;
  const Vec3 centroid{1e-3, -2e-3, 0.5e-3}, x{0.01, 0.02, 0.03}, v{0.4, -0.3, 1.2}, w{3000, -4500, 1200};
  const Vec3 g{0, 0, -9.81};
  const Quat q = normalized(Quat{0.8, -0.3, 0.4, 0.2});
  const Eigen::Matrix3d I = mass_properties(cell).inertia;
  const std::array<double, 9> unit_inertia{I(0, 0), I(0, 1), I(0, 2), I(1, 0), I(1, 1), I(1, 2), I(2, 0), I(2, 1), I(2, 2)};
  const FinesRecord f = fines_leaving(volume, centroid, unit_inertia, rho, x, v, w, q, g);
  const double m = rho * volume;
  CHECK(f.mass == Approx(m).epsilon(1e-15));
  const Vec3 r = rotate(q, centroid);
  const Vec3 u = v + cross(w, r);
  CHECK(norm(f.velocity - u) <= 1e-15 * norm(u));
  const Vec3 wb = rotate_inverse(q, w);
  const double spin = 0.5 * m / 12 *
                      ((b * b + c * c) * wb.x * wb.x + (a * a + c * c) * wb.y * wb.y + (a * a + b * b) * wb.z * wb.z);
  CHECK(spin > 1e-3 * 0.5 * m * norm2(u));  // a part the test can see
  CHECK(f.kinetic_energy == Approx(0.5 * m * norm2(u) + spin).epsilon(1e-12));
  CHECK(f.potential_energy == Approx(-m * dot(g, x + r)).epsilon(1e-12));
}

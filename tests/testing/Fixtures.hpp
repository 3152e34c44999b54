#pragma once
// Small scenes for the physics tests: materials, plates, boxes.
#include <string>
#include <vector>

#include "core/Material.hpp"
#include "core/ShapeView.hpp"
#include "tests/breakage/OreParameters.hpp"
#include "tests/testing/HostCopy.hpp"

namespace oredem::test {

/// Material 0 "ore" and 1 "steel" with the given pair parameters for every combination.
inline MaterialLibrary two_materials(double young_ore, double young_steel, double restitution, double mu_static,
                                     double mu_dynamic) {
  MaterialLibrary lib;
  Material ore{"ore", {}};
  ore.props.density = 2930;
  ore.props.young_modulus = young_ore;
  Material steel{"steel", {}};
  steel.props.density = 7800;
  steel.props.young_modulus = young_steel;
  lib.materials = {ore, steel};
  MaterialPairProperties pp;
  pp.static_friction = mu_static;
  pp.dynamic_friction = mu_dynamic;
  pp.restitution = restitution;
  pp.tangential_stiffness_ratio = 1.0;
  lib.pairs = {{"ore", "ore", pp}, {"ore", "steel", pp}, {"steel", "steel", pp}};
  return lib;
}

/// two_materials (restitution 0.3, friction 0.5) with an ore that breaks by the Tavares model with
/// copper ore's parameters (tests/breakage/OreParameters.hpp).
inline MaterialLibrary copper_ore_library(double young_ore, double young_steel) {
  MaterialLibrary lib = two_materials(young_ore, young_steel, 0.3, 0.5, 0.5);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = breakage::BreakageModelKind::tavares;
  ore.tavares = breakage::test::ore_parameters(0);
  return lib;
}

/// Copper ore's breakage parameters (spec table) on a softened ore (Y = 1e7 Pa, so the timestep is
/// long, restitution 0.5), its fracture energies scaled by \p e_scale (E_inf and E_max: the draws
/// scale with them, and so does the minimum specific energy); steel walls (Y = 1e9 Pa).
inline MaterialLibrary soft_copper_ore(double e_scale) {
  MaterialLibrary lib = two_materials(1e7, 1e9, 0.5, 0.5, 0.5);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = breakage::BreakageModelKind::tavares;
  ore.tavares = breakage::test::ore_parameters(0);
  ore.tavares.e_inf *= e_scale;
  ore.tavares.e_max *= e_scale;
  ore.tavares.min_specific_energy = 1e-3 * e_scale;
  return lib;
}

/// two_materials with an ore that breaks by the Tavares model but is far too tough to break in
/// these tests (E_inf = 1e9 J/kg), so the trigger computes E_cs and nothing else happens.
inline MaterialLibrary tough_ore(double young_ore, double young_steel, double friction) {
  MaterialLibrary lib = two_materials(young_ore, young_steel, 0.3, friction, friction);
  MaterialProperties& ore = lib.materials[0].props;
  ore.model = breakage::BreakageModelKind::tavares;
  ore.tavares.e_inf = 1e9;
  ore.tavares.d0 = 0.001;
  ore.tavares.phi = 1.0;
  ore.tavares.sigma = 0.1;
  ore.tavares.gamma = 5.0;
  ore.tavares.min_specific_energy = 1e-3;
  return lib;
}

inline Triangle triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return Triangle{a, b, c, normalized(cross(b - a, c - a))};
}

/// A square plate of half side h through `centre`, normal `up` (particles on that side);
/// u is one in-plane direction.
inline std::vector<Triangle> plate(const Vec3& centre, const Vec3& up, const Vec3& u_dir, double h) {
  const Vec3 n = normalized(up);
  const Vec3 u = normalized(u_dir - dot(u_dir, n) * n);
  const Vec3 v = cross(n, u);
  const Vec3 p0 = centre - h * u - h * v, p1 = centre + h * u - h * v, p2 = centre + h * u + h * v,
             p3 = centre - h * u + h * v;
  return {triangle(p0, p1, p2), triangle(p0, p2, p3)};
}

/// An open-topped box [-hx, hx] x [-hy, hy] x [0, hz] with inward normals (floor and 4 sides).
inline std::vector<Triangle> open_box(double hx, double hy, double hz) {
  std::vector<Triangle> t;
  auto quad = [&t](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    t.push_back(triangle(a, b, c));
    t.push_back(triangle(a, c, d));
  };
  const Vec3 c000{-hx, -hy, 0}, c100{hx, -hy, 0}, c110{hx, hy, 0}, c010{-hx, hy, 0};
  const Vec3 c001{-hx, -hy, hz}, c101{hx, -hy, hz}, c111{hx, hy, hz}, c011{-hx, hy, hz};
  quad(c000, c100, c110, c010);  // floor, normal +z
  quad(c000, c001, c101, c100);  // y = -hy, normal +y
  quad(c100, c101, c111, c110);  // x = +hx, normal -x
  quad(c110, c111, c011, c010);  // y = +hy, normal -y
  quad(c010, c011, c001, c000);  // x = -hx, normal +x
  return t;
}

}  // namespace oredem::test

#include <cmath>
#include <cstdint>
#include <random>

#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "kernels/RigidBody.hpp"
#include "engine/Simulation.hpp"

namespace oredem::test {

/// The shapes of the settled-bed benchmark and tests, scaled to sieve size \p size:
/// "shape1" (spec shape #1, 25 corners), "box8" (a 1 x 0.8 x 0.6 box, 8 corners), "sphere".
inline int add_bed_shape(Simulation& sim, const std::string& kind, double size, std::uint64_t seed = 1) {
  if (kind == "sphere") return sim.shapes().add_sphere(0.5 * size);
  ConvexPolyhedron p = kind == "box8" ? make_box(1.0, 0.8, 0.6) : generate_particle_shape(spec_particle_shape(1), seed);
  scale_to_sieve_size(p, size);
  return sim.shapes().add(p);
}

/// Linear and angular momentum (about the world origin) of the live particles.
inline void particle_momenta(const Simulation& sim, Vec3& p, Vec3& l) {
  const ParticleStore& ps = sim.particles();
  auto x = host(ps.position);
  auto v = host(ps.velocity);
  auto w = host(ps.angular_velocity);
  auto q = host(ps.orientation);
  auto m = host(ps.mass);
  auto in = host(ps.inertia);
  auto alive = host(ps.alive);
  p = Vec3{};
  l = Vec3{};
  for (int i = 0; i < ps.num_slots(); ++i) {
    if (!alive(i)) continue;
    p += m(i) * v(i);
    l += cross(x(i), m(i) * v(i)) + angular_momentum(q(i), in(i), w(i));
  }
}

/// 27 small box8 blocks (5 mm) in 9 columns of 3, 12 mm apart, 0.5-14 mm above a square plate
/// (50 mm, material 1) in z = 0 that moves by \p motion: they fall onto it and onto each other.
inline void blocks_on_plate(Simulation& sim, const WallMotion& motion) {
  const int shape = add_bed_shape(sim, "box8", 0.005);
  std::vector<ParticleSpec> specs;
  for (int k = 0; k < 27; ++k) {
    ParticleSpec s;
    s.shape = shape;
    s.position = Vec3{-0.012 + 0.012 * (k % 3), -0.012 + 0.012 * ((k / 3) % 3), 0.004 + 0.007 * (k / 9)};
    s.orientation = Quat::from_axis_angle(Vec3{0.3, 1, 0.2 * k}, 0.1 * k);
    specs.push_back(s);
  }
  sim.add_particles(specs);
  Wall plate;
  plate.name = "plate";
  plate.mesh = make_plane(Vec3{0, 0, 0}, Vec3{0, 0, 1}, 0.05, 0.05);
  plate.motion = motion;
  plate.material = 1;
  sim.add_wall(plate);
}

/// Fills an open box with \p n particles of \p shape on a lattice of pitch 1.1 bounding
/// diameters (random orientations and small random velocities from \p seed), material 0, walls
/// of material 1: an open box just wider than the lattice (nx by nx columns, as many layers as
/// needed). Returns the box's half-width and height through hx, hz.
inline void lattice_bed(Simulation& sim, int shape, int n, std::uint64_t seed, double& hx, double& hz) {
  const double r = sim.shapes().host_accessor().bounding_radius(shape);
  const double pitch = 2.2 * r;
  const int nx = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)))));
  const int nz = (n + nx * nx - 1) / (nx * nx);
  hx = 0.5 * nx * pitch + 0.2 * r;
  hz = (nz + 2) * pitch;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<ParticleSpec> specs;
  for (int k = 0; k < n; ++k) {
    const int ix = k % nx, iy = (k / nx) % nx, iz = k / (nx * nx);
    ParticleSpec s;
    s.shape = shape;
    s.material = 0;
    s.position = Vec3{-hx + 0.2 * r + (ix + 0.5) * pitch, -hx + 0.2 * r + (iy + 0.5) * pitch, (iz + 0.6) * pitch};
    s.orientation = Quat::from_axis_angle(Vec3{u(rng), u(rng), u(rng) + 1e-3}, M_PI * u(rng));
    s.velocity = 0.05 * Vec3{u(rng), u(rng), u(rng)};
    specs.push_back(s);
  }
  sim.add_particles(specs);
  sim.add_fixed_wall(open_box(hx, hx, hz), 1);
}

/// A steel (material 1) box open at the top, inner half-widths \p half x \p half x 0.03 m centred
/// at (0, 0, 0.03), and a press plate facing down at z = 0.0245 m, 1 mm narrower than the box,
/// moving down at 1 m/s.
inline void add_box_and_press(Simulation& sim, double half) {
  Wall box;
  box.name = "box";
  box.mesh = make_box_mesh(Vec3{0, 0, 0.03}, Vec3{half, half, 0.03});
  box.material = 1;
  sim.add_wall(box);
  Wall press;
  press.name = "press";
  press.mesh = make_plane(Vec3{0, 0, 0.0245}, Vec3{0, 0, -1}, half - 0.001, half - 0.001);
  press.motion = WallMotion::make(Translation::at_velocity(Vec3{0, 0, -1.0}));
  press.material = 1;
  sim.add_wall(press);
}

}  // namespace oredem::test

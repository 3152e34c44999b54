#include "cases/scene/CaseScene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cases/scene/ParticleDraws.hpp"
#include "core/SieveSize.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/Units.hpp"

namespace oredem::scene {

namespace {

/// Bounding radius (about the centroid) of a shape per unit sieve size.
double bounding_radius_per_size(const io::CaseShape& s) {
  if (s.is_sphere()) return 0.5;
  ConvexPolyhedron p = s.prototype;
  to_principal_frame(p);
  return p.bounding_radius() / sieve_size(p);
}

std::string length(double m) { return format_quantity(m, Quantity::length, 4); }

/// Bounding spheres placed so far, hashed on a uniform grid whose cell is at least the largest
/// diameter: a sphere can overlap only spheres in its own cell and the 26 around it.
class PlacedSpheres {
 public:
  /// Makes the cell at least \p diameter (rehashing what is placed), before spheres of diameter
  /// up to \p diameter are tested or added.
  void reserve_diameter(double diameter) {
    if (diameter <= cell_) return;
    cell_ = diameter;
    cells_.clear();
    for (int k = 0; k < static_cast<int>(centres_.size()); ++k) cells_[key(cell_of(centres_[k]))].push_back(k);
  }
  bool overlaps(const Vec3& c, double r) const {
    const auto [ix, iy, iz] = cell_of(c);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key({ix + dx, iy + dy, iz + dz}));
          if (it == cells_.end()) continue;
          for (const int k : it->second) {
            const double reach = r + radii_[k];
            if (norm2(centres_[k] - c) < reach * reach) return true;
          }
        }
    return false;
  }
  void add(const Vec3& c, double r) {
    centres_.push_back(c);
    radii_.push_back(r);
    cells_[key(cell_of(c))].push_back(static_cast<int>(centres_.size()) - 1);
  }

 private:
  using Cell = std::array<long long, 3>;
  Cell cell_of(const Vec3& c) const {
    return {static_cast<long long>(std::floor(c.x / cell_)), static_cast<long long>(std::floor(c.y / cell_)),
            static_cast<long long>(std::floor(c.z / cell_))};
  }
  static std::uint64_t key(const Cell& c) {
    // Cells of one scene span far less than 2^21 in each direction.
    const auto part = [](long long v) { return static_cast<std::uint64_t>(v) & 0x1FFFFFULL; };
    return part(c[0]) | part(c[1]) << 21 | part(c[2]) << 42;
  }
  double cell_ = 0;
  std::vector<Vec3> centres_;
  std::vector<double> radii_;
  std::unordered_map<std::uint64_t, std::vector<int>> cells_;
};

/// Random placement gives up on a particle after this many tries in the region.
constexpr int kPlacementTries = 10000;

}  // namespace

SimulationSettings simulation_settings(const io::CaseDescription& c) {
  SimulationSettings s;
  s.gravity = c.settings.gravity;
  s.timestep = c.settings.timestep;
  s.loading_steps = c.settings.loading_steps;
  s.skin = c.settings.skin;
  s.breakage_seed = c.settings.seed;
  s.breakage_min_size = c.settings.minimum_size;
  s.fragment_inheritance = c.settings.fragment_inheritance;
  return s;
}

SceneCounts add_case_particles(const io::CaseDescription& c, Simulation& sim) {
  SceneCounts counts;
  std::map<std::pair<int, std::uint64_t>, int> stored;  // (case shape, size bits) -> shape store id
  auto shape_id = [&](int shape, double size) {
    std::uint64_t bits;
    std::memcpy(&bits, &size, sizeof bits);
    auto it = stored.find({shape, bits});
    if (it != stored.end()) return it->second;
    const io::CaseShape& s = c.shapes[shape];
    int id;
    if (s.is_sphere()) {
      id = sim.shapes().add_sphere(0.5 * size);
    } else {
      ConvexPolyhedron p = s.prototype;
      scale_to_sieve_size(p, size);
      id = sim.shapes().add(p);
    }
    stored[{shape, bits}] = id;
    return id;
  };

  // Every generator's bounding spheres, kept when a random generator must place around them.
  const bool any_random = std::any_of(c.particles.begin(), c.particles.end(),
                                      [](const io::CaseLattice& L) { return L.random_placement; });
  PlacedSpheres placed;
  std::vector<double> radius_per_size;  // bounding radius per unit sieve size of each case shape
  for (const io::CaseShape& s : c.shapes) radius_per_size.push_back(bounding_radius_per_size(s));
  for (std::size_t g = 0; g < c.particles.size(); ++g) {
    const io::CaseLattice& L = c.particles[g];
    std::mt19937_64 rng(c.settings.seed + 0x9E3779B97F4A7C15ULL * (g + 1));
    double r_per_size = 0;
    for (const auto& f : L.shapes) r_per_size = std::max(r_per_size, radius_per_size[f.shape]);
    const double diameter = 2 * r_per_size * L.size_max;
    if (L.spacing > 0 && L.spacing < diameter)
      throw L.spacing_at.error("the spacing " + length(L.spacing) + " is smaller than the largest bounding diameter " +
                               length(diameter) + " of this generator's particles: they would start overlapping");
    const double pitch = L.spacing > 0 ? L.spacing : 1.05 * diameter;
    if (any_random) placed.reserve_diameter(diameter);  // every diameter so far: any pair's reach

    // Lattice sites.
    long long nx, ny, nz, count;
    Vec3 first;
    if (L.random_placement) {
      const Vec3 extent = L.region_max - L.region_min;
      for (int d = 0; d < 3; ++d)
        if (extent[d] < diameter)
          throw L.region_at.error("the region is too small for particles of bounding diameter " + length(diameter));
      count = *L.count;
      nx = ny = nz = 1;
    } else if (L.has_region) {
      const Vec3 extent = L.region_max - L.region_min;
      long long n[3];
      for (int d = 0; d < 3; ++d) {
        n[d] = extent[d] >= diameter ? static_cast<long long>(std::floor((extent[d] - diameter) / pitch)) + 1 : 0;
        if (n[d] < 1)
          throw L.region_at.error("the region is too small for particles of bounding diameter " + length(diameter));
      }
      nx = n[0];
      ny = n[1];
      nz = n[2];
      first = L.region_min + 0.5 * diameter * Vec3{1, 1, 1};
      const long long capacity = nx * ny * nz;
      count = L.count ? *L.count : capacity;
      if (count > capacity)
        throw L.region_at.error("the region holds " + std::to_string(capacity) + " lattice sites at a pitch of " +
                                length(pitch) + ", fewer than count " + std::to_string(count) +
                                ": enlarge the region or lower count");
    } else {
      count = *L.count;
      nx = L.columns_x > 0 ? L.columns_x : std::max(1LL, static_cast<long long>(std::ceil(std::cbrt(double(count)) - 1e-9)));
      ny = L.columns_y > 0 ? L.columns_y : nx;
      nz = (count + nx * ny - 1) / (nx * ny);
      first = L.origin;
    }
    (void)nz;

    const SizeClasses classes(L.size_min, L.size_max, count);

    std::vector<ParticleSpec> specs;
    specs.reserve(static_cast<std::size_t>(count));
    double sphere_volume = 0;  // of this generator's bounding spheres, m3
    for (long long k = 0; k < count; ++k) {
      const long long ix = k % nx, iy = (k / nx) % ny, iz = k / (nx * ny);
      // Draws in a fixed order: shape, size class, orientation.
      const double u_shape = uniform01(rng);
      int shape = L.shapes.back().shape;
      double cumulative = 0;
      for (const auto& f : L.shapes) {
        cumulative += f.fraction;
        if (u_shape < cumulative) {
          shape = f.shape;
          break;
        }
      }
      const double size = classes.size(classes.draw(rng));
      const Quat random = random_rotation(rng);
      ParticleSpec s;
      s.shape = shape_id(shape, size);
      s.material = L.material;
      const double radius = radius_per_size[shape] * size;
      if (L.random_placement) {
        // Random sequential placement: centres uniform in the box shrunk by the particle's
        // bounding radius, tried until its bounding sphere meets no other.
        const Vec3 lo = L.region_min + radius * Vec3{1, 1, 1}, span = L.region_max - L.region_min - 2 * radius * Vec3{1, 1, 1};
        int tries = 0;
        do {
          if (++tries > kPlacementTries) {
            const Vec3 e = L.region_max - L.region_min;
            throw L.region_at.error("random placement put " + std::to_string(k) + " of count " + std::to_string(count) +
                                    " particles in the region (their bounding spheres fill " +
                                    std::to_string(static_cast<int>(std::lround(100 * sphere_volume / (e.x * e.y * e.z)))) +
                                    "% of it) and found no free place for the next in " + std::to_string(kPlacementTries) +
                                    " tries: enlarge the region, lower count, or use type lattice");
          }
          s.position = lo + Vec3{span.x * uniform01(rng), span.y * uniform01(rng), span.z * uniform01(rng)};
        } while (placed.overlaps(s.position, radius));
      } else {
        s.position = first + pitch * Vec3{double(ix), double(iy), double(iz)};
      }
      if (any_random) placed.add(s.position, radius);
      sphere_volume += 4.0 / 3.0 * M_PI * radius * radius * radius;
      // Not random: the shape as its prototype was given (body frame back to the input frame).
      s.orientation = L.random_orientation ? random : sim.shapes().frame_change(s.shape).rotation;
      s.velocity = L.velocity;
      s.angular_velocity = L.angular_velocity;
      s.group = static_cast<int>(g);
      specs.push_back(s);
    }
    sim.add_particles(specs);
    counts.particles += static_cast<int>(count);
  }
  counts.shapes = sim.shapes().num_shapes();
  return counts;
}

void add_case_walls(const io::CaseDescription& c, Simulation& sim) {
  for (const Wall& w : c.walls) sim.add_wall(w);
}

void add_case_feed(const io::CaseDescription& c, Simulation& sim) {
  const int nm = static_cast<int>(c.materials.materials.size());
  for (std::size_t k = 0; k < c.inlets.size(); ++k) {
    const io::CaseInlet& in = c.inlets[k];
    std::vector<BlendComponent> blend;
    for (const io::CaseBlendEntry& b : in.blend) {
      if (b.material < 0 || b.material >= nm) throw in.at.error("no material with index " + std::to_string(b.material));
      blend.push_back({c.materials.materials[b.material].name, b.material, c.materials.materials[b.material].props.density,
                       b.mass_fraction});
    }
    std::vector<FeedShape> mix;
    std::vector<FeedPrototype> prototypes;
    for (const io::CaseShapeFraction& f : in.shapes) {
      const io::CaseShape& shape = c.shapes[f.shape];
      FeedPrototype proto;
      proto.sphere = shape.is_sphere();
      if (!proto.sphere) proto.polyhedron = shape.prototype;
      mix.push_back({shape.name, static_cast<int>(prototypes.size()), volume_per_size3(proto), f.fraction});
      prototypes.push_back(std::move(proto));
    }
    try {
      Inlet inlet{in.name, in.geometry, in.schedule, FeedComposition(*in.sizes, blend, mix), std::move(prototypes),
                  in.velocity, in.velocity_spread, in.random_orientation,
                  c.settings.seed ^ (0xD1B54A32D192ED03ULL * (k + 1)), static_cast<int>(c.particles.size() + k)};
      sim.add_inlet(std::move(inlet));
    } catch (const std::invalid_argument& e) {
      throw in.geometry_at.error(e.what());
    }
  }
  for (const io::CaseOutlet& o : c.outlets) sim.add_outlet(o.name, o.geometry);
  for (const io::CaseSensor& s : c.sensors) sim.add_sensor(s.name, s.geometry);
  if (c.settings.domain) {
    sim.set_domain(*c.settings.domain);
    return;
  }
  // auto: the box of the walls at rest, the particles and the inlets, grown by half its largest
  // side on every side (a particle that far out has left the machine).
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  auto take = [&lo, &hi](const Vec3& x) {
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], x[d]);
      hi[d] = std::max(hi[d], x[d]);
    }
  };
  for (const Wall& w : c.walls)
    for (const Vec3& v : w.mesh.vertices) take(v);
  const ParticleStore& p = sim.particles();
  if (p.num_slots() > 0) {
    auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.position);
    auto alive = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.alive);
    for (int s = 0; s < p.num_slots(); ++s)
      if (alive(s)) take(x(s));
  }
  for (const io::CaseInlet& in : c.inlets) {
    Vec3 a, b;
    in.geometry.bounds(0, a, b);
    take(a);
    take(b);
  }
  if (!(lo.x <= hi.x)) return;  // nothing to bound
  const double grow = 0.5 * std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  sim.set_domain({lo - grow * Vec3{1, 1, 1}, hi + grow * Vec3{1, 1, 1}});
}

void check_timestep(const io::CaseDescription& c, const Simulation& sim) {
  if (!(c.settings.timestep > 0)) return;
  const double rule = sim.rule_timestep();
  if (c.settings.timestep > rule)
    throw c.settings.timestep_at.error("the timestep " + format_quantity(c.settings.timestep, Quantity::time, 4) +
                                       " is larger than the Loading N-Steps rule's " +
                                       format_quantity(rule, Quantity::time, 4) + " for this scene (loading_steps " +
                                       std::to_string(c.settings.loading_steps) + "): use auto or a smaller value");
}

}  // namespace oredem::scene

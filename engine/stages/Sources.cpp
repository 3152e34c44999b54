// Stage `sources`: each inlet, when its next insertion is due, inserts what it owes by then:
// particles drawn in order from its feed stream (core/FeedComposition.hpp), each placed at a
// random position of its area or volume where its bounding sphere meets no particle's and no
// active wall triangle, then patched into the lists (the path fragments take). A particle that
// finds no room in kPlacementTries stops the insertion: it stays the next one, and what is owed
// is carried to the next insertion (choke feeding), so the stream and its size distribution are
// never skipped through.
//
// The insertion interval, unless the case sets one, is the time a placed particle needs to clear
// its own diameter 2R (R: the inlet's largest bounding radius): 2R / v_n at the inlet's normal
// speed v_n, or the time to fall 2R from rest, whichever is shorter, and one step at least. A
// rectangle or disc places one layer per insertion, so this is as often as a layer can be placed.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "core/RandomDraws.hpp"
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/ConvexContact.hpp"
#include "kernels/BreakageTrigger.hpp"
#include "kernels/Sinks.hpp"

namespace oredem {

using engine_detail::Policy;

namespace {

constexpr int kPlacementTries = 40;

/// The spheres an insertion must keep clear of, hashed on a grid of cell 2 R: spheres up to R
/// are found in the 27 cells around, larger ones are kept in a list of their own.
class ClearanceGrid {
 public:
  explicit ClearanceGrid(double largest) : cell_(std::max(2 * largest, 1e-300)), largest_(largest) {}
  void add(const Vec3& c, double r) {
    if (r > largest_) {
      big_.push_back({c, r});
      return;
    }
    cells_[key(c, 0, 0, 0)].push_back({c, r});
  }
  bool clear(const Vec3& c, double r) const {
    for (const Sphere& s : big_)
      if (norm2(s.c - c) < (s.r + r) * (s.r + r)) return false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c, dx, dy, dz));
          if (it == cells_.end()) continue;
          for (const Sphere& s : it->second)
            if (norm2(s.c - c) < (s.r + r) * (s.r + r)) return false;
        }
    return true;
  }

 private:
  struct Sphere {
    Vec3 c;
    double r;
  };
  std::uint64_t key(const Vec3& c, int dx, int dy, int dz) const {
    const auto part = [this](double v, int d) {
      return static_cast<std::uint64_t>(static_cast<long long>(std::floor(v / cell_)) + d) & 0x1FFFFFULL;
    };
    return part(c.x, dx) | part(c.y, dy) << 21 | part(c.z, dz) << 42;
  }
  double cell_, largest_;
  std::unordered_map<std::uint64_t, std::vector<Sphere>> cells_;
  std::vector<Sphere> big_;
};

/// A vector uniform in the ball of radius \p r (rejection from the cube).
Vec3 in_ball(std::mt19937_64& rng, double r) {
  for (;;) {
    const Vec3 u{2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1};
    if (norm2(u) <= 1) return r * u;
  }
}

}  // namespace

void Simulation::obstacles_near(const Vec3& lo, const Vec3& hi, std::vector<Vec3>& centres,
                                std::vector<double>& radii, std::vector<Triangle>& triangles) const {
  centres.clear();
  radii.clear();
  triangles.clear();
  const int n = particles_.num_slots();
  if (n > 0 && radius_.extent(0) >= static_cast<std::size_t>(n)) {
    Kokkos::View<int*, MemorySpace> near("oredem::inlet_near", n);
    int count = 0;
    Kokkos::parallel_reduce("oredem::inlet_obstacles", Policy(0, n),
                            ObstacleFlags{particles_.position, radius_, particles_.alive, lo, hi, 0.0, near}, count);
    if (count > 0) {
      Kokkos::View<int*, MemorySpace> list("oredem::inlet_obstacle_slots", count);
      Kokkos::parallel_scan("oredem::inlet_obstacle_list", Policy(0, n), BreakageQueueFill{near, list});
      Kokkos::View<Vec3*, MemorySpace> c("oredem::inlet_obstacle_centres", count);
      Kokkos::View<double*, MemorySpace> r("oredem::inlet_obstacle_radii", count);
      auto x = particles_.position;
      auto radius = radius_;
      Kokkos::parallel_for(
          "oredem::inlet_obstacle_gather", Policy(0, count), KOKKOS_LAMBDA(const int k) {
            c(k) = x(list(k));
            r(k) = radius(list(k));
          });
      auto hc = Kokkos::create_mirror_view_and_copy(HostSpace(), c);
      auto hr = Kokkos::create_mirror_view_and_copy(HostSpace(), r);
      for (int k = 0; k < count; ++k) {
        centres.push_back(hc(k));
        radii.push_back(hr(k));
      }
    }
  }
  // The active walls' triangles whose boxes reach the box (walls are few; their triangles are
  // copied whole, as the lists' build reads them).
  if (walls_.num_triangles() == 0) return;
  const std::vector<Triangle> all = walls_.triangles_to_host();
  for (int w = 0; w < walls_.num_walls(); ++w) {
    if (!ActiveWindow{walls_.wall(w).on_time, walls_.wall(w).off_time}.active(time_)) continue;
    for (int t = walls_.triangle_begin(w); t < walls_.triangle_begin(w + 1); ++t) {
      const Triangle& tri = all[t];
      bool apart = false;
      for (int d = 0; d < 3 && !apart; ++d) {
        const double tmin = std::min({tri.a[d], tri.b[d], tri.c[d]}), tmax = std::max({tri.a[d], tri.b[d], tri.c[d]});
        apart = tmax < lo[d] || tmin > hi[d];
      }
      if (!apart) triangles.push_back(tri);
    }
  }
}

std::vector<int> Simulation::feed_inlet(int k) {
  InletState& st = inlets_[k];
  const Inlet& spec = st.spec;
  const InletSchedule& sch = spec.schedule;
  const double target = sch.target(time_);
  const double R = st.largest_radius;
  // Where an inlet particle's body can be: its centres' box for the smallest and the largest
  // radius, grown by R.
  Vec3 lo, hi, lo1, hi1;
  spec.geometry.bounds(0, lo, hi);
  spec.geometry.bounds(R, lo1, hi1);
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::min(lo[d], lo1[d]) - R;
    hi[d] = std::max(hi[d], hi1[d]) + R;
  }
  std::vector<Vec3> centres;
  std::vector<double> radii;
  std::vector<Triangle> triangles;
  obstacles_near(lo, hi, centres, radii, triangles);
  ClearanceGrid grid(R);
  for (std::size_t j = 0; j < centres.size(); ++j) grid.add(centres[j], radii[j]);
  auto clear_of_walls = [&triangles](const Vec3& x, double r) {
    for (const Triangle& t : triangles) {
      int region = 0;
      const Vec3 q = convex_detail::closest_point_triangle(x, t.a, t.b, t.c, region);
      if (norm2(q - x) < r * r) return false;
    }
    return true;
  };

  std::vector<ParticleSpec> specs;
  const int nm = static_cast<int>(library_.materials.size());
  fed_mass_.resize(nm, 0.0);
  bool blocked = false;
  double fed = sch.by_count ? static_cast<double>(st.progress.fed_count) : st.progress.fed_mass;
  for (;;) {
    if (!st.progress.has_pending) {
      st.progress.pending = st.stream.next();
      st.progress.has_pending = 1;
    }
    const FeedParticle& p = st.progress.pending;
    const double smallest = spec.composition.sizes().min_size();
    const int shape = inlet_shape(k, p.shape, feed_size_bin(smallest, p.size));
    const double mass = library_.materials[p.material].props.density * shapes_.host_accessor().volume(shape);
    const double amount = sch.by_count ? 1.0 : mass;
    // Owed within half a particle: the total fed stays within half a particle of the target.
    if (fed + 0.5 * amount > target) break;
    const double r = shapes_.host_accessor().bounding_radius(shape);
    bool placed = false;
    Vec3 x;
    for (int t = 0; t < kPlacementTries && !placed; ++t) {
      const double a = uniform01(st.placement), b = uniform01(st.placement), c = uniform01(st.placement);
      x = spec.geometry.place(r, a, b, c);
      placed = grid.clear(x, r) && clear_of_walls(x, r);
    }
    if (!placed) {
      blocked = true;
      break;
    }
    grid.add(x, r);
    ParticleSpec s;
    s.shape = shape;
    s.material = p.material;
    s.position = x;
    s.orientation = spec.random_orientation ? p.orientation : shapes_.frame_change(shape).rotation;
    s.velocity = spec.velocity;
    if (spec.velocity_spread > 0) s.velocity += in_ball(st.placement, spec.velocity_spread);
    s.group = spec.group;
    specs.push_back(s);
    fed += amount;
    st.progress.fed_mass += mass;
    ++st.progress.fed_count;
    fed_mass_[p.material] += mass;
    st.progress.has_pending = 0;
  }
  st.progress.last_time = time_;
  if (blocked && !st.progress.warned && target - fed > (sch.by_count ? 1.0 : spec.composition.mean_particle_mass())) {
    st.progress.warned = 1;
    warnings_.push_back("inlet '" + spec.name + "' is blocked at t = " + std::to_string(time_) +
                        " s: it found no room for its next particle, and what it owes is carried forward (its "
                        "deficit is in series.csv, inlet_" + spec.name + (spec.schedule.by_count ? "_deficit_particles)" : "_deficit_kg)"));
  }
  if (shapes_.needs_upload()) shapes_.upload();  // shape entries made for a particle placed or still pending
  if (specs.empty()) return {};
  return insert_specs(specs);
}

void Simulation::feed_particles() {
  for (int k = 0; k < static_cast<int>(inlets_.size()); ++k) {
    InletState& st = inlets_[k];
    const InletSchedule& sch = st.spec.schedule;
    if (time_ < st.progress.next_time - 1e-6 * dt_) continue;
    // A gate that spares the obstacles' gather when less than half a mean particle is owed (the
    // target is capped by the total and stops growing at stop_time); feed_inlet's own rule, on
    // the particle next in the stream, decides what is placed.
    const double fed = sch.by_count ? static_cast<double>(st.progress.fed_count) : st.progress.fed_mass;
    const double half = 0.5 * (sch.by_count ? 1.0 : st.spec.composition.mean_particle_mass());
    if (time_ < sch.start_time || sch.target(time_) - fed < half) continue;
    st.progress.next_time = time_ + st.progress.interval;
    const std::vector<int> slots = feed_inlet(k);
    if (slots.empty()) continue;
    // The new slots patched into the lists (the timestep rule saw the inlet's smallest particle
    // at prepare()).
    const auto start = std::chrono::steady_clock::now();
    build_lists(slots);
    list_update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

}  // namespace oredem

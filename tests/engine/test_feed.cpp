// Feed and discharge in whole runs (engine/Feed.hpp; stages `sources` and `sinks`): the mass rate
// and total an inlet feeds, the size distribution, blend and shape mix of what it inserts (read
// back from the particle store), placement clear of particles and walls (brute force over all
// pairs at every insertion), outlets, the domain and sensors against a brute-force prediction
// from the trajectory, the mass ledger through feed, breakage, tracked fines and discharge, a
// bit-identical restart mid-feed through the checkpoint, and a blocked inlet that carries its
// deficit, warns once and resumes its stream where it stopped.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "engine/Simulation.hpp"
#include "io/Checkpoint.hpp"
#include "io/RunCheckpoint.hpp"
#include "tests/testing/Fixtures.hpp"

using namespace oredem;

namespace {

constexpr double mm = 1e-3;

/// Materials 0 "ore" (2930 kg/m3), 1 "dense" (an ore of 4500 kg/m3) and 2 "steel" (walls), all
/// soft (Y = 2e6 Pa: a timestep of about 10 us for 4 mm particles, so that these runs take few
/// steps; overlaps stay below a tenth of a size at the speeds here), restitution 0.3, friction
/// 0.5, no breakage.
MaterialLibrary feed_materials() {
  MaterialLibrary lib;
  for (const auto& [name, rho] : {std::pair<const char*, double>{"ore", 2930}, {"dense", 4500}, {"steel", 7800}}) {
    Material m{name, {}};
    m.props.density = rho;
    m.props.young_modulus = 2e6;
    lib.materials.push_back(m);
  }
  MaterialPairProperties pp;
  pp.static_friction = 0.5;
  pp.dynamic_friction = 0.5;
  pp.restitution = 0.3;
  pp.tangential_stiffness_ratio = 1.0;
  for (std::size_t a = 0; a < lib.materials.size(); ++a)
    for (std::size_t b = a; b < lib.materials.size(); ++b)
      lib.pairs.push_back({lib.materials[a].name, lib.materials[b].name, pp});
  return lib;
}

/// A shape of an inlet's mix: a sphere, or spec shape #1 (seeded), and its number fraction.
struct MixEntry {
  bool sphere = true;
  double fraction = 1;
  std::uint64_t seed = 1;
};

/// An inlet built from parts the way the case file's are (cases/scene/CaseScene.cpp,
/// add_case_feed): the blend (material index, mass fraction) takes each material's density, each
/// polyhedron's volume per size cubed is its volume at unit sieve size.
Inlet make_inlet(const std::string& name, const InletGeometry& geometry, const InletSchedule& schedule,
                 const FeedSizeDistribution& sizes, const MaterialLibrary& lib,
                 const std::vector<std::pair<int, double>>& blend_fractions, const std::vector<MixEntry>& mix_entries,
                 const Vec3& velocity, std::uint64_t seed, double velocity_spread = 0) {
  std::vector<BlendComponent> blend;
  for (const auto& [m, f] : blend_fractions)
    blend.push_back({lib.materials[m].name, m, lib.materials[m].props.density, f});
  std::vector<FeedShape> mix;
  std::vector<FeedPrototype> prototypes;
  for (const MixEntry& e : mix_entries) {
    FeedPrototype proto;
    proto.sphere = e.sphere;
    if (!e.sphere) proto.polyhedron = generate_particle_shape(spec_particle_shape(1), e.seed);
    mix.push_back({e.sphere ? "sphere" : "shape1", static_cast<int>(prototypes.size()), volume_per_size3(proto), e.fraction});
    prototypes.push_back(std::move(proto));
  }
  Inlet inlet{name, geometry, schedule, FeedComposition(sizes, blend, mix), std::move(prototypes), velocity};
  inlet.velocity_spread = velocity_spread;
  inlet.seed = seed;
  return inlet;
}

InletGeometry box_inlet(const Vec3& lo, const Vec3& hi) {
  InletGeometry g;
  g.kind = InletArea::box;
  g.box_min = lo;
  g.box_max = hi;
  return g;
}

/// A rectangle of sides su (along x) by sv in the plane z = height, particles placed below it
/// and entering downwards.
InletGeometry downward_rectangle(const Vec3& centre, double su, double sv) {
  InletGeometry g;
  g.kind = InletArea::rectangle;
  g.centre = centre;
  g.normal = Vec3{0, 0, -1};
  g.u_direction = Vec3{1, 0, 0};
  g.size_u = su;
  g.size_v = sv;
  return g;
}

InletSchedule by_count(double rate, double total, double stop = std::numeric_limits<double>::infinity()) {
  InletSchedule s;
  s.by_count = true;
  s.rate = rate;
  s.total = total;
  s.stop_time = stop;
  return s;
}

OutletGeometry box_outlet(const Vec3& lo, const Vec3& hi) {
  OutletGeometry o;
  o.kind = OutletRegion::box;
  o.box_min = lo;
  o.box_max = hi;
  return o;
}

OutletGeometry half_space_outlet(const Vec3& point, const Vec3& normal) {
  OutletGeometry o;
  o.kind = OutletRegion::half_space;
  o.point = point;
  o.normal = normal;
  return o;
}

/// The first \p n entries of a device View, copied into a vector (on a host backend the mirror
/// is the View itself, so it must be copied out before the next step changes it).
template <class V>
std::vector<typename V::non_const_value_type> head(const V& v, int n) {
  if (n == 0) return {};
  const auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(v, Kokkos::pair<int, int>(0, n)));
  return std::vector<typename V::non_const_value_type>(h.data(), h.data() + n);
}

/// Host copies of the particle store's slots [0, num_slots), with each slot's shape bounding
/// radius, and the slot of each live id.
struct HostParticles {
  int n = 0;
  std::vector<Vec3> x, v;
  std::vector<Quat> q;
  std::vector<int> alive, shape, material, group;
  std::vector<std::int64_t> id;
  std::vector<double> mass, size, radius;
  std::map<std::int64_t, int> slot_of;
};

HostParticles read_particles(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  HostParticles h;
  h.n = p.num_slots();
  h.x = head(p.position, h.n);
  h.v = head(p.velocity, h.n);
  h.q = head(p.orientation, h.n);
  h.alive = head(p.alive, h.n);
  h.shape = head(p.shape, h.n);
  h.material = head(p.material, h.n);
  h.group = head(p.group, h.n);
  h.id = head(p.id, h.n);
  h.mass = head(p.mass, h.n);
  h.size = head(p.size, h.n);
  const HostShapeAccessor shapes = sim.shapes().host_accessor();
  h.radius.resize(h.n, 0.0);
  for (int s = 0; s < h.n; ++s) {
    if (!h.alive[s]) continue;
    h.radius[s] = shapes.bounding_radius(h.shape[s]);
    h.slot_of[h.id[s]] = s;
  }
  return h;
}

/// The live slots whose ids are at least \p first_id (particles inserted since it was next_id()),
/// in id order.
std::vector<int> slots_from_id(const HostParticles& h, std::int64_t first_id) {
  std::vector<int> out;
  for (auto it = h.slot_of.lower_bound(first_id); it != h.slot_of.end(); ++it) out.push_back(it->second);
  return out;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double s = std::clamp(dot(p - a, ab) / norm2(ab), 0.0, 1.0);
  return norm(p - (a + s * ab));
}

/// Distance from \p p to a triangle: to its plane where p projects inside it, else to the
/// nearest edge (written apart from the engine's closest-point routine).
double point_triangle_distance(const Vec3& p, const Triangle& t) {
  const Vec3 n = normalized(cross(t.b - t.a, t.c - t.a));
  const double h = dot(p - t.a, n);
  const Vec3 f = p - h * n;
  const bool inside = dot(cross(t.b - t.a, f - t.a), n) >= 0 && dot(cross(t.c - t.b, f - t.b), n) >= 0 &&
                      dot(cross(t.a - t.c, f - t.c), n) >= 0;
  if (inside) return std::fabs(h);
  return std::min(
      {point_segment_distance(p, t.a, t.b), point_segment_distance(p, t.b, t.c), point_segment_distance(p, t.c, t.a)});
}

/// The engine places a sphere where (distance)^2 >= (sum of radii)^2 in double; a relative
/// 1e-12 allows for the rounding of this file's own distances and nothing more (an overlap that
/// placement let through would be a fraction of a particle size).
constexpr double kClearRounding = 1e-12;

/// Brute force over all pairs: every bounding sphere of the slots \p fresh against every other
/// live particle's and against every triangle of \p walls. Returns how many overlap, and the
/// first few in \p what.
int count_overlaps(const HostParticles& h, const std::vector<int>& fresh, const std::vector<Triangle>& walls,
                   std::string& what) {
  int bad = 0;
  for (const int i : fresh) {
    for (int j = 0; j < h.n; ++j) {
      if (j == i || !h.alive[j]) continue;
      const double d = norm(h.x[i] - h.x[j]), reach = h.radius[i] + h.radius[j];
      if (d < reach * (1 - kClearRounding)) {
        if (++bad <= 5)
          what += "particle " + std::to_string(h.id[i]) + " overlaps " + std::to_string(h.id[j]) + " by " +
                  std::to_string((reach - d) / mm) + " mm; ";
      }
    }
    for (std::size_t t = 0; t < walls.size(); ++t) {
      const double d = point_triangle_distance(h.x[i], walls[t]);
      if (d < h.radius[i] * (1 - kClearRounding)) {
        if (++bad <= 5)
          what += "particle " + std::to_string(h.id[i]) + " overlaps wall triangle " + std::to_string(t) + " by " +
                  std::to_string((h.radius[i] - d) / mm) + " mm; ";
      }
    }
  }
  return bad;
}

/// How far, m, a particle of bounding radius \p r centred at \p x is from where inlet \p g may
/// place it (0 where it may): wholly inside a box; for a rectangle or disc, its centre r from the
/// plane on the normal's side and its bounding sphere's shadow wholly inside the area.
double outside_inlet(const InletGeometry& g, const Vec3& x, double r) {
  double out = 0;
  if (g.kind == InletArea::box) {
    for (int d = 0; d < 3; ++d) out = std::max({out, g.box_min[d] + r - x[d], x[d] - (g.box_max[d] - r)});
    return out;
  }
  const Vec3 d = x - g.centre;
  out = std::fabs(dot(d, g.normal) - r);
  if (g.kind == InletArea::rectangle) {
    const Vec3 v = cross(g.normal, g.u_direction);
    out = std::max(
        {out, std::fabs(dot(d, g.u_direction)) - (0.5 * g.size_u - r), std::fabs(dot(d, v)) - (0.5 * g.size_v - r)});
  } else {
    out = std::max(out, norm(d - dot(d, g.normal) * g.normal) - (g.radius - r));
  }
  return out;
}

/// Uniformly random centres in [lo + r, hi - r] for a sphere of radius \p r: the fraction that
/// would overlap a wall (\p by_walls), and among those clear of the walls the fraction that would
/// overlap a live particle (\p by_particles): how hard placement in that box has become.
void blocked_fractions(const HostParticles& h, const std::vector<Triangle>& walls, const Vec3& lo, const Vec3& hi,
                       double r, int samples, std::mt19937_64& rng, double& by_walls, double& by_particles) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int wall_hits = 0, particle_hits = 0;
  for (int k = 0; k < samples; ++k) {
    const Vec3 c{lo.x + r + u(rng) * (hi.x - lo.x - 2 * r), lo.y + r + u(rng) * (hi.y - lo.y - 2 * r),
                 lo.z + r + u(rng) * (hi.z - lo.z - 2 * r)};
    bool hit = false;
    for (std::size_t t = 0; t < walls.size() && !hit; ++t) hit = point_triangle_distance(c, walls[t]) < r;
    if (hit) {
      ++wall_hits;
      continue;
    }
    for (int j = 0; j < h.n && !hit; ++j) hit = h.alive[j] && norm(c - h.x[j]) < r + h.radius[j];
    particle_hits += hit ? 1 : 0;
  }
  by_walls = static_cast<double>(wall_hits) / samples;
  by_particles = wall_hits < samples ? static_cast<double>(particle_hits) / (samples - wall_hits) : 0.0;
}

/// The largest mass a particle of inlet \p k can have: its densest material, its bulkiest shape,
/// its largest size grid point (kFeedSizeStep above the table's largest size at most), kg.
double largest_particle_mass(const Simulation& sim, int k) {
  const FeedComposition& c = sim.inlet(k).composition;
  double rho = 0, volume = 0;
  for (const BlendComponent& b : c.blend()) rho = std::max(rho, b.density);
  for (const FeedShape& f : c.shapes()) volume = std::max(volume, f.volume_per_size3);
  const double s = c.sizes().max_size() * (1 + kFeedSizeStep);
  return rho * volume * s * s * s;
}

bool same_bits(const void* a, const void* b, std::size_t bytes) { return std::memcmp(a, b, bytes) == 0; }

}  // namespace

TEST_CASE("an inlet feeds its mass rate over a window and stops at its total", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  Simulation sim(lib, SimulationSettings{});
  // 3-3.5 mm ore spheres (at most 6.6e-5 kg) at 0.8 kg/s through a 5 x 5 cm chute at 1 m/s
  // (about 55 a layer, a quarter of the chute's area); an outlet 3 cm below takes them.
  InletSchedule schedule;
  schedule.rate = 0.8;     // kg/s
  schedule.total = 0.096;  // kg: reached at 0.12 s
  const double rate = schedule.rate, total = schedule.total;
  sim.add_inlet(make_inlet("chute", downward_rectangle({0, 0, 0}, 0.05, 0.05), schedule,
                           FeedSizeDistribution::from_size_classes({{3 * mm, 3.5 * mm, 1.0}}), lib, {{0, 1.0}},
                           {MixEntry{}}, Vec3{0, 0, -1}, 11));
  sim.add_outlet("below", half_space_outlet({0, 0, -0.03}, {0, 0, -1}));
  sim.prepare();
  const double m_max = largest_particle_mass(sim, 0);

  // (time of an insertion, mass fed by it) for every insertion.
  std::vector<std::pair<double, double>> insertions;
  double worst_deficit = 0;
  std::vector<std::string> warnings;
  // Insertions and removals patch the lists (the path fragments take), never rebuild them: on a
  // step with an insertion or a removal and no build due, the build count stays and the patch
  // count grows.
  int patched_steps = 0, rebuilt_on_change = 0;
  while (sim.time() < 0.13) {
    const int builds = sim.rebuilds(), patches = sim.list_patches();
    const long long fed = sim.inlet_progress(0).fed_count;
    const std::size_t out = sim.discharges().size();
    sim.step();
    const bool changed = sim.inlet_progress(0).fed_count != fed || sim.discharges().size() != out;
    if (changed && sim.list_patches() > patches) ++patched_steps;
    if (changed && sim.list_patches() == patches && sim.rebuilds() > builds) ++rebuilt_on_change;
    const InletProgress& p = sim.inlet_progress(0);
    if (p.last_time >= 0 && (insertions.empty() || p.last_time != insertions.back().first)) {
      insertions.push_back({p.last_time, p.fed_mass});
      worst_deficit = std::max(worst_deficit, std::fabs(sim.inlet_deficit(0)));
    }
    for (std::string& w : sim.take_warnings()) warnings.push_back(w);
  }
  REQUIRE(insertions.size() > 20);
  INFO(patched_steps << " steps patched their insertions or removals, " << rebuilt_on_change << " rebuilt instead");
  CHECK(patched_steps > 20);
  // A step can rebuild only because the skin ran out on it (the lists' own check), which the
  // patch then finds refused: rare, not the rule.
  CHECK(rebuilt_on_change <= patched_steps / 10);
  CHECK(warnings.empty());  // nothing blocked the chute: the rate is feasible

  // The window 0.03-0.09 s, between insertions. At each insertion the inlet feeds up to what is
  // owed within half a particle, so the mass fed over the window is rate x its length within one
  // particle mass; that mass is about 0.045 kg, one particle at most 6.6e-5 kg (0.15 % of it), so
  // 1 % is met with room, and the sharper bound of one particle is checked as well.
  auto at_or_after = [&](double t) {
    return *std::find_if(insertions.begin(), insertions.end(), [t](const auto& r) { return r.first >= t; });
  };
  auto at_or_before = [&](double t) {
    return *std::find_if(insertions.rbegin(), insertions.rend(), [t](const auto& r) { return r.first <= t; });
  };
  const auto [t1, fed1] = at_or_after(0.03);
  const auto [t2, fed2] = at_or_before(0.09);
  const double window_mass = fed2 - fed1, expected = rate * (t2 - t1);
  INFO(sim.steps() << " steps; window " << t1 << " - " << t2 << " s: fed " << window_mass << " kg, rate x time "
                   << expected << " kg, one particle " << m_max << " kg, worst deficit " << worst_deficit << " kg");
  REQUIRE(t2 - t1 > 0.055);
  CHECK(m_max < 0.002 * expected);
  CHECK(std::fabs(window_mass - expected) < 0.01 * expected);
  CHECK(std::fabs(window_mass - expected) <= m_max);
  CHECK(worst_deficit <= 0.5 * m_max);

  // The total: the last insertion stops within half a particle of it, and nothing is fed after.
  const InletProgress& p = sim.inlet_progress(0);
  INFO("fed " << p.fed_mass << " kg in " << p.fed_count << " particles, last at " << p.last_time << " s; total "
              << total << " kg");
  CHECK(std::fabs(p.fed_mass - total) <= m_max);
  // The target reaches the total at total / rate; the insertion that feeds up to it is the first
  // after that less half a particle.
  CHECK(p.last_time <= total / rate + p.interval);
  const long long count_at_end = p.fed_count;
  sim.step(500);
  CHECK(sim.inlet_progress(0).fed_count == count_at_end);

  // What was counted as fed is what is in the store plus what left through the outlet.
  const HostParticles h = read_particles(sim);
  long double in_run = 0;
  for (int s = 0; s < h.n; ++s) in_run += h.alive[s] ? h.mass[s] : 0.0;
  for (const DischargeRecord& r : sim.discharges()) in_run += r.mass;
  CHECK(std::fabs(static_cast<double>(in_run) - p.fed_mass) <= 1e-12 * p.fed_mass);
}

TEST_CASE("inserted sizes follow the feed's size table by mass (Kolmogorov-Smirnov, 99 %)", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  Simulation sim(lib, set);
  // 1500 spheres at rest in a 20 cm box (1 % of its volume: nothing blocks), all owed on the
  // first insertion.
  const FeedSizeDistribution sizes =
      FeedSizeDistribution::from_passing_table({{3 * mm, 0}, {4 * mm, 30}, {5 * mm, 70}, {6 * mm, 100}});
  const int n = 1500;
  sim.add_inlet(make_inlet("box", box_inlet({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}), by_count(1e9, n), sizes, lib,
                           {{0, 1.0}}, {MixEntry{}}, Vec3{}, 2025));
  sim.prepare();
  sim.step();
  REQUIRE(sim.inlet_progress(0).fed_count == n);
  const HostParticles h = read_particles(sim);
  REQUIRE(static_cast<int>(h.slot_of.size()) == n);

  // Sizes are snapped to the nearest point of a geometric grid of ratio 1 + kFeedSizeStep from
  // the smallest size: the reference is the table's mass distribution carried onto that grid
  // exactly. Grid point b takes the sizes whose ln(s / s_min) / ln(1 + step) rounds to b, i.e.
  // the number fraction between the geometric midpoints on either side, and weighs s_b^3.
  const double s_min = sizes.min_size(), L = std::log1p(kFeedSizeStep);
  const long long last = feed_size_bin(s_min, sizes.max_size());
  std::vector<double> reference(last + 1);
  double cumulative = 0;
  for (long long b = 0; b <= last; ++b) {
    const double lo = std::max(s_min, s_min * std::exp((b - 0.5) * L));
    const double hi = std::min(sizes.max_size(), s_min * std::exp((b + 0.5) * L));
    const double s = feed_bin_size(s_min, b);
    cumulative += std::max(0.0, sizes.number_passing(hi) - sizes.number_passing(lo)) * s * s * s;
    reference[b] = cumulative;
  }
  for (double& r : reference) r /= cumulative;

  // The sample: the inserted particles' sizes (each on the grid) weighted by their masses.
  std::vector<double> sample_mass(last + 1, 0.0);
  double total = 0, total2 = 0;
  int off_grid = 0;
  for (const auto& [id, s] : h.slot_of) {
    const double g = std::log(h.size[s] / s_min) / L;
    const long long b = std::llround(g);
    off_grid += std::fabs(g - b) < 1e-6 && b >= 0 && b <= last ? 0 : 1;
    sample_mass[std::clamp<long long>(b, 0, last)] += h.mass[s];
    total += h.mass[s];
    total2 += h.mass[s] * h.mass[s];
  }
  CHECK(off_grid == 0);
  // Both CDFs step at the same grid points, so the Kolmogorov-Smirnov distance is the largest
  // difference at them. 1.628 / sqrt(n_eff) is the 99 % level for a continuous reference and
  // conservative for a discrete one; with mass weights it is approximate (the core test's note:
  // a correct sampler exceeds it for a few % of seeds), and the seed is fixed.
  double below = 0, distance = 0;
  for (long long b = 0; b <= last; ++b) {
    below += sample_mass[b];
    distance = std::max(distance, std::fabs(below / total - reference[b]));
  }
  const double n_eff = total * total / total2, critical = 1.628 / std::sqrt(n_eff);
  INFO("D = " << distance << ", n_eff = " << n_eff << ", critical " << critical);
  CHECK(n_eff > 700);  // narrow enough a band to mean something (0.06)
  CHECK(distance < critical);
}

TEST_CASE("inserted materials follow the blend and shapes the mix (binomial bands)", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  Simulation sim(lib, set);
  // Ore and a denser ore 40:60 by mass, spheres and shape-#1 polyhedra 30:70 by number, 4-5 mm.
  const int n = 1500;
  const double ore_mass_fraction = 0.4, sphere_fraction = 0.3;
  sim.add_inlet(make_inlet("box", box_inlet({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}), by_count(1e9, n),
                           FeedSizeDistribution::from_size_classes({{4 * mm, 5 * mm, 1.0}}), lib,
                           {{0, ore_mass_fraction}, {1, 1 - ore_mass_fraction}},
                           {MixEntry{true, sphere_fraction}, MixEntry{false, 1 - sphere_fraction, 3}}, Vec3{}, 77));
  sim.prepare();
  sim.step();
  REQUIRE(sim.inlet_progress(0).fed_count == n);
  const HostParticles h = read_particles(sim);
  REQUIRE(static_cast<int>(h.slot_of.size()) == n);
  const FeedComposition& feed = sim.inlet(0).composition;
  const HostShapeAccessor shapes = sim.shapes().host_accessor();

  int ore = 0, spheres = 0, wrong_mass = 0, wrong_volume = 0;
  double ore_mass = 0, total_mass = 0;
  for (const auto& [id, s] : h.slot_of) {
    const bool sphere = shapes.kind(h.shape[s]) == ShapeKind::sphere;
    ore += h.material[s] == 0 ? 1 : 0;
    spheres += sphere ? 1 : 0;
    ore_mass += h.material[s] == 0 ? h.mass[s] : 0;
    total_mass += h.mass[s];
    // Mass rho k s^3: the material's density, the shape's volume per size cubed, its sieve size.
    const double rho = lib.materials[h.material[s]].props.density, volume = shapes.volume(h.shape[s]);
    wrong_mass += h.mass[s] == rho * volume ? 0 : 1;
    const double k = feed.shapes()[sphere ? 0 : 1].volume_per_size3;
    wrong_volume += std::fabs(volume - k * std::pow(h.size[s], 3)) <= 1e-9 * volume ? 0 : 1;
  }
  CHECK(wrong_mass == 0);
  CHECK(wrong_volume == 0);
  // Number fractions against the probabilities they are drawn with: binomial standard error
  // sqrt(p (1 - p) / n). A band of 3.3 of them holds with probability 99.9 % each (the three
  // bands together 99.7 %), and the seed is fixed. Drawing the materials by their mass fractions
  // instead (p = 0.4 for the ore, not 0.506) would be 8 standard errors off.
  const double p_ore = feed.material_probability(0);
  const double se_ore = std::sqrt(p_ore * (1 - p_ore) / n),
               se_sphere = std::sqrt(sphere_fraction * (1 - sphere_fraction) / n);
  INFO("ore " << ore << " of " << n << " (p " << p_ore << "), spheres " << spheres << " (p " << sphere_fraction << ")");
  CHECK(std::fabs(static_cast<double>(ore) / n - p_ore) < 3.3 * se_ore);
  CHECK(std::fabs(static_cast<double>(spheres) / n - sphere_fraction) < 3.3 * se_sphere);
  // The ore's mass fraction against the blend: a ratio of sums, whose standard error by the
  // delta method is sqrt(sum (m (I - R))^2) / sum m (the core test's band), here 3.3 of them.
  const double R = ore_mass / total_mass;
  double var = 0;
  for (const auto& [id, s] : h.slot_of) {
    const double d = h.mass[s] * ((h.material[s] == 0 ? 1 : 0) - R);
    var += d * d;
  }
  const double se_mass = std::sqrt(var) / total_mass;
  INFO("ore mass fraction " << R << " +- " << se_mass);
  CHECK(se_mass < 0.02);
  CHECK(std::fabs(R - ore_mass_fraction) < 3.3 * se_mass);
}

TEST_CASE("no inserted particle overlaps another or a wall (brute force at every insertion)", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  Simulation sim(lib, SimulationSettings{});
  // A steel open box 6 x 6 x 8 cm. A box inlet over its lower 2 cm reaches 3 mm through the
  // floor and each side wall (too little for a particle outside them), so placement must keep
  // clear of the walls; it feeds 50 particles every 5 ms into what it fed before, which falls
  // only millimetres in between. A chute at 7 cm drops layers on top. Spheres and shape-#1
  // polyhedra, 4-6 mm.
  const double hx = 0.03;
  sim.add_fixed_wall(test::open_box(hx, hx, 0.08), 2);
  // Each inlet's particles carry its index + 1 as their group, to be checked against its region.
  auto add = [&sim](Inlet inlet) {
    inlet.group = sim.num_inlets() + 1;
    sim.add_inlet(std::move(inlet));
  };
  const FeedSizeDistribution sizes = FeedSizeDistribution::from_size_classes({{4 * mm, 6 * mm, 1.0}});
  const std::vector<MixEntry> mix{MixEntry{true, 0.5}, MixEntry{false, 0.5, 5}};
  const Vec3 lo{-hx - 0.003, -hx - 0.003, -0.003}, hi{hx + 0.003, hx + 0.003, 0.02};
  InletSchedule bed = by_count(1e4, 350);
  bed.interval = 0.005;
  add(make_inlet("bed", box_inlet(lo, hi), bed, sizes, lib, {{0, 0.5}, {1, 0.5}}, mix, Vec3{}, 31));
  InletSchedule top;
  top.rate = 0.3;  // kg/s: about 25 particles a layer on a 5.8 cm square
  top.stop_time = 0.07;
  add(make_inlet("top", downward_rectangle({0, 0, 0.07}, 0.058, 0.058), top, sizes, lib, {{0, 1.0}}, mix,
                 Vec3{0, 0, -0.5}, 32));
  // A third inlet, a box about the chute's layer, inserts on some of the chute's steps (the first
  // among them), after it: it must keep clear of what the chute placed on that step.
  InletSchedule side = by_count(2000, 1e9, 0.07);
  side.interval = 0.007;
  add(make_inlet("side", box_inlet({-0.029, -0.029, 0.05}, {0.029, 0.029, 0.075}), side, sizes, lib, {{1, 1.0}}, mix,
                 Vec3{0, 0, -0.5}, 33));
  // A tilted disc of 2 cm at 4 cm, feeding along its normal at 0.5 m/s.
  InletGeometry disc;
  disc.kind = InletArea::disc;
  disc.centre = Vec3{0, 0, 0.04};
  disc.normal = normalized(Vec3{0.3, 0, -1});
  disc.radius = 0.02;
  add(make_inlet("disc", disc, by_count(1500, 1e9, 0.07), sizes, lib, {{0, 1.0}}, mix, 0.5 * disc.normal, 34));
  std::vector<InletGeometry> regions;
  for (int k = 0; k < sim.num_inlets(); ++k) regions.push_back(sim.inlet(k).geometry);
  sim.prepare();
  const std::vector<Triangle> walls = sim.walls().triangles_to_host();

  std::mt19937_64 rng(4);
  int insertions = 0, inserted = 0, overlaps = 0, polyhedra = 0, misplaced = 0;
  double by_walls = 0, by_particles = 0, worst_outside = 0;
  std::string what;
  std::vector<std::string> warnings;
  while (sim.time() < 0.08) {
    const std::int64_t first = sim.particles().next_id();
    const long long bed_before = sim.inlet_progress(0).fed_count;
    sim.step();
    for (std::string& w : sim.take_warnings()) warnings.push_back(w);
    if (sim.particles().next_id() == first) continue;
    const HostParticles h = read_particles(sim);
    const std::vector<int> fresh = slots_from_id(h, first);
    ++insertions;
    inserted += static_cast<int>(fresh.size());
    const HostShapeAccessor shapes = sim.shapes().host_accessor();
    for (const int s : fresh) {
      polyhedra += shapes.kind(h.shape[s]) == ShapeKind::polyhedron ? 1 : 0;
      // Where its inlet may place it, to the rounding of the placement formula (1e-12 m against
      // positions of 0.1 m, ulp 1e-17 m).
      const double outside = outside_inlet(regions.at(h.group[s] - 1), h.x[s], h.radius[s]);
      worst_outside = std::max(worst_outside, outside);
      misplaced += outside <= 1e-12 ? 0 : 1;
    }
    overlaps += count_overlaps(h, fresh, walls, what);
    // How crowded the bed inlet's box is for a 4 mm sphere after each of its insertions.
    if (sim.inlet_progress(0).fed_count != bed_before) {
      double w = 0, p = 0;
      blocked_fractions(h, walls, lo, hi, 2 * mm, 2000, rng, w, p);
      by_walls = std::max(by_walls, w);
      by_particles = std::max(by_particles, p);
    }
  }
  INFO(sim.steps() << " steps, " << insertions << " insertions, " << inserted << " particles (" << polyhedra
                   << " polyhedra); bed inlet fed " << sim.inlet_progress(0).fed_count << ", top "
                   << sim.inlet_progress(1).fed_count << ", side " << sim.inlet_progress(2).fed_count << ", disc "
                   << sim.inlet_progress(3).fed_count << "; worst distance from the inlet's region " << worst_outside
                   << " m; of random "
                   << "places in the bed inlet " << by_walls << " blocked by walls, of the others up to "
                   << by_particles << " by particles; " << warnings.size() << " warnings; " << what);
  CHECK(insertions >= 10);
  CHECK(sim.inlet_progress(0).fed_count > 200);
  CHECK(sim.inlet_progress(1).fed_count > 100);
  CHECK(sim.inlet_progress(2).fed_count > 50);
  CHECK(sim.inlet_progress(3).fed_count > 50);
  CHECK(polyhedra > inserted / 4);
  CHECK(misplaced == 0);
  // Placement had to avoid things: walls cut into the bed inlet, and at its most crowded most
  // random centres clear of them would have overlapped a particle.
  CHECK(by_walls > 0.2);
  CHECK(by_particles > 0.5);
  CHECK(overlaps == 0);
}

namespace {

/// This file's own tests of where a centre is (apart from OutletGeometry::contains and
/// DomainBox::contains): inside a box (bounds included), on the open side of a half-space.
bool inside_box(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  for (int d = 0; d < 3; ++d)
    if (x[d] < lo[d] || x[d] > hi[d]) return false;
  return true;
}

/// A sensor as this file predicts it: +1 or -1 when the centre's signed distance to the plane
/// changes sign across the step (from <= 0 to > 0, or back), 0 otherwise; the bounded sensor
/// counts it only where the path meets the plane within its radius. \p ambiguous: the decision
/// is within rounding of flipping (a centre within 1e-13 m of the plane, or a hit within 1e-12 m
/// of the rim), so the engine's answer is not checked there.
int predicted_crossing(const SensorGeometry& s, const Vec3& before, const Vec3& after, bool& ambiguous) {
  const double a = dot(before - s.point, s.normal), b = dot(after - s.point, s.normal);
  ambiguous = std::fabs(a) < 1e-13 || std::fabs(b) < 1e-13;
  int dir = 0;
  if (a <= 0 && b > 0) dir = 1;
  if (a > 0 && b <= 0) dir = -1;
  if (dir == 0 || s.radius == 0) return dir;
  const Vec3 hit = before + (a / (a - b)) * (after - before);
  const Vec3 in_plane = (hit - s.point) - dot(hit - s.point, s.normal) * s.normal;
  ambiguous = ambiguous || std::fabs(norm(in_plane) - s.radius) < 1e-12;
  return norm(in_plane) <= s.radius ? dir : 0;
}

}  // namespace

TEST_CASE("outlets, the domain and sensors take exactly what the trajectory says (brute force)", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  Simulation sim(lib, SimulationSettings{});
  // 5-6 mm spheres thrown from a 4 x 4 cm chute at z = 5 cm, downwards at 1 m/s with a spread of
  // 1.5 m/s, 1500 a second for 0.1 s. Outlet 0: a bin (box) right of x = 2 cm below z = 0, wider
  // in y than the domain; outlet 1: the half-space x < -3 cm. The domain is |y| < 4 cm, z > -0.12
  // m: the rest is lost. Sensors: z = 0 and x = 5 mm (whole planes), and a disc of 1.5 cm at z =
  // -5 cm facing up.
  const Vec3 bin_lo{0.02, -0.1, -0.1}, bin_hi{0.2, 0.1, 0.0};
  const Vec3 left_point{-0.03, 0, 0}, left_normal{-1, 0, 0};
  const DomainBox domain{{-0.5, -0.04, -0.12}, {0.5, 0.04, 0.2}};
  sim.add_inlet(make_inlet("chute", downward_rectangle({0, 0, 0.05}, 0.04, 0.04), by_count(1500, 1e9, 0.1),
                           FeedSizeDistribution::from_size_classes({{5 * mm, 6 * mm, 1.0}}), lib, {{0, 1.0}},
                           {MixEntry{}}, Vec3{0, 0, -1}, 5, 1.5));
  sim.add_outlet("bin", box_outlet(bin_lo, bin_hi));
  sim.add_outlet("left", half_space_outlet(left_point, left_normal));
  sim.set_domain(domain);
  const std::vector<SensorGeometry> sensors{
      {{0, 0, 0}, {0, 0, 1}, 0.0}, {{0.005, 0, 0}, {1, 0, 0}, 0.0}, {{0, 0, -0.05}, {0, 0, 1}, 0.015}};
  for (std::size_t k = 0; k < sensors.size(); ++k) sim.add_sensor("s" + std::to_string(k), sensors[k]);
  sim.prepare();
  const double dt = sim.timestep();

  // The outlet this file predicts for a centre: the first whose region holds it, -1 outside the
  // domain, -2 stays.
  auto predicted_exit = [&](const Vec3& x) {
    if (inside_box(x, bin_lo, bin_hi)) return 0;
    if (dot(x - left_point, left_normal) > 0) return 1;
    if (!inside_box(x, domain.lo, domain.hi)) return -1;
    return -2;
  };

  HostParticles before = read_particles(sim);
  int wrong_exit = 0, wrong_record = 0, not_gone = 0, wrong_crossing = 0, ambiguous = 0, path_mismatch = 0;
  int exits[3] = {0, 0, 0};  // lost, bin, left
  int crossings_by_direction[2] = {0, 0};
  double worst_path = 0;
  std::vector<std::string> warnings;
  std::string what;
  while (sim.time() < 0.16) {
    const std::size_t d0 = sim.discharges().size(), c0 = sim.crossings().size();
    sim.step();
    for (std::string& w : sim.take_warnings()) warnings.push_back(w);
    const HostParticles after = read_particles(sim);
    std::map<std::int64_t, const DischargeRecord*> left_now;
    for (std::size_t k = d0; k < sim.discharges().size(); ++k) left_now[sim.discharges()[k].id] = &sim.discharges()[k];
    std::set<std::tuple<std::int64_t, int, int>> crossed_now, crossed_predicted;
    for (std::size_t k = c0; k < sim.crossings().size(); ++k) {
      const CrossingRecord& c = sim.crossings()[k];
      crossed_now.insert({c.id, c.sensor, c.direction});
      wrong_record += c.time == sim.time() ? 0 : 1;
    }
    // Every particle alive before the step is either still in the store or was recorded as it left,
    // with its centre after the step: predict from that centre alone.
    for (const auto& [id, s0] : before.slot_of) {
      const auto live = after.slot_of.find(id);
      const auto gone = left_now.find(id);
      if (live != after.slot_of.end() && gone != left_now.end()) ++not_gone;
      if (live == after.slot_of.end() && gone == left_now.end()) {
        ++wrong_exit;  // vanished without a record
        continue;
      }
      const Vec3 x = live != after.slot_of.end() ? after.x[live->second] : gone->second->position;
      const Vec3 v = live != after.slot_of.end() ? after.v[live->second] : gone->second->velocity;
      const int expect = predicted_exit(x);
      const int got = gone == left_now.end() ? -2 : gone->second->outlet;
      if (expect != got) {
        ++wrong_exit;
        if (what.size() < 400)
          what += "id " + std::to_string(id) + " predicted " + std::to_string(expect) + " got " + std::to_string(got) +
                  "; ";
      }
      if (gone != left_now.end()) {
        const DischargeRecord& r = *gone->second;
        ++exits[r.outlet + 1];
        wrong_record += r.time == sim.time() && r.mass == before.mass[s0] && r.size == before.size[s0] &&
                                r.material == before.material[s0] && r.origin == id && r.generation == 0
                            ? 0
                            : 1;
      }
      // The engine takes x - v dt as the centre before the step: for this integrator (x += v dt
      // after v is updated) that is the previous position up to two roundings. 1e-14 m allows
      // them (positions below 0.5 m, ulp 6e-17 m) and is far below a step's motion (1e-5 m).
      const double path = norm(x - dt * v - before.x[s0]);
      worst_path = std::max(worst_path, path);
      path_mismatch += path <= 1e-14 ? 0 : 1;
      for (int k = 0; k < static_cast<int>(sensors.size()); ++k) {
        bool unsure = false;
        const int dir = predicted_crossing(sensors[k], before.x[s0], x, unsure);
        if (unsure) {
          ++ambiguous;
          crossed_now.erase({id, k, 1});
          crossed_now.erase({id, k, -1});
          continue;
        }
        if (dir != 0) {
          crossed_predicted.insert({id, k, dir});
          ++crossings_by_direction[dir > 0 ? 0 : 1];
        }
      }
    }
    for (const auto& [id, r] : left_now)
      if (!before.slot_of.count(id)) ++wrong_exit;  // recorded, but not in the run before the step
    wrong_crossing += crossed_now == crossed_predicted ? 0 : 1;
    before = after;
  }
  int lost_records = 0, lost_warnings = 0;
  for (const DischargeRecord& r : sim.discharges()) lost_records += r.outlet == -1 ? 1 : 0;
  for (const std::string& w : warnings) lost_warnings += w.find("left the domain") != std::string::npos ? 1 : 0;
  INFO(sim.steps() << " steps; fed " << sim.inlet_progress(0).fed_count << "; lost " << exits[0] << ", bin " << exits[1]
                   << ", left " << exits[2] << "; crossings +" << crossings_by_direction[0] << " -"
                   << crossings_by_direction[1] << " (" << sim.crossings().size() << " recorded, " << ambiguous
                   << " too close to call); worst "
                   << "x - v dt off the previous position " << worst_path << " m; " << what);
  // Every way out was taken, often, and sensors saw both directions.
  CHECK(exits[0] > 10);
  CHECK(exits[1] > 10);
  CHECK(exits[2] > 10);
  CHECK(crossings_by_direction[0] > 10);
  CHECK(crossings_by_direction[1] > 10);
  CHECK(wrong_exit == 0);
  CHECK(not_gone == 0);
  CHECK(wrong_record == 0);
  CHECK(wrong_crossing == 0);
  CHECK(path_mismatch == 0);
  CHECK(sim.timestep() == dt);  // the path check above took it as constant
  CHECK(sim.lost_count() == lost_records);
  CHECK(lost_warnings == 1);  // the first loss is reported, the others only counted
  CHECK(warnings.size() == 1);
}

namespace {

/// The ledger's entries checked against this file's own sums: fed against the inlets' progress,
/// in the DEM against the live particles' masses, fines and discharged against their records.
/// Returns the largest relative difference.
double ledger_mismatch(const Simulation& sim, const MassBalance& b) {
  const int nm = static_cast<int>(sim.materials().materials.size());
  std::vector<long double> fed(nm, 0), in_dem(nm, 0), fines(nm, 0), discharged(nm, 0), lost(nm, 0);
  for (int k = 0; k < sim.num_inlets(); ++k) {
    // One material per inlet here, so its progress is that material's feed.
    fed[sim.inlet(k).composition.blend()[0].material] += sim.inlet_progress(k).fed_mass;
  }
  const HostParticles h = read_particles(sim);
  for (int s = 0; s < h.n; ++s)
    if (h.alive[s]) in_dem[h.material[s]] += h.mass[s];
  for (const FinesRecord& f : sim.fines()) fines[f.material] += f.mass;
  for (const DischargeRecord& r : sim.discharges()) (r.outlet < 0 ? lost : discharged)[r.material] += r.mass;
  double worst = 0, scale = 0;
  for (int m = 0; m < nm; ++m) scale += static_cast<double>(fed[m]) + b.initial[m];
  auto diff = [&](const std::vector<double>& engine, const std::vector<long double>& own) {
    for (int m = 0; m < nm; ++m) worst = std::max(worst, std::fabs(engine[m] - static_cast<double>(own[m])) / scale);
  };
  diff(b.fed, fed);
  diff(b.in_dem, in_dem);
  diff(b.fines, fines);
  diff(b.discharged, discharged);
  diff(b.lost, lost);
  return worst;
}

/// A weak copper ore (Tavares, fracture energies 1/200 of the real ore's: a few J/kg break it)
/// softened to Y = 2e6 Pa (a long timestep: impacts at 5 m/s overlap a tenth of a size), steel
/// walls; fines below 2 mm.
MaterialLibrary impact_materials() {
  MaterialLibrary lib = test::soft_copper_ore(0.005);
  lib.materials[0].props.young_modulus = 2e6;
  return lib;
}

SimulationSettings impact_settings() {
  SimulationSettings set;
  set.breakage_seed = 17;
  set.breakage_min_size = 2 * mm;
  return set;
}

/// Shape-#1 ore particles of 5-6 mm shot down at 5 m/s from a 2 x 2 cm chute, 600 a second for
/// 0.05 s, onto a steel plate tilted 30 degrees about y through the origin; they break, and they
/// and their fragments bounce off into an outlet below z = -1.6 cm (the plate reaches -1.5 cm).
void add_impact_feed(Simulation& sim) {
  const double th = M_PI / 6;
  sim.add_fixed_wall(test::plate({0, 0, 0}, {std::sin(th), 0, std::cos(th)}, {1, 0, 0}, 0.03), 1);
  sim.add_inlet(make_inlet("shot", downward_rectangle({0, 0, 0.02}, 0.02, 0.02), by_count(600, 1e9, 0.05),
                           FeedSizeDistribution::from_size_classes({{5 * mm, 6 * mm, 1.0}}), sim.materials(),
                           {{0, 1.0}}, {MixEntry{false, 1.0, 9}}, Vec3{0, 0, -5}, 41, 0.5));
  sim.add_outlet("below", half_space_outlet({0, 0, -0.016}, {0, 0, -1}));
}

}  // namespace

TEST_CASE("the mass ledger closes through feed, breakage, tracked fines and discharge", "[feed]") {
  Simulation sim(impact_materials(), impact_settings());
  add_impact_feed(sim);
  sim.prepare();
  double worst = 0, worst_material = 0, worst_entry = 0;
  int checks = 0;
  while (sim.time() < 0.05) {
    sim.step();
    const MassBalance b = sim.mass_balance();
    worst = std::max(worst, std::fabs(b.residual()));
    for (int m = 0; m < static_cast<int>(b.initial.size()); ++m)
      worst_material = std::max(worst_material, std::fabs(b.residual(m)));
    if (sim.steps() % 50 == 0) worst_entry = std::max(worst_entry, ledger_mismatch(sim, b));
    ++checks;
  }
  int fragments_out = 0;
  for (const DischargeRecord& r : sim.discharges()) fragments_out += r.generation == 1 ? 1 : 0;
  const MassBalance b = sim.mass_balance();
  INFO(checks << " steps checked; fed " << sim.inlet_progress(0).fed_count << " particles (" << b.fed[0] << " kg); "
              << sim.breakage_events() << " breakage events, " << sim.fines().size() << " fines cells (" << b.fines[0]
              << " kg); " << sim.discharges().size() << " discharged (" << fragments_out << " fragments, "
              << b.discharged[0] << " kg); in the DEM " << sim.particles().num_alive() << " (" << b.in_dem[0]
              << " kg); worst residual " << worst << ", per material " << worst_material
              << ", entries against own sums " << worst_entry);
  // Each way mass moves was taken, or the balance proves nothing.
  REQUIRE(sim.inlet_progress(0).fed_count > 20);
  REQUIRE(sim.breakage_events() > 5);
  REQUIRE(!sim.fines().empty());
  REQUIRE(fragments_out > 5);
  CHECK(b.in_dem[0] > 0);
  // 1e-12: masses summed over hundreds of particles and thousands of cells round to 1e-15; a
  // particle lost or counted twice would be 1e-3 off, a fines cell 1e-8 or more.
  CHECK(worst <= 1e-12);
  CHECK(worst_material <= 1e-12);
  CHECK(worst_entry <= 1e-12);
}

TEST_CASE("a restart from a checkpoint mid-feed continues bit-identically", "[feed][restart]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("oredem_test_feed_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "checkpoint.h5").string();

  // The impact scene: feeding, breakage, fines and discharge all under way at the checkpoint, and
  // the inlet feeds on after it (until 0.05 s).
  Simulation straight(impact_materials(), impact_settings());
  add_impact_feed(straight);
  straight.prepare();
  while (straight.time() < 0.04) straight.step();
  const SimulationSnapshot snap = straight.snapshot();
  write_checkpoint(path, straight.particles(), straight.shapes(), run_checkpoint_extras(snap, RunProgress{}, "feed"));
  const long long fed_at_checkpoint = straight.inlet_progress(0).fed_count;
  const std::size_t discharged_at_checkpoint = straight.discharges().size();
  const std::int64_t events_at_checkpoint = straight.breakage_events();
  const int more = 3000;  // to about 0.052 s: the inlet feeds until 0.05 s
  straight.step(more);

  Simulation restarted(impact_materials(), impact_settings());
  CheckpointExtras extras;
  read_checkpoint(path, restarted.particles(), restarted.shapes(), &extras);
  RunProgress progress;
  const SimulationSnapshot from_file = run_snapshot_from(extras, progress, path);
  add_impact_feed(restarted);
  restarted.prepare();
  restarted.restore(from_file);
  restarted.step(more);

  // The same restart with the inlet's placement generator in another state: the particles fed
  // after the checkpoint go elsewhere, so the comparison below can tell.
  Simulation misplaced(impact_materials(), impact_settings());
  read_checkpoint(path, misplaced.particles(), misplaced.shapes());
  add_impact_feed(misplaced);
  misplaced.prepare();
  SimulationSnapshot other = from_file;
  std::ostringstream placement;
  placement << std::mt19937_64(1);
  other.inlet_placements[0] = placement.str();
  misplaced.restore(other);
  misplaced.step(more);
  fs::remove_all(dir);

  INFO("at the checkpoint (t = " << snap.time << " s): fed " << fed_at_checkpoint << ", discharged "
                                 << discharged_at_checkpoint << ", breakage events " << events_at_checkpoint
                                 << "; at the end: fed " << straight.inlet_progress(0).fed_count << ", discharged "
                                 << straight.discharges().size() << ", breakage events " << straight.breakage_events()
                                 << ", fines " << straight.fines().size());
  // The continuation must have fed, broken and discharged more, or it shows little.
  REQUIRE(fed_at_checkpoint > 0);
  REQUIRE(discharged_at_checkpoint > 0);
  REQUIRE(straight.inlet_progress(0).fed_count > fed_at_checkpoint);
  REQUIRE(straight.discharges().size() > discharged_at_checkpoint);
  REQUIRE(straight.breakage_events() > events_at_checkpoint);

  CHECK(restarted.time() == straight.time());
  CHECK(restarted.steps() == straight.steps());
  const HostParticles a = read_particles(straight), b = read_particles(restarted);
  REQUIRE(a.n == b.n);
  CHECK(a.alive == b.alive);
  CHECK(a.id == b.id);
  CHECK(a.shape == b.shape);
  CHECK(same_bits(a.x.data(), b.x.data(), a.n * sizeof(Vec3)));
  CHECK(same_bits(a.v.data(), b.v.data(), a.n * sizeof(Vec3)));
  CHECK(same_bits(a.q.data(), b.q.data(), a.n * sizeof(Quat)));
  CHECK(same_bits(a.mass.data(), b.mass.data(), a.n * sizeof(double)));
  const HostParticles c = read_particles(misplaced);
  CHECK(!(c.n == a.n && same_bits(a.x.data(), c.x.data(), a.n * sizeof(Vec3))));
  const InletProgress &pa = straight.inlet_progress(0), &pb = restarted.inlet_progress(0);
  CHECK(pa.fed_count == pb.fed_count);
  CHECK(same_bits(&pa.fed_mass, &pb.fed_mass, sizeof(double)));
  CHECK(pa.last_time == pb.last_time);
  CHECK(pa.next_time == pb.next_time);
  CHECK(pa.has_pending == pb.has_pending);
  CHECK(same_bits(&pa.pending.size, &pb.pending.size, sizeof(double)));
  REQUIRE(straight.discharges().size() == restarted.discharges().size());
  int different = 0;
  for (std::size_t k = 0; k < straight.discharges().size(); ++k) {
    const DischargeRecord &ra = straight.discharges()[k], &rb = restarted.discharges()[k];
    different += ra.id == rb.id && ra.time == rb.time && ra.outlet == rb.outlet &&
                         same_bits(&ra.position, &rb.position, sizeof(Vec3)) &&
                         same_bits(&ra.mass, &rb.mass, sizeof(double))
                     ? 0
                     : 1;
  }
  CHECK(different == 0);
  CHECK(restarted.breakage_events() == straight.breakage_events());
  CHECK(restarted.fines().size() == straight.fines().size());
  const MassBalance ma = straight.mass_balance(), mb = restarted.mass_balance();
  CHECK(ma.fed == mb.fed);
  CHECK(ma.discharged == mb.discharged);
  CHECK(ma.in_dem == mb.in_dem);
  CHECK(std::fabs(mb.residual()) <= 1e-12);
}

TEST_CASE("a blocked inlet carries its deficit, warns once and resumes its stream where it stopped", "[feed]") {
  const MaterialLibrary lib = feed_materials();
  Simulation sim(lib, SimulationSettings{});
  // A box inlet of 2.4 cm inside a closed steel box of the same size (its walls touch the
  // inlet's faces), fed 4-5 mm spheres at 0.5 kg/s moving down at 1 m/s (about 35 particles every
  // 10 ms): random placement jams within a few insertions, the particles settle and open room at
  // the top, and the box fills to a bed that leaves none.
  const double half = 0.012;
  Wall box;
  box.name = "box";
  box.mesh = make_box_mesh(Vec3{0, 0, half}, Vec3{half, half, half});
  box.material = 2;
  sim.add_wall(box);
  InletSchedule schedule;
  schedule.rate = 0.5;
  sim.add_inlet(make_inlet("hopper", box_inlet({-half, -half, 0}, {half, half, 2 * half}), schedule,
                           FeedSizeDistribution::from_size_classes({{4 * mm, 5 * mm, 1.0}}), lib, {{0, 0.6}, {1, 0.4}},
                           {MixEntry{}}, Vec3{0, 0, -1}, 1234));
  sim.prepare();
  const std::vector<Triangle> walls = sim.walls().triangles_to_host();
  const double m_max = largest_particle_mass(sim, 0);

  // What each inserted particle was when it went in, in id order (the order of insertion).
  struct Inserted {
    double size;
    int material;
    Quat orientation;
  };
  std::vector<Inserted> inserted;
  std::vector<std::string> warnings;
  int overlaps = 0, insertions = 0;
  long long fed_when_blocked = -1;
  double deficit_when_blocked = 0;
  std::string what;
  while (sim.time() < 0.15) {
    const std::int64_t first = sim.particles().next_id();
    sim.step();
    for (std::string& w : sim.take_warnings()) {
      warnings.push_back(w);
      if (fed_when_blocked < 0) {
        fed_when_blocked = sim.inlet_progress(0).fed_count;
        deficit_when_blocked = sim.inlet_deficit(0);
      }
    }
    if (sim.particles().next_id() == first) continue;
    ++insertions;
    const HostParticles h = read_particles(sim);
    const std::vector<int> fresh = slots_from_id(h, first);
    overlaps += count_overlaps(h, fresh, walls, what);
    for (const int s : fresh) inserted.push_back({h.size[s], h.material[s], h.q[s]});
  }
  const InletProgress& p = sim.inlet_progress(0);
  INFO(sim.steps() << " steps, " << insertions << " insertions; " << p.fed_count << " fed (" << p.fed_mass
                   << " kg), blocked first at " << fed_when_blocked << " with a deficit of " << deficit_when_blocked
                   << " kg; deficit at the end " << sim.inlet_deficit(0) << " kg (one particle at most " << m_max
                   << " kg); " << warnings.size() << " warnings; " << what);
  // Blocked, and it stays so: the bed fills the box, what is owed grows.
  REQUIRE(fed_when_blocked > 0);
  CHECK(deficit_when_blocked > m_max);
  CHECK(sim.inlet_deficit(0) > 10 * m_max);
  CHECK(sim.inlet_deficit(0) == Approx(sim.inlet(0).schedule.target(p.last_time) - p.fed_mass).epsilon(1e-12));
  // Warned once, naming the inlet.
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("'hopper' is blocked") != std::string::npos);
  // It fed on after the block, as the bed settled.
  CHECK(p.fed_count > fed_when_blocked + 20);
  CHECK(overlaps == 0);

  // The fed particles are the stream's first ones, none skipped, and the next one is waiting: a
  // fresh stream of the same composition and seed gives them in order. Each size is the draw's
  // grid point, each orientation the draw's (normalized at insertion, so bit for bit).
  REQUIRE(static_cast<long long>(inserted.size()) == p.fed_count);
  FeedStream stream(sim.inlet(0).composition, sim.inlet(0).seed);
  const double s_min = sim.inlet(0).composition.sizes().min_size();
  int mismatched = 0, first_mismatch = -1;
  for (std::size_t k = 0; k < inserted.size(); ++k) {
    const FeedParticle d = stream.next();
    const Quat q = normalized(d.orientation);
    const bool same = inserted[k].size == feed_bin_size(s_min, feed_size_bin(s_min, d.size)) &&
                      inserted[k].material == d.material && same_bits(&inserted[k].orientation, &q, sizeof(Quat));
    if (!same && first_mismatch < 0) first_mismatch = static_cast<int>(k);
    mismatched += same ? 0 : 1;
  }
  INFO("first mismatch at particle " << first_mismatch);
  CHECK(mismatched == 0);
  const FeedParticle next = stream.next();
  CHECK(p.has_pending == 1);
  CHECK(same_bits(&p.pending.size, &next.size, sizeof(double)));
  CHECK(p.pending.material == next.material);
}

namespace {

/// A shape-#1 ore particle (5 mm, fracture energy 0.5 J/kg) thrown at a steel plate at 3 m/s
/// breaks into fragments down to 0.5 mm, which shortens the timestep on the step it breaks; a
/// witness sphere 10 cm away falls at 1 m/s, touching nothing. A sensor plane z = h (normal +z)
/// for each of \p sensor_heights.
std::unique_ptr<Simulation> breakage_and_witness(const std::vector<double>& sensor_heights) {
  SimulationSettings set;
  set.gravity = Vec3{0, 0, 0};
  set.breakage_seed = 99;
  set.breakage_min_size = 0.5 * mm;
  auto sim = std::make_unique<Simulation>(test::soft_copper_ore(1.0), set);
  ConvexPolyhedron body = generate_particle_shape(spec_particle_shape(1), 7);
  scale_to_sieve_size(body, 5 * mm);
  const int polyhedron = sim->shapes().add(body);
  const int sphere = sim->shapes().add_sphere(2.5 * mm);
  ParticleSpec thrown;
  thrown.shape = polyhedron;
  thrown.position = Vec3{0.0002, -0.0001, 0.0045};
  thrown.orientation = normalized(Quat{0.9, 0.2, -0.3, 0.1});
  thrown.velocity = Vec3{0.3, -0.2, -3.0};
  ParticleSpec witness;
  witness.shape = sphere;
  witness.position = Vec3{0.1, 0, 0.05};
  witness.velocity = Vec3{0, 0, -1};
  sim->add_particles({thrown, witness});
  Kokkos::deep_copy(Kokkos::subview(sim->particles().fracture_energy, 0), 0.5);
  sim->add_fixed_wall(test::plate(Vec3{0, 0, 0}, Vec3{0, 0, 1}, Vec3{1, 0, 0}, 0.02), 1);
  for (std::size_t k = 0; k < sensor_heights.size(); ++k)
    sim->add_sensor("witness" + std::to_string(k), {{0, 0, sensor_heights[k]}, {0, 0, 1}, 0.0});
  sim->prepare();
  return sim;
}

/// The witness's (slot 1) height.
double witness_z(const Simulation& sim) { return head(sim.particles().position, 2)[1].z; }

}  // namespace

TEST_CASE("a sensor sees a crossing on the step a breakage shortens the timestep", "[feed]") {
  // First run: the step on which the particle breaks, the witness's heights before and after it
  // and the timestep of that step and of the next.
  auto probe = breakage_and_witness({});
  int step = 0;
  double z_before = 0, z_after = 0, dt_step = 0;
  for (; step < 5000 && probe->breakage_log().empty(); ++step) {
    z_before = witness_z(*probe);
    dt_step = probe->timestep();
    probe->step();
    z_after = witness_z(*probe);
  }
  REQUIRE(probe->breakage_log().size() == 1);
  const double dt_next = probe->timestep();
  INFO("broke on step " << step << "; timestep " << dt_step << " s, then " << dt_next << " s; witness from " << z_before
                        << " to " << z_after << " m");
  REQUIRE(dt_next < 0.9 * dt_step);
  // The witness moved its velocity times that step's timestep.
  REQUIRE(z_before - z_after == Approx(1.0 * dt_step).epsilon(1e-6));

  // Second run, the same but for two sensor planes that the witness crosses on that step: one
  // early in the step (above z_after + v dt_next, where x - v dt with the shortened timestep
  // would put it before the step), one late. Sensors change nothing in the run, so the step is
  // the same, and each plane must see the witness cross once, downwards.
  const double path = z_before - z_after, unseen = path * (1 - dt_next / dt_step);
  const std::vector<double> heights{z_before - 0.5 * unseen, z_after + 0.5 * (path - unseen)};
  auto sim = breakage_and_witness(heights);
  sim->step(step);
  REQUIRE(sim->breakage_log().size() == 1);
  REQUIRE(witness_z(*sim) == z_after);
  sim->step(10);  // the witness is below both planes from then on
  int down[2] = {0, 0}, up = 0;
  for (const CrossingRecord& c : sim->crossings()) {
    if (c.id != 1) continue;
    if (c.direction < 0)
      ++down[c.sensor];
    else
      ++up;
  }
  INFO("sensors at " << heights[0] << " and " << heights[1] << " m: crossings down " << down[0] << " and " << down[1]
                     << ", up " << up);
  CHECK(down[0] == 1);
  CHECK(down[1] == 1);
  CHECK(up == 0);
}

TEST_CASE("an inlet refuses a shape mix whose volumes are not its prototypes'", "[feed]") {
  // The blend's materials are drawn by volume_per_size3: a wrong value would feed them in the
  // wrong mass proportions without any other sign.
  const MaterialLibrary lib = feed_materials();
  Simulation sim(lib, SimulationSettings{});
  FeedPrototype polyhedron;
  polyhedron.polyhedron = generate_particle_shape(spec_particle_shape(1), 3);
  const double k = volume_per_size3(polyhedron);
  REQUIRE(k > 0);
  const FeedSizeDistribution sizes = FeedSizeDistribution::from_size_classes({{3 * mm, 4 * mm, 1.0}});
  const std::vector<BlendComponent> blend{{lib.materials[0].name, 0, lib.materials[0].props.density, 1.0}};
  Inlet right{"right", box_inlet({-0.05, -0.05, 0}, {0.05, 0.05, 0.1}), by_count(100, 10),
              FeedComposition(sizes, blend, {{"shape1", 0, k, 1.0}}), {polyhedron}, {}};
  CHECK_NOTHROW(sim.add_inlet(right));
  Inlet wrong{"wrong", box_inlet({-0.05, -0.05, 0}, {0.05, 0.05, 0.1}), by_count(100, 10),
              FeedComposition(sizes, blend, {{"shape1", 0, 1.01 * k, 1.0}}), {polyhedron}, {}};
  CHECK_THROWS_WITH(sim.add_inlet(wrong), Catch::Contains("volume_per_size3"));
}

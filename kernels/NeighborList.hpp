#pragma once
/// \file
/// \brief The broad phase: candidate particle-particle pairs and particle-triangle pairs as
/// neighbour lists behind one interface (numNeighbor(i), getNeighbor(i, n), getPair(i, n)),
/// and the Verlet-skin rule that says when to rebuild them.
///
/// Algorithm: a hierarchy of hashed uniform grids (kernels/BroadPhaseGrid.hpp). A particle's
/// search sphere has radius s = r + skin/2, so a pair is a candidate when |xi - xj| <= si + sj
/// (= ri + rj + skin). Level l has cells h0 * 2^l wide, h0 = 2 s_min; a sphere lives in the
/// finest level whose cells are at least 2 s wide, so a 25:1 size ratio gives 6 levels. Each
/// particle queries its own level (a half stencil: its cell and the later ones, at most 14 of
/// 27) and every coarser level, where the query box (s + largest s of that level) spans at most
/// 3 cells per axis. A cell holds O(1) spheres of its level at any packing, so a build costs
/// O(N * levels) whatever the mix of sizes, and memory is O(N): a hash table of 2N buckets rather
/// than a dense grid over the domain, so sparse or far-flung particles cost nothing. Each pair
/// is found once: by its finer particle; in one level by the one in the earlier cell; in one
/// cell by the lower index. The full list is that list merged with its transpose, rows sorted;
/// the half list is the upper part (j > i) of each full row.
///
/// Why a grid hierarchy rather than a linear BVH: a query is a fixed loop over at most 27 cells
/// per level, with no stack and no recursion; construction is count-scan-fill (no Morton sort,
/// no Karras pass); the cost per particle does not depend on tree quality. The price is hash
/// collisions, which a cell check per entry makes harmless (time, never duplicates), and a few
/// levels' worth of lookups per particle. A big particle never scans fine cells: pairs across
/// levels are always searched from the finer side.
///
/// Wall triangles get their own hierarchy (bounding sphere of the triangle's AABB, radius +
/// skin/2, same h0), and each particle-triangle pair is again found from its finer side (a
/// particle searches triangles of its level and coarser, a triangle searches particles of
/// strictly coarser levels), so neither a big triangle nor a big particle scans fine cells. A
/// candidate is kept when the triangle itself (exact point-triangle distance, tighter than its
/// AABB) comes within r + skin of the particle centre.
///
/// Determinism: the rows are sorted, so every list depends only on the input, not on the thread
/// count or on the order in which threads found the pairs.
///
/// Per-pair data and deterministic sums: a pair p is an entry of the half list (row i, j > i).
/// Compute the pair's force into a per-pair array f(p) in a loop over the half list; then each
/// particle sums its pairs in the fixed order of its full row:
///
///     const auto full = broad.particleFull();
///     for (int n = 0; n < full.numNeighbor(i); ++n) {
///       const int j = full.getNeighbor(i, n);  // ascending
///       const int p = full.getPair(i, n);      // index into the half list's pairs
///       force_i += (i < j ? 1.0 : -1.0) * f(p); // f(p) is the force on the row's particle
///     }
///
/// Particle-triangle pairs: the per-particle list (triangles ascending) is itself the pair
/// array; the triangle-side view lists, per triangle, the particles (ascending) and the pair
/// index, for deterministic per-wall sums.

#include <Kokkos_Core.hpp>

#include <string>

#include "core/ShapeView.hpp"
#include "core/Types.hpp"
#include "core/Vec3.hpp"
#include "kernels/BroadPhaseCrs.hpp"
#include "kernels/BroadPhaseGrid.hpp"

namespace oredem {

/// \brief A neighbour list in compressed-row form whose entries are the pairs themselves:
/// the pair of row i's n-th neighbour has index offsets(i) + n.
struct NeighborList {
  Kokkos::View<int*, MemorySpace> offsets;    ///< rows + 1
  Kokkos::View<int*, MemorySpace> neighbors;  ///< ascending within each row

  /// \brief Number of rows (particles), on host or device.
  KOKKOS_INLINE_FUNCTION int numRows() const { return offsets.extent(0) > 0 ? static_cast<int>(offsets.extent(0)) - 1 : 0; }
  /// \brief Number of pairs (entries), on host or device.
  KOKKOS_INLINE_FUNCTION int numPairs() const { return static_cast<int>(neighbors.extent(0)); }
  /// \brief Number of neighbours of row i.
  KOKKOS_INLINE_FUNCTION int numNeighbor(int i) const { return offsets(i + 1) - offsets(i); }
  /// \brief The n-th neighbour of row i (ascending in n).
  KOKKOS_INLINE_FUNCTION int getNeighbor(int i, int n) const { return neighbors(offsets(i) + n); }
  /// \brief The pair index (into per-pair arrays) of row i's n-th neighbour.
  KOKKOS_INLINE_FUNCTION int getPair(int i, int n) const { return offsets(i) + n; }
};

/// \brief A neighbour list whose entries refer to pairs stored elsewhere: the full
/// particle-particle list (pairs of the half list) or the triangle-side particle-triangle list.
struct PairIncidenceList {
  Kokkos::View<int*, MemorySpace> offsets;    ///< rows + 1
  Kokkos::View<int*, MemorySpace> neighbors;  ///< ascending within each row
  Kokkos::View<int*, MemorySpace> pairs;      ///< pair index of each entry

  /// \brief Number of rows, on host or device.
  KOKKOS_INLINE_FUNCTION int numRows() const { return offsets.extent(0) > 0 ? static_cast<int>(offsets.extent(0)) - 1 : 0; }
  /// \brief Number of entries, on host or device.
  KOKKOS_INLINE_FUNCTION int numEntries() const { return static_cast<int>(neighbors.extent(0)); }
  /// \brief Number of neighbours of row i.
  KOKKOS_INLINE_FUNCTION int numNeighbor(int i) const { return offsets(i + 1) - offsets(i); }
  /// \brief The n-th neighbour of row i (ascending in n).
  KOKKOS_INLINE_FUNCTION int getNeighbor(int i, int n) const { return neighbors(offsets(i) + n); }
  /// \brief The index of the pair (row i, its n-th neighbour) in the owning list.
  KOKKOS_INLINE_FUNCTION int getPair(int i, int n) const { return pairs(offsets(i) + n); }
};

/// \brief Squared distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision
/// Detection, 5.1.5); also right for degenerate triangles.
KOKKOS_INLINE_FUNCTION double squaredDistancePointTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm2(ap);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm2(bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return norm2(ap - v * ab);
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm2(cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return norm2(ap - w * ac);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return norm2(bp - w * (c - b));
  }
  const double denom = va + vb + vc;
  if (!(denom > 0)) {  // degenerate (collinear) triangle that fell through: nearest of its edges
    auto segment = [&p](const Vec3& s, const Vec3& e) {
      const Vec3 d = e - s;
      const double l2 = norm2(d);
      const double t = l2 > 0 ? math::min(1.0, math::max(0.0, dot(p - s, d) / l2)) : 0.0;
      return norm2(p - (s + t * d));
    };
    return math::min(segment(a, b), math::min(segment(b, c), segment(c, a)));
  }
  const double v = vb / denom, w = vc / denom;
  return norm2(ap - v * ab - w * ac);
}

namespace broadphase {

/// \brief Pairs (i, j) found once each from particle i: j in a coarser level, or j in i's level
/// in a later cell (half stencil), or in i's own cell with j > i.
struct ParticlePairSearch {
  GridHierarchy grid;
  Kokkos::View<const Vec3*, MemorySpace> x;
  Kokkos::View<const double*, MemorySpace> s;  ///< search radius r + skin/2, < 0 when dead

  template <class Emit>
  KOKKOS_INLINE_FUNCTION int operator()(int i, Emit& emit) const {
    const int a = grid.level(i);
    if (a < 0) return 0;
    const Vec3 xi = x(i);
    const double si = s(i);
    const long long own[3] = {grid.cell(i, 0), grid.cell(i, 1), grid.cell(i, 2)};
    auto visit = [&](int j, const Vec3& xj, double sj, bool same_cell) {
      if (same_cell && j <= i) return;
      if (norm2(xj - xi) <= math::square(si + sj)) emit(j);
    };
    int looked_at = grid.query(xi, si, a, visit, own);
    for (int l = a + 1; l < grid.num_levels; ++l) looked_at += grid.query(xi, si, l, visit);
    return looked_at;
  }
};

/// \brief Particle-triangle pairs found from particle i: triangles of i's level or coarser.
struct ParticleToTriangleSearch {
  GridHierarchy triangle_grid;
  IntView particle_level;  ///< levels of the particle hierarchy (same h0)
  Kokkos::View<const Vec3*, MemorySpace> x;
  Kokkos::View<const double*, MemorySpace> s;
  Kokkos::View<const Triangle*, MemorySpace> triangles;
  double skin = 0;

  template <class Emit>
  KOKKOS_INLINE_FUNCTION int operator()(int i, Emit& emit) const {
    const int a = particle_level(i);
    if (a < 0) return 0;
    const Vec3 xi = x(i);
    const double si = s(i);
    const double reach2 = math::square(si + 0.5 * skin);  // r + skin
    int looked_at = 0;
    for (int l = a; l < triangle_grid.num_levels; ++l) {
      auto visit = [&](int t, const Vec3&, double, bool) {
        const Triangle tri = triangles(t);
        if (squaredDistancePointTriangle(xi, tri.a, tri.b, tri.c) <= reach2) emit(t);
      };
      looked_at += triangle_grid.query(xi, si, l, visit);
    }
    return looked_at;
  }
};

/// \brief Particle-triangle pairs found from triangle t: particles of strictly coarser levels.
struct TriangleToParticleSearch {
  GridHierarchy particle_grid;
  IntView triangle_level;
  Kokkos::View<const Vec3*, MemorySpace> centre;  ///< triangle bounding-sphere centres
  Kokkos::View<const double*, MemorySpace> rho;   ///< their radii + skin/2
  Kokkos::View<const Triangle*, MemorySpace> triangles;
  double skin = 0;

  template <class Emit>
  KOKKOS_INLINE_FUNCTION int operator()(int t, Emit& emit) const {
    const int b = triangle_level(t);
    if (b < 0) return 0;
    const Vec3 c = centre(t);
    const double rt = rho(t);
    const Triangle tri = triangles(t);
    int looked_at = 0;
    for (int l = b + 1; l < particle_grid.num_levels; ++l) {
      auto visit = [&](int i, const Vec3& xi, double si, bool) {
        if (squaredDistancePointTriangle(xi, tri.a, tri.b, tri.c) <= math::square(si + 0.5 * skin)) emit(i);
      };
      looked_at += particle_grid.query(c, rt, l, visit);
    }
    return looked_at;
  }
};

}  // namespace broadphase

/// \brief What the last build did (for tests, benchmarks and logs).
struct BroadPhaseStats {
  long long particle_candidates = 0;  ///< grid entries looked at for particle-particle pairs
  long long triangle_candidates = 0;  ///< grid entries looked at for particle-triangle pairs
  int particle_levels = 0;            ///< levels of the particle hierarchy
  int triangle_levels = 0;            ///< levels of the triangle hierarchy
  int refills = 0;                    ///< searches that overflowed their capacity and ran again
  int alive = 0;                      ///< particles taking part
};

/// \brief Builds and holds the candidate lists; decides when they must be rebuilt.
///
/// A particle is dead (no pairs) when alive(i) == 0 (an empty alive View means all alive) or
/// radius(i) <= 0. Lists stay valid while no particle and no triangle vertex has moved more than
/// skin/2 since the build and neither the slots nor the radii have changed (needsRebuild).
class BroadPhase {
 public:
  using PositionView = Kokkos::View<const Vec3*, MemorySpace>;
  using RadiusView = Kokkos::View<const double*, MemorySpace>;
  using AliveView = Kokkos::View<const int*, MemorySpace>;
  using TriangleView = Kokkos::View<const Triangle*, MemorySpace>;

  /// \brief \p skin: extra distance in every candidate test; \p capacity_hint: expected
  /// candidates found per particle in one search (grown automatically by the refill path).
  explicit BroadPhase(double skin, int capacity_hint = 16)
      : skin_(skin), capacity_(capacity_hint), triangle_capacity_(capacity_hint) {}

  /// \brief Rebuilds both lists from the current state and records it as the reference state.
  void build(const PositionView& x, const RadiusView& radius, const AliveView& alive, const TriangleView& triangles);

  /// \brief True when the lists built last may miss a pair now (or nothing was built yet).
  bool needsRebuild(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                    const TriangleView& triangles) const;

  /// \brief Particle-particle pairs i < j, row i ascending; entry index = pair index.
  const NeighborList& particlePairs() const { return half_; }
  /// \brief Every particle's pairs (both sides), ascending neighbour, with the pair index.
  const PairIncidenceList& particleFull() const { return full_; }
  /// \brief Per particle, the triangles (ascending); entry index = particle-triangle pair index.
  const NeighborList& particleTriangles() const { return particle_triangles_; }
  /// \brief Per triangle, the particles (ascending) with the particle-triangle pair index.
  const PairIncidenceList& triangleParticles() const { return triangle_particles_; }

  /// \brief Statistics of the last build.
  const BroadPhaseStats& stats() const { return stats_; }
  /// \brief The current capacity hint of the particle-particle search (grows when a refill happens).
  int capacity() const { return capacity_; }
  /// \brief The current capacity hint of the two particle-triangle searches.
  int triangleCapacity() const { return triangle_capacity_; }
  /// \brief Replaces both capacity hints (a test sets 1 to force the refill paths).
  void setCapacity(int capacity) {
    capacity_ = capacity;
    triangle_capacity_ = capacity;
  }
  /// \brief The skin distance.
  double skin() const { return skin_; }

 private:
  double skin_;
  int capacity_;
  int triangle_capacity_;
  BroadPhaseStats stats_;
  NeighborList half_;
  PairIncidenceList full_;
  NeighborList particle_triangles_;
  PairIncidenceList triangle_particles_;
  // Reference state of the last build.
  bool built_ = false;
  Kokkos::View<Vec3*, MemorySpace> x_ref_;
  Kokkos::View<double*, MemorySpace> r_ref_;  ///< radius, or -1 for a dead slot
  Kokkos::View<Triangle*, MemorySpace> triangles_ref_;
};

namespace broadphase {

/// \brief Search radii r + skin/2 of the particles, -1 for dead slots.
inline Kokkos::View<double*, MemorySpace> searchRadii(const BroadPhase::RadiusView& radius, const BroadPhase::AliveView& alive,
                                                      double skin) {
  const int n = static_cast<int>(radius.extent(0));
  const bool has_alive = alive.extent(0) > 0;
  Kokkos::View<double*, MemorySpace> s(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::search_radius"), n);
  Kokkos::parallel_for(
      "oredem::broadphase::search_radii", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const bool live = radius(i) > 0 && (!has_alive || alive(i) != 0);
        s(i) = live ? radius(i) + 0.5 * skin : -1.0;
      });
  return s;
}

/// \brief Full list (merge of the pairs found once with their transpose, rows sorted), then the
/// half list as the upper part of each row, then each full entry's half-list pair index.
inline void halfAndFullLists(int n, const CrsRows& found, NeighborList& half, PairIncidenceList& full) {
  const CrsRows merged = mergeWithTranspose("oredem::broadphase::full_list", n, found, found);
  sortRows("oredem::broadphase::sort_full", merged);
  auto fo = merged.offsets;
  auto fn = merged.items;
  IntView lower(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::lower"), n);
  IntView upper(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::upper"), n);
  Kokkos::parallel_for(
      "oredem::broadphase::split_rows", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int m = lowerBound(fn.data(), fo(i), fo(i + 1), i) - fo(i);
        lower(i) = m;
        upper(i) = fo(i + 1) - fo(i) - m;
      });
  half.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::half_offsets"), n + 1);
  const int num_pairs = exclusiveScan("oredem::broadphase::half_scan", upper, half.offsets);
  half.neighbors = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::half_neighbors"), num_pairs);
  full.offsets = fo;
  full.neighbors = fn;
  full.pairs = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::full_pairs"), fn.extent(0));
  auto ho = half.offsets;
  auto hn = half.neighbors;
  auto fp = full.pairs;
  Kokkos::parallel_for(
      "oredem::broadphase::fill_half", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int begin = fo(i);
        const int m = lower(i);
        for (int k = begin + m; k < fo(i + 1); ++k) {
          const int p = ho(i) + (k - begin - m);
          hn(p) = fn(k);
          fp(k) = p;
        }
        for (int k = begin; k < begin + m; ++k) {
          const int j = fn(k);  // j < i: the pair sits in row j's upper part
          const int pos = lowerBound(fn.data(), fo(j), fo(j + 1), i);
          fp(k) = ho(j) + (pos - fo(j) - lower(j));
        }
      });
}

/// \brief The transpose of \p rows (num_cols rows), each entry carrying its entry index in
/// \p rows; rows ascending.
inline PairIncidenceList transposeWithPairs(const std::string& label, const NeighborList& rows, int num_cols) {
  Kokkos::Profiling::pushRegion(label);
  const int n = rows.numRows();
  auto ro = rows.offsets;
  auto rn = rows.neighbors;
  IntView counts(label + "::count", num_cols);
  Kokkos::parallel_for(
      label + "::count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        for (int k = ro(i); k < ro(i + 1); ++k) Kokkos::atomic_add(&counts(rn(k)), 1);
      });
  PairIncidenceList t;
  t.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::offsets"), num_cols + 1);
  const int total = exclusiveScan(label + "::scan", counts, t.offsets);
  t.neighbors = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::neighbors"), total);
  t.pairs = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::pairs"), total);
  auto to = t.offsets;
  auto tn = t.neighbors;
  auto tp = t.pairs;
  Kokkos::deep_copy(counts, 0);
  Kokkos::parallel_for(
      label + "::fill", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        for (int k = ro(i); k < ro(i + 1); ++k) {
          const int c = rn(k);
          tp(to(c) + Kokkos::atomic_fetch_add(&counts(c), 1)) = k;
        }
      });
  // Entry indices grow with the row, so sorting them orders each row by particle; the
  // particle is then the row of the entry.
  Kokkos::parallel_for(
      label + "::sort", Policy(0, num_cols), KOKKOS_LAMBDA(const int c) {
        const int begin = to(c), end = to(c + 1);
        sortAscending(tp.data() + begin, end - begin);
        for (int k = begin; k < end; ++k) tn(k) = lowerBound(ro.data(), 0, n + 1, tp(k) + 1) - 1;
      });
  Kokkos::Profiling::popRegion();
  return t;
}

}  // namespace broadphase

inline void BroadPhase::build(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                              const TriangleView& triangles) {
  using namespace broadphase;
  Kokkos::Profiling::pushRegion("oredem::broadphase::build");
  const int n = static_cast<int>(x.extent(0));
  const int nt = static_cast<int>(triangles.extent(0));
  const double skin = skin_;
  stats_ = BroadPhaseStats{};

  const Kokkos::View<double*, MemorySpace> s = searchRadii(radius, alive, skin);
  double s_min = 0;
  int alive_count = 0;
  Kokkos::parallel_reduce(
      "oredem::broadphase::smallest_radius", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& m) {
        if (s(i) > 0) m = math::min(m, s(i));
      },
      Kokkos::Min<double>(s_min));
  Kokkos::parallel_reduce(
      "oredem::broadphase::alive", Policy(0, n), KOKKOS_LAMBDA(const int i, int& c) { c += s(i) > 0 ? 1 : 0; }, alive_count);
  stats_.alive = alive_count;
  const double h0 = alive_count > 0 ? 2.0 * s_min : 1.0;

  // Particle-particle.
  const GridHierarchy grid = buildGridHierarchy("oredem::broadphase::particle_grid", x, s, h0);
  stats_.particle_levels = grid.num_levels;
  SearchReport pp;
  const CrsRows found = searchRows("oredem::broadphase::particle_pairs", n, ParticlePairSearch{grid, x, s}, capacity_, pp);
  halfAndFullLists(n, found, half_, full_);
  stats_.particle_candidates = pp.tests;
  stats_.refills += pp.refilled ? 1 : 0;

  // Particle-triangle: bounding spheres of the triangles' boxes, grown by skin/2.
  Kokkos::View<Vec3*, MemorySpace> centre(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangle_centre"), nt);
  Kokkos::View<double*, MemorySpace> rho(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangle_radius"), nt);
  Kokkos::parallel_for(
      "oredem::broadphase::triangle_spheres", Policy(0, nt), KOKKOS_LAMBDA(const int t) {
        const Triangle tri = triangles(t);
        const Vec3 lo{math::min(tri.a.x, math::min(tri.b.x, tri.c.x)), math::min(tri.a.y, math::min(tri.b.y, tri.c.y)),
                      math::min(tri.a.z, math::min(tri.b.z, tri.c.z))};
        const Vec3 hi{math::max(tri.a.x, math::max(tri.b.x, tri.c.x)), math::max(tri.a.y, math::max(tri.b.y, tri.c.y)),
                      math::max(tri.a.z, math::max(tri.b.z, tri.c.z))};
        centre(t) = 0.5 * (lo + hi);
        rho(t) = 0.5 * norm(hi - lo) + 0.5 * skin;
      });
  const GridHierarchy tgrid = buildGridHierarchy("oredem::broadphase::triangle_grid", centre, rho, h0);
  stats_.triangle_levels = tgrid.num_levels;
  SearchReport pt;
  const CrsRows from_particles = searchRows("oredem::broadphase::particle_triangles", n,
                                            ParticleToTriangleSearch{tgrid, grid.level, x, s, triangles, skin}, triangle_capacity_, pt);
  const CrsRows from_triangles =
      searchRows("oredem::broadphase::triangle_particles", nt,
                 TriangleToParticleSearch{grid, tgrid.level, centre, rho, triangles, skin}, triangle_capacity_, pt);
  const CrsRows merged = mergeWithTranspose("oredem::broadphase::particle_triangle_list", n, from_particles, from_triangles);
  sortRows("oredem::broadphase::sort_particle_triangles", merged);
  particle_triangles_.offsets = merged.offsets;
  particle_triangles_.neighbors = merged.items;
  triangle_particles_ = transposeWithPairs("oredem::broadphase::triangle_side", particle_triangles_, nt);
  stats_.triangle_candidates = pt.tests;
  stats_.refills += pt.refilled ? 1 : 0;

  // Reference state for needsRebuild.
  x_ref_ = Kokkos::View<Vec3*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::x_ref"), n);
  Kokkos::deep_copy(x_ref_, x);
  r_ref_ = Kokkos::View<double*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::r_ref"), n);
  auto r_ref = r_ref_;
  Kokkos::parallel_for(
      "oredem::broadphase::reference_radii", Policy(0, n), KOKKOS_LAMBDA(const int i) { r_ref(i) = s(i) > 0 ? radius(i) : -1.0; });
  triangles_ref_ = Kokkos::View<Triangle*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangles_ref"), nt);
  Kokkos::deep_copy(triangles_ref_, triangles);
  built_ = true;
  Kokkos::Profiling::popRegion();
}

inline bool BroadPhase::needsRebuild(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                                     const TriangleView& triangles) const {
  const int n = static_cast<int>(x.extent(0));
  const int nt = static_cast<int>(triangles.extent(0));
  if (!built_ || n != static_cast<int>(x_ref_.extent(0)) || static_cast<int>(radius.extent(0)) != n ||
      nt != static_cast<int>(triangles_ref_.extent(0)))
    return true;
  Kokkos::Profiling::pushRegion("oredem::broadphase::needs_rebuild");
  const bool has_alive = alive.extent(0) > 0;
  const auto x_ref = x_ref_;
  const auto r_ref = r_ref_;
  const auto t_ref = triangles_ref_;
  // A changed slot or radius counts as an infinite displacement: one Max reduction says all.
  constexpr double changed = 1e300;
  double moved2 = 0;
  Kokkos::parallel_reduce(
      "oredem::broadphase::particle_displacement", broadphase::Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& m) {
        const bool live = radius(i) > 0 && (!has_alive || alive(i) != 0);
        const double r = live ? radius(i) : -1.0;
        if (r != r_ref(i)) {
          m = changed;
        } else if (live) {
          m = math::max(m, norm2(x(i) - x_ref(i)));
        }
      },
      Kokkos::Max<double>(moved2));
  double wall2 = 0;
  Kokkos::parallel_reduce(
      "oredem::broadphase::wall_displacement", broadphase::Policy(0, nt),
      KOKKOS_LAMBDA(const int t, double& m) {
        const Triangle a = triangles(t), b = t_ref(t);
        m = math::max(m, math::max(norm2(a.a - b.a), math::max(norm2(a.b - b.b), norm2(a.c - b.c))));
      },
      Kokkos::Max<double>(wall2));
  Kokkos::Profiling::popRegion();
  const double half_skin2 = math::square(0.5 * skin_);
  return !(moved2 <= half_skin2) || !(wall2 <= half_skin2);
}

}  // namespace oredem

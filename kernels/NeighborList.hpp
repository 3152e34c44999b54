#pragma once
/// \file
/// \brief The broad phase: candidate particle-particle pairs and particle-triangle pairs as
/// neighbour lists behind one interface (num_neighbors(i), neighbor(i, n), pair_index(i, n)),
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
/// Patching (BroadPhase::patch): when a few slots change between builds (broken particles
/// removed, their fragments inserted, slots recycled), the lists are brought up to date without
/// a rebuild. Entries involving a changed slot are dropped; each changed slot that holds a
/// particle now gets its reference x_ref = its current position and r_ref = its radius, and its
/// pairs are searched with the build's own predicates on the reference state: against the
/// untouched particles through the stored particle grid (every level, at the reference positions
/// it was built over; entries of changed slots skipped), against the slots patched in since the
/// last build by brute force (they are not in the grid), against the triangles through the
/// stored triangle grid (reference triangles). The result is the list a build would make over
/// the reference state, pair for pair, in the same sorted layout, so every invariant above holds.
///
/// Margin: none beyond the skin. needs_rebuild() asks, before every use of the lists, that every
/// particle (a patched-in one included, from the position it was patched in at) and every
/// triangle vertex be within skin/2 of its reference. Two bounding spheres touching at time t,
/// |x_i(t) - x_j(t)| <= r_i + r_j, then had |x_ref_i - x_ref_j| <= r_i + r_j + skin, which is
/// exactly the candidate test on the reference state; for a triangle, moving each vertex by at
/// most skin/2 moves the point-triangle distance by at most skin/2, so dist(x_ref_i, T_ref) <=
/// r_i + skin. The enlarged radius r_f + r_j + skin + 2 d_max of a search against *current*
/// positions is not needed because the search is made against the references, whatever the
/// particles' displacements d <= skin/2 at the time of the patch. A patch is refused (build
/// instead) when a rebuild is due anyway, when a slot not declared changed has a new radius, when
/// triangles were added, when more than max(1024, N/8) slots were patched in since the build,
/// or when the grid queries of the new particles (a big one scans many fine cells) would cost
/// more than about 32 cells per particle and triangle.
///
/// Determinism: the rows are sorted, so every list depends only on the input, not on the thread
/// count or on the order in which threads found the pairs.
///
/// Per-pair data and deterministic sums: a pair p is an entry of the half list (row i, j > i).
/// Compute the pair's force into a per-pair array f(p) in a loop over the half list; then each
/// particle sums its pairs in the fixed order of its full row:
///
///     const auto full = broad.particle_full();
///     for (int n = 0; n < full.num_neighbors(i); ++n) {
///       const int j = full.neighbor(i, n);  // ascending
///       const int p = full.pair_index(i, n);      // index into the half list's pairs
///       force_i += (i < j ? 1.0 : -1.0) * f(p); // f(p) is the force on the row's particle
///     }
///
/// Particle-triangle pairs: the per-particle list (triangles ascending) is itself the pair
/// array; the triangle-side view lists, per triangle, the particles (ascending) and the pair
/// index, for deterministic per-wall sums.

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "core/DeviceCopy.hpp"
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
  KOKKOS_INLINE_FUNCTION int num_rows() const { return offsets.extent(0) > 0 ? static_cast<int>(offsets.extent(0)) - 1 : 0; }
  /// \brief Number of pairs (entries), on host or device.
  KOKKOS_INLINE_FUNCTION int num_pairs() const { return static_cast<int>(neighbors.extent(0)); }
  /// \brief Number of neighbours of row i.
  KOKKOS_INLINE_FUNCTION int num_neighbors(int i) const { return offsets(i + 1) - offsets(i); }
  /// \brief The n-th neighbour of row i (ascending in n).
  KOKKOS_INLINE_FUNCTION int neighbor(int i, int n) const { return neighbors(offsets(i) + n); }
  /// \brief The pair index (into per-pair arrays) of row i's n-th neighbour.
  KOKKOS_INLINE_FUNCTION int pair_index(int i, int n) const { return offsets(i) + n; }
};

/// \brief A neighbour list whose entries refer to pairs stored elsewhere: the full
/// particle-particle list (pairs of the half list) or the triangle-side particle-triangle list.
struct PairIncidenceList {
  Kokkos::View<int*, MemorySpace> offsets;    ///< rows + 1
  Kokkos::View<int*, MemorySpace> neighbors;  ///< ascending within each row
  Kokkos::View<int*, MemorySpace> pairs;      ///< pair index of each entry

  /// \brief Number of rows, on host or device.
  KOKKOS_INLINE_FUNCTION int num_rows() const { return offsets.extent(0) > 0 ? static_cast<int>(offsets.extent(0)) - 1 : 0; }
  /// \brief Number of entries, on host or device.
  KOKKOS_INLINE_FUNCTION int num_entries() const { return static_cast<int>(neighbors.extent(0)); }
  /// \brief Number of neighbours of row i.
  KOKKOS_INLINE_FUNCTION int num_neighbors(int i) const { return offsets(i + 1) - offsets(i); }
  /// \brief The n-th neighbour of row i (ascending in n).
  KOKKOS_INLINE_FUNCTION int neighbor(int i, int n) const { return neighbors(offsets(i) + n); }
  /// \brief The index of the pair (row i, its n-th neighbour) in the owning list.
  KOKKOS_INLINE_FUNCTION int pair_index(int i, int n) const { return pairs(offsets(i) + n); }
};

/// \brief Squared distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision
/// Detection, 5.1.5); also right for degenerate triangles.
KOKKOS_INLINE_FUNCTION double squared_distance_point_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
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
        if (squared_distance_point_triangle(xi, tri.a, tri.b, tri.c) <= reach2) emit(t);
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
        if (squared_distance_point_triangle(xi, tri.a, tri.b, tri.c) <= math::square(si + 0.5 * skin)) emit(i);
      };
      looked_at += particle_grid.query(c, rt, l, visit);
    }
    return looked_at;
  }
};

/// \brief Both sides' neighbours of a slot a patch inserts (BroadPhase::patch), with the
/// predicate of ParticlePairSearch on the reference state: the particles of the stored grid
/// whose entry is still their reference (every level, the query's own included, so no half
/// stencil), then, by brute force, the slots patched in since the last build (this patch's
/// among them; they are not in the grid).
struct PatchPairSearch {
  GridHierarchy grid;
  IntView grid_valid;  ///< per slot: 1 while its grid entry is its reference
  Kokkos::View<const Vec3*, MemorySpace> x_ref;
  Kokkos::View<const double*, MemorySpace> r_ref;
  IntView rows;      ///< the slot of each row
  IntView inserted;  ///< live slots patched in since the last build, ascending
  double skin = 0;

  template <class Emit>
  KOKKOS_INLINE_FUNCTION int operator()(int k, Emit& emit) const {
    const int f = rows(k);
    const Vec3 xf = x_ref(f);
    const double sf = r_ref(f) + 0.5 * skin;
    auto visit = [&](int j, const Vec3& xj, double sj, bool) {
      if (grid_valid(j) != 0 && norm2(xj - xf) <= math::square(sf + sj)) emit(j);
    };
    int looked_at = 0;
    for (int l = 0; l < grid.num_levels; ++l) looked_at += grid.query(xf, sf, l, visit);
    const int m = static_cast<int>(inserted.extent(0));
    for (int e = 0; e < m; ++e) {
      const int j = inserted(e);
      if (j == f) continue;
      ++looked_at;
      const double sj = r_ref(j) + 0.5 * skin;
      if (norm2(x_ref(j) - xf) <= math::square(sf + sj)) emit(j);
    }
    return looked_at;
  }
};

/// \brief The triangles of a slot a patch inserts: every level of the stored triangle grid,
/// with the predicate of ParticleToTriangleSearch on the reference triangles.
struct PatchTriangleSearch {
  GridHierarchy triangle_grid;
  Kokkos::View<const Vec3*, MemorySpace> x_ref;
  Kokkos::View<const double*, MemorySpace> r_ref;
  IntView rows;
  Kokkos::View<const Triangle*, MemorySpace> triangles;  ///< as at the last build
  double skin = 0;

  template <class Emit>
  KOKKOS_INLINE_FUNCTION int operator()(int k, Emit& emit) const {
    const int f = rows(k);
    const Vec3 xf = x_ref(f);
    const double sf = r_ref(f) + 0.5 * skin;
    const double reach2 = math::square(sf + 0.5 * skin);  // r + skin
    auto visit = [&](int t, const Vec3&, double, bool) {
      const Triangle tri = triangles(t);
      if (squared_distance_point_triangle(xf, tri.a, tri.b, tri.c) <= reach2) emit(t);
    };
    int looked_at = 0;
    for (int l = 0; l < triangle_grid.num_levels; ++l) looked_at += triangle_grid.query(xf, sf, l, visit);
    return looked_at;
  }
};

/// \brief Largest squared displacement of any vertex of \p now from \p ref (same length).
inline double max_vertex_displacement2(const Kokkos::View<const Triangle*, MemorySpace>& now,
                                     const Kokkos::View<const Triangle*, MemorySpace>& ref) {
  double wall2 = 0;
  Kokkos::parallel_reduce(
      "oredem::broadphase::wall_displacement", Policy(0, static_cast<int>(now.extent(0))),
      KOKKOS_LAMBDA(const int t, double& m) {
        const Triangle a = now(t), b = ref(t);
        m = math::max(m, math::max(norm2(a.a - b.a), math::max(norm2(a.b - b.b), norm2(a.c - b.c))));
      },
      Kokkos::Max<double>(wall2));
  return wall2;
}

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
/// skin/2 since the build and neither the slots nor the radii have changed (needs_rebuild); a
/// patch (see "Patching" above) makes them valid again after declared slot changes.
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

  /// \brief Brings the lists up to date after the particles in \p changed_slots were removed,
  /// inserted or replaced (a slot may be in use beyond the last build's), without a rebuild:
  /// the lists become those a build over the reference state would make, the changed slots'
  /// references being their current positions and radii (see "Patching" above). Returns false,
  /// and changes nothing, when a patch cannot be made or is not worth it (nothing built yet;
  /// triangles added; a rebuild due anyway; an undeclared change; too many slots patched in
  /// since the last build; queries dearer than a build): call build() then.
  bool patch(const PositionView& x, const RadiusView& radius, const AliveView& alive, const TriangleView& triangles,
             const std::vector<int>& changed_slots);

  /// \brief True when the lists built last may miss a pair now (or nothing was built yet).
  bool needs_rebuild(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                    const TriangleView& triangles) const;

  /// \brief needs_rebuild's test of what the host knows without reading the device: true when
  /// nothing was built or the numbers of slots or triangles differ from the lists'.
  bool shape_changed(const PositionView& x, const RadiusView& radius, const TriangleView& triangles) const;

  /// \brief needs_rebuild's displacement test left on the device: \p out() becomes the largest
  /// squared displacement since the reference of a live particle or a triangle vertex (1e300 for
  /// a slot whose radius changed), and the host reads nothing. The lists may miss a pair once it
  /// exceeds (skin/2)^2. Call only when shape_changed() is false.
  void displacement2(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                     const TriangleView& triangles, const Kokkos::View<double, MemorySpace>& out) const;

  /// \brief Particle-particle pairs i < j, row i ascending; entry index = pair index.
  const NeighborList& particle_pairs() const { return half_; }
  /// \brief Every particle's pairs (both sides), ascending neighbour, with the pair index.
  const PairIncidenceList& particle_full() const { return full_; }
  /// \brief Per particle, the triangles (ascending); entry index = particle-triangle pair index.
  const NeighborList& particle_triangles() const { return particle_triangles_; }
  /// \brief Per triangle, the particles (ascending) with the particle-triangle pair index.
  const PairIncidenceList& triangle_particles() const { return triangle_particles_; }

  /// \brief Statistics of the last build.
  const BroadPhaseStats& stats() const { return stats_; }
  /// \brief The current capacity hint of the particle-particle search (grows when a refill happens).
  int capacity() const { return capacity_; }
  /// \brief The current capacity hint of the two particle-triangle searches.
  int triangle_capacity() const { return triangle_capacity_; }
  /// \brief Replaces both capacity hints (a test sets 1 to force the refill paths).
  void set_capacity(int capacity) {
    capacity_ = capacity;
    triangle_capacity_ = capacity;
  }
  /// \brief The skin distance.
  double skin() const { return skin_; }
  /// \brief Changes the skin; the lists must be built again before they are used (or patched).
  void set_skin(double skin) {
    skin_ = skin;
    built_ = false;
  }
  /// \brief Patches made since the last build.
  int patches_since_build() const { return patches_since_build_; }
  /// \brief Live slots patched in since the last build (they are not in the stored grid).
  int inserted_since_build() const { return static_cast<int>(inserted_.size()); }
  /// \brief After a patch, per row of the particle-pair lists: 1 where the row's entries are
  /// exactly those before the patch (so its pairs are the old ones, in the old order); empty
  /// after a build. rows_kept_triangles(): the same for the particle-triangle list.
  const Kokkos::View<int*, MemorySpace>& rows_kept_pairs() const { return kept_pairs_; }
  const Kokkos::View<int*, MemorySpace>& rows_kept_triangles() const { return kept_triangles_; }

 private:
  double skin_;
  int capacity_;
  int triangle_capacity_;
  BroadPhaseStats stats_;
  NeighborList half_;
  PairIncidenceList full_;
  NeighborList particle_triangles_;
  PairIncidenceList triangle_particles_;
  Kokkos::View<int*, MemorySpace> kept_pairs_, kept_triangles_;  ///< see rows_kept_pairs()
  // Reference state of the last build.
  bool built_ = false;
  Kokkos::View<Vec3*, MemorySpace> x_ref_;
  Kokkos::View<double*, MemorySpace> r_ref_;  ///< radius, or -1 for a dead slot
  Kokkos::View<Triangle*, MemorySpace> triangles_ref_;
  // What a patch needs of the last build: its grids (over the reference state) and, per slot,
  // whether the particle grid's entry is still the slot's reference; the slots patched in since.
  broadphase::GridHierarchy grid_, triangle_grid_;
  Kokkos::View<int*, MemorySpace> grid_valid_;
  std::vector<int> inserted_;  ///< live slots patched in since the last build, ascending
  int patches_since_build_ = 0;
};

namespace broadphase {

/// \brief Search radii r + skin/2 of the particles, -1 for dead slots.
inline Kokkos::View<double*, MemorySpace> search_radii(const BroadPhase::RadiusView& radius, const BroadPhase::AliveView& alive,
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

/// \brief What a patch knows of the lists it replaces: the old full and half lists, and per
/// row whether its full entries are exactly the old row's (`same`, 0 or 1). A lower entry (i, j)
/// of two such rows takes its pair index from the old list (the position of i in row j's upper
/// part is unchanged) instead of a binary search in row j.
struct PreviousLists {
  PairIncidenceList full;
  NeighborList half;
  IntView same;
};

/// \brief From the full list \p merged (both sides of every pair, rows sorted ascending): the
/// half list as the upper part of each row, then each full entry's half-list pair index
/// (\p previous: optional, see PreviousLists).
inline void half_list_of_full(int n, const CrsRows& merged, NeighborList& half, PairIncidenceList& full,
                           const PreviousLists& previous = PreviousLists{}) {
  auto fo = merged.offsets;
  auto fn = merged.items;
  IntView lower(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::lower"), n);
  IntView upper(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::upper"), n);
  Kokkos::parallel_for(
      "oredem::broadphase::split_rows", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int m = first_not_less(fn.data(), fo(i), fo(i + 1), i) - fo(i);
        lower(i) = m;
        upper(i) = fo(i + 1) - fo(i) - m;
      });
  half.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::half_offsets"), n + 1);
  const int num_pairs = exclusive_scan("oredem::broadphase::half_scan", upper, half.offsets);
  half.neighbors = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::half_neighbors"), num_pairs);
  full.offsets = fo;
  full.neighbors = fn;
  full.pairs = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::full_pairs"), fn.extent(0));
  auto ho = half.offsets;
  auto hn = half.neighbors;
  auto fp = full.pairs;
  const bool has_previous = previous.same.extent(0) > 0;
  const auto same = previous.same;
  const auto old_fo = previous.full.offsets;
  const auto old_fp = previous.full.pairs;
  const auto old_ho = previous.half.offsets;
  Kokkos::parallel_for(
      "oredem::broadphase::fill_half", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int begin = fo(i);
        const int m = lower(i);
        for (int k = begin + m; k < fo(i + 1); ++k) {
          const int p = ho(i) + (k - begin - m);
          hn(p) = fn(k);
          fp(k) = p;
        }
        const bool same_i = has_previous && same(i);
        for (int k = begin; k < begin + m; ++k) {
          const int j = fn(k);  // j < i: the pair sits in row j's upper part
          if (same_i && same(j)) {
            fp(k) = ho(j) + (old_fp(old_fo(i) + (k - begin)) - old_ho(j));
            continue;
          }
          const int pos = first_not_less(fn.data(), fo(j), fo(j + 1), i);
          fp(k) = ho(j) + (pos - fo(j) - lower(j));
        }
      });
}

/// \brief Full list (merge of the pairs found once with their transpose, rows sorted), then the
/// half list as the upper part of each row, then each full entry's half-list pair index.
inline void half_and_full_lists(int n, const CrsRows& found, NeighborList& half, PairIncidenceList& full) {
  const CrsRows merged = merge_with_transpose("oredem::broadphase::full_list", n, found, found);
  sort_rows("oredem::broadphase::sort_full", merged);
  half_list_of_full(n, merged, half, full);
}

/// \brief The transpose of \p rows (num_cols rows), each entry carrying its entry index in
/// \p rows; rows ascending.
inline PairIncidenceList transpose_with_pairs(const std::string& label, const NeighborList& rows, int num_cols) {
  Kokkos::Profiling::pushRegion(label);
  const int n = rows.num_rows();
  auto ro = rows.offsets;
  auto rn = rows.neighbors;
  IntView counts(label + "::count", num_cols);
  Kokkos::parallel_for(
      label + "::count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        for (int k = ro(i); k < ro(i + 1); ++k) Kokkos::atomic_add(&counts(rn(k)), 1);
      });
  PairIncidenceList t;
  t.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::offsets"), num_cols + 1);
  const int total = exclusive_scan(label + "::scan", counts, t.offsets);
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
        sort_ascending(tp.data() + begin, end - begin);
        for (int k = begin; k < end; ++k) tn(k) = first_not_less(ro.data(), 0, n + 1, tp(k) + 1) - 1;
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

  const Kokkos::View<double*, MemorySpace> s = search_radii(radius, alive, skin);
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
  const GridHierarchy grid = build_grid_hierarchy("oredem::broadphase::particle_grid", x, s, h0);
  stats_.particle_levels = grid.num_levels;
  SearchReport pp;
  const CrsRows found = search_rows("oredem::broadphase::particle_pairs", n, ParticlePairSearch{grid, x, s}, capacity_, pp);
  half_and_full_lists(n, found, half_, full_);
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
  const GridHierarchy tgrid = build_grid_hierarchy("oredem::broadphase::triangle_grid", centre, rho, h0);
  stats_.triangle_levels = tgrid.num_levels;
  SearchReport pt;
  const CrsRows from_particles = search_rows("oredem::broadphase::particle_triangles", n,
                                            ParticleToTriangleSearch{tgrid, grid.level, x, s, triangles, skin}, triangle_capacity_, pt);
  const CrsRows from_triangles =
      search_rows("oredem::broadphase::triangle_particles", nt,
                 TriangleToParticleSearch{grid, tgrid.level, centre, rho, triangles, skin}, triangle_capacity_, pt);
  const CrsRows merged = merge_with_transpose("oredem::broadphase::particle_triangle_list", n, from_particles, from_triangles);
  sort_rows("oredem::broadphase::sort_particle_triangles", merged);
  particle_triangles_.offsets = merged.offsets;
  particle_triangles_.neighbors = merged.items;
  triangle_particles_ = transpose_with_pairs("oredem::broadphase::triangle_side", particle_triangles_, nt);
  stats_.triangle_candidates = pt.tests;
  stats_.refills += pt.refilled ? 1 : 0;

  // Reference state for needs_rebuild, and what a patch needs.
  grid_ = grid;
  triangle_grid_ = tgrid;
  grid_valid_ = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::grid_valid"), n);
  {
    auto grid_valid = grid_valid_;
    Kokkos::parallel_for(
        "oredem::broadphase::grid_valid", Policy(0, n), KOKKOS_LAMBDA(const int i) { grid_valid(i) = s(i) > 0 ? 1 : 0; });
  }
  inserted_.clear();
  patches_since_build_ = 0;
  x_ref_ = Kokkos::View<Vec3*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::x_ref"), n);
  Kokkos::deep_copy(x_ref_, x);
  r_ref_ = Kokkos::View<double*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::r_ref"), n);
  auto r_ref = r_ref_;
  Kokkos::parallel_for(
      "oredem::broadphase::reference_radii", Policy(0, n), KOKKOS_LAMBDA(const int i) { r_ref(i) = s(i) > 0 ? radius(i) : -1.0; });
  triangles_ref_ = Kokkos::View<Triangle*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangles_ref"), nt);
  Kokkos::deep_copy(triangles_ref_, triangles);
  kept_pairs_ = Kokkos::View<int*, MemorySpace>();
  kept_triangles_ = Kokkos::View<int*, MemorySpace>();
  built_ = true;
  Kokkos::Profiling::popRegion();
}

inline bool BroadPhase::shape_changed(const PositionView& x, const RadiusView& radius, const TriangleView& triangles) const {
  const int n = static_cast<int>(x.extent(0));
  return !built_ || n != static_cast<int>(x_ref_.extent(0)) || static_cast<int>(radius.extent(0)) != n ||
         static_cast<int>(triangles.extent(0)) != static_cast<int>(triangles_ref_.extent(0));
}

inline void BroadPhase::displacement2(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                                      const TriangleView& triangles, const Kokkos::View<double, MemorySpace>& out) const {
  const int n = static_cast<int>(x.extent(0));
  const int nt = static_cast<int>(triangles.extent(0));
  const bool has_alive = alive.extent(0) > 0;
  const auto x_ref = x_ref_;
  const auto r_ref = r_ref_;
  const auto t_ref = triangles_ref_;
  // One pass over the particles, then the triangles: needs_rebuild's two reductions in one.
  Kokkos::parallel_reduce(
      "oredem::broadphase::guard_displacement", broadphase::Policy(0, n + nt),
      KOKKOS_LAMBDA(const int k, double& m) {
        if (k < n) {
          const bool live = radius(k) > 0 && (!has_alive || alive(k) != 0);
          const double r = live ? radius(k) : -1.0;
          if (r != r_ref(k)) {
            m = 1e300;
          } else if (live) {
            m = math::max(m, norm2(x(k) - x_ref(k)));
          }
          return;
        }
        const Triangle a = triangles(k - n), b = t_ref(k - n);
        m = math::max(m, math::max(norm2(a.a - b.a), math::max(norm2(a.b - b.b), norm2(a.c - b.c))));
      },
      Kokkos::Max<double, MemorySpace>(out));
}

inline bool BroadPhase::needs_rebuild(const PositionView& x, const RadiusView& radius, const AliveView& alive,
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
  const double wall2 = broadphase::max_vertex_displacement2(triangles, t_ref);
  Kokkos::Profiling::popRegion();
  const double half_skin2 = math::square(0.5 * skin_);
  return !(moved2 <= half_skin2) || !(wall2 <= half_skin2);
}


inline bool BroadPhase::patch(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                              const TriangleView& triangles, const std::vector<int>& changed_slots) {
  using namespace broadphase;
  const int n = static_cast<int>(x.extent(0));
  const int n_ref = static_cast<int>(x_ref_.extent(0));
  const int nt = static_cast<int>(triangles.extent(0));
  if (!built_ || n < n_ref || static_cast<int>(radius.extent(0)) != n || nt != static_cast<int>(triangles_ref_.extent(0)))
    return false;
  Kokkos::Profiling::pushRegion("oredem::broadphase::patch");
  struct PopRegion {
    ~PopRegion() { Kokkos::Profiling::popRegion(); }
  } pop_region;
  const double skin = skin_;
  const bool has_alive = alive.extent(0) > 0;

  // The changed slots (sorted, unique) as a mask, and which of them hold a particle now.
  std::vector<int> slots;
  for (int c : changed_slots)
    if (c >= 0 && c < n) slots.push_back(c);
  std::sort(slots.begin(), slots.end());
  slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
  const int m = static_cast<int>(slots.size());
  const IntView d_slots = to_device("oredem::broadphase::patch_slots", slots);
  IntView changed("oredem::broadphase::patch_changed", n);
  IntView live_now(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_live"), m);
  Kokkos::parallel_for(
      "oredem::broadphase::patch_mark", Policy(0, m), KOKKOS_LAMBDA(const int k) {
        const int i = d_slots(k);
        changed(i) = 1;
        live_now(k) = radius(i) > 0 && (!has_alive || alive(i) != 0) ? 1 : 0;
      });

  // Every other slot must be as needs_rebuild() wants it (same radius, within skin/2 of its
  // reference), and so must the walls: otherwise the next step rebuilds anyway (or a change
  // was not declared), so build now.
  {
    constexpr double undeclared = 1e300;
    const auto x_ref = x_ref_;
    const auto r_ref = r_ref_;
    double moved2 = 0;
    Kokkos::parallel_reduce(
        "oredem::broadphase::patch_untouched", Policy(0, n),
        KOKKOS_LAMBDA(const int i, double& d) {
          if (changed(i)) return;
          const bool live = radius(i) > 0 && (!has_alive || alive(i) != 0);
          const double r = live ? radius(i) : -1.0;
          const double rr = i < n_ref ? r_ref(i) : -1.0;
          if (r != rr) {
            d = undeclared;
          } else if (live) {
            d = math::max(d, norm2(x(i) - x_ref(i)));
          }
        },
        Kokkos::Max<double>(moved2));
    const double wall2 = max_vertex_displacement2(triangles, triangles_ref_);
    const double half_skin2 = math::square(0.5 * skin);
    if (!(moved2 <= half_skin2) || !(wall2 <= half_skin2)) return false;
  }

  // The new particles (rows of this patch) and the slots patched in since the last build once
  // this patch is made; past a limit, the brute force among them costs more than a build.
  auto h_live = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), live_now);
  std::vector<int> fresh;
  for (int k = 0; k < m; ++k)
    if (h_live(k)) fresh.push_back(slots[k]);
  std::vector<int> inserted;
  for (int j : inserted_)
    if (!std::binary_search(slots.begin(), slots.end(), j)) inserted.push_back(j);
  inserted.insert(inserted.end(), fresh.begin(), fresh.end());
  std::sort(inserted.begin(), inserted.end());
  if (static_cast<int>(inserted.size()) > std::max(1024, stats_.alive / 8)) return false;
  const int k_rows = static_cast<int>(fresh.size());
  const IntView rows = to_device("oredem::broadphase::patch_rows", fresh);

  // Cost of the grid queries in cells (a big new particle scans many fine cells): less than a
  // build's own queries (up to 27 cells in each of its levels per particle and triangle).
  {
    const GridHierarchy grid = grid_, tgrid = triangle_grid_;
    double cells = 0;
    Kokkos::parallel_reduce(
        "oredem::broadphase::patch_cost", Policy(0, k_rows),
        KOKKOS_LAMBDA(const int k, double& c) {
          const int f = rows(k);
          const double sf = radius(f) + 0.5 * skin;
          for (int l = 0; l < grid.num_levels; ++l) c += grid.query_cells(x(f), sf, l);
          for (int l = 0; l < tgrid.num_levels; ++l) c += tgrid.query_cells(x(f), sf, l);
        },
        cells);
    if (!(cells <= 32.0 * (stats_.alive + nt) + 4096.0)) return false;
  }

  // From here on the patch is made. References: grow them to the slots in use, then the changed
  // slots' become their current state; their grid entries are no longer references.
  if (n > n_ref) {
    Kokkos::View<Vec3*, MemorySpace> x_ref(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::x_ref"), n);
    Kokkos::View<double*, MemorySpace> r_ref(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::r_ref"), n);
    IntView grid_valid(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::grid_valid"), n);
    const auto old_x = x_ref_;
    const auto old_r = r_ref_;
    const auto old_valid = grid_valid_;
    Kokkos::parallel_for(
        "oredem::broadphase::patch_grow_reference", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          x_ref(i) = i < n_ref ? old_x(i) : x(i);
          r_ref(i) = i < n_ref ? old_r(i) : -1.0;
          grid_valid(i) = i < n_ref ? old_valid(i) : 0;
        });
    x_ref_ = x_ref;
    r_ref_ = r_ref;
    grid_valid_ = grid_valid;
  }
  {
    const auto x_ref = x_ref_;
    const auto r_ref = r_ref_;
    const auto grid_valid = grid_valid_;
    Kokkos::parallel_for(
        "oredem::broadphase::patch_reference", Policy(0, m), KOKKOS_LAMBDA(const int k) {
          const int i = d_slots(k);
          grid_valid(i) = 0;
          x_ref(i) = x(i);
          r_ref(i) = live_now(k) ? radius(i) : -1.0;
        });
  }
  inserted_ = inserted;
  const IntView d_inserted = to_device("oredem::broadphase::patch_inserted", inserted_);

  // The new rows: particle neighbours (both sides) and triangles.
  // Rows of both sides: twice the hint; a refill here does not grow the builds' hints.
  int capacity = 2 * capacity_, triangle_capacity = triangle_capacity_;
  SearchReport pp, pt;
  const CrsRows new_pairs = search_rows("oredem::broadphase::patch_pairs", k_rows,
                                       PatchPairSearch{grid_, grid_valid_, x_ref_, r_ref_, rows, d_inserted, skin}, capacity, pp);
  const CrsRows new_triangles = search_rows("oredem::broadphase::patch_triangles", k_rows,
                                           PatchTriangleSearch{triangle_grid_, x_ref_, r_ref_, rows, triangles_ref_, skin},
                                           triangle_capacity, pt);
  IntView row_of_slot(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_row_of_slot"), n);
  Kokkos::deep_copy(row_of_slot, -1);
  Kokkos::parallel_for(
      "oredem::broadphase::patch_row_of_slot", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) { row_of_slot(rows(k)) = k; });

  // Full list: an untouched row keeps its entries that are untouched and gains the new
  // particles that found it; a new particle's row is its search row; rows sorted.
  {
    const auto fo = full_.offsets;
    const auto fn = full_.neighbors;
    const auto po = new_pairs.offsets;
    const auto pi = new_pairs.items;
    IntView counts(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_full_count"), n);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_full_count_own", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          int c = 0;
          if (changed(i)) {
            const int k = row_of_slot(i);
            c = k >= 0 ? po(k + 1) - po(k) : 0;
          } else if (i < n_ref) {
            for (int e = fo(i); e < fo(i + 1); ++e) c += changed(fn(e)) ? 0 : 1;
          }
          counts(i) = c;
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_full_count_new", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          for (int e = po(k); e < po(k + 1); ++e)
            if (!changed(pi(e))) Kokkos::atomic_add(&counts(pi(e)), 1);
        });
    CrsRows merged;
    merged.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::full_offsets"), n + 1);
    const int total = exclusive_scan("oredem::broadphase::patch_full_scan", counts, merged.offsets);
    merged.items = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::full_neighbors"), total);
    const auto mo = merged.offsets;
    const auto mi = merged.items;
    IntView kept_end(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_full_kept"), n);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_full_fill_own", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          int p = mo(i);
          if (changed(i)) {
            const int k = row_of_slot(i);
            if (k >= 0)
              for (int e = po(k); e < po(k + 1); ++e) mi(p++) = pi(e);
          } else if (i < n_ref) {
            for (int e = fo(i); e < fo(i + 1); ++e)
              if (!changed(fn(e))) mi(p++) = fn(e);
          }
          counts(i) = p;  // the cursor of the entries the new particles add
          kept_end(i) = p;
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_full_fill_new", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          const int f = rows(k);
          for (int e = po(k); e < po(k + 1); ++e) {
            const int j = pi(e);
            if (!changed(j)) mi(Kokkos::atomic_fetch_add(&counts(j), 1)) = f;
          }
        });
    // Sorted rows. An untouched row's kept entries are in order already (what is left of a
    // sorted row): only the few entries the new particles added are inserted, and most rows have
    // none (sorting every row was a third of a patch of a dense fragment bed).
    // Rows whose entries are exactly the old ones: kept all of them, gained none.
    IntView same(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_same_rows"), n);
    const int old_rows = full_.num_rows();
    Kokkos::parallel_for(
        "oredem::broadphase::patch_sort_full", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          const int begin = mo(i), end = mo(i + 1);
          same(i) = !changed(i) && i < n_ref && i < old_rows && kept_end(i) == end &&
                    end - begin == fo(i + 1) - fo(i);
          if (changed(i)) {
            sort_ascending(mi.data() + begin, end - begin);
            return;
          }
          for (int k = kept_end(i); k < end; ++k) {
            const int v = mi(k);
            int q = k - 1;
            while (q >= begin && mi(q) > v) {
              mi(q + 1) = mi(q);
              --q;
            }
            mi(q + 1) = v;
          }
        });
    const PreviousLists previous{full_, half_, same};
    half_list_of_full(n, merged, half_, full_, previous);
    kept_pairs_ = same;
  }

  // Particle-triangle list: untouched rows as they were (the triangles are the same), new rows
  // from the search; then the triangle side.
  {
    const auto to = particle_triangles_.offsets;
    const auto tn = particle_triangles_.neighbors;
    const auto qo = new_triangles.offsets;
    const auto qi = new_triangles.items;
    IntView counts(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_triangle_count"), n);
    IntView kept(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_kept_triangle_rows"), n);
    const int old_rows = particle_triangles_.num_rows();
    Kokkos::parallel_for(
        "oredem::broadphase::patch_triangle_count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          kept(i) = !changed(i) && i < n_ref && i < old_rows;  // untouched rows are copied as they were
          int c = 0;
          if (changed(i)) {
            const int k = row_of_slot(i);
            c = k >= 0 ? qo(k + 1) - qo(k) : 0;
          } else if (i < n_ref) {
            c = to(i + 1) - to(i);
          }
          counts(i) = c;
        });
    CrsRows merged;
    merged.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::particle_triangle_offsets"), n + 1);
    const int total = exclusive_scan("oredem::broadphase::patch_triangle_scan", counts, merged.offsets);
    merged.items = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::particle_triangle_items"), total);
    const auto mo = merged.offsets;
    const auto mi = merged.items;
    Kokkos::parallel_for(
        "oredem::broadphase::patch_triangle_fill", Policy(0, n), KOKKOS_LAMBDA(const int i) {
          int p = mo(i);
          if (changed(i)) {
            const int k = row_of_slot(i);
            if (k >= 0) {
              for (int e = qo(k); e < qo(k + 1); ++e) mi(p++) = qi(e);
              sort_ascending(mi.data() + mo(i), p - mo(i));
            }
          } else if (i < n_ref) {
            for (int e = to(i); e < to(i + 1); ++e) mi(p++) = tn(e);
          }
        });
    particle_triangles_.offsets = merged.offsets;
    particle_triangles_.neighbors = merged.items;
    kept_triangles_ = kept;
    triangle_particles_ = transpose_with_pairs("oredem::broadphase::triangle_side", particle_triangles_, nt);
  }
  ++patches_since_build_;
  return true;
}

}  // namespace oredem

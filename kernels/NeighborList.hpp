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
/// last build through a grid of their own made for the patch (they are not in the stored grid),
/// against the triangles through the
/// stored triangle grid (reference triangles). The result is the list a build would make over
/// the reference state, pair for pair, every row in the same sorted order, so every invariant
/// above holds; only the slots of the pairs differ (kernels/PairRows.hpp): a pair that lasts keeps
/// its slot, and with it its force, history and key, and the work is O(entries of the changed
/// slots), whatever the size of the lists.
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
/// instead) when a rebuild is due anyway or a slot not declared changed has a new radius (where
/// the caller asks for that check, a pass over every slot), when triangles were added, when more
/// than max(4096, N/2) slots were patched in since the build (each patch grids them anew),
/// or when the grid queries of the new particles (a big one scans many fine cells) would cost
/// more than about 32 cells per particle and triangle.
///
/// Determinism: the rows are sorted, and a patch gives new pairs the lowest free slots in a fixed
/// order, so every list depends only on the input, not on the thread count or on the order in
/// which threads found the pairs.
///
/// Per-pair data and deterministic sums: a pair p is a slot of particle_pairs() (rows(p) = i <
/// neighbors(p) = j; rows(p) = -1 for a free slot). Compute the pair's force into a per-pair
/// array f(p) in a loop over the slots, skipping free ones; then each particle sums its pairs in
/// the fixed order of its full row:
///
///     const auto full = broad.particle_full();
///     for (int n = 0; n < full.num_neighbors(i); ++n) {
///       const int j = full.neighbor(i, n);  // ascending
///       const int p = full.pair_index(i, n);      // the pair's slot
///       force_i += (i < j ? 1.0 : -1.0) * f(p); // f(p) is the force on the row's particle
///     }
///
/// Particle-triangle pairs: slots of wall_pairs() (particle, triangle), listed per particle
/// (particle_triangles(), triangles ascending) and per triangle (triangle_particles(), particles
/// ascending), for deterministic per-particle and per-wall sums.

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
#include "kernels/PairRows.hpp"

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

/// \brief A list in compressed-row form whose entries refer to pairs stored elsewhere, as a build
/// makes it (the full particle-particle list, the triangle side); RowStorage takes it over.
struct CrsPairs {
  Kokkos::View<int*, MemorySpace> offsets;    ///< rows + 1
  Kokkos::View<int*, MemorySpace> neighbors;  ///< ascending within each row
  Kokkos::View<int*, MemorySpace> pairs;      ///< pair index of each entry

  KOKKOS_INLINE_FUNCTION int num_rows() const { return offsets.extent(0) > 0 ? static_cast<int>(offsets.extent(0)) - 1 : 0; }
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
/// stencil), then the slots patched in since the last build (this patch's among them; they are
/// not in the stored grid), through a grid of their own over their references.
struct PatchPairSearch {
  GridHierarchy grid;
  IntView grid_valid;  ///< per slot: 1 while its grid entry is its reference
  Kokkos::View<const Vec3*, MemorySpace> x_ref;
  Kokkos::View<const double*, MemorySpace> r_ref;
  IntView rows;            ///< the slot of each row
  GridHierarchy inserted_grid;  ///< over the slots patched in since the last build (object k: inserted(k))
  IntView inserted;        ///< live slots patched in since the last build, ascending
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
    auto visit_inserted = [&](int e, const Vec3& xj, double sj, bool) {
      const int j = inserted(e);
      if (j != f && norm2(xj - xf) <= math::square(sf + sj)) emit(j);
    };
    for (int l = 0; l < inserted_grid.num_levels; ++l) looked_at += inserted_grid.query(xf, sf, l, visit_inserted);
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
  /// inserted or replaced (a slot may be in use beyond the last build's), without a rebuild and
  /// in O(changed entries): the lists become those a build over the reference state would make,
  /// the changed slots' references being their current positions and radii (see "Patching"
  /// above), pairs that last keep their slots, and last_patch() says which pairs went and came.
  /// Returns false, and changes nothing, when a patch cannot be made or is not worth it (nothing
  /// built yet; triangles added; too many slots patched in since the last build; queries dearer
  /// than a build; with \p check_untouched, also a rebuild due anyway or an undeclared change,
  /// which cost a pass over every slot: a caller whose next step checks the displacements
  /// anyway, as Simulation's does, leaves it out): call build() then.
  bool patch(const PositionView& x, const RadiusView& radius, const AliveView& alive, const TriangleView& triangles,
             const std::vector<int>& changed_slots, bool check_untouched = true);

  /// \brief What the last patch did to the pair slots (device views; empty after a build).
  struct PatchReport {
    Kokkos::View<int*, MemorySpace> freed_pairs, new_pairs;            ///< particle-particle slots
    Kokkos::View<int*, MemorySpace> freed_wall_pairs, new_wall_pairs;  ///< particle-triangle slots
    int num_freed_pairs = 0, num_new_pairs = 0, num_freed_wall_pairs = 0, num_new_wall_pairs = 0;
  };
  const PatchReport& last_patch() const { return last_patch_; }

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

  /// \brief Particle-particle pairs (rows(p) < neighbors(p)) by slot, free slots (row -1)
  /// among them after a patch.
  const PairList& particle_pairs() const { return half_; }
  /// \brief Every particle's pairs (both sides), ascending neighbour, with the pair index.
  const PairIncidenceList& particle_full() const { return full_; }
  /// \brief Particle-triangle pairs (particle, triangle) by slot, free slots among them after a
  /// patch.
  const PairList& wall_pairs() const { return wall_pairs_; }
  /// \brief Per particle, its triangles (ascending) with the particle-triangle pair index.
  const PairIncidenceList& particle_triangles() const { return particle_triangles_; }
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
 private:
  double skin_;
  int capacity_;
  int triangle_capacity_;
  BroadPhaseStats stats_;
  // The lists' owners, and the lists as they are now (views into them, set after each change).
  PairSlots pair_slots_, wall_pair_slots_;
  RowStorage full_rows_, particle_triangle_rows_, triangle_rows_;
  PairList half_, wall_pairs_;
  PairIncidenceList full_, particle_triangles_, triangle_particles_;
  PatchReport last_patch_;
  void publish_lists() {
    half_ = pair_slots_.list();
    wall_pairs_ = wall_pair_slots_.list();
    full_ = full_rows_.list();
    particle_triangles_ = particle_triangle_rows_.list();
    triangle_particles_ = triangle_rows_.list();
  }
  // Reference state of the last build.
  bool built_ = false;
  int n_ref_ = 0;                             ///< slots of the reference state (its views may be longer)
  Kokkos::View<Vec3*, MemorySpace> x_ref_;
  Kokkos::View<double*, MemorySpace> r_ref_;  ///< radius, or -1 for a dead slot
  Kokkos::View<Triangle*, MemorySpace> triangles_ref_;
  // What a patch needs of the last build: its grids (over the reference state) and, per slot,
  // whether the particle grid's entry is still the slot's reference; the slots patched in since.
  broadphase::GridHierarchy grid_, triangle_grid_;
  Kokkos::View<int*, MemorySpace> grid_valid_;
  std::vector<int> inserted_;  ///< live slots patched in since the last build, ascending
  int patches_since_build_ = 0;
  // A patch's scratch, per slot and per triangle, kept between patches at its rest value (0, -1,
  // -1, -1), so that a patch touches only the entries of its changed slots.
  Kokkos::View<int*, MemorySpace> changed_mark_, patch_row_, edit_index_, triangle_edit_index_;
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

/// \brief From the full list \p merged (both sides of every pair, rows sorted ascending): the
/// half list as the upper part of each row, then each full entry's half-list pair index.
inline void half_list_of_full(int n, const CrsRows& merged, NeighborList& half, CrsPairs& full) {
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
          const int pos = first_not_less(fn.data(), fo(j), fo(j + 1), i);
          fp(k) = ho(j) + (pos - fo(j) - lower(j));
        }
      });
}

/// \brief Full list (merge of the pairs found once with their transpose, rows sorted), then the
/// half list as the upper part of each row, then each full entry's half-list pair index.
inline void half_and_full_lists(int n, const CrsRows& found, NeighborList& half, CrsPairs& full) {
  const CrsRows merged = merge_with_transpose("oredem::broadphase::full_list", n, found, found);
  sort_rows("oredem::broadphase::sort_full", merged);
  half_list_of_full(n, merged, half, full);
}

/// \brief The row of every entry of \p list (the first particle of each pair).
inline IntView pair_rows_of(const NeighborList& list) {
  IntView row(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::pair_rows"), list.num_pairs());
  const auto offsets = list.offsets;
  Kokkos::parallel_for(
      "oredem::broadphase::pair_rows", Policy(0, list.num_rows()), KOKKOS_LAMBDA(const int i) {
        for (int p = offsets(i); p < offsets(i + 1); ++p) row(p) = i;
      });
  return row;
}

/// \brief The transpose of \p rows (num_cols rows), each entry carrying its entry index in
/// \p rows; rows ascending.
inline CrsPairs transpose_with_pairs(const std::string& label, const NeighborList& rows, int num_cols) {
  Kokkos::Profiling::pushRegion(label);
  const int n = rows.num_rows();
  auto ro = rows.offsets;
  auto rn = rows.neighbors;
  IntView counts(label + "::count", num_cols);
  Kokkos::parallel_for(
      label + "::count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        for (int k = ro(i); k < ro(i + 1); ++k) Kokkos::atomic_add(&counts(rn(k)), 1);
      });
  CrsPairs t;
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
  {
    NeighborList half;
    CrsPairs full;
    half_and_full_lists(n, found, half, full);
    const IntView rows = pair_rows_of(half);
    pair_slots_.assign(rows, half.neighbors, half.num_pairs());
    full_rows_.assign(full.offsets, full.neighbors, full.pairs, n);
  }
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
  {
    // A particle's triangle row is its pairs, in order: the pair of entry e is e.
    const NeighborList particle_triangles{merged.offsets, merged.items};
    const int num = particle_triangles.num_pairs();
    IntView identity(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::entry_pairs"), num);
    Kokkos::parallel_for("oredem::broadphase::entry_pairs", Policy(0, num), KOKKOS_LAMBDA(const int e) { identity(e) = e; });
    wall_pair_slots_.assign(pair_rows_of(particle_triangles), particle_triangles.neighbors, num);
    particle_triangle_rows_.assign(merged.offsets, merged.items, identity, n);
    const CrsPairs side = transpose_with_pairs("oredem::broadphase::triangle_side", particle_triangles, nt);
    triangle_rows_.assign(side.offsets, side.neighbors, side.pairs, nt);
  }
  publish_lists();
  last_patch_ = PatchReport{};
  stats_.triangle_candidates = pt.tests;
  stats_.refills += pt.refilled ? 1 : 0;

  // Reference state for needs_rebuild, and what a patch needs.
  grid_ = grid;
  triangle_grid_ = tgrid;
  grid_valid_ = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::grid_valid"), n + n / 4 + 64);
  {
    auto grid_valid = grid_valid_;
    Kokkos::parallel_for(
        "oredem::broadphase::grid_valid", Policy(0, n), KOKKOS_LAMBDA(const int i) { grid_valid(i) = s(i) > 0 ? 1 : 0; });
  }
  inserted_.clear();
  patches_since_build_ = 0;
  // Per-slot arrays with room for the slots patches add (a patch then copies none of them).
  n_ref_ = n;
  const int room = n + n / 4 + 64;
  x_ref_ = Kokkos::View<Vec3*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::x_ref"), room);
  Kokkos::deep_copy(Kokkos::subview(x_ref_, Kokkos::pair<int, int>(0, n)), x);
  r_ref_ = Kokkos::View<double*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::r_ref"), room);
  auto r_ref = r_ref_;
  Kokkos::parallel_for(
      "oredem::broadphase::reference_radii", Policy(0, n), KOKKOS_LAMBDA(const int i) { r_ref(i) = s(i) > 0 ? radius(i) : -1.0; });
  triangles_ref_ = Kokkos::View<Triangle*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangles_ref"), nt);
  Kokkos::deep_copy(triangles_ref_, triangles);
  // The patch scratch at rest (per slot 0, -1, -1; per triangle -1).
  changed_mark_ = IntView("oredem::broadphase::changed_mark", room);
  patch_row_ = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_row"), room);
  edit_index_ = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::edit_index"), room);
  triangle_edit_index_ = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::triangle_edit_index"), nt);
  Kokkos::deep_copy(patch_row_, -1);
  Kokkos::deep_copy(edit_index_, -1);
  Kokkos::deep_copy(triangle_edit_index_, -1);
  built_ = true;
  Kokkos::Profiling::popRegion();
}

inline bool BroadPhase::shape_changed(const PositionView& x, const RadiusView& radius, const TriangleView& triangles) const {
  const int n = static_cast<int>(x.extent(0));
  return !built_ || n != n_ref_ || static_cast<int>(radius.extent(0)) != n ||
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
  if (!built_ || n != n_ref_ || static_cast<int>(radius.extent(0)) != n ||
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


namespace broadphase {

/// \brief Sorts \p n entries (key, value) by key (distinct keys; short rows: insertion sort).
KOKKOS_INLINE_FUNCTION void sort_by_key(int* key, int* value, int n) {
  for (int a = 1; a < n; ++a) {
    const int k = key[a], v = value[a];
    int q = a - 1;
    while (q >= 0 && key[q] > k) {
      key[q + 1] = key[q];
      value[q + 1] = value[q];
      --q;
    }
    key[q + 1] = k;
    value[q + 1] = v;
  }
}

/// \brief The distinct values of the first \p num entries of \p candidates, ascending (on the
/// host: a patch's candidates are few).
inline std::vector<int> distinct_sorted(const IntView& candidates, int num) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(candidates, Kokkos::pair<int, int>(0, num)));
  std::vector<int> v(h.data(), h.data() + num);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// \brief The rows a patch edits, ascending, and the per-row scratch that indexes them.
struct EditedRows {
  IntView rows;
  int num = 0;
  IntView edit_index;
};

/// \brief The distinct \p candidates (the first \p num_candidates), ascending, each one's index
/// among them set in \p edit_index (a per-row scratch at rest at -1; unmark_edited_rows puts it
/// back).
inline EditedRows mark_edited_rows(const std::string& label, const IntView& candidates, int num_candidates,
                                   const IntView& edit_index) {
  const std::vector<int> v = distinct_sorted(candidates, num_candidates);
  EditedRows out{to_device(label, v), static_cast<int>(v.size()), edit_index};
  const auto r = out.rows;
  Kokkos::parallel_for(label + "::index", Policy(0, out.num), KOKKOS_LAMBDA(const int q) { edit_index(r(q)) = q; });
  return out;
}

inline void unmark_edited_rows(const EditedRows& edited) {
  const auto r = edited.rows;
  const auto e = edited.edit_index;
  Kokkos::parallel_for("oredem::broadphase::unmark_edited", Policy(0, edited.num), KOKKOS_LAMBDA(const int q) { e(r(q)) = -1; });
}

/// \brief The gains of rows edited by a patch, grouped per row and ascending (RowEdits): \p
/// gains(k, emit) calls emit(edit index, neighbour, pair) for every entry that new row k adds to
/// an edited row, in any order; it runs twice (count, then fill).
template <class Gains>
void group_gains(const std::string& label, int num_edited, int range, const Gains& gains, RowEdits& edits) {
  IntView counts(label + "::count", num_edited);
  edits.gain_offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::offsets"), num_edited + 1);
  Kokkos::parallel_for(
      label + "::count", Policy(0, range), KOKKOS_LAMBDA(const int k) {
        gains(k, [&](int q, int, int) { Kokkos::atomic_add(&counts(q), 1); });
      });
  const int total = exclusive_scan(label + "::scan", counts, edits.gain_offsets);
  edits.gain_neighbors = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::neighbors"), total);
  edits.gain_pairs = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::pairs"), total);
  const auto go = edits.gain_offsets, gn = edits.gain_neighbors, gp = edits.gain_pairs;
  Kokkos::deep_copy(counts, 0);
  Kokkos::parallel_for(
      label + "::fill", Policy(0, range), KOKKOS_LAMBDA(const int k) {
        gains(k, [&](int q, int neighbor, int pair) {
          const int at = go(q) + Kokkos::atomic_fetch_add(&counts(q), 1);
          gn(at) = neighbor;
          gp(at) = pair;
        });
      });
  Kokkos::parallel_for(
      label + "::sort", Policy(0, num_edited),
      KOKKOS_LAMBDA(const int q) { sort_by_key(gn.data() + go(q), gp.data() + go(q), go(q + 1) - go(q)); });
}

/// \brief What new particle row k of a patch adds to the unchanged rows: (f, pair) to row j for
/// every neighbour j that is unchanged.
struct PairGains {
  IntView rows, offsets, items, patch_row, edit_index, entry_pair;
  template <class Emit>
  KOKKOS_INLINE_FUNCTION void operator()(const int k, const Emit& emit) const {
    for (int e = offsets(k); e < offsets(k + 1); ++e)
      if (patch_row(items(e)) < 0) emit(edit_index(items(e)), rows(k), entry_pair(e));
  }
};

/// \brief What new particle row k of a patch adds to the triangle rows: (f, pair) to each of its
/// triangles.
struct WallGains {
  IntView rows, offsets, items, edit_index, new_slots;
  template <class Emit>
  KOKKOS_INLINE_FUNCTION void operator()(const int k, const Emit& emit) const {
    for (int e = offsets(k); e < offsets(k + 1); ++e) emit(edit_index(items(e)), rows(k), new_slots(e));
  }
};

/// \brief \p v grown to \p n entries, the new ones set to \p value (a scratch array at rest).
inline void grow_at_rest(IntView& v, int n, int value, const std::string& label) {
  const int old = static_cast<int>(v.extent(0));
  if (n <= old) return;
  grow_keeping(v, old, n, label);
  Kokkos::deep_copy(Kokkos::subview(v, Kokkos::pair<int, int>(old, static_cast<int>(v.extent(0)))), value);
}

}  // namespace broadphase

inline bool BroadPhase::patch(const PositionView& x, const RadiusView& radius, const AliveView& alive,
                              const TriangleView& triangles, const std::vector<int>& changed_slots, bool check_untouched) {
  using namespace broadphase;
  const int n = static_cast<int>(x.extent(0));
  const int n_ref = n_ref_;
  const int nt = static_cast<int>(triangles.extent(0));
  if (!built_ || n < n_ref || static_cast<int>(radius.extent(0)) != n || nt != static_cast<int>(triangles_ref_.extent(0)))
    return false;
  Kokkos::Profiling::pushRegion("oredem::broadphase::patch");
  struct PopRegion {
    ~PopRegion() { Kokkos::Profiling::popRegion(); }
  } pop_region;
  const double skin = skin_;
  const bool has_alive = alive.extent(0) > 0;

  // The changed slots (sorted, unique), marked, and which of them hold a particle now.
  std::vector<int> slots;
  for (int c : changed_slots)
    if (c >= 0 && c < n) slots.push_back(c);
  std::sort(slots.begin(), slots.end());
  slots.erase(std::unique(slots.begin(), slots.end()), slots.end());
  const int m = static_cast<int>(slots.size());
  const IntView d_slots = to_device("oredem::broadphase::patch_slots", slots);
  grow_at_rest(changed_mark_, n, 0, "oredem::broadphase::changed_mark");
  grow_at_rest(patch_row_, n, -1, "oredem::broadphase::patch_row");
  grow_at_rest(edit_index_, n, -1, "oredem::broadphase::edit_index");
  const auto changed = changed_mark_;
  IntView live_now(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::patch_live"), m);
  Kokkos::parallel_for(
      "oredem::broadphase::patch_mark", Policy(0, m), KOKKOS_LAMBDA(const int k) {
        const int i = d_slots(k);
        changed(i) = 1;
        live_now(k) = radius(i) > 0 && (!has_alive || alive(i) != 0) ? 1 : 0;
      });
  auto refuse = [&] {
    Kokkos::parallel_for(
        "oredem::broadphase::patch_unmark", Policy(0, m), KOKKOS_LAMBDA(const int k) { changed(d_slots(k)) = 0; });
    return false;
  };

  // Every other slot as needs_rebuild() wants it (same radius, within skin/2 of its reference),
  // and the walls too: otherwise the next step rebuilds anyway (or a change was not declared).
  if (check_untouched) {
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
    if (!(moved2 <= half_skin2) || !(wall2 <= half_skin2)) return refuse();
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
  if (static_cast<int>(inserted.size()) > std::max(4096, stats_.alive / 2)) return refuse();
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
    if (!(cells <= 32.0 * (stats_.alive + nt) + 4096.0)) return refuse();
  }

  // From here on the patch is made. References: grown to the slots in use (a new slot's grid
  // entry is not its reference), then the changed slots' become their current state.
  if (n > n_ref) {
    grow_keeping(x_ref_, n_ref, n, "oredem::broadphase::x_ref");
    grow_keeping(r_ref_, n_ref, n, "oredem::broadphase::r_ref");
    grow_keeping(grid_valid_, n_ref, n, "oredem::broadphase::grid_valid");
    const auto r_ref = r_ref_;
    const auto grid_valid = grid_valid_;
    Kokkos::parallel_for(
        "oredem::broadphase::patch_grow_reference", Policy(n_ref, n), KOKKOS_LAMBDA(const int i) {
          r_ref(i) = -1.0;
          grid_valid(i) = 0;
        });
  }
  n_ref_ = n;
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
  // The slots patched in since the build, in a grid of their own (their references: centres and
  // search radii as the stored grid has them).
  GridHierarchy inserted_grid;
  {
    const int ni = static_cast<int>(inserted_.size());
    Kokkos::View<Vec3*, MemorySpace> xi(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::inserted_x"), ni);
    Kokkos::View<double*, MemorySpace> si(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::inserted_s"), ni);
    const auto x_ref = x_ref_;
    const auto r_ref = r_ref_;
    double s_min = 0;
    Kokkos::parallel_reduce(
        "oredem::broadphase::inserted_references", Policy(0, ni),
        KOKKOS_LAMBDA(const int e, double& lo) {
          const int j = d_inserted(e);
          xi(e) = x_ref(j);
          si(e) = r_ref(j) + 0.5 * skin;
          lo = math::min(lo, si(e));
        },
        Kokkos::Min<double>(s_min));
    if (ni > 0) inserted_grid = build_grid_hierarchy("oredem::broadphase::inserted_grid", xi, si, 2.0 * s_min);
  }
  const CrsRows new_pairs =
      search_rows("oredem::broadphase::patch_pairs", k_rows,
                  PatchPairSearch{grid_, grid_valid_, x_ref_, r_ref_, rows, inserted_grid, d_inserted, skin}, capacity, pp);
  const CrsRows new_triangles = search_rows("oredem::broadphase::patch_triangles", k_rows,
                                           PatchTriangleSearch{triangle_grid_, x_ref_, r_ref_, rows, triangles_ref_, skin},
                                           triangle_capacity, pt);
  sort_rows("oredem::broadphase::patch_sort_pairs", new_pairs);
  sort_rows("oredem::broadphase::patch_sort_triangles", new_triangles);
  const auto patch_row = patch_row_;
  Kokkos::parallel_for(
      "oredem::broadphase::patch_row_of_slot", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) { patch_row(rows(k)) = k; });

  const int old_rows = full_rows_.num_rows();
  full_rows_.add_rows(n);
  particle_triangle_rows_.add_rows(n);
  PatchReport report;

  // Particle-particle. A changed slot frees each of its pairs (from the lower slot where both
  // changed), and its unchanged neighbours lose it; an entry (f, j) of a new particle f creates
  // the pair where j is unchanged (j gains f) or j is new too and j > f.
  {
    const PairIncidenceList full = full_rows_.list();
    const auto po = new_pairs.offsets, pi = new_pairs.items;
    IntView freed_count(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_count"), m);
    IntView lost_count(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::lost_count"), m);
    IntView created_count(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::created_count"), k_rows);
    IntView gained_count(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::gained_count"), k_rows);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_pair_counts", Policy(0, m), KOKKOS_LAMBDA(const int k) {
          const int s = d_slots(k);
          int f = 0, l = 0;
          if (s < old_rows)
            for (int e = full.begin(s); e < full.end(s); ++e) {
              const int j = full.neighbors(e);
              if (!changed(j)) {
                ++f;
                ++l;
              } else if (s < j) {
                ++f;
              }
            }
          freed_count(k) = f;
          lost_count(k) = l;
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_new_pair_counts", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          const int f = rows(k);
          int c = 0, g = 0;
          for (int e = po(k); e < po(k + 1); ++e) {
            const int j = pi(e);
            if (patch_row(j) < 0) {
              ++c;
              ++g;
            } else if (j > f) {
              ++c;
            }
          }
          created_count(k) = c;
          gained_count(k) = g;
        });
    IntView freed_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_at"), m + 1);
    IntView lost_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::lost_at"), m + 1);
    IntView created_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::created_at"), k_rows + 1);
    IntView gained_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::gained_at"), k_rows + 1);
    const int num_freed = exclusive_scan("oredem::broadphase::freed_scan", freed_count, freed_at);
    const int num_lost = exclusive_scan("oredem::broadphase::lost_scan", lost_count, lost_at);
    const int num_created = exclusive_scan("oredem::broadphase::created_scan", created_count, created_at);
    const int num_gained = exclusive_scan("oredem::broadphase::gained_scan", gained_count, gained_at);

    // The freed pairs, and the unchanged rows that lose or gain entries (the edited rows).
    IntView freed(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_pairs"), num_freed);
    IntView candidates(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::edited_candidates"),
                       num_lost + num_gained);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_freed", Policy(0, m), KOKKOS_LAMBDA(const int k) {
          const int s = d_slots(k);
          if (s >= old_rows) return;
          int f = freed_at(k), l = lost_at(k);
          for (int e = full.begin(s); e < full.end(s); ++e) {
            const int j = full.neighbors(e);
            if (!changed(j)) {
              freed(f++) = full.pairs(e);
              candidates(l++) = j;
            } else if (s < j) {
              freed(f++) = full.pairs(e);
            }
          }
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_gainers", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          int g = num_lost + gained_at(k);
          for (int e = po(k); e < po(k + 1); ++e)
            if (patch_row(pi(e)) < 0) candidates(g++) = pi(e);
        });
    const EditedRows edited = mark_edited_rows("oredem::broadphase::edited_rows", candidates, num_lost + num_gained, edit_index_);
    const int num_edited = edited.num;
    const IntView d_edited = edited.rows;
    const auto edit_index = edit_index_;

    // Slots: the freed ones are released before the new pairs take the lowest free ones.
    pair_slots_.release(freed, num_freed);
    const IntView new_slots = pair_slots_.allocate(num_created);
    // Each entry of the new rows, its pair: the one it creates, or for (f, j) with j new and
    // j < f the one row j created for (j, f).
    IntView entry_pair(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::entry_pairs"),
                       static_cast<int>(pi.extent(0)));
    Kokkos::parallel_for(
        "oredem::broadphase::patch_created", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          const int f = rows(k);
          int c = created_at(k);
          for (int e = po(k); e < po(k + 1); ++e) {
            const int j = pi(e);
            if (patch_row(j) < 0 || j > f) entry_pair(e) = new_slots(c++);
          }
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_shared", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          const int f = rows(k);
          for (int e = po(k); e < po(k + 1); ++e) {
            const int j = pi(e);
            const int kj = patch_row(j);
            if (kj < 0 || j > f) continue;
            const int at = first_not_less(pi.data(), po(kj), po(kj + 1), f);
            entry_pair(e) = entry_pair(at);
          }
        });
    RowEdits edits;
    edits.edited = d_edited;
    edits.num_edited = num_edited;
    group_gains("oredem::broadphase::pair_gains", num_edited, k_rows,
                PairGains{rows, po, pi, patch_row, edit_index, entry_pair}, edits);
    edits.fresh = rows;
    edits.fresh_offsets = po;
    edits.fresh_neighbors = pi;
    edits.fresh_pairs = entry_pair;
    edits.num_fresh = k_rows;
    full_rows_.empty(d_slots, m);
    full_rows_.apply(edits, pair_slots_.list());
    // The new pairs' ends, now that the rows no longer read the slots they reused as free.
    const auto pair_row = pair_slots_.rows_storage(), pair_neighbor = pair_slots_.neighbors_storage();
    Kokkos::parallel_for(
        "oredem::broadphase::patch_pair_ends", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          const int f = rows(k);
          for (int e = po(k); e < po(k + 1); ++e) {
            const int j = pi(e);
            if (patch_row(j) >= 0 && j < f) continue;
            pair_row(entry_pair(e)) = f < j ? f : j;
            pair_neighbor(entry_pair(e)) = f < j ? j : f;
          }
        });
    unmark_edited_rows(edited);
    report.freed_pairs = freed;
    report.num_freed_pairs = num_freed;
    report.new_pairs = new_slots;
    report.num_new_pairs = num_created;
  }

  // Particle-triangle. A changed slot frees all its pairs and their triangles lose it; every
  // entry of a new particle's row is a new pair, which its triangle gains.
  {
    grow_at_rest(triangle_edit_index_, nt, -1, "oredem::broadphase::triangle_edit_index");
    const PairIncidenceList ptri = particle_triangle_rows_.list();
    const auto qo = new_triangles.offsets, qi = new_triangles.items;
    IntView freed_count(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_wall_count"), m);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_wall_counts", Policy(0, m), KOKKOS_LAMBDA(const int k) {
          const int s = d_slots(k);
          freed_count(k) = s < old_rows ? ptri.num_neighbors(s) : 0;
        });
    IntView freed_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_wall_at"), m + 1);
    const int num_freed = exclusive_scan("oredem::broadphase::freed_wall_scan", freed_count, freed_at);
    int num_new = 0;
    if (k_rows > 0) Kokkos::deep_copy(num_new, Kokkos::subview(qo, k_rows));
    IntView freed(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::freed_wall_pairs"), num_freed);
    IntView candidates(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::broadphase::edited_triangles"), num_freed + num_new);
    Kokkos::parallel_for(
        "oredem::broadphase::patch_wall_freed", Policy(0, m), KOKKOS_LAMBDA(const int k) {
          const int s = d_slots(k);
          if (s >= old_rows) return;
          int f = freed_at(k);
          for (int e = ptri.begin(s); e < ptri.end(s); ++e, ++f) {
            freed(f) = ptri.pairs(e);
            candidates(f) = ptri.neighbors(e);
          }
        });
    Kokkos::parallel_for(
        "oredem::broadphase::patch_wall_gainers", Policy(0, num_new), KOKKOS_LAMBDA(const int e) { candidates(num_freed + e) = qi(e); });
    const EditedRows edited =
        mark_edited_rows("oredem::broadphase::edited_triangle_rows", candidates, num_freed + num_new, triangle_edit_index_);
    const int num_edited = edited.num;
    const IntView d_edited = edited.rows;
    const auto edit_index = triangle_edit_index_;

    wall_pair_slots_.release(freed, num_freed);
    const IntView new_slots = wall_pair_slots_.allocate(num_new);
    RowEdits particle_side;
    particle_side.fresh = rows;
    particle_side.fresh_offsets = qo;
    particle_side.fresh_neighbors = qi;
    particle_side.fresh_pairs = new_slots;
    particle_side.num_fresh = k_rows;
    RowEdits triangle_side;
    triangle_side.edited = d_edited;
    triangle_side.num_edited = num_edited;
    group_gains("oredem::broadphase::wall_gains", num_edited, k_rows,
                WallGains{rows, qo, qi, edit_index, new_slots}, triangle_side);
    particle_triangle_rows_.empty(d_slots, m);
    const PairList walls = wall_pair_slots_.list();
    particle_triangle_rows_.apply(particle_side, walls);
    triangle_rows_.apply(triangle_side, walls);
    const auto pair_row = wall_pair_slots_.rows_storage(), pair_neighbor = wall_pair_slots_.neighbors_storage();
    Kokkos::parallel_for(
        "oredem::broadphase::patch_wall_pair_ends", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) {
          for (int e = qo(k); e < qo(k + 1); ++e) {
            pair_row(new_slots(e)) = rows(k);
            pair_neighbor(new_slots(e)) = qi(e);
          }
        });
    unmark_edited_rows(edited);
    report.freed_wall_pairs = freed;
    report.num_freed_wall_pairs = num_freed;
    report.new_wall_pairs = new_slots;
    report.num_new_wall_pairs = num_new;
  }

  // The scratch back at rest.
  Kokkos::parallel_for(
      "oredem::broadphase::patch_unmark", Policy(0, m), KOKKOS_LAMBDA(const int k) { changed(d_slots(k)) = 0; });
  Kokkos::parallel_for(
      "oredem::broadphase::patch_row_reset", Policy(0, k_rows), KOKKOS_LAMBDA(const int k) { patch_row(rows(k)) = -1; });
  publish_lists();
  last_patch_ = report;
  ++patches_since_build_;
  return true;
}

}  // namespace oredem

#pragma once
/// \file
/// \brief A hierarchy of hashed uniform grids of bounding spheres, one level per size class
/// (cell size h0 * 2^level), in one hash table. The broad phase builds one for the particles
/// and one for the wall triangles and queries each level with a sphere.

#include <Kokkos_Core.hpp>

#include <string>

#include "core/Vec3.hpp"
#include "kernels/BroadPhaseCrs.hpp"

namespace oredem::broadphase {

/// \brief Most levels a grid hierarchy may have (cells up to h0 * 2^39); objects larger than
/// the coarsest level's cells stay there and are found through wider queries.
inline constexpr int max_levels = 40;

/// \brief 64-bit finaliser of splitmix64: spreads neighbouring cells over the table.
KOKKOS_INLINE_FUNCTION unsigned long long mix_bits(unsigned long long z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// \brief Hash of the cell (cx, cy, cz) of a level (one multiply per coordinate, one mix).
KOKKOS_INLINE_FUNCTION unsigned long long cell_hash(int level, long long cx, long long cy, long long cz) {
  return mix_bits(static_cast<unsigned long long>(cx) * 0x9E3779B97F4A7C15ULL + static_cast<unsigned long long>(cy) * 0xC2B2AE3D27D4EB4FULL +
                 static_cast<unsigned long long>(cz) * 0x165667B19E3779F9ULL + static_cast<unsigned long long>(level) * 0x27D4EB2F165667C5ULL);
}

/// \brief 1 / (h0 * 2^level), computed the same way wherever a cell is computed.
KOKKOS_INLINE_FUNCTION double inverse_cell_size(double h0, int level) {
  return 1.0 / (h0 * static_cast<double>(1LL << level));
}

/// \brief The cell coordinate of x along one axis.
KOKKOS_INLINE_FUNCTION long long cell_coordinate(double x, double inverse_cell) {
  return static_cast<long long>(math::floor(x * inverse_cell));
}

/// \brief The level of a sphere of radius s: the finest one whose cells are at least 2 s wide.
KOKKOS_INLINE_FUNCTION int level_of(double s, double h0) {
  int level = 0;
  double h = h0;
  while (2.0 * s > h && level < max_levels - 1) {
    h *= 2.0;
    ++level;
  }
  return level;
}

/// \brief Device-copyable hierarchy of hashed grids of spheres (centre, radius).
struct GridHierarchy {
  IntView bucket_offsets;                          ///< table size + 1
  IntView bucket_items;                            ///< object indices, grouped by bucket
  IntView level;                                   ///< per object; -1 for objects left out
  Kokkos::View<long long* [3], MemorySpace> cell;  ///< per object, in its level
  // Copies of what a query reads, in bucket order, so that scanning a bucket reads contiguous memory.
  IntView entry_level;
  Kokkos::View<long long* [3], MemorySpace> entry_cell;
  Kokkos::View<Vec3*, MemorySpace> entry_centre;
  Kokkos::View<double*, MemorySpace> entry_radius;
  Kokkos::View<double*, MemorySpace> level_max_radius;  ///< largest radius per level, -1 if empty
  double h0 = 1;
  unsigned long long mask = 0;  ///< table size - 1 (a power of two)
  int num_levels = 0;

  /// \brief Visits every object j of level \p l whose sphere may overlap the sphere (x, s):
  /// calls f(j, centre_j, radius_j, same_cell) for each object of \p l in the cells that
  /// (x, s + largest radius of l) touches, each object at most once (an object is visited only
  /// from its own cell, so hash collisions cost time, never duplicates). With \p own_cell (the
  /// querying object's cell in level l), cells before it in (z, y, x) order are skipped and
  /// same_cell says the entry shares it: a half stencil, so that each pair of one level is found
  /// once, by the object in the earlier cell (or, in one cell, as the caller decides).
  /// Returns the number of table entries looked at.
  /// \brief Number of cells query(x, s, l, f) scans without \p own_cell (0 for an empty level):
  /// its cost, for a caller that must decide whether a query is worth making.
  KOKKOS_INLINE_FUNCTION double query_cells(const Vec3& x, double s, int l) const {
    const double level_radius = level_max_radius(l);
    if (level_radius < 0) return 0;
    const double inv = inverse_cell_size(h0, l);
    const double reach = (s + level_radius) * (1.0 + 1e-12) + 1e-9 / inv;
    auto span = [&](double c) { return static_cast<double>(cell_coordinate(c + reach, inv) - cell_coordinate(c - reach, inv) + 1); };
    return span(x.x) * span(x.y) * span(x.z);
  }

  template <class F>
  KOKKOS_INLINE_FUNCTION int query(const Vec3& x, double s, int l, F& f, const long long* own_cell = nullptr) const {
    const double level_radius = level_max_radius(l);
    if (level_radius < 0) return 0;  // empty level
    const double inv = inverse_cell_size(h0, l);
    // Padded a little so that a pair exactly at the contact distance is never missed to rounding.
    const double reach = (s + level_radius) * (1.0 + 1e-12) + 1e-9 / inv;
    long long lo2 = cell_coordinate(x.z - reach, inv);
    const long long hi0 = cell_coordinate(x.x + reach, inv), lo0 = cell_coordinate(x.x - reach, inv);
    const long long hi1 = cell_coordinate(x.y + reach, inv), lo1 = cell_coordinate(x.y - reach, inv);
    const long long hi2 = cell_coordinate(x.z + reach, inv);
    if (own_cell != nullptr) lo2 = own_cell[2];
    int looked_at = 0;
    for (long long c2 = lo2; c2 <= hi2; ++c2) {
      const bool own_plane = own_cell != nullptr && c2 == own_cell[2];
      for (long long c1 = own_plane ? own_cell[1] : lo1; c1 <= hi1; ++c1) {
        const bool own_row = own_plane && c1 == own_cell[1];
        for (long long c0 = own_row ? own_cell[0] : lo0; c0 <= hi0; ++c0) {
          const bool same_cell = own_row && c0 == own_cell[0];
          const int b = static_cast<int>(cell_hash(l, c0, c1, c2) & mask);
          const int end = bucket_offsets(b + 1);
          for (int k = bucket_offsets(b); k < end; ++k) {
            ++looked_at;
            if (entry_level(k) == l && entry_cell(k, 0) == c0 && entry_cell(k, 1) == c1 && entry_cell(k, 2) == c2)
              f(bucket_items(k), entry_centre(k), entry_radius(k), same_cell);
          }
        }
      }
    }
    return looked_at;
  }
};

/// \brief Builds the hierarchy of the spheres (centres(i), radii(i)) with finest cell size
/// \p h0; spheres with radius < 0 are left out. Count per bucket, scan, fill.
inline GridHierarchy build_grid_hierarchy(const std::string& label, const Kokkos::View<const Vec3*, MemorySpace>& centres,
                                        const Kokkos::View<const double*, MemorySpace>& radii, double h0) {
  Kokkos::Profiling::pushRegion(label);
  const int n = static_cast<int>(centres.extent(0));
  GridHierarchy g;
  g.h0 = h0;
  g.level = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::level"), n);
  g.cell = Kokkos::View<long long* [3], MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::cell"), n);
  auto level = g.level;
  auto cell = g.cell;
  int num_inserted = 0;
  int top_level = -1;
  Kokkos::parallel_reduce(
      label + "::levels", Policy(0, n),
      KOKKOS_LAMBDA(const int i, int& count) {
        const double s = radii(i);
        if (!(s >= 0.0)) {
          level(i) = -1;
          return;
        }
        const int l = level_of(s, h0);
        const double inv = inverse_cell_size(h0, l);
        const Vec3 x = centres(i);
        level(i) = l;
        cell(i, 0) = cell_coordinate(x.x, inv);
        cell(i, 1) = cell_coordinate(x.y, inv);
        cell(i, 2) = cell_coordinate(x.z, inv);
        ++count;
      },
      num_inserted);
  Kokkos::parallel_reduce(
      label + "::top_level", Policy(0, n), KOKKOS_LAMBDA(const int i, int& m) { m = math::max(m, level(i)); },
      Kokkos::Max<int>(top_level));
  g.num_levels = num_inserted > 0 ? top_level + 1 : 0;

  // Largest radius per level (a few built-in Max reductions rather than a custom reducer).
  g.level_max_radius = Kokkos::View<double*, MemorySpace>(label + "::level_max_radius", math::max(g.num_levels, 1));
  auto level_max_radius_host = Kokkos::create_mirror_view(g.level_max_radius);
  for (int l = 0; l < g.num_levels; ++l) {
    double m = 0;
    Kokkos::parallel_reduce(
        label + "::level_max_radius", Policy(0, n),
        KOKKOS_LAMBDA(const int i, double& mx) {
          if (level(i) == l) mx = math::max(mx, radii(i));
        },
        Kokkos::Max<double>(m));
    level_max_radius_host(l) = m >= 0.0 ? m : -1.0;  // -1: no object in this level
  }
  Kokkos::deep_copy(g.level_max_radius, level_max_radius_host);

  // Hash table of about twice as many buckets as objects.
  int table = 1;
  while (table < 2 * num_inserted) table *= 2;
  g.mask = static_cast<unsigned long long>(table - 1);
  const unsigned long long mask = g.mask;
  IntView counts(label + "::bucket_count", table);
  IntView bucket_of(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::bucket_of"), n);
  Kokkos::parallel_for(
      label + "::count", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int l = level(i);
        if (l < 0) return;
        const int b = static_cast<int>(cell_hash(l, cell(i, 0), cell(i, 1), cell(i, 2)) & mask);
        bucket_of(i) = b;
        Kokkos::atomic_add(&counts(b), 1);
      });
  g.bucket_offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::bucket_offsets"), table + 1);
  const int total = exclusive_scan(label + "::scan", counts, g.bucket_offsets);
  g.bucket_items = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::bucket_items"), total);
  auto offsets = g.bucket_offsets;
  auto items = g.bucket_items;
  Kokkos::deep_copy(counts, 0);
  Kokkos::parallel_for(
      label + "::fill", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        if (level(i) < 0) return;
        const int b = bucket_of(i);
        items(offsets(b) + Kokkos::atomic_fetch_add(&counts(b), 1)) = i;
      });
  g.entry_level = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::entry_level"), total);
  g.entry_cell = Kokkos::View<long long* [3], MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::entry_cell"), total);
  g.entry_centre = Kokkos::View<Vec3*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::entry_centre"), total);
  g.entry_radius = Kokkos::View<double*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::entry_radius"), total);
  auto entry_level = g.entry_level;
  auto entry_cell = g.entry_cell;
  auto entry_centre = g.entry_centre;
  auto entry_radius = g.entry_radius;
  Kokkos::parallel_for(
      label + "::entries", Policy(0, total), KOKKOS_LAMBDA(const int k) {
        const int i = items(k);
        entry_level(k) = level(i);
        for (int d = 0; d < 3; ++d) entry_cell(k, d) = cell(i, d);
        entry_centre(k) = centres(i);
        entry_radius(k) = radii(i);
      });
  Kokkos::Profiling::popRegion();
  return g;
}

}  // namespace oredem::broadphase

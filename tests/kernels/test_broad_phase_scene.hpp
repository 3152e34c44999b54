#pragma once
// Host scenes for the broad-phase tests (test_neighbor_list.cpp, test_neighbor_patch.cpp):
// particles and triangles in host vectors, their device copies, and the O(N^2) brute-force
// candidate lists with the build's own arithmetic, and the invariants every built or patched
// BroadPhase must keep (check_invariants).

#include <catch2/catch.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/DeviceCopy.hpp"
#include "kernels/NeighborList.hpp"
#include "tests/testing/HostCopy.hpp"

namespace oredem::test {

struct Scene {
  std::vector<Vec3> x;
  std::vector<double> r;
  std::vector<int> alive;
  std::vector<Triangle> tris;
  double skin = 0;
};

inline Triangle make_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  Triangle t;
  t.a = a;
  t.b = b;
  t.c = c;
  t.normal = normalized(cross(b - a, c - a));
  return t;
}

struct DeviceScene {
  Kokkos::View<Vec3*, MemorySpace> x;
  Kokkos::View<double*, MemorySpace> r;
  Kokkos::View<int*, MemorySpace> alive;
  Kokkos::View<Triangle*, MemorySpace> tris;
  explicit DeviceScene(const Scene& s)
      : x(to_device("x", s.x)), r(to_device("r", s.r)), alive(to_device("alive", s.alive)), tris(to_device("tris", s.tris)) {}
};

inline bool live(const Scene& s, int i) { return s.alive[i] != 0 && s.r[i] > 0; }

using Rows = std::vector<std::vector<int>>;

inline Rows rows_of(const std::vector<int>& offsets, const std::vector<int>& items) {
  Rows rows(offsets.size() - 1);
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) rows[i].assign(items.begin() + offsets[i], items.begin() + offsets[i + 1]);
  return rows;
}

/// Brute-force half list (rows of j > i) with the build's arithmetic: |xi - xj| <= ri + rj + skin.
inline Rows brute_pairs(const Scene& s) {
  const int n = static_cast<int>(s.x.size());
  Rows rows(n);
  for (int i = 0; i < n; ++i) {
    if (!live(s, i)) continue;
    for (int j = i + 1; j < n; ++j) {
      if (!live(s, j)) continue;
      const double si = s.r[i] + 0.5 * s.skin, sj = s.r[j] + 0.5 * s.skin;
      if (norm2(s.x[j] - s.x[i]) <= math::square(si + sj)) rows[i].push_back(j);
    }
  }
  return rows;
}

/// Brute-force particle-triangle rows: the triangle within r + skin of the centre.
inline Rows brute_triangles(const Scene& s) {
  const int n = static_cast<int>(s.x.size());
  Rows rows(n);
  for (int i = 0; i < n; ++i) {
    if (!live(s, i)) continue;
    const double reach = s.r[i] + 0.5 * s.skin + 0.5 * s.skin;
    for (int t = 0; t < static_cast<int>(s.tris.size()); ++t) {
      const Triangle& tr = s.tris[t];
      if (squared_distance_point_triangle(s.x[i], tr.a, tr.b, tr.c) <= reach * reach) rows[i].push_back(t);
    }
  }
  return rows;
}

/// Rows of a PairIncidenceList on the host: per row its neighbours, and the pairs beside them.
struct HostIncidence {
  Rows neighbors, pairs;
};
inline HostIncidence host_rows(const PairIncidenceList& l) {
  const auto begin = to_vector(l.begin), end = to_vector(l.end), nb = to_vector(l.neighbors), pr = to_vector(l.pairs);
  HostIncidence h;
  h.neighbors.resize(begin.size());
  h.pairs.resize(begin.size());
  for (std::size_t i = 0; i < begin.size(); ++i) {
    h.neighbors[i].assign(nb.begin() + begin[i], nb.begin() + end[i]);
    h.pairs[i].assign(pr.begin() + begin[i], pr.begin() + end[i]);
  }
  return h;
}

/// The pairs of a PairList grouped by row (neighbours ascending), over \p num_rows rows.
inline Rows rows_of_pairs(const PairList& l, int num_rows) {
  const auto row = to_vector(l.rows), nb = to_vector(l.neighbors);
  Rows rows(num_rows);
  for (std::size_t p = 0; p < row.size(); ++p)
    if (row[p] >= 0) rows.at(row[p]).push_back(nb[p]);
  for (auto& r : rows) std::sort(r.begin(), r.end());
  return rows;
}

/// The half list (rows j > i) and the particle-triangle rows of a broad phase, whatever the
/// slots of their pairs.
inline Rows half_rows(const BroadPhase& bp) { return rows_of_pairs(bp.particle_pairs(), bp.particle_full().num_rows()); }
inline Rows triangle_rows(const BroadPhase& bp) {
  return rows_of_pairs(bp.wall_pairs(), bp.particle_triangles().num_rows());
}

/// The invariants of NeighborList.hpp: every used pair slot joins i < j, once; the full list is
/// both sides of the pairs, rows ascending, each entry with its pair's slot; the particles'
/// triangle rows are the particle-triangle pairs, ascending, with their slots; the triangle
/// side is their transpose.
inline void check_invariants(const BroadPhase& bp) {
  const int n = bp.particle_full().num_rows();
  const auto pair_row = to_vector(bp.particle_pairs().rows), pair_nb = to_vector(bp.particle_pairs().neighbors);
  Rows half(n);
  for (std::size_t p = 0; p < pair_row.size(); ++p) {
    if (pair_row[p] < 0) continue;
    CHECK(pair_row[p] < pair_nb[p]);
    half.at(pair_row[p]).push_back(pair_nb[p]);
  }
  Rows expected_full(n);
  for (int i = 0; i < n; ++i) {
    std::sort(half[i].begin(), half[i].end());
    CHECK(std::adjacent_find(half[i].begin(), half[i].end()) == half[i].end());  // each pair once
    for (int j : half[i]) {
      expected_full[i].push_back(j);
      expected_full[j].push_back(i);
    }
  }
  for (auto& row : expected_full) std::sort(row.begin(), row.end());
  const HostIncidence full = host_rows(bp.particle_full());
  CHECK(full.neighbors == expected_full);
  for (int i = 0, shown = 0; i < n && shown < 5; ++i)
    if (full.neighbors[i] != expected_full[i]) {
      ++shown;
      std::string a, b;
      for (int j : full.neighbors[i]) a += std::to_string(j) + " ";
      for (int j : expected_full[i]) b += std::to_string(j) + " ";
      WARN("row " << i << " got [" << a << "] expected [" << b << "]");
    }
  int bad = 0;
  for (int i = 0; i < n; ++i)
    for (std::size_t k = 0; k < full.neighbors[i].size(); ++k) {
      const int j = full.neighbors[i][k], p = full.pairs[i][k];
      if (p < 0 || p >= static_cast<int>(pair_row.size()) || pair_row[p] != std::min(i, j) || pair_nb[p] != std::max(i, j)) ++bad;
    }
  CHECK(bad == 0);

  const auto wall_row = to_vector(bp.wall_pairs().rows), wall_nb = to_vector(bp.wall_pairs().neighbors);
  const HostIncidence pt = host_rows(bp.particle_triangles());
  const int nt = bp.triangle_particles().num_rows();
  Rows expected_pt(pt.neighbors.size()), expected_tp(nt);
  for (std::size_t p = 0; p < wall_row.size(); ++p)
    if (wall_row[p] >= 0) expected_pt.at(wall_row[p]).push_back(wall_nb[p]);
  for (auto& row : expected_pt) std::sort(row.begin(), row.end());
  CHECK(pt.neighbors == expected_pt);
  int bad_wall = 0;
  for (std::size_t i = 0; i < pt.neighbors.size(); ++i)
    for (std::size_t k = 0; k < pt.neighbors[i].size(); ++k) {
      const int t = pt.neighbors[i][k], p = pt.pairs[i][k];
      if (p < 0 || p >= static_cast<int>(wall_row.size()) || wall_row[p] != static_cast<int>(i) || wall_nb[p] != t) ++bad_wall;
      expected_tp.at(t).push_back(static_cast<int>(i));
    }
  const HostIncidence tp = host_rows(bp.triangle_particles());
  CHECK(tp.neighbors == expected_tp);
  for (int t = 0; t < nt; ++t)
    for (std::size_t k = 0; k < tp.neighbors[t].size(); ++k) {
      const int i = tp.neighbors[t][k], p = tp.pairs[t][k];
      if (p < 0 || p >= static_cast<int>(wall_row.size()) || wall_row[p] != i || wall_nb[p] != t) ++bad_wall;
    }
  CHECK(bad_wall == 0);
}

}  // namespace oredem::test

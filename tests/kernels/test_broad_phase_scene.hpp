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

inline std::vector<int> to_host(const Kokkos::View<int*, MemorySpace>& d) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), d);
  return std::vector<int>(h.data(), h.data() + h.extent(0));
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

/// The invariants of NeighborList.hpp: the full list is both sides of the half list with the
/// pair index of each entry; the triangle side is the transpose with the entry index.
inline void check_invariants(const BroadPhase& bp) {
  const auto half_off = to_host(bp.particle_pairs().offsets);
  const auto half_nb = to_host(bp.particle_pairs().neighbors);
  const Rows half = rows_of(half_off, half_nb);
  const int n = static_cast<int>(half.size());
  Rows expected_full(n);
  for (int i = 0; i < n; ++i)
    for (size_t k = 0; k < half[i].size(); ++k) {
      const int j = half[i][k];
      CHECK(j > i);
      if (k > 0) CHECK(half[i][k - 1] < j);
      expected_full[i].push_back(j);
      expected_full[j].push_back(i);
    }
  for (auto& row : expected_full) std::sort(row.begin(), row.end());
  const auto full_off = to_host(bp.particle_full().offsets);
  const auto full_nb = to_host(bp.particle_full().neighbors);
  const auto full_pairs = to_host(bp.particle_full().pairs);
  CHECK(rows_of(full_off, full_nb) == expected_full);
  int bad = 0;
  for (int i = 0; i < n; ++i)
    for (int k = full_off[i]; k < full_off[i + 1]; ++k) {
      const int j = full_nb[k], p = full_pairs[k];
      const int row = static_cast<int>(std::upper_bound(half_off.begin(), half_off.end(), p) - half_off.begin()) - 1;
      if (p < 0 || p >= static_cast<int>(half_nb.size()) || row != std::min(i, j) || half_nb[p] != std::max(i, j)) ++bad;
    }
  CHECK(bad == 0);
  const auto pt_off = to_host(bp.particle_triangles().offsets);
  const auto pt_nb = to_host(bp.particle_triangles().neighbors);
  const Rows pt = rows_of(pt_off, pt_nb);
  const int nt = bp.triangle_particles().num_rows();
  Rows expected_tp(nt);
  for (int i = 0; i < static_cast<int>(pt.size()); ++i)
    for (size_t k = 0; k < pt[i].size(); ++k) {
      if (k > 0) CHECK(pt[i][k - 1] < pt[i][k]);
      expected_tp[pt[i][k]].push_back(i);
    }
  const auto tp_off = to_host(bp.triangle_particles().offsets);
  const auto tp_nb = to_host(bp.triangle_particles().neighbors);
  const auto tp_pairs = to_host(bp.triangle_particles().pairs);
  CHECK(rows_of(tp_off, tp_nb) == expected_tp);
  int bad_wall = 0;
  for (int t = 0; t < nt; ++t)
    for (int k = tp_off[t]; k < tp_off[t + 1]; ++k) {
      const int p = tp_pairs[k];
      if (p < 0 || p >= static_cast<int>(pt_nb.size()) || pt_nb[p] != t || p < pt_off[tp_nb[k]] || p >= pt_off[tp_nb[k] + 1])
        ++bad_wall;
    }
  CHECK(bad_wall == 0);
}

}  // namespace oredem::test

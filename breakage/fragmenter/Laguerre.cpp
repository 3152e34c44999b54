// Laguerre (power) cells of weighted seeds clipped to a convex parent. The only translation unit
// of oredem that includes CGAL's regular triangulation (it takes 40-50 s to compile).
#include "breakage/fragmenter/Fragmenter.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace oredem::fragmenter {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K, Vb0>;
using Cb = CGAL::Regular_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Rt = CGAL::Regular_triangulation_3<K, Tds>;
using Weighted_point = Rt::Weighted_point;
using Bare_point = Rt::Bare_point;

}  // namespace

std::vector<Cell> laguerre_cells(const Polyhedron& parent, const std::vector<Point>& centres,
                                 const std::vector<double>& radii) {
  std::vector<Cell> cells;
  const std::size_t n = std::min(centres.size(), radii.size());
  if (n == 0 || parent.faces.empty() || parent.vertices.empty()) return cells;

  // Work in coordinates centred on the parent's vertex mean: |p|^2 in the bisector offsets then
  // loses nothing to cancellation when the parent sits far from the origin.
  Point origin{0.0, 0.0, 0.0};
  for (const Point& v : parent.vertices)
    for (int k = 0; k < 3; ++k) origin[k] += v[k];
  for (int k = 0; k < 3; ++k) origin[k] /= static_cast<double>(parent.vertices.size());
  Polyhedron local = parent;
  for (Point& v : local.vertices)
    for (int k = 0; k < 3; ++k) v[k] -= origin[k];
  std::vector<Point> seeds(centres.begin(), centres.begin() + static_cast<std::ptrdiff_t>(n));
  for (Point& p : seeds)
    for (int k = 0; k < 3; ++k) p[k] -= origin[k];

  // a_i = |p_i|^2 - w_i, so that the bisector of i and j, 2 (p_j - p_i) . x <= a_j - a_i, is
  // exactly the negation of the bisector of j and i: neighbouring cells share their face exactly.
  std::vector<double> a(n);
  std::vector<std::pair<Weighted_point, int>> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = seeds[i];
    const double w = radii[i] * radii[i];
    a[i] = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - w;
    points.emplace_back(Weighted_point(Bare_point(p[0], p[1], p[2]), w), static_cast<int>(i));
  }
  Rt rt;
  rt.insert(points.begin(), points.end());

  std::vector<int> visible;
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    visible.push_back(v->info());

  auto bisector = [&](int i, int j) {
    const Point& p = seeds[i];
    const Point& q = seeds[j];
    return Plane{{2.0 * (q[0] - p[0]), 2.0 * (q[1] - p[1]), 2.0 * (q[2] - p[2])}, a[j] - a[i]};
  };
  auto finish = [&](Polyhedron&& poly, int owner) {
    if (poly.faces.empty()) return;
    Cell c;
    volume_centroid(poly.vertices, poly.faces, c.volume, c.centroid);
    if (!(c.volume > 0.0)) return;
    for (Point& v : poly.vertices)
      for (int k = 0; k < 3; ++k) v[k] += origin[k];
    for (int k = 0; k < 3; ++k) c.centroid[k] += origin[k];
    c.vertices = std::move(poly.vertices);
    c.faces = std::move(poly.faces);
    c.seed = owner;
    cells.push_back(std::move(c));
  };

  if (rt.dimension() < 3) {
    // Coplanar, collinear or single seeds: clip by every other visible seed's bisector.
    for (int i : visible) {
      Polyhedron poly = local;
      for (int j : visible) {
        if (j == i) continue;
        clip_in_place(poly, bisector(i, j));
        if (poly.faces.empty()) break;
      }
      finish(std::move(poly), i);
    }
  } else {
    std::vector<Rt::Vertex_handle> adjacent;
    std::vector<std::pair<double, Plane>> planes;
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
      const int i = v->info();
      adjacent.clear();
      rt.finite_adjacent_vertices(v, std::back_inserter(adjacent));
      // Nearest bisectors first: they cut the most, so later planes often miss the cell and
      // cost only their vertex test.
      planes.clear();
      for (const auto& w : adjacent) {
        const Plane pl = bisector(i, w->info());
        const Point& p = seeds[i];
        const double nn = pl.n[0] * pl.n[0] + pl.n[1] * pl.n[1] + pl.n[2] * pl.n[2];
        const double dist = (pl.d - (pl.n[0] * p[0] + pl.n[1] * p[1] + pl.n[2] * p[2])) / std::sqrt(nn);
        planes.emplace_back(dist, pl);
      }
      std::sort(planes.begin(), planes.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      Polyhedron poly = local;
      for (const auto& pl : planes) {
        clip_in_place(poly, pl.second);
        if (poly.faces.empty()) break;
      }
      finish(std::move(poly), i);
    }
  }
  // Cells in the caller's seed order.
  std::sort(cells.begin(), cells.end(), [](const Cell& x, const Cell& y) { return x.seed < y.seed; });
  return cells;
}

}  // namespace oredem::fragmenter

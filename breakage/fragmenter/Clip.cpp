// Plane clipping, mass properties and seed packing of the host fragmenter (no CGAL here, so this
// file compiles fast; the regular triangulation is in Laguerre.cpp).
#include "breakage/fragmenter/Fragmenter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace oredem::fragmenter {
namespace {

Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Point vertex_mean(const std::vector<Point>& v) {
  Point c{0.0, 0.0, 0.0};
  for (const Point& p : v)
    for (int k = 0; k < 3; ++k) c[k] += p[k];
  const double inv = v.empty() ? 0.0 : 1.0 / static_cast<double>(v.size());
  for (int k = 0; k < 3; ++k) c[k] *= inv;
  return c;
}

}  // namespace

void volume_centroid(const std::vector<Point>& vertices, const std::vector<std::vector<int>>& faces,
                     double& volume, Point& centroid) {
  const Point c0 = vertex_mean(vertices);
  double vol = 0.0;
  Point m{0.0, 0.0, 0.0};
  for (const auto& f : faces) {
    if (f.size() < 3) continue;
    const Point a = sub(vertices[f[0]], c0);
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const Point b = sub(vertices[f[i]], c0);
      const Point c = sub(vertices[f[i + 1]], c0);
      const double v6 = dot(a, cross(b, c));
      vol += v6;
      for (int k = 0; k < 3; ++k) m[k] += v6 * (a[k] + b[k] + c[k]);
    }
  }
  volume = vol / 6.0;
  for (int k = 0; k < 3; ++k) centroid[k] = c0[k] + (vol != 0.0 ? m[k] / (4.0 * vol) : 0.0);
}

std::vector<Plane> face_planes(const Polyhedron& p) {
  std::vector<Plane> planes;
  planes.reserve(p.faces.size());
  for (const auto& f : p.faces) {
    Point n{0.0, 0.0, 0.0}, c{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Point& a = p.vertices[f[i]];
      const Point& b = p.vertices[f[(i + 1) % f.size()]];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
      for (int k = 0; k < 3; ++k) c[k] += a[k];
    }
    const double len = std::sqrt(dot(n, n));
    if (len == 0.0 || f.empty()) continue;
    for (int k = 0; k < 3; ++k) {
      n[k] /= len;
      c[k] /= static_cast<double>(f.size());
    }
    planes.push_back({n, dot(n, c)});
  }
  return planes;
}

bool clip_in_place(Polyhedron& poly, const Plane& plane) {
  const Polyhedron& p = poly;
  const std::size_t nv = p.vertices.size();
  if (nv == 0 || p.faces.empty()) {
    poly = Polyhedron{};
    return true;
  }
  // Tolerance relative to the polyhedron's extent and the plane's normal length.
  double extent = 0.0;
  const Point c0 = vertex_mean(p.vertices);
  for (const Point& v : p.vertices) {
    const Point d = sub(v, c0);
    extent = std::max(extent, std::fabs(d[0]) + std::fabs(d[1]) + std::fabs(d[2]));
  }
  const double nlen = std::sqrt(dot(plane.n, plane.n));
  if (nlen == 0.0) return false;
  const double eps = 1e-12 * nlen * (extent + std::fabs(dot(plane.n, c0)) / nlen);

  // Scratch buffers reused between calls (one set per host thread): clipping is allocation-bound.
  thread_local std::vector<double> s;
  s.assign(nv, 0.0);
  bool any_out = false, any_in = false;
  for (std::size_t i = 0; i < nv; ++i) {
    double si = dot(plane.n, p.vertices[i]) - plane.d;
    if (std::fabs(si) <= eps) si = 0.0;
    s[i] = si;
    any_out |= si > 0.0;
    any_in |= si < 0.0;
  }
  if (!any_out) return false;
  if (!any_in) {
    poly = Polyhedron{};
    return true;
  }

  Polyhedron out;
  out.vertices.reserve(nv + 8);
  out.faces.reserve(p.faces.size() + 1);
  thread_local std::vector<int> remap;
  remap.assign(nv, -1);
  thread_local std::vector<char> on_plane;  // by new vertex index
  on_plane.clear();
  auto keep = [&](int i) {
    if (remap[i] < 0) {
      remap[i] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(p.vertices[i]);
      on_plane.push_back(s[i] == 0.0);
    }
    return remap[i];
  };
  thread_local std::vector<std::pair<std::uint64_t, int>> cut;  // edge (min,max) -> new vertex
  cut.clear();
  auto cut_vertex = [&](int i, int j) {
    const int a = std::min(i, j), b = std::max(i, j);
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    for (const auto& e : cut)
      if (e.first == key) return e.second;
    // Interpolate from the fixed order (a, b) so both faces of the edge get the same point.
    const double t = s[a] / (s[a] - s[b]);
    const Point& pa = p.vertices[a];
    const Point& pb = p.vertices[b];
    const int id = static_cast<int>(out.vertices.size());
    out.vertices.push_back({pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1]),
                            pa[2] + t * (pb[2] - pa[2])});
    on_plane.push_back(1);
    cut.emplace_back(key, id);
    return id;
  };

  thread_local std::vector<int> loop;
  for (const auto& f : p.faces) {
    loop.clear();
    const std::size_t m = f.size();
    for (std::size_t k = 0; k < m; ++k) {
      const int i = f[k], j = f[(k + 1) % m];
      if (s[i] <= 0.0) loop.push_back(keep(i));
      if ((s[i] < 0.0 && s[j] > 0.0) || (s[i] > 0.0 && s[j] < 0.0)) loop.push_back(cut_vertex(i, j));
    }
    // Drop repeated consecutive indices (cannot normally happen, but keeps loops clean).
    std::vector<int> clean;
    clean.reserve(loop.size());
    for (int v : loop)
      if (clean.empty() || clean.back() != v) clean.push_back(v);
    while (clean.size() > 1 && clean.front() == clean.back()) clean.pop_back();
    if (clean.size() >= 3) {
      bool all_on = true;
      for (int v : clean) all_on &= on_plane[v] != 0;
      if (!all_on) out.faces.push_back(std::move(clean));
    }
  }

  // Cap: the vertices on the plane that the clipped faces use, ordered CCW around +n.
  thread_local std::vector<char> used;
  used.assign(out.vertices.size(), 0);
  for (const auto& f : out.faces)
    for (int v : f) used[v] = 1;
  thread_local std::vector<int> cap;
  cap.clear();
  for (std::size_t v = 0; v < out.vertices.size(); ++v)
    if (used[v] && on_plane[v]) cap.push_back(static_cast<int>(v));
  if (cap.size() >= 3) {
    Point cc{0.0, 0.0, 0.0};
    for (int v : cap)
      for (int k = 0; k < 3; ++k) cc[k] += out.vertices[v][k];
    for (int k = 0; k < 3; ++k) cc[k] /= static_cast<double>(cap.size());
    // In-plane basis (u, w) with u x w along +n.
    const Point n = plane.n;
    const Point helper = std::fabs(n[0]) < 0.6 * nlen ? Point{1.0, 0.0, 0.0} : Point{0.0, 1.0, 0.0};
    const Point u = cross(helper, n);
    const Point w = cross(n, u);
    thread_local std::vector<std::pair<double, int>> ang;
    ang.clear();
    ang.reserve(cap.size());
    for (int v : cap) {
      const Point d = sub(out.vertices[v], cc);
      ang.emplace_back(std::atan2(dot(d, w), dot(d, u)), v);
    }
    std::sort(ang.begin(), ang.end());
    std::vector<int> loopc;
    loopc.reserve(ang.size());
    for (const auto& a : ang) loopc.push_back(a.second);
    out.faces.push_back(std::move(loopc));
  }
  if (out.faces.size() < 4) {
    poly = Polyhedron{};
    return true;
  }

  // Compact: keep only the vertices the faces use.
  thread_local std::vector<int> newid;
  newid.assign(out.vertices.size(), -1);
  std::vector<Point> verts;
  verts.reserve(out.vertices.size());
  for (auto& f : out.faces)
    for (int& v : f) {
      if (newid[v] < 0) {
        newid[v] = static_cast<int>(verts.size());
        verts.push_back(out.vertices[v]);
      }
      v = newid[v];
    }
  out.vertices = std::move(verts);
  poly = std::move(out);
  return true;
}

Polyhedron clip(const Polyhedron& p, const Plane& plane) {
  Polyhedron out = p;
  clip_in_place(out, plane);
  return out;
}

std::vector<Point> pack_seed_spheres(const Polyhedron& parent, const std::vector<double>& radii,
                                     std::uint64_t seed, int max_tries) {
  const std::size_t n = radii.size();
  std::vector<Point> centres(n, vertex_mean(parent.vertices));
  if (n == 0 || parent.vertices.empty()) return centres;
  const std::vector<Plane> planes = face_planes(parent);
  Point lo = parent.vertices[0], hi = parent.vertices[0];
  for (const Point& v : parent.vertices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return radii[a] > radii[b]; });

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<std::size_t> placed;
  placed.reserve(n);
  const int tries = std::max(1, max_tries);
  for (std::size_t idx : order) {
    const double r = radii[idx];
    double best_violation = std::numeric_limits<double>::infinity();
    Point best = centres[idx];
    for (int t = 0; t < tries; ++t) {
      const Point x{lo[0] + u01(rng) * (hi[0] - lo[0]), lo[1] + u01(rng) * (hi[1] - lo[1]),
                    lo[2] + u01(rng) * (hi[2] - lo[2])};
      double margin = std::numeric_limits<double>::infinity();
      for (const Plane& pl : planes) margin = std::min(margin, pl.d - dot(pl.n, x));
      if (margin < 0.0) continue;  // outside the parent
      double violation = std::max(0.0, r - margin);
      for (std::size_t j : placed) {
        if (violation >= best_violation) break;
        const Point d = sub(x, centres[j]);
        const double dist = std::sqrt(dot(d, d));
        violation += std::max(0.0, r + radii[j] - dist);
      }
      if (violation < best_violation) {
        best_violation = violation;
        best = x;
        if (violation == 0.0) break;
      }
    }
    centres[idx] = best;
    placed.push_back(idx);
  }
  return centres;
}

std::vector<Cell> fragment(const Polyhedron& parent, const std::vector<double>& sizes,
                           std::uint64_t seed, const FragmentOptions& options) {
  std::vector<double> radii(sizes.size());
  for (std::size_t i = 0; i < sizes.size(); ++i) radii[i] = options.radius_scale * sizes[i];
  const std::vector<Point> centres = pack_seed_spheres(parent, radii, seed, options.max_tries);
  return laguerre_cells(parent, centres, radii);
}

}  // namespace oredem::fragmenter

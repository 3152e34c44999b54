#pragma once
// Small convex shapes for the narrow-phase tests, built here (independent of the shape store):
// boxes, brute-force convex hulls of point sets, and copies of them in device Views.

#include <Kokkos_Core.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/ConvexPolyhedron.hpp"
#include "core/ShapeView.hpp"

namespace oredem::test {

/// A body-frame convex polyhedron in host vectors.
struct HostShape {
  std::vector<Vec3> vertices, normals;
  std::vector<double> offsets;
  std::vector<int> face_offsets{0}, face_vertices, edges;
  /// Vertex adjacency (core's vertex_adjacency), filled by view() from the faces.
  mutable std::vector<int> neighbor_offsets, neighbors;

  void add_face(std::initializer_list<int> loop) { add_face(std::vector<int>(loop)); }
  void add_face(const std::vector<int>& loop) {
    const Vec3 a = vertices[loop[0]], b = vertices[loop[1]], c = vertices[loop[2]];
    const Vec3 n = normalized(cross(b - a, c - a));
    normals.push_back(n);
    offsets.push_back(dot(n, a));
    for (int v : loop) face_vertices.push_back(v);
    face_offsets.push_back(static_cast<int>(face_vertices.size()));
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int i = loop[k], j = loop[(k + 1) % loop.size()];
      if (i < j) {  // each edge once (the twin half-edge has i > j)
        edges.push_back(i);
        edges.push_back(j);
      }
    }
  }
  double bounding_radius() const {
    double r = 0;
    for (const Vec3& v : vertices) r = std::max(r, norm(v));
    return r;
  }
  ConvexShapeView view() const {
    ConvexShapeView s;
    s.kind = ShapeKind::polyhedron;
    s.num_vertices = static_cast<int>(vertices.size());
    s.vertices = vertices.data();
    s.num_faces = static_cast<int>(normals.size());
    s.face_normals = normals.data();
    s.face_offsets = offsets.data();
    s.face_vertex_offsets = face_offsets.data();
    s.face_vertices = face_vertices.data();
    s.num_edges = static_cast<int>(edges.size() / 2);
    s.edges = edges.data();
    vertex_adjacency(s.num_vertices, s.num_faces, face_offsets.data(), face_vertices.data(), neighbor_offsets, neighbors);
    s.vertex_neighbor_offsets = neighbor_offsets.data();
    s.vertex_neighbors = neighbors.data();
    s.bounding_radius = bounding_radius();
    return s;
  }
};

/// Box with half-extents (hx, hy, hz) centred at the origin.
inline HostShape make_box(double hx, double hy, double hz) {
  HostShape s;
  for (int k = 0; k < 8; ++k) s.vertices.push_back({(k & 1) ? hx : -hx, (k & 2) ? hy : -hy, (k & 4) ? hz : -hz});
  s.add_face({0, 2, 3, 1});  // -z
  s.add_face({4, 5, 7, 6});  // +z
  s.add_face({0, 1, 5, 4});  // -y
  s.add_face({2, 6, 7, 3});  // +y
  s.add_face({0, 4, 6, 2});  // -x
  s.add_face({1, 3, 7, 5});  // +x
  return s;
}

/// Convex hull (triangular faces) of points in general position, by brute force, recentred on
/// the vertex mean. Points not on the hull are dropped.
inline HostShape make_hull(std::vector<Vec3> pts) {
  Vec3 mean;
  for (const Vec3& p : pts) mean += p;
  mean = mean / static_cast<double>(pts.size());
  for (Vec3& p : pts) p -= mean;
  const int n = static_cast<int>(pts.size());
  std::vector<std::vector<int>> faces;
  std::vector<int> used(n, -1);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Vec3 nn = cross(pts[j] - pts[i], pts[k] - pts[i]);
        int pos = 0, neg = 0;
        for (int l = 0; l < n; ++l) {
          if (l == i || l == j || l == k) continue;
          const double s = dot(nn, pts[l] - pts[i]);
          if (s > 0) ++pos;
          if (s < 0) ++neg;
        }
        if (pos == 0) faces.push_back({i, j, k});
        else if (neg == 0) faces.push_back({i, k, j});
      }
  HostShape s;
  for (auto& f : faces)
    for (int& v : f) {
      if (used[v] < 0) {
        used[v] = static_cast<int>(s.vertices.size());
        s.vertices.push_back(pts[v]);
      }
      v = used[v];
    }
  for (const auto& f : faces) s.add_face(f);
  return s;
}

/// Hull of n random points on an ellipsoid with semi-axes (1, b, c), b and c in [0.5, 1].
inline HostShape make_random_hull(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), axis(0.5, 1.0);
  const double b = axis(rng), c = axis(rng);
  std::vector<Vec3> pts;
  while (static_cast<int>(pts.size()) < n) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const double r = norm(p);
    if (r < 0.1 || r > 1) continue;
    pts.push_back({p.x / r, b * p.y / r, c * p.z / r});
  }
  return make_hull(pts);
}

/// A random unit quaternion (uniform on SO(3)).
inline Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Quat{g(rng), g(rng), g(rng), g(rng)});
}

/// A unit vector uniform on the sphere.
inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Vec3{g(rng), g(rng), g(rng)});
}

/// Support function h(n) of a shape at a pose: max over vertices of n . x.
inline double support_world(const HostShape& s, const Vec3& x, const Quat& q, const Vec3& n) {
  const Vec3 nb = rotate_inverse(q, n);
  double h = -1e300;
  for (const Vec3& v : s.vertices) h = std::max(h, dot(nb, v));
  return h + dot(n, x);
}

/// Overlap of the two supports along n: h_A(n) + h_B(-n) (positive: the slabs overlap).
inline double support_overlap(const HostShape& a, const Vec3& xa, const Quat& qa, const HostShape& b, const Vec3& xb,
                              const Quat& qb, const Vec3& n) {
  return support_world(a, xa, qa, n) + support_world(b, xb, qb, -n);
}

/// Exact minimum translational distance by the separating-axis theorem over every candidate
/// direction (face normals of both, cross products of every edge pair); negative when separated
/// (then it is minus a lower bound of the distance). Returns the direction in \p best_n.
inline double sat_mtd(const HostShape& a, const Vec3& xa, const Quat& qa, const HostShape& b, const Vec3& xb,
                      const Quat& qb, Vec3* best_n = nullptr) {
  double best = 1e300;
  auto consider = [&](Vec3 n) {
    const double len = norm(n);
    if (len < 1e-12) return;
    n = n / len;
    for (int sgn = 0; sgn < 2; ++sgn, n = -n) {
      const double o = support_overlap(a, xa, qa, b, xb, qb, n);
      if (o < best) {
        best = o;
        if (best_n) *best_n = n;
      }
    }
  };
  for (const Vec3& n : a.normals) consider(rotate(qa, n));
  for (const Vec3& n : b.normals) consider(rotate(qb, n));
  for (std::size_t i = 0; i < a.edges.size(); i += 2) {
    const Vec3 ea = rotate(qa, a.vertices[a.edges[i + 1]] - a.vertices[a.edges[i]]);
    for (std::size_t j = 0; j < b.edges.size(); j += 2)
      consider(cross(ea, rotate(qb, b.vertices[b.edges[j + 1]] - b.vertices[b.edges[j]])));
  }
  return best;
}

/// Copies of a HostShape in Views of a memory space, and the view on them.
template <class MemorySpace>
struct DeviceShape {
  Kokkos::View<Vec3*, MemorySpace> vertices, normals;
  Kokkos::View<double*, MemorySpace> offsets;
  Kokkos::View<int*, MemorySpace> face_offsets, face_vertices, edges, neighbor_offsets, neighbors;
  ConvexShapeView shape;

  template <class T>
  static Kokkos::View<T*, MemorySpace> upload(const std::vector<T>& v, const char* label) {
    Kokkos::View<T*, MemorySpace> d(std::string(label), v.size());
    auto h = Kokkos::create_mirror_view(d);
    for (std::size_t i = 0; i < v.size(); ++i) h(i) = v[i];
    Kokkos::deep_copy(d, h);
    return d;
  }
  explicit DeviceShape(const HostShape& s)
      : vertices(upload(s.vertices, "test::vertices")),
        normals(upload(s.normals, "test::normals")),
        offsets(upload(s.offsets, "test::offsets")),
        face_offsets(upload(s.face_offsets, "test::face_offsets")),
        face_vertices(upload(s.face_vertices, "test::face_vertices")),
        edges(upload(s.edges, "test::edges")) {
    shape = s.view();
    neighbor_offsets = upload(s.neighbor_offsets, "test::neighbor_offsets");
    neighbors = upload(s.neighbors, "test::neighbors");
    shape.vertex_neighbor_offsets = neighbor_offsets.data();
    shape.vertex_neighbors = neighbors.data();
    shape.vertices = vertices.data();
    shape.face_normals = normals.data();
    shape.face_offsets = offsets.data();
    shape.face_vertex_offsets = face_offsets.data();
    shape.face_vertices = face_vertices.data();
    shape.edges = edges.data();
  }
};

/// A triangle from three vertices (normal from the winding).
inline Triangle make_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {a, b, c, normalized(cross(b - a, c - a))};
}

}  // namespace oredem::test

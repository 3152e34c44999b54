#include "core/ConvexPolyhedron.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace oredem {

void ConvexPolyhedron::transform(const Quat& q, const Vec3& t) {
  for (Vec3& v : vertices) v = rotate(q, v) + t;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    face_normals[f] = rotate(q, face_normals[f]);
    face_offsets[f] += dot(face_normals[f], t);
  }
}

void ConvexPolyhedron::scale(double s) {
  for (Vec3& v : vertices) v *= s;
  for (double& d : face_offsets) d *= s;
}

void vertex_adjacency(int num_vertices, int num_faces, const int* face_offsets, const int* face_vertices,
                      std::vector<int>& offsets, std::vector<int>& neighbors) {
  // Count, fill, then sort and deduplicate each row in place (every edge comes once from each of
  // its two faces): no allocation per vertex (a breakage adds some 26 fragment shapes at once).
  const auto valid = [num_vertices](int a, int b) { return a != b && a >= 0 && b >= 0 && a < num_vertices && b < num_vertices; };
  offsets.assign(static_cast<std::size_t>(num_vertices) + 1, 0);
  for (int f = 0; f < num_faces; ++f) {
    const int begin = face_offsets[f], end = face_offsets[f + 1];
    for (int k = begin; k < end; ++k) {
      const int a = face_vertices[k], b = face_vertices[k + 1 < end ? k + 1 : begin];
      if (!valid(a, b)) continue;
      ++offsets[a + 1];
      ++offsets[b + 1];
    }
  }
  for (int v = 0; v < num_vertices; ++v) offsets[v + 1] += offsets[v];
  neighbors.resize(static_cast<std::size_t>(offsets[num_vertices]));
  std::vector<int> cursor(offsets.begin(), offsets.end() - 1);
  for (int f = 0; f < num_faces; ++f) {
    const int begin = face_offsets[f], end = face_offsets[f + 1];
    for (int k = begin; k < end; ++k) {
      const int a = face_vertices[k], b = face_vertices[k + 1 < end ? k + 1 : begin];
      if (!valid(a, b)) continue;
      neighbors[cursor[a]++] = b;
      neighbors[cursor[b]++] = a;
    }
  }
  int out = 0;
  for (int v = 0; v < num_vertices; ++v) {
    const auto first = neighbors.begin() + offsets[v], last = neighbors.begin() + offsets[v + 1];
    std::sort(first, last);
    const auto unique_end = std::unique(first, last);
    offsets[v] = out;
    for (auto it = first; it != unique_end; ++it) neighbors[out++] = *it;
  }
  offsets[num_vertices] = out;
  neighbors.resize(static_cast<std::size_t>(out));
}

double ConvexPolyhedron::bounding_radius() const {
  double r2 = 0;
  for (const Vec3& v : vertices) r2 = std::max(r2, norm2(v));
  return std::sqrt(r2);
}

void ConvexPolyhedron::bounding_box(Vec3& lo, Vec3& hi) const {
  const double inf = std::numeric_limits<double>::infinity();
  lo = {inf, inf, inf};
  hi = {-inf, -inf, -inf};
  for (const Vec3& v : vertices)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
}

double ConvexPolyhedron::bounding_box_diagonal() const {
  if (vertices.empty()) return 0;
  Vec3 lo, hi;
  bounding_box(lo, hi);
  return norm(hi - lo);
}

bool ConvexPolyhedron::contains(const Vec3& x, double tol) const {
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (dot(face_normals[f], x) > face_offsets[f] + tol) return false;
  return true;
}

std::string ConvexPolyhedron::check(double tol, bool all_pairs) const {
  std::ostringstream err;
  if (tol < 0) tol = 1e-9 * bounding_box_diagonal();
  const int V = num_vertices(), E = num_edges(), F = num_faces();
  if (face_normals.size() != faces.size() || face_offsets.size() != faces.size()) return "face arrays differ in size";
  if (V - E + F != 2) err << "Euler characteristic V-E+F = " << V - E + F << "; ";
  std::map<std::pair<int, int>, int> directed;
  std::vector<int> vertex_faces(V, 0);
  for (int f = 0; f < F; ++f) {
    const auto& loop = faces[f];
    if (loop.size() < 3) err << "face " << f << " has " << loop.size() << " vertices; ";
    if (std::abs(norm(face_normals[f]) - 1) > 1e-12) err << "face " << f << " normal not unit; ";
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      if (a < 0 || a >= V) return "vertex index out of range";
      ++directed[{a, b}];
      ++vertex_faces[a];
      if (std::abs(dot(face_normals[f], vertices[a]) - face_offsets[f]) > tol) err << "face " << f << " not planar; ";
    }
    for (int v = 0; all_pairs && v < V; ++v)
      if (dot(face_normals[f], vertices[v]) > face_offsets[f] + tol) {
        err << "vertex " << v << " outside face " << f << "; ";
        break;
      }
  }
  if (!all_pairs) {
    std::map<std::pair<int, int>, int> edge_face;
    for (int f = 0; f < F; ++f)
      for (std::size_t i = 0; i < faces[f].size(); ++i) edge_face[{faces[f][i], faces[f][(i + 1) % faces[f].size()]}] = f;
    for (int f = 0; f < F; ++f)
      for (std::size_t i = 0; i < faces[f].size(); ++i) {
        const auto it = edge_face.find({faces[f][(i + 1) % faces[f].size()], faces[f][i]});
        if (it == edge_face.end()) continue;  // reported as not manifold below
        for (int v : faces[it->second])
          if (dot(face_normals[f], vertices[v]) > face_offsets[f] + tol) {
            err << "vertex " << v << " outside face " << f << "; ";
            break;
          }
      }
  }
  for (const auto& [e, count] : directed)
    if (count != 1 || directed.count({e.second, e.first}) != 1) {
      err << "edge " << e.first << "-" << e.second << " not manifold; ";
      break;
    }
  if (directed.size() != 2 * edges.size()) err << "edge list does not match the faces; ";
  for (const auto& e : edges)
    if (e[0] >= e[1] || directed.count({e[0], e[1]}) != 1) {
      err << "bad edge " << e[0] << "-" << e[1] << "; ";
      break;
    }
  for (int v = 0; v < V; ++v)
    if (vertex_faces[v] < 3) {
      err << "vertex " << v << " in " << vertex_faces[v] << " faces; ";
      break;
    }
  return err.str();
}

namespace {

struct HullFace {
  int v[3];
  Vec3 n;
  double d = 0;
  bool alive = true;
  std::vector<int> outside;  ///< indices of points strictly outside this face's plane
};

inline std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

class QuickHull {
 public:
  QuickHull(const std::vector<Vec3>& p, double eps) : p_(p), eps_(eps) {}

  /// Triangles of the hull (CCW seen from outside).
  std::vector<HullFace> run() {
    build_simplex();
    for (std::size_t f = 0; f < faces_.size(); ++f)
      if (faces_[f].alive && !faces_[f].outside.empty()) add_point(static_cast<int>(f));
    std::vector<HullFace> out;
    for (auto& f : faces_)
      if (f.alive) out.push_back(std::move(f));
    return out;
  }

 private:
  double dist(const HullFace& f, int i) const { return dot(f.n, p_[i]) - f.d; }

  int make_face(int a, int b, int c) {
    HullFace f;
    f.v[0] = a;
    f.v[1] = b;
    f.v[2] = c;
    f.n = normalized(cross(p_[b] - p_[a], p_[c] - p_[a]));
    f.d = dot(f.n, (p_[a] + p_[b] + p_[c]) / 3.0);
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(std::move(f));
    for (int k = 0; k < 3; ++k) edge_face_[edge_key(faces_[id].v[k], faces_[id].v[(k + 1) % 3])] = id;
    return id;
  }

  void build_simplex() {
    const int n = static_cast<int>(p_.size());
    int ext[6] = {0, 0, 0, 0, 0, 0};
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        if (p_[i][k] < p_[ext[2 * k]][k]) ext[2 * k] = i;
        if (p_[i][k] > p_[ext[2 * k + 1]][k]) ext[2 * k + 1] = i;
      }
    int i0 = ext[0], i1 = ext[1];
    double best = -1;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        if (norm2(p_[ext[a]] - p_[ext[b]]) > best) {
          best = norm2(p_[ext[a]] - p_[ext[b]]);
          i0 = ext[a];
          i1 = ext[b];
        }
    if (std::sqrt(best) <= eps_) throw std::invalid_argument("convex_hull: all points coincide");
    const Vec3 axis = normalized(p_[i1] - p_[i0]);
    int i2 = -1;
    best = eps_;
    for (int i = 0; i < n; ++i) {
      const Vec3 r = p_[i] - p_[i0];
      const double dl = norm(r - dot(r, axis) * axis);
      if (dl > best) {
        best = dl;
        i2 = i;
      }
    }
    if (i2 < 0) throw std::invalid_argument("convex_hull: points are collinear");
    const Vec3 pn = normalized(cross(p_[i1] - p_[i0], p_[i2] - p_[i0]));
    int i3 = -1;
    best = eps_;
    for (int i = 0; i < n; ++i) {
      const double dp = std::abs(dot(pn, p_[i] - p_[i0]));
      if (dp > best) {
        best = dp;
        i3 = i;
      }
    }
    if (i3 < 0) throw std::invalid_argument("convex_hull: points are coplanar");
    if (dot(pn, p_[i3] - p_[i0]) > 0) std::swap(i1, i2);  // make (i0,i1,i2) face away from i3
    make_face(i0, i1, i2);
    make_face(i0, i3, i1);
    make_face(i1, i3, i2);
    make_face(i2, i3, i0);
    for (int i = 0; i < n; ++i) {
      if (i == i0 || i == i1 || i == i2 || i == i3) continue;
      for (auto& f : faces_)
        if (dist(f, i) > eps_) {
          f.outside.push_back(i);
          break;
        }
    }
  }

  void add_point(int seed) {
    // The farthest outside point of the seed face.
    int apex = -1;
    double far = -1;
    for (int i : faces_[seed].outside)
      if (dist(faces_[seed], i) > far) {
        far = dist(faces_[seed], i);
        apex = i;
      }
    // Faces visible from the apex (connected to the seed), and the horizon edges.
    std::vector<int> visible{seed};
    std::unordered_map<int, bool> state{{seed, true}};
    std::vector<std::pair<int, int>> horizon;
    for (std::size_t k = 0; k < visible.size(); ++k) {
      const HullFace& f = faces_[visible[k]];
      for (int e = 0; e < 3; ++e) {
        const int a = f.v[e], b = f.v[(e + 1) % 3];
        const int g = edge_face_.at(edge_key(b, a));
        auto it = state.find(g);
        bool fresh = false;
        if (it == state.end()) {
          it = state.emplace(g, dist(faces_[g], apex) > eps_).first;
          fresh = true;
        }
        if (it->second) {
          if (fresh) visible.push_back(g);
        } else {
          horizon.emplace_back(a, b);
        }
      }
    }
    std::vector<int> orphans;
    for (int f : visible) {
      HullFace& face = faces_[f];
      face.alive = false;
      for (int i : face.outside)
        if (i != apex) orphans.push_back(i);
      face.outside.clear();
      face.outside.shrink_to_fit();
      for (int e = 0; e < 3; ++e) edge_face_.erase(edge_key(face.v[e], face.v[(e + 1) % 3]));
    }
    const int first_new = static_cast<int>(faces_.size());
    for (const auto& [a, b] : horizon) make_face(a, b, apex);
    const int end_new = static_cast<int>(faces_.size());
    for (int i : orphans)
      for (int f = first_new; f < end_new; ++f)
        if (dist(faces_[f], i) > eps_) {
          faces_[f].outside.push_back(i);
          break;
        }
  }

  const std::vector<Vec3>& p_;
  double eps_;
  std::vector<HullFace> faces_;
  std::unordered_map<std::uint64_t, int> edge_face_;
};

/// Merges coplanar triangles into polygons, drops vertices that are no corners, compacts.
ConvexPolyhedron merge_triangles(const std::vector<Vec3>& p, const std::vector<HullFace>& tris, double eps) {
  const int T = static_cast<int>(tris.size());
  std::unordered_map<std::uint64_t, int> edge_tri;
  std::vector<double> area(T);
  for (int t = 0; t < T; ++t) {
    for (int e = 0; e < 3; ++e) edge_tri[edge_key(tris[t].v[e], tris[t].v[(e + 1) % 3])] = t;
    area[t] = norm(cross(p[tris[t].v[1]] - p[tris[t].v[0]], p[tris[t].v[2]] - p[tris[t].v[0]]));
  }
  std::vector<int> order(T);
  for (int t = 0; t < T; ++t) order[t] = t;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });

  // Group triangles whose vertices all lie within eps of the group's seed plane.
  std::vector<int> group(T, -1);
  std::vector<std::vector<int>> groups;
  for (int seed : order) {
    if (group[seed] >= 0) continue;
    const int g = static_cast<int>(groups.size());
    groups.push_back({seed});
    group[seed] = g;
    const Vec3 n = tris[seed].n;
    const double d = tris[seed].d;
    for (std::size_t k = 0; k < groups[g].size(); ++k) {
      const HullFace& f = tris[groups[g][k]];
      for (int e = 0; e < 3; ++e) {
        const int u = edge_tri.at(edge_key(f.v[(e + 1) % 3], f.v[e]));
        if (group[u] >= 0 || dot(n, tris[u].n) <= 0) continue;
        bool coplanar = true;
        for (int j = 0; j < 3; ++j) coplanar = coplanar && std::abs(dot(n, p[tris[u].v[j]]) - d) <= eps;
        if (coplanar) {
          group[u] = g;
          groups[g].push_back(u);
        }
      }
    }
  }

  // Boundary loop of each group.
  std::vector<std::vector<int>> loops;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::unordered_map<int, int> next;
    for (int t : groups[g])
      for (int e = 0; e < 3; ++e) {
        const int a = tris[t].v[e], b = tris[t].v[(e + 1) % 3];
        if (group[edge_tri.at(edge_key(b, a))] != static_cast<int>(g))
          if (!next.emplace(a, b).second) throw std::runtime_error("convex_hull: pinched face while merging");
      }
    std::vector<int> loop;
    int v = next.begin()->first;
    do {
      loop.push_back(v);
      v = next.at(v);
    } while (v != loop.front() && loop.size() <= next.size());
    if (loop.size() != next.size()) throw std::runtime_error("convex_hull: face boundary is not one loop");
    loops.push_back(std::move(loop));
  }

  // Keep only corners (vertices of at least 3 faces).
  std::unordered_map<int, int> faces_of;
  for (const auto& loop : loops)
    for (int v : loop) ++faces_of[v];
  std::vector<int> new_index(p.size(), -1);
  ConvexPolyhedron poly;
  for (auto& loop : loops) {
    std::vector<int> kept;
    for (int v : loop)
      if (faces_of[v] >= 3) {
        if (new_index[v] < 0) {
          new_index[v] = static_cast<int>(poly.vertices.size());
          poly.vertices.push_back(p[v]);
        }
        kept.push_back(new_index[v]);
      }
    if (kept.size() < 3) throw std::runtime_error("convex_hull: degenerate face after merging");
    loop = std::move(kept);
  }
  // Planes by Newell's method; the offset is the largest vertex projection.
  for (auto& loop : loops) {
    Vec3 c{};
    for (int v : loop) c += poly.vertices[v];
    c = c / static_cast<double>(loop.size());
    Vec3 n{};
    for (std::size_t i = 0; i < loop.size(); ++i)
      n += cross(poly.vertices[loop[i]] - c, poly.vertices[loop[(i + 1) % loop.size()]] - c);
    n = normalized(n);
    double d = -std::numeric_limits<double>::infinity();
    for (int v : loop) d = std::max(d, dot(n, poly.vertices[v]));
    poly.face_normals.push_back(n);
    poly.face_offsets.push_back(d);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      if (a < b) poly.edges.push_back({a, b});
    }
    poly.faces.push_back(std::move(loop));
  }
  std::sort(poly.edges.begin(), poly.edges.end());
  return poly;
}

}  // namespace

ConvexPolyhedron convex_hull(const std::vector<Vec3>& points, double relative_tolerance) {
  if (points.size() < 4) throw std::invalid_argument("convex_hull: fewer than 4 points");
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (const Vec3& v : points)
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(v[k])) throw std::invalid_argument("convex_hull: non-finite point");
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  // Noise above the tolerance (e.g. float meshes far from the origin) can leave quickhull's
  // triangles slightly non-convex; then the tolerance grows tenfold, at most three times.
  std::string problem;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const double eps = relative_tolerance * std::pow(10.0, attempt) * norm(hi - lo);
    QuickHull qh(points, eps);
    const std::vector<HullFace> triangles = qh.run();
    const double check_tol = std::max(1e-9 * norm(hi - lo), 4 * eps);
    const bool all_pairs = static_cast<double>(triangles.size()) * static_cast<double>(triangles.size()) < 1e7;
    // Merge coplanar triangles with the hull's tolerance, or failing that smaller ones.
    for (const double merge_eps : {eps, eps / 16, eps / 256, 1e-15 * norm(hi - lo)}) {
      try {
        ConvexPolyhedron poly = merge_triangles(points, triangles, merge_eps);
        const std::string found = poly.check(check_tol, all_pairs);
        if (found.empty()) return poly;
        if (problem.empty()) problem = found;
      } catch (const std::runtime_error& e) {
        if (problem.empty()) problem = e.what();
      }
    }
  }
  throw std::runtime_error("convex_hull: inconsistent result: " + problem);
}

}  // namespace oredem

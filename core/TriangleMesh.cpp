#include "core/TriangleMesh.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace oredem {

namespace {

Vec3 raw_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return cross(b - a, c - a); }

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Vertex k of the regular polygon of \p segments vertices inscribed in the circle of radius
/// \p r at height \p z: every generator that shares a rim uses this, so that the rims coincide
/// exactly.
Vec3 polygon_vertex(double r, int k, int segments, double z) {
  const double phi = 2 * math::pi * k / segments;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

}  // namespace

// ---- TriangleMesh ----

void TriangleMesh::update_normals() {
  normals.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& f = triangles[t];
    const Vec3 n = raw_normal(vertices[f[0]], vertices[f[1]], vertices[f[2]]);
    const double len = norm(n);
    if (!(len > 0)) throw std::runtime_error("TriangleMesh: triangle " + std::to_string(t) + " has zero area");
    normals[t] = n / len;
  }
}

int TriangleMesh::remove_degenerate_triangles() {
  std::vector<std::array<int, 3>> kept;
  kept.reserve(triangles.size());
  for (const auto& f : triangles) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    if (!(norm(raw_normal(vertices[f[0]], vertices[f[1]], vertices[f[2]])) > 0)) continue;
    kept.push_back(f);
  }
  const int removed = static_cast<int>(triangles.size() - kept.size());
  triangles = std::move(kept);
  update_normals();
  return removed;
}

void TriangleMesh::weld_vertices() {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(vertices.size(), -1);
  std::vector<Vec3> merged;
  std::vector<char> used(vertices.size(), 0);
  for (const auto& f : triangles)
    for (int k : f) used[k] = 1;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!used[i]) continue;
    const Vec3& p = vertices[i];
    const auto [it, inserted] = index.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<int>(merged.size()));
    if (inserted) merged.push_back(p);
    remap[i] = it->second;
  }
  for (auto& f : triangles)
    for (int& k : f) k = remap[k];
  vertices = std::move(merged);
}

void TriangleMesh::flip() {
  for (auto& f : triangles) std::swap(f[1], f[2]);
  for (Vec3& n : normals) n = -n;
}

void TriangleMesh::scale(double s) {
  if (!(s > 0)) throw std::invalid_argument("TriangleMesh::scale: the factor must be positive");
  for (Vec3& p : vertices) p *= s;
}

void TriangleMesh::transform(const Quat& q, const Vec3& t) {
  for (Vec3& p : vertices) p = rotate(q, p) + t;
  for (Vec3& n : normals) n = normalized(rotate(q, n));
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = num_vertices();
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (auto f : other.triangles) triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  normals.insert(normals.end(), other.normals.begin(), other.normals.end());
}

Triangle TriangleMesh::triangle(int t) const {
  const auto& f = triangles[t];
  return {vertices[f[0]], vertices[f[1]], vertices[f[2]], normals[t]};
}

double TriangleMesh::triangle_area(int t) const {
  const auto& f = triangles[t];
  return 0.5 * norm(raw_normal(vertices[f[0]], vertices[f[1]], vertices[f[2]]));
}

double TriangleMesh::area() const {
  double a = 0;
  for (int t = 0; t < num_triangles(); ++t) a += triangle_area(t);
  return a;
}

Vec3 TriangleMesh::area_vector() const {
  Vec3 s;
  for (const auto& f : triangles) s += 0.5 * raw_normal(vertices[f[0]], vertices[f[1]], vertices[f[2]]);
  return s;
}

double TriangleMesh::signed_volume() const {
  double v = 0;
  for (const auto& f : triangles) v += dot(vertices[f[0]], cross(vertices[f[1]], vertices[f[2]]));
  return v / 6.0;
}

MeshEdgeReport TriangleMesh::edge_report() const {
  // Directed edge counts keyed by the undirected pair: (uses low->high, uses high->low).
  std::map<std::pair<int, int>, std::pair<int, int>> uses;
  for (const auto& f : triangles)
    for (int k = 0; k < 3; ++k) {
      const int i = f[k], j = f[(k + 1) % 3];
      auto& u = uses[{std::min(i, j), std::max(i, j)}];
      (i < j ? u.first : u.second) += 1;
    }
  MeshEdgeReport r;
  for (const auto& [edge, u] : uses) {
    const int total = u.first + u.second;
    if (total == 1)
      ++r.boundary;
    else if (total > 2)
      ++r.non_manifold;
    else if (u.first == 1)
      ++r.interior;
    else
      ++r.misoriented;
  }
  return r;
}

void TriangleMesh::bounding_box(Vec3& lo, Vec3& hi) const {
  lo = hi = Vec3{};
  if (vertices.empty()) return;
  lo = hi = vertices[0];
  for (const Vec3& p : vertices)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
}

std::string TriangleMesh::check() const {
  if (normals.size() != triangles.size())
    return std::to_string(normals.size()) + " normals for " + std::to_string(triangles.size()) + " triangles";
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (!finite(vertices[i])) return "vertex " + std::to_string(i) + " is not finite";
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const auto& f = triangles[t];
    for (int k : f)
      if (k < 0 || k >= num_vertices())
        return "triangle " + std::to_string(t) + " has vertex index " + std::to_string(k) + " out of range";
    const Vec3 n = raw_normal(vertices[f[0]], vertices[f[1]], vertices[f[2]]);
    const double len = norm(n);
    if (!(len > 0)) return "triangle " + std::to_string(t) + " has zero area";
    if (!(std::abs(norm(normals[t]) - 1) < 1e-9) || !(dot(n / len, normals[t]) > 1 - 1e-9))
      return "normal of triangle " + std::to_string(t) + " is not the unit normal of its vertex order";
  }
  return {};
}

// ---- files ----

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot_pos = path.find_last_of('.');
  const auto slash_pos = path.find_last_of('/');
  if (dot_pos == std::string::npos || (slash_pos != std::string::npos && dot_pos < slash_pos)) return "";
  std::string ext = path.substr(dot_pos + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::uint32_t read_u32_le(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

float read_f32_le(const unsigned char* p) {
  const std::uint32_t u = read_u32_le(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void write_u32_le(std::string& out, std::uint32_t u) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((u >> (8 * k)) & 0xff));
}

void write_f32_le(std::string& out, double x) {
  const float f = static_cast<float>(x);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  write_u32_le(out, u);
}

// The vertices of STL facets, three per triangle, unwelded.
TriangleMesh stl_binary(const std::string& bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t n = read_u32_le(p + 80);
  TriangleMesh m;
  m.vertices.reserve(3 * std::size_t(n));
  m.triangles.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const unsigned char* f = p + 84 + 50 * std::size_t(t) + 12;  // skip the facet normal
    for (int k = 0; k < 3; ++k)
      m.vertices.push_back({read_f32_le(f + 12 * k), read_f32_le(f + 12 * k + 4), read_f32_le(f + 12 * k + 8)});
    const int b = static_cast<int>(3 * t);
    m.triangles.push_back({b, b + 1, b + 2});
  }
  return m;
}

// Tokens with their line numbers.
struct Tokens {
  std::vector<std::pair<std::string, int>> items;
  std::size_t next = 0;
  bool done() const { return next >= items.size(); }
};

Tokens tokenize(const std::string& text) {
  Tokens tk;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      std::size_t j = i;
      while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
      tk.items.push_back({text.substr(i, j - i), line});
      i = j;
    }
  }
  return tk;
}

double parse_number(const std::string& s, bool& ok) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  ok = !s.empty() && end == s.c_str() + s.size() && std::isfinite(x);
  return x;
}

TriangleMesh stl_ascii(const std::string& path, const std::string& text) {
  Tokens tk = tokenize(text);
  auto fail = [&](const std::string& what) -> void {
    const int line = tk.done() ? (tk.items.empty() ? 1 : tk.items.back().second) : tk.items[tk.next].second;
    throw std::runtime_error(path + ":" + std::to_string(line) + ": " + what);
  };
  auto found = [&]() { return tk.done() ? std::string("end of file") : "'" + tk.items[tk.next].first + "'"; };
  auto expect = [&](const char* word) {
    if (tk.done() || tk.items[tk.next].first != word) fail(std::string("expected '") + word + "', found " + found());
    ++tk.next;
  };
  auto number = [&](const char* what) {
    if (tk.done()) fail(std::string("expected ") + what + ", found end of file");
    bool ok = false;
    const double x = parse_number(tk.items[tk.next].first, ok);
    if (!ok) fail(std::string("expected ") + what + ", found " + found());
    ++tk.next;
    return x;
  };
  auto skip_line = [&]() {
    const int line = tk.items[tk.next - 1].second;
    while (!tk.done() && tk.items[tk.next].second == line) ++tk.next;
  };
  TriangleMesh m;
  if (tk.done() || tk.items[0].first != "solid")
    throw std::runtime_error(path + ":1: neither binary STL (size is not 84 + 50 x the triangle count in the header) "
                                    "nor ascii STL (does not start with 'solid')");
  while (!tk.done()) {
    expect("solid");
    skip_line();  // the solid's name
    while (true) {
      if (tk.done()) fail("expected 'facet' or 'endsolid', found end of file");
      const std::string& word = tk.items[tk.next].first;
      if (word == "endsolid") {
        ++tk.next;
        skip_line();
        break;
      }
      expect("facet");
      expect("normal");
      for (int k = 0; k < 3; ++k) number("a normal component");
      expect("outer");
      expect("loop");
      const int b = m.num_vertices();
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        Vec3 p;
        p.x = number("a vertex coordinate");
        p.y = number("a vertex coordinate");
        p.z = number("a vertex coordinate");
        m.vertices.push_back(p);
      }
      expect("endloop");
      expect("endfacet");
      m.triangles.push_back({b, b + 1, b + 2});
    }
  }
  return m;
}

TriangleMesh read_stl_bytes(const std::string& path, const std::string& bytes) {
  if (bytes.size() >= 84) {
    const std::uint32_t n = read_u32_le(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    if (bytes.size() == 84 + 50 * std::size_t(n)) return stl_binary(bytes);
  }
  return stl_ascii(path, bytes);
}

// One OBJ face vertex reference ("i", "i/j", "i//k", "i/j/k"), resolved to a 0-based index.
int obj_index(const std::string& token, int num_vertices, bool& ok) {
  const std::string first = token.substr(0, token.find('/'));
  char* end = nullptr;
  const long i = std::strtol(first.c_str(), &end, 10);
  ok = !first.empty() && end == first.c_str() + first.size() && i != 0;
  if (!ok) return -1;
  return i > 0 ? static_cast<int>(i - 1) : static_cast<int>(num_vertices + i);
}

TriangleMesh read_obj_bytes(const std::string& path, const std::string& text) {
  TriangleMesh m;
  std::vector<int> triangle_line;
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  auto fail = [&](int ln, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(ln) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      std::string s[3];
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        bool ok = false;
        if (ls >> s[k]) p[k] = parse_number(s[k], ok);
        if (!ok) fail(line_number, "bad vertex: expected 'v x y z', found '" + line + "'");
      }
      m.vertices.push_back(p);
    } else if (tag == "f") {
      std::vector<int> poly;
      std::string token;
      while (ls >> token) {
        bool ok = false;
        const int i = obj_index(token, m.num_vertices(), ok);
        if (!ok) fail(line_number, "bad face vertex '" + token + "'");
        poly.push_back(i);
      }
      if (poly.size() < 3) fail(line_number, "a face needs at least 3 vertices, found " + std::to_string(poly.size()));
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
        m.triangles.push_back({poly[0], poly[k], poly[k + 1]});
        triangle_line.push_back(line_number);
      }
    }
  }
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int k : m.triangles[t])
      if (k < 0 || k >= m.num_vertices())
        fail(triangle_line[t], "face vertex index " + std::to_string(k + 1) + " out of range (the file has " +
                                   std::to_string(m.num_vertices()) + " vertices)");
  return m;
}

std::string fmt(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

}  // namespace

TriangleMesh read_triangle_mesh(const std::string& path, double scale) {
  if (!(scale > 0)) throw std::invalid_argument("read_triangle_mesh: scale must be positive (" + path + ")");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open the mesh file");
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string ext = lower_extension(path);
  TriangleMesh m;
  if (ext == "stl") {
    m = read_stl_bytes(path, bytes);
    m.weld_vertices();
  } else if (ext == "obj") {
    m = read_obj_bytes(path, bytes);
  } else {
    throw std::runtime_error(path + ": unknown mesh format '." + ext + "' (want .stl or .obj)");
  }
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (!finite(m.vertices[i])) throw std::runtime_error(path + ": vertex " + std::to_string(i) + " is not finite");
  for (Vec3& p : m.vertices) p *= scale;
  m.remove_degenerate_triangles();
  if (m.triangles.empty()) throw std::runtime_error(path + ": no (non-degenerate) triangles");
  return m;
}

void write_stl(const TriangleMesh& mesh, const std::string& path, StlFormat format, const std::string& solid_name) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  if (format == StlFormat::binary) {
    std::string bytes(80, ' ');
    bytes.replace(0, std::min<std::size_t>(80, solid_name.size()), solid_name.substr(0, 80));
    write_u32_le(bytes, static_cast<std::uint32_t>(mesh.num_triangles()));
    for (int t = 0; t < mesh.num_triangles(); ++t) {
      const Triangle tr = mesh.triangle(t);
      for (const Vec3& p : {tr.normal, tr.a, tr.b, tr.c})
        for (int d = 0; d < 3; ++d) write_f32_le(bytes, p[d]);
      bytes.push_back(0);
      bytes.push_back(0);
    }
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  } else {
    out << "solid " << solid_name << "\n";
    for (int t = 0; t < mesh.num_triangles(); ++t) {
      const Triangle tr = mesh.triangle(t);
      out << "  facet normal " << fmt(tr.normal.x) << " " << fmt(tr.normal.y) << " " << fmt(tr.normal.z) << "\n";
      out << "    outer loop\n";
      for (const Vec3& p : {tr.a, tr.b, tr.c}) out << "      vertex " << fmt(p.x) << " " << fmt(p.y) << " " << fmt(p.z) << "\n";
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid " << solid_name << "\n";
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_obj(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << "# oredem triangle mesh: " << mesh.num_vertices() << " vertices, " << mesh.num_triangles() << " triangles\n";
  for (const Vec3& p : mesh.vertices) out << "v " << fmt(p.x) << " " << fmt(p.y) << " " << fmt(p.z) << "\n";
  for (const auto& f : mesh.triangles) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

// ---- primitives ----

Quat rotation_between(const Vec3& from, const Vec3& to) {
  const Vec3 a = normalized(from), b = normalized(to);
  if (!(norm2(a) > 0) || !(norm2(b) > 0)) throw std::invalid_argument("rotation_between: zero direction");
  const double c = dot(a, b);
  if (c < -1 + 1e-15) {
    Vec3 u, v;
    perpendicular_frame(a, u, v);
    return Quat{0, u.x, u.y, u.z};
  }
  const Vec3 w = cross(a, b);
  return normalized(Quat{1 + c, w.x, w.y, w.z});
}

void perpendicular_frame(const Vec3& normal, Vec3& u, Vec3& v) {
  const Vec3 n = normalized(normal);
  if (!(norm2(n) > 0)) throw std::invalid_argument("perpendicular_frame: zero normal");
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (std::abs(n[d]) < std::abs(n[axis])) axis = d;
  Vec3 e;
  e[axis] = 1;
  u = normalized(e - dot(e, n) * n);
  v = cross(n, u);
}

TriangleMesh make_plane(const Vec3& centre, const Vec3& normal, double half_u, double half_v, const Vec3& u_direction) {
  if (!(half_u > 0) || !(half_v > 0)) throw std::invalid_argument("make_plane: half extents must be positive");
  const Vec3 n = normalized(normal);
  if (!(norm2(n) > 0)) throw std::invalid_argument("make_plane: zero normal");
  Vec3 u, v;
  perpendicular_frame(n, u, v);
  if (norm2(u_direction) > 0) {
    const Vec3 w = u_direction - dot(u_direction, n) * n;
    if (!(norm(w) > 1e-12 * norm(u_direction))) throw std::invalid_argument("make_plane: u_direction is along the normal");
    u = normalized(w);
    v = cross(n, u);
  }
  TriangleMesh m;
  m.vertices = {centre - half_u * u - half_v * v, centre + half_u * u - half_v * v, centre + half_u * u + half_v * v,
                centre - half_u * u + half_v * v};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};  // counter-clockwise about n = u x v
  m.update_normals();
  return m;
}

TriangleMesh make_box_mesh(const Vec3& centre, const Vec3& half_extents, Facing facing) {
  if (!(half_extents.x > 0) || !(half_extents.y > 0) || !(half_extents.z > 0))
    throw std::invalid_argument("make_box_mesh: half extents must be positive");
  TriangleMesh m;
  // Vertex i has coordinate sign (-1)^(bit d of i is 0) along axis d.
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(centre + Vec3{(i & 1 ? 1 : -1) * half_extents.x, (i & 2 ? 1 : -1) * half_extents.y,
                                       (i & 4 ? 1 : -1) * half_extents.z});
  // Outward quads, counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  m.update_normals();
  if (facing == Facing::inward) m.flip();
  return m;
}

TriangleMesh make_frustum_mesh(double bottom_radius, double top_radius, double height, int segments, Facing facing,
                               Ends ends) {
  if (!(bottom_radius >= 0) || !(top_radius >= 0) || !(bottom_radius + top_radius > 0))
    throw std::invalid_argument("make_frustum_mesh: radii must be >= 0 and not both zero");
  if (!(height > 0)) throw std::invalid_argument("make_frustum_mesh: height must be positive");
  if (segments < 3) throw std::invalid_argument("make_frustum_mesh: at least 3 segments");
  TriangleMesh m;
  const double r[2] = {bottom_radius, top_radius}, z[2] = {0, height};
  int ring[2];  // first vertex of each ring (a single apex vertex for a zero radius)
  for (int s = 0; s < 2; ++s) {
    ring[s] = m.num_vertices();
    if (r[s] == 0) {
      m.vertices.push_back({0, 0, z[s]});
      continue;
    }
    for (int k = 0; k < segments; ++k) m.vertices.push_back(polygon_vertex(r[s], k, segments, z[s]));
  }
  auto at = [&](int s, int k) { return r[s] == 0 ? ring[s] : ring[s] + k % segments; };
  // Lateral surface, outward (counter-clockwise seen from outside: bottom k, bottom k+1, top k+1, top k).
  for (int k = 0; k < segments; ++k) {
    const int b0 = at(0, k), b1 = at(0, k + 1), t0 = at(1, k), t1 = at(1, k + 1);
    if (r[0] > 0 && r[1] > 0) {
      m.triangles.push_back({b0, b1, t1});
      m.triangles.push_back({b0, t1, t0});
    } else if (r[1] == 0) {
      m.triangles.push_back({b0, b1, t0});
    } else {
      m.triangles.push_back({b0, t1, t0});
    }
  }
  if (ends == Ends::capped) {
    for (int s = 0; s < 2; ++s) {
      if (r[s] == 0) continue;
      const int centre = m.num_vertices();
      m.vertices.push_back({0, 0, z[s]});
      for (int k = 0; k < segments; ++k) {
        if (s == 0)
          m.triangles.push_back({centre, at(0, k + 1), at(0, k)});  // normal -z
        else
          m.triangles.push_back({centre, at(1, k), at(1, k + 1)});  // normal +z
      }
    }
  }
  m.update_normals();
  if (facing == Facing::inward) m.flip();
  return m;
}

TriangleMesh make_cylinder_mesh(double radius, double height, int segments, Facing facing, Ends ends) {
  if (!(radius > 0)) throw std::invalid_argument("make_cylinder_mesh: radius must be positive");
  return make_frustum_mesh(radius, radius, height, segments, facing, ends);
}

TriangleMesh make_disc_mesh(double radius, int segments) {
  if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("make_disc_mesh: radius must be positive");
  if (segments < 3) throw std::invalid_argument("make_disc_mesh: at least 3 segments");
  TriangleMesh m;
  for (int k = 0; k < segments; ++k) m.vertices.push_back(polygon_vertex(radius, k, segments, 0));
  m.vertices.push_back({0, 0, 0});
  for (int k = 0; k < segments; ++k) m.triangles.push_back({segments, k, (k + 1) % segments});  // normal +z
  m.update_normals();
  return m;
}

TriangleMesh make_annulus_mesh(double inner_radius, double outer_radius, int segments) {
  if (!(inner_radius > 0) || !(outer_radius > inner_radius) || !std::isfinite(outer_radius))
    throw std::invalid_argument("make_annulus_mesh: radii must satisfy 0 < inner_radius < outer_radius");
  if (segments < 3) throw std::invalid_argument("make_annulus_mesh: at least 3 segments");
  TriangleMesh m;
  for (int k = 0; k < segments; ++k) m.vertices.push_back(polygon_vertex(inner_radius, k, segments, 0));
  for (int k = 0; k < segments; ++k) m.vertices.push_back(polygon_vertex(outer_radius, k, segments, 0));
  for (int k = 0; k < segments; ++k) {
    const int i0 = k, i1 = (k + 1) % segments, o0 = segments + i0, o1 = segments + i1;
    m.triangles.push_back({i0, o0, o1});  // counter-clockwise seen from +z
    m.triangles.push_back({i0, o1, i1});
  }
  m.update_normals();
  return m;
}

std::vector<int> sharp_edge_flags(const std::vector<Triangle>& triangles, double cos_flat) {
  // Edges matched by their end points (exact coordinates: meshes share vertices).
  auto key = [](const Vec3& a, const Vec3& b) {
    std::array<double, 6> k{a.x, a.y, a.z, b.x, b.y, b.z};
    std::array<double, 6> r{b.x, b.y, b.z, a.x, a.y, a.z};
    return std::min(k, r);
  };
  std::map<std::array<double, 6>, std::vector<std::pair<int, int>>> edges;
  const int nt = static_cast<int>(triangles.size());
  auto vertex = [&](int t, int e) { return e == 0 ? triangles[t].a : e == 1 ? triangles[t].b : triangles[t].c; };
  for (int t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) edges[key(vertex(t, e), vertex(t, (e + 1) % 3))].push_back({t, e});
  std::vector<int> flags(nt, 0);
  for (const auto& [k, uses] : edges) {
    for (const auto& [t, e] : uses) {
      bool sharp = uses.size() < 2;  // a boundary edge
      for (const auto& [u, f] : uses) {
        if (u == t) continue;
        const Vec3 opposite = vertex(u, (f + 2) % 3);
        const bool flat = dot(triangles[t].normal, triangles[u].normal) >= cos_flat;
        // Convex when the neighbour bends away behind this triangle's plane.
        const bool convex = dot(triangles[t].normal, opposite - triangles[t].a) < 0;
        if (!flat && convex) sharp = true;
      }
      if (sharp) flags[t] |= 1 << e;
    }
  }
  return flags;
}

}  // namespace oredem

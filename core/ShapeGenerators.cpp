#include "core/ShapeGenerators.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/SieveSize.hpp"

namespace oredem {

ParticleShapeParams spec_particle_shape(int number) {
  switch (number) {
    case 1: return {0.8, 1.0, 25, 3.0};
    case 2: return {0.5, 0.8, 20, 4.0};
    case 3: return {0.7, 1.2, 25, 2.3};
    case 4: return {1.0, 1.0, 20, 2.0};
    default: throw std::invalid_argument("spec_particle_shape: shapes are numbered 1 to 4");
  }
}

namespace {

/// Uniform double in [0, 1) from 53 random bits (std::mt19937_64 is the same everywhere).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Vec3 random_direction(std::mt19937_64& rng) {
  const double z = 2 * uniform01(rng) - 1;
  const double phi = 2 * math::pi * uniform01(rng);
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Mitchell's best candidate: the random direction farthest from all existing ones.
Vec3 best_candidate(std::mt19937_64& rng, const std::vector<Vec3>& existing, int candidates = 32) {
  Vec3 best = random_direction(rng);
  if (existing.empty()) return best;
  double best_score = -1;
  for (int c = 0; c < candidates; ++c) {
    const Vec3 u = c == 0 ? best : random_direction(rng);
    double nearest = 4;
    for (const Vec3& e : existing) nearest = std::min(nearest, norm2(u - e));
    if (nearest > best_score) {
      best_score = nearest;
      best = u;
    }
  }
  return best;
}

/// The point of the scaled superquadric in direction u of the unit superquadric.
Vec3 on_superquadric(const Vec3& u, double p, const Vec3& semi_axes) {
  const double s = std::pow(std::pow(std::abs(u.x), p) + std::pow(std::abs(u.y), p) + std::pow(std::abs(u.z), p), 1.0 / p);
  return hadamard(u / s, semi_axes);
}

}  // namespace

ConvexPolyhedron generate_particle_shape(const ParticleShapeParams& params, std::uint64_t seed) {
  if (params.corners < 4) throw std::invalid_argument("generate_particle_shape: at least 4 corners");
  if (!(params.vertical_aspect_ratio > 0) || !(params.horizontal_aspect_ratio > 0))
    throw std::invalid_argument("generate_particle_shape: aspect ratios must be positive");
  if (!(params.superquadric_degree > 0)) throw std::invalid_argument("generate_particle_shape: degree must be positive");
  const Vec3 semi_axes{1.0, params.horizontal_aspect_ratio, params.vertical_aspect_ratio};
  const double p = params.superquadric_degree;
  std::mt19937_64 rng(seed);
  std::vector<Vec3> directions;
  if (params.corners >= 6)
    directions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (static_cast<int>(directions.size()) < params.corners) directions.push_back(best_candidate(rng, directions));
  std::vector<Vec3> points;
  for (const Vec3& u : directions) points.push_back(on_superquadric(u, p, semi_axes));
  ConvexPolyhedron hull = convex_hull(points);
  // Points that fall inside or on the hull (flat superquadrics): add more until the count holds.
  for (int extra = 0; hull.num_vertices() < params.corners && extra < 20 * params.corners; ++extra) {
    directions.push_back(best_candidate(rng, directions));
    points.push_back(on_superquadric(directions.back(), p, semi_axes));
    hull = convex_hull(points);
  }
  return hull;
}

ConvexPolyhedron make_box(double lx, double ly, double lz) {
  if (!(lx > 0 && ly > 0 && lz > 0)) throw std::invalid_argument("make_box: side lengths must be positive");
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i)
    pts.push_back({(i & 1 ? 0.5 : -0.5) * lx, (i & 2 ? 0.5 : -0.5) * ly, (i & 4 ? 0.5 : -0.5) * lz});
  return convex_hull(pts);
}

ConvexPolyhedron make_regular_polyhedron(RegularPolyhedron kind, double a) {
  if (!(a > 0)) throw std::invalid_argument("make_regular_polyhedron: edge length must be positive");
  const double phi = 0.5 * (1 + std::sqrt(5.0));
  std::vector<Vec3> pts;
  double s = 1;  // scale from the unit coordinates below to edge length a
  switch (kind) {
    case RegularPolyhedron::tetrahedron:
      pts = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
      s = a / (2 * std::sqrt(2.0));
      break;
    case RegularPolyhedron::cube:
      return make_box(a, a, a);
    case RegularPolyhedron::octahedron:
      pts = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      s = a / std::sqrt(2.0);
      break;
    case RegularPolyhedron::dodecahedron:
      for (int i = 0; i < 8; ++i) pts.push_back({i & 1 ? 1.0 : -1.0, i & 2 ? 1.0 : -1.0, i & 4 ? 1.0 : -1.0});
      for (int i = 0; i < 4; ++i) {
        const double u = (i & 1 ? 1 : -1) / phi, v = (i & 2 ? 1 : -1) * phi;
        pts.push_back({0, u, v});
        pts.push_back({u, v, 0});
        pts.push_back({v, 0, u});
      }
      s = a * phi / 2;
      break;
    case RegularPolyhedron::icosahedron:
      for (int i = 0; i < 4; ++i) {
        const double u = i & 1 ? 1.0 : -1.0, v = (i & 2 ? 1 : -1) * phi;
        pts.push_back({0, u, v});
        pts.push_back({u, v, 0});
        pts.push_back({v, 0, u});
      }
      s = a / 2;
      break;
  }
  for (Vec3& p : pts) p *= s;
  return convex_hull(pts);
}

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot_pos = path.find_last_of('.');
  std::string ext = dot_pos == std::string::npos ? "" : path.substr(dot_pos + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::vector<Vec3> read_stl(const std::string& path, const std::string& bytes) {
  std::vector<Vec3> v;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little-endian hosts
    if (bytes.size() == 84 + 50 * static_cast<std::size_t>(n)) {
      for (std::uint32_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, bytes.data() + 84 + 50 * static_cast<std::size_t>(t) + 12 + 12 * k, 12);
          v.push_back({xyz[0], xyz[1], xyz[2]});
        }
      return v;
    }
  }
  std::istringstream in(bytes);
  std::string word;
  if (!(in >> word) || word != "solid") throw std::runtime_error("read_mesh_vertices: " + path + " is neither binary nor ascii STL");
  while (in >> word)
    if (word == "vertex") {
      Vec3 p;
      if (!(in >> p.x >> p.y >> p.z)) throw std::runtime_error("read_mesh_vertices: bad vertex in " + path);
      v.push_back(p);
    }
  return v;
}

std::vector<Vec3> read_obj(const std::string& path, const std::string& bytes) {
  std::vector<Vec3> v;
  std::istringstream in(bytes);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag) || tag != "v") continue;
    Vec3 p;
    if (!(ls >> p.x >> p.y >> p.z))
      throw std::runtime_error("read_mesh_vertices: bad vertex at " + path + ":" + std::to_string(line_number));
    v.push_back(p);
  }
  return v;
}

}  // namespace

std::vector<Vec3> read_mesh_vertices(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("read_mesh_vertices: cannot open " + path);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string ext = lower_extension(path);
  std::vector<Vec3> v;
  if (ext == "stl")
    v = read_stl(path, bytes);
  else if (ext == "obj")
    v = read_obj(path, bytes);
  else
    throw std::runtime_error("read_mesh_vertices: unknown mesh format (want .stl or .obj): " + path);
  if (v.empty()) throw std::runtime_error("read_mesh_vertices: no vertices in " + path);
  return v;
}

ConvexPolyhedron shape_from_mesh_file(const std::string& path, double scale) {
  if (!(scale > 0)) throw std::invalid_argument("shape_from_mesh_file: scale must be positive");
  std::vector<Vec3> v = read_mesh_vertices(path);
  for (Vec3& p : v) p *= scale;
  return convex_hull(v, 1e-7);
}

void scale_to_sieve_size(ConvexPolyhedron& poly, double size) {
  const double current = sieve_size(poly);
  if (!(current > 0) || !(size > 0)) throw std::invalid_argument("scale_to_sieve_size: sizes must be positive");
  poly.scale(size / current);
}

}  // namespace oredem

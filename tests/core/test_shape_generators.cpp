// Generated particle shapes (spec #1-#4 and others) and mesh-file shapes.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"

using namespace oredem;

TEST_CASE("spec shapes #1-#4 have the requested corners and aspect ratios", "[core][shapes]") {
  for (int number = 1; number <= 4; ++number) {
    const ParticleShapeParams params = spec_particle_shape(number);
    for (std::uint64_t seed : {1u, 2u, 77u}) {
      const ConvexPolyhedron p = generate_particle_shape(params, seed);
      INFO("shape #" << number << " seed " << seed);
      REQUIRE(p.check().empty());
      CHECK(p.num_vertices() == params.corners);
      Vec3 lo, hi;
      p.bounding_box(lo, hi);
      const Vec3 ext = hi - lo;
      CHECK(ext.x == Approx(2).epsilon(1e-14));
      CHECK(ext.y / ext.x == Approx(params.horizontal_aspect_ratio).epsilon(1e-14));
      CHECK(ext.z / ext.x == Approx(params.vertical_aspect_ratio).epsilon(1e-14));
      // Every corner lies on the superquadric.
      const double deg = params.superquadric_degree;
      for (const Vec3& v : p.vertices)
        CHECK(std::pow(std::abs(v.x), deg) + std::pow(std::abs(v.y / params.horizontal_aspect_ratio), deg) +
                  std::pow(std::abs(v.z / params.vertical_aspect_ratio), deg) ==
              Approx(1).epsilon(1e-12));
    }
  }
  CHECK_THROWS(spec_particle_shape(5));
}

TEST_CASE("generated shapes are reproducible from the seed", "[core][shapes]") {
  const ParticleShapeParams params = spec_particle_shape(1);
  const ConvexPolyhedron a = generate_particle_shape(params, 42), b = generate_particle_shape(params, 42),
                         c = generate_particle_shape(params, 43);
  REQUIRE(a.num_vertices() == b.num_vertices());
  for (int v = 0; v < a.num_vertices(); ++v) CHECK(norm(a.vertices[v] - b.vertices[v]) == 0);
  CHECK(mass_properties(a).volume != mass_properties(c).volume);
}

TEST_CASE("other corner counts and degrees give exactly the requested corners", "[core][shapes]") {
  for (int corners : {4, 5, 6, 8, 13, 50, 120})
    for (double degree : {1.5, 2.0, 6.0}) {
      const ConvexPolyhedron p = generate_particle_shape({0.6, 1.3, corners, degree}, 9);
      INFO(corners << " corners, degree " << degree);
      REQUIRE(p.check().empty());
      CHECK(p.num_vertices() == corners);
    }
  CHECK_THROWS(generate_particle_shape({1, 1, 3, 2}, 1));
  CHECK_THROWS(generate_particle_shape({0, 1, 10, 2}, 1));
}

namespace {

/// The 12 triangles of the cube [0, s]^3, outward.
std::vector<std::array<Vec3, 3>> cube_triangles(double s) {
  std::vector<std::array<Vec3, 3>> t;
  const ConvexPolyhedron c = make_box(s, s, s);
  for (const auto& f : c.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i) {
      const Vec3 shift{0.5 * s, 0.5 * s, 0.5 * s};
      t.push_back({c.vertices[f[0]] + shift, c.vertices[f[i]] + shift, c.vertices[f[i + 1]] + shift});
    }
  return t;
}

std::string temp_path(const std::string& name) { return std::string(P_tmpdir) + "/oredem_test_" + name; }

void check_cube(const ConvexPolyhedron& p, double side) {
  REQUIRE(p.check().empty());
  CHECK(p.num_vertices() == 8);
  CHECK(p.num_faces() == 6);
  CHECK(p.num_edges() == 12);
  CHECK(mass_properties(p).volume == Approx(side * side * side).epsilon(1e-12));
}

}  // namespace

TEST_CASE("shapes from ascii STL, binary STL and OBJ files", "[core][shapes][io]") {
  const auto tris = cube_triangles(2.5);
  const std::string ascii = temp_path("cube_ascii.stl"), binary = temp_path("cube_binary.stl"), obj = temp_path("cube.obj");
  {
    std::ofstream out(ascii);
    out << "solid cube\n";
    for (const auto& t : tris) {
      out << "  facet normal 0 0 0\n    outer loop\n";
      for (const Vec3& v : t) out << "      vertex " << v.x << " " << v.y << " " << v.z << "\n";
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid cube\n";
  }
  {
    std::ofstream out(binary, std::ios::binary);
    char header[80] = {};
    std::strncpy(header, "solid binary files may start with solid too", sizeof header - 1);
    out.write(header, 80);
    const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : tris) {
      float data[12] = {};
      for (int k = 0; k < 3; ++k) {
        data[3 + 3 * k] = static_cast<float>(t[k].x);
        data[4 + 3 * k] = static_cast<float>(t[k].y);
        data[5 + 3 * k] = static_cast<float>(t[k].z);
      }
      out.write(reinterpret_cast<const char*>(data), 48);
      const std::uint16_t attribute = 0;
      out.write(reinterpret_cast<const char*>(&attribute), 2);
    }
  }
  {
    std::ofstream out(obj);
    out << "# cube\no cube\n";
    for (const auto& t : tris)
      for (const Vec3& v : t) out << "v " << v.x << " " << v.y << " " << v.z << "\n";
    out << "f 1 2 3\n";
  }
  CHECK(read_mesh_vertices(ascii).size() == 36);
  CHECK(read_mesh_vertices(binary).size() == 36);
  check_cube(shape_from_mesh_file(ascii), 2.5);
  check_cube(shape_from_mesh_file(binary, 1e-3), 2.5e-3);
  check_cube(shape_from_mesh_file(obj, 2.0), 5.0);
  CHECK_THROWS(read_mesh_vertices(temp_path("does_not_exist.stl")));
  CHECK_THROWS(read_mesh_vertices(temp_path("cube.ply")));
  std::remove(ascii.c_str());
  std::remove(binary.c_str());
  std::remove(obj.c_str());
}

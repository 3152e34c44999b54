// Wall triangle meshes: generated primitives, STL (ascii, binary) and OBJ files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/TriangleMesh.hpp"

using namespace oredem;

namespace {

namespace fs = std::filesystem;

/// A fresh temporary directory for one test case, removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag) {
    // The process id keeps concurrent runs (ctest runs this executable on 1 and 2 threads) apart.
    path = fs::temp_directory_path() / ("oredem_test_wall_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// The message of the exception \p f throws (empty if none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

Vec3 triangle_centroid(const TriangleMesh& m, int t) {
  const Triangle tr = m.triangle(t);
  return (tr.a + tr.b + tr.c) / 3.0;
}

/// Area of a regular n-gon inscribed in a circle of radius r.
double polygon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2 * math::pi / n); }

bool same_bits(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

void require_closed_and_balanced(const TriangleMesh& m) {
  REQUIRE(m.check().empty());
  const MeshEdgeReport e = m.edge_report();
  CHECK(e.boundary == 0);
  CHECK(e.misoriented == 0);
  CHECK(e.non_manifold == 0);
  CHECK(e.closed());
  // Every edge shared by exactly two triangles: E = 3 F / 2.
  CHECK(2 * e.interior == 3 * m.num_triangles());
  CHECK(norm(m.area_vector()) <= 1e-13 * m.area());
}

}  // namespace

TEST_CASE("box mesh: closed, normals inward or outward as asked, volume by the divergence theorem", "[wall][mesh]") {
  const Vec3 centre{0.3, -1.0, 2.0}, half{0.5, 0.25, 1.5};
  const double volume = 8 * half.x * half.y * half.z;
  for (Facing facing : {Facing::outward, Facing::inward}) {
    const TriangleMesh m = make_box_mesh(centre, half, facing);
    INFO((facing == Facing::outward ? "outward" : "inward"));
    CHECK(m.num_vertices() == 8);
    CHECK(m.num_triangles() == 12);
    require_closed_and_balanced(m);
    const double sign = facing == Facing::outward ? 1 : -1;
    CHECK(m.signed_volume() == Approx(sign * volume).epsilon(1e-14));
    CHECK(m.area() == Approx(8 * (half.x * half.y + half.y * half.z + half.x * half.z)).epsilon(1e-14));
    for (int t = 0; t < m.num_triangles(); ++t) {
      // Axis-aligned unit normals pointing away from (outward) or towards (inward) the centre.
      const Vec3 n = m.normals[t];
      CHECK(std::abs(n.x) + std::abs(n.y) + std::abs(n.z) == Approx(1).epsilon(1e-15));
      CHECK(sign * dot(n, triangle_centroid(m, t) - centre) > 0);
    }
  }
  CHECK_THROWS_AS(make_box_mesh(centre, {1, 0, 1}), std::invalid_argument);
}

TEST_CASE("cylinder mesh: capped is closed with the polygonal volume, open has two rims", "[wall][mesh]") {
  const double r = 0.2, h = 0.35;
  for (int n : {3, 8, 64}) {
    const double exact = polygon_area(r, n) * h;
    const double analytic = math::pi * r * r * h;
    const double bound = math::square(2 * math::pi / n) / 6;  // 1 - sin(x)/x <= x^2 / 6
    for (Facing facing : {Facing::outward, Facing::inward}) {
      INFO("segments " << n << (facing == Facing::outward ? " outward" : " inward"));
      const double sign = facing == Facing::outward ? 1 : -1;
      const TriangleMesh capped = make_cylinder_mesh(r, h, n, facing, Ends::capped);
      CHECK(capped.num_triangles() == 4 * n);
      require_closed_and_balanced(capped);
      CHECK(capped.signed_volume() == Approx(sign * exact).epsilon(1e-13));
      CHECK(std::abs(sign * capped.signed_volume() - analytic) <= bound * analytic);
      CHECK(sign * capped.signed_volume() < analytic);  // inscribed polygons

      const TriangleMesh open = make_cylinder_mesh(r, h, n, facing, Ends::open);
      REQUIRE(open.check().empty());
      CHECK(open.num_triangles() == 2 * n);
      const MeshEdgeReport e = open.edge_report();
      CHECK(e.boundary == 2 * n);
      CHECK(e.misoriented == 0);
      CHECK(e.non_manifold == 0);
      for (int t = 0; t < open.num_triangles(); ++t) {
        const Vec3 c = triangle_centroid(open, t), radial{c.x, c.y, 0};
        CHECK(open.normals[t].z == Approx(0).margin(1e-15));
        CHECK(sign * dot(open.normals[t], radial) > 0);
      }
    }
  }
  CHECK_THROWS_AS(make_cylinder_mesh(0.1, 0.1, 2, Facing::outward, Ends::open), std::invalid_argument);
  CHECK_THROWS_AS(make_cylinder_mesh(0.1, -1, 8, Facing::outward, Ends::open), std::invalid_argument);
}

TEST_CASE("frustum mesh: closed frustums and cones with the polygonal volume and consistent normals", "[wall][mesh]") {
  const double h = 0.15;
  const int n = 48;
  const double bound = math::square(2 * math::pi / n) / 6;
  for (auto [r0, r1] : {std::pair{0.16, 0.06}, std::pair{0.05, 0.2}, std::pair{0.1, 0.0}, std::pair{0.0, 0.1}}) {
    const double a0 = polygon_area(r0, n), a1 = polygon_area(r1, n);
    const double exact = h / 3 * (a0 + a1 + std::sqrt(a0 * a1));  // similar polygons
    const double analytic = math::pi * h / 3 * (r0 * r0 + r1 * r1 + r0 * r1);
    for (Facing facing : {Facing::outward, Facing::inward}) {
      INFO("radii " << r0 << " " << r1 << (facing == Facing::outward ? " outward" : " inward"));
      const double sign = facing == Facing::outward ? 1 : -1;
      const TriangleMesh m = make_frustum_mesh(r0, r1, h, n, facing, Ends::capped);
      require_closed_and_balanced(m);
      CHECK(m.signed_volume() == Approx(sign * exact).epsilon(1e-13));
      CHECK(std::abs(sign * m.signed_volume() - analytic) <= bound * analytic);
      Vec3 lo, hi;
      m.bounding_box(lo, hi);
      CHECK(lo.z == 0);
      CHECK(hi.z == h);
      // Lateral normals: away from the axis (outward), with the slope's vertical component.
      const double slope_z = (r0 - r1) / std::hypot(h, r0 - r1);
      for (int t = 0; t < m.num_triangles(); ++t) {
        const Vec3 c = triangle_centroid(m, t);
        if (c.z <= 0 || c.z >= h) continue;  // caps
        const Vec3 radial{c.x, c.y, 0};
        CHECK(sign * dot(m.normals[t], radial) > 0);
        CHECK(sign * m.normals[t].z == Approx(slope_z).margin(0.01));
      }
    }
  }
  // Open cone mantle (outward) and concave (inward): one rim each for a frustum.
  const TriangleMesh mantle = make_frustum_mesh(0.1639, 0.06, 0.1, 32, Facing::outward, Ends::open);
  CHECK(mantle.edge_report().boundary == 64);
  CHECK_THROWS_AS(make_frustum_mesh(0, 0, 1, 8, Facing::outward, Ends::open), std::invalid_argument);
}

TEST_CASE("plane mesh: a rectangle of two triangles facing the normal", "[wall][mesh]") {
  const Vec3 c{1, 2, 3};
  const TriangleMesh z = make_plane(c, {0, 0, 2}, 0.5, 0.25);
  REQUIRE(z.check().empty());
  CHECK(z.num_triangles() == 2);
  CHECK(z.area() == Approx(0.5).epsilon(1e-15));
  for (const Vec3& n : z.normals) CHECK(norm(n - Vec3{0, 0, 1}) < 1e-15);
  Vec3 lo, hi;
  z.bounding_box(lo, hi);  // u = +x (half 0.5), v = +y (half 0.25)
  CHECK(norm(lo - Vec3{0.5, 1.75, 3}) < 1e-15);
  CHECK(norm(hi - Vec3{1.5, 2.25, 3}) < 1e-15);
  const MeshEdgeReport e = z.edge_report();
  CHECK(e.boundary == 4);
  CHECK(e.interior == 1);

  // Tilted plane with a given u direction.
  const Vec3 n = normalized(Vec3{1, 1, 0});
  const TriangleMesh t = make_plane(Vec3{}, n, 2, 1, Vec3{0, 0, 1});
  REQUIRE(t.check().empty());
  for (const Vec3& m : t.normals) CHECK(norm(m - n) < 1e-15);
  t.bounding_box(lo, hi);
  CHECK(hi.z == Approx(2));
  CHECK(t.area() == Approx(8));
  Vec3 u, v;
  perpendicular_frame(n, u, v);
  CHECK(dot(cross(u, v), n) == Approx(1));
  CHECK(dot(u, n) == Approx(0).margin(1e-15));
  CHECK_THROWS_AS(make_plane(c, {0, 0, 1}, 1, 1, {0, 0, 1}), std::invalid_argument);
  CHECK_THROWS_AS(make_plane(c, {0, 0, 0}, 1, 1), std::invalid_argument);
}

TEST_CASE("disc mesh: a regular polygon fanned about its centre, facing +z", "[wall][mesh]") {
  const double r = 0.07;
  for (int n : {3, 7, 48}) {
    INFO("segments " << n);
    const TriangleMesh m = make_disc_mesh(r, n);
    REQUIRE(m.check().empty());
    CHECK(m.num_vertices() == n + 1);
    CHECK(m.num_triangles() == n);
    CHECK(m.area() == Approx(polygon_area(r, n)).epsilon(1e-14));
    for (const Vec3& nt : m.normals) CHECK(norm(nt - Vec3{0, 0, 1}) < 1e-15);
    const MeshEdgeReport e = m.edge_report();
    CHECK(e.boundary == n);
    CHECK(e.interior == n);
    CHECK(e.misoriented == 0);
    for (int k = 0; k < n; ++k) CHECK(norm(m.vertices[k]) == Approx(r).epsilon(1e-15));
    CHECK(m.vertices[0].x == r);  // vertex 0 on +x
    CHECK(m.vertices[1].y > 0);   // then towards +y
  }
  CHECK_THROWS_AS(make_disc_mesh(0, 8), std::invalid_argument);
  CHECK_THROWS_AS(make_disc_mesh(0.1, 2), std::invalid_argument);
}

TEST_CASE("annulus mesh: a ring facing +z whose hole a disc of the inner radius fills exactly", "[wall][mesh]") {
  const double ri = 0.03, ro = 0.11;
  for (int n : {3, 16, 48}) {
    INFO("segments " << n);
    const TriangleMesh a = make_annulus_mesh(ri, ro, n);
    REQUIRE(a.check().empty());
    CHECK(a.num_vertices() == 2 * n);
    CHECK(a.num_triangles() == 2 * n);
    CHECK(a.area() == Approx(polygon_area(ro, n) - polygon_area(ri, n)).epsilon(1e-14));
    for (const Vec3& nt : a.normals) CHECK(norm(nt - Vec3{0, 0, 1}) < 1e-15);
    const MeshEdgeReport e = a.edge_report();
    CHECK(e.boundary == 2 * n);  // the rim and the hole
    CHECK(e.misoriented == 0);
    CHECK(e.non_manifold == 0);

    // The disc of the inner radius has the hole's vertices bit for bit, and the two together
    // are one polygon of the outer radius without a seam: the disc's rim edges are the
    // annulus's hole edges run the other way.
    const TriangleMesh d = make_disc_mesh(ri, n);
    for (int k = 0; k < n; ++k) {
      CHECK(same_bits(a.vertices[k], d.vertices[k]));
      CHECK(norm(a.vertices[n + k]) == Approx(ro).epsilon(1e-15));
    }
    TriangleMesh plugged = a;
    plugged.append(d);
    plugged.weld_vertices();
    CHECK(plugged.num_vertices() == 2 * n + 1);
    CHECK(plugged.edge_report().boundary == n);
    CHECK(plugged.edge_report().misoriented == 0);
    CHECK(plugged.area() == Approx(polygon_area(ro, n)).epsilon(1e-14));

    // The rim is a frustum's bottom ring of the outer radius (a flat floor meets a mantle).
    const TriangleMesh mantle = make_cylinder_mesh(ro, 0.2, n, Facing::inward, Ends::open);
    for (int k = 0; k < n; ++k) CHECK(same_bits(a.vertices[n + k], mantle.vertices[k]));

    // Placed along another normal by the same transform, they still coincide exactly.
    const Quat q = rotation_between({0, 0, 1}, normalized(Vec3{1, -2, 0.5}));
    TriangleMesh at = a, dt = d;
    at.transform(q, {0.1, 0.2, -0.3});
    dt.transform(q, {0.1, 0.2, -0.3});
    for (int k = 0; k < n; ++k) CHECK(same_bits(at.vertices[k], dt.vertices[k]));
    for (const Vec3& nt : at.normals) CHECK(norm(nt - normalized(Vec3{1, -2, 0.5})) < 1e-14);
  }
  CHECK_THROWS_AS(make_annulus_mesh(0.1, 0.1, 8), std::invalid_argument);
  CHECK_THROWS_AS(make_annulus_mesh(0, 0.1, 8), std::invalid_argument);
  CHECK_THROWS_AS(make_annulus_mesh(0.05, 0.1, 2), std::invalid_argument);
}

TEST_CASE("rotation_between and transform place a primitive along another axis", "[wall][mesh]") {
  for (const Vec3& to : {Vec3{1, 0, 0}, Vec3{0, 0, 1}, Vec3{0, 0, -1}, normalized(Vec3{1, -2, 3})}) {
    const Quat q = rotation_between({0, 0, 1}, to);
    CHECK(norm(rotate(q, Vec3{0, 0, 1}) - to) < 1e-15);
    TriangleMesh m = make_cylinder_mesh(0.1, 1, 16, Facing::outward, Ends::capped);
    const double v = m.signed_volume();
    m.transform(q, {1, 2, 3});
    REQUIRE(m.check().empty());
    CHECK(m.signed_volume() == Approx(v).epsilon(1e-12));
  }
}

TEST_CASE("STL ascii and binary round trips; binary detected by content", "[wall][mesh][io]") {
  TempDir dir("stl");
  // Coordinates exact in float, in mm, read back in m.
  TriangleMesh box = make_box_mesh({10, 20, 30}, {5, 2.5, 1.25}, Facing::outward);
  for (StlFormat format : {StlFormat::ascii, StlFormat::binary}) {
    const std::string path = dir.file(format == StlFormat::ascii ? "box_ascii.stl" : "box_binary.STL");
    write_stl(box, path, format, "box");
    const TriangleMesh m = read_triangle_mesh(path, 1e-3);
    INFO(path);
    REQUIRE(m.check().empty());
    CHECK(m.num_vertices() == 8);  // welded
    CHECK(m.num_triangles() == 12);
    require_closed_and_balanced(m);
    CHECK(m.signed_volume() == Approx(box.signed_volume() * 1e-9).epsilon(1e-14));
    for (int t = 0; t < 12; ++t) {
      const Triangle a = m.triangle(t), b = box.triangle(t);
      CHECK(norm(a.a - 1e-3 * b.a) < 1e-15);
      CHECK(norm(a.b - 1e-3 * b.b) < 1e-15);
      CHECK(norm(a.c - 1e-3 * b.c) < 1e-15);
      CHECK(norm(a.normal - b.normal) < 1e-15);
    }
  }
  // A binary file whose header starts with "solid" is still binary (size rule).
  const std::string tricky = dir.file("tricky.stl");
  write_stl(box, tricky, StlFormat::binary, "solid box exported by a CAD tool");
  CHECK(read_triangle_mesh(tricky).num_triangles() == 12);
  // Double precision survives the ascii writer.
  TriangleMesh cyl = make_cylinder_mesh(0.1234567891234, 0.3, 12, Facing::inward, Ends::capped);
  write_stl(cyl, dir.file("cyl.stl"), StlFormat::ascii);
  const TriangleMesh c = read_triangle_mesh(dir.file("cyl.stl"));
  CHECK(c.num_vertices() == cyl.num_vertices());
  CHECK(c.signed_volume() == Approx(cyl.signed_volume()).epsilon(1e-15));
  require_closed_and_balanced(c);
}

TEST_CASE("STL files: vertex order decides the normal, degenerate facets dropped, clear errors", "[wall][mesh][io]") {
  TempDir dir("stl_err");
  // The stored normal is wrong (points down); the vertex order says +z. One degenerate facet.
  write_text(dir.file("a.stl"),
             "solid test\n"
             "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
             "facet normal 0 0 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 2 0 0\n endloop\nendfacet\n"
             "endsolid test\n");
  const TriangleMesh m = read_triangle_mesh(dir.file("a.stl"));
  REQUIRE(m.num_triangles() == 1);
  CHECK(norm(m.normals[0] - Vec3{0, 0, 1}) < 1e-15);

  write_text(dir.file("bad.stl"),
             "solid test\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertx 0 1 0\n");
  std::string msg = error_of([&] { read_triangle_mesh(dir.file("bad.stl")); });
  CHECK_THAT(msg, Catch::Contains("bad.stl:6: expected 'vertex', found 'vertx'"));

  write_text(dir.file("num.stl"), "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 zero\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("num.stl")); });
  CHECK_THAT(msg, Catch::Contains("num.stl:4: expected a vertex coordinate, found 'zero'"));

  write_text(dir.file("short.stl"), "solid t\nfacet normal 0 0 1\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("short.stl")); });
  CHECK_THAT(msg, Catch::Contains("expected 'outer', found end of file"));

  write_text(dir.file("junk.stl"), std::string(100, 'x'));
  msg = error_of([&] { read_triangle_mesh(dir.file("junk.stl")); });
  CHECK_THAT(msg, Catch::Contains("junk.stl:1: neither binary STL"));

  msg = error_of([&] { read_triangle_mesh(dir.file("missing.stl")); });
  CHECK_THAT(msg, Catch::Contains("missing.stl: cannot open"));
  write_text(dir.file("mesh.ply"), "ply\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("mesh.ply")); });
  CHECK_THAT(msg, Catch::Contains("unknown mesh format '.ply'"));
  CHECK_THROWS_AS(read_triangle_mesh(dir.file("a.stl"), 0.0), std::invalid_argument);
}

TEST_CASE("OBJ files: v/f lines, fan triangulation, index forms, round trip, errors", "[wall][mesh][io]") {
  TempDir dir("obj");
  // A unit cube in mm: quads in all index forms (positive, negative, with texture/normal refs).
  write_text(dir.file("cube.obj"),
             "# cube\nmtllib x.mtl\no cube\n"
             "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 0 0 10\nv 10 0 10\nv 10 10 10\nv 0 10 10\n"
             "vt 0 0\nvn 0 0 1\ns off\n"
             "f 1 4 3 2\n"              // bottom, normal -z
             "f 5/1 6/1 7/1 8/1\n"      // top, +z
             "f 1//1 2//1 6//1 5//1\n"  // y = 0, -y
             "f -5/1/1 -1/1/1 -2/1/1 -6/1/1\n"  // y = 10: vertices 4 8 7 3, +y
             "f 1 5 8 4\n"              // x = 0, -x
             "f 2 3 7 6\n");            // x = 10, +x
  const TriangleMesh m = read_triangle_mesh(dir.file("cube.obj"), 1e-3);
  REQUIRE(m.check().empty());
  CHECK(m.num_triangles() == 12);
  require_closed_and_balanced(m);
  CHECK(m.signed_volume() == Approx(1e-6).epsilon(1e-13));

  // A pentagon fan-triangulated from its first vertex.
  write_text(dir.file("penta.obj"), "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 2 0\nv -0.5 1 0\nf 1 2 3 4 5\n");
  const TriangleMesh p = read_triangle_mesh(dir.file("penta.obj"));
  REQUIRE(p.num_triangles() == 3);
  CHECK(p.triangles[0] == std::array<int, 3>{0, 1, 2});
  CHECK(p.triangles[2] == std::array<int, 3>{0, 3, 4});
  for (const Vec3& n : p.normals) CHECK(norm(n - Vec3{0, 0, 1}) < 1e-15);

  // Round trip of a generated frustum.
  const TriangleMesh f = make_frustum_mesh(0.16, 0.06, 0.15, 24, Facing::inward, Ends::capped);
  write_obj(f, dir.file("f.obj"));
  const TriangleMesh g = read_triangle_mesh(dir.file("f.obj"));
  REQUIRE(g.num_vertices() == f.num_vertices());
  REQUIRE(g.num_triangles() == f.num_triangles());
  for (int v = 0; v < f.num_vertices(); ++v) CHECK(norm(g.vertices[v] - f.vertices[v]) == 0);
  CHECK(g.triangles == f.triangles);

  write_text(dir.file("range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n");
  std::string msg = error_of([&] { read_triangle_mesh(dir.file("range.obj")); });
  CHECK_THAT(msg, Catch::Contains("range.obj:5: face vertex index 4 out of range"));
  write_text(dir.file("two.obj"), "v 0 0 0\nv 1 0 0\nf 1 2\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("two.obj")); });
  CHECK_THAT(msg, Catch::Contains("two.obj:3: a face needs at least 3 vertices"));
  write_text(dir.file("v.obj"), "v 0 0\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("v.obj")); });
  CHECK_THAT(msg, Catch::Contains("v.obj:1: bad vertex"));
  write_text(dir.file("idx.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("idx.obj")); });
  CHECK_THAT(msg, Catch::Contains("idx.obj:4: bad face vertex 'x'"));
  write_text(dir.file("empty.obj"), "v 0 0 0\n");
  msg = error_of([&] { read_triangle_mesh(dir.file("empty.obj")); });
  CHECK_THAT(msg, Catch::Contains("no (non-degenerate) triangles"));
}

TEST_CASE("edge report finds misoriented and non-manifold edges", "[wall][mesh]") {
  TriangleMesh m = make_box_mesh({}, {1, 1, 1}, Facing::outward);
  std::swap(m.triangles[0][1], m.triangles[0][2]);  // one triangle flipped
  m.update_normals();
  CHECK(m.edge_report().misoriented == 3);
  CHECK_FALSE(m.edge_report().closed());
  TriangleMesh n = make_box_mesh({}, {1, 1, 1}, Facing::outward);
  n.triangles.push_back(n.triangles[0]);
  n.update_normals();
  CHECK(n.edge_report().non_manifold == 3);
  n.normals[0] = -n.normals[0];
  CHECK_THAT(n.check(), Catch::Contains("normal of triangle 0"));
}

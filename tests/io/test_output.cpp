// ParticleOutput: world vertices, connectivity and data of known particles read back with the HDF5
// API; the XDMF sidecars parsed and every DataItem checked against the dataset it names.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/ShapeGenerators.hpp"
#include "io/ParticleOutput.hpp"
#include "tests/io/test_output_hdf5.hpp"

using namespace oredem;
using namespace oredem_test_io;

namespace oredem_test_output {

struct Scene {
  ShapeStore shapes;
  ParticleStore particles;
  PrincipalFrameChange cube_frame, box_frame;
  int cube = 0, sphere = 0, box = 0;
  Quat qz = Quat::from_axis_angle({0, 0, 1}, 0.5 * math::pi);

  /// Slots: 0 cube of side 1 at (1,2,3) turned 90 deg about z; 1 dead; 2 sphere r = 0.25 at
  /// (-1,0,0); 3 box 1 x 2 x 3 at the origin turned 90 deg about z. Ids 0..3.
  Scene() {
    cube = shapes.add(make_box(1, 1, 1), &cube_frame);
    sphere = shapes.add_sphere(0.25);
    box = shapes.add(make_box(1, 2, 3), &box_frame);
    shapes.upload();
    ParticleInit a;  // the input's placement composed with the turn: world = (1,2,3) + qz * input
    a.position = Vec3{1, 2, 3} + rotate(qz, cube_frame.centroid);
    a.orientation = qz * cube_frame.rotation;
    a.velocity = {3, 4, 0};
    a.angular_velocity = {0, 0, 2};
    a.mass = 2;
    a.size = 1;
    a.shape = cube;
    a.material = 1;
    ParticleInit dead = a;
    ParticleInit c;
    c.position = {-1, 0, 0};
    c.velocity = {0, 0, -1};
    c.orientation = Quat::from_axis_angle({1, 1, 0}, 0.3);
    c.mass = 1;
    c.size = 0.5;
    c.shape = sphere;
    c.material = 2;
    c.origin = 7;
    ParticleInit d;
    d.position = rotate(qz, box_frame.centroid);
    d.orientation = qz * box_frame.rotation;
    d.mass = 6;
    d.size = 2;
    d.shape = box;
    d.material = 3;
    particles.insert({a, dead, c, d});
    particles.remove({1});
  }
};

Vec3 point(const Dataset& d, std::size_t i) { return {d.doubles[3 * i], d.doubles[3 * i + 1], d.doubles[3 * i + 2]}; }

/// Every DataItem of an XDMF file names an existing dataset of the dimensions it states.
void check_data_items(const XmlElement& e, const std::string& dir, int& count) {
  if (e.name == "DataItem") {
    REQUIRE(e.at("Format") == "HDF");
    const std::string ref = trim(e.text);
    const std::size_t colon = ref.find(':');
    REQUIRE(colon != std::string::npos);
    const Dataset d = read_dataset(dir + "/" + ref.substr(0, colon), ref.substr(colon + 1));
    CHECK(d.dims == parse_dims(e.at("Dimensions")));
    if (d.size() > 0) CHECK((e.at("NumberType") == "Int") == !d.ints.empty());
    CHECK(e.at("Precision") == (e.at("NumberType") == "Float" ? "8" : e.at("Precision")));
    ++count;
  }
  for (const auto& c : e.children) check_data_items(*c, dir, count);
}

/// The Temporal collection of an XDMF file, after the common checks.
const XmlElement& temporal(const XmlElement& root) {
  REQUIRE(root.name == "Xdmf");
  REQUIRE(root.at("Version") == "2.0");
  const XmlElement& grid = root.one("Domain").one("Grid");
  REQUIRE(grid.at("GridType") == "Collection");
  REQUIRE(grid.at("CollectionType") == "Temporal");
  return grid;
}

}  // namespace oredem_test_output

using namespace oredem_test_output;

TEST_CASE("output: particle polyhedra in world coordinates, read back with HDF5", "[io][output]") {
  TempDir dir("output-particles");
  Scene scene;
  ParticleOutput out(dir.path.string() + "/run");
  out.write_particles(0.0, scene.particles, scene.shapes);
  const std::string h5 = dir / "run/particles_000000.h5";

  const Dataset points = read_dataset(h5, "/points_m");
  const Dataset topology = read_dataset(h5, "/topology");
  const int nv = 8 + ParticleOutput::sphere_vertices + 8, nf = 6 + ParticleOutput::sphere_faces + 6;
  REQUIRE(points.dims == std::vector<hsize_t>{hsize_t(nv), 3});
  REQUIRE(topology.dims == std::vector<hsize_t>{hsize_t(6 * 6 + 5 * ParticleOutput::sphere_faces + 6 * 6)});
  CHECK(read_double_attribute(h5, "/", "time_s") == 0.0);

  SECTION("cube vertices: (1,2,3) + (+-0.5)^3, each corner once, x + rotate(q, body vertex)") {
    std::set<int> corners;
    const HostShapeAccessor h = scene.shapes.host_accessor();
    const ConvexShapeView body = h.view(scene.cube);
    auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), scene.particles.position);
    auto q = Kokkos::create_mirror_view_and_copy(HostSpace(), scene.particles.orientation);
    for (int i = 0; i < 8; ++i) {
      const Vec3 r = point(points, i) - Vec3{1, 2, 3};
      for (int k = 0; k < 3; ++k) CHECK(std::fabs(std::fabs(r[k]) - 0.5) < 1e-12);
      corners.insert((r.x > 0) + 2 * (r.y > 0) + 4 * (r.z > 0));
      const Vec3 expected = x(0) + rotate(q(0), body.vertices[i]);
      CHECK(norm(point(points, i) - expected) < 1e-14);
    }
    CHECK(corners.size() == 8);
  }
  SECTION("box 1 x 2 x 3 turned 90 deg about z: half extents 1, 0.5, 1.5 along x, y, z") {
    std::set<int> corners;
    for (int i = 8 + ParticleOutput::sphere_vertices; i < nv; ++i) {
      const Vec3 r = point(points, i);
      CHECK(std::fabs(std::fabs(r.x) - 1.0) < 1e-12);
      CHECK(std::fabs(std::fabs(r.y) - 0.5) < 1e-12);
      CHECK(std::fabs(std::fabs(r.z) - 1.5) < 1e-12);
      corners.insert((r.x > 0) + 2 * (r.y > 0) + 4 * (r.z > 0));
    }
    CHECK(corners.size() == 8);
  }
  SECTION("sphere: icosphere vertices on the radius") {
    for (int i = 8; i < 8 + ParticleOutput::sphere_vertices; ++i)
      CHECK(std::fabs(norm(point(points, i) - Vec3{-1, 0, 0}) - 0.25) < 1e-12);
  }
  SECTION("connectivity: Mixed polygons, planar outward loops within each particle's vertices") {
    const Vec3 centres[3] = {{1, 2, 3}, {-1, 0, 0}, {0, 0, 0}};
    const int first[4] = {0, 8, 8 + ParticleOutput::sphere_vertices, nv};
    const int faces[3] = {6, ParticleOutput::sphere_faces, 6};
    std::vector<int> uses(nv, 0);
    std::size_t c = 0;
    for (int p = 0; p < 3; ++p) {
      for (int f = 0; f < faces[p]; ++f) {
        REQUIRE(c + 2 <= topology.ints.size());
        REQUIRE(topology.ints[c] == 3);  // XDMF polygon
        const int n = static_cast<int>(topology.ints[c + 1]);
        CHECK(n == (p == 1 ? 3 : 4));
        std::vector<Vec3> loop;
        for (int j = 0; j < n; ++j) {
          const auto v = topology.ints[c + 2 + j];
          REQUIRE(v >= first[p]);
          REQUIRE(v < first[p + 1]);
          ++uses[v];
          loop.push_back(point(points, v));
        }
        const Vec3 normal = cross(loop[1] - loop[0], loop[2] - loop[0]);
        CHECK(dot(normal, loop[0] - centres[p]) > 0);  // counter-clockwise seen from outside
        for (const Vec3& v : loop) CHECK(std::fabs(dot(normal, v - loop[0])) < 1e-12);
        c += 2 + n;
      }
    }
    CHECK(c == topology.ints.size());
    for (int i = 0; i < 8; ++i) CHECK(uses[i] == 3);  // each cube corner on three faces
    for (int i = 8; i < 8 + ParticleOutput::sphere_vertices; ++i) CHECK((uses[i] == 5 || uses[i] == 6));
  }
  SECTION("cell data per face and particle data per live particle") {
    const Dataset id = read_dataset(h5, "/face_particle_id");
    const Dataset origin = read_dataset(h5, "/face_origin_id");
    const Dataset material = read_dataset(h5, "/face_material");
    const Dataset size = read_dataset(h5, "/face_size_m");
    const Dataset speed = read_dataset(h5, "/face_speed_m_per_s");
    REQUIRE(id.dims == std::vector<hsize_t>{hsize_t(nf)});
    for (int f = 0; f < nf; ++f) {
      const int p = f < 6 ? 0 : (f < 6 + ParticleOutput::sphere_faces ? 1 : 2);
      const std::int64_t ids[3] = {0, 2, 3}, origins[3] = {0, 7, 3}, materials[3] = {1, 2, 3};
      const double sizes[3] = {1, 0.5, 2}, speeds[3] = {5, 1, 0};
      CHECK(id.ints[f] == ids[p]);
      CHECK(origin.ints[f] == origins[p]);
      CHECK(material.ints[f] == materials[p]);
      CHECK(size.doubles[f] == sizes[p]);
      CHECK(speed.doubles[f] == Approx(speeds[p]).margin(1e-15));
    }
    const Dataset pv = read_dataset(h5, "/point_velocity_m_per_s");
    REQUIRE(pv.dims == points.dims);
    for (int i = 0; i < 8; ++i) {  // v + w x r with w = 2 e_z
      const Vec3 r = point(points, i) - Vec3{1, 2, 3};
      CHECK(norm(point(pv, i) - (Vec3{3, 4, 0} + cross(Vec3{0, 0, 2}, r))) < 1e-12);
    }
    CHECK(read_dataset(h5, "/particle_id").ints == std::vector<std::int64_t>{0, 2, 3});
    CHECK(read_dataset(h5, "/particle_origin_id").ints == std::vector<std::int64_t>{0, 7, 3});
    const Dataset pos = read_dataset(h5, "/particle_position_m");
    REQUIRE(pos.dims == std::vector<hsize_t>{3, 3});
    CHECK(norm(point(pos, 0) - Vec3{1, 2, 3}) < 1e-15);
    CHECK(norm(point(pos, 1) - Vec3{-1, 0, 0}) == 0);
    const Dataset vel = read_dataset(h5, "/particle_velocity_m_per_s");
    CHECK(norm(point(vel, 0) - Vec3{3, 4, 0}) == 0);
    const Dataset w = read_dataset(h5, "/particle_angular_velocity_rad_per_s");
    CHECK(norm(point(w, 0) - Vec3{0, 0, 2}) == 0);
    CHECK(read_dataset(h5, "/particle_speed_m_per_s").doubles[0] == 5.0);
  }
}

TEST_CASE("output: XDMF sidecars are well-formed, list every frame and name the right datasets", "[io][output]") {
  TempDir dir("output-xdmf");
  Scene scene;
  ParticleOutput out(dir.path.string());
  const std::vector<Triangle> walls = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                                       {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}},
                                       {{0, 0, 2}, {0, 1, 2}, {1, 0, 2}, {0, 0, -1}}};
  const std::vector<int> wall_ids = {0, 0, 5};
  out.write_particles(0.0, scene.particles, scene.shapes);
  out.write_walls(0.0, walls, wall_ids);
  // A half-finished run: the sidecar after one frame already opens.
  CHECK(temporal(*parse_xml_file(dir / "particles.xmf")).all("Grid").size() == 1);

  // Second frame: the cube moved by (0, 0, 1), one wall triangle lifted.
  auto x = Kokkos::create_mirror_view_and_copy(HostSpace(), scene.particles.position);
  x(0) += Vec3{0, 0, 1};
  Kokkos::deep_copy(scene.particles.position, x);
  out.write_particles(0.25, scene.particles, scene.shapes);
  std::vector<Triangle> moved = walls;
  moved[2].a.z = moved[2].b.z = moved[2].c.z = 2.5;
  Kokkos::View<const Triangle*, HostSpace> moved_view(moved.data(), moved.size());
  out.write_walls(0.25, moved_view, wall_ids);
  CHECK(out.num_particle_frames() == 2);
  CHECK(out.num_wall_frames() == 2);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))  // no temporary left behind
    CHECK(entry.path().extension() != ".tmp");

  const Dataset p1 = read_dataset(dir / "particles_000001.h5", "/points_m");
  const Dataset p0 = read_dataset(dir / "particles_000000.h5", "/points_m");
  for (int i = 0; i < 8; ++i) CHECK(norm(point(p1, i) - point(p0, i) - Vec3{0, 0, 1}) < 1e-12);
  CHECK(read_double_attribute(dir / "particles_000001.h5", "/", "time_s") == 0.25);

  SECTION("particles.xmf") {
    const auto root = parse_xml_file(dir / "particles.xmf");
    const auto frames = temporal(*root).all("Grid");
    REQUIRE(frames.size() == 2);
    const double times[2] = {0.0, 0.25};
    const int nv = 8 + ParticleOutput::sphere_vertices + 8, nf = 6 + ParticleOutput::sphere_faces + 6;
    for (int k = 0; k < 2; ++k) {
      const XmlElement& g = *frames[k];
      const std::string file = k == 0 ? "particles_000000.h5" : "particles_000001.h5";
      CHECK(g.at("Name") == "frame_" + std::to_string(k));
      CHECK(std::stod(g.one("Time").at("Value")) == times[k]);
      const XmlElement& topo = g.one("Topology");
      CHECK(topo.at("TopologyType") == "Mixed");
      CHECK(topo.at("NumberOfElements") == std::to_string(nf));
      CHECK(trim(topo.one("DataItem").text) == file + ":/topology");
      const XmlElement& geo = g.one("Geometry");
      CHECK(geo.at("GeometryType") == "XYZ");
      CHECK(geo.one("DataItem").at("Dimensions") == std::to_string(nv) + " 3");
      CHECK(trim(geo.one("DataItem").text) == file + ":/points_m");
      std::map<std::string, std::string> centers;
      for (const XmlElement* a : g.all("Attribute")) centers[a->at("Name")] = a->at("Center");
      for (const char* name : {"face_particle_id", "face_origin_id", "face_material", "face_size_m", "face_speed_m_per_s"})
        CHECK(centers[name] == "Cell");
      CHECK(centers["point_velocity_m_per_s"] == "Node");
    }
    int items = 0;
    check_data_items(*root, dir.path.string(), items);
    CHECK(items == 2 * (2 + 6));
  }
  SECTION("centres.xmf") {
    const auto root = parse_xml_file(dir / "centres.xmf");
    const auto frames = temporal(*root).all("Grid");
    REQUIRE(frames.size() == 2);
    const XmlElement& topo = frames[1]->one("Topology");
    CHECK(topo.at("TopologyType") == "Polyvertex");
    CHECK(topo.at("NumberOfElements") == "3");
    int items = 0;
    check_data_items(*root, dir.path.string(), items);
    CHECK(items == 2 * (1 + 7));
  }
  SECTION("walls.xmf and walls_NNNNNN.h5") {
    const auto root = parse_xml_file(dir / "walls.xmf");
    const auto frames = temporal(*root).all("Grid");
    REQUIRE(frames.size() == 2);
    CHECK(std::stod(frames[1]->one("Time").at("Value")) == 0.25);
    const XmlElement& topo = frames[1]->one("Topology");
    CHECK(topo.at("TopologyType") == "Triangle");
    CHECK(topo.at("NumberOfElements") == "3");
    int items = 0;
    check_data_items(*root, dir.path.string(), items);
    CHECK(items == 2 * 4);
    const Dataset pts = read_dataset(dir / "walls_000001.h5", "/points_m");
    REQUIRE(pts.dims == std::vector<hsize_t>{9, 3});
    CHECK(norm(point(pts, 6) - Vec3{0, 0, 2.5}) == 0);
    CHECK(norm(point(pts, 4) - Vec3{1, 1, 0}) == 0);
    CHECK(read_dataset(dir / "walls_000000.h5", "/wall_id").ints == std::vector<std::int64_t>{0, 0, 5});
    const Dataset tri = read_dataset(dir / "walls_000000.h5", "/topology");
    CHECK(tri.dims == std::vector<hsize_t>{3, 3});
    CHECK(tri.ints == std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8});
  }
  SECTION("mismatched wall ids are refused") {
    CHECK_THROWS_AS(out.write_walls(0.5, walls, std::vector<int>{0}), std::invalid_argument);
  }
}

TEST_CASE("output: the unit icosphere is closed, outward and on the unit sphere", "[io][output]") {
  std::vector<Vec3> v;
  std::vector<int> t;
  unit_icosphere(v, t);
  REQUIRE(v.size() == std::size_t(ParticleOutput::sphere_vertices));
  REQUIRE(t.size() == std::size_t(3 * ParticleOutput::sphere_faces));
  double volume = 0;
  for (std::size_t f = 0; f < t.size(); f += 3) {
    const Vec3 a = v[t[f]], b = v[t[f + 1]], c = v[t[f + 2]];
    CHECK(dot(cross(b - a, c - a), a + b + c) > 0);
    volume += dot(a, cross(b, c)) / 6.0;
  }
  for (const Vec3& p : v) CHECK(std::fabs(norm(p) - 1.0) < 1e-15);
  CHECK(volume > 0.8 * 4.0 / 3.0 * math::pi);
  CHECK(volume < 4.0 / 3.0 * math::pi);
}

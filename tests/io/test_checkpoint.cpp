// Checkpoints: bit-identical round trip of every particle field (dead slots included), the
// bookkeeping, the shapes and the caller's extra arrays; clear errors for bad files.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "core/ShapeGenerators.hpp"
#include "io/Checkpoint.hpp"
#include "tests/io/test_output_hdf5.hpp"

using namespace oredem;
using namespace oredem_test_io;

namespace oredem_test_checkpoint {

/// Host copy of slots [0, n) of a field.
template <class V>
std::vector<typename V::non_const_value_type> host(const V& field, int n) {
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), field);
  return std::vector<typename V::non_const_value_type>(h.data(), h.data() + n);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <class V>
bool same_field(const V& a, const V& b, int n) {
  return same_bits(host(a, n), host(b, n));
}

/// Four shapes (two generated, a sphere, a box) and six particles with slots 1 and 4 dead; every
/// field, force and torque included, holds distinct non-round values.
struct Scene {
  ShapeStore shapes;
  ParticleStore particles;
  Scene() {
    ConvexPolyhedron a = generate_particle_shape(spec_particle_shape(1), 11);
    scale_to_sieve_size(a, 0.012);
    ConvexPolyhedron b = generate_particle_shape(spec_particle_shape(3), 5);
    scale_to_sieve_size(b, 0.007);
    shapes.add(a);
    shapes.add_sphere(0.0031);
    shapes.add(b);
    shapes.add(make_box(0.01, 0.02, 0.03));
    shapes.upload();
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1, 1);
    auto vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
    std::vector<ParticleInit> batch;
    for (int k = 0; k < 6; ++k) {
      ParticleInit p;
      p.position = vec();
      p.velocity = vec();
      p.angular_velocity = 10.0 * vec();
      p.orientation = normalized(Quat{u(rng), u(rng), u(rng), u(rng)});
      p.mass = 1e-3 * (1.5 + u(rng));
      p.inertia = 1e-8 * Vec3{2 + u(rng), 2 + u(rng), 2 + u(rng)};
      p.size = 0.01 * (1.1 + u(rng));
      p.shape = k % 4;
      p.material = k % 3;
      p.origin = k == 5 ? 2 : -1;
      batch.push_back(p);
    }
    particles.insert(batch);
    particles.remove({1, 4});
    auto f = Kokkos::create_mirror_view_and_copy(HostSpace(), particles.force);
    auto t = Kokkos::create_mirror_view_and_copy(HostSpace(), particles.torque);
    for (int s = 0; s < particles.num_slots(); ++s) {
      f(s) = vec();
      t(s) = 1e-3 * vec();
    }
    Kokkos::deep_copy(particles.force, f);
    Kokkos::deep_copy(particles.torque, t);
  }
};

CheckpointExtras extras() {
  CheckpointExtras e;
  e.add_doubles("clock", {0.123456789012345678, 1.25e-7, -0.0, std::numeric_limits<double>::denorm_min(),
                          std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()});
  Kokkos::View<double*, HostSpace> wall("wall_state", 3);
  wall(0) = 0.1;
  wall(1) = 0.2;
  wall(2) = 64.5;
  e.add_doubles("wall_state", wall);
  e.add_ints("contact_features", {-1, 0, 7, 2147483647});
  e.add_int64s("contact_ids", {0, 9007199254740993LL, -5});
  std::mt19937_64 rng(99);
  rng.discard(17);
  std::ostringstream state;
  state << rng;
  e.add_bytes("rng", state.str().data(), state.str().size());
  e.add_ints("empty", std::vector<int>{});
  Kokkos::View<std::int64_t*, MemorySpace> device_ids("oredem::test_device_ids", 2);
  Kokkos::deep_copy(device_ids, 42);
  e.add_int64s("device_ids", device_ids);
  return e;
}

void overwrite(const std::string& path, const std::string& group, const std::string& name, const std::vector<double>& values) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t g = H5Gopen2(f, group.c_str(), H5P_DEFAULT);
  H5Ldelete(g, name.c_str(), H5P_DEFAULT);
  if (!values.empty()) {
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set = H5Dcreate2(g, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    H5Dclose(set);
    H5Sclose(space);
  }
  H5Gclose(g);
  H5Fclose(f);
}

}  // namespace oredem_test_checkpoint

using namespace oredem_test_checkpoint;

TEST_CASE("checkpoint: round trip is bit-identical for every field, dead slots and extras", "[io][checkpoint]") {
  TempDir dir("checkpoint-roundtrip");
  Scene scene;
  const std::string path = dir / "state.h5";
  write_checkpoint(path, scene.particles, scene.shapes, extras());
  CHECK_FALSE(std::filesystem::exists(path + ".tmp"));

  ParticleStore particles;
  ShapeStore shapes;
  CheckpointExtras e;
  const CheckpointInfo info = read_checkpoint(path, particles, shapes, &e);
  const int n = scene.particles.num_slots();
  REQUIRE(n == 6);
  REQUIRE(particles.num_slots() == n);
  CHECK(info.num_slots == n);
  CHECK(particles.num_alive() == 4);
  CHECK(particles.next_id() == scene.particles.next_id());
  CHECK(info.next_id == 6);
  CHECK(info.realigned_shapes.empty());

  SECTION("particle fields") {
    const ParticleStore& a = scene.particles;
    const ParticleStore& b = particles;
    CHECK(same_field(a.position, b.position, n));
    CHECK(same_field(a.velocity, b.velocity, n));
    CHECK(same_field(a.angular_velocity, b.angular_velocity, n));
    CHECK(same_field(a.force, b.force, n));
    CHECK(same_field(a.torque, b.torque, n));
    CHECK(same_field(a.inertia, b.inertia, n));
    CHECK(same_field(a.orientation, b.orientation, n));
    CHECK(same_field(a.mass, b.mass, n));
    CHECK(same_field(a.size, b.size, n));
    CHECK(same_field(a.shape, b.shape, n));
    CHECK(same_field(a.material, b.material, n));
    CHECK(same_field(a.alive, b.alive, n));
    CHECK(same_field(a.id, b.id, n));
    CHECK(same_field(a.origin, b.origin, n));
    CHECK(host(b.alive, n) == std::vector<int>{1, 0, 1, 1, 0, 1});
    CHECK(host(b.origin, n)[5] == 2);
  }
  SECTION("bookkeeping: the next insertion reuses the same dead slot and gets the same id") {
    ParticleInit p;
    p.mass = 1;
    CHECK(particles.insert({p}) == scene.particles.insert({p}));
    CHECK(host(particles.id, n) == host(scene.particles.id, n));
    CHECK(particles.next_id() == scene.particles.next_id());
  }
  SECTION("shapes: stored arrays read back bit-exactly; the rebuilt store matches") {
    const HostShapeAccessor h = scene.shapes.host_accessor();
    REQUIRE(info.shapes.size() == 4);
    REQUIRE(shapes.num_shapes() == 4);
    CHECK_FALSE(shapes.needs_upload());
    for (int k = 0; k < 4; ++k) {
      const CheckpointShape& c = info.shapes[k];
      const ConvexShapeView v = h.view(k);
      CHECK(c.kind == v.kind);
      CHECK(c.radius == v.radius);
      const PrincipalFrameChange& f = scene.shapes.frame_change(k);
      CHECK(std::memcmp(&c.frame.centroid, &f.centroid, sizeof(Vec3)) == 0);
      CHECK(std::memcmp(&c.frame.rotation, &f.rotation, sizeof(Quat)) == 0);
      CHECK(c.frame.volume == f.volume);
      const ConvexPolyhedron original = k == 1 ? ConvexPolyhedron{} : scene.shapes.polyhedron(k);
      CHECK(same_bits(c.body.vertices, original.vertices));
      CHECK(same_bits(c.body.face_normals, original.face_normals));
      CHECK(same_bits(c.body.face_offsets, original.face_offsets));
      CHECK(c.body.faces == original.faces);
      CHECK(c.body.edges == original.edges);
      // The rebuilt store went through ShapeStore::add again: equal up to rounding.
      const HostShapeAccessor r = shapes.host_accessor();
      const ConvexShapeView w = r.view(k);
      CHECK(w.kind == v.kind);
      CHECK(w.radius == v.radius);
      REQUIRE(w.num_vertices == v.num_vertices);
      REQUIRE(w.num_faces == v.num_faces);
      for (int i = 0; i < v.num_vertices; ++i) CHECK(norm(w.vertices[i] - v.vertices[i]) < 1e-14 * v.bounding_radius);
      CHECK(r.volume(k) == Approx(h.volume(k)).epsilon(1e-13));
    }
  }
  SECTION("extras") {
    const CheckpointExtras ref = extras();
    CHECK(same_bits(e.doubles("clock"), ref.doubles("clock")));
    CHECK(std::signbit(e.doubles("clock")[2]));
    CHECK(std::isnan(e.doubles("clock")[5]));
    CHECK(e.doubles("wall_state") == std::vector<double>{0.1, 0.2, 64.5});
    CHECK(e.ints("contact_features") == ref.ints("contact_features"));
    CHECK(e.int64s("contact_ids") == ref.int64s("contact_ids"));
    CHECK(e.bytes("rng") == ref.bytes("rng"));
    CHECK(e.ints("empty").empty());
    CHECK(e.int64s("device_ids") == std::vector<std::int64_t>{42, 42});
    CHECK(e.all_doubles().size() == 2);
    CHECK(e.all_bytes().size() == 1);
    // The random-number state resumes the same stream.
    std::mt19937_64 a(99), b;
    a.discard(17);
    std::istringstream in(std::string(e.bytes("rng").begin(), e.bytes("rng").end()));
    in >> b;
    CHECK(a() == b());
    CHECK_THROWS_AS(e.doubles("no_such_array"), std::out_of_range);
    CHECK_THROWS_AS(e.ints("clock"), std::out_of_range);
  }
}

TEST_CASE("checkpoint: an empty simulation round-trips", "[io][checkpoint]") {
  TempDir dir("checkpoint-empty");
  ParticleStore particles;
  ShapeStore shapes;
  write_checkpoint(dir / "empty.h5", particles, shapes);
  ParticleStore p2;
  ShapeStore s2;
  CheckpointExtras e;
  const CheckpointInfo info = read_checkpoint(dir / "empty.h5", p2, s2, &e);
  CHECK(info.num_slots == 0);
  CHECK(p2.num_slots() == 0);
  CHECK(s2.num_shapes() == 0);
  CHECK(e.all_doubles().empty());
}

TEST_CASE("checkpoint: missing or mismatched files fail with a clear message", "[io][checkpoint]") {
  TempDir dir("checkpoint-errors");
  Scene scene;
  const std::string good = dir / "good.h5";
  write_checkpoint(good, scene.particles, scene.shapes, extras());
  ParticleStore particles;
  auto read = [&](const std::string& path) {
    ShapeStore shapes;
    read_checkpoint(path, particles, shapes);
  };
  auto copy_of_good = [&](const std::string& name) {
    const std::string p = dir / name;
    std::filesystem::copy_file(good, p, std::filesystem::copy_options::overwrite_existing);
    return p;
  };

  CHECK_THROWS_WITH(read(dir / "missing.h5"), Catch::Contains("missing.h5") && Catch::Contains("no such file"));
  {
    std::ofstream(dir / "text.h5") << "not hdf5\n";
    CHECK_THROWS_WITH(read(dir / "text.h5"), Catch::Contains("not an HDF5 file"));
  }
  {
    const hid_t f = H5Fcreate((dir / "other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    CHECK_THROWS_WITH(read(dir / "other.h5"), Catch::Contains("not an oredem checkpoint"));
  }
  {
    const std::string p = copy_of_good("no_mass.h5");
    overwrite(p, "/particles", "mass", {});
    CHECK_THROWS_WITH(read(p), Catch::Contains("missing dataset mass"));
  }
  {
    const std::string p = copy_of_good("short_size.h5");
    overwrite(p, "/particles", "size", {1, 2, 3});
    CHECK_THROWS_WITH(read(p), Catch::Contains("size has 3 rows, expected 6"));
  }
  {
    const std::string p = copy_of_good("wrong_type.h5");
    overwrite(p, "/particles", "alive", {1, 0, 1, 1, 0, 1});
    CHECK_THROWS_WITH(read(p), Catch::Contains("alive has the wrong element type"));
  }
  {
    const std::string p = copy_of_good("version.h5");
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t a = H5Aopen(f, "version", H5P_DEFAULT);
    const std::int64_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT64, &v);
    H5Aclose(a);
    H5Fclose(f);
    CHECK_THROWS_WITH(read(p), Catch::Contains("version 99"));
  }
  {
    ShapeStore not_empty;
    not_empty.add_sphere(1);
    CHECK_THROWS_AS(read_checkpoint(good, particles, not_empty), std::invalid_argument);
  }
  CHECK_THROWS_AS(write_checkpoint((dir / "no_such_folder") + "/x.h5", scene.particles, scene.shapes), std::runtime_error);
  CheckpointExtras e;
  CHECK_THROWS_AS(e.add_doubles("a/b", {1.0}), std::invalid_argument);
  CHECK_THROWS_AS(e.add_ints("", {1}), std::invalid_argument);
}

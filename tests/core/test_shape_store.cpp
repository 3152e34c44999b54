// Shape store: host add -> upload -> device view gives back the same values, also after growth.
#include <catch2/catch.hpp>

#include <algorithm>
#include <type_traits>
#include <vector>

#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/ShapeStore.hpp"
#include "core/SieveSize.hpp"

using namespace oredem;

namespace oredem_test_shape_store {

/// Per-shape fingerprint computed the same way on both sides (sequential loops per shape).
enum : int { num_fields = 12 };  // an enumerator, usable in device code

KOKKOS_INLINE_FUNCTION void fingerprint(const ConvexShapeView& v, double* out) {
  Vec3 vs{}, ns{};
  double ds = 0, fvs = 0, es = 0;
  for (int i = 0; i < v.num_vertices; ++i) vs += (i + 1.0) * v.vertices[i];
  for (int f = 0; f < v.num_faces; ++f) {
    ns += (f + 1.0) * v.face_normals[f];
    ds += (f + 1.0) * v.face_offsets[f];
    for (int k = v.face_vertex_offsets[f]; k < v.face_vertex_offsets[f + 1]; ++k) fvs += (k + 1.0) * (v.face_vertices[k] + 1.0);
  }
  for (int e = 0; e < 2 * v.num_edges; ++e) es += (e + 1.0) * (v.edges[e] + 1.0);
  double as = 0;  // the vertex adjacency
  for (int i = 0; i < v.num_vertices; ++i)
    for (int k = v.vertex_neighbor_offsets[i]; k < v.vertex_neighbor_offsets[i + 1]; ++k)
      as += (i + 1.0) * (k + 1.0) * (v.vertex_neighbors[k] + 1.0);
  const double vals[num_fields] = {static_cast<double>(v.kind), static_cast<double>(v.num_vertices),
                                   static_cast<double>(v.num_faces) + 1000.0 * v.face_vertex_offsets[v.num_faces],
                                   static_cast<double>(v.num_edges), vs.x + 2 * vs.y + 3 * vs.z,
                                   ns.x + 2 * ns.y + 3 * ns.z, ds, fvs, es, v.bounding_radius, v.radius, as};
  for (int i = 0; i < num_fields; ++i) out[i] = vals[i];
}

/// Fingerprints of every shape, computed on the device from the device accessor.
Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::HostSpace> device_fingerprints(const DeviceShapeAccessor& shapes) {
  Kokkos::View<double**, Kokkos::LayoutRight, MemorySpace> out("oredem::test_fingerprints", shapes.num_shapes, num_fields + 4);
  Kokkos::parallel_for(
      "oredem::test_shape_fingerprints", Kokkos::RangePolicy<ExecutionSpace>(0, shapes.num_shapes), KOKKOS_LAMBDA(int s) {
        double f[num_fields];
        fingerprint(shapes.view(s), f);
        for (int i = 0; i < num_fields; ++i) out(s, i) = f[i];
        out(s, num_fields) = shapes.volume(s);
        out(s, num_fields + 1) = shapes.sieve_size(s);
        const Vec3 j = shapes.principal_inertia(s);
        out(s, num_fields + 2) = j.x + 2 * j.y + 3 * j.z;
        out(s, num_fields + 3) = static_cast<double>(shapes.kind(s));
      });
  Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::HostSpace> host("oredem::test_fingerprints_host", shapes.num_shapes,
                                                                      num_fields + 4);
  Kokkos::deep_copy(host, out);
  return host;
}

}  // namespace oredem_test_shape_store

using namespace oredem_test_shape_store;

namespace {

/// What the store should hold for each shape: the input in its principal frame, or a sphere.
struct Expected {
  bool sphere = false;
  double radius = 0;
  ConvexPolyhedron body;
  PrincipalFrameChange change;
};

void check_store(const ShapeStore& store, const std::vector<Expected>& expected) {
  REQUIRE(store.num_shapes() == static_cast<int>(expected.size()));
  const auto dev = device_fingerprints(store.device_accessor());
  const HostShapeAccessor host = store.host_accessor();
  for (int s = 0; s < store.num_shapes(); ++s) {
    const Expected& e = expected[s];
    INFO("shape " << s);
    double f[num_fields];
    fingerprint(host.view(s), f);
    // Counts and index sums are integers (exact); vertex and plane sums may differ in the last
    // bits where a device compiler contracts to fused multiply-adds.
    for (int i = 0; i < num_fields; ++i)
      if (i >= 4 && i <= 6)
        CHECK(dev(s, i) == Approx(f[i]).epsilon(1e-13).margin(1e-300));
      else
        CHECK(dev(s, i) == f[i]);
    CHECK(dev(s, num_fields) == host.volume(s));
    CHECK(dev(s, num_fields + 1) == host.sieve_size(s));
    CHECK(dev(s, num_fields + 3) == static_cast<double>(e.sphere ? ShapeKind::sphere : ShapeKind::polyhedron));
    if (e.sphere) {
      CHECK(host.radius(s) == e.radius);
      CHECK(host.bounding_radius(s) == e.radius);
      CHECK(host.view(s).num_vertices == 0);
      CHECK(host.sieve_size(s) == 2 * e.radius);
      CHECK(host.volume(s) == Approx(4.0 / 3.0 * math::pi * e.radius * e.radius * e.radius).epsilon(1e-14));
      continue;
    }
    const ConvexPolyhedron p = store.polyhedron(s);
    REQUIRE(p.num_vertices() == e.body.num_vertices());
    REQUIRE(p.num_faces() == e.body.num_faces());
    REQUIRE(p.num_edges() == e.body.num_edges());
    for (int v = 0; v < p.num_vertices(); ++v) CHECK(norm(p.vertices[v] - e.body.vertices[v]) == 0);
    for (int k = 0; k < p.num_faces(); ++k) {
      CHECK(p.faces[k] == e.body.faces[k]);
      CHECK(norm(p.face_normals[k] - e.body.face_normals[k]) == 0);
      CHECK(p.face_offsets[k] == e.body.face_offsets[k]);
    }
    CHECK(p.edges == e.body.edges);
    // The adjacency is the edge graph: each edge in both directions, nothing else, ascending.
    const ConvexShapeView hv = host.view(s);
    std::vector<std::vector<int>> graph(p.num_vertices());
    for (const auto& edge : p.edges) {
      graph[edge[0]].push_back(edge[1]);
      graph[edge[1]].push_back(edge[0]);
    }
    REQUIRE(hv.vertex_neighbor_offsets != nullptr);
    CHECK(hv.vertex_neighbor_offsets[0] == 0);
    for (int v = 0; v < p.num_vertices(); ++v) {
      std::sort(graph[v].begin(), graph[v].end());
      const std::vector<int> stored(hv.vertex_neighbors + hv.vertex_neighbor_offsets[v],
                                    hv.vertex_neighbors + hv.vertex_neighbor_offsets[v + 1]);
      CHECK(stored == graph[v]);
    }
    CHECK(host.volume(s) == e.change.volume);
    CHECK(host.sieve_size(s) == sieve_size(e.body));
    CHECK(host.bounding_radius(s) == e.body.bounding_radius());
    CHECK(norm(host.principal_inertia(s) - e.change.principal_moments) == 0);
    CHECK(norm(store.frame_change(s).centroid - e.change.centroid) == 0);
  }
}

Expected expect_polyhedron(const ConvexPolyhedron& p) {
  Expected e;
  e.body = p;
  e.change = to_principal_frame(e.body);
  return e;
}

}  // namespace

TEST_CASE("shape store round trip host -> device, with growth past capacity", "[core][store]") {
  static_assert(std::is_copy_constructible<DeviceShapeAccessor>::value, "accessor is copied into kernels");
  ShapeStore store;
  std::vector<Expected> expected;
  // First batch: a few different kinds.
  ConvexPolyhedron moved = make_box(0.003, 0.002, 0.001);
  moved.transform(Quat::from_axis_angle({1, 1, 0}, 0.7), {0.1, 0.2, 0.3});
  PrincipalFrameChange change;
  CHECK(store.add(moved, &change) == 0);
  expected.push_back(expect_polyhedron(moved));
  for (int v = 0; v < moved.num_vertices(); ++v)  // the reported frame maps the body back to the input
    CHECK(norm(change.centroid + rotate(change.rotation, store.polyhedron(0).vertices[v]) - moved.vertices[v]) <= 1e-15);
  CHECK(store.add_sphere(0.002) == 1);
  expected.push_back({true, 0.002, {}, {}});
  for (int n = 1; n <= 4; ++n) {
    const ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(n), n);
    store.add(p);
    expected.push_back(expect_polyhedron(p));
  }
  store.add(make_regular_polyhedron(RegularPolyhedron::dodecahedron, 0.001));
  expected.push_back(expect_polyhedron(make_regular_polyhedron(RegularPolyhedron::dodecahedron, 0.001)));
  CHECK_THROWS_AS(store.device_accessor(), std::logic_error);
  store.upload();
  CHECK(!store.needs_upload());
  check_store(store, expected);

  // Later batches (fragments): many shapes at once, one upload each, growing every array.
  for (int batch = 0; batch < 3; ++batch) {
    store.reserve(batch == 0 ? 10 : 0);  // a too-small hint must not matter
    for (int k = 0; k < 150; ++k) {
      const ParticleShapeParams params{0.5 + 0.004 * k, 1.0, 4 + (k % 30), 2.0 + 0.01 * k};
      const ConvexPolyhedron p = generate_particle_shape(params, 1000 * batch + k);
      if (k % 50 == 7) {
        store.add_sphere(0.001 * (k + 1));
        expected.push_back({true, 0.001 * (k + 1), {}, {}});
      }
      store.add(p);
      expected.push_back(expect_polyhedron(p));
    }
    store.upload();
    check_store(store, expected);
  }
}

TEST_CASE("shape store refuses a polyhedron with a vertex inside an edge or a wrong edge list, and keeps nothing of it",
          "[core][store]") {
  // The support searches climb the vertex adjacency, which needs every vertex to be a corner.
  ShapeStore store;
  store.add(make_box(0.001, 0.001, 0.001));
  ConvexPolyhedron bad = make_box(0.002, 0.002, 0.002);
  // A vertex at the middle of edge (a, b), put into the loops of both faces along that edge.
  const int a = bad.edges[0][0], b = bad.edges[0][1];
  const int m = bad.num_vertices();
  bad.vertices.push_back(0.5 * (bad.vertices[a] + bad.vertices[b]));
  int inserted = 0;
  for (auto& loop : bad.faces)
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int u = loop[k], w = loop[(k + 1) % loop.size()];
      if ((u == a && w == b) || (u == b && w == a)) {
        loop.insert(loop.begin() + static_cast<long>(k) + 1, m);
        ++inserted;
        break;
      }
    }
  REQUIRE(inserted == 2);
  CHECK_THROWS_AS(store.add(bad), std::invalid_argument);
  CHECK(store.num_shapes() == 1);
  // An edge list that is not the faces' edges (the adjacency is stored at twice the first edge).
  ConvexPolyhedron short_of_an_edge = make_box(0.002, 0.002, 0.002);
  short_of_an_edge.edges.pop_back();
  CHECK_THROWS_AS(store.add(short_of_an_edge), std::invalid_argument);
  CHECK(store.num_shapes() == 1);
  // The store is as it was: the next shape lands where the refused one would have.
  std::vector<Expected> expected{expect_polyhedron(make_box(0.001, 0.001, 0.001))};
  store.add(make_box(0.003, 0.001, 0.002));
  expected.push_back(expect_polyhedron(make_box(0.003, 0.001, 0.002)));
  store.upload();
  check_store(store, expected);
}

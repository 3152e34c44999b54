// The wall store: device update of the world triangles against a host computation, the device
// velocity accessor, on/off times, free spin driven from the host and the device, displacement
// since a marker.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/WallStore.hpp"

using namespace oredem;

namespace oredem_test_wall_store {

constexpr double rpm = 2 * math::pi / 60;

/// Per query (wall, point): velocity_at and active as the device accessor gives them.
struct DeviceQuery {
  std::vector<Vec3> velocity;
  std::vector<int> active;
  std::vector<double> torque;
};

DeviceQuery query_on_device(const DeviceWallAccessor& walls, const std::vector<int>& wall, const std::vector<Vec3>& point) {
  const int n = static_cast<int>(wall.size());
  Kokkos::View<int*, MemorySpace> w("oredem::test_wall_index", n);
  Kokkos::View<Vec3*, MemorySpace> p("oredem::test_wall_point", n), v("oredem::test_wall_velocity", n);
  Kokkos::View<int*, MemorySpace> a("oredem::test_wall_active", n);
  Kokkos::View<double*, MemorySpace> tq("oredem::test_wall_torque", n);
  auto hw = Kokkos::create_mirror_view(w);
  auto hp = Kokkos::create_mirror_view(p);
  for (int i = 0; i < n; ++i) {
    hw(i) = wall[i];
    hp(i) = point[i];
  }
  Kokkos::deep_copy(w, hw);
  Kokkos::deep_copy(p, hp);
  Kokkos::parallel_for(
      "oredem::test_wall_query", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int i) {
        v(i) = walls.velocity_at(w(i), p(i));
        a(i) = walls.active(w(i)) ? 1 : 0;
        tq(i) = walls.torque_about_spin_axis(w(i), p(i), Vec3{1, 0, 0});
      });
  DeviceQuery q;
  auto hv = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  auto ha = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a);
  auto ht = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), tq);
  for (int i = 0; i < n; ++i) {
    q.velocity.push_back(hv(i));
    q.active.push_back(ha(i));
    q.torque.push_back(ht(i));
  }
  return q;
}

/// The walls of a small cone crusher-like case: a box container, a rotor, a gyrating and freely
/// spinning mantle (starting at t = 0.5), and a plate switched on from 0.2 to 0.6 that moves down.
WallStore make_store() {
  WallStore store;
  Wall box{"box", make_box_mesh({0, 0, 0.1}, {0.3, 0.3, 0.3}), WallMotion::fixed(), 1};
  store.add(box);
  TriangleMesh rotor = make_cylinder_mesh(0.1, 0.2, 16, Facing::outward, Ends::capped);
  rotor.transform(rotation_between({0, 0, 1}, {1, 0, 0}), {-0.1, 0.05, 0.1});
  store.add({"rotor", rotor, WallMotion::make(AxisRotation::make({0, 0.05, 0.1}, {1, 0, 0}, 1098 * rpm)), 1});
  const Gyration g = Gyration::make({0, 0, -0.1718}, {0, 0, 1}, 0.5 * math::pi / 180, 616 * rpm);
  store.add({"mantle", make_frustum_mesh(0.1639, 0.06, 0.1, 24, Facing::outward, Ends::open),
             WallMotion::make(GyrationWithFreeSpin::make(g, 1.304), 0.5), 1});
  Wall plate{"plate", make_plane({0, 0, 0.3}, {0, 0, -1}, 0.1, 0.1), WallMotion::make(Translation::at_velocity({0, 0, -0.05})), 1, 0.2, 0.6};
  store.add(plate);
  return store;
}

}  // namespace oredem_test_wall_store

using namespace oredem_test_wall_store;

TEST_CASE("wall store: the device update equals the host computation of the world triangles", "[wall][store]") {
  WallStore store = make_store();
  REQUIRE(store.num_walls() == 4);
  CHECK(store.find("mantle") == 2);
  CHECK(store.find("nothing") == -1);
  CHECK(store.num_triangles() == 12 + 64 + 48 + 2);
  for (double t : {0.0, 0.3, 0.51, 0.77}) {
    store.update(t);
    INFO("t = " << t);
    CHECK(store.time() == t);
    const std::vector<Triangle> device = store.triangles_to_host();
    REQUIRE(static_cast<int>(device.size()) == store.num_triangles());
    auto tri_wall = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), store.triangle_wall());
    double worst = 0;
    for (int w = 0; w < store.num_walls(); ++w) {
      TriangleMesh m = store.wall(w).mesh;
      const Pose p = store.wall(w).motion.pose(t);  // no spin advanced yet: host copy is current
      m.transform(p.rotation, p.translation);
      for (int k = 0; k < m.num_triangles(); ++k) {
        const int i = store.triangle_begin(w) + k;
        CHECK(tri_wall(i) == w);
        const Triangle h = m.triangle(k), d = device[i];
        worst = std::max({worst, norm(h.a - d.a), norm(h.b - d.b), norm(h.c - d.c), norm(h.normal - d.normal)});
        // The normal is that of the vertex order (right-hand rule), as the narrow phase expects.
        worst = std::max(worst, norm(normalized(cross(d.b - d.a, d.c - d.a)) - d.normal) * 1e-3);
      }
    }
    CHECK(worst < 1e-14);
  }
}

TEST_CASE("wall store: device velocity_at and active() match the motions and on/off times", "[wall][store]") {
  WallStore store = make_store();
  std::vector<int> walls;
  std::vector<Vec3> points;
  for (int w = 0; w < 4; ++w)
    for (const Vec3& p : {Vec3{0.1, 0.2, 0.05}, Vec3{-0.15, 0.0, 0.12}}) {
      walls.push_back(w);
      points.push_back(p);
    }
  const double times[] = {0.1, 0.2, 0.45, 0.55, 0.6, 0.9};
  for (double t : times) {
    store.update(t);
    INFO("t = " << t);
    const DeviceQuery q = query_on_device(store.accessor(), walls, points);
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const Wall& wall = store.wall(walls[i]);
      CHECK(norm(q.velocity[i] - wall.motion.velocity_at(points[i], t)) < 1e-13);
      CHECK(q.active[i] == ((wall.on_time <= t && t < wall.off_time) ? 1 : 0));
    }
    // Walls without free spin give no torque about a spin axis.
    CHECK(q.torque[0] == 0);
  }
  // The plate is on in [0.2, 0.6) only; the mantle is still before 0.5.
  store.update(0.3);
  const std::vector<WallState> s = store.states_to_host();
  CHECK(s[3].active == 1);
  CHECK(norm(s[2].kinematics.omega) == 0);
  store.update(0.6);
  CHECK(store.states_to_host()[3].active == 0);
}

TEST_CASE("wall store: free spin from the host and the device API, axis torque", "[wall][store]") {
  WallStore store = make_store();
  const int mantle = store.find("mantle");
  const double inertia = 1.304, torque = 3.0, dt = 1e-4;
  store.update(0.5);
  double t = 0.5;
  for (int i = 0; i < 500; ++i) {
    store.advance_free_spin(mantle, torque, dt);
    store.advance_free_spin(0, torque, dt);  // the box has no free spin: no-op
    t += dt;
    store.update(t);
  }
  const double elapsed = 500 * dt;
  FreeSpin s = store.spin_state(mantle);
  CHECK(s.angle == Approx(0.5 * torque / inertia * elapsed * elapsed).epsilon(1e-11));
  CHECK(s.angular_speed == Approx(torque / inertia * elapsed).epsilon(1e-11));
  CHECK(store.spin_state(0).angle == 0);

  // The device pose includes the spin: compare one triangle with the host formula.
  WallMotion m = store.wall(mantle).motion;
  m.set_spin_state(s);
  TriangleMesh mesh = store.wall(mantle).mesh;
  const Pose p = m.pose(t);
  mesh.transform(p.rotation, p.translation);
  const Triangle d = store.triangles_to_host()[store.triangle_begin(mantle) + 5];
  CHECK(norm(d.a - mesh.triangle(5).a) < 1e-14);

  // Torque of a unit x force about the current spin axis.
  Vec3 point, direction;
  m.spin_axis(t, point, direction);
  const Vec3 x{0.1, 0.2, 0.05};
  const DeviceQuery q = query_on_device(store.accessor(), {mantle}, {x});
  CHECK(q.torque[0] == Approx(dot(cross(x - point, Vec3{1, 0, 0}), direction)).epsilon(1e-13));

  // Device API: one torque per wall.
  Kokkos::View<double*, MemorySpace> torques("oredem::test_wall_torques", store.num_walls());
  Kokkos::deep_copy(torques, -torque);
  for (int i = 0; i < 500; ++i) store.advance_free_spin(torques, dt);
  s = store.spin_state(mantle);
  CHECK(s.angular_speed == Approx(0).margin(1e-12));
  CHECK(s.angle == Approx(torque / inertia * elapsed * elapsed).epsilon(1e-11));  // decelerated symmetrically

  // Adding a wall after the upload keeps the advanced spin state.
  store.add({"chute", make_plane({0, 0, 0.5}, {0, 0, -1}, 0.1, 0.1), WallMotion::fixed(), 1});
  store.update(t);
  CHECK(store.spin_state(mantle).angle == Approx(s.angle).epsilon(1e-15));
  CHECK(store.num_triangles() == 12 + 64 + 48 + 2 + 2);
  CHECK(store.triangles_to_host().size() == std::size_t(store.num_triangles()));
  CHECK_THROWS_AS(store.advance_free_spin(99, 1.0, 1.0), std::out_of_range);
}

TEST_CASE("wall store: maximum vertex displacement since a marker", "[wall][store]") {
  WallStore store = make_store();
  store.update(0.25);  // first update sets the marker
  auto d = store.displacement_since_mark();
  REQUIRE(d.size() == 4);
  for (double x : d) CHECK(x == 0);
  store.update(0.35);
  d = store.displacement_since_mark();
  CHECK(d[0] == 0);
  CHECK(d[3] == Approx(0.05 * 0.1).epsilon(1e-12));  // the plate moved 5 mm
  // Rotor: max over its vertices of |R(t1) b - R(t0) b| computed on the host.
  const Wall& rotor = store.wall(1);
  double expected = 0;
  for (const Vec3& b : rotor.mesh.vertices)
    expected = std::max(expected, norm(rotor.motion.pose(0.35).apply(b) - rotor.motion.pose(0.25).apply(b)));
  CHECK(d[1] == Approx(expected).epsilon(1e-12));
  CHECK(d[2] == 0);  // the mantle starts at 0.5
  CHECK(store.max_displacement_since_mark() == Approx(std::max(expected, 0.005)).epsilon(1e-12));
  store.mark_displacement_reference();
  d = store.displacement_since_mark();
  for (double x : d) CHECK(x == 0);
  store.update(0.36);
  CHECK(store.displacement_since_mark()[3] == Approx(0.0005).epsilon(1e-10));
}

TEST_CASE("wall store: set-up errors name the wall", "[wall][store]") {
  WallStore store;
  store.add({"a", make_plane({}, {0, 0, 1}, 1, 1), WallMotion::fixed(), 0});
  CHECK_THROWS_WITH(store.add({"a", make_plane({}, {0, 0, 1}, 1, 1), WallMotion::fixed(), 0}),
                    Catch::Contains("wall 'a': a wall of that name exists already"));
  CHECK_THROWS_WITH(store.add({"b", make_plane({}, {0, 0, 1}, 1, 1), WallMotion::fixed(), 0, 2.0, 1.0}),
                    Catch::Contains("wall 'b': off_time must be after on_time"));
  TriangleMesh bad = make_plane({}, {0, 0, 1}, 1, 1);
  bad.normals.pop_back();
  CHECK_THROWS_WITH(store.add({"c", bad, WallMotion::fixed(), 0}), Catch::Contains("wall 'c': invalid mesh"));
  CHECK_THROWS_WITH(store.add({"d", TriangleMesh{}, WallMotion::fixed(), 0}), Catch::Contains("wall 'd': the mesh has no triangles"));
  CHECK_THROWS_WITH(store.add({"", make_plane({}, {0, 0, 1}, 1, 1), WallMotion::fixed(), 0}), Catch::Contains("needs a name"));
  CHECK(store.num_walls() == 1);
  WallStore empty;
  empty.update(0.0);
  CHECK(empty.num_triangles() == 0);
  CHECK(empty.max_displacement_since_mark() == 0);
}

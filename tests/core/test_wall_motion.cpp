// Wall motions: pose/velocity consistency, rotation period, gyration geometry, free spin,
// translation tables, start times.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/WallMotion.hpp"

using namespace oredem;

namespace {

constexpr double deg = math::pi / 180;
constexpr double rpm = 2 * math::pi / 60;

/// Cone crusher gyration of MATERIALS_AND_CASES.md: fixed axis +z, pivot 171.8 mm below the cone
/// base (base at z = 0), inclination 0.5 deg, 616 rpm.
Gyration cone_gyration(double eccentric_offset = 0) {
  return Gyration::make({0, 0, -0.1718}, {0, 0, 1}, 0.5 * deg, 616 * rpm, eccentric_offset);
}

/// Largest |velocity_at(x(t), t) - (x(t + h) - x(t - h)) / 2h| over a few body points and times.
template <class Motion>
double fd_velocity_error(const Motion& m, double h, const std::vector<double>& times) {
  const Vec3 points[] = {{0.1, 0.02, 0.0}, {-0.16, 0.05, 0.03}, {0.0, 0.0, 0.2}, {0.05, -0.12, -0.1}};
  double worst = 0;
  for (double t : times)
    for (const Vec3& b : points) {
      const Vec3 x = m.pose(t).apply(b);
      const Vec3 fd = (m.pose(t + h).apply(b) - m.pose(t - h).apply(b)) / (2 * h);
      worst = std::max(worst, norm(m.velocity_at(x, t) - fd));
    }
  return worst;
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

/// a - b wrapped to (-pi, pi].
double angle_difference(double a, double b) { return std::remainder(a - b, 2 * math::pi); }

}  // namespace

TEST_CASE("motion structs are trivially copyable (they live in device Views)", "[wall][motion]") {
  STATIC_REQUIRE(std::is_trivially_copyable_v<Pose>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<RigidKinematics>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<TabulatedTranslation>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<Gyration>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<FreeSpin>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<GyrationWithFreeSpin>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<WallMotion>);
}

TEST_CASE("velocity_at is the time derivative of the pose (central differences, O(h^2))", "[wall][motion]") {
  const std::vector<double> times = {0.0, 0.0137, 0.25, 1.7};
  const double h = 1e-6;
  // Truncation omega^3 r h^2 / 6 and rounding eps r / h are below the tolerances.
  CHECK(fd_velocity_error(FixedMotion{}, h, times) == 0);
  CHECK(fd_velocity_error(ConstantVelocityTranslation{{0.3, -0.2, 1.5}}, h, times) < 1e-9);
  CHECK(fd_velocity_error(AxisRotation::make({0.1, 0.2, 0.0}, {1, 1, 2}, 1098 * rpm, 0.3), h, times) < 1e-6);
  CHECK(fd_velocity_error(cone_gyration(), h, times) < 1e-8);
  CHECK(fd_velocity_error(cone_gyration(1.5e-3), h, times) < 1e-8);
  CHECK(fd_velocity_error(Gyration::make({0.1, 0, 0}, {0, 1, 1}, 5 * deg, -30.0, 2e-3, 0.7, {1, 0, 0}), h, times) < 1e-8);
  const auto table = TabulatedTranslation::from_table({-1.0, 0.1, 0.5, 3.0}, {{0, 0, 0}, {0, 0, -0.01}, {0.02, 0, -0.01}, {0, 0, 0}});
  CHECK(fd_velocity_error(table, h, times) < 1e-9);  // all times inside a segment

  // Second order: halving h quarters the error (large h, so truncation dominates).
  const Gyration g = Gyration::make({0, 0, -0.1718}, {0, 0, 1}, 10 * deg, 616 * rpm, 5e-3);
  const double e1 = fd_velocity_error(g, 1e-3, times), e2 = fd_velocity_error(g, 5e-4, times);
  CHECK(e1 / e2 == Approx(4).epsilon(0.05));
  const AxisRotation r = AxisRotation::make({0.1, 0.2, 0.0}, {0, 0, 1}, 100.0);
  CHECK(fd_velocity_error(r, 1e-3, times) / fd_velocity_error(r, 5e-4, times) == Approx(4).epsilon(0.05));
}

TEST_CASE("axis rotation: fixed axis points, rotation period, angular velocity", "[wall][motion]") {
  const Vec3 c{0.1, -0.3, 0.5}, axis = normalized(Vec3{0, 1, 1});
  const double w = 281 * rpm;
  const AxisRotation r = AxisRotation::make(c, Vec3{0, 2, 2}, w, 0.4);
  const double period = 2 * math::pi / w;
  const Vec3 b{0.35, 0.1, -0.2};
  for (double t : {0.0, 0.01, 0.123}) {
    CHECK(norm(r.pose(t).apply(c + 0.7 * axis) - (c + 0.7 * axis)) < 1e-15);  // the axis stays put
    CHECK(norm(r.pose(t + period).apply(b) - r.pose(t).apply(b)) < 1e-14);
    CHECK(norm(r.pose(t + 0.5 * period).apply(b) - r.pose(t).apply(b)) > 0.1);
    // Distance from the axis and height along it are kept.
    const Vec3 x = r.pose(t).apply(b);
    CHECK(dot(x - c, axis) == Approx(dot(b - c, axis)).epsilon(1e-14));
    CHECK(norm(cross(x - c, axis)) == Approx(norm(cross(b - c, axis))).epsilon(1e-14));
    CHECK(norm(r.kinematics(t).omega - w * axis) < 1e-12);
  }
  // The angle advances at the set speed: the rotation from t to t + dt is w dt about the axis.
  const Quat q0 = r.pose(0.05).rotation, q1 = r.pose(0.05 + 1e-3).rotation;
  const Quat dq = q1 * conj(q0);
  CHECK(2 * std::atan2(dot(dq.vec(), axis), dq.w) == Approx(w * 1e-3).epsilon(1e-12));
  CHECK_THROWS_AS(AxisRotation::make(c, {0, 0, 0}, 1), std::invalid_argument);
}

TEST_CASE("gyration: pivot fixed, tilt constant, axis precesses at the set speed", "[wall][motion]") {
  const Gyration g = cone_gyration();
  const Vec3 a{0, 0, 1};
  const double speed = 616 * rpm;
  double previous_azimuth = 0;
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.0025 * i;
    const Pose p = g.pose(t);
    INFO("t = " << t);
    CHECK(norm(p.apply(g.pivot) - g.pivot) < 1e-16);
    const Vec3 n = rotate(p.rotation, a);
    CHECK(angle_between(n, a) == Approx(0.5 * deg).epsilon(1e-12));
    CHECK(norm(n - g.own_axis(t)) < 1e-15);
    // Tilt azimuth in the (e1, e2) = (x, y) frame is phase + speed t.
    const double azimuth = std::atan2(n.y, n.x);
    CHECK(angle_difference(azimuth, speed * t) == Approx(0).margin(1e-12));
    if (i > 0) CHECK(angle_difference(azimuth, previous_azimuth) / 0.0025 == Approx(speed).epsilon(1e-12));
    previous_azimuth = azimuth;
    // No net turning with the eccentric: omega = speed (a - n), perpendicular to the mean axis.
    CHECK(norm(g.kinematics(t).omega - speed * (a - n)) < 1e-14);
  }
  // Geometry of the cone crusher: a point of the axis at the cone base (171.8 mm above the pivot)
  // moves sin(0.5 deg) * 171.8 mm = 1.499 mm towards the azimuth: the stated 1.5 mm throw.
  const Vec3 base_centre{0, 0, 0};
  for (double t : {0.0, 0.01, 0.02}) {
    const Vec3 shift = g.pose(t).apply(base_centre) - base_centre;
    CHECK(dot(shift, g.azimuth(t)) == Approx(0.1718 * std::sin(0.5 * deg)).epsilon(1e-12));
    CHECK(dot(shift, g.azimuth(t)) == Approx(1.5e-3).epsilon(1e-3));
  }
  // Period of the gyration.
  const double period = 2 * math::pi / speed;
  const Vec3 b{0.15, 0.02, -0.05};
  CHECK(norm(g.pose(0.013 + period).apply(b) - g.pose(0.013).apply(b)) < 1e-15);

  // An eccentric offset carries the pivot around a circle of that radius, axis tilt unchanged.
  const Gyration e = cone_gyration(1.5e-3);
  for (double t : {0.0, 0.004, 0.03}) {
    const Pose p = e.pose(t);
    CHECK(norm(p.apply(e.pivot) - (e.pivot + 1.5e-3 * e.azimuth(t))) < 1e-16);
    CHECK(angle_between(rotate(p.rotation, a), a) == Approx(0.5 * deg).epsilon(1e-12));
  }
  // Without tilt it is a circular translation at speed offset * precession speed.
  const Gyration c = Gyration::make({}, {0, 0, 1}, 0.0, 10.0, 0.01);
  CHECK(norm(c.kinematics(0.3).omega) == 0);
  CHECK(norm(c.velocity_at({1, 2, 3}, 0.3)) == Approx(0.1).epsilon(1e-14));
  CHECK_THROWS_AS(Gyration::make({}, {0, 0, 1}, 0.1, 1.0, 0, 0, {0, 0, 2}), std::invalid_argument);
}

TEST_CASE("free spin integrates the torque about the axis: phi = 0.5 tau / I t^2", "[wall][motion]") {
  const double inertia = 1.304, torque = 2.5, dt = 1e-4;
  FreeSpin s = FreeSpin::make({0, 0, -0.1718}, {0, 0, 3}, inertia);
  for (int i = 0; i < 1000; ++i) s.advance(torque, dt);
  const double t = 1000 * dt;
  CHECK(s.angle == Approx(0.5 * torque / inertia * t * t).epsilon(1e-12));
  CHECK(s.angular_speed == Approx(torque / inertia * t).epsilon(1e-12));
  const Vec3 b{0.1, 0, 0};
  const Vec3 x = s.pose(0).apply(b);
  CHECK(std::atan2(x.y, x.x) == Approx(s.angle).epsilon(1e-12));
  CHECK(norm(s.velocity_at(x, 0) - s.angular_speed * cross(Vec3{0, 0, 1}, x - s.point)) < 1e-15);
  CHECK_THROWS_AS(FreeSpin::make({}, {0, 0, 1}, 0.0), std::invalid_argument);
}

TEST_CASE("gyration with free spin: world = gyration(t) o spin(phi) o mesh", "[wall][motion]") {
  const Gyration g = cone_gyration();
  const double inertia = 1.304, torque = -4.0, dt = 2e-5;
  GyrationWithFreeSpin gs = GyrationWithFreeSpin::make(g, inertia);
  const Vec3 a{0, 0, 1};
  const Vec3 b{0.16, 0.01, 0.0};  // a point of the mantle's base rim
  double t = 0;
  for (int i = 0; i < 2000; ++i) {
    gs.advance(torque, dt);
    t += dt;
    if (i % 500 != 499) continue;
    INFO("t = " << t);
    CHECK(gs.spin.angle == Approx(0.5 * torque / inertia * t * t).epsilon(1e-11));
    const Pose p = gs.pose(t);
    const Quat qs = Quat::from_axis_angle(a, gs.spin.angle);
    CHECK(norm(p.apply(b) - g.pose(t).apply(rotate(qs, b - g.pivot) + g.pivot)) < 1e-15);
    CHECK(norm(p.apply(g.pivot) - g.pivot) < 1e-16);  // the pivot stays fixed
    const Vec3 n = rotate(p.rotation, a);
    CHECK(angle_between(n, a) == Approx(0.5 * deg).epsilon(1e-11));  // spin keeps the tilt
    CHECK(norm(n - g.own_axis(t)) < 1e-15);
    const Vec3 omega = gs.kinematics(t).omega;
    CHECK(norm(omega - (616 * rpm * (a - n) + gs.spin.angular_speed * n)) < 1e-13);
    // velocity_at against central differences with the spin angle advanced at its current speed.
    const double h = 1e-7;
    GyrationWithFreeSpin plus = gs, minus = gs;
    plus.spin.angle += gs.spin.angular_speed * h;
    minus.spin.angle -= gs.spin.angular_speed * h;
    const Vec3 fd = (plus.pose(t + h).apply(b) - minus.pose(t - h).apply(b)) / (2 * h);
    CHECK(norm(gs.velocity_at(p.apply(b), t) - fd) < 1e-7);
  }
  // Spinning at the precession speed is the "mantle turning with the eccentric" case: the axis is
  // still tilted the same, but now omega has the full precession speed along n.
  GyrationWithFreeSpin with = GyrationWithFreeSpin::make(g, inertia, 0.0, 616 * rpm);
  CHECK(norm(with.kinematics(0.01).omega - 616 * rpm * a) < 1e-12);
}

TEST_CASE("translation tables interpolate linearly and hold outside their range", "[wall][motion]") {
  const auto m = TabulatedTranslation::from_table({1.0, 2.0, 4.0}, {{0, 0, 0}, {0, 0, -0.1}, {0.2, 0, -0.1}});
  CHECK(norm(m.pose(0.0).translation) == 0);
  CHECK(norm(m.velocity_at({1, 1, 1}, 0.5)) == 0);
  CHECK(norm(m.pose(1.5).translation - Vec3{0, 0, -0.05}) < 1e-16);
  CHECK(norm(m.velocity_at({}, 1.5) - Vec3{0, 0, -0.1}) < 1e-16);
  CHECK(norm(m.pose(2.0).translation - Vec3{0, 0, -0.1}) < 1e-16);  // at a knot
  CHECK(norm(m.pose(3.0).translation - Vec3{0.1, 0, -0.1}) < 1e-16);
  CHECK(norm(m.velocity_at({}, 3.0) - Vec3{0.1, 0, 0}) < 1e-16);
  CHECK(norm(m.pose(9.0).translation - Vec3{0.2, 0, -0.1}) < 1e-16);
  CHECK(norm(m.velocity_at({}, 9.0)) == 0);
  CHECK(m.pose(1.3).rotation.w == 1);
  // The full table size works; binary search agrees with the formula.
  std::vector<double> times;
  std::vector<Vec3> xs;
  for (int k = 0; k < TabulatedTranslation::max_knots; ++k) {
    times.push_back(0.1 * k);
    xs.push_back({std::sin(0.1 * k), 0, 0});
  }
  const auto big = TabulatedTranslation::from_table(times, xs);
  for (int k = 0; k + 1 < TabulatedTranslation::max_knots; ++k) {
    const double t = 0.1 * k + 0.03;
    CHECK(big.pose(t).translation.x == Approx(xs[k].x + 0.3 * (xs[k + 1].x - xs[k].x)).margin(1e-14));
  }
  times.push_back(100);
  xs.push_back({});
  CHECK_THROWS_AS(TabulatedTranslation::from_table(times, xs), std::invalid_argument);
  CHECK_THROWS_AS(TabulatedTranslation::from_table({0, 1, 1}, {{}, {}, {}}), std::invalid_argument);
  CHECK_THROWS_AS(TabulatedTranslation::from_table({0, 1}, {{}}), std::invalid_argument);
  CHECK_THROWS_AS(TabulatedTranslation::from_table({}, {}), std::invalid_argument);
}

TEST_CASE("WallMotion dispatches each kind and holds still before its start time", "[wall][motion]") {
  const Vec3 b{0.12, -0.04, 0.07};
  const AxisRotation r = AxisRotation::make({0, 0, 0}, {0, 0, 1}, 50.0, 0.2);
  const WallMotion rot = WallMotion::make(r, 2.0);
  CHECK(norm(rot.pose(0.5).apply(b) - r.pose(0).apply(b)) < 1e-16);  // tau = 0 pose before the start
  CHECK(norm(rot.velocity_at(b, 0.5)) == 0);
  CHECK(norm(rot.pose(2.3).apply(b) - r.pose(0.3).apply(b)) < 1e-14);  // 2.3 - 2.0 is not 0.3 exactly
  CHECK(norm(rot.velocity_at(b, 2.3) - r.velocity_at(b, 0.3)) < 1e-13);

  const WallMotion tr = WallMotion::make(Translation::at_velocity({0, 0, -1}), 1.0);
  CHECK(norm(tr.pose(0.5).translation) == 0);
  CHECK(norm(tr.pose(1.25).translation - Vec3{0, 0, -0.25}) < 1e-16);

  const Gyration g = cone_gyration();
  const WallMotion gyr = WallMotion::make(g, 2.0);
  CHECK(norm(gyr.pose(2.01).apply(b) - g.pose(0.01).apply(b)) < 1e-15);
  CHECK(norm(gyr.velocity_at(b, 1.0)) == 0);

  WallMotion cone = WallMotion::make(GyrationWithFreeSpin::make(g, 1.304), 2.0);
  CHECK(cone.has_free_spin());
  for (int i = 0; i < 10; ++i) cone.advance_free_spin(1.0, 1e-3);
  // Before the start the spin is already free; the gyration holds its phase-0 tilt.
  const Vec3 axis_point{0, 0, 0.1};
  Vec3 point, direction;
  cone.spin_axis(1.0, point, direction);
  CHECK(norm(direction - g.own_axis(0)) < 1e-15);
  CHECK(norm(point - g.pivot) < 1e-16);
  const Vec3 v = cone.velocity_at(cone.pose(1.0).apply(axis_point + Vec3{0.1, 0, 0}), 1.0);
  CHECK(norm(v) == Approx(cone.spin_state().angular_speed * 0.1).epsilon(1e-3));
  cone.spin_axis(2.5, point, direction);
  CHECK(norm(direction - g.own_axis(0.5)) < 1e-15);

  WallMotion fixed = WallMotion::fixed();
  fixed.advance_free_spin(1.0, 1.0);  // no-op
  CHECK(fixed.spin_state().angle == 0);
  fixed.spin_axis(0, point, direction);
  CHECK(norm(direction) == 0);
  const WallMotion spin = WallMotion::make(FreeSpin::make({1, 0, 0}, {0, 1, 0}, 2.0, 0.5, 3.0));
  spin.spin_axis(7, point, direction);
  CHECK(norm(direction - Vec3{0, 1, 0}) == 0);
  CHECK(norm(spin.velocity_at({1, 0, 1}, 7) - Vec3{3, 0, 0}) < 1e-15);
}

TEST_CASE("active windows switch walls on and off at set times", "[wall][motion]") {
  const ActiveWindow w{0.2, 0.6};
  CHECK_FALSE(w.active(0.1999));
  CHECK(w.active(0.2));
  CHECK(w.active(0.5999));
  CHECK_FALSE(w.active(0.6));
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(ActiveWindow{-inf, inf}.active(-1e30));
  CHECK_FALSE(ActiveWindow{-inf, 0.0}.active(0.0));
}

TEST_CASE("composed motions: the pose is the outer motion's after the inner one's, velocity_at its derivative",
          "[wall][motion]") {
  // A rotor that turns about its own axis (+z through (0.1, 0, 0)) at 300 rpm on a frame moving at
  // (0.2, -0.1, 0.05) m/s; and a mantle that gyrates while a table shifts it.
  const WallMotion spin = WallMotion::make(AxisRotation::make({0.1, 0, 0}, {0, 0, 1}, 300 * rpm), 0.01);
  const WallMotion drift = WallMotion::make(Translation::at_velocity({0.2, -0.1, 0.05}), 0.01);
  const WallMotion rotor = WallMotion::compose(spin, drift);
  const WallMotion table = WallMotion::make(Translation::through({0.0, 0.02, 0.05}, {{0, 0, 0}, {0.003, 0, 0.001}, {0, 0.002, 0}}));
  const WallMotion mantle = WallMotion::compose(WallMotion::make(cone_gyration(0.002)), table);
  REQUIRE(rotor.composed());
  const Vec3 b{0.13, 0.04, -0.02};
  for (double t : {0.0, 0.005, 0.011, 0.03, 0.047}) {
    CAPTURE(t);
    // The pose by hand: turn b about the rotor's axis by its angle, then shift it by the drift.
    const double tau = std::max(0.0, t - 0.01);
    const Vec3 turned = spin.pose(t).apply(b);
    const Vec3 expected = turned + tau * Vec3{0.2, -0.1, 0.05};
    CHECK(norm(rotor.pose(t).apply(b) - expected) < 1e-15);
    CHECK(norm(mantle.pose(t).apply(b) - table.pose(t).apply(WallMotion::make(cone_gyration(0.002)).pose(t).apply(b))) <
          1e-15);
  }
  // The velocity field is the pose's time derivative (O(h^2) central differences; the table's
  // knots at 0.02 s, and the rotor's start at 0.01 s, are avoided).
  CHECK(fd_velocity_error(rotor, 1e-6, {0.015, 0.03, 0.047}) < 1e-7);
  CHECK(fd_velocity_error(mantle, 1e-6, {0.005, 0.012, 0.03, 0.047}) < 1e-7);
  // Before its start the rotor holds its first pose at rest.
  CHECK(norm(rotor.velocity_at({0.3, 0.1, 0}, 0.005)) == 0.0);
  // The order matters: turning after the shift turns the shifted body about the fixed axis.
  const WallMotion other = WallMotion::compose(drift, spin);
  CHECK(norm(other.pose(0.04).apply(b) - rotor.pose(0.04).apply(b)) > 1e-3);
  CHECK(fd_velocity_error(other, 1e-6, {0.015, 0.03}) < 1e-7);
}

TEST_CASE("composed motions of one kind: two rotations about one axis add their angles", "[wall][motion]") {
  const WallMotion r = WallMotion::make(AxisRotation::make({0.1, 0, 0}, {0, 0, 1}, 10.0, 0.3), 0.5);
  const WallMotion twice = WallMotion::compose(r, r);
  const WallMotion sum = WallMotion::make(AxisRotation::make({0.1, 0, 0}, {0, 0, 1}, 20.0, 0.6), 0.5);
  const Vec3 b{0.13, 0.04, -0.02};
  for (double t : {0.0, 0.6, 0.91}) {
    CAPTURE(t);
    CHECK(norm(twice.pose(t).apply(b) - sum.pose(t).apply(b)) < 1e-15);
    CHECK(norm(twice.velocity_at(b, t) - sum.velocity_at(b, t)) < 1e-14);
  }
}

TEST_CASE("composed motions: what cannot compose is refused", "[wall][motion]") {
  const WallMotion r = WallMotion::make(AxisRotation::make({0, 0, 0}, {0, 0, 1}, 10.0));
  const WallMotion v = WallMotion::make(Translation::at_velocity({1, 0, 0}));
  CHECK_THROWS_WITH(WallMotion::compose(r, WallMotion::make(Translation::at_velocity({1, 0, 0}), 0.5)), Catch::Contains("same time"));
  CHECK_THROWS_WITH(WallMotion::compose(WallMotion::make(FreeSpin::make({0, 0, 0}, {0, 0, 1}, 1.0, 0.0, 0.0)), v),
                    Catch::Contains("only prescribed motions"));
  CHECK_THROWS_WITH(WallMotion::compose(WallMotion::compose(r, v), v), Catch::Contains("only prescribed motions"));
}

TEST_CASE("the motion list: one case-file type per motion, keys of their own", "[wall][motion]") {
  const std::vector<std::string> names = WallMotion::type_names();
  REQUIRE(static_cast<int>(names.size()) == WallMotionList::size);
  for (std::size_t i = 0; i < names.size(); ++i) {
    CAPTURE(names[i]);
    CHECK(std::string(WallMotion::type_name(static_cast<int>(i))) == names[i]);
    CHECK(std::count(names.begin(), names.end(), names[i]) == 1);
    CHECK(names[i] != "composed");  // the case file's word for two motions composed
    const std::vector<std::string> keys = WallMotion::keys(names[i]);
    CHECK(std::count(keys.begin(), keys.end(), "type") == 0);
    CHECK(std::count(keys.begin(), keys.end(), "start_time") <= 1);
  }
  CHECK(WallMotion::index_of<FixedMotion> == 0);  // the default record is fixed
  CHECK(WallMotion{}.holds<FixedMotion>());
  CHECK(WallMotion::index_of<GyrationWithFreeSpin> == WallMotionList::size - 1);
  CHECK_THROWS_AS(WallMotion::fixed().get<AxisRotation>(), std::logic_error);
}

// Rigid-body rotation with the full body-frame inertia: conservation laws and precession.
#include <catch2/catch.hpp>

#include <cmath>

#include "kernels/RigidBody.hpp"

using namespace oredem;

TEST_CASE("torque-free asymmetric body: L exact, energy kept, intermediate-axis flip", "[rigid_body]") {
  const Vec3 inertia{1.0, 2.0, 3.0};
  Quat q;
  // Spin mostly about the intermediate axis (unstable), with a small perturbation.
  Vec3 w = rotate(q, Vec3{1e-3, 1.0, 1e-3});
  const Vec3 L0 = angular_momentum(q, inertia, w);
  const double e0 = rotational_energy(q, inertia, w);
  const double dt = 1e-3;
  int sign_changes = 0;
  double prev_wy = 1.0;
  double max_de = 0, max_dl = 0;
  for (int step = 0; step < 100000; ++step) {
    advance_rotation(q, w, Vec3{}, inertia, dt);
    const Vec3 wb = rotate_inverse(q, w);
    if (wb.y * prev_wy < 0) ++sign_changes;
    prev_wy = wb.y;
    const Vec3 L = angular_momentum(q, inertia, w);
    max_dl = std::fmax(max_dl, norm(L - L0) / norm(L0));
    max_de = std::fmax(max_de, std::fabs(rotational_energy(q, inertia, w) - e0) / e0);
  }
  // No torque: L changes only by round-off in the frame changes w <-> L (a random walk of
  // ~1e-16 per step, 1e5 steps: ~1e-11 seen); any modelling error would be O(dt) = 1e-3.
  INFO("max relative change of L " << max_dl << ", of energy " << max_de);
  CHECK(max_dl < 1e-9);
  // Implicit midpoint: energy error O(dt^2) and bounded; 1e-5 is well above what it shows.
  CHECK(max_de < 1e-5);
  // 100 s of motion: the body-frame intermediate component flips sign repeatedly.
  CHECK(sign_changes >= 4);
}

TEST_CASE("symmetric top: body-frame angular velocity precesses at (I3 - I1)/I1 w3", "[rigid_body]") {
  const double i1 = 1.0, i3 = 1.6;
  const Vec3 inertia{i1, i1, i3};
  Quat q;
  const double w3 = 2.0, w_perp = 0.3;
  Vec3 w{w_perp, 0.0, w3};
  const double omega = (i3 - i1) / i1 * w3;  // Euler's equations, body frame
  const double dt = 1e-4, t_end = 5.0;
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int step = 0; step < steps; ++step) advance_rotation(q, w, Vec3{}, inertia, dt);
  const Vec3 wb = rotate_inverse(q, w);
  // Body frame: (w_perp cos(omega t), w_perp sin(omega t), w3) with the sign of Euler's equations
  // dw1/dt = -(I3-I1)/I1 w3 w2, dw2/dt = (I3-I1)/I1 w3 w1.
  CHECK(wb.x == Approx(w_perp * std::cos(omega * t_end)).margin(1e-5));
  CHECK(wb.y == Approx(w_perp * std::sin(omega * t_end)).margin(1e-5));
  CHECK(wb.z == Approx(w3).margin(1e-9));
}

TEST_CASE("constant torque about a principal axis spins the body up linearly", "[rigid_body]") {
  const Vec3 inertia{0.5, 0.7, 0.9};
  Quat q = Quat::from_axis_angle(Vec3{1, 1, 0}, 0.4);
  Vec3 w{};
  const Vec3 axis = rotate(q, Vec3{0, 0, 1});
  const double tau = 0.2, dt = 1e-3;
  for (int step = 0; step < 1000; ++step) advance_rotation(q, w, tau * axis, inertia, dt);
  CHECK(dot(w, axis) == Approx(tau * 1.0 / 0.9).epsilon(1e-9));
  CHECK(norm(w - dot(w, axis) * axis) < 1e-12);
}

TEST_CASE("translation under gravity and force", "[rigid_body]") {
  Vec3 x{}, v{1, 0, 0};
  for (int i = 0; i < 1000; ++i) advance_translation(x, v, Vec3{0, 2.0, 0}, 2.0, Vec3{0, 0, -9.81}, 1e-3);
  CHECK(v.x == Approx(1.0));
  CHECK(v.y == Approx(1.0));
  CHECK(v.z == Approx(-9.81));
  CHECK(x.x == Approx(1.0));
}

TEST_CASE("isotropic bodies take the exact one-step rotation, equal to the general update", "[rigid_body]") {
  Quat q1 = Quat::from_axis_angle(Vec3{1, -2, 0.5}, 0.8), q2 = q1;
  Vec3 w1{3, -1, 2}, w2 = w1;
  const double dt = 1e-4;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 torque{0.1 * std::sin(0.01 * i), 0.05, -0.02};
    advance_rotation(q1, w1, torque, Vec3{0.7, 0.7, 0.7}, dt);                 // fast path
    advance_rotation(q2, w2, torque, Vec3{0.7, 0.7, 0.7 * (1 + 1e-13)}, dt);  // general path
  }
  CHECK(norm(w1 - w2) < 1e-9 * norm(w1));
  CHECK(std::fabs(q1.w - q2.w) + std::fabs(q1.x - q2.x) + std::fabs(q1.y - q2.y) + std::fabs(q1.z - q2.z) < 1e-9);
}

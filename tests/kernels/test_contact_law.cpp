// The contact law of spec section 7 against its analytical properties.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/Timestep.hpp"
#include "kernels/ContactLaw.hpp"

using namespace oredem;

namespace {

// A mass m hits a rigid wall at speed v0 (1 DOF, symplectic Euler like the DEM integrator);
// returns the rebound speed over the impact speed.
double restitution_of_impact(double m, double kc, double eps, double dt, double v0) {
  const double kd = kc / (eps * eps);
  double x = 0, v = v0, f_prev = 0, s_prev = 0;  // x = overlap, v = approach speed
  for (int step = 0; step < 100000; ++step) {
    const double f = HystereticLinearSpring::normal_force(x, s_prev, f_prev, kc, kd);
    s_prev = x;
    f_prev = f;
    v -= dt * f / m;
    x += dt * v;
    if (x <= 0 && v < 0) return -v / v0;
  }
  return -1;
}

// Exact restitution of the continuous law (3.29)-(3.30): energy in K_c s_max^2 / 2; energy
// out along the unloading line F = K_c s_max - K_d (s_max - s) down to where it meets the floor
// 0.001 K_c s at s*, then along the floor to s = 0.
double restitution_of_law(double eps) {
  const double kc = 1.0, kd = 1.0 / (eps * eps), smax = 1.0;
  const double s_star = smax * (kd - kc) / (kd - 0.001 * kc);
  const double u = smax - s_star;
  const double out = kc * smax * u - 0.5 * kd * u * u + 0.5 * 0.001 * kc * s_star * s_star;
  return std::sqrt(out / (0.5 * kc * smax * smax));
}

}  // namespace

TEST_CASE("hysteretic spring: loading follows K_c, unloading K_d, never pulls", "[contact]") {
  const double kc = 1e6, kd = kc / 0.09;
  // First loading from zero.
  CHECK(HystereticLinearSpring::normal_force(1e-4, 0, 0, kc, kd) == Approx(kc * 1e-4));
  // Unloading from (s = 2e-4, F = K_c s): slope K_d.
  const double f_max = kc * 2e-4;
  CHECK(HystereticLinearSpring::normal_force(1.9e-4, 2e-4, f_max, kc, kd) == Approx(f_max - kd * 1e-5));
  // Unloading far below: floor 0.001 K_c s, not zero, not negative.
  CHECK(HystereticLinearSpring::normal_force(1.5e-4, 2e-4, f_max, kc, kd) == Approx(0.001 * kc * 1.5e-4));
  // Reloading after a partial unload follows K_d until it meets the K_c s line (3.29).
  const double f_un = f_max - kd * 1e-5;
  CHECK(HystereticLinearSpring::normal_force(1.95e-4, 1.9e-4, f_un, kc, kd) == Approx(f_un + kd * 5e-6));
  CHECK(HystereticLinearSpring::normal_force(2.5e-4, 1.9e-4, f_un, kc, kd) == Approx(kc * 2.5e-4));
  // A fragment's contact starting at zero force at the current overlap reloads along K_d.
  CHECK(HystereticLinearSpring::normal_force(3.01e-4, 3e-4, 0.0, kc, kd) == Approx(kd * 1e-6));
  // No overlap, no force.
  CHECK(HystereticLinearSpring::normal_force(-1e-6, 1e-6, 5.0, kc, kd) == 0.0);
}

TEST_CASE("hysteretic spring: restitution coefficient of an impact equals eps", "[contact]") {
  const double m = 2.55e-4, kc = 2.7e6;
  for (double eps : {0.1, 0.3, 0.6, 0.9}) {
    // Without the 0.001 K_c s floor the law gives exactly eps (energy in K_c s^2/2, out
    // (K_c s)^2/(2 K_d)); the floor returns a little more, which matters at small eps (0.1 ->
    // 0.1048). The integrated impact must converge to the law's exact value as dt -> 0, and
    // with the production timestep (>= 4 steps in the unloading phase) be within 8%.
    const double exact = restitution_of_law(eps);
    CHECK(exact == Approx(eps).epsilon(0.05));
    const double dt = contact_timestep(m, kc, eps);
    const double e_coarse = restitution_of_impact(m, kc, eps, dt, 1.0);
    const double e_fine = restitution_of_impact(m, kc, eps, dt / 200, 1.0);
    INFO("eps " << eps << " exact " << exact << " coarse " << e_coarse << " fine " << e_fine);
    CHECK(std::fabs(e_fine - exact) < 2e-3 * exact);
    CHECK(std::fabs(e_coarse - exact) < 0.08 * exact);
  }
}

TEST_CASE("hysteretic spring: with eps = 1 a bouncing mass keeps its energy", "[contact]") {
  const double m = 1e-3, kc = 1e5, g = 9.81;
  const double dt = contact_timestep(m, kc, 1.0) / 4;
  double x = 0.01, v = 0, f_prev = 0, s_prev = 0;  // x = height of the bottom above the plate
  const double e0 = m * g * x;
  int bounces = 0;
  bool in_contact = false;
  for (long step = 0; step < 20000000 && bounces < 50; ++step) {
    const double s = -x;
    const double f = HystereticLinearSpring::normal_force(s, s_prev, f_prev, kc, kc);
    s_prev = s;
    f_prev = f;
    v += dt * (f / m - g);
    x += dt * v;
    if (s > 0) in_contact = true;
    if (in_contact && x > 0) {
      in_contact = false;
      ++bounces;
    }
  }
  REQUIRE(bounces == 50);
  const double e = 0.5 * m * v * v + m * g * x;
  CHECK(e == Approx(e0).epsilon(0.01));
}

TEST_CASE("Coulomb tangential spring: sticks under mu F_n, slides at mu_dynamic F_n", "[contact]") {
  const double kt = 1e5, fn = 10.0;
  int sliding = 0;
  // Small displacement: elastic, opposing the displacement.
  Vec3 f = CoulombTangentialSpring::force(Vec3{}, Vec3{1e-6, 0, 0}, kt, fn, 0.5, 0.4, 0, sliding);
  CHECK(f.x == Approx(-0.1));
  CHECK(sliding == 0);
  // Beyond the static bound: slides, force = mu_dynamic F_n along the trial direction.
  f = CoulombTangentialSpring::force(Vec3{}, Vec3{0, 1e-4, 0}, kt, fn, 0.5, 0.4, 0, sliding);
  CHECK(sliding == 1);
  CHECK(f.y == Approx(-4.0));
  CHECK(f.x == 0.0);
  // While sliding, the dynamic bound decides: a trial of 4.5 N (< mu_s F_n = 5) still slides.
  f = CoulombTangentialSpring::force(Vec3{0, -4.0, 0}, Vec3{0, 5e-6, 0}, kt, fn, 0.5, 0.4, 1, sliding);
  CHECK(sliding == 1);
  CHECK(norm(f) == Approx(4.0));
  // A sliding contact whose trial force drops under mu_d F_n sticks again.
  f = CoulombTangentialSpring::force(Vec3{0, -4.0, 0}, Vec3{0, -1e-5, 0}, kt, fn, 0.5, 0.4, 1, sliding);
  CHECK(sliding == 0);
  CHECK(f.y == Approx(-3.0));
}

TEST_CASE("tangential force history is carried into the new tangent plane with its magnitude", "[contact]") {
  const Vec3 ft{3, 0, 4};
  const Vec3 n{0, 0, 1};
  const Vec3 r = rotate_tangential_force(ft, n);
  CHECK(norm(r) == Approx(5.0));
  CHECK(r.z == Approx(0.0).margin(1e-15));
  CHECK(r.x == Approx(5.0));
}

TEST_CASE("contact stiffness: springs in series, K_d = K_c / eps^2", "[contact]") {
  // Ore (5e8 Pa) against steel (1e11 Pa), both sides at the particle's size 5.5 mm.
  const ContactStiffness k = contact_stiffness(5e8, 5.5e-3, 1e11, 5.5e-3, 0.3);
  CHECK(k.k_i == Approx(2.75e6));
  CHECK(k.kc == Approx(2.75e6 * 5.5e8 / (2.75e6 + 5.5e8)));
  CHECK(k.kd == Approx(k.kc / 0.09));
  // The energy splits by stiffness: the sum of the two springs' energies is F^2 / (2 K_c).
  const double fn = 7.0;
  CHECK(spring_energy(fn, k.k_i) + spring_energy(fn, k.k_j) == Approx(fn * fn / (2 * k.kc)));
}

TEST_CASE("timestep rule of spec section 7", "[contact]") {
  const double m = 1e-3, kc = 1e6;
  const double tl = 0.5 * M_PI * std::sqrt(m / kc);
  CHECK(loading_time(m, kc) == Approx(tl));
  CHECK(contact_timestep(m, kc, 0.3) == Approx(tl / 15));       // t/15 < 0.3 t / 4
  CHECK(contact_timestep(m, kc, 0.1) == Approx(0.1 * tl / 4));  // the unloading phase decides
  // The seed's ratio: eps 0.1 gives a timestep 2.66x shorter than eps 0.3 (spec section 7: 2.67).
  CHECK(contact_timestep(m, kc, 0.3) / contact_timestep(m, kc, 0.1) == Approx(2.6667).epsilon(0.01));
}

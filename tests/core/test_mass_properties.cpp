// Mass properties: closed forms for boxes and Platonic solids, Monte Carlo for a generated shape,
// and the principal frame.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"

using namespace oredem;

namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return normalized(Quat{g(rng), g(rng), g(rng), g(rng)});
}

Eigen::Matrix3d rotation_matrix(const Quat& q) {
  Eigen::Matrix3d r;
  for (int j = 0; j < 3; ++j) {
    const Vec3 c = rotate(q, Vec3{j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0});
    r.col(j) << c.x, c.y, c.z;
  }
  return r;
}

/// Checks volume and inertia (about the centroid, input axes) against expectations, relatively.
void require_close(const MassProperties& m, double volume, const Eigen::Matrix3d& inertia, const Vec3& centroid,
                   double size) {
  CHECK(m.volume == Approx(volume).epsilon(1e-12));
  CHECK(norm(m.centroid - centroid) <= 1e-12 * size);
  CHECK((m.inertia - inertia).norm() <= 1e-12 * inertia.norm());
}

}  // namespace

TEST_CASE("mass properties of boxes and Platonic solids match closed forms", "[core][mass]") {
  std::mt19937_64 rng(11);
  const double a = 0.37;  // edge length
  const double s5 = std::sqrt(5.0);
  struct Closed {
    RegularPolyhedron kind;
    double volume;   // / a^3
    double inertia;  // isotropic moment / (volume a^2)
  };
  for (const Closed& c :
       {Closed{RegularPolyhedron::tetrahedron, 1 / (6 * std::sqrt(2.0)), 1.0 / 20}, Closed{RegularPolyhedron::cube, 1, 1.0 / 6},
        Closed{RegularPolyhedron::octahedron, std::sqrt(2.0) / 3, 1.0 / 10},
        Closed{RegularPolyhedron::dodecahedron, (15 + 7 * s5) / 4, (95 + 39 * s5) / 300},
        Closed{RegularPolyhedron::icosahedron, 5 * (3 + s5) / 12, (3 + s5) / 20}}) {
    ConvexPolyhedron p = make_regular_polyhedron(c.kind, a);
    const double v = c.volume * a * a * a;
    const Eigen::Matrix3d inertia = c.inertia * v * a * a * Eigen::Matrix3d::Identity();
    require_close(mass_properties(p), v, inertia, {}, a);
    // Moved and turned: same volume, centroid at the translation, isotropic inertia unchanged.
    const Vec3 t{1.5, -0.25, 3};
    p.transform(random_rotation(rng), t);
    require_close(mass_properties(p), v, inertia, t, a);
  }
  const double lx = 0.3, ly = 0.2, lz = 0.05;
  ConvexPolyhedron box = make_box(lx, ly, lz);
  const double v = lx * ly * lz;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia.diagonal() << v * (ly * ly + lz * lz) / 12, v * (lx * lx + lz * lz) / 12, v * (lx * lx + ly * ly) / 12;
  require_close(mass_properties(box), v, inertia, {}, lx);
  const Quat q = random_rotation(rng);
  const Vec3 t{-2, 0.1, 0.7};
  box.transform(q, t);
  const Eigen::Matrix3d r = rotation_matrix(q);
  require_close(mass_properties(box), v, r * inertia * r.transpose(), t, lx);

  const MassProperties sphere = sphere_mass_properties(0.2);
  CHECK(sphere.volume == Approx(4.0 / 3.0 * math::pi * 0.008).epsilon(1e-14));
  CHECK(sphere.inertia(2, 2) == Approx(0.4 * sphere.volume * 0.04).epsilon(1e-14));
}

TEST_CASE("a generated shape's volume and inertia match a Monte Carlo estimate", "[core][mass]") {
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(3), 99);
  p.transform(Quat::from_axis_angle({1, 2, 3}, 0.4), {0.3, 0.1, -0.2});  // not centred, not aligned
  const MassProperties m = mass_properties(p);
  // Raw moments about the origin: integral of x_i and of x_i x_j.
  const Eigen::Vector3d c(m.centroid.x, m.centroid.y, m.centroid.z);
  const Eigen::Matrix3d cov = 0.5 * m.inertia.trace() * Eigen::Matrix3d::Identity() - m.inertia;
  const Eigen::Matrix3d second = cov + m.volume * c * c.transpose();
  const Eigen::Vector3d first = m.volume * c;

  Vec3 lo, hi;
  p.bounding_box(lo, hi);
  const Vec3 ext = hi - lo;
  const double box_volume = ext.x * ext.y * ext.z;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0, 1);
  const long n = 4000000;
  // Sums of f and f^2 for f = indicator * {1, x_i, x_i x_j}.
  double s[10] = {}, s2[10] = {};
  for (long k = 0; k < n; ++k) {
    const Vec3 x{lo.x + ext.x * u(rng), lo.y + ext.y * u(rng), lo.z + ext.z * u(rng)};
    if (!p.contains(x)) continue;
    const double f[10] = {1, x.x, x.y, x.z, x.x * x.x, x.y * x.y, x.z * x.z, x.x * x.y, x.x * x.z, x.y * x.z};
    for (int i = 0; i < 10; ++i) {
      s[i] += f[i];
      s2[i] += f[i] * f[i];
    }
  }
  const double exact[10] = {m.volume,     first(0),     first(1),     first(2),     second(0, 0),
                            second(1, 1), second(2, 2), second(0, 1), second(0, 2), second(1, 2)};
  for (int i = 0; i < 10; ++i) {
    const double mean = s[i] / n, var = s2[i] / n - mean * mean;
    const double estimate = box_volume * mean, sigma = box_volume * std::sqrt(var / n);
    INFO("moment " << i << ": exact " << exact[i] << ", Monte Carlo " << estimate << " +- " << sigma);
    CHECK(std::abs(estimate - exact[i]) <= 4.5 * sigma);
  }
}

TEST_CASE("the principal frame diagonalises the inertia and centres the shape", "[core][mass]") {
  for (int shape = 1; shape <= 4; ++shape) {
    const ConvexPolyhedron original = generate_particle_shape(spec_particle_shape(shape), 5 + shape);
    ConvexPolyhedron body = original;
    const PrincipalFrameChange change = to_principal_frame(body);
    REQUIRE(body.check().empty());
    const MassProperties m = mass_properties(body);
    const double size = original.bounding_box_diagonal();
    CHECK(norm(m.centroid) <= 1e-13 * size);
    CHECK(m.volume == Approx(change.volume).epsilon(1e-13));
    const double scale = m.inertia.trace();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j) CHECK(std::abs(m.inertia(i, j)) <= 1e-12 * scale);
    CHECK(m.inertia(0, 0) == Approx(change.principal_moments.x).epsilon(1e-12));
    CHECK(m.inertia(1, 1) == Approx(change.principal_moments.y).epsilon(1e-12));
    CHECK(m.inertia(2, 2) == Approx(change.principal_moments.z).epsilon(1e-12));
    CHECK(change.principal_moments.x <= change.principal_moments.y);
    CHECK(change.principal_moments.y <= change.principal_moments.z);
    // Back to the input: x = centroid + rotate(rotation, x_b).
    for (int v = 0; v < body.num_vertices(); ++v)
      CHECK(norm(change.centroid + rotate(change.rotation, body.vertices[v]) - original.vertices[v]) <= 1e-13 * size);
  }
  Eigen::Matrix3d reflected = Eigen::Matrix3d::Zero();
  reflected.diagonal() << 3, 2, 1;
  const PrincipalAxes pa = principal_axes(reflected);
  CHECK(pa.axes.determinant() == Approx(1).epsilon(1e-14));
  CHECK(pa.moments.x == Approx(1));
}

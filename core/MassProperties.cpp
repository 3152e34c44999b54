#include "core/MassProperties.hpp"

#include <cmath>
#include <stdexcept>

namespace oredem {

namespace {
Eigen::Vector3d to_eigen(const Vec3& v) { return {v.x, v.y, v.z}; }
}  // namespace

MassProperties mass_properties(const ConvexPolyhedron& poly) {
  if (poly.vertices.empty() || poly.faces.empty()) throw std::invalid_argument("mass_properties: empty polyhedron");
  // Reference point inside (the vertex mean) keeps the sums well conditioned.
  Vec3 r{};
  for (const Vec3& v : poly.vertices) r += v;
  r = r / static_cast<double>(poly.vertices.size());
  double six_volume = 0;                           // sum of det
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // 24 * integral of (x - r)
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // 120 * integral of (x - r)(x - r)^T
  for (const auto& loop : poly.faces) {
    const Eigen::Vector3d a = to_eigen(poly.vertices[loop[0]] - r);
    for (std::size_t i = 1; i + 1 < loop.size(); ++i) {
      const Eigen::Vector3d b = to_eigen(poly.vertices[loop[i]] - r);
      const Eigen::Vector3d c = to_eigen(poly.vertices[loop[i + 1]] - r);
      const double det = a.dot(b.cross(c));
      const Eigen::Vector3d s = a + b + c;
      six_volume += det;
      first += det * s;
      // Tetrahedron (0, a, b, c): integral x x^T = det/120 (a a^T + b b^T + c c^T + s s^T).
      second += det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  MassProperties m;
  m.volume = six_volume / 6.0;
  if (!(m.volume > 0)) throw std::invalid_argument("mass_properties: non-positive volume (faces inward?)");
  const Eigen::Vector3d offset = first / 24.0 / m.volume;  // centroid - r
  m.centroid = r + Vec3{offset.x(), offset.y(), offset.z()};
  const Eigen::Matrix3d cov = second / 120.0 - m.volume * offset * offset.transpose();  // about centroid
  m.inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  return m;
}

MassProperties sphere_mass_properties(double radius) {
  MassProperties m;
  m.volume = 4.0 / 3.0 * math::pi * radius * radius * radius;
  m.inertia = 0.4 * m.volume * radius * radius * Eigen::Matrix3d::Identity();
  return m;
}

PrincipalAxes principal_axes(const Eigen::Matrix3d& inertia) {
  const Eigen::Matrix3d sym = 0.5 * (inertia + inertia.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(sym);
  if (solver.info() != Eigen::Success) throw std::runtime_error("principal_axes: eigen solver failed");
  PrincipalAxes p;
  p.moments = {solver.eigenvalues()(0), solver.eigenvalues()(1), solver.eigenvalues()(2)};
  p.axes = solver.eigenvectors();
  if (p.axes.determinant() < 0) p.axes.col(2) = -p.axes.col(2);
  return p;
}

Quat quat_from_matrix(const Eigen::Matrix3d& rotation) {
  const Eigen::Quaterniond q(rotation);
  return normalized(Quat{q.w(), q.x(), q.y(), q.z()});
}

PrincipalFrameChange to_principal_frame(ConvexPolyhedron& poly) {
  const MassProperties m = mass_properties(poly);
  const PrincipalAxes pa = principal_axes(m.inertia);
  PrincipalFrameChange change;
  change.centroid = m.centroid;
  change.rotation = quat_from_matrix(pa.axes);
  change.principal_moments = pa.moments;
  change.volume = m.volume;
  // x_b = R^T (x - c): translate, then rotate by the inverse.
  poly.transform(Quat{}, -m.centroid);
  poly.transform(conj(change.rotation), Vec3{});
  return change;
}

}  // namespace oredem

#include "core/FeedRegions.hpp"

#include <algorithm>
#include <cmath>

namespace oredem {

namespace {

/// Half-extents along x, y, z of a rectangle with half sides \p hu, \p hv along \p u, \p v, or
/// of a disc of radius \p r normal to \p n: the box that holds it.
Vec3 rectangle_half_extent(const Vec3& u, const Vec3& v, double hu, double hv) {
  return {hu * std::fabs(u.x) + hv * std::fabs(v.x), hu * std::fabs(u.y) + hv * std::fabs(v.y),
          hu * std::fabs(u.z) + hv * std::fabs(v.z)};
}
Vec3 disc_half_extent(const Vec3& n, double r) {
  return {r * std::sqrt(std::max(0.0, 1 - n.x * n.x)), r * std::sqrt(std::max(0.0, 1 - n.y * n.y)),
          r * std::sqrt(std::max(0.0, 1 - n.z * n.z))};
}

}  // namespace

void InletGeometry::bounds(double r, Vec3& lo, Vec3& hi) const {
  if (kind == InletArea::box) {
    lo = box_min + r * Vec3{1, 1, 1};
    hi = box_max - r * Vec3{1, 1, 1};
    return;
  }
  // Centres lie in the plane moved r along the normal.
  const Vec3 c = centre + r * normal;
  const Vec3 h = kind == InletArea::rectangle
                     ? rectangle_half_extent(u_direction, v_direction(), std::max(0.0, 0.5 * size_u - r),
                                             std::max(0.0, 0.5 * size_v - r))
                     : disc_half_extent(normal, std::max(0.0, radius - r));
  lo = c - h;
  hi = c + h;
}

bool InletGeometry::fits(double r) const {
  switch (kind) {
    case InletArea::rectangle: return 2 * r <= size_u && 2 * r <= size_v;
    case InletArea::disc: return r <= radius;
    case InletArea::box: return 2 * r <= box_max.x - box_min.x && 2 * r <= box_max.y - box_min.y && 2 * r <= box_max.z - box_min.z;
  }
  return false;
}

Vec3 InletGeometry::place(double r, double a, double b, double c) const {
  switch (kind) {
    case InletArea::rectangle:
      return centre + r * normal + ((a - 0.5) * (size_u - 2 * r)) * u_direction +
             ((b - 0.5) * (size_v - 2 * r)) * v_direction();
    case InletArea::disc: {
      // Uniform over the disc of radius R - r: the radius as R sqrt(a), the angle 2 pi b.
      const double rho = (radius - r) * std::sqrt(a), phi = 2 * M_PI * b;
      // Any unit vector normal to the plane's normal: the component of the axis least aligned.
      const Vec3 axis = std::fabs(normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      const Vec3 u = normalized(axis - dot(axis, normal) * normal), v = cross(normal, u);
      return centre + r * normal + (rho * std::cos(phi)) * u + (rho * std::sin(phi)) * v;
    }
    case InletArea::box: {
      const Vec3 lo = box_min + r * Vec3{1, 1, 1}, span = box_max - box_min - 2 * r * Vec3{1, 1, 1};
      return lo + Vec3{span.x * a, span.y * b, span.z * c};
    }
  }
  return centre;
}

}  // namespace oredem

#include "core/SieveSize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oredem {

namespace {
double cross2(const Point2& o, const Point2& a, const Point2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}
}  // namespace

std::vector<Point2> convex_hull_2d(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Point2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower hull
    while (k >= 2 && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

double width_2d(const std::vector<Point2>& pts, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Point2& p : pts) {
    const double t = c * p[0] + s * p[1];
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  return hi - lo;
}

EnclosingSquare min_enclosing_square(const std::vector<Point2>& points) {
  const std::vector<Point2> h = convex_hull_2d(points);
  EnclosingSquare best;
  if (h.size() < 2) return best;
  const double quarter = 0.5 * math::pi;
  auto reduce = [quarter](double a) {
    a = std::fmod(a, quarter);
    return a < 0 ? a + quarter : a;
  };
  auto f = [&](double a) { return std::max(width_2d(h, a), width_2d(h, a + quarter)); };
  // Breakpoints of both widths: hull edge directions modulo pi/2.
  std::vector<double> breaks;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const Point2& a = h[i];
    const Point2& b = h[(i + 1) % h.size()];
    breaks.push_back(reduce(std::atan2(b[1] - a[1], b[0] - a[0])));
  }
  std::sort(breaks.begin(), breaks.end());
  best.side = std::numeric_limits<double>::infinity();
  auto consider = [&](double a) {
    const double v = f(a);
    if (v < best.side) {
      best.side = v;
      best.angle = reduce(a);
    }
  };
  // Extreme points along a direction.
  auto extremes = [&h](double a, Point2& d) {
    const double c = std::cos(a), s = std::sin(a);
    std::size_t imax = 0, imin = 0;
    for (std::size_t i = 1; i < h.size(); ++i) {
      const double t = c * h[i][0] + s * h[i][1];
      if (t > c * h[imax][0] + s * h[imax][1]) imax = i;
      if (t < c * h[imin][0] + s * h[imin][1]) imin = i;
    }
    d = {h[imax][0] - h[imin][0], h[imax][1] - h[imin][1]};
  };
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    const double t0 = breaks[i];
    const double t1 = i + 1 < breaks.size() ? breaks[i + 1] : breaks[0] + quarter;
    consider(t0);
    if (!(t1 > t0)) continue;
    // Inside (t0, t1): width(a) = d1 . e(a), width(a + pi/2) = (d2.y, -d2.x) . e(a).
    const double mid = 0.5 * (t0 + t1);
    Point2 d1, d2;
    extremes(mid, d1);
    extremes(mid + quarter, d2);
    const double gx = d1[0] - d2[1], gy = d1[1] + d2[0];
    if (gx == 0 && gy == 0) continue;
    const double cross_angle = std::atan2(gy, gx) + quarter;  // g . e(a) = 0
    for (int k = -3; k <= 3; ++k) {
      const double a = cross_angle + k * math::pi;
      if (a > t0 && a < t1) consider(a);
    }
  }
  return best;
}

double sieve_size(const std::vector<Vec3>& points) {
  if (points.size() < 2) return 0;
  // Longest vertex-to-vertex direction (the first pair found among equally long ones).
  double best = -1;
  Vec3 axis{1, 0, 0};
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const double l2 = norm2(points[j] - points[i]);
      if (l2 > best) {
        best = l2;
        axis = points[j] - points[i];
      }
    }
  if (!(best > 0)) return 0;
  axis = normalized(axis);
  // Orthonormal basis (u, v) of the plane perpendicular to the axis.
  const Vec3 helper = std::abs(axis.x) <= std::abs(axis.y) && std::abs(axis.x) <= std::abs(axis.z)
                          ? Vec3{1, 0, 0}
                          : (std::abs(axis.y) <= std::abs(axis.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  const Vec3 u = normalized(cross(axis, helper));
  const Vec3 v = cross(axis, u);
  std::vector<Point2> projected;
  projected.reserve(points.size());
  for (const Vec3& p : points) projected.push_back({dot(p, u), dot(p, v)});
  return min_enclosing_square(projected).side;
}

double sieve_size(const ConvexPolyhedron& poly) { return sieve_size(poly.vertices); }

}  // namespace oredem

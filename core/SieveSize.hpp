#pragma once
/// \file
/// \brief Particle size as the square-hole sieve size (BREAKAGE_MODEL.md section 8).

#include <array>
#include <vector>

#include "core/ConvexPolyhedron.hpp"

namespace oredem {

/// \brief A point in a plane.
using Point2 = std::array<double, 2>;

/// \brief The smallest square enclosing a planar point set.
struct EnclosingSquare {
  double side = 0;
  double angle = 0;  ///< the square's sides are along (cos a, sin a) and (-sin a, cos a), a in [0, pi/2)
};

/// \brief Convex hull of planar points, counter-clockwise, collinear points dropped.
std::vector<Point2> convex_hull_2d(std::vector<Point2> points);

/// \brief Width of a planar point set measured along the unit direction (cos angle, sin angle).
double width_2d(const std::vector<Point2>& points, double angle);

/// \brief Exact smallest enclosing square over all rotations: the minimum over angles of
/// max(width(a), width(a + pi/2)). Between consecutive hull-edge angles (mod pi/2) both widths
/// are concave sinusoids, so the minimum is at such an angle or where the two widths cross.
EnclosingSquare min_enclosing_square(const std::vector<Point2>& points);

/// \brief Sieve size of a convex point set: project it onto the plane perpendicular to its
/// longest vertex-to-vertex direction; the size is the side of the smallest enclosing square.
/// (A cube of side a gives a (1 + 1/sqrt 3), not a: its longest direction is a body diagonal.)
double sieve_size(const std::vector<Vec3>& points);

/// \brief sieve_size of the polyhedron's vertices.
double sieve_size(const ConvexPolyhedron& poly);

/// \brief Sieve size of a sphere: its diameter.
inline double sphere_sieve_size(double radius) { return 2 * radius; }

}  // namespace oredem

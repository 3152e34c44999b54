#pragma once
/// \file
/// \brief Particle shapes: generated superquadric polyhedra (spec shapes #1-#4), boxes, the five
/// regular polyhedra, and convex hulls of mesh files (STL ascii/binary, Wavefront OBJ).

#include <cstdint>
#include <string>
#include <vector>

#include "core/ConvexPolyhedron.hpp"

namespace oredem {

/// \brief The four parameters of a generated particle shape (MATERIALS_AND_CASES.md).
///
/// Convention: the corners lie on the superquadric |x/a|^p + |y/b|^p + |z/c|^p = 1 with
/// a = 1, b = horizontal_aspect_ratio, c = vertical_aspect_ratio, p = superquadric_degree
/// (x and y horizontal, z vertical; both ratios relative to the x semi-axis, so a ratio above 1
/// makes that axis the longer one). With 6 or more corners the six axis tips (+-a,0,0),
/// (0,+-b,0), (0,0,+-c) are corners, so the hull's bounding box is exactly 2a x 2b x 2c and the
/// aspect ratios hold exactly; the other corners are spread by seeded best-candidate sampling.
struct ParticleShapeParams {
  double vertical_aspect_ratio = 1;
  double horizontal_aspect_ratio = 1;
  int corners = 20;
  double superquadric_degree = 2;
};

/// \brief Spec shapes #1-#4 (number = 1..4): #1 (0.8, 1.0, 25, 3.0), #2 (0.5, 0.8, 20, 4.0),
/// #3 (0.7, 1.2, 25, 2.3), #4 (1.0, 1.0, 20, 2.0) as (vertical AR, horizontal AR, corners, degree).
ParticleShapeParams spec_particle_shape(int number);

/// \brief A generated particle: the convex hull of `corners` points on the scaled superquadric,
/// reproducible from \p seed (std::mt19937_64; the same shape wherever libm's sin/cos/pow agree).
/// For degree > 1 the surface is strictly convex and the hull has exactly `corners` vertices
/// (seeded points are added if some merge within the hull tolerance). Degree <= 1 (flat or
/// concave superquadrics) cannot give that in general: degree 1 yields the 6-corner octahedron.
/// Units: x semi-axis 1 (scale it, e.g. with scale_to_sieve_size). Not in its principal frame.
ConvexPolyhedron generate_particle_shape(const ParticleShapeParams& params, std::uint64_t seed);

/// \brief Box of side lengths lx, ly, lz centred at the origin, axis-aligned.
ConvexPolyhedron make_box(double lx, double ly, double lz);

/// \brief The regular (Platonic) polyhedra.
enum class RegularPolyhedron { tetrahedron, cube, octahedron, dodecahedron, icosahedron };

/// \brief A regular polyhedron of the given edge length, centroid at the origin.
ConvexPolyhedron make_regular_polyhedron(RegularPolyhedron kind, double edge_length);

/// \brief The vertices of a mesh file: .stl (ascii or binary, detected from the content) or
/// .obj (its `v x y z` lines). Throws std::runtime_error on unreadable or malformed files.
std::vector<Vec3> read_mesh_vertices(const std::string& path);

/// \brief Convex hull of a mesh file's vertices, multiplied by \p scale (e.g. 1e-3 for mm).
/// Uses a hull tolerance of 1e-7 of the size (STL stores floats).
ConvexPolyhedron shape_from_mesh_file(const std::string& path, double scale = 1.0);

/// \brief Scales \p poly about the origin so that its sieve size becomes \p size.
void scale_to_sieve_size(ConvexPolyhedron& poly, double size);

}  // namespace oredem

#pragma once
/// \file
/// \brief Host-side triangle meshes for walls: read from STL (ascii or binary) and OBJ files,
/// written to them, and generated primitives (plane, box, cylinder, cone frustum, disc, annulus).
///
/// Orientation convention (everywhere in oredem): a triangle's vertices (a, b, c) are
/// counter-clockwise seen from the side its normal points to, normal = (b - a) x (c - a)
/// normalised (the right-hand rule; Triangle in ShapeView.hpp). Particles belong on the normal
/// side of a wall. File normals (STL's "facet normal") are ignored: the vertex order decides.

#include <array>
#include <string>
#include <vector>

#include "core/ShapeView.hpp"
#include "core/Vec3.hpp"

namespace oredem {

/// \brief How the edges of a mesh are shared (edge_report()).
struct MeshEdgeReport {
  int boundary = 0;       ///< edges used by one triangle
  int interior = 0;       ///< edges used by two triangles in opposite directions (consistent)
  int misoriented = 0;    ///< edges used by two triangles in the same direction
  int non_manifold = 0;   ///< edges used by more than two triangles
  /// \brief Closed, consistently oriented 2-manifold: every edge shared by exactly two triangles
  /// that traverse it in opposite directions.
  bool closed() const { return boundary == 0 && misoriented == 0 && non_manifold == 0 && interior > 0; }
};

/// \brief A triangle mesh on the host: shared vertices, vertex-index triangles, unit normals.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from the normal side
  std::vector<Vec3> normals;                  ///< per triangle, unit, (b - a) x (c - a) normalised

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_triangles() const { return static_cast<int>(triangles.size()); }

  /// \brief Recomputes every normal from the vertex order. Throws std::runtime_error naming the
  /// first zero-area triangle.
  void update_normals();
  /// \brief Removes triangles with a repeated vertex index or zero area; returns how many.
  int remove_degenerate_triangles();
  /// \brief Merges vertices with exactly equal coordinates (STL files repeat them per facet) and
  /// drops vertices no triangle uses.
  void weld_vertices();
  /// \brief Reverses every triangle's orientation (and normal).
  void flip();
  /// \brief x -> s x (s > 0).
  void scale(double s);
  /// \brief x -> rotate(q, x) + t (normals rotated).
  void transform(const Quat& q, const Vec3& t);
  /// \brief Appends another mesh's vertices and triangles (no welding).
  void append(const TriangleMesh& other);
  /// \brief Triangle t as the narrow phase sees it (in this mesh's coordinates).
  Triangle triangle(int t) const;
  /// \brief Area of triangle t.
  double triangle_area(int t) const;
  /// \brief Total area.
  double area() const;
  /// \brief Sum over triangles of normal * area (zero for a closed mesh).
  Vec3 area_vector() const;
  /// \brief Volume by the divergence theorem, (1/6) sum a . (b x c): the enclosed volume for a
  /// closed mesh with outward normals, its negative with inward normals.
  double signed_volume() const;
  /// \brief Edge sharing statistics.
  MeshEdgeReport edge_report() const;
  /// \brief Axis-aligned bounding box (both zero for an empty mesh).
  void bounding_box(Vec3& lo, Vec3& hi) const;
  /// \brief Consistency check (indices in range, one unit normal per triangle agreeing with the
  /// vertex order, no zero-area triangle, finite coordinates); empty string when all hold.
  std::string check() const;
};

// ---- files ----

/// \brief Reads .stl (ascii or binary, told apart by content: a file of exactly 84 + 50 n bytes
/// whose header says n triangles is binary, otherwise it must be ascii starting with "solid") or
/// .obj (`v` and `f` lines; polygons fan-triangulated from their first vertex; `i`, `i/j`,
/// `i//k`, `i/j/k` and negative indices; other lines ignored). Coordinates are multiplied by
/// \p scale (e.g. 1e-3 for a file in mm). STL vertices are welded (exactly equal coordinates),
/// zero-area triangles dropped. Throws std::runtime_error with "path:line: what" (ascii) or
/// "path: what" (binary) on anything malformed.
TriangleMesh read_triangle_mesh(const std::string& path, double scale = 1.0);

/// \brief STL flavours for write_stl.
enum class StlFormat { ascii, binary };

/// \brief Writes \p mesh as STL (binary little-endian floats, or ascii with 17 significant
/// digits). Throws std::runtime_error when the file cannot be written.
void write_stl(const TriangleMesh& mesh, const std::string& path, StlFormat format = StlFormat::binary,
               const std::string& solid_name = "oredem");

/// \brief Writes \p mesh as Wavefront OBJ (`v` and `f` lines, 17 significant digits).
void write_obj(const TriangleMesh& mesh, const std::string& path);

// ---- generated primitives ----

/// \brief Which way the normals of a generated primitive point.
enum class Facing {
  outward,  ///< away from the enclosed solid / the axis (particles outside, e.g. a cone mantle)
  inward    ///< towards it (particles inside: a container, a concave)
};

/// \brief Whether a cylinder or frustum gets end caps.
enum class Ends { open, capped };

/// \brief The rotation taking unit direction \p from to unit direction \p to (the shortest one;
/// for opposite directions a half turn about an axis perpendicular to \p from).
Quat rotation_between(const Vec3& from, const Vec3& to);

/// \brief Two unit vectors (u, v) with (u, v, n) right-handed and orthonormal, n = normalised
/// \p normal: u is the world axis least aligned with n (x before y before z on ties) with its
/// n-component removed, v = n x u. For n = +z: u = +x, v = +y.
void perpendicular_frame(const Vec3& normal, Vec3& u, Vec3& v);

/// \brief A finite rectangle: centre \p centre, unit normal along \p normal (the particle side),
/// corners centre +- half_u u +- half_v v with (u, v) from perpendicular_frame(normal), or u
/// along \p u_direction (its normal component removed) when that is non-zero. Two triangles.
TriangleMesh make_plane(const Vec3& centre, const Vec3& normal, double half_u, double half_v,
                        const Vec3& u_direction = Vec3{});

/// \brief An axis-aligned box of half extents \p half_extents about \p centre: 8 shared vertices,
/// 12 triangles, closed. Inward (default): normals into the box, so particles inside are
/// contained; outward: a solid obstacle.
TriangleMesh make_box_mesh(const Vec3& centre, const Vec3& half_extents, Facing facing = Facing::inward);

/// \brief A cone frustum about the body z axis: bottom circle of radius \p bottom_radius at z = 0,
/// top circle of \p top_radius at z = \p height (> 0), both centred on the axis. Each circle is a
/// regular polygon of \p segments (>= 3) vertices on the circle (inscribed) at angles
/// 2 pi k / segments from +x towards +y; a zero radius gives a single apex vertex. The lateral
/// surface has 2 triangles per segment (1 where a radius is zero); caps, when asked, are fans
/// around a centre vertex (bottom normal -z, top +z for outward). Place it with transform().
TriangleMesh make_frustum_mesh(double bottom_radius, double top_radius, double height, int segments,
                               Facing facing, Ends ends);

/// \brief A cylinder: make_frustum_mesh(radius, radius, height, segments, facing, ends).
TriangleMesh make_cylinder_mesh(double radius, double height, int segments, Facing facing, Ends ends);

/// \brief A flat disc in the body plane z = 0, facing +z: a regular polygon of \p segments (>= 3)
/// vertices on the circle of \p radius (inscribed), vertex k at angle 2 pi k / segments from +x
/// towards +y (the vertices of make_frustum_mesh's rings), then a centre vertex, fanned into
/// \p segments triangles. Place it with transform().
TriangleMesh make_disc_mesh(double radius, int segments);

/// \brief A flat ring in the body plane z = 0, facing +z, between two regular polygons of
/// \p segments (>= 3) vertices: vertex k (k < segments) of the inner one at \p inner_radius and
/// vertex segments + k of the outer one at \p outer_radius, both at angle 2 pi k / segments.
/// The inner vertices equal make_disc_mesh(inner_radius, segments)'s exactly (the same formula),
/// and the outer ones make_frustum_mesh's bottom ring of outer_radius, so that a disc plugs the
/// hole and a mantle meets the rim without gaps once all are placed by the same transform().
/// 2 segments triangles; 0 < inner_radius < outer_radius.
TriangleMesh make_annulus_mesh(double inner_radius, double outer_radius, int segments);

/// \brief Which edges of each triangle of a mesh are sharp (bit e for the edge from vertex e to
/// e + 1): boundary edges and convex edges (the neighbour bends away from the normal side);
/// flat and concave edges are not, so a particle sliding over them feels only faces.
std::vector<int> sharp_edge_flags(const std::vector<Triangle>& triangles, double cos_flat = 0.9999);

}  // namespace oredem

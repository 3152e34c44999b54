#pragma once
/// \file
/// \brief Host-side convex polyhedron (vertices, polygon faces, edges) and the 3D convex hull
/// that builds it from a point cloud.

#include <array>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace oredem {

/// \brief A convex polyhedron on the host.
///
/// Faces are counter-clockwise vertex loops seen from outside, with outward unit normals
/// n_f and offsets d_f: the solid is { x : n_f . x <= d_f for all f }. Coplanar triangles are
/// merged into one polygon face; no vertex lies inside a face or an edge. Edges are vertex index
/// pairs (smaller index first), each shared by exactly two faces.
struct ConvexPolyhedron {
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;  ///< CCW loops seen from outside
  std::vector<Vec3> face_normals;       ///< outward unit normals
  std::vector<double> face_offsets;     ///< d_f = max over the face's vertices of n_f . x
  std::vector<std::array<int, 2>> edges;

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_faces() const { return static_cast<int>(faces.size()); }
  int num_edges() const { return static_cast<int>(edges.size()); }

  /// \brief Applies x -> rotate(q, x) + t to vertices and planes.
  void transform(const Quat& q, const Vec3& t);
  /// \brief Applies x -> s x (s > 0).
  void scale(double s);
  /// \brief max |vertex| (distance of the farthest vertex from the origin).
  double bounding_radius() const;
  /// \brief Length of the diagonal of the axis-aligned bounding box.
  double bounding_box_diagonal() const;
  /// \brief Axis-aligned bounding box corners.
  void bounding_box(Vec3& lo, Vec3& hi) const;
  /// \brief True if n_f . x <= d_f + tol for every face.
  bool contains(const Vec3& x, double tol = 0) const;
  /// \brief Consistency check (Euler, manifold edges, unit outward normals, planar faces, every
  /// vertex inside every face plane within tol); returns an empty string when all hold, else what
  /// failed. tol < 0 means 1e-9 times the bounding box diagonal. With \p all_pairs false, only the
  /// vertices of each face's neighbours are tested against it (local convexity at every edge,
  /// which for a closed polyhedron implies convexity; O(V) instead of O(V F)).
  std::string check(double tol = -1, bool all_pairs = true) const;
};

/// \brief The vertex adjacency of a polyhedron given by its face loops (face f has vertices
/// face_vertices[face_offsets[f] .. face_offsets[f+1]-1]), in compressed rows: the neighbours of
/// vertex v (the vertices it shares an edge with, ascending, each once) are
/// neighbors[offsets[v] .. offsets[v+1]-1]. Taken from the faces rather than from an edge list, so
/// that it is the whole edge graph of the polyhedron: on it, a vertex that no neighbour beats along
/// a direction is a farthest vertex along it (kernels/ConvexContact.hpp, support searches).
void vertex_adjacency(int num_vertices, int num_faces, const int* face_offsets, const int* face_vertices,
                      std::vector<int>& offsets, std::vector<int>& neighbors);

/// \brief How a shape was moved into its principal (body) frame by to_principal_frame
/// (MassProperties.hpp): a point x_b of the body frame is at x = centroid + rotate(rotation, x_b)
/// in the input frame. A particle of the shape placed as given in the input therefore has
/// position `centroid` and orientation `rotation` (body to world).
struct PrincipalFrameChange {
  Vec3 centroid;
  Quat rotation;
  Vec3 principal_moments;  ///< per unit density, ascending, along the body x, y, z axes
  double volume = 0;
};

/// \brief Moves \p poly into its principal frame (centroid at the origin, x, y, z along the
/// principal axes of the smallest, middle and largest moment) and says how it was moved
/// (defined in core/MassProperties.cpp).
PrincipalFrameChange to_principal_frame(ConvexPolyhedron& poly);

/// \brief Convex hull of a point cloud (quickhull with a distance tolerance).
///
/// Points within \p relative_tolerance times the bounding-box diagonal of a face plane count as
/// on it: duplicate, interior, coplanar and collinear points are dropped and coplanar triangles
/// are merged into polygon faces (a cube's corners plus face and edge points give 6 quads).
/// If the result fails check() (noise well above the tolerance can make quickhull's triangles
/// slightly non-convex), the hull is rebuilt with a tolerance ten times larger, at most three
/// times; then std::runtime_error. Throws std::invalid_argument for fewer than 4 points or a
/// flat (coplanar), collinear or coincident cloud.
ConvexPolyhedron convex_hull(const std::vector<Vec3>& points, double relative_tolerance = 1e-10);

}  // namespace oredem

#pragma once
/// \file
/// \brief What the narrow phase sees of one shape: raw pointers into the shape store's flat
/// device arrays (body frame: centroid at the origin, axes along the principal axes of inertia).

#include "core/Vec3.hpp"

namespace oredem {

/// \brief Kind of a shape.
enum class ShapeKind : int { polyhedron = 0, sphere = 1 };

/// \brief A convex shape in its body frame, valid on the device where the store lives.
///
/// Polyhedron: vertices; faces as outward unit normals n_f with offsets d_f (the shape is
/// { x : n_f . x <= d_f for all f }) and counter-clockwise vertex loops seen from outside
/// (face f has vertices face_vertices[face_vertex_offsets[f] .. face_vertex_offsets[f+1]-1]);
/// edges as vertex index pairs (edges[2e], edges[2e+1]); the vertex adjacency. Sphere: only radius.
struct ConvexShapeView {
  ShapeKind kind = ShapeKind::polyhedron;
  int num_vertices = 0;
  const Vec3* vertices = nullptr;
  int num_faces = 0;
  const Vec3* face_normals = nullptr;
  const double* face_offsets = nullptr;
  const int* face_vertex_offsets = nullptr;  ///< num_faces + 1 entries
  const int* face_vertices = nullptr;
  int num_edges = 0;
  const int* edges = nullptr;  ///< 2 * num_edges entries
  /// Vertex adjacency (the edge graph), compressed rows: vertex v's neighbours are
  /// vertex_neighbors[vertex_neighbor_offsets[v] .. vertex_neighbor_offsets[v+1]-1]. Null when
  /// not given: the support searches then scan every vertex.
  const int* vertex_neighbor_offsets = nullptr;  ///< num_vertices + 1 entries, or null
  const int* vertex_neighbors = nullptr;
  double bounding_radius = 0;  ///< max |vertex| (sphere: its radius)
  double radius = 0;           ///< sphere radius (0 for a polyhedron)
};

/// \brief A triangle of a wall mesh in world coordinates (vertices counter-clockwise seen from
/// the side the normal points to).
struct Triangle {
  Vec3 a, b, c;
  Vec3 normal;  ///< unit normal, (b - a) x (c - a) normalised
};

}  // namespace oredem

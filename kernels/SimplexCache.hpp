#pragma once
/// \file
/// \brief A tetrahedron of A - B around the origin for a touching polyhedron pair (the closest
/// face EPA found and the polytope's point farthest behind it, or else the tetrahedron EPA started
/// from), kept in the pair's contact history as the next step's start for EPA
/// (kernels/ConvexContact.hpp, polyhedra_ordered).

#include <cstdint>

namespace oredem {

/// \brief Four points of the Minkowski difference A - B as vertex indices: point k is vertex
/// a[k] of A minus vertex b[k] of B (A and B in the pair's own order, i then j). `n` is 4 when
/// the four points are a tetrahedron that enclosed the origin on the step that wrote it, 0 for
/// none (not a polyhedron pair, not touching, or a shape with more than 255 vertices).
struct SimplexCache {
  std::uint8_t n = 0;
  std::uint8_t a[4] = {0, 0, 0, 0};
  std::uint8_t b[4] = {0, 0, 0, 0};
};

/// \brief Vertex indices the cache can hold; pairs with a larger shape are not cached.
inline constexpr int simplex_cache_max_vertex = 255;

}  // namespace oredem

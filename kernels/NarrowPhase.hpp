#pragma once
/// \file
/// \brief Narrow-phase entry points: contact geometry of a particle pair or of a particle and a
/// wall triangle, dispatched on the shape kinds (sphere or convex polyhedron).
///
/// Every function returns a ContactGeometry (kernels/ConvexContact.hpp): touching, overlap (m),
/// unit normal from A to B, world point mid-way between the surfaces, and the touching feature
/// of each body as `type << 28 | index` with type feature::vertex / edge / face / none.

#include "kernels/ConvexContact.hpp"
#include "kernels/SphereContact.hpp"

namespace oredem {

/// \brief Contact between particles A and B (shape, world position of the body origin, orientation
/// body to world). \p guess: optional previous normal (A to B) of the pair to warm-start GJK;
/// \p cache: optional previous `simplex` of the pair (two polyhedra: GJK skipped while it still
/// encloses the origin); \p with_features: whether two polyhedra report their touching features.
KOKKOS_INLINE_FUNCTION ContactGeometry narrow_phase(const ConvexShapeView& A, const Vec3& xa, const Quat& qa,
                                                    const ConvexShapeView& B, const Vec3& xb, const Quat& qb,
                                                    const Vec3& guess = Vec3{},
                                                    const SimplexCache& cache = SimplexCache{},
                                                    bool with_features = true) {
  if (A.kind == ShapeKind::sphere) {
    if (B.kind == ShapeKind::sphere) return contact_spheres(A.radius, xa, B.radius, xb);
    return flipped(contact_polyhedron_sphere(B, xb, qb, A.radius, xa));
  }
  if (B.kind == ShapeKind::sphere) return contact_polyhedron_sphere(A, xa, qa, B.radius, xb);
  return contact_polyhedra(A, xa, qa, B, xb, qb, guess, cache, with_features);
}

/// \brief Contact between particle A and a wall triangle (normal from the particle into the wall).
/// \p sharp_edges: bit i set when the triangle's edge from vertex i to i + 1 is a rim edge of
/// the mesh (convex or steep) that may carry edge contacts; 0 for the interior of a flat wall.
KOKKOS_INLINE_FUNCTION ContactGeometry narrow_phase_wall(const ConvexShapeView& A, const Vec3& xa, const Quat& qa,
                                                         const Triangle& t, int sharp_edges = 0) {
  if (A.kind == ShapeKind::sphere) return contact_sphere_triangle(A.radius, xa, t, sharp_edges);
  return contact_polyhedron_triangle(A, xa, qa, t, sharp_edges);
}

}  // namespace oredem

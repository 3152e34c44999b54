#pragma once
/// \file
/// \brief Exact narrow phase for spheres: sphere-sphere, polyhedron-sphere, sphere-triangle.
/// Same conventions as kernels/ConvexContact.hpp (normal from A to B, point mid-way between
/// the surfaces, features `type << 28 | index`; a sphere's feature is `feature::none`).

#include "kernels/ConvexContact.hpp"

namespace oredem {

/// \brief Contact between sphere A (radius ra, centre xa) and sphere B. Coincident centres
/// get the normal +z (the only case where swapping A and B does not flip the normal).
KOKKOS_INLINE_FUNCTION ContactGeometry contact_spheres(double ra, const Vec3& xa, double rb, const Vec3& xb) {
  ContactGeometry c;
  const Vec3 d = xb - xa;
  const double dist2 = norm2(d), rsum = ra + rb;
  if (dist2 >= rsum * rsum) return c;
  const double dist = math::sqrt(dist2);
  c.touching = true;
  c.overlap = rsum - dist;
  c.normal = dist > 0 ? d / dist : Vec3{0, 0, 1};
  c.point = 0.5 * ((xa + ra * c.normal) + (xb - rb * c.normal));
  return c;
}

/// \brief Contact between a convex polyhedron A and a sphere B (radius rb, centre xb), exact:
/// the closest point of A's surface to the centre (face, edge or vertex region), or, for a
/// centre inside A, the nearest face plane.
KOKKOS_INLINE_FUNCTION ContactGeometry contact_polyhedron_sphere(const ConvexShapeView& A, const Vec3& xa,
                                                                 const Quat& qa, double rb, const Vec3& xb) {
  ContactGeometry c;
  const Vec3 dx = xb - xa;
  const double reach = A.bounding_radius + rb;
  if (norm2(dx) >= reach * reach) return c;
  const Vec3 p = rotate_inverse(qa, dx);  // centre in A's frame
  int top = 0;
  double smax = dot(A.face_normals[0], p) - A.face_offsets[0];
  for (int f = 1; f < A.num_faces; ++f) {
    const double s = dot(A.face_normals[f], p) - A.face_offsets[f];
    if (s > smax) {
      smax = s;
      top = f;
    }
  }
  if (smax >= rb) return c;  // a face plane separates
  Vec3 surface, n;
  double dist;
  int feat;
  if (smax <= 0) {  // centre inside (or on) A: out through the nearest face
    n = A.face_normals[top];
    surface = p - smax * n;
    dist = smax;
    feat = feature::encode(feature::face, top);
  } else {
    // Outside: a face whose plane is crossed and which contains the projection gives the exact
    // distance; otherwise the closest point lies on an edge.
    bool found = false;
    dist = 0;
    feat = 0;
    for (int f = 0; f < A.num_faces && !found; ++f) {
      const Vec3 nf = A.face_normals[f];
      const double s = dot(nf, p) - A.face_offsets[f];
      if (s <= 0) continue;
      const Vec3 proj = p - s * nf;
      bool inside = true;
      const int begin = A.face_vertex_offsets[f], end = A.face_vertex_offsets[f + 1];
      for (int k = begin; k < end && inside; ++k) {
        const Vec3 u = A.vertices[A.face_vertices[k]];
        const Vec3 v = A.vertices[A.face_vertices[k + 1 < end ? k + 1 : begin]];
        inside = dot(cross(v - u, proj - u), nf) >= 0;
      }
      if (inside) {
        found = true;
        dist = s;
        surface = proj;
        n = nf;
        feat = feature::encode(feature::face, f);
      }
    }
    if (!found) {
      double best = -1;
      for (int e = 0; e < A.num_edges; ++e) {
        const int i = A.edges[2 * e], j = A.edges[2 * e + 1];
        const Vec3 u = A.vertices[i], ev = A.vertices[j] - u;
        const double len2 = norm2(ev);
        double tpar = len2 > 0 ? dot(p - u, ev) / len2 : 0;
        tpar = math::min(math::max(tpar, 0.0), 1.0);
        const Vec3 q = u + tpar * ev;
        const double d2 = norm2(p - q);
        if (best < 0 || d2 < best) {
          best = d2;
          surface = q;
          feat = tpar == 0 ? feature::encode(feature::vertex, i)
                           : (tpar == 1 ? feature::encode(feature::vertex, j) : feature::encode(feature::edge, e));
        }
      }
      dist = math::sqrt(best);
      if (!(dist > 0)) return c;  // unreachable: smax > 0 means the centre is outside
      n = (p - surface) / dist;
    }
  }
  if (!(rb - dist > 0)) return c;
  c.touching = true;
  c.overlap = rb - dist;
  c.normal = rotate(qa, n);
  c.point = xa + rotate(qa, 0.5 * (surface + (p - rb * n)));
  c.feature_a = feat;
  c.feature_b = feature::encode(feature::none, 0);
  return c;
}

/// \brief Contact between a sphere A and a wall triangle B (one-sided, as for polyhedra in
/// contact_polyhedron_triangle): a face contact when the centre, in front of the plane,
/// projects into the triangle (half-open); an edge or vertex contact, along the line from the
/// centre to the closest point, only on edges flagged in \p sharp_edges.
KOKKOS_INLINE_FUNCTION ContactGeometry contact_sphere_triangle(double ra, const Vec3& xa, const Triangle& t,
                                                               int sharp_edges = 0) {
  using namespace convex_detail;
  ContactGeometry c;
  const double front = dot(t.normal, xa - t.a);
  if (!(front > 0) || front >= ra) return c;
  const Vec3 proj = xa - front * t.normal;
  if (outside_edges(t, proj) == 0) {
    c.touching = true;
    c.overlap = ra - front;
    c.normal = -t.normal;
    c.point = proj + (0.5 * c.overlap) * t.normal;
    c.feature_b = feature::encode(feature::face, 0);
    return c;
  }
  if (sharp_edges == 0) return c;
  int region;
  const Vec3 q = closest_point_triangle(xa, t.a, t.b, t.c, region);
  if (feature::type_of(region) == feature::face || !triangle_feature_active(region, sharp_edges)) return c;
  const Vec3 d = q - xa;
  const double dist = norm(d);
  if (!(dist < ra) || !(dist > 0)) return c;
  c.touching = true;
  c.overlap = ra - dist;
  c.normal = d / dist;
  c.point = 0.5 * ((xa + ra * c.normal) + q);
  c.feature_b = region;
  return c;
}

}  // namespace oredem

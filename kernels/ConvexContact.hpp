#pragma once
/// \file
/// \brief Narrow phase between two convex polyhedra (and a polyhedron and a wall triangle):
/// GJK decides overlap, EPA on a fixed-capacity polytope gives the minimum translational
/// distance (MTD), its normal and witness points. Header-only device code: no std::, no
/// allocation, no recursion.
///
/// Conventions (shared by every narrow-phase function, see kernels/NarrowPhase.hpp):
/// - `normal` is a unit world vector pointing from A to B; moving B by `overlap * normal`
///   (or A by the opposite) brings the pair to touching.
/// - `point` is mid-way between the two surfaces along the normal.
/// - `spring_overlap()` is the compression the contact law uses: `overlap` itself, except for a
///   wall face contact, where it is the soft-max of the vertex depths (see
///   contact_polyhedron_triangle). Either way it changes at the rate at which `point` approaches
///   along `normal`, so the law's F ds is the work the bodies do on the contact.
/// - `feature_a`, `feature_b` are `type << 28 | index` (see `feature`): the vertex, edge (index
///   into the shape's edge list) or face of each body that supports the contact along its normal.
///   A polyhedron pair finds them only when asked (`with_features`): the force kernels do not.
/// - `simplex` is, for a touching polyhedron pair, a tetrahedron of A - B around the origin (EPA's
///   closest face and a point behind it): passed back on the next step, it skips GJK while it
///   still encloses the origin, and EPA, started from it, usually ends after one support search.

#include "core/ShapeView.hpp"
#include "kernels/SimplexCache.hpp"

namespace oredem {

/// \brief Contact feature codes: `feature::encode(feature::face, 7)` is face 7.
namespace feature {
inline constexpr int vertex = 0;  ///< index into the vertex array
inline constexpr int edge = 1;    ///< index into the edge list (triangle: edge i runs from vertex i to i+1)
inline constexpr int face = 2;    ///< index into the face list (triangle: face 0)
inline constexpr int none = 3;    ///< no feature (a sphere, or no contact)
/// \brief Packs a feature type and an index (index < 2^28).
KOKKOS_INLINE_FUNCTION constexpr int encode(int type, int index) { return (type << 28) | index; }
/// \brief The type of a packed feature.
KOKKOS_INLINE_FUNCTION constexpr int type_of(int code) { return code >> 28; }
/// \brief The index of a packed feature.
KOKKOS_INLINE_FUNCTION constexpr int index_of(int code) { return code & ((1 << 28) - 1); }
}  // namespace feature

/// \brief Result of one narrow-phase evaluation (all world frame, SI units).
struct ContactGeometry {
  bool touching = false;  ///< true when the bodies overlap by more than a round-off threshold
  double overlap = 0;     ///< penetration depth along `normal` (> 0 when touching), m
  /// Unit, from A to B. Not touching: for two polyhedra whose bounding spheres overlap, the
  /// separating direction GJK found (pass it back as the next step's warm start); else zero.
  Vec3 normal;
  Vec3 point;             ///< mid-way between the two surfaces
  int feature_a = feature::encode(feature::none, 0);  ///< feature of A, `type << 28 | index`
  int feature_b = feature::encode(feature::none, 0);  ///< feature of B
  /// `overlap` minus the spring overlap, m: non-zero only for a wall face contact, where it is
  /// -tau log(sum of the vertices' soft-max weights), between -tau log(vertices) and 0.
  double overlap_relief = 0;
  /// Touching polyhedron pair: a tetrahedron of A - B (vertex indices) that encloses the origin
  /// (EPA's closest face and a point behind it), the next step's warm start; n = 0 otherwise.
  SimplexCache simplex;
  /// Polyhedron pair found apart along its trial axis (the warm start `normal`): the gap between
  /// the two bodies' projections on that axis, m (> 0), a lower bound of their distance; 0
  /// otherwise (touching, within the touch tolerance, or apart by another test). The force kernel
  /// keeps it to skip the pair while the bodies' motion cannot have closed it
  /// (kernels/SeparationBound.hpp).
  double separation = 0;

  /// \brief What the contact law compresses its spring by, m.
  KOKKOS_INLINE_FUNCTION double spring_overlap() const { return overlap - overlap_relief; }
};

/// \brief The same simplex cache with A and B swapped (the points of B - A).
KOKKOS_INLINE_FUNCTION SimplexCache swapped(const SimplexCache& c) {
  SimplexCache r;
  r.n = c.n;
  for (int k = 0; k < 4; ++k) {
    r.a[k] = c.b[k];
    r.b[k] = c.a[k];
  }
  return r;
}

/// \brief Returns the same contact seen from the other body (normal and features swapped).
KOKKOS_INLINE_FUNCTION ContactGeometry flipped(const ContactGeometry& c) {
  ContactGeometry r = c;
  r.normal = -c.normal;
  r.feature_a = c.feature_b;
  r.feature_b = c.feature_a;
  r.simplex = swapped(c.simplex);
  return r;
}

namespace convex_detail {

/// Tolerances, relative to the length scale L = R_A + R_B of the pair.
inline constexpr double touch_tol = 1e-12;    ///< overlaps below touch_tol * L count as not touching
inline constexpr double epa_tol = 1e-12;      ///< EPA stops when the support gap is below epa_tol * L
inline constexpr double visible_tol = 1e-13;  ///< a face sees a new point above visible_tol * L
inline constexpr double feature_tol = 1e-9;   ///< vertices within feature_tol * R tie for support
/// Wall face contacts: temperature tau = soft_depth_tol * R of the soft-max of the vertex depths
/// (kernels/ConvexContact.hpp, contact_polyhedron_triangle); vertices more than
/// soft_depth_reach * tau above the deepest are left out (weight below exp(-40) = 4e-18).
inline constexpr double soft_depth_tol = 1e-7;
inline constexpr double soft_depth_reach = 40;
inline constexpr int gjk_max_iterations = 64;
/// Support searches climb the edge graph (support_index_from) on shapes of this many vertices or
/// more, and scan every vertex on smaller ones.
inline constexpr int climb_min_vertices = 16;
inline constexpr int epa_max_vertices = 64;
inline constexpr int epa_max_faces = 2 * epa_max_vertices;
inline constexpr int epa_max_horizon = 3 * epa_max_vertices;

/// \brief A 3-vector without default initialisation, for the algorithms' local arrays (Vec3
/// zero-initialises, which would cost a memset of the whole EPA polytope per call).
struct Raw3 {
  double x, y, z;
  Raw3() = default;
  KOKKOS_INLINE_FUNCTION Raw3(const Vec3& v) : x(v.x), y(v.y), z(v.z) {}
  KOKKOS_INLINE_FUNCTION operator Vec3() const { return {x, y, z}; }
};

/// \brief Index of the vertex of a polyhedron (body frame) farthest along d (the first on ties).
KOKKOS_INLINE_FUNCTION int support_index(const ConvexShapeView& s, const Vec3& d) {
  int best = 0;
  double best_h = dot(s.vertices[0], d);
  for (int i = 1; i < s.num_vertices; ++i) {
    const double h = dot(s.vertices[i], d);
    if (h > best_h) {
      best_h = h;
      best = i;
    }
  }
  return best;
}

/// \brief Index of a vertex of a polyhedron (body frame) farthest along d, found by climbing the
/// edge graph from vertex \p start (steepest ascent: move to the neighbour highest along d while
/// one is higher). On a convex polyhedron a vertex that no neighbour beats is a farthest one, so
/// this is support_index's maximum (a tie may pick another vertex of equal height); from a start
/// at or near the answer, as the last step's, it looks at a vertex and its few neighbours instead
/// of every vertex. Needs the adjacency and 0 <= start < num_vertices, and a polyhedron with no
/// vertex inside an edge (every vertex in three faces or more, as ConvexPolyhedron promises and
/// convex_hull and the fragment cells make sure): such a vertex, on an edge square to d, would stop
/// the climb short of the top.
KOKKOS_INLINE_FUNCTION int support_index_climb(const ConvexShapeView& s, const Vec3& d, int start) {
  int best = start;
  double best_h = dot(s.vertices[start], d);
  for (int hops = 0; hops < s.num_vertices; ++hops) {
    int next = best;
    for (int k = s.vertex_neighbor_offsets[best]; k < s.vertex_neighbor_offsets[best + 1]; ++k) {
      const int v = s.vertex_neighbors[k];
      const double h = dot(s.vertices[v], d);
      if (h > best_h) {
        best_h = h;
        next = v;
      }
    }
    if (next == best) break;
    best = next;
  }
  return best;
}

/// \brief A vertex farthest along d: support_index_climb from \p start on shapes of
/// `climb_min_vertices` vertices or more, support_index (the scan) on smaller ones (a box: the scan
/// of 8 vertices costs less than a climb's indirect loads and branches, bench/RESULTS.md), without
/// the adjacency, or with a start out of range.
KOKKOS_INLINE_FUNCTION int support_index_from(const ConvexShapeView& s, const Vec3& d, int start) {
  if (s.vertex_neighbor_offsets == nullptr || s.num_vertices < climb_min_vertices || start < 0 ||
      start >= s.num_vertices)
    return support_index(s, d);
  return support_index_climb(s, d, start);
}

/// \brief Rotation matrix of a unit quaternion (rows r0, r1, r2): cheaper than the quaternion
/// for the many rotations of one support search.
struct Rotation {
  Raw3 r0, r1, r2;
  KOKKOS_INLINE_FUNCTION explicit Rotation(const Quat& q)
      : r0(Vec3{1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y - q.w * q.z), 2 * (q.x * q.z + q.w * q.y)}),
        r1(Vec3{2 * (q.x * q.y + q.w * q.z), 1 - 2 * (q.x * q.x + q.z * q.z), 2 * (q.y * q.z - q.w * q.x)}),
        r2(Vec3{2 * (q.x * q.z - q.w * q.y), 2 * (q.y * q.z + q.w * q.x), 1 - 2 * (q.x * q.x + q.y * q.y)}) {}
  KOKKOS_INLINE_FUNCTION Vec3 apply(const Vec3& v) const { return {dot(r0, v), dot(r1, v), dot(r2, v)}; }
  KOKKOS_INLINE_FUNCTION Vec3 apply_inverse(const Vec3& v) const {
    return {r0.x * v.x + r1.x * v.y + r2.x * v.z, r0.y * v.x + r1.y * v.y + r2.y * v.z, r0.z * v.x + r1.z * v.y + r2.z * v.z};
  }
};

/// \brief Body B seen in the body frame of A: a polyhedron with a relative pose.
struct PolyhedronInFrame {
  const ConvexShapeView* shape;
  Quat q;  ///< B's body frame to A's body frame
  Vec3 x;  ///< B's centre in A's body frame
  Rotation m;
  KOKKOS_INLINE_FUNCTION PolyhedronInFrame(const ConvexShapeView* s, const Quat& q_, const Vec3& x_)
      : shape(s), q(q_), x(x_), m(q_) {}
  KOKKOS_INLINE_FUNCTION Vec3 vertex(int i) const { return x + m.apply(shape->vertices[i]); }
  /// \brief Index of the vertex farthest along d (A frame).
  KOKKOS_INLINE_FUNCTION int support_vertex(const Vec3& d) const { return support_index(*shape, m.apply_inverse(d)); }
  /// \brief The same, climbing from vertex \p start (support_index_from).
  KOKKOS_INLINE_FUNCTION int support_vertex_from(const Vec3& d, int start) const {
    return support_index_from(*shape, m.apply_inverse(d), start);
  }
  KOKKOS_INLINE_FUNCTION Vec3 support(const Vec3& d) const { return vertex(support_vertex(d)); }
};

/// \brief A triangle seen in the body frame of A.
struct TriangleInFrame {
  Vec3 p[3];
  KOKKOS_INLINE_FUNCTION Vec3 vertex(int i) const { return p[i]; }
  KOKKOS_INLINE_FUNCTION int support_vertex(const Vec3& d) const {
    const double h0 = dot(p[0], d), h1 = dot(p[1], d), h2 = dot(p[2], d);
    if (h0 >= h1 && h0 >= h2) return 0;
    return h1 >= h2 ? 1 : 2;
  }
  KOKKOS_INLINE_FUNCTION int support_vertex_from(const Vec3& d, int) const { return support_vertex(d); }
  KOKKOS_INLINE_FUNCTION Vec3 support(const Vec3& d) const { return p[support_vertex(d)]; }
};

/// \brief A point of the Minkowski difference D = A - B with its witness on A (on B: a - w),
/// and the vertices of A and B it is made of.
struct SupportPoint {
  Raw3 w, a;
  int ia, ib;
};

/// \brief The point vertex \p ia of A minus vertex \p ib of B.
template <class BodyB>
KOKKOS_INLINE_FUNCTION SupportPoint difference_point(const ConvexShapeView& A, const BodyB& B, int ia, int ib) {
  const Vec3 a = A.vertices[ia];
  return {Raw3(a - B.vertex(ib)), Raw3(a), ia, ib};
}

template <class BodyB>
KOKKOS_INLINE_FUNCTION SupportPoint support_difference(const ConvexShapeView& A, const BodyB& B, const Vec3& d) {
  return difference_point(A, B, support_index(A, d), B.support_vertex(-d));
}

/// \brief The same, each body's search climbing from a vertex near the answer (the vertices of
/// a point of A - B close to the support along d).
template <class BodyB>
KOKKOS_INLINE_FUNCTION SupportPoint support_difference_from(const ConvexShapeView& A, const BodyB& B, const Vec3& d,
                                                            const SupportPoint& near) {
  return difference_point(A, B, support_index_from(A, d, near.ia), B.support_vertex_from(-d, near.ib));
}

/// \brief Some unit vector perpendicular to v (v non-zero).
KOKKOS_INLINE_FUNCTION Vec3 any_perpendicular(const Vec3& v) {
  const Vec3 ax = math::fabs(v.x) < math::fabs(v.y) ? (math::fabs(v.x) < math::fabs(v.z) ? Vec3{1, 0, 0} : Vec3{0, 0, 1})
                                                    : (math::fabs(v.y) < math::fabs(v.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
  return normalized(cross(v, ax));
}

/// \brief GJK state: the simplex (newest point last) and the next search direction.
struct Simplex {
  SupportPoint p[4];
  int n = 0;
};

/// \brief Segment case of GJK's simplex update (p[1] newest). Returns the new direction.
KOKKOS_INLINE_FUNCTION Vec3 gjk_line(Simplex& s) {
  const Vec3 a = s.p[1].w, b = s.p[0].w;
  const Vec3 ab = b - a, ao = -a;
  if (dot(ab, ao) > 0) {
    Vec3 d = cross(cross(ab, ao), ab);
    if (norm2(d) <= 1e-30 * norm2(ab) * norm2(ab) * norm2(ao)) d = any_perpendicular(ab);  // origin on the segment
    return d;
  }
  s.p[0] = s.p[1];
  s.n = 1;
  return ao;
}

/// \brief Triangle case of GJK's simplex update (p[2] newest). Returns the new direction.
KOKKOS_INLINE_FUNCTION Vec3 gjk_triangle(Simplex& s) {
  const Vec3 a = s.p[2].w, b = s.p[1].w, c = s.p[0].w;
  const Vec3 ab = b - a, ac = c - a, ao = -a;
  const Vec3 abc = cross(ab, ac);
  if (dot(cross(abc, ac), ao) > 0) {
    if (dot(ac, ao) > 0) {  // edge ac
      s.p[1] = s.p[2];
      s.n = 2;
      return gjk_line(s);
    }
  } else if (dot(cross(ab, abc), ao) <= 0) {  // inside the prism over the triangle
    if (dot(abc, ao) > 0) return abc;
    const SupportPoint t = s.p[0];  // flip so that abc points to the origin
    s.p[0] = s.p[1];
    s.p[1] = t;
    return -abc;
  }
  // edge ab (or vertex a)
  s.p[0] = s.p[1];
  s.p[1] = s.p[2];
  s.n = 2;
  return gjk_line(s);
}

/// \brief Tetrahedron case (p[3] newest, p[0..2] the previous triangle whose normal faces p[3]).
/// Returns true when the tetrahedron contains the origin; otherwise reduces and sets d.
KOKKOS_INLINE_FUNCTION bool gjk_tetrahedron(Simplex& s, Vec3& d) {
  const Vec3 a = s.p[3].w, b = s.p[2].w, c = s.p[1].w, dd = s.p[0].w;
  const Vec3 ab = b - a, ac = c - a, ad = dd - a, ao = -a;
  const SupportPoint pa = s.p[3], pb = s.p[2], pc = s.p[1], pd = s.p[0];
  if (dot(cross(ab, ac), ao) > 0) {  // outside face abc
    s.p[0] = pc; s.p[1] = pb; s.p[2] = pa; s.n = 3;
    d = gjk_triangle(s);
    return false;
  }
  if (dot(cross(ac, ad), ao) > 0) {  // outside face acd
    s.p[0] = pd; s.p[1] = pc; s.p[2] = pa; s.n = 3;
    d = gjk_triangle(s);
    return false;
  }
  if (dot(cross(ad, ab), ao) > 0) {  // outside face adb
    s.p[0] = pb; s.p[1] = pd; s.p[2] = pa; s.n = 3;
    d = gjk_triangle(s);
    return false;
  }
  return true;
}

/// \brief GJK overlap test of A (body frame) and B. Returns true and a tetrahedron of D = A - B
/// enclosing the origin when the depth exceeds `eps` (a length); false when separated or
/// when the depth is provably below eps (or, in a degenerate case, undecided after the cap).
/// On return \p d is the last search direction: when separated, it points from A to B and
/// separates them.
template <class BodyB>
KOKKOS_INLINE_FUNCTION bool gjk_overlap(const ConvexShapeView& A, const BodyB& B, Vec3& d, double eps, Simplex& s) {
  if (norm2(d) == 0) d = Vec3{1, 0, 0};
  s.p[0] = support_difference(A, B, d);
  s.n = 1;
  if (dot(s.p[0].w, d) < eps * norm(d)) return false;  // d separates (a warm start's usual exit)
  d = -Vec3(s.p[0].w);
  for (int it = 0; it < gjk_max_iterations; ++it) {
    const double dn = norm(d);
    if (!(dn > 0)) return false;  // origin is a point of D's boundary (zero depth)
    const SupportPoint p = support_difference(A, B, d);
    if (dot(p.w, d) < eps * dn) return false;  // h_D(d) < eps: separated or depth < eps
    s.p[s.n++] = p;
    if (s.n == 2) {
      d = gjk_line(s);
    } else if (s.n == 3) {
      d = gjk_triangle(s);
    } else if (gjk_tetrahedron(s, d)) {
      return true;
    }
  }
  return false;
}

/// \brief Whether the tetrahedron \p s (four points of A - B) encloses the origin (closed, as
/// GJK's test) and is not flat (volume above 1e-13 L^3).
KOKKOS_INLINE_FUNCTION bool encloses_origin(const Simplex& s, double L) {
  const Vec3 p0 = s.p[0].w, p1 = s.p[1].w, p2 = s.p[2].w, p3 = s.p[3].w;
  const Vec3 e1 = p1 - p0, e2 = p2 - p0, e3 = p3 - p0;
  const double orient = dot(cross(e1, e2), e3);
  if (!(math::fabs(orient) > 1e-13 * L * L * L)) return false;
  // orient times the origin's barycentric coordinates (signed volumes with the origin in place
  // of one vertex); inside when none has the opposite sign.
  const double v0 = dot(cross(p1, p2), p3);
  const double v1 = -dot(cross(p0, e2), e3);
  const double v2 = -dot(cross(e1, p0), e3);
  const double v3 = -dot(cross(e1, e2), p0);
  return v0 * orient >= 0 && v1 * orient >= 0 && v2 * orient >= 0 && v3 * orient >= 0;
}

/// \brief One face of the EPA polytope: vertex indices (counter-clockwise from outside),
/// outward unit normal and distance of its plane from the origin.
struct EpaFace {
  int v[3];
  Raw3 n;
  double dist;
};

/// \brief EPA output: depth, unit normal of D's closest face (A frame), and the point of A
/// deepest into B (A frame).
struct EpaResult {
  double depth;
  Vec3 normal;
  Vec3 witness_a;
  /// The closest face's three points and the polytope's point farthest behind it, when they
  /// enclose the origin (else the tetrahedron EPA started from): the next step's start. From it,
  /// EPA's first support search along that face's normal usually finds nothing beyond it, and
  /// EPA ends there (from GJK's tetrahedron it took three more searches on a bed of fragments).
  Simplex next;
  /// Whether the origin projects into the chosen face (to round-off): the witness needed no
  /// clamping.
  bool inside;
};

KOKKOS_INLINE_FUNCTION bool make_face(const SupportPoint* P, int i, int j, int k, EpaFace& f) {
  f.v[0] = i; f.v[1] = j; f.v[2] = k;
  const Vec3 n = cross(P[j].w - P[i].w, P[k].w - P[i].w);
  const double len = norm(n);
  if (!(len > 0)) {
    f.n = Vec3{};
    f.dist = 1e300;  // a sliver: never chosen as the closest face
    return false;
  }
  f.n = n / len;
  f.dist = dot(f.n, P[i].w);
  return true;
}

/// \brief Expanding polytope algorithm from a tetrahedron of A - B enclosing the origin (GJK's,
/// or a cached one).
template <class BodyB>
KOKKOS_INLINE_FUNCTION EpaResult epa(const ConvexShapeView& A, const BodyB& B, const Simplex& s, double L) {
  SupportPoint P[epa_max_vertices];
  EpaFace F[epa_max_faces];
  int edges[2 * epa_max_horizon];
  for (int i = 0; i < 4; ++i) P[i] = s.p[i];
  int nv = 4, nf = 0;
  // Orient the tetrahedron's faces outwards.
  const Vec3 vol = P[0].w;
  const double orient = dot(cross(P[1].w - vol, P[2].w - vol), P[3].w - vol);
  if (orient < 0) {
    make_face(P, 0, 1, 2, F[nf++]);
    make_face(P, 0, 3, 1, F[nf++]);
    make_face(P, 0, 2, 3, F[nf++]);
    make_face(P, 1, 3, 2, F[nf++]);
  } else {
    make_face(P, 0, 2, 1, F[nf++]);
    make_face(P, 0, 1, 3, F[nf++]);
    make_face(P, 0, 3, 2, F[nf++]);
    make_face(P, 1, 2, 3, F[nf++]);
  }
  const double tol = epa_tol * L, vis = visible_tol * L;
  int best = 0;
  for (;;) {
    best = 0;
    for (int f = 1; f < nf; ++f)
      if (F[f].dist < F[best].dist) best = f;
    const Vec3 n = F[best].n;
    // The support along the closest face's normal lies at or near that face's own vertices.
    const SupportPoint p = support_difference_from(A, B, n, P[F[best].v[0]]);
    const double gap = dot(p.w, n) - F[best].dist;
    if (gap <= tol || nv == epa_max_vertices) break;
    // Remove every face that sees p; the boundary of the removed set is the horizon.
    int ne = 0, kept = 0;
    bool overflow = false;
    for (int f = 0; f < nf; ++f) {
      const EpaFace& g = F[f];
      const bool visible = f == best || dot(g.n, p.w) - g.dist > vis;
      if (!visible) {
        F[kept++] = g;
        continue;
      }
      for (int e = 0; e < 3; ++e) {
        const int i = g.v[e], j = g.v[(e + 1) % 3];
        int found = -1;
        for (int h = 0; h < ne; ++h)
          if (edges[2 * h] == j && edges[2 * h + 1] == i) {
            found = h;
            break;
          }
        if (found >= 0) {
          edges[2 * found] = edges[2 * (ne - 1)];
          edges[2 * found + 1] = edges[2 * (ne - 1) + 1];
          --ne;
        } else if (ne < epa_max_horizon) {
          edges[2 * ne] = i;
          edges[2 * ne + 1] = j;
          ++ne;
        } else {
          overflow = true;
        }
      }
    }
    if (overflow || kept + ne > epa_max_faces) {
      nf = 0;  // cannot happen within the capacities above; give the last face back
      break;
    }
    nf = kept;
    P[nv] = p;
    for (int h = 0; h < ne; ++h) make_face(P, edges[2 * h], edges[2 * h + 1], nv, F[nf++]);
    ++nv;
  }
  EpaResult r;
  if (nf == 0) {  // emergency: should be unreachable
    r.depth = 0;
    r.normal = Vec3{0, 0, 1};
    r.witness_a = Vec3{};
    r.next = s;
    r.inside = true;
    return r;
  }
  // Faces tied with the closest one (a face of D split into coplanar triangles): take the one
  // the origin projects into, so that the witness needs no clamping.
  double best_inside = -1e300, l0 = 1, l1 = 0, l2 = 0;
  int chosen = best;
  for (int g = 0; g < nf; ++g) {
    if (F[g].dist > F[best].dist + tol || dot(F[g].n, F[best].n) < 1 - 1e-9) continue;
    const Vec3 q = F[g].dist * F[g].n;
    const Vec3 a = P[F[g].v[0]].w, b = P[F[g].v[1]].w, c = P[F[g].v[2]].w;
    const Vec3 v0 = b - a, v1 = c - a, v2 = q - a;
    const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1), d20 = dot(v2, v0), d21 = dot(v2, v1);
    const double den = d00 * d11 - d01 * d01;
    if (!(den > 0)) continue;
    const double m1 = (d11 * d20 - d01 * d21) / den, m2 = (d00 * d21 - d01 * d20) / den, m0 = 1 - m1 - m2;
    const double inside = math::min(m0, math::min(m1, m2));
    if (inside > best_inside) {
      best_inside = inside;
      chosen = g;
      l0 = m0;
      l1 = m1;
      l2 = m2;
    }
    if (inside >= 0) break;
  }
  const EpaFace& f = F[chosen];
  r.depth = F[best].dist;
  r.normal = F[best].n;
  r.inside = best_inside >= -1e-9;
  // The next step's start: the chosen face and the point farthest behind it.
  int apex = 0;
  double lowest = dot(f.n, P[0].w);
  for (int k = 1; k < nv; ++k) {
    const double h = dot(f.n, P[k].w);
    if (h < lowest) {
      lowest = h;
      apex = k;
    }
  }
  r.next.p[0] = P[f.v[0]];
  r.next.p[1] = P[f.v[1]];
  r.next.p[2] = P[f.v[2]];
  r.next.p[3] = P[apex];
  r.next.n = 4;
  if (!encloses_origin(r.next, L)) r.next = s;
  l0 = math::max(l0, 0.0);
  l1 = math::max(l1, 0.0);
  l2 = math::max(l2, 0.0);
  const double sum = l0 + l1 + l2;
  r.witness_a = (l0 * P[f.v[0]].a + l1 * P[f.v[1]].a + l2 * P[f.v[2]].a) / sum;
  return r;
}

/// \brief The feature of a polyhedron (body frame) supporting it along the unit direction d: a
/// vertex, an edge (two vertices tied within feature_tol * R, joined by an edge) or a face
/// (three or more tied vertices; the face whose normal is closest to d). One pass over the
/// vertices.
KOKKOS_INLINE_FUNCTION int supporting_feature(const ConvexShapeView& s, const Vec3& d) {
  const double tol = feature_tol * s.bounding_radius;
  int count = 0, first = 0, second = -1;
  double hmax = -1e300;
  for (int i = 0; i < s.num_vertices; ++i) {
    const double x = dot(s.vertices[i], d);
    if (x > hmax + tol) {
      hmax = x;
      first = i;
      second = -1;
      count = 1;
    } else if (x >= hmax - tol) {
      ++count;
      if (x > hmax) {
        second = first;
        first = i;
        hmax = x;
      } else {
        second = i;
      }
    }
  }
  if (count == 1) return feature::encode(feature::vertex, first);
  if (count == 2) {
    for (int e = 0; e < s.num_edges; ++e) {
      const int i = s.edges[2 * e], j = s.edges[2 * e + 1];
      if ((i == first && j == second) || (i == second && j == first)) return feature::encode(feature::edge, e);
    }
    return feature::encode(feature::vertex, first);
  }
  int best = 0;
  double best_c = -2;
  for (int f = 0; f < s.num_faces; ++f) {
    const double c = dot(s.face_normals[f], d);
    if (c > best_c) {
      best_c = c;
      best = f;
    }
  }
  return feature::encode(feature::face, best);
}

/// \brief Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection
/// 5.1.5); \p region gets the feature it lies on: vertex i, edge i (from vertex i to i + 1), face 0.
KOKKOS_INLINE_FUNCTION Vec3 closest_point_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                                   int& region) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) {
    region = feature::encode(feature::vertex, 0);
    return a;
  }
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) {
    region = feature::encode(feature::vertex, 1);
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    region = feature::encode(feature::edge, 0);
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) {
    region = feature::encode(feature::vertex, 2);
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    region = feature::encode(feature::edge, 2);
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    region = feature::encode(feature::edge, 1);
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double den = 1.0 / (va + vb + vc);
  region = feature::encode(feature::face, 0);
  return a + (vb * den) * ab + (vc * den) * ac;
}

/// \brief Whether a direction is lexicographically positive (its first non-zero component > 0).
KOKKOS_INLINE_FUNCTION bool lex_positive(const Vec3& v) {
  if (v.x != 0) return v.x > 0;
  if (v.y != 0) return v.y > 0;
  return v.z > 0;
}

/// \brief The edges of t that p (on or near its plane) lies outside of, as a bit mask (bit i:
/// edge from vertex i to i + 1); 0 when p projects into t. Half-open: a point exactly on an
/// edge shared by two coplanar triangles belongs to exactly one of them.
KOKKOS_INLINE_FUNCTION int outside_edges(const Triangle& t, const Vec3& p) {
  const Vec3 v[3] = {t.a, t.b, t.c};
  int mask = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = v[(i + 1) % 3] - v[i];
    const double s = dot(cross(e, p - v[i]), t.normal);
    if (s < 0 || (s == 0 && !lex_positive(e))) mask |= 1 << i;
  }
  return mask;
}

/// \brief Whether a triangle feature may carry an edge or vertex contact: edge i when bit i of
/// \p sharp_edges is set, vertex i when one of its two edges is.
KOKKOS_INLINE_FUNCTION bool triangle_feature_active(int code, int sharp_edges) {
  const int i = feature::index_of(code);
  switch (feature::type_of(code)) {
    case feature::face: return true;
    case feature::edge: return (sharp_edges >> i) & 1;
    case feature::vertex: return ((sharp_edges >> i) & 1) || ((sharp_edges >> ((i + 2) % 3)) & 1);
    default: return false;
  }
}

/// \brief Lexicographic order of positions, used to evaluate a pair in one canonical order.
KOKKOS_INLINE_FUNCTION bool lex_less(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

/// \brief The cached tetrahedron's points at the current poses, in \p s, when they still enclose
/// the origin (closed, as GJK's test) and are not flat (volume above 1e-13 L^3): GJK's answer
/// without a support search. Indices beyond the shapes (a stale cache) are refused.
KOKKOS_INLINE_FUNCTION bool cached_tetrahedron(const ConvexShapeView& A, const PolyhedronInFrame& B,
                                               const SimplexCache& c, double L, Simplex& s) {
  if (c.n != 4) return false;
  for (int k = 0; k < 4; ++k) {
    if (c.a[k] >= A.num_vertices || c.b[k] >= B.shape->num_vertices) return false;
    s.p[k] = difference_point(A, B, c.a[k], c.b[k]);
  }
  s.n = 4;
  return encloses_origin(s, L);
}

/// \brief For a pair that does not touch: the vertices of A and B that its trial-axis test found
/// farthest along the axis (`n` = 0, so no tetrahedron; a[0], b[0] the vertices, 0 when one does
/// not fit in a byte), the next step's starts.
KOKKOS_INLINE_FUNCTION SimplexCache support_hint(int ia, int ib) {
  SimplexCache c;
  c.a[0] = static_cast<std::uint8_t>(ia <= simplex_cache_max_vertex ? ia : 0);
  c.b[0] = static_cast<std::uint8_t>(ib <= simplex_cache_max_vertex ? ib : 0);
  return c;
}

/// \brief The cache of a tetrahedron of A - B (none when an index does not fit in a byte).
KOKKOS_INLINE_FUNCTION SimplexCache cache_of(const Simplex& s) {
  SimplexCache c;
  for (int k = 0; k < 4; ++k) {
    if (s.p[k].ia > simplex_cache_max_vertex || s.p[k].ib > simplex_cache_max_vertex) return SimplexCache{};
    c.a[k] = static_cast<std::uint8_t>(s.p[k].ia);
    c.b[k] = static_cast<std::uint8_t>(s.p[k].ib);
  }
  c.n = 4;
  return c;
}

/// \brief Polyhedron-polyhedron contact in the canonical order (no swap).
KOKKOS_INLINE_FUNCTION ContactGeometry polyhedra_ordered(const ConvexShapeView& A, const Vec3& xa, const Quat& qa,
                                                         const ConvexShapeView& B, const Vec3& xb, const Quat& qb,
                                                         const Vec3& guess, const SimplexCache& cache,
                                                         bool with_features) {
  ContactGeometry c;
  const Vec3 dx = xb - xa;
  const double L = A.bounding_radius + B.bounding_radius;
  if (norm2(dx) >= L * L) return c;
  PolyhedronInFrame body_b{&B, conj(qa) * qb, rotate_inverse(qa, dx)};
  Simplex s;
  // A pair that touched on the last step: its tetrahedron (the last closest face of A - B and a
  // point behind it) usually still encloses the origin (the bodies moved by far less than they
  // overlap), and GJK (six iterations of two support searches on a settled bed of 25-vertex
  // shapes) is skipped.
  const bool warm = cached_tetrahedron(A, body_b, cache, L, s);
  if (!warm) {
    Vec3 d = norm2(guess) > 0 ? rotate_inverse(qa, guess) : body_b.x;
    if (norm2(guess) > 0) {
      // The warm start as a trial axis: the overlap of the two bodies' projections on it bounds
      // the penetration depth (the minimum of that overlap over all axes) from above, so an
      // overlap at most touch_tol * L along it means not touching, as EPA would find, at the cost
      // of two support searches. This catches pairs still separated along last step's axis and
      // fragments whose shared faces touch exactly, which would otherwise run GJK (and EPA) each step.
      // The guess is a unit normal of the last step (rotations keep its length): no square root
      // and divisions on every candidate pair unless it is not. Both support searches climb from
      // the vertices this test found on the last step (the cache of a pair that did not touch
      // holds them; a touching pair's tetrahedron holds vertices near them).
      const double d2 = norm2(d);
      const Vec3 n = math::fabs(d2 - 1) < 1e-12 ? d : normalized(d);
      const int ia = support_index_from(A, n, cache.a[0]);
      const int ib = body_b.support_vertex_from(-n, cache.b[0]);
      const double along = dot(A.vertices[ia], n) - dot(body_b.vertex(ib), n);
      if (!(along > touch_tol * L)) {
        c.normal = guess;
        c.simplex = support_hint(ia, ib);
        c.separation = along < 0 ? -along : 0.0;
        return c;
      }
    }
    if (!gjk_overlap(A, body_b, d, touch_tol * L, s)) {
      c.normal = rotate(qa, normalized(d));  // the separating direction: next step's warm start
      return c;
    }
  }
  EpaResult e = epa(A, body_b, s, L);
  if (warm && !e.inside) {
    // The warm polytope's closest face is a piece of a flat face of A - B (edge on edge, face on
    // face) into which the origin no longer projects, and nothing lies beyond its plane to
    // expand by, so its witness would be clamped to that piece: start from GJK, as without a
    // cache, whose polytope finds the other pieces of the flat face.
    Vec3 d = body_b.x;
    if (gjk_overlap(A, body_b, d, touch_tol * L, s)) e = epa(A, body_b, s, L);
  }
  if (!(e.depth > touch_tol * L)) {
    c.normal = rotate(qa, e.normal);  // touching within the tolerance: next step's trial axis
    return c;
  }
  c.touching = true;
  c.overlap = e.depth;
  c.normal = rotate(qa, e.normal);
  c.point = xa + rotate(qa, e.witness_a - 0.5 * e.depth * e.normal);
  if (with_features) {
    c.feature_a = supporting_feature(A, e.normal);
    c.feature_b = supporting_feature(B, body_b.m.apply_inverse(-e.normal));
  }
  c.simplex = cache_of(e.next);
  return c;
}

}  // namespace convex_detail

/// \brief Contact between two convex polyhedra, each given by its body-frame shape, the world
/// position of its body origin and its orientation (body to world). \p guess is an optional
/// warm start: the previous contact normal (A to B) of this pair, or zero.
///
/// Exact minimum translational distance for polytopes (EPA stops when the support gap is below
/// 1e-12 (R_A + R_B)); overlaps below 1e-12 (R_A + R_B) report not touching. The pair is
/// evaluated in a canonical order (by position), so swapping A and B flips the normal and
/// features and leaves overlap and point bit-for-bit equal.
///
/// \p cache is the `simplex` of this pair's previous result (A and B in this order), or none:
/// while its tetrahedron still encloses the origin, GJK is skipped and EPA starts from it. The
/// answer is the same minimum translational distance (EPA converges to the closest face of
/// A - B whatever tetrahedron it starts from); where that face is not unique to round-off, as for
/// two faces resting flat on each other, the witness point may differ with the start.
/// \p with_features: find `feature_a` and `feature_b` (two more passes over the vertices).
KOKKOS_INLINE_FUNCTION ContactGeometry contact_polyhedra(const ConvexShapeView& A, const Vec3& xa, const Quat& qa,
                                                         const ConvexShapeView& B, const Vec3& xb, const Quat& qb,
                                                         const Vec3& guess = Vec3{},
                                                         const SimplexCache& cache = SimplexCache{},
                                                         bool with_features = true) {
  if (convex_detail::lex_less(xb, xa))
    return flipped(convex_detail::polyhedra_ordered(B, xb, qb, A, xa, qa, -guess, swapped(cache), with_features));
  return convex_detail::polyhedra_ordered(A, xa, qa, B, xb, qb, guess, cache, with_features);
}

/// \brief Contact between a convex polyhedron (A) and a wall triangle (B, world frame).
///
/// The wall is one-sided: only a particle whose centre lies in front of the triangle's plane
/// (on the side its normal points to) touches it, and the normal (A to B) points into the wall.
/// Face contact: overlap is the depth of the particle's lowest vertex below the plane, normal =
/// -tri.normal. The spring is compressed by the soft-max of the vertex depths d_i,
///     spring_overlap() = tau log sum_i exp(d_i / tau),   tau = soft_depth_tol R = 1e-7 R,
/// and the force acts at (above) the vertices' centroid weighted by exp(d_i / tau), which is its
/// gradient: under any rigid motion spring_overlap() changes at the rate at which that point
/// approaches the plane, so the spring stores exactly the work done on it (a potential). Where
/// one vertex is deepest by more than a few tau (any tilted patch, a squeezed particle rocking)
/// that is the deepest depth and the deepest vertex; for a face resting flat, its corners tied
/// within tau, it is the mean corner depth plus tau log(corners) at the face's centre, and a
/// rock smaller than tau changes it only to second order (the deepest depth would change to first
/// order, and each rock would load and unload the contact). A face thus touches already when it
/// hovers within tau log(corners) of the plane (overlap may then be slightly negative).
/// (The depth-weighted sum d_i^2 / sum d_i at the depth-weighted centroid, used before, did not
/// change at that point's rate: tilted patches pumped energy into a squeezed particle.)
/// The contact belongs to this triangle only when the soft-max centroid projects into it
/// (half-open), so a flat wall of coplanar triangles acts as one plane: one contact, never a
/// tilted normal from an interior edge.
/// Edge and vertex contacts (the particle beside the triangle, over its rim: that centroid
/// outside the triangle across a flagged edge) are taken only for edges flagged in
/// \p sharp_edges (bit i: edge from vertex i to i + 1), through GJK/EPA on the triangle as a thin
/// body, with the normal constrained not to point out of the wall. The mesh builder flags convex
/// (and steep) edges.
KOKKOS_INLINE_FUNCTION ContactGeometry contact_polyhedron_triangle(const ConvexShapeView& A, const Vec3& xa,
                                                                   const Quat& qa, const Triangle& t,
                                                                   int sharp_edges = 0) {
  using namespace convex_detail;
  ContactGeometry c;
  const double R = A.bounding_radius;
  int region;
  const Vec3 q = closest_point_triangle(xa, t.a, t.b, t.c, region);
  if (norm2(q - xa) >= R * R) return c;
  const double front = dot(t.normal, xa - t.a);  // centre height above the plane
  if (!(front > 0)) return c;
  const Vec3 nb = rotate_inverse(qa, t.normal);
  const double h0 = -front;  // plane offset along nb in A's frame
  // Depth of the deepest vertex below the plane (the vertex depths are d_i = h0 - nb . v_i).
  double lo = dot(nb, A.vertices[0]);
  for (int i = 1; i < A.num_vertices; ++i) lo = math::min(lo, dot(nb, A.vertices[i]));
  const double depth = h0 - lo;
  const double tau = soft_depth_tol * R;
  if (!(depth > -soft_depth_reach * tau)) return c;
  // Soft-max of the vertex depths, s = depth + tau log sum_i exp((d_i - depth) / tau), and the
  // vertices' centroid weighted by exp((d_i - depth) / tau) (the gradient of s).
  double wsum = 0;
  Vec3 wc;
  for (int i = 0; i < A.num_vertices; ++i) {
    const double x = (h0 - dot(nb, A.vertices[i]) - depth) / tau;
    if (x < -soft_depth_reach) continue;
    const double w = math::exp(x);
    wsum += w;
    wc += w * A.vertices[i];
  }
  const double soft = depth + tau * math::log(wsum);
  if (!(soft > touch_tol * R)) return c;
  wc = wc / wsum;
  const Vec3 on_plane = xa + rotate(qa, wc + (h0 - dot(nb, wc)) * nb);
  const int outside = outside_edges(t, on_plane);
  if (outside == 0) {
    c.touching = true;
    c.overlap = depth;
    c.overlap_relief = depth - soft;
    c.normal = -t.normal;
    c.point = on_plane - (0.5 * math::max(depth, 0.0)) * t.normal;
    c.feature_a = supporting_feature(A, -nb);
    c.feature_b = feature::encode(feature::face, 0);
    return c;
  }
  if ((outside & sharp_edges) == 0) return c;
  // Rim contact: the triangle as a thin convex body.
  TriangleInFrame body_b{{rotate_inverse(qa, t.a - xa), rotate_inverse(qa, t.b - xa), rotate_inverse(qa, t.c - xa)}};
  const double L = R + math::sqrt(math::max(norm2(t.b - t.a), math::max(norm2(t.c - t.b), norm2(t.a - t.c))));
  Simplex s;
  Vec3 d = rotate_inverse(qa, q - xa);
  if (!gjk_overlap(A, body_b, d, touch_tol * L, s)) return c;
  const EpaResult e = epa(A, body_b, s, L);
  if (!(e.depth > touch_tol * L) || !(dot(e.normal, nb) <= feature_tol)) return c;
  // The triangle's feature supporting the contact (along -normal).
  const double h[3] = {-dot(body_b.p[0], e.normal), -dot(body_b.p[1], e.normal), -dot(body_b.p[2], e.normal)};
  const double hmax = math::max(h[0], math::max(h[1], h[2])), tol = feature_tol * L;
  int count = 0, first = -1, mask = 0;
  for (int i = 0; i < 3; ++i)
    if (h[i] >= hmax - tol) {
      ++count;
      mask |= 1 << i;
      if (first < 0) first = i;
    }
  int code = feature::encode(feature::face, 0);
  if (count == 1) code = feature::encode(feature::vertex, first);
  if (count == 2) code = feature::encode(feature::edge, mask == 3 ? 0 : (mask == 6 ? 1 : 2));
  if (!triangle_feature_active(code, sharp_edges)) return c;
  c.touching = true;
  c.overlap = e.depth;
  c.normal = rotate(qa, e.normal);
  c.point = xa + rotate(qa, e.witness_a - 0.5 * e.depth * e.normal);
  c.feature_a = supporting_feature(A, e.normal);
  c.feature_b = code;
  return c;
}

}  // namespace oredem

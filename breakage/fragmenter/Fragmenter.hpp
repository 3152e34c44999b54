// Host fragmenter: cuts a convex parent polyhedron into convex cells by a Laguerre (power)
// tessellation of seed spheres (BREAKAGE_MODEL.md section 4).
//
// Plain interface on purpose: this header includes neither Kokkos nor CGAL, so the library
// oredem_fragmenter (CGAL, Boost) stays a host-only target compiled by the host compiler, and
// any target may include this header. All coordinates are double, in the caller's units.
//
// Budget (ARCHITECTURE.md): about 2 ms per 20-fragment breakage, in plane clipping and its
// allocations more than in the regular triangulation; `BM_Breakage` and `BM_BreakageBurst`
// measure it (bench/RESULTS.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace oredem::fragmenter {

using Point = std::array<double, 3>;

// A convex polyhedron: vertices and faces, each face an index loop counter-clockwise seen from
// outside (outward normal by the right-hand rule).
struct Polyhedron {
  std::vector<Point> vertices;
  std::vector<std::vector<int>> faces;
};

// Half-space n . x <= d (n need not be unit length).
struct Plane {
  Point n;
  double d;
};

// One cell of the tessellation: a convex polyhedron clipped to the parent.
struct Cell {
  std::vector<Point> vertices;
  std::vector<std::vector<int>> faces;  // CCW outward index loops
  double volume = 0.0;
  Point centroid{0.0, 0.0, 0.0};
  int seed = -1;  // index of the seed (in the caller's order) that owns the cell
};

struct FragmentOptions {
  // Seed sphere radius = radius_scale * requested size. 0.5 takes the size as the sphere's
  // diameter; calibrating it so that the cells' sieve sizes follow the requested progeny is the
  // caller's job (section 4).
  double radius_scale = 0.5;
  // Random sequential placement: tries per sphere before the best overlapping candidate is taken.
  int max_tries = 64;
};

// Volume and centroid of a closed polyhedron with outward CCW faces (exact for the polyhedron:
// tetrahedra from the mean of its vertices, faces fanned).
void volume_centroid(const std::vector<Point>& vertices, const std::vector<std::vector<int>>& faces,
                     double& volume, Point& centroid);

// Outward face planes (Newell normal, unit length; offset through the face's vertex mean).
std::vector<Plane> face_planes(const Polyhedron& p);

// The part of p with n . x <= d. Empty (no faces) when nothing of p is left. Vertices within a
// relative tolerance of the plane are taken as on it.
Polyhedron clip(const Polyhedron& p, const Plane& plane);
// The same in place; returns whether p changed (false: p lies wholly inside the half-space).
bool clip_in_place(Polyhedron& p, const Plane& plane);

// Step 1: seed sphere centres inside the parent, one per radius, in the order of `radii`.
// Random sequential placement from std::mt19937_64(seed), largest sphere first: a candidate is
// drawn uniformly in the parent's bounding box and accepted when it lies inside the parent's
// planes shrunk by its radius and overlaps no sphere placed before. After max_tries rejected
// candidates the one with the smallest violation (overlap plus protrusion) among those inside
// the parent is taken, so spheres may overlap when the packing is too dense. Reproducible from
// the seed.
std::vector<Point> pack_seed_spheres(const Polyhedron& parent, const std::vector<double>& radii,
                                     std::uint64_t seed, int max_tries = 64);

// Step 2: the power cells of the weighted seeds (weight = radius^2) clipped to the parent,
// through CGAL::Regular_triangulation_3 (Epick). Seeds that are hidden in the regular
// triangulation, or whose cell misses the parent, own no cell. The cells partition the parent.
// centres and radii have the same length (extra entries of the longer one are ignored). Computed
// in coordinates centred on the parent, so a parent far from the origin loses no precision.
std::vector<Cell> laguerre_cells(const Polyhedron& parent, const std::vector<Point>& centres,
                                 const std::vector<double>& radii);

// Step 3: pack seeds for the requested fragment sizes (radius = radius_scale * size) and return
// the Laguerre cells of the parent.
std::vector<Cell> fragment(const Polyhedron& parent, const std::vector<double>& sizes,
                           std::uint64_t seed, const FragmentOptions& options = {});

}  // namespace oredem::fragmenter

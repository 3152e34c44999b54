#pragma once
/// \file
/// \brief Cutting one broken particle into fragments (spec shared/spec/BREAKAGE_MODEL.md
/// sections 3-4), on the host: the primary progeny (3.44 + 3.26) truncated at
/// max(x_min, r_b d) and renormalized, fragment sizes drawn from it to fill the parent's volume,
/// seed spheres packed inside the parent, the Laguerre (power) cells of the seeds clipped to the
/// parent (breakage/fragmenter), each cell's volume, centroid and square-hole sieve size. Cells
/// below x_min are returned apart: they leave the DEM as tracked fines.
///
/// Plain host code (no Kokkos kernels, no CGAL in this header).

#include <cstdint>
#include <vector>

#include "breakage/Parameters.hpp"
#include "core/ConvexPolyhedron.hpp"

namespace oredem::breakage {

/// \brief One cell of a cut parent.
struct CutPiece {
  ConvexPolyhedron polyhedron;  ///< in the parent's coordinates
  double volume = 0;            ///< m3
  Vec3 centroid;                ///< m, parent's coordinates
  double sieve_size = 0;        ///< m
};

/// \brief What cutting a parent gave.
struct CutResult {
  bool cut = false;                     ///< false: no valid tessellation (the parent does not break)
  std::vector<CutPiece> fragments;      ///< sieve size >= x_min: they become particles
  std::vector<CutPiece> fines;          ///< sieve size < x_min: tracked fines
  std::vector<double> requested_sizes;  ///< the fragment sizes drawn from the progeny, m
  double truncation_size = 0;           ///< max(x_min, r_b d), m
};

/// \brief Cuts \p parent (a convex polyhedron; best given with its centroid at the origin) of
/// square-hole sieve size \p parent_size (m) by the primary progeny of material \p p, with the
/// minimum global size \p min_size (m). Reproducible from \p seed. Volumes of fragments plus fines
/// sum to the parent's to round-off. cut is false (and both lists empty) when the truncated
/// progeny leaves nothing to cut (truncation size at or above the parent size) or the
/// tessellation gives fewer than two cells.
CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const TavaresParameters& p, double min_size,
                     std::uint64_t seed);

}  // namespace oredem::breakage

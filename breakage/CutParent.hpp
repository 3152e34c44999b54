#pragma once
/// \file
/// \brief Cutting one broken particle into fragments (spec shared/spec/BREAKAGE_MODEL.md
/// sections 3-4), on the host: the progeny of the breakage (Tavares: the primary progeny,
/// 3.44 + 3.26; any model: its `progeny`, breakage/BreakageModels.hpp) truncated at
/// max(x_min, r_b d) and renormalized, fragment sizes drawn from it to fill the parent's volume,
/// seed spheres packed inside the parent, the Laguerre (power) cells of the seeds clipped to the
/// parent (breakage/fragmenter), each cell's volume, centroid and square-hole sieve size. Cells
/// below x_min are returned apart: they leave the DEM as tracked fines.
///
/// Plain host code (no Kokkos kernels, no CGAL in this header).

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "breakage/Parameters.hpp"
#include "breakage/Progeny.hpp"
#include "core/ConvexPolyhedron.hpp"
#include "core/MassProperties.hpp"

namespace oredem::breakage {

/// \brief One cell of a cut parent.
struct CutPiece {
  ConvexPolyhedron polyhedron;  ///< in the parent's coordinates
  double volume = 0;            ///< m3, of the cell as cut (these sum to the parent's); the polyhedron's
                                ///< own (ShapeStore::add) agrees to 1e-8 relative (merged vertices)
  Vec3 centroid;                ///< m, parent's coordinates, of the cell as cut
  double sieve_size = 0;        ///< m
  int seed = -1;                ///< index of the seed (into CutResult::requested_sizes) that owns the cell
  /// Fines cells: the cell's inertia tensor about its centroid at unit density (parent's
  /// coordinates, m^5), for the spin energy it takes out of the DEM; zero for a cell too
  /// degenerate to integrate, and not set for fragments (their polyhedron has it).
  Eigen::Matrix3d unit_inertia = Eigen::Matrix3d::Zero();
};

/// \brief What cutting a parent gave.
struct CutResult {
  bool cut = false;                     ///< false: no valid tessellation (the parent does not break)
  std::vector<CutPiece> fragments;      ///< sieve size >= x_min: they become particles
  std::vector<CutPiece> fines;          ///< sieve size < x_min (or a flat sliver): tracked fines; their
                                        ///< polyhedron is left empty
  std::vector<double> requested_sizes;  ///< the fragment sizes drawn from the progeny, m
  double truncation_size = 0;           ///< r_b d, m: the smallest primary fragment requested
  int hull_fallbacks = 0;               ///< cells made valid only by convex_hull of their vertices
};

/// \brief What kind of parent is cut: the cells of a Laguerre cut are not shaped like the
/// generated particle shapes, and the same seed radii cut them differently (a fragment parent
/// gives 1.8x the requested passing d/4 where a spec shape #1 gives 1.2x, uncorrected), so each
/// kind has its own calibrated tuning (CutParent.cpp). The DEM cuts an original particle as
/// `original` and any fragment (a particle born of a breakage) as `fragment`. The tuning was made
/// on copper ore's primary progeny; it is applied to every model's progeny (not checked for the
/// Ab-t10 model's).
enum class CutParentKind { original, fragment };

/// \brief Weights on the requested progeny's mass in each of its size segments, handed to
/// draw_fragment_sizes: segment k lies between the progeny's points k and k + 1 (d/1.2^0..:
/// [d/1.2, d], [d/1.5, d/1.2], [d/2, d/1.5], [d/4, d/2], [d/10, d/4], [d/25, d/10], ...; the
/// truncation r_b d cuts the finest one). The drawn mass of segment k is taken proportional to
/// w_k f_k (f_k the requested one), so the weights only matter relative to each other; all ones:
/// no correction.
using ProgenyCorrection = std::array<double, ProgenyDistribution::kNumPoints - 1>;

/// \brief The shape of the drawn sizes within each segment of the progeny (as ProgenyCorrection):
/// the mass density in ln s within segment k is taken ~ s^tau_k (0: uniform in ln s, the
/// distribution's own shape; positive: the segment's seeds drawn nearer its top).
using ProgenyTilt = std::array<double, ProgenyDistribution::kNumPoints - 1>;

/// \brief The calibrated tuning of the cut for one parent kind (CutParent.cpp, where the numbers
/// and how they were found are recorded): seed radii and counts, and the progeny correction.
struct CutCalibration {
  double radius_scale = 0.62;
  double radius_exponent = 1.0;
  double volume_factor = 1.0;
  ProgenyCorrection correction{1, 1, 1, 1, 1, 1, 1, 1};
  ProgenyTilt tilt{0, 0, 0, 0, 0, 0, 0, 0};
};

/// \brief The calibrated tuning for a parent kind.
const CutCalibration& calibrated_cut(CutParentKind kind);

/// \brief Tuning of cut_parent. Unset optionals take the calibrated value of the parent kind
/// (calibrated_cut, see CutParent.cpp).
struct CutOptions {
  /// The kind of parent, which selects the calibrated tuning.
  CutParentKind parent = CutParentKind::original;
  /// A progeny correction to use instead of the calibrated one (calibration, tests, the report);
  /// all ones: the request handed to the draw as it is.
  std::optional<ProgenyCorrection> correction;
  /// A within-segment tilt to use instead of the calibrated one (all zeros: none).
  std::optional<ProgenyTilt> tilt;
  /// Seed sphere radius = radius_scale * s * (s / d)^(radius_exponent - 1) for a requested size s
  /// of a parent of size d (radius_exponent 1: proportional to the size).
  std::optional<double> radius_scale;
  std::optional<double> radius_exponent;
  /// Volume of a fragment of sieve size s taken as volume_factor * (V / d^3) * s^3, V / d^3 the
  /// parent's own volume per size cubed (fragments taken as similar to the parent), when the
  /// number of seeds of each size is counted from its mass fraction of the parent's volume.
  std::optional<double> volume_factor;
  /// Random sequential packing: tries per seed sphere (fragmenter::pack_seed_spheres).
  int max_tries = 16;
  /// A cell with volume < min_shape_factor * sieve_size^3 (a flat sliver, which would be a
  /// particle of almost no mass for its size and stiffness) goes to the fines.
  double min_shape_factor = 1e-3;
};

/// \brief Cuts \p parent (a convex polyhedron; best given with its centroid at the origin) of
/// square-hole sieve size \p parent_size (m) by the primary progeny of material \p p, with the
/// minimum global size \p min_size (m). Reproducible from \p seed. Volumes of fragments plus fines
/// sum to the parent's to round-off. The progeny is truncated at r_b d only (spec section 3):
/// x_min decides which cells the DEM keeps, not what the breakage makes, so requested sizes
/// between r_b d and x_min become tracked fines and the progeny does not change with x_min. cut
/// is false (and both lists empty) when nothing could be kept (x_min at or above the parent
/// size, or r_b d at or above it) or the tessellation gives fewer than two cells.
CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const TavaresParameters& p, double min_size,
                     std::uint64_t seed);
/// \brief The same with explicit tuning (calibration, tests).
CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const TavaresParameters& p, double min_size,
                     std::uint64_t seed, const CutOptions& options);
/// \brief The same for any breakage model: \p progeny is the untruncated progeny distribution of
/// this breakage (a model's `progeny(state, d)`, breakage/BreakageModels.hpp), cut at
/// \p min_breakage_ratio * parent_size and renormalized. The Tavares overloads
/// above are this with make_progeny_distribution(p, parent_size, primary_t10(p)) and
/// p.min_breakage_ratio.
CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const ProgenyDistribution& progeny,
                     double min_breakage_ratio, double min_size, std::uint64_t seed,
                     const CutOptions& options = CutOptions{});

/// \brief Fragment sizes (m) drawn from \p progeny to fill \p parent_volume (m3): size classes
/// between consecutive points of the distribution (from the truncation size up to the parent's
/// size), coarse to fine; class k gets the share f_k / (f_k + f_k+1 + ...) of the volume still
/// unfilled, its seed count is that volume over volume_factor * E[s^3] rounded at random
/// (floor plus a Bernoulli draw of the fraction, so the expected volume is exact), its sizes are
/// drawn within the class from the number density that makes the mass uniform in ln s (the
/// distribution is linear in ln s between its points). The finest class takes the rest.
/// \p correction (optional) weights the classes' fractions by the weight of the progeny segment
/// each class lies in (ProgenyCorrection); \p tilt (optional) tilts the sizes' distribution
/// within each class (ProgenyTilt).
std::vector<double> draw_fragment_sizes(const TruncatedProgenyDistribution& progeny, double parent_size,
                                        double parent_volume, double volume_factor, std::uint64_t seed,
                                        const ProgenyCorrection* correction = nullptr,
                                        const ProgenyTilt* tilt = nullptr);

/// \brief What one cell (vertices, CCW outward loops, exact volume and centroid) becomes: a
/// fragment (returns true; piece.polyhedron valid for ShapeStore::add) or a fine (false; polyhedron
/// empty) when its sieve size is below \p min_size, it is a flat sliver (volume below
/// options.min_shape_factor * sieve_size^3), or neither polyhedron_from_cell nor convex_hull of its
/// vertices gives a valid polyhedron. Volume, centroid and sieve size are recorded either way.
/// \p used_hull tells whether the convex_hull fallback made the fragment.
bool piece_from_cell(const std::vector<Vec3>& vertices, const std::vector<std::vector<int>>& faces, double volume,
                     const Vec3& centroid, double min_size, const CutOptions& options, CutPiece& piece,
                     bool* used_hull = nullptr);

/// \brief Builds a ConvexPolyhedron from a closed convex cell (vertices, CCW outward face loops):
/// merges vertices closer than 1e-10 of its bounding-box diagonal, merges coplanar neighbouring
/// faces, drops vertices inside an edge, sets unit normals, offsets and edges. Returns false
/// (out unspecified) when the result fails ConvexPolyhedron::check().
bool polyhedron_from_cell(const std::vector<Vec3>& vertices, const std::vector<std::vector<int>>& faces,
                          ConvexPolyhedron& out);

}  // namespace oredem::breakage

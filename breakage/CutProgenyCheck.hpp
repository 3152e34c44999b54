#pragma once
/// \file
/// \brief How the cells of many cuts (breakage::cut_parent) follow the truncated primary progeny
/// they were asked for: the tool behind the fragmenter's progeny test, `oredem report
/// cut-progeny`, which prints it for every spec shape and ore, and the calibration of the cut's
/// progeny correction (CutParent.cpp; made on shape #1 of copper ore and on fragments of it).
/// Host only.

#include <cstdint>
#include <vector>

#include "breakage/CutParent.hpp"
#include "breakage/Parameters.hpp"

namespace oredem::breakage {

/// \brief Mass-weighted cumulative passing (percent) of the fragments and fines of many cuts at
/// sizes d/n, against the requested (truncated) progeny there.
struct CutProgenyComparison {
  std::vector<double> ratio;           ///< n of each size d/n compared
  std::vector<double> requested;       ///< percent passing d/n of the truncated primary progeny
  std::vector<double> measured;        ///< percent (by volume) of the cells made passing d/n
  std::vector<double> standard_error;  ///< of measured, percent (ratio estimator over the cuts)
  int cuts = 0;                        ///< parents cut (of those asked for)
  int hull_fallbacks = 0;              ///< cells rebuilt as convex hulls (CutResult::hull_fallbacks)
  int invalid = 0;                     ///< fragments whose polyhedron fails ConvexPolyhedron::check
  double fragments = 0, fines = 0;     ///< per cut
  double seeds = 0;                    ///< requested sizes (seeds) per cut
  double milliseconds = 0;             ///< wall time per cut (of the compared cut only)
  /// Percent of the volume in cells whose sieve size lies in each segment of the progeny
  /// (ProgenyCorrection; above d in the top one, below the truncation in the finest requested one),
  /// and of the requested progeny there.
  std::vector<double> segment_measured, segment_requested;

  /// \brief The largest |measured - requested| over the sizes, percentage points.
  double worst() const;
  /// \brief The largest |measured / requested - 1| over the sizes with requested > 0.
  double worst_relative() const;
};

/// \brief What to cut and where to compare.
struct CutProgenySample {
  int shape_preset = 1;          ///< spec shape 1..4 of the (original) parents
  /// false: cut the spec shape itself; true: cut a fragment, the largest cell of a first cut of
  /// the spec shape (x_min 1e-3 d, calibrated as an original), scaled to sieve size d, with
  /// CutParentKind::fragment (the parents of every re-breakage in the DEM are such cells).
  bool fragment_parent = false;
  std::vector<double> ratios;    ///< sizes d/n compared; empty: the t-series points above the truncation
};

/// \brief Cuts \p breakages parents of spec shape \p shape_preset (generated from seeds \p seed0,
/// \p seed0 + 1, ...; sieve size \p d, m) with minimum size \p x_min and compares their cells with
/// the truncated primary progeny of \p p.
CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, int shape_preset, double d, double x_min,
                                         int breakages, std::uint64_t seed0, const CutOptions& options = CutOptions{});
/// \brief The same for any sample (fragment parents, other sizes).
CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, const CutProgenySample& sample, double d,
                                         double x_min, int breakages, std::uint64_t seed0,
                                         const CutOptions& options = CutOptions{});

/// \brief The calibration of CutParent.cpp's progeny correction: starting from \p options'
/// correction (or the calibrated one), \p iterations times: cut the sample, and multiply each
/// segment's weight by (requested / measured mass of the cells in that segment)^\p damping.
/// Returns the correction (normalized to a top weight of 1); \p log (optional) gets one
/// comparison per iteration, made with the correction in force then.
ProgenyCorrection calibrate_progeny_correction(const TavaresParameters& p, const CutProgenySample& sample, double d,
                                               double x_min, int breakages, std::uint64_t seed0, CutOptions options,
                                               int iterations, double damping = 1.0,
                                               std::vector<CutProgenyComparison>* log = nullptr);

}  // namespace oredem::breakage

#pragma once
/// \file
/// \brief How the cells of many cuts (breakage::cut_parent) follow the truncated primary progeny
/// they were asked for: the tool behind the fragmenter's progeny test and `oredem report
/// cut-progeny`, which prints it for every spec shape and ore (the calibration of CutParent.cpp is
/// made on shape #1 of copper ore). Host only.

#include <cstdint>
#include <vector>

#include "breakage/CutParent.hpp"
#include "breakage/Parameters.hpp"

namespace oredem::breakage {

/// \brief Mass-weighted cumulative passing (percent) of the fragments and fines of many cuts at
/// the t-series sizes d/n above the truncation, against the requested (truncated) progeny there.
struct CutProgenyComparison {
  std::vector<double> ratio;      ///< n of each size d/n compared
  std::vector<double> requested;  ///< percent passing d/n of the truncated primary progeny
  std::vector<double> measured;   ///< percent (by volume) of the cells made passing d/n
  int cuts = 0;                   ///< parents cut (of those asked for)
  int hull_fallbacks = 0;         ///< cells rebuilt as convex hulls (CutResult::hull_fallbacks)
  int invalid = 0;                ///< fragments whose polyhedron fails ConvexPolyhedron::check
  double fragments = 0, fines = 0;  ///< per cut
  double milliseconds = 0;          ///< wall time per cut

  /// \brief The largest |measured - requested| over the sizes, percentage points.
  double worst() const;
};

/// \brief Cuts \p breakages parents of spec shape \p shape_preset (generated from seeds \p seed0,
/// \p seed0 + 1, ...; sieve size \p d, m) with minimum size \p x_min and compares their cells with
/// the truncated primary progeny of \p p.
CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, int shape_preset, double d, double x_min,
                                         int breakages, std::uint64_t seed0, const CutOptions& options = CutOptions{});

}  // namespace oredem::breakage

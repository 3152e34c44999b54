#include "breakage/CutProgenyCheck.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "breakage/Progeny.hpp"
#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"

namespace oredem::breakage {

double CutProgenyComparison::worst() const {
  double w = 0;
  for (std::size_t k = 0; k < ratio.size(); ++k) w = std::max(w, std::abs(measured[k] - requested[k]));
  return w;
}

CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, int shape_preset, double d, double x_min,
                                         int breakages, std::uint64_t seed0, const CutOptions& options) {
  const double trunc = p.min_breakage_ratio * d;  // as cut_parent: x_min only sorts cells into fines
  const TruncatedProgenyDistribution progeny = truncate_progeny(make_progeny_distribution(p, d, primary_t10(p)), trunc);
  CutProgenyComparison c;
  for (int k = 1; k < ProgenyDistribution::kNumPoints; ++k) {
    const double n = progeny_size_ratio(k);
    if (d / n <= trunc * (1 + 1e-12)) break;
    c.ratio.push_back(n);
    c.requested.push_back(progeny.cumulative_passing(d / n));
  }
  std::vector<double> passing(c.ratio.size(), 0.0);
  double total = 0, seconds = 0;
  for (int b = 0; b < breakages; ++b) {
    ConvexPolyhedron parent = generate_particle_shape(spec_particle_shape(shape_preset), seed0 + b);
    scale_to_sieve_size(parent, d);
    parent.transform(Quat{}, -mass_properties(parent).centroid);
    const auto t0 = std::chrono::steady_clock::now();
    const CutResult r = cut_parent(parent, d, p, x_min, seed0 + 7919 * b, options);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.cut) continue;
    ++c.cuts;
    c.hull_fallbacks += r.hull_fallbacks;
    for (const CutPiece& f : r.fragments) c.invalid += f.polyhedron.check().empty() ? 0 : 1;
    c.fragments += r.fragments.size();
    c.fines += r.fines.size();
    for (const std::vector<CutPiece>* pieces : {&r.fragments, &r.fines})
      for (const CutPiece& piece : *pieces) {
        total += piece.volume;
        for (std::size_t k = 0; k < c.ratio.size(); ++k)
          if (piece.sieve_size < d / c.ratio[k]) passing[k] += piece.volume;
      }
  }
  for (double& x : passing) x *= total > 0 ? 100.0 / total : 0.0;
  c.measured = passing;
  c.fragments /= std::max(c.cuts, 1);
  c.fines /= std::max(c.cuts, 1);
  c.milliseconds = breakages > 0 ? 1e3 * seconds / breakages : 0;
  return c;
}

}  // namespace oredem::breakage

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

double CutProgenyComparison::worst_relative() const {
  double w = 0;
  for (std::size_t k = 0; k < ratio.size(); ++k)
    if (requested[k] > 0) w = std::max(w, std::abs(measured[k] / requested[k] - 1));
  return w;
}

CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, int shape_preset, double d, double x_min,
                                         int breakages, std::uint64_t seed0, const CutOptions& options) {
  CutProgenySample sample;
  sample.shape_preset = shape_preset;
  return compare_cut_progeny(p, sample, d, x_min, breakages, seed0, options);
}

CutProgenyComparison compare_cut_progeny(const TavaresParameters& p, const CutProgenySample& sample, double d,
                                         double x_min, int breakages, std::uint64_t seed0, const CutOptions& options) {
  const double trunc = p.min_breakage_ratio * d;  // as cut_parent: x_min only sorts cells into fines
  const TruncatedProgenyDistribution progeny = truncate_progeny(make_progeny_distribution(p, d, primary_t10(p)), trunc);
  CutProgenyComparison c;
  if (!sample.ratios.empty()) {
    for (double n : sample.ratios) {
      c.ratio.push_back(n);
      c.requested.push_back(progeny.cumulative_passing(d / n));
    }
  } else {
    for (int k = 1; k < ProgenyDistribution::kNumPoints; ++k) {
      const double n = progeny_size_ratio(k);
      if (d / n <= trunc * (1 + 1e-12)) break;
      c.ratio.push_back(n);
      c.requested.push_back(progeny.cumulative_passing(d / n));
    }
  }
  // Segments of the progeny (ProgenyCorrection): the mass requested in each, and where a cell of
  // sieve size s counts (s >= d in the top one, below the truncation in the finest requested one).
  constexpr int ns = ProgenyDistribution::kNumPoints - 1;
  const ProgenyDistribution& full = progeny.full;
  c.segment_requested.assign(ns, 0.0);
  int finest = 0;
  for (int k = 0; k < ns; ++k) {
    c.segment_requested[k] = progeny.cumulative_passing(full.size[k]) - progeny.cumulative_passing(full.size[k + 1]);
    if (full.size[k] > trunc * (1 + 1e-12)) finest = k;
  }
  auto segment_of = [&](double s) {
    for (int k = 0; k < finest; ++k)
      if (s >= full.size[k + 1]) return k;
    return finest;
  };
  c.segment_measured.assign(ns, 0.0);

  CutOptions first_options = options, cut_options = options;
  first_options.parent = CutParentKind::original;
  cut_options.parent = sample.fragment_parent ? CutParentKind::fragment : CutParentKind::original;
  if (sample.fragment_parent) first_options = CutOptions{};  // the first cut as the DEM makes it
  const std::size_t nr = c.ratio.size();
  std::vector<double> passing(nr, 0.0), volumes;
  std::vector<std::vector<double>> per_cut(nr);
  double total = 0, seconds = 0;
  for (int b = 0; b < breakages; ++b) {
    ConvexPolyhedron parent = generate_particle_shape(spec_particle_shape(sample.shape_preset), seed0 + b);
    scale_to_sieve_size(parent, d);
    parent.transform(Quat{}, -mass_properties(parent).centroid);
    if (sample.fragment_parent) {
      const CutResult first = cut_parent(parent, d, p, 1e-3 * d, seed0 + 104729 * b + 1, first_options);
      const CutPiece* largest = nullptr;
      for (const CutPiece& f : first.fragments)
        if (!largest || f.volume > largest->volume) largest = &f;
      if (!largest) continue;
      parent = largest->polyhedron;
      parent.transform(Quat{}, -mass_properties(parent).centroid);
      scale_to_sieve_size(parent, d);
      parent.transform(Quat{}, -mass_properties(parent).centroid);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const CutResult r = cut_parent(parent, d, p, x_min, seed0 + 7919 * b, cut_options);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.cut) continue;
    ++c.cuts;
    c.hull_fallbacks += r.hull_fallbacks;
    for (const CutPiece& f : r.fragments) c.invalid += f.polyhedron.check().empty() ? 0 : 1;
    c.fragments += r.fragments.size();
    c.fines += r.fines.size();
    c.seeds += r.requested_sizes.size();
    double v = 0;
    std::vector<double> pass(nr, 0.0);
    for (const std::vector<CutPiece>* pieces : {&r.fragments, &r.fines})
      for (const CutPiece& piece : *pieces) {
        v += piece.volume;
        for (std::size_t k = 0; k < nr; ++k)
          if (piece.sieve_size < d / c.ratio[k]) pass[k] += piece.volume;
        c.segment_measured[segment_of(piece.sieve_size)] += piece.volume;
      }
    total += v;
    volumes.push_back(v);
    for (std::size_t k = 0; k < nr; ++k) {
      passing[k] += pass[k];
      per_cut[k].push_back(pass[k]);
    }
  }
  c.measured.assign(nr, 0.0);
  c.standard_error.assign(nr, 0.0);
  const double n = static_cast<double>(volumes.size());
  for (std::size_t k = 0; k < nr; ++k) {
    if (!(total > 0)) break;
    const double ratio = passing[k] / total;
    c.measured[k] = 100.0 * ratio;
    // Ratio estimator: var = sum (p_b - R v_b)^2 / (n (n - 1) mean(v)^2).
    double ss = 0;
    for (std::size_t b = 0; b < volumes.size(); ++b) ss += std::pow(per_cut[k][b] - ratio * volumes[b], 2);
    if (n > 1) c.standard_error[k] = 100.0 * std::sqrt(ss / (n * (n - 1))) / (total / n);
  }
  for (double& x : c.segment_measured) x *= total > 0 ? 100.0 / total : 0.0;
  c.fragments /= std::max(c.cuts, 1);
  c.fines /= std::max(c.cuts, 1);
  c.seeds /= std::max(c.cuts, 1);
  c.milliseconds = breakages > 0 ? 1e3 * seconds / breakages : 0;
  return c;
}

ProgenyCorrection calibrate_progeny_correction(const TavaresParameters& p, const CutProgenySample& sample, double d,
                                               double x_min, int breakages, std::uint64_t seed0, CutOptions options,
                                               int iterations, double damping, std::vector<CutProgenyComparison>* log) {
  const CutParentKind kind = sample.fragment_parent ? CutParentKind::fragment : CutParentKind::original;
  ProgenyCorrection w = options.correction ? *options.correction : calibrated_cut(kind).correction;
  for (int it = 0; it < iterations; ++it) {
    options.correction = w;
    const CutProgenyComparison c = compare_cut_progeny(p, sample, d, x_min, breakages, seed0, options);
    if (log) log->push_back(c);
    for (std::size_t k = 0; k < w.size(); ++k)
      if (c.segment_requested[k] > 0 && c.segment_measured[k] > 0)
        w[k] *= std::pow(c.segment_requested[k] / c.segment_measured[k], damping);
    const double top = w[0];
    for (double& x : w) x /= top;
  }
  return w;
}

}  // namespace oredem::breakage

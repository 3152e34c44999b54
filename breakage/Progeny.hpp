#pragma once
/// \file
/// \brief The progeny (primary breakage function) of the Tavares model, callable on host and
/// device: t10 by (3.43), (3.44) and the UFRJ form (3.23)/(3.25), t_n(t10) by (3.26), and the
/// cumulative size distribution of the fragments of one parent built from them. t_n(t10) and the
/// distribution take any model's parameters that carry alpha_n, beta_n (Ab-t10 too, with its
/// t10 of (3.40)).
///
/// The distribution is given at 9 sizes, d and d/n for n = 1.2, 1.5, 2, 4, 10, 25, 50, 75, with
/// passing 100 at d and t_n at d/n (non-increasing with decreasing size is enforced by taking the
/// running minimum from the top). Between two points the percent passing is linear in ln(size),
/// which is monotone. Below d/75 it follows a power law toward 0,
///     P(s) = t75 (s / (d/75))^m,   m = max(ln(t50/t75) / ln(75/50), kMinProgenyTailExponent),
/// the log-log slope of the last segment (floored so that the tail always goes to 0; m is never
/// negative because t50 >= t75). Above d it is 100.

#include "breakage/FractureEnergy.hpp"
#include "breakage/IncompleteBeta.hpp"
#include "breakage/NormalQuantile.hpp"
#include "breakage/Parameters.hpp"
#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief Smallest exponent of the power-law tail of the progeny distribution below d/75.
inline constexpr double kMinProgenyTailExponent = 0.1;

/// \brief t10 (percent) of a primary breakage, t10 = A [1 - exp(-b')], eq. (3.44).
KOKKOS_INLINE_FUNCTION double primary_t10(const TavaresParameters& p) {
  return -p.A * math::expm1(-p.b_prime);
}

/// \brief t10 (percent) of the discrete form, A [1 - exp(-b' Ecs / E)], eq. (3.43): \p energy_ratio
/// = Ecs / E. Equals primary_t10 at 1.
KOKKOS_INLINE_FUNCTION double discrete_t10(const TavaresParameters& p, double energy_ratio) {
  return -p.A * math::expm1(-p.b_prime * energy_ratio);
}

/// \brief E50b (J/kg), the median fracture energy of the particles of size d (m) that break at
/// Ek, eq. (3.25): E50b* = Em50 exp[sqrt(2) sigma erfinv(P0(Ek) - 1)] = Em50 exp[sigma
/// Phi^-1(P0/2)] (the second form keeps the digits of a small P0), then mapped back through (3.8)
/// when truncated. When P0(Ek) = 1 (Ek beyond the toughest particle) it is the median at that
/// size, E50 (= Em50 without truncation). When P0(Ek) = 0 it returns Ek (the limit P0 -> 0).
KOKKOS_INLINE_FUNCTION double broken_median_fracture_energy(const TavaresParameters& p, double ek, double d) {
  const double p0 = fracture_energy_cdf(p, ek, d);
  if (!(p0 > 0.0)) return ek;
  const double e_star = median_fracture_energy(p, d) * math::exp(p.sigma * normal_quantile(0.5 * p0));
  return inverse_truncated_energy_transform(e_star, p.e_max);
}

/// \brief t10 (percent) of the particles of size d (m) broken by one impact at Ek (J/kg), UFRJ
/// form (3.23): A [1 - exp(-b' Ek / E50b)].
KOKKOS_INLINE_FUNCTION double ufrj_t10(const TavaresParameters& p, double ek, double d) {
  const double e50b = broken_median_fracture_energy(p, ek, d);
  if (!(e50b > 0.0)) return primary_t10(p);  // Ek <= 0: the limit Ek / E50b -> 1
  return discrete_t10(p, ek / e50b);
}

/// \brief t_n (percent) for the k-th ratio n = tn_ratio(k), eq. (3.26): 100 I_{t10/100}(alpha_n, beta_n).
/// \p p is the parameters of any model with a progeny description (members alpha[kNumTn] and
/// beta[kNumTn]: TavaresParameters, AbT10Parameters).
template <class ProgenyParameters>
KOKKOS_INLINE_FUNCTION double tn_from_t10(const ProgenyParameters& p, int k, double t10) {
  return 100.0 * incomplete_beta(p.alpha[k], p.beta[k], t10 / 100.0);
}

/// \brief The cumulative size distribution (percent passing) of the primary progeny of one
/// parent, at the 9 sizes d/n (n = 1, 1.2, 1.5, 2, 4, 10, 25, 50, 75) with the interpolation of the
/// file comment.
struct ProgenyDistribution {
  static constexpr int kNumPoints = 9;
  double size[kNumPoints] = {};     ///< m, decreasing: d, d/1.2, ..., d/75
  double passing[kNumPoints] = {};  ///< percent, non-increasing: 100, t1.2, ..., t75
  double tail_exponent = 1.0;       ///< exponent m of the power law below size[8]

  /// \brief Percent of the progeny mass finer than \p s (m).
  KOKKOS_INLINE_FUNCTION double cumulative_passing(double s) const {
    if (s >= size[0]) return passing[0];
    if (!(s > 0.0)) return 0.0;
    for (int k = 0; k + 1 < kNumPoints; ++k) {
      if (s >= size[k + 1]) {
        const double w = math::log(s / size[k + 1]) / math::log(size[k] / size[k + 1]);
        return passing[k + 1] + w * (passing[k] - passing[k + 1]);
      }
    }
    return passing[kNumPoints - 1] * math::pow(s / size[kNumPoints - 1], tail_exponent);
  }
};

/// \brief The size ratio n of the k-th point of a ProgenyDistribution (k = 0..8: 1, 1.2, 1.5, 2, 4, 10, 25, 50, 75).
KOKKOS_INLINE_FUNCTION constexpr double progeny_size_ratio(int k) {
  return k == 0 ? 1.0 : k <= 4 ? tn_ratio(k - 1) : k == 5 ? 10.0 : tn_ratio(k - 2);
}

/// \brief The progeny distribution of a parent of size d (m) broken with fineness t10 (percent):
/// t_n from (3.26), (d/10, t10) included, running minimum enforced, tail exponent set. \p p: as
/// for tn_from_t10 (any model's parameters with alpha and beta).
template <class ProgenyParameters>
KOKKOS_INLINE_FUNCTION ProgenyDistribution make_progeny_distribution(const ProgenyParameters& p, double d,
                                                                     double t10) {
  ProgenyDistribution dist;
  t10 = math::min(math::max(t10, 0.0), 100.0);
  for (int k = 0; k < ProgenyDistribution::kNumPoints; ++k) {
    dist.size[k] = d / progeny_size_ratio(k);
    double v = k == 0 ? 100.0 : k == 5 ? t10 : tn_from_t10(p, k <= 4 ? k - 1 : k - 2, t10);
    dist.passing[k] = k == 0 ? v : math::min(v, dist.passing[k - 1]);
  }
  constexpr int last = ProgenyDistribution::kNumPoints - 1;
  double m = kMinProgenyTailExponent;
  if (dist.passing[last] > 0.0 && dist.passing[last - 1] > 0.0)
    m = math::max(m, math::log(dist.passing[last - 1] / dist.passing[last]) /
                         math::log(dist.size[last - 1] / dist.size[last]));
  dist.tail_exponent = m;
  return dist;
}

/// \brief A progeny distribution cut at a minimum size x and renormalized to 100% above it:
/// P_x(s) = 100 (P(s) - P(x)) / (100 - P(x)) for s >= x, 0 below. Used for the primary progeny
/// above r_b d, and for progeny above the minimum global size.
struct TruncatedProgenyDistribution {
  ProgenyDistribution full;   ///< the untruncated distribution
  double min_size = 0;        ///< x, m
  double passing_at_min = 0;  ///< P(x), percent

  /// \brief Percent of the (renormalized) progeny mass finer than \p s (m).
  KOKKOS_INLINE_FUNCTION double cumulative_passing(double s) const {
    if (s < min_size) return 0.0;
    const double rest = 100.0 - passing_at_min;
    if (!(rest > 0.0)) return 100.0;  // x at or above the parent's size: nothing above x
    return math::min(100.0, 100.0 * (full.cumulative_passing(s) - passing_at_min) / rest);
  }
};

/// \brief \p dist truncated at \p min_size (m) and renormalized, see TruncatedProgenyDistribution.
KOKKOS_INLINE_FUNCTION TruncatedProgenyDistribution truncate_progeny(const ProgenyDistribution& dist,
                                                                     double min_size) {
  TruncatedProgenyDistribution t;
  t.full = dist;
  t.min_size = min_size;
  t.passing_at_min = dist.cumulative_passing(min_size);
  return t;
}

}  // namespace oredem::breakage

#pragma once
/// \file
/// \brief The regularized incomplete beta function I_x(a, b), callable on host and device, for
/// the t_n(t10) relation (3.26) of shared/spec/BREAKAGE_MODEL.md.
///
/// Method (Numerical Recipes, sec. 6.4): for x < (a+1)/(a+b+2),
///     I_x(a, b) = x^a (1-x)^b / (a B(a, b)) * CF(x; a, b),
/// with the continued fraction CF evaluated by the modified Lentz algorithm, and the prefactor
/// from lgamma (ln B = lgamma(a) + lgamma(b) - lgamma(a+b)) and log1p; otherwise the symmetry
/// I_x(a, b) = 1 - I_{1-x}(b, a). Tested to 1e-10 (absolute) against mpmath over the (alpha,
/// beta) of the four ores (alpha 0.08-2, beta 0.2-14) and x in [0, 1].

#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief Maximum terms of the incomplete-beta continued fraction (it needs O(sqrt(max(a,b)))).
inline constexpr int kIncompleteBetaMaxTerms = 500;

namespace detail {

/// \brief The continued fraction of I_x(a, b) by modified Lentz (converges fast for x < (a+1)/(a+b+2)).
KOKKOS_INLINE_FUNCTION double incomplete_beta_cf(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (math::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kIncompleteBetaMaxTerms; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));  // even step
    d = 1.0 + aa * d;
    if (math::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (math::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));  // odd step
    d = 1.0 + aa * d;
    if (math::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (math::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (math::fabs(del - 1.0) < eps) break;
  }
  return h;
}

/// \brief x^a (1-x)^b / B(a, b) through logarithms (0 < x < 1).
KOKKOS_INLINE_FUNCTION double incomplete_beta_prefactor(double a, double b, double x) {
  return math::exp(math::lgamma(a + b) - math::lgamma(a) - math::lgamma(b) + a * math::log(x) +
                   b * math::log1p(-x));
}

}  // namespace detail

/// \brief I_x(a, b), the regularized incomplete beta function, for a, b > 0; 0 for x <= 0, 1 for
/// x >= 1.
KOKKOS_INLINE_FUNCTION double incomplete_beta(double a, double b, double x) {
  if (!(x > 0.0)) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = detail::incomplete_beta_prefactor(a, b, x);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * detail::incomplete_beta_cf(a, b, x) / a;
  return 1.0 - front * detail::incomplete_beta_cf(b, a, 1.0 - x) / b;
}

}  // namespace oredem::breakage

#pragma once
/// \file
/// \brief The inverse of the standard normal CDF and erfinv, in double precision, callable on host
/// and device (no std:: math: the shim core/Math.hpp only).
///
/// Method: P. J. Acklam's rational approximation (relative error below 1.2e-9) as the initial
/// guess, then two Halley steps on Phi(x) - p with Phi from erfc, written in relative form,
///     u = (Phi(x)/p - 1) * sqrt(2 pi) * exp(ln p + x^2/2),   x <- x - u / (1 + x u / 2),
/// so that it neither overflows nor loses digits in the far lower tail (p down to the smallest
/// subnormal double). The upper half is computed as -quantile(1 - p), which is exact for p >= 1/2.

#include <limits>

#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief +infinity as a compile-time constant usable in device code (a constexpr scalar).
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

namespace detail {

/// \brief Lower-half quantile (0 < p <= 1/2): Acklam's guess and two Halley refinements.
KOKKOS_INLINE_FUNCTION double lower_normal_quantile(double p) {
  constexpr double a0 = -3.969683028665376e+01, a1 = 2.209460984245205e+02, a2 = -2.759285104469687e+02,
                   a3 = 1.383577518672690e+02, a4 = -3.066479806614716e+01, a5 = 2.506628277459239e+00;
  constexpr double b0 = -5.447609879822406e+01, b1 = 1.615858368580409e+02, b2 = -1.556989798598866e+02,
                   b3 = 6.680131188771972e+01, b4 = -1.328068155288572e+01;
  constexpr double c0 = -7.784894002430293e-03, c1 = -3.223964580411365e-01, c2 = -2.400758277161838e+00,
                   c3 = -2.549732539343734e+00, c4 = 4.374664141464968e+00, c5 = 2.938163982698783e+00;
  constexpr double d0 = 7.784695709041462e-03, d1 = 3.224671290700398e-01, d2 = 2.445134137142996e+00,
                   d3 = 3.754408661907416e+00;
  constexpr double p_low = 0.02425;
  constexpr double sqrt_2pi = 2.50662827463100050241576528481104525;
  constexpr double inv_sqrt2 = 0.707106781186547524400844362104849039;

  double x;
  if (p < p_low) {
    const double q = math::sqrt(-2.0 * math::log(p));
    x = (((((c0 * q + c1) * q + c2) * q + c3) * q + c4) * q + c5) / ((((d0 * q + d1) * q + d2) * q + d3) * q + 1.0);
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a0 * r + a1) * r + a2) * r + a3) * r + a4) * r + a5) * q /
        (((((b0 * r + b1) * r + b2) * r + b3) * r + b4) * r + 1.0);
  }
  const double log_p = math::log(p);
  for (int it = 0; it < 2; ++it) {
    const double cdf = 0.5 * math::erfc(-x * inv_sqrt2);
    const double u = (cdf / p - 1.0) * sqrt_2pi * math::exp(log_p + 0.5 * x * x);
    x = x - u / (1.0 + 0.5 * x * u);
  }
  return x;
}

}  // namespace detail

/// \brief The standard normal quantile Phi^-1(p): -inf for p <= 0, +inf for p >= 1.
KOKKOS_INLINE_FUNCTION double normal_quantile(double p) {
  if (!(p > 0.0)) return -kInfinity;
  if (p >= 1.0) return kInfinity;
  if (p == 0.5) return 0.0;
  if (p < 0.5) return detail::lower_normal_quantile(p);
  return -detail::lower_normal_quantile(1.0 - p);
}

/// \brief The inverse error function erfinv(y) = Phi^-1((1 + y)/2) / sqrt(2), y in (-1, 1) (named
/// inverse_erf: CUDA declares a global ::erfinv that `using namespace` would make ambiguous).
/// For y near -1 the argument (1 + y)/2 keeps all the digits y has, so the lower tail stays exact.
KOKKOS_INLINE_FUNCTION double inverse_erf(double y) {
  constexpr double inv_sqrt2 = 0.707106781186547524400844362104849039;
  if (y < 0.0) return normal_quantile(0.5 * (1.0 + y)) * inv_sqrt2;
  return -normal_quantile(0.5 * (1.0 - y)) * inv_sqrt2;
}

}  // namespace oredem::breakage

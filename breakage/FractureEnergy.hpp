#pragma once
/// \file
/// \brief The distribution of the specific fracture energy of a particle of size d, eqs.
/// (3.7)-(3.9) of shared/spec/BREAKAGE_MODEL.md: an upper-truncated log-normal. Median, CDF,
/// inverse CDF and samplers, all callable on host and device.
///
/// With truncation (e_max > 0) the log-normal is that of E* = Emax E / (Emax - E), so E lies in
/// (0, Emax); e_max = 0 means no truncation (E* = E).

#include <cstdint>

#include "breakage/NormalQuantile.hpp"
#include "breakage/Parameters.hpp"
#include "core/Math.hpp"

namespace oredem::breakage {

/// \brief Em50(d) = Einf [1 + (d0/d)^phi], the median of E* at size d (m), J/kg, eq. (3.9).
KOKKOS_INLINE_FUNCTION double median_fracture_energy(const TavaresParameters& p, double d) {
  return p.e_inf * (1.0 + math::pow(p.d0 / d, p.phi));
}

/// \brief E* = Emax E / (Emax - E), eq. (3.8); E itself without truncation. Needs 0 <= E < Emax.
KOKKOS_INLINE_FUNCTION double truncated_energy_transform(double e, double e_max) {
  return e_max > 0.0 ? e_max * e / (e_max - e) : e;
}

/// \brief The inverse of (3.8): E = E* Emax / (Emax + E*); E* without truncation.
KOKKOS_INLINE_FUNCTION double inverse_truncated_energy_transform(double e_star, double e_max) {
  return e_max > 0.0 ? e_star * e_max / (e_max + e_star) : e_star;
}

/// \brief P0(E, d), the fraction of particles of size d (m) whose fracture energy is at most E
/// (J/kg), eq. (3.7). 0 for E <= 0; 1 for E >= Emax when truncated. Computed with erfc, so the
/// lower tail keeps its relative accuracy.
KOKKOS_INLINE_FUNCTION double fracture_energy_cdf(const TavaresParameters& p, double e, double d) {
  if (!(e > 0.0)) return 0.0;
  if (p.e_max > 0.0 && e >= p.e_max) return 1.0;
  constexpr double inv_sqrt2 = 0.707106781186547524400844362104849039;
  const double z = math::log(truncated_energy_transform(e, p.e_max) / median_fracture_energy(p, d)) / p.sigma;
  return 0.5 * math::erfc(-z * inv_sqrt2);
}

/// \brief The fracture energy E (J/kg) with P0(E, d) = u, for u in (0, 1): E* = Em50 exp(sigma
/// Phi^-1(u)), then E = E* Emax / (Emax + E*) when truncated. u <= 0 gives 0; u >= 1 gives Emax
/// (or +inf without truncation).
KOKKOS_INLINE_FUNCTION double fracture_energy_quantile(const TavaresParameters& p, double u, double d) {
  if (!(u > 0.0)) return 0.0;
  if (u >= 1.0) return p.e_max > 0.0 ? p.e_max : kInfinity;
  const double e_star = median_fracture_energy(p, d) * math::exp(p.sigma * normal_quantile(u));
  return inverse_truncated_energy_transform(e_star, p.e_max);
}

/// \brief A uniform double in the open interval (0, 1) from a Kokkos random generator state
/// (Random_XorShift64/1024 `drand()` gives [0, 1); zeros are redrawn).
template <class Generator>
KOKKOS_INLINE_FUNCTION double open_uniform(Generator& gen) {
  double u = gen.drand();
  while (!(u > 0.0)) u = gen.drand();
  return u;
}

/// \brief A uniform double in (0, 1) that depends only on (seed, index): SplitMix64 of the pair,
/// top 53 bits, offset by half a step. Lets a parallel loop draw reproducibly whatever thread or
/// order runs it.
KOKKOS_INLINE_FUNCTION double counter_uniform(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  z = (z + 0x9E3779B97F4A7C15ull) * 0xBF58476D1CE4E5B9ull;  // second round mixes seed and index
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

/// \brief Draws the fracture energy of a particle of size d (m) by inverting the CDF at a
/// uniform taken from a Kokkos random generator state (host or device).
template <class Generator>
KOKKOS_INLINE_FUNCTION double sample_fracture_energy(const TavaresParameters& p, double d, Generator& gen) {
  return fracture_energy_quantile(p, open_uniform(gen), d);
}

}  // namespace oredem::breakage

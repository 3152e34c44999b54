#pragma once
/// \file
/// \brief Host draws from a seeded std::mt19937_64 that give the same numbers on every standard
/// library: a uniform number and a uniform random orientation. Everything that turns a seed into
/// particles (scene builders, feed streams) draws through these, so a seed means the same
/// particles wherever it is used.

#include <cmath>
#include <random>

#include "core/Vec3.hpp"

namespace oredem {

/// \brief Uniform in [0, 1) from 53 random bits (the same on every standard library, unlike
/// std::uniform_real_distribution).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// \brief A uniformly distributed rotation (Shoemake's method): three draws of uniform01.
inline Quat random_rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1), t2 = 2 * M_PI * u2, t3 = 2 * M_PI * u3;
  return normalized(Quat{b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)});
}

}  // namespace oredem

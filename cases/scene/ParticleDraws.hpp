#pragma once
/// \file
/// \brief What the scene builders draw for each particle from a seeded std::mt19937_64: a uniform
/// number, a uniform random orientation, and the size class of a size range. The case-file scene
/// (CaseScene.hpp) and the verification cases (cases/verification/driver/) draw the same way, so
/// a seed means the same particles in both.

#include <algorithm>
#include <cmath>
#include <random>

#include "core/Vec3.hpp"

namespace oredem::scene {

/// \brief Uniform in [0, 1) from 53 random bits (the same on every standard library, unlike
/// std::uniform_real_distribution).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// \brief A uniformly distributed rotation (Shoemake's method): three draws of uniform01.
inline Quat random_rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1), t2 = 2 * M_PI * u2, t3 = 2 * M_PI * u3;
  return normalized(Quat{b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3)});
}

/// \brief Number of size classes a size range is binned into (at most; fewer for fewer particles).
constexpr int kMaxSizeClasses = 64;

/// \brief The size classes of \p count particles of sieve sizes uniform in [size_min, size_max]:
/// min(64, count) classes of equal width, each particle in one drawn uniformly, at the class's
/// central size (one class, at size_min, when size_max is not above size_min). One stored shape
/// per class keeps the shape store small.
class SizeClasses {
 public:
  SizeClasses(double size_min, double size_max, long long count)
      : min_(size_min), max_(size_max),
        count_(size_max > size_min ? static_cast<int>(std::min<long long>(kMaxSizeClasses, count)) : 1) {}

  int count() const { return count_; }
  /// \brief The central sieve size of class \p k, m.
  double size(int k) const { return max_ > min_ ? min_ + (k + 0.5) * (max_ - min_) / count_ : min_; }
  /// \brief A class drawn uniformly (one draw of uniform01).
  int draw(std::mt19937_64& rng) const { return std::min(count_ - 1, static_cast<int>(uniform01(rng) * count_)); }

 private:
  double min_, max_;
  int count_;
};

}  // namespace oredem::scene

#pragma once
/// \file
/// \brief What the scene builders draw for each particle from a seeded std::mt19937_64: a uniform
/// number and a uniform random orientation (core/RandomDraws.hpp), and the size class of a size
/// range. The case-file scene
/// (CaseScene.hpp) and the verification cases (cases/verification/driver/) draw the same way, so
/// a seed means the same particles in both.

#include <algorithm>
#include <cmath>
#include <random>

#include "core/RandomDraws.hpp"
#include "core/Vec3.hpp"

namespace oredem::scene {

// The draws every scene shares with the inlets (core/RandomDraws.hpp).
using oredem::random_rotation;
using oredem::uniform01;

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

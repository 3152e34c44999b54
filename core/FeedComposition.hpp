#pragma once
/// \file
/// \brief What an inlet feeds: a size distribution by mass, an ore blend by mass and a shape mix
/// by number, and a seeded stream that draws one particle description after another from them.
///
/// Sizes are sieve sizes (core/SieveSize.hpp), in m. A particle of sieve size s, of a material of
/// density rho and of a shape whose volume is k s^3 weighs rho k s^3. A feed's size distribution
/// is a distribution of *mass*, so sizes are drawn from the number density
///
///     n(s) proportional to m(s) / s^3,
///
/// where m(s) is the mass density the distribution gives; drawing sizes straight from m would
/// overfeed coarse particles by mass. Because the material and the shape are drawn independently
/// of the size (every material shares the size distribution and the shape mix), the mass of the
/// drawn particles follows the size distribution for any blend and mix.
///
/// Every constructor checks its input and throws std::invalid_argument whose message names the
/// row or entry (0-based) and what is wrong with it, so that a reader of case files can prefix
/// "file:line: key: ".

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace oredem {

/// \brief One row of a sieve analysis: the mass percentage passing a sieve.
struct PassingRow {
  double size = 0;     ///< sieve size, m
  double passing = 0;  ///< cumulative mass percentage passing, in [0, 100]
};

/// \brief A size class: the mass fraction of the feed between two sieve sizes.
struct SizeClass {
  double lower = 0, upper = 0;  ///< sieve sizes, m, lower < upper
  double mass_fraction = 0;
};

/// \brief A feed size distribution by mass, piecewise between sieve sizes.
///
/// Within each piece the cumulative mass passing is linear in log(size): sieve series are
/// geometric and analyses are read on a log size axis, so this is how a table is usually
/// interpolated. It makes the mass density of a piece proportional to 1/s and its number density
/// proportional to s^-4, so the number distribution is integrated and inverted in closed form
/// (no quadrature). A size class is one such piece (mass uniform in log size within the class).
class FeedSizeDistribution {
 public:
  /// \brief From a sieve analysis. Sizes must be positive and increase strictly; passing must lie
  /// in [0, 100] and never decrease; the last row must pass 100 % (within 1e-7 %, taken as 100).
  /// The first row must pass 0 %: it is the smallest size in the feed. A table whose smallest
  /// sieve passes some mass says nothing about how that mass is spread below it, and inventing a
  /// lower end would put particles of made-up sizes into the feed, so such a table is refused and
  /// the message asks for a row at the feed's smallest size with 0 %. At least two rows.
  static FeedSizeDistribution from_passing_table(const std::vector<PassingRow>& rows);

  /// \brief From size classes in increasing order that do not overlap (gaps between classes
  /// carry no mass). Each needs 0 < lower < upper and a non-negative mass fraction; the
  /// fractions must sum to 1 within 1e-9. At least one class.
  static FeedSizeDistribution from_size_classes(const std::vector<SizeClass>& classes);

  /// \brief The smallest and the largest size a drawn particle can have, m.
  double min_size() const { return pieces_.front().lower; }
  double max_size() const { return pieces_.back().upper; }

  /// \brief Mass fraction of the feed finer than \p size (the interpolated table), in [0, 1].
  double mass_passing(double size) const;
  /// \brief Number fraction of the particles finer than \p size, in [0, 1].
  double number_passing(double size) const;
  /// \brief The mean of s^3 over the number distribution, m3 (a particle's mean mass over rho k).
  double mean_cubed_size() const { return mean_cubed_size_; }

  /// \brief The size at number fraction \p u in [0, 1): the inverse of number_passing.
  double size_at_number_fraction(double u) const;
  /// \brief A size drawn from the number distribution (one draw of uniform01).
  double draw(std::mt19937_64& rng) const;

  /// \brief The pieces (lower and upper size, mass fraction), for fingerprints and messages.
  const std::vector<SizeClass>& pieces() const { return pieces_; }

 private:
  explicit FeedSizeDistribution(std::vector<SizeClass> pieces);
  /// The last piece that starts below \p size (min_size() < size < max_size()).
  std::size_t piece_at(double size) const;

  std::vector<SizeClass> pieces_;        // in increasing order, not overlapping
  std::vector<double> mass_below_;       // mass fraction below each piece's lower size
  std::vector<double> number_below_;     // number fraction below each piece, and 1 at the end
  std::vector<double> shrink_;           // 1 - (lower / upper)^3 of each piece
  double mean_cubed_size_ = 0;
};

/// \brief One material of an ore blend.
struct BlendComponent {
  std::string name;         ///< for messages
  int material = 0;         ///< the caller's material index, handed back by FeedStream::next
  double density = 0;       ///< kg/m3, > 0
  double mass_fraction = 0; ///< of the feed's mass
};

/// \brief One shape of a shape mix.
struct FeedShape {
  std::string name;              ///< for messages
  int shape = 0;                 ///< the caller's shape index, handed back by FeedStream::next
  double volume_per_size3 = 0;   ///< volume / sieve size^3 (pi/6 for a sphere), > 0
  /// Number fraction: the probability that a particle has this shape, the meaning a lattice
  /// generator's `shape: [{name, fraction}]` has (io/CaseFile.hpp). Shapes of a mix differ in
  /// volume at equal sieve size, so their mass fractions are fraction * volume_per_size3,
  /// normalized, and not the fractions themselves.
  double fraction = 0;
};

/// \brief A feed: size distribution, ore blend and shape mix, checked and ready to draw from.
class FeedComposition {
 public:
  /// \brief Checks the blend and the mix: at least one entry each, finite non-negative fractions
  /// summing to 1 within 1e-9, positive finite densities and volumes.
  FeedComposition(FeedSizeDistribution sizes, std::vector<BlendComponent> blend, std::vector<FeedShape> shapes);

  const FeedSizeDistribution& sizes() const { return sizes_; }
  const std::vector<BlendComponent>& blend() const { return blend_; }
  const std::vector<FeedShape>& shapes() const { return shapes_; }

  /// \brief Probability that a particle is of blend entry \p k: mass_fraction / density,
  /// normalized. A particle of a denser material weighs more, so fewer of them carry the same
  /// mass. This gives the blend's mass fractions exactly in expectation because every material
  /// shares the size distribution and the shape mix (the mean mass of a particle is then density
  /// times one common factor).
  double material_probability(int k) const;
  /// \brief Expected mass of one particle, kg: the feed rate in kg/s over it is the particle rate.
  double mean_particle_mass() const { return mean_particle_mass_; }

  /// \brief A blend entry drawn by material_probability (one draw of uniform01).
  int draw_blend_entry(std::mt19937_64& rng) const;
  /// \brief A shape-mix entry drawn by its number fraction (one draw of uniform01).
  int draw_shape_entry(std::mt19937_64& rng) const;

  /// \brief A hash of every number that changes the draws, so that a saved stream is not
  /// restored into a different feed.
  std::uint64_t fingerprint() const { return fingerprint_; }

 private:
  FeedSizeDistribution sizes_;
  std::vector<BlendComponent> blend_;
  std::vector<FeedShape> shapes_;
  std::vector<double> blend_cumulative_, shape_cumulative_;  // cumulative probabilities, last positive = 1
  double mean_particle_mass_ = 0;
  std::uint64_t fingerprint_ = 0;
};

/// \brief One particle drawn from a feed.
struct FeedParticle {
  double size = 0;   ///< sieve size, m
  int material = 0;  ///< BlendComponent::material of the drawn entry
  int shape = 0;     ///< FeedShape::shape of the drawn entry
  Quat orientation;  ///< uniformly random
  double mass = 0;   ///< density * volume_per_size3 * size^3, kg
};

/// \brief A reproducible sequence of feed particles: the same composition and seed give the
/// same particles, and a saved state continues bit-identically after a restart.
class FeedStream {
 public:
  FeedStream(FeedComposition composition, std::uint64_t seed);

  /// \brief The next particle. Draws in a fixed order: size, blend entry, shape, orientation
  /// (six draws of uniform01).
  FeedParticle next();

  /// \brief Particles drawn so far, and their total mass in kg (summed in drawing order).
  long long count() const { return count_; }
  double mass() const { return mass_; }

  const FeedComposition& composition() const { return composition_; }

  /// \brief The state (generator, count, mass, the composition's fingerprint) as text.
  std::string save_state() const;
  /// \brief Continues from a saved state; throws std::invalid_argument when \p state is not one
  /// or was saved from a stream of another composition.
  void restore_state(const std::string& state);

 private:
  FeedComposition composition_;
  std::mt19937_64 rng_;
  long long count_ = 0;
  double mass_ = 0;
};

}  // namespace oredem

#include "core/FeedComposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/RandomDraws.hpp"

namespace oredem {

namespace {

/// Ten significant digits: enough to show why a sum is off by more than 1e-9.
std::string num(double x) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(10);
  s << x;
  return s.str();
}

std::invalid_argument error(const std::string& what) { return std::invalid_argument(what); }

/// "blend entry 2 (granulite)" or "blend entry 2" when the entry has no name.
std::string entry(const char* kind, std::size_t i, const std::string& name) {
  return std::string(kind) + " " + std::to_string(i) + (name.empty() ? "" : " (" + name + ")");
}

/// Finite and at least zero (false for NaN).
bool non_negative(double x) { return x >= 0 && std::isfinite(x); }
bool positive(double x) { return x > 0 && std::isfinite(x); }

constexpr double kFractionTolerance = 1e-9;

/// Cumulative probabilities of weights \p w (not all zero), normalized; from the last positive
/// weight on they are exactly 1, so that a uniform u in [0, 1) always lands on a positive one.
std::vector<double> cumulative_probabilities(const std::vector<double>& w) {
  double total = 0;
  for (double x : w) total += x;
  std::vector<double> c(w.size());
  double run = 0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    run += w[i];
    c[i] = run / total;
    if (w[i] > 0) last_positive = i;
  }
  for (std::size_t i = last_positive; i < w.size(); ++i) c[i] = 1;
  return c;
}

/// The first entry whose cumulative probability is above \p u (entries of probability zero
/// are never chosen).
int choose(const std::vector<double>& cumulative, double u) {
  const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
  return static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(), cumulative.size() - 1));
}

/// FNV-1a over 64-bit words.
struct Fingerprint {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  void add(std::uint64_t word) {
    for (int b = 0; b < 8; ++b) {
      h ^= (word >> (8 * b)) & 0xff;
      h *= 0x100000001b3ULL;
    }
  }
  void add(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    add(bits);
  }
  void add(int i) { add(static_cast<std::uint64_t>(static_cast<std::int64_t>(i))); }
};

}  // namespace

// ---------------------------------------------------------------- FeedSizeDistribution

FeedSizeDistribution FeedSizeDistribution::from_passing_table(const std::vector<PassingRow>& rows) {
  const std::size_t n = rows.size();
  if (n < 2)
    throw error("a sieve table needs at least two rows (the smallest size at 0 %, the largest at 100 %), got " +
                std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::string row = "row " + std::to_string(i) + ": ";
    const PassingRow& r = rows[i];
    if (!positive(r.size)) throw error(row + "sieve size " + num(r.size) + " m must be positive and finite");
    if (i > 0 && !(r.size > rows[i - 1].size))
      throw error(row + "sieve size " + num(r.size) + " m is not above row " + std::to_string(i - 1) + "'s " +
                  num(rows[i - 1].size) + " m (sizes must increase strictly)");
    if (!(r.passing >= 0 && r.passing <= 100))
      throw error(row + "passing " + num(r.passing) + " % is not in [0, 100]");
    if (i > 0 && r.passing < rows[i - 1].passing)
      throw error(row + "passing " + num(r.passing) + " % is below row " + std::to_string(i - 1) + "'s " +
                  num(rows[i - 1].passing) + " % (cumulative passing cannot decrease)");
  }
  if (rows[0].passing > 0)
    throw error("row 0: the smallest sieve passes " + num(rows[0].passing) +
                " %, but the table must start at 0 % passing: add a row at the feed's smallest size with 0 %");
  if (!(std::fabs(rows[n - 1].passing - 100) <= 100 * kFractionTolerance))
    throw error("row " + std::to_string(n - 1) + " (the last): passing " + num(rows[n - 1].passing) +
                " %, but the largest size must pass 100 %");
  std::vector<SizeClass> pieces;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double upper_passing = i + 2 == n ? 100.0 : rows[i + 1].passing;
    pieces.push_back({rows[i].size, rows[i + 1].size, (upper_passing - rows[i].passing) / 100});
  }
  // Rows of 0 % before the first mass and of 100 % after the last add nothing: drop them so that
  // min_size and max_size are the sizes the feed really has.
  while (pieces.front().mass_fraction == 0) pieces.erase(pieces.begin());
  while (pieces.back().mass_fraction == 0) pieces.pop_back();
  return FeedSizeDistribution(std::move(pieces));
}

FeedSizeDistribution FeedSizeDistribution::from_size_classes(const std::vector<SizeClass>& classes) {
  if (classes.empty()) throw error("no size classes: a feed needs at least one");
  double sum = 0;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const std::string cls = "size class " + std::to_string(i) + ": ";
    const SizeClass& c = classes[i];
    if (!positive(c.lower)) throw error(cls + "lower bound " + num(c.lower) + " m must be positive and finite");
    if (!(c.upper > c.lower) || !std::isfinite(c.upper))
      throw error(cls + "upper bound " + num(c.upper) + " m is not above the lower bound " + num(c.lower) + " m");
    if (i > 0 && c.lower < classes[i - 1].upper)
      throw error(cls + "lower bound " + num(c.lower) + " m is below the upper bound " + num(classes[i - 1].upper) +
                  " m of class " + std::to_string(i - 1) + " (classes must be in increasing order and not overlap)");
    if (!non_negative(c.mass_fraction))
      throw error(cls + "mass fraction " + num(c.mass_fraction) + " must be a non-negative number");
    sum += c.mass_fraction;
  }
  if (!(std::fabs(sum - 1) <= kFractionTolerance))
    throw error("the mass fractions of size classes 0-" + std::to_string(classes.size() - 1) + " sum to " + num(sum) +
                ", not 1");
  std::vector<SizeClass> pieces(classes);
  while (pieces.front().mass_fraction == 0) pieces.erase(pieces.begin());
  while (pieces.back().mass_fraction == 0) pieces.pop_back();
  return FeedSizeDistribution(std::move(pieces));
}

FeedSizeDistribution::FeedSizeDistribution(std::vector<SizeClass> pieces) : pieces_(std::move(pieces)) {
  // A piece [a, b] of mass f has mass density f / (s ln(b/a)), so its number density is
  // proportional to f s^-4 / ln(b/a), of integral f (a^-3 - b^-3) / (3 ln(b/a))
  // = f (1 - (a/b)^3) / (3 a^3 ln(b/a)); its mass integral (of s^3 times that) is f.
  const std::size_t n = pieces_.size();
  std::vector<double> number(n);
  double mass_total = 0;
  shrink_.resize(n);
  mass_below_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const SizeClass& p = pieces_[k];
    const double log_ratio = std::log(p.upper / p.lower);
    shrink_[k] = -std::expm1(-3 * log_ratio);  // 1 - (a/b)^3 without cancellation for narrow pieces
    number[k] = p.mass_fraction * shrink_[k] / (3 * log_ratio * p.lower * p.lower * p.lower);
    mass_below_[k] = mass_total;
    mass_total += p.mass_fraction;
  }
  double number_total = 0;
  for (double x : number) number_total += x;
  mean_cubed_size_ = mass_total / number_total;
  const std::vector<double> cumulative = cumulative_probabilities(number);
  number_below_.assign(1, 0.0);
  number_below_.insert(number_below_.end(), cumulative.begin(), cumulative.end());
}

std::size_t FeedSizeDistribution::piece_at(double size) const {
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), size,
                                   [](double s, const SizeClass& p) { return s < p.lower; });
  return static_cast<std::size_t>(it - pieces_.begin()) - 1;
}

double FeedSizeDistribution::mass_passing(double size) const {
  if (!(size > min_size())) return 0;
  if (size >= max_size()) return 1;
  const std::size_t k = piece_at(size);
  const SizeClass& p = pieces_[k];
  if (size >= p.upper) return mass_below_[k] + p.mass_fraction;  // in a gap after piece k
  return mass_below_[k] + p.mass_fraction * std::log(size / p.lower) / std::log(p.upper / p.lower);
}

double FeedSizeDistribution::number_passing(double size) const {
  if (!(size > min_size())) return 0;
  if (size >= max_size()) return 1;
  const std::size_t k = piece_at(size);
  const SizeClass& p = pieces_[k];
  const double in_piece = number_below_[k + 1] - number_below_[k];
  if (size >= p.upper) return number_below_[k + 1];
  const double r = p.lower / size;
  return number_below_[k] + in_piece * (1 - r * r * r) / shrink_[k];
}

double FeedSizeDistribution::size_at_number_fraction(double u) const {
  u = std::min(std::max(u, 0.0), std::nextafter(1.0, 0.0));
  // number_below_[k + 1] is the number fraction up to the end of piece k; the first above u
  // is u's piece (pieces without mass are never chosen: their two bounds are equal).
  const auto it = std::upper_bound(number_below_.begin() + 1, number_below_.end(), u);
  const std::size_t k =
      std::min(static_cast<std::size_t>(it - number_below_.begin()) - 1, pieces_.size() - 1);
  const SizeClass& p = pieces_[k];
  const double v = std::min(1.0, std::max(0.0, (u - number_below_[k]) / (number_below_[k + 1] - number_below_[k])));
  // Within the piece the number fraction below s is (1 - (a/s)^3) / (1 - (a/b)^3).
  return std::min(p.upper, p.lower / std::cbrt(1 - v * shrink_[k]));
}

double FeedSizeDistribution::draw(std::mt19937_64& rng) const { return size_at_number_fraction(uniform01(rng)); }

// ---------------------------------------------------------------- FeedComposition

FeedComposition::FeedComposition(FeedSizeDistribution sizes, std::vector<BlendComponent> blend,
                                 std::vector<FeedShape> shapes)
    : sizes_(std::move(sizes)), blend_(std::move(blend)), shapes_(std::move(shapes)) {
  if (blend_.empty()) throw error("the blend is empty: it needs at least one material");
  double sum = 0;
  for (std::size_t i = 0; i < blend_.size(); ++i) {
    const BlendComponent& b = blend_[i];
    const std::string who = entry("blend entry", i, b.name) + ": ";
    if (!non_negative(b.mass_fraction))
      throw error(who + "mass fraction " + num(b.mass_fraction) + " must be a non-negative number");
    if (!positive(b.density)) throw error(who + "density " + num(b.density) + " kg/m3 must be positive and finite");
    sum += b.mass_fraction;
  }
  if (!(std::fabs(sum - 1) <= kFractionTolerance))
    throw error("the mass fractions of blend entries 0-" + std::to_string(blend_.size() - 1) + " sum to " + num(sum) +
                ", not 1");

  if (shapes_.empty()) throw error("the shape mix is empty: it needs at least one shape");
  sum = 0;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const FeedShape& s = shapes_[i];
    const std::string who = entry("shape-mix entry", i, s.name) + ": ";
    if (!non_negative(s.fraction)) throw error(who + "fraction " + num(s.fraction) + " must be a non-negative number");
    if (!positive(s.volume_per_size3))
      throw error(who + "volume per cubed sieve size " + num(s.volume_per_size3) + " must be positive and finite");
    sum += s.fraction;
  }
  if (!(std::fabs(sum - 1) <= kFractionTolerance))
    throw error("the fractions of shape-mix entries 0-" + std::to_string(shapes_.size() - 1) + " sum to " + num(sum) +
                ", not 1");

  std::vector<double> per_particle;  // mass fraction / density: proportional to the number of particles
  for (const BlendComponent& b : blend_) per_particle.push_back(b.mass_fraction / b.density);
  blend_cumulative_ = cumulative_probabilities(per_particle);
  std::vector<double> shape_fractions;
  for (const FeedShape& s : shapes_) shape_fractions.push_back(s.fraction);
  shape_cumulative_ = cumulative_probabilities(shape_fractions);

  // Material, shape and size are independent, so the mean mass is a product of three means.
  double mean_density = 0, mean_volume = 0, number = 0;
  for (std::size_t i = 0; i < blend_.size(); ++i) {
    mean_density += per_particle[i] * blend_[i].density;
    number += per_particle[i];
  }
  mean_density /= number;
  double shape_total = 0;
  for (const FeedShape& s : shapes_) {
    mean_volume += s.fraction * s.volume_per_size3;
    shape_total += s.fraction;
  }
  mean_volume /= shape_total;
  mean_particle_mass_ = mean_density * mean_volume * sizes_.mean_cubed_size();

  Fingerprint f;
  for (const SizeClass& p : sizes_.pieces()) {
    f.add(p.lower);
    f.add(p.upper);
    f.add(p.mass_fraction);
  }
  for (const BlendComponent& b : blend_) {
    f.add(b.material);
    f.add(b.density);
    f.add(b.mass_fraction);
  }
  for (const FeedShape& s : shapes_) {
    f.add(s.shape);
    f.add(s.volume_per_size3);
    f.add(s.fraction);
  }
  fingerprint_ = f.h;
}

double FeedComposition::material_probability(int k) const {
  const double below = k > 0 ? blend_cumulative_[k - 1] : 0.0;
  return blend_cumulative_[k] - below;
}

int FeedComposition::draw_blend_entry(std::mt19937_64& rng) const { return choose(blend_cumulative_, uniform01(rng)); }

int FeedComposition::draw_shape_entry(std::mt19937_64& rng) const { return choose(shape_cumulative_, uniform01(rng)); }

// ---------------------------------------------------------------- FeedStream

FeedStream::FeedStream(FeedComposition composition, std::uint64_t seed)
    : composition_(std::move(composition)), rng_(seed) {}

FeedParticle FeedStream::next() {
  FeedParticle p;
  p.size = composition_.sizes().draw(rng_);
  const BlendComponent& b = composition_.blend()[composition_.draw_blend_entry(rng_)];
  const FeedShape& s = composition_.shapes()[composition_.draw_shape_entry(rng_)];
  p.orientation = random_rotation(rng_);
  p.material = b.material;
  p.shape = s.shape;
  p.mass = b.density * s.volume_per_size3 * p.size * p.size * p.size;
  ++count_;
  mass_ += p.mass;
  return p;
}

namespace {
constexpr const char* kStateTag = "oredem_feed_stream_v1";
}

std::string FeedStream::save_state() const {
  std::uint64_t mass_bits;
  std::memcpy(&mass_bits, &mass_, sizeof mass_bits);
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << kStateTag << ' ' << std::hex << composition_.fingerprint() << ' ' << mass_bits << std::dec << ' ' << count_
    << ' ' << rng_;
  return s.str();
}

void FeedStream::restore_state(const std::string& state) {
  std::istringstream s(state);
  s.imbue(std::locale::classic());
  std::string tag;
  std::uint64_t fingerprint = 0, mass_bits = 0;
  long long count = 0;
  std::mt19937_64 rng;
  s >> tag;
  if (tag != kStateTag) throw error("feed stream state: not a saved feed stream (it does not start with " +
                                    std::string(kStateTag) + ")");
  s >> std::hex >> fingerprint >> mass_bits >> std::dec >> count >> rng;
  if (s.fail() || count < 0) throw error("feed stream state: truncated or malformed");
  s >> std::ws;
  if (!s.eof()) throw error("feed stream state: unexpected text after the generator state");
  if (fingerprint != composition_.fingerprint())
    throw error("feed stream state: saved from a stream of another feed composition");
  std::memcpy(&mass_, &mass_bits, sizeof mass_);
  count_ = count;
  rng_ = rng;
}

}  // namespace oredem

// Feed composition: sizes drawn so that their mass follows the table (Kolmogorov-Smirnov on the
// mass-weighted sample, and a count-drawn sample that must fail it), the number distribution
// against quadrature, blend mass fractions and shape counts within statistical bands, the
// messages of invalid input, and reproducible, restartable streams.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/FeedComposition.hpp"
#include "core/RandomDraws.hpp"

using namespace oredem;

namespace oredem_test_feed_composition {

constexpr double mm = 1e-3;

/// The message of the std::invalid_argument that \p f throws, or a note that it threw none.
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument thrown)";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// A table over a decade of sizes, 2-20 mm.
std::vector<PassingRow> decade_table() {
  return {{2 * mm, 0}, {4 * mm, 15}, {8 * mm, 45}, {12.5 * mm, 75}, {20 * mm, 100}};
}

struct KsResult {
  double distance = 0;  ///< sup |weighted empirical CDF - cdf|
  double n_eff = 0;     ///< (sum w)^2 / sum w^2
  double critical() const { return 1.628 / std::sqrt(n_eff); }  // 99 % level
};

/// Kolmogorov-Smirnov distance of the sample (value, weight) from a continuous cdf.
KsResult weighted_ks(std::vector<std::pair<double, double>> sample, const std::function<double(double)>& cdf) {
  std::sort(sample.begin(), sample.end());
  double total = 0, total2 = 0;
  for (const auto& [x, w] : sample) {
    total += w;
    total2 += w * w;
  }
  KsResult r;
  r.n_eff = total * total / total2;
  double below = 0;
  for (const auto& [x, w] : sample) {
    const double F = cdf(x);
    r.distance = std::max(r.distance, std::fabs(below / total - F));
    below += w;
    r.distance = std::max(r.distance, std::fabs(below / total - F));
  }
  return r;
}

/// The size at mass fraction u by bisection in log size: what a naive sampler that reads the
/// table as a number distribution would feed.
double size_at_mass_fraction(const FeedSizeDistribution& d, double u) {
  double lo = std::log(d.min_size()), hi = std::log(d.max_size());
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (d.mass_passing(std::exp(mid)) < u ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

/// n draws of the distribution (weighted by s^3, i.e. by mass at one density and shape).
std::vector<std::pair<double, double>> mass_weighted_draws(const FeedSizeDistribution& d, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::pair<double, double>> sample;
  for (int i = 0; i < n; ++i) {
    const double s = d.draw(rng);
    sample.push_back({s, s * s * s});
  }
  return sample;
}

FeedComposition single_feed(FeedSizeDistribution sizes) {
  return FeedComposition(std::move(sizes), {{"ore", 0, 2700, 1}}, {{"sphere", 0, M_PI / 6, 1}});
}

bool same(const FeedParticle& a, const FeedParticle& b) {
  return std::memcmp(&a.size, &b.size, sizeof(double)) == 0 && a.material == b.material && a.shape == b.shape &&
         std::memcmp(&a.orientation, &b.orientation, sizeof(Quat)) == 0 &&
         std::memcmp(&a.mass, &b.mass, sizeof(double)) == 0;
}

}  // namespace oredem_test_feed_composition

using namespace oredem_test_feed_composition;

TEST_CASE("a sieve table is interpolated linearly in log size", "[core][feed]") {
  const auto rows = decade_table();
  const FeedSizeDistribution d = FeedSizeDistribution::from_passing_table(rows);
  CHECK(d.min_size() == 2 * mm);
  CHECK(d.max_size() == 20 * mm);
  for (const PassingRow& r : rows) CHECK(d.mass_passing(r.size) == Approx(r.passing / 100).margin(1e-15));
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    const double geometric_mid = std::sqrt(rows[i].size * rows[i + 1].size);
    CHECK(d.mass_passing(geometric_mid) == Approx((rows[i].passing + rows[i + 1].passing) / 200).epsilon(1e-12));
  }
  CHECK(d.mass_passing(1 * mm) == 0);
  CHECK(d.mass_passing(30 * mm) == 1);
  CHECK(d.number_passing(2 * mm) == 0);
  CHECK(d.number_passing(20 * mm) == 1);
}

TEST_CASE("the number distribution is the mass density over size cubed", "[core][feed]") {
  // Independent of the closed form: integrate dF / s^3 by the midpoint rule in log size.
  const FeedSizeDistribution d = FeedSizeDistribution::from_passing_table(decade_table());
  const int steps = 200000;
  const double a = std::log(d.min_size()), b = std::log(d.max_size()), h = (b - a) / steps;
  std::vector<double> cumulative(steps + 1, 0.0);
  double mass_check = 0;
  for (int j = 0; j < steps; ++j) {
    const double s0 = std::exp(a + j * h), s1 = std::exp(a + (j + 1) * h), sm = std::exp(a + (j + 0.5) * h);
    const double dF = d.mass_passing(s1) - d.mass_passing(s0);
    cumulative[j + 1] = cumulative[j] + dF / (sm * sm * sm);
    mass_check += dF;
  }
  CHECK(mass_check == Approx(1).epsilon(1e-12));
  CHECK(d.mean_cubed_size() == Approx(1 / cumulative[steps]).epsilon(1e-7));
  for (int j = steps / 20; j < steps; j += steps / 20) {
    const double s = std::exp(a + j * h);
    CHECK(d.number_passing(s) == Approx(cumulative[j] / cumulative[steps]).margin(1e-7));
    // size_at_number_fraction inverts number_passing.
    CHECK(d.size_at_number_fraction(d.number_passing(s)) == Approx(s).epsilon(1e-12));
  }
  // Three particles in four are in the finest 15 % of the mass.
  CHECK(d.number_passing(4 * mm) > 0.75);
}

TEST_CASE("drawn sizes follow a sieve table by mass (Kolmogorov-Smirnov, 99 %)", "[core][feed]") {
  const FeedSizeDistribution d = FeedSizeDistribution::from_passing_table(decade_table());
  const auto mass_cdf = [&](double s) { return d.mass_passing(s); };
  const int n = 20000;

  // With weights that grow with size the n_eff critical value is only approximate: over 1000
  // seeds a correct sampler exceeds it for about 7 % of them with this table (2 % with the size
  // classes below). The seed is fixed, and the unweighted test against number_passing after it
  // is at an exact 99 % level (number_passing itself is checked against quadrature above).
  const KsResult weighted = weighted_ks(mass_weighted_draws(d, n, 12345), mass_cdf);
  INFO("D = " << weighted.distance << ", n_eff = " << weighted.n_eff << ", critical " << weighted.critical());
  CHECK(weighted.n_eff > 500);  // the band is narrow enough to mean something
  CHECK(weighted.distance < weighted.critical());

  // The same sizes by count follow the number distribution.
  std::vector<std::pair<double, double>> by_count = mass_weighted_draws(d, n, 12345);
  for (auto& p : by_count) p.second = 1;
  const KsResult counted = weighted_ks(by_count, [&](double s) { return d.number_passing(s); });
  CHECK(counted.n_eff == Approx(n));
  CHECK(counted.distance < counted.critical());
}

TEST_CASE("sizes drawn by count from the table fail the mass-weighted test", "[core][feed]") {
  // A naive sampler reads the table as a number distribution: its sample follows the table by
  // count (the unweighted test passes) but carries far too much coarse mass.
  const FeedSizeDistribution d = FeedSizeDistribution::from_passing_table(decade_table());
  const auto mass_cdf = [&](double s) { return d.mass_passing(s); };
  std::mt19937_64 rng(12345);
  std::vector<std::pair<double, double>> naive, naive_by_count;
  for (int i = 0; i < 20000; ++i) {
    const double s = size_at_mass_fraction(d, uniform01(rng));
    naive.push_back({s, s * s * s});
    naive_by_count.push_back({s, 1});
  }
  const KsResult by_count = weighted_ks(naive_by_count, mass_cdf);
  CHECK(by_count.distance < by_count.critical());
  const KsResult weighted = weighted_ks(naive, mass_cdf);
  INFO("D = " << weighted.distance << ", n_eff = " << weighted.n_eff << ", critical " << weighted.critical());
  CHECK(weighted.distance > weighted.critical());
}

TEST_CASE("drawn sizes follow size classes by mass, gaps carry none", "[core][feed]") {
  // The hammer-mill single-particle class and the crusher feed, with a gap between them.
  const FeedSizeDistribution d = FeedSizeDistribution::from_size_classes(
      {{4.75 * mm, 6.3 * mm, 0.3}, {16 * mm, 19 * mm, 0.25}, {19 * mm, 22.4 * mm, 0.45}});
  CHECK(d.mass_passing(10 * mm) == Approx(0.3).epsilon(1e-15));
  CHECK(d.mass_passing(19 * mm) == Approx(0.55).epsilon(1e-15));
  const auto sample = mass_weighted_draws(d, 20000, 777);
  int in_gap = 0;
  for (const auto& p : sample) in_gap += p.first > 6.3 * mm && p.first < 16 * mm ? 1 : 0;
  CHECK(in_gap == 0);
  const KsResult r = weighted_ks(sample, [&](double s) { return d.mass_passing(s); });
  INFO("D = " << r.distance << ", n_eff = " << r.n_eff << ", critical " << r.critical());
  CHECK(r.n_eff > 1500);
  CHECK(r.distance < r.critical());

  // Classes that equal a table's rows draw the same sizes.
  const FeedSizeDistribution table = FeedSizeDistribution::from_passing_table(
      {{1 * mm, 0}, {2 * mm, 20}, {5 * mm, 70}, {10 * mm, 100}});
  const FeedSizeDistribution classes =
      FeedSizeDistribution::from_size_classes({{1 * mm, 2 * mm, 0.2}, {2 * mm, 5 * mm, 0.5}, {5 * mm, 10 * mm, 0.3}});
  std::mt19937_64 r1(5), r2(5);
  for (int i = 0; i < 100; ++i) CHECK(table.draw(r1) == classes.draw(r2));
}

TEST_CASE("rows of 0 % and 100 % at the ends are not part of the feed", "[core][feed]") {
  const FeedSizeDistribution d = FeedSizeDistribution::from_passing_table(
      {{1 * mm, 0}, {2 * mm, 0}, {4 * mm, 50}, {8 * mm, 100}, {16 * mm, 100}});
  CHECK(d.min_size() == 2 * mm);
  CHECK(d.max_size() == 8 * mm);
}

TEST_CASE("blend mass fractions and shape counts match the feed", "[core][feed]") {
  const FeedSizeDistribution sizes =
      FeedSizeDistribution::from_size_classes({{16 * mm, 19 * mm, 0.4}, {19 * mm, 22.4 * mm, 0.6}});
  const std::vector<BlendComponent> blend{
      {"copper", 3, 2800, 0.3}, {"unused", 5, 3000, 0}, {"dense", 7, 4500, 0.7}};
  const std::vector<FeedShape> shapes{
      {"flat", 10, 0.2, 0.5}, {"never", 11, 0.4, 0}, {"cubic", 12, 0.3, 0.3}, {"sphere", 13, M_PI / 6, 0.2}};
  const FeedComposition feed(sizes, blend, shapes);
  const double p_copper = (0.3 / 2800) / (0.3 / 2800 + 0.7 / 4500);
  CHECK(feed.material_probability(0) == Approx(p_copper).epsilon(1e-14));
  CHECK(feed.material_probability(1) == 0);
  CHECK(feed.material_probability(2) == Approx(1 - p_copper).epsilon(1e-14));

  FeedStream stream(feed, 2024);
  const int n = 20000;
  std::vector<FeedParticle> drawn;
  double total = 0;
  for (int i = 0; i < n; ++i) {
    drawn.push_back(stream.next());
    total += drawn.back().mass;
  }
  CHECK(stream.count() == n);
  CHECK(stream.mass() == total);  // same summation order, so exactly equal

  // Mass fraction of a material: R = sum m I / sum m. Its standard error by the delta method for
  // a ratio of sums is sqrt(sum (m (I - R))^2) / sum m; a band of 4 standard errors fails a
  // correct sampler about once in 16000 seeds, and the seed is fixed.
  const auto mass_fraction_band = [&](int material, double& R, double& se) {
    double in = 0;
    for (const FeedParticle& p : drawn) in += p.material == material ? p.mass : 0;
    R = in / total;
    double var = 0;
    for (const FeedParticle& p : drawn) {
      const double d = p.mass * ((p.material == material ? 1 : 0) - R);
      var += d * d;
    }
    se = std::sqrt(var) / total;
  };
  double R = 0, se = 0;
  mass_fraction_band(3, R, se);
  INFO("copper mass fraction " << R << " +- " << se);
  CHECK(std::fabs(R - 0.3) < 4 * se);
  CHECK(se < 0.005);
  // Drawing materials by their mass fractions (ignoring density) would give, in expectation,
  // 0.3 * 2800 / (0.3 * 2800 + 0.7 * 4500) by mass: far outside the band.
  CHECK(std::fabs(0.3 * 2800 / (0.3 * 2800 + 0.7 * 4500) - 0.3) > 8 * se);

  // Counts: binomial, 4 standard deviations.
  const auto count_band = [&](auto field, int value, double p) {
    int k = 0;
    for (const FeedParticle& q : drawn) k += field(q) == value ? 1 : 0;
    INFO("value " << value << ": " << k << " of " << n << ", p = " << p);
    CHECK(std::fabs(k - n * p) <= 4 * std::sqrt(n * p * (1 - p)));
    if (p == 0) CHECK(k == 0);
  };
  const auto material = [](const FeedParticle& q) { return q.material; };
  const auto shape = [](const FeedParticle& q) { return q.shape; };
  count_band(material, 3, p_copper);
  count_band(material, 5, 0);
  count_band(material, 7, 1 - p_copper);
  for (const FeedShape& s : shapes) count_band(shape, s.shape, s.fraction);

  // Masses are density * volume * size^3 of the drawn entries; their mean is the expected one.
  double sum = 0, sum2 = 0;
  int wrong_mass = 0;
  for (const FeedParticle& p : drawn) {
    const double rho = p.material == 3 ? 2800 : 4500;
    double k = 0;
    for (const FeedShape& s : shapes) k = s.shape == p.shape ? s.volume_per_size3 : k;
    wrong_mass += p.mass == rho * k * p.size * p.size * p.size ? 0 : 1;
    sum += p.mass;
    sum2 += p.mass * p.mass;
  }
  CHECK(wrong_mass == 0);
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::fabs(mean - feed.mean_particle_mass()) < 4 * sd / std::sqrt(n));
}

TEST_CASE("invalid sieve tables name the row", "[core][feed]") {
  const auto table = [](std::vector<PassingRow> rows) {
    return message_of([&] { FeedSizeDistribution::from_passing_table(rows); });
  };
  std::string m = table({{2 * mm, 0}, {4 * mm, 10}, {4 * mm, 50}, {8 * mm, 100}});
  CHECK(contains(m, "row 2:"));
  CHECK(contains(m, "increase strictly"));
  m = table({{2 * mm, 0}, {4 * mm, 30}, {8 * mm, 20}, {16 * mm, 100}});
  CHECK(contains(m, "row 2:"));
  CHECK(contains(m, "cannot decrease"));
  m = table({{2 * mm, 0}, {4 * mm, 30}, {8 * mm, 90}});
  CHECK(contains(m, "row 2 (the last)"));
  CHECK(contains(m, "100 %"));
  m = table({{2 * mm, 5}, {4 * mm, 30}, {8 * mm, 100}});
  CHECK(contains(m, "row 0:"));
  CHECK(contains(m, "0 %"));
  m = table({{2 * mm, 0}, {4 * mm, 120}, {8 * mm, 100}});
  CHECK(contains(m, "row 1:"));
  CHECK(contains(m, "[0, 100]"));
  m = table({{2 * mm, 0}, {-4 * mm, 50}, {8 * mm, 100}});
  CHECK(contains(m, "row 1:"));
  CHECK(contains(m, "positive"));
  m = table({{2 * mm, 0}, {4 * mm, std::nan("")}, {8 * mm, 100}});
  CHECK(contains(m, "row 1:"));
  CHECK(contains(table({{2 * mm, 100}}), "at least two rows"));
  CHECK(contains(table({}), "at least two rows"));
  // The last row within 1e-7 % of 100 is taken as 100.
  CHECK(contains(table({{2 * mm, 0}, {4 * mm, 100 - 5e-8}}), "no std::invalid_argument"));
}

TEST_CASE("invalid size classes name the class", "[core][feed]") {
  const auto classes = [](std::vector<SizeClass> c) {
    return message_of([&] { FeedSizeDistribution::from_size_classes(c); });
  };
  std::string m = classes({{1 * mm, 3 * mm, 0.5}, {2 * mm, 4 * mm, 0.5}});
  CHECK(contains(m, "size class 1:"));
  CHECK(contains(m, "overlap"));
  m = classes({{3 * mm, 3 * mm, 1}});
  CHECK(contains(m, "size class 0:"));
  m = classes({{1 * mm, 2 * mm, 0.5}, {2 * mm, 4 * mm, -0.1}, {4 * mm, 8 * mm, 0.6}});
  CHECK(contains(m, "size class 1:"));
  CHECK(contains(m, "non-negative"));
  m = classes({{1 * mm, 2 * mm, 0.5}, {2 * mm, 4 * mm, 0.4}});
  CHECK(contains(m, "size classes 0-1 sum to 0.9"));
  CHECK(contains(classes({}), "no size classes"));
  CHECK(contains(classes({{1 * mm, 2 * mm, 0.5}, {2 * mm, 4 * mm, 0.5 + 5e-10}}), "no std::invalid_argument"));
  CHECK(contains(classes({{1 * mm, 2 * mm, 0.5}, {2 * mm, 4 * mm, 0.5 + 2e-9}}), "sum to"));
}

TEST_CASE("invalid blends and shape mixes name the entry", "[core][feed]") {
  const FeedSizeDistribution sizes = FeedSizeDistribution::from_size_classes({{16 * mm, 22.4 * mm, 1}});
  const std::vector<FeedShape> sphere{{"sphere", 0, M_PI / 6, 1}};
  const std::vector<BlendComponent> ore{{"ore", 0, 2700, 1}};
  const auto feed = [&](std::vector<BlendComponent> b, std::vector<FeedShape> s) {
    return message_of([&] { const FeedComposition f(sizes, b, s); });
  };
  std::string m = feed({{"copper", 0, 2800, 0.5}, {"granulite", 1, 2700, 0.4}}, sphere);
  CHECK(contains(m, "blend entries 0-1 sum to 0.9"));
  m = feed({{"copper", 0, 2800, 1.1}, {"granulite", 1, 2700, -0.1}}, sphere);
  CHECK(contains(m, "blend entry 1 (granulite):"));
  CHECK(contains(m, "non-negative"));
  m = feed({{"copper", 0, 0, 1}}, sphere);
  CHECK(contains(m, "blend entry 0 (copper):"));
  CHECK(contains(m, "density"));
  CHECK(contains(feed({}, sphere), "blend is empty"));

  m = feed(ore, {{"a", 0, 0.3, 0.7}, {"b", 1, 0.3, 0.2}});
  CHECK(contains(m, "shape-mix entries 0-1 sum to 0.9"));
  m = feed(ore, {{"a", 0, 0.3, 1.5}, {"", 1, 0.3, -0.5}});
  CHECK(contains(m, "shape-mix entry 1:"));
  m = feed(ore, {{"a", 0, 0.3, 0.5}, {"b", 1, 0, 0.5}});
  CHECK(contains(m, "shape-mix entry 1 (b):"));
  CHECK(contains(m, "volume"));
  CHECK(contains(feed(ore, {}), "shape mix is empty"));
  CHECK(contains(feed(ore, sphere), "no std::invalid_argument"));
}

TEST_CASE("a feed stream is reproducible from its seed and from a saved state", "[core][feed]") {
  const FeedComposition feed(FeedSizeDistribution::from_passing_table(decade_table()),
                             {{"copper", 0, 2800, 0.4}, {"limestone", 1, 2650, 0.6}},
                             {{"a", 0, 0.25, 0.6}, {"b", 1, 0.35, 0.4}});
  FeedStream a(feed, 99), b(feed, 99), c(feed, 100);
  bool all_same = true, any_differs = false;
  for (int i = 0; i < 1000; ++i) {
    const FeedParticle pa = a.next(), pb = b.next(), pc = c.next();
    all_same = all_same && same(pa, pb);
    any_differs = any_differs || !same(pa, pc);
  }
  CHECK(all_same);
  CHECK(any_differs);

  // Save after k draws, restore into a stream of another seed: it continues bit-identically.
  FeedStream original(feed, 7);
  for (int i = 0; i < 137; ++i) original.next();
  const std::string state = original.save_state();
  FeedStream restored(feed, 12345);
  restored.next();
  restored.restore_state(state);
  CHECK(restored.count() == 137);
  CHECK(restored.mass() == original.mass());
  bool continues = true;
  for (int i = 0; i < 500; ++i) continues = continues && same(original.next(), restored.next());
  CHECK(continues);
  CHECK(restored.mass() == original.mass());
  CHECK(restored.count() == original.count());

  // A state is refused by a stream of another composition, and garbage is refused.
  const FeedComposition other(FeedSizeDistribution::from_passing_table(decade_table()),
                              {{"copper", 0, 2800, 0.5}, {"limestone", 1, 2650, 0.5}},
                              {{"a", 0, 0.25, 0.6}, {"b", 1, 0.35, 0.4}});
  FeedStream wrong(other, 7);
  CHECK(contains(message_of([&] { wrong.restore_state(state); }), "another feed composition"));
  CHECK(wrong.count() == 0);
  CHECK(contains(message_of([&] { wrong.restore_state("nonsense"); }), "feed stream state"));
  CHECK(contains(message_of([&] { wrong.restore_state(state.substr(0, state.size() / 2)); }), "feed stream state"));
  CHECK(contains(message_of([&] { wrong.restore_state(state + " 42"); }), "feed stream state"));
}

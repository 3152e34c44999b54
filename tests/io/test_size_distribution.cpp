// Size distributions: exact percent passing on hand-made records (whole system, materials,
// (material, group), size == aperture passes), mass totals, the root-2 series, brute force against
// percent_passing, the CSV files read back, every error path, and the PNG when matplotlib is there.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "io/SizeDistribution.hpp"
#include "tests/io/test_output_hdf5.hpp"

using namespace oredem::io;
using oredem_test_io::TempDir;

namespace oredem_test_size_distribution {

constexpr double mm = 1e-3;

const std::vector<std::string> kMaterials = {"ore", "slag", "steel"};
const std::vector<std::string> kGroups = {"feed", "media"};

/// Twenty kilograms in five records; sieves 1, 2, 4 mm. r1 sits on the 1 mm sieve, r3 on the top
/// one (both pass them), r4 is above the top sieve; steel has no records.
std::vector<SizeRecord> hand_made() {
  return {
      {1.0, 0.5 * mm, 0, 0},  // ore/feed
      {2.0, 1.0 * mm, 0, 1},  // ore/media, size == aperture
      {3.0, 1.5 * mm, 1, 0},  // slag/feed
      {4.0, 4.0 * mm, 0, 0},  // ore/feed, size == top aperture
      {10.0, 5.0 * mm, 1, 1}, // slag/media, above the top sieve
  };
}

const std::vector<double> kSieves = {1 * mm, 2 * mm, 4 * mm};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string l; std::getline(in, l);) rows.push_back(split(l));
  return rows;
}

double cell(const std::string& s) { return s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(s); }

bool matplotlib_available() {
  const char* py = std::getenv("OREDEM_PYTHON");
  const std::string python = (py && *py) ? py : (std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
  return std::system((python + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0;
}

}  // namespace oredem_test_size_distribution

using namespace oredem_test_size_distribution;

TEST_CASE("size distribution: exact percent passing per column, size == aperture passes", "[io][size_distribution]") {
  const SizeDistribution d = size_distribution(hand_made(), kMaterials, kGroups, kSieves);
  REQUIRE(d.sieves == kSieves);
  std::vector<std::string> names;
  for (const SizeColumn& c : d.columns) names.push_back(c.name);
  // steel has no records, so no column; pairs material-major.
  CHECK(names == std::vector<std::string>{"all", "ore", "slag", "ore/feed", "ore/media", "slag/feed", "slag/media"});

  const auto passing = [&d](const std::string& name) {
    const SizeColumn* c = d.find(name);
    REQUIRE(c != nullptr);
    return c->passing;
  };
  CHECK(passing("all") == std::vector<double>{15, 30, 50});
  CHECK(passing("ore")[0] == Approx(300.0 / 7).epsilon(1e-14));
  CHECK(passing("ore")[1] == Approx(300.0 / 7).epsilon(1e-14));
  CHECK(passing("ore")[2] == 100);  // exact: everything passes the top sieve
  CHECK(passing("slag")[0] == 0);
  CHECK(passing("slag")[1] == Approx(300.0 / 13).epsilon(1e-14));
  CHECK(passing("slag")[2] == Approx(300.0 / 13).epsilon(1e-14));
  CHECK(passing("ore/feed") == std::vector<double>{20, 20, 100});
  CHECK(passing("ore/media") == std::vector<double>{100, 100, 100});  // its one record has size == 1 mm
  CHECK(passing("slag/feed") == std::vector<double>{0, 100, 100});
  CHECK(passing("slag/media") == std::vector<double>{0, 0, 0});
  CHECK(d.find("steel") == nullptr);

  // Just below the aperture the boundary record no longer passes.
  const SizeDistribution below = size_distribution(hand_made(), kMaterials, kGroups, {std::nextafter(1 * mm, 0.0)});
  CHECK(below.find("all")->passing[0] == 5);
  CHECK(below.find("ore/media")->passing[0] == 0);
}

TEST_CASE("size distribution: mass totals, counts and column identities", "[io][size_distribution]") {
  const SizeDistribution d = size_distribution(hand_made(), kMaterials, kGroups, kSieves);
  const auto total = [&d](const std::string& n) { return d.find(n)->total_mass; };
  CHECK(total("all") == 20);  // the 5 mm record above the top sieve is counted
  CHECK(total("ore") == 7);
  CHECK(total("slag") == 13);
  CHECK(total("ore/feed") == 5);
  CHECK(total("ore/media") == 2);
  CHECK(total("slag/feed") == 3);
  CHECK(total("slag/media") == 10);
  CHECK(d.find("all")->count == 5);
  CHECK(d.find("ore")->count == 3);
  CHECK(d.find("slag/media")->count == 1);
  CHECK(d.find("all")->material == -1);
  CHECK(d.find("slag")->material == 1);
  CHECK(d.find("slag")->group == -1);
  CHECK(d.find("slag/media")->material == 1);
  CHECK(d.find("slag/media")->group == 1);

  // Without group names the groups are numbered.
  const SizeDistribution n = size_distribution(hand_made(), kMaterials, {}, kSieves);
  CHECK(n.find("ore/group1") != nullptr);
  CHECK(n.find("slag/group0")->total_mass == 3);
}

TEST_CASE("size distribution: percent_passing, filters and t_n", "[io][size_distribution]") {
  const auto r = hand_made();
  CHECK(percent_passing(r, 1 * mm) == 15);
  CHECK(percent_passing(r, std::nextafter(1 * mm, 0.0)) == 5);
  CHECK(percent_passing(r, 0.0) == 0);
  CHECK(percent_passing(r, 1.0) == 100);
  CHECK(percent_passing(r, 4 * mm, 0) == 100);
  CHECK(percent_passing(r, 1 * mm, 0, 1) == 100);
  CHECK(percent_passing(r, 2 * mm, 1, 0) == 100);
  CHECK(percent_passing(r, 2 * mm, 1) == Approx(300.0 / 13).epsilon(1e-14));
  CHECK(percent_passing(r, 2 * mm, [](const SizeRecord& s) { return s.mass >= 3; }) == Approx(300.0 / 17).epsilon(1e-14));
  CHECK(std::isnan(percent_passing({}, 1 * mm)));
  CHECK(std::isnan(percent_passing(r, 1 * mm, 2)));  // steel: no records
  // t10 of a 10 mm parent whose progeny is r: percent passing 1 mm.
  CHECK(t_value(r, 10 * mm, 10) == 15);
  CHECK(t_value(r, 3 * mm, 1.5) == 30);
  CHECK_THROWS_AS(t_value(r, 10 * mm, 0), std::invalid_argument);
  CHECK_THROWS_AS(t_value(r, -1, 10), std::invalid_argument);
}

TEST_CASE("size distribution: root-2 series anchored at 1 mm spans the data", "[io][size_distribution]") {
  const auto s = root2_sieve_series(0.6 * mm, 3 * mm);
  REQUIRE(s.size() == 7);
  CHECK(s[0] == 0.5 * mm);
  CHECK(s[1] == Approx(0.5 * std::sqrt(2.0) * mm).epsilon(1e-15));
  CHECK(s[2] == 1 * mm);
  CHECK(s[3] == Approx(std::sqrt(2.0) * mm).epsilon(1e-15));
  CHECK(s[4] == 2 * mm);
  CHECK(s[5] == Approx(2 * std::sqrt(2.0) * mm).epsilon(1e-15));
  CHECK(s[6] == 4 * mm);
  // A size on a sieve: the series starts one sieve below the smallest and ends on the largest.
  const auto t = root2_sieve_series(1 * mm, 2 * mm);
  REQUIRE(t.size() == 4);
  CHECK(t.front() == Approx(std::sqrt(0.5) * mm).epsilon(1e-15));
  CHECK(t.back() == 2 * mm);
  // Far from the anchor (30 um to 150 mm).
  const auto w = root2_sieve_series(30e-6, 0.15);
  CHECK(w.front() < 30e-6);
  CHECK(w.front() * std::sqrt(2.0) >= 30e-6 * (1 - 1e-15));
  CHECK(w.back() >= 0.15);
  CHECK(w.back() / std::sqrt(2.0) < 0.15);
  for (std::size_t i = 1; i < w.size(); ++i) CHECK(w[i] / w[i - 1] == Approx(std::sqrt(2.0)).epsilon(1e-14));

  // The default series: first sieve passes nothing, last passes everything.
  const auto r = hand_made();
  const SizeDistribution d = size_distribution(r, kMaterials, kGroups);
  CHECK(d.sieves == root2_sieve_series(0.5 * mm, 5 * mm));
  CHECK(d.sieves.front() == Approx(std::sqrt(0.125) * mm).epsilon(1e-15));
  CHECK(d.sieves.back() == Approx(4 * std::sqrt(2.0) * mm).epsilon(1e-15));
  CHECK(d.find("all")->passing.front() == 0);
  CHECK(d.find("all")->passing.back() == 100);
  CHECK(d.find("all")->passing[1] == 5);  // 0.5 mm sieve: r0 (0.5 mm) passes
  // No mass: one 1 mm sieve and NaN percentages.
  CHECK(default_sieve_series({}) == std::vector<double>{1 * mm});
  const SizeDistribution e = size_distribution({{0.0, 2 * mm, 0, 0}}, kMaterials, kGroups);
  CHECK(e.sieves == std::vector<double>{1 * mm});
  CHECK(e.find("all")->total_mass == 0);
  CHECK(std::isnan(e.find("ore")->passing[0]));
}

TEST_CASE("size distribution: every column equals percent_passing on its subset (brute force)", "[io][size_distribution]") {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> logsize(std::log(0.02 * mm), std::log(40 * mm)), mass(0, 1e-3);
  std::uniform_int_distribution<int> material(0, 1), group(0, 1);
  std::vector<SizeRecord> r;
  for (int i = 0; i < 2000; ++i) r.push_back({mass(rng), std::exp(logsize(rng)), material(rng), group(rng)});
  r.push_back({1e-4, 2 * mm, 0, 0});  // one on a sieve exactly
  const SizeDistribution d = size_distribution(r, kMaterials, kGroups);
  CHECK(d.columns.size() == 7);
  double sum_materials = 0;
  for (const SizeColumn& c : d.columns) {
    if (c.material >= 0 && c.group < 0) sum_materials += c.total_mass;
    for (std::size_t s = 0; s < d.sieves.size(); ++s) {
      const double expected = c.material < 0 ? percent_passing(r, d.sieves[s]) : percent_passing(r, d.sieves[s], c.material, c.group);
      CHECK(c.passing[s] == Approx(expected).epsilon(1e-12).margin(1e-12));
      if (s > 0) CHECK(c.passing[s] >= c.passing[s - 1]);
    }
    CHECK(c.passing.back() == 100);
  }
  CHECK(sum_materials == Approx(d.find("all")->total_mass).epsilon(1e-14));
}

TEST_CASE("size distribution: CSV and mass CSV written and read back", "[io][size_distribution]") {
  TempDir dir("size_distribution");
  const std::string path = dir / "psd.csv";
  CHECK(size_distribution_mass_path(path) == dir / "psd_mass.csv");
  std::vector<SizeRecord> r = hand_made();
  r.push_back({0.0, 1 * mm, 2, 0});  // steel: a column with no mass
  const SizeDistribution d = size_distribution(r, kMaterials, kGroups, {0.5 * mm, 1 * mm, std::sqrt(2.0) * mm, 2 * mm, 4 * mm});
  write_size_distribution_csv(path, d);

  const auto rows = read_csv(path);
  REQUIRE(rows.size() == 6);
  CHECK(rows[0] == std::vector<std::string>{"sieve_mm", "all", "ore", "slag", "steel", "ore/feed", "ore/media",
                                            "slag/feed", "slag/media", "steel/feed"});
  CHECK(rows[1][0] == "0.5");
  CHECK(rows[2][0] == "1");
  CHECK(cell(rows[3][0]) == Approx(std::sqrt(2.0)).epsilon(1e-11));
  CHECK(rows[5][0] == "4");
  for (std::size_t s = 0; s < d.sieves.size(); ++s) {
    REQUIRE(rows[s + 1].size() == rows[0].size());
    for (std::size_t c = 0; c < d.columns.size(); ++c) {
      const double v = cell(rows[s + 1][c + 1]);
      if (std::isnan(d.columns[c].passing[s]))
        CHECK(rows[s + 1][c + 1].empty());
      else
        CHECK(v == Approx(d.columns[c].passing[s]).epsilon(1e-11));
    }
  }
  CHECK(rows[2][1] == "15");  // all at 1 mm
  CHECK(rows[1][1] == "5");   // all at 0.5 mm: r0 on the sieve
  CHECK(rows[2][4].empty());  // steel has no mass
  CHECK(rows[5][3] == "23.0769230769");  // slag at 4 mm, 300/13 with 12 digits

  const auto mass = read_csv(dir / "psd_mass.csv");
  REQUIRE(mass.size() == 10);
  CHECK(mass[0] == std::vector<std::string>{"column", "total_mass_kg", "count"});
  CHECK(mass[1] == std::vector<std::string>{"all", "20", "6"});
  CHECK(mass[2] == std::vector<std::string>{"ore", "7", "3"});
  CHECK(mass[3] == std::vector<std::string>{"slag", "13", "2"});
  CHECK(mass[4] == std::vector<std::string>{"steel", "0", "1"});
  CHECK(mass[8] == std::vector<std::string>{"slag/media", "10", "1"});
  CHECK(mass[9] == std::vector<std::string>{"steel/feed", "0", "1"});

  CHECK_THROWS_AS(write_size_distribution_csv(dir / "no/such/folder/psd.csv", d), std::runtime_error);
}

TEST_CASE("size distribution: bad input is refused with std::invalid_argument", "[io][size_distribution]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto refused = [](std::vector<SizeRecord> r, const std::string& part) {
    try {
      size_distribution(r, kMaterials, kGroups, kSieves);
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(part) != std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(refused({{-1.0, 1 * mm, 0, 0}}, "record 0: mass"));
  CHECK(refused({{1.0, 1 * mm, 0, 0}, {nan, 1 * mm, 0, 0}}, "record 1: mass"));
  CHECK(refused({{inf, 1 * mm, 0, 0}}, "mass"));
  CHECK(refused({{1.0, -1 * mm, 0, 0}}, "record 0: size"));
  CHECK(refused({{1.0, nan, 0, 0}}, "size"));
  CHECK(refused({{1.0, inf, 0, 0}}, "size"));
  CHECK(refused({{1.0, 1 * mm, 3, 0}}, "unknown material index 3"));
  CHECK(refused({{1.0, 1 * mm, -1, 0}}, "unknown material index -1"));
  CHECK(refused({{1.0, 1 * mm, 0, 2}}, "unknown group index 2"));
  CHECK(refused({{1.0, 1 * mm, 0, -1}}, "negative group"));
  CHECK_THROWS_AS(size_distribution({{1.0, 1 * mm, 3, 0}}, kMaterials, kGroups), std::invalid_argument);  // default series too
  CHECK_THROWS_AS(size_distribution({{nan, 1 * mm, 0, 0}}, kMaterials, kGroups), std::invalid_argument);

  const auto sieves_refused = [](const std::vector<double>& s, const std::string& part) {
    try {
      size_distribution(hand_made(), kMaterials, kGroups, s);
    } catch (const std::invalid_argument& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(part) != std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(sieves_refused({}, "empty sieve series"));
  CHECK(sieves_refused({1 * mm, 1 * mm}, "strictly increasing"));
  CHECK(sieves_refused({2 * mm, 1 * mm}, "strictly increasing"));
  CHECK(sieves_refused({0.0, 1 * mm}, "positive"));
  CHECK(sieves_refused({1 * mm, nan}, "positive"));
  CHECK(sieves_refused({1 * mm, inf}, "positive"));

  CHECK_THROWS_AS(size_distribution(hand_made(), {"ore", "sl,ag"}, kGroups, kSieves), std::invalid_argument);
  CHECK_THROWS_AS(size_distribution(hand_made(), {"ore", ""}, kGroups, kSieves), std::invalid_argument);
  CHECK_THROWS_AS(size_distribution(hand_made(), {"ore"}, kGroups, kSieves), std::invalid_argument);  // slag unknown
  CHECK_THROWS_AS(size_distribution(hand_made(), kMaterials, {"feed", "me\"dia"}, kSieves), std::invalid_argument);

  CHECK_THROWS_AS(percent_passing(hand_made(), -1 * mm), std::invalid_argument);
  CHECK_THROWS_AS(percent_passing(hand_made(), nan), std::invalid_argument);
  CHECK_THROWS_AS(percent_passing({{-1.0, 1 * mm, 0, 0}}, 1 * mm), std::invalid_argument);
  CHECK_THROWS_AS(root2_sieve_series(0, 1 * mm), std::invalid_argument);
  CHECK_THROWS_AS(root2_sieve_series(2 * mm, 1 * mm), std::invalid_argument);
  CHECK_THROWS_AS(root2_sieve_series(1 * mm, inf), std::invalid_argument);
  CHECK_THROWS_AS(check_sieve_series({}), std::invalid_argument);
  CHECK_NOTHROW(check_sieve_series(kSieves));
}

TEST_CASE("size distribution: PNG plot (python3 + matplotlib)", "[io][size_distribution]") {
  // The script found is the one of this source tree (or of $OREDEM_DATA_DIR).
  if (!std::getenv("OREDEM_DATA_DIR"))
    CHECK(std::filesystem::equivalent(plot_psd_script(), std::string(OREDEM_SOURCE_DIR) + "/io/plot/plot_psd.py"));
  TempDir dir("size_distribution_png");
  const std::string csv = dir / "psd.csv", png = dir / "psd.png";
  write_size_distribution_csv(csv, size_distribution(hand_made(), kMaterials, kGroups));
  // A missing script is a warning and false, never an exception.
  CHECK_FALSE(plot_size_distribution(csv, dir / "none.png", "", dir / "no_such_script.py", true));
  CHECK_FALSE(std::filesystem::exists(dir / "none.png"));
  // scripts/setup installs python3-matplotlib: without it, plots are missing for every user.
  INFO("python3 with matplotlib not found: an install bug (scripts/setup installs python3-matplotlib)");
  REQUIRE(matplotlib_available());
  REQUIRE(plot_size_distribution(csv, png, "hand-made records", "", true));
  REQUIRE(std::filesystem::exists(png));
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  CHECK(std::string(magic + 1, 3) == "PNG");
  CHECK(std::filesystem::file_size(png) > 5000);
}

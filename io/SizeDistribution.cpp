#include "io/SizeDistribution.hpp"

#include "io/Plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

namespace oredem::io {

namespace {

constexpr double kAnchor = 1e-3;  // m: the root-2 series is anchored at 1 mm
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// 1 mm x 2^(k/2); even k exact powers of two of 1 mm.
double root2_aperture(int k) {
  const int j = (k >= 0) ? k / 2 : -((1 - k) / 2);  // floor(k / 2)
  const double base = (k - 2 * j == 1) ? kAnchor * std::sqrt(2.0) : kAnchor;
  return std::ldexp(base, j);
}

std::string record_error(std::size_t i, const std::string& what) {
  return "size distribution: record " + std::to_string(i) + ": " + what;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void check_name(const std::string& kind, const std::string& name) {
  if (name.empty() || name.find_first_of(",\"\n\r") != std::string::npos)
    throw std::invalid_argument("size distribution: invalid " + kind + " name '" + name +
                                "' (it must be non-empty, without comma, quote or line break)");
}

void check_aperture(double aperture) {
  if (!(aperture >= 0) || !std::isfinite(aperture))
    throw std::invalid_argument("size distribution: sieve aperture " + number(aperture) + " m must be finite and >= 0");
}

}  // namespace

const SizeColumn* SizeDistribution::find(const std::string& name) const {
  for (const SizeColumn& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<double> root2_sieve_series(double smallest, double largest) {
  if (!(smallest > 0) || !std::isfinite(smallest) || !(largest >= smallest) || !std::isfinite(largest))
    throw std::invalid_argument("size distribution: root-2 series needs 0 < smallest <= largest, finite (got " +
                                number(smallest) + " m and " + number(largest) + " m)");
  // Largest aperture strictly below `smallest`: start from a log estimate and correct it exactly.
  int lo = static_cast<int>(std::floor(2.0 * std::log2(smallest / kAnchor)));
  while (root2_aperture(lo) >= smallest) --lo;
  while (root2_aperture(lo + 1) < smallest) ++lo;
  // Smallest aperture >= `largest`.
  int hi = static_cast<int>(std::ceil(2.0 * std::log2(largest / kAnchor)));
  while (root2_aperture(hi) < largest) ++hi;
  while (root2_aperture(hi - 1) >= largest) --hi;
  std::vector<double> sieves;
  sieves.reserve(static_cast<std::size_t>(hi - lo + 1));
  for (int k = lo; k <= hi; ++k) sieves.push_back(root2_aperture(k));
  return sieves;
}

void check_size_records(const std::vector<SizeRecord>& records, int num_materials) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    const SizeRecord& r = records[i];
    if (!(r.mass >= 0) || !std::isfinite(r.mass))
      throw std::invalid_argument(record_error(i, "mass " + number(r.mass) + " kg must be finite and >= 0"));
    if (!(r.size >= 0) || !std::isfinite(r.size))
      throw std::invalid_argument(record_error(i, "size " + number(r.size) + " m must be finite and >= 0"));
    if (num_materials >= 0 && (r.material < 0 || r.material >= num_materials))
      throw std::invalid_argument(record_error(i, "unknown material index " + std::to_string(r.material) + " (there are " +
                                                      std::to_string(num_materials) + " materials)"));
    if (r.group < 0) throw std::invalid_argument(record_error(i, "negative group " + std::to_string(r.group)));
  }
}

void check_sieve_series(const std::vector<double>& sieves) {
  if (sieves.empty()) throw std::invalid_argument("size distribution: empty sieve series");
  for (std::size_t s = 0; s < sieves.size(); ++s) {
    if (!(sieves[s] > 0) || !std::isfinite(sieves[s]))
      throw std::invalid_argument("size distribution: sieve " + std::to_string(s) + " (" + number(sieves[s]) +
                                  " m) must be finite and positive");
    if (s > 0 && !(sieves[s] > sieves[s - 1]))
      throw std::invalid_argument("size distribution: sieves must be strictly increasing (sieve " + std::to_string(s) +
                                  ", " + number(sieves[s]) + " m, after " + number(sieves[s - 1]) + " m)");
  }
}

std::vector<double> default_sieve_series(const std::vector<SizeRecord>& records) {
  check_size_records(records);
  double smallest = std::numeric_limits<double>::infinity(), largest = 0;
  for (const SizeRecord& r : records) {
    if (!(r.mass > 0) || !(r.size > 0)) continue;
    smallest = std::min(smallest, r.size);
    largest = std::max(largest, r.size);
  }
  if (!(largest > 0)) return {kAnchor};
  return root2_sieve_series(smallest, largest);
}

SizeDistribution size_distribution(const std::vector<SizeRecord>& records, const std::vector<std::string>& material_names,
                                   const std::vector<std::string>& group_names) {
  check_size_records(records, static_cast<int>(material_names.size()));
  return size_distribution(records, material_names, group_names, default_sieve_series(records));
}

SizeDistribution size_distribution(const std::vector<SizeRecord>& records, const std::vector<std::string>& material_names,
                                   const std::vector<std::string>& group_names, const std::vector<double>& sieves) {
  check_sieve_series(sieves);
  check_size_records(records, static_cast<int>(material_names.size()));
  for (const std::string& m : material_names) check_name("material", m);
  for (const std::string& g : group_names) check_name("group", g);
  if (!group_names.empty())
    for (std::size_t i = 0; i < records.size(); ++i)
      if (records[i].group >= static_cast<int>(group_names.size()))
        throw std::invalid_argument(record_error(i, "unknown group index " + std::to_string(records[i].group) +
                                                        " (there are " + std::to_string(group_names.size()) + " groups)"));

  // Columns: "all", the materials present, the (material, group) pairs present.
  const int num_materials = static_cast<int>(material_names.size());
  std::vector<int> material_column(num_materials, -1);
  std::map<std::pair<int, int>, int> pair_column;
  for (const SizeRecord& r : records) {
    material_column[r.material] = 0;
    pair_column[{r.material, r.group}] = 0;
  }
  SizeDistribution d;
  d.sieves = sieves;
  d.columns.push_back(SizeColumn{"all", -1, -1, 0, 0, {}});
  for (int m = 0; m < num_materials; ++m) {
    if (material_column[m] < 0) continue;
    material_column[m] = static_cast<int>(d.columns.size());
    d.columns.push_back(SizeColumn{material_names[m], m, -1, 0, 0, {}});
  }
  for (auto& [key, column] : pair_column) {  // std::map: material-major, then group order
    const auto [m, g] = key;
    const std::string group = group_names.empty() ? "group" + std::to_string(g) : group_names[g];
    column = static_cast<int>(d.columns.size());
    d.columns.push_back(SizeColumn{material_names[m] + "/" + group, m, g, 0, 0, {}});
  }

  // Mass retained per column in bins: bin s < S holds the sizes in (sieve s-1, sieve s] (bin 0
  // everything <= sieve 0), bin S what is larger than the top sieve.
  const std::size_t num_sieves = sieves.size();
  std::vector<std::vector<double>> bins(d.columns.size(), std::vector<double>(num_sieves + 1, 0.0));
  for (const SizeRecord& r : records) {
    const std::size_t bin = static_cast<std::size_t>(std::lower_bound(sieves.begin(), sieves.end(), r.size) - sieves.begin());
    for (int c : {0, material_column[r.material], pair_column[{r.material, r.group}]}) {
      bins[c][bin] += r.mass;
      ++d.columns[c].count;
    }
  }
  for (std::size_t c = 0; c < d.columns.size(); ++c) {
    SizeColumn& col = d.columns[c];
    std::vector<double> cumulative(num_sieves);
    double sum = 0;
    for (std::size_t s = 0; s < num_sieves; ++s) cumulative[s] = (sum += bins[c][s]);
    // Summed in the same order, so a sieve that passes everything gives exactly 100%.
    col.total_mass = sum + bins[c][num_sieves];
    col.passing.resize(num_sieves);
    for (std::size_t s = 0; s < num_sieves; ++s)
      col.passing[s] = col.total_mass > 0 ? 100.0 * cumulative[s] / col.total_mass : kNaN;
  }
  return d;
}

double percent_passing(const std::vector<SizeRecord>& records, double aperture,
                       const std::function<bool(const SizeRecord&)>& keep) {
  check_aperture(aperture);
  check_size_records(records);
  double passing = 0, total = 0;
  for (const SizeRecord& r : records) {
    if (!keep(r)) continue;
    total += r.mass;
    if (r.size <= aperture) passing += r.mass;
  }
  return total > 0 ? 100.0 * passing / total : kNaN;
}

double percent_passing(const std::vector<SizeRecord>& records, double aperture) {
  return percent_passing(records, aperture, [](const SizeRecord&) { return true; });
}

double percent_passing(const std::vector<SizeRecord>& records, double aperture, int material, int group) {
  return percent_passing(records, aperture, [material, group](const SizeRecord& r) {
    return r.material == material && (group < 0 || r.group == group);
  });
}

double t_value(const std::vector<SizeRecord>& progeny, double parent_size, double n) {
  if (!(n > 0) || !std::isfinite(n))
    throw std::invalid_argument("size distribution: t_n needs a finite n > 0 (got " + number(n) + ")");
  if (!(parent_size > 0) || !std::isfinite(parent_size))
    throw std::invalid_argument("size distribution: t_n needs a finite parent size > 0 (got " + number(parent_size) + " m)");
  return percent_passing(progeny, parent_size / n);
}

std::string size_distribution_mass_path(const std::string& csv_path) {
  std::filesystem::path p(csv_path);
  const std::string ext = p.has_extension() ? p.extension().string() : std::string(".csv");
  return (p.parent_path() / (p.stem().string() + "_mass" + ext)).string();
}

void write_size_distribution_csv(const std::string& path, const SizeDistribution& d) {
  check_sieve_series(d.sieves);
  for (const SizeColumn& c : d.columns) {
    check_name("column", c.name);
    if (c.passing.size() != d.sieves.size())
      throw std::invalid_argument("size distribution: column '" + c.name + "' has " + std::to_string(c.passing.size()) +
                                  " values for " + std::to_string(d.sieves.size()) + " sieves");
  }
  char buf[40];
  const auto format = [&buf](double v) -> const char* {
    if (std::isnan(v)) return "";
    std::snprintf(buf, sizeof buf, "%.12g", v);
    return buf;
  };
  {
    std::ofstream out(path, std::ios::trunc);
    if (!out) throw std::runtime_error("size distribution: cannot open " + path + " for writing");
    out << "sieve_mm";
    for (const SizeColumn& c : d.columns) out << ',' << c.name;
    out << '\n';
    for (std::size_t s = 0; s < d.sieves.size(); ++s) {
      out << format(d.sieves[s] * 1e3);
      for (const SizeColumn& c : d.columns) out << ',' << format(c.passing[s]);
      out << '\n';
    }
    if (!out.flush()) throw std::runtime_error("size distribution: error writing " + path);
  }
  const std::string mass_path = size_distribution_mass_path(path);
  std::ofstream out(mass_path, std::ios::trunc);
  if (!out) throw std::runtime_error("size distribution: cannot open " + mass_path + " for writing");
  out << "column,total_mass_kg,count\n";
  for (const SizeColumn& c : d.columns) {
    out << c.name << ',';
    std::snprintf(buf, sizeof buf, "%.17g", c.total_mass);  // full precision: mass balances are checked from it
    out << buf << ',' << c.count << '\n';
  }
  if (!out.flush()) throw std::runtime_error("size distribution: error writing " + mass_path);
}

std::string plot_psd_script() { return plot_script("plot_psd.py"); }

bool plot_size_distribution(const std::string& csv, const std::string& png, const std::string& title,
                            const std::string& script, bool quiet) {
  const std::string py = script.empty() ? plot_psd_script() : script;
  std::vector<std::string> args{csv, png};
  if (!title.empty()) args.push_back(title);
  std::string cmd;
  const bool ok = run_python_script(py, args, quiet, &cmd);
  if (ok && std::filesystem::exists(png)) return true;
  if (!quiet)
    std::fprintf(stderr, "oredem: warning: %s is written, but plotting it failed (%s); install python3-matplotlib\n",
                 csv.c_str(), cmd.c_str());
  return false;
}

}  // namespace oredem::io

#pragma once
/// \file
/// \brief Size distributions of a system (host only): cumulative percent of mass passing a sieve
/// series, for the whole system, each material and each (material, group), written as CSV and
/// plotted as PNG by io/plot/plot_psd.py.
///
/// Input is a flat list of SizeRecord (live particles and tracked fines alike: every reported
/// distribution includes the fines, spec BREAKAGE_MODEL.md section 3). The size of a record is its
/// square-hole sieve size (spec section 8). **A record passes a sieve when size <= aperture**, so
/// a particle of exactly the aperture's size passes it.
///
/// At the end of a run (the fines from Simulation::fines(), the particles copied to the host):
///
///     std::vector<io::SizeRecord> records = ...;             // {mass kg, size m, material, group}
///     const io::SizeDistribution psd = io::size_distribution(records, material_names, group_names);
///     io::write_size_distribution_csv(dir / "size_distribution.csv", psd);  // + size_distribution_mass.csv
///     io::plot_size_distribution(dir / "size_distribution.csv", dir / "size_distribution.png");
///
/// and for a t_n value of a broken parent of size d: `io::t_value(progeny, d, 10)` (= t10, the
/// percent of the progeny's mass passing d/10).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace oredem::io {

/// \brief One particle or one tracked-fines cell, as a size distribution sees it.
struct SizeRecord {
  double mass = 0;   ///< kg, finite and >= 0
  double size = 0;   ///< square-hole sieve size, m, finite and >= 0
  int material = 0;  ///< index into the material names
  int group = 0;     ///< class of the original particle (index of the case's particle group), >= 0
};

/// \brief One column of a distribution: the records it covers and their percent passing.
struct SizeColumn {
  std::string name;        ///< "all", "<material>" or "<material>/<group>"
  int material = -1;       ///< -1 for "all"
  int group = -1;          ///< -1 for "all" and the material columns
  double total_mass = 0;   ///< kg, of every record of the column (those larger than the top sieve too)
  std::size_t count = 0;   ///< number of records of the column
  /// Percent of total_mass passing each sieve (same index as SizeDistribution::sieves), in
  /// [0, 100], non-decreasing; NaN at every sieve when total_mass is 0.
  std::vector<double> passing;
};

/// \brief Cumulative percent passing a sieve series for the whole system, each material and each
/// (material, group).
struct SizeDistribution {
  std::vector<double> sieves;  ///< apertures, m, strictly increasing
  /// "all" first; then one column per material that has records (in material index order); then
  /// one per (material, group) that has records (material-major, then group index order).
  std::vector<SizeColumn> columns;

  /// \brief The column called \p name, or nullptr.
  const SizeColumn* find(const std::string& name) const;
};

/// \brief The root-2 sieve series anchored at 1 mm (apertures 1 mm x 2^(k/2): ..., 0.5, 0.707,
/// 1, 1.414, 2, 2.828, 4 mm, ...; the even k are exact powers of two of 1 mm) from the largest
/// aperture below \p smallest to the smallest aperture >= \p largest. Both in m, 0 < smallest <=
/// largest, finite; std::invalid_argument otherwise.
std::vector<double> root2_sieve_series(double smallest, double largest);

/// \brief The default series for \p records: root2_sieve_series(smallest positive size, largest
/// size) over the records of positive mass, so the first sieve passes none of them (but the zero
/// sizes) and the last passes them all. {1 mm} when no record has positive mass and size.
/// Throws std::invalid_argument for a bad record (see check_size_records).
std::vector<double> default_sieve_series(const std::vector<SizeRecord>& records);

/// \brief Throws std::invalid_argument (naming the record's index) for a negative, NaN or infinite
/// mass or size, a negative group, or a material outside [0, num_materials) (num_materials < 0:
/// the material is not checked).
void check_size_records(const std::vector<SizeRecord>& records, int num_materials = -1);

/// \brief Throws std::invalid_argument unless \p sieves is non-empty, finite, positive and strictly
/// increasing.
void check_sieve_series(const std::vector<double>& sieves);

/// \brief The distribution of \p records on the default series (default_sieve_series).
///
/// \p material_names: one per material index (records must index into it). \p group_names: one per
/// group index, or empty to name group g "group<g>". A name must be non-empty without comma, quote
/// or line break. Throws std::invalid_argument for bad records or names.
SizeDistribution size_distribution(const std::vector<SizeRecord>& records, const std::vector<std::string>& material_names,
                                   const std::vector<std::string>& group_names = {});

/// \brief The same on a given sieve series (m, strictly increasing, non-empty; std::invalid_argument
/// otherwise). Mass above the top sieve counts in total_mass and passes no sieve.
SizeDistribution size_distribution(const std::vector<SizeRecord>& records, const std::vector<std::string>& material_names,
                                   const std::vector<std::string>& group_names, const std::vector<double>& sieves);

/// \brief Percent of the records' mass whose size <= \p aperture (m); NaN when their total mass is
/// 0 (no records). Throws std::invalid_argument for a bad record or a NaN or negative aperture.
double percent_passing(const std::vector<SizeRecord>& records, double aperture);

/// \brief The same over the records of \p material (and of \p group when group >= 0).
double percent_passing(const std::vector<SizeRecord>& records, double aperture, int material, int group = -1);

/// \brief The same over the records for which \p keep returns true.
double percent_passing(const std::vector<SizeRecord>& records, double aperture,
                       const std::function<bool(const SizeRecord&)>& keep);

/// \brief t_n of a broken parent of size \p parent_size (m): the percent of its progeny's mass
/// (\p progeny, fragments and fines) passing parent_size / n. n > 0.
double t_value(const std::vector<SizeRecord>& progeny, double parent_size, double n);

/// \brief Writes the distribution as two CSV files (comma-separated, '.' decimals, one header line,
/// no comments, so a spreadsheet and pandas.read_csv read them as they are):
///
/// - \p path: header `sieve_mm,<column names...>` (`sieve_mm,all,copper_ore,copper_ore/group0`),
///   then one row per sieve: the aperture in mm, and each column's cumulative percent of mass
///   passing (0-100). A column with no mass has empty cells (read as NaN by pandas).
/// - size_distribution_mass_path(path): header `column,total_mass_kg,count`, one row per column of
///   \p path, in the same order.
///
/// Values with 12 significant digits. Throws std::runtime_error if a file cannot be written.
void write_size_distribution_csv(const std::string& path, const SizeDistribution& distribution);

/// \brief The companion file of the masses: "dir/psd.csv" -> "dir/psd_mass.csv".
std::string size_distribution_mass_path(const std::string& csv_path);

/// \brief io/plot/plot_psd.py: $OREDEM_DATA_DIR/io/plot/plot_psd.py when that variable is set,
/// else the script beside this file in the source tree that was built.
std::string plot_psd_script();

/// \brief Draws \p csv (written by write_size_distribution_csv) as a log-x cumulative passing plot
/// into \p png with io/plot/plot_psd.py, run by $OREDEM_PYTHON, else /usr/bin/python3, else
/// python3 (Debian's python3-matplotlib). Never throws for a plotting failure: it prints one
/// warning line "oredem: warning: ..." on stderr (unless \p quiet) and returns false. \p script:
/// empty for plot_psd_script().
bool plot_size_distribution(const std::string& csv, const std::string& png, const std::string& title = "",
                            const std::string& script = "", bool quiet = false);

}  // namespace oredem::io

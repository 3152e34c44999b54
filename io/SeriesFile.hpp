#pragma once
/// \file
/// \brief The CSV time series of a run (`oredem run`'s series.csv): a header line "time_s,<columns>"
/// whose names end with their unit, then one row per sample with 17 significant digits, flushed at
/// once so that a running case can be plotted. A restarted run reopens it and appends after the
/// rows its checkpoint recorded.

#include <fstream>
#include <string>
#include <vector>

namespace oredem {

/// \brief A CSV series file, written row by row.
class SeriesFile {
 public:
  /// \brief Fresh (\p keep_rows < 0): creates or truncates \p path and writes the header. Resumed
  /// (\p keep_rows >= 0): \p path must hold the same header and at least \p keep_rows rows; it
  /// keeps those and appends after them (the rows after them were written after the checkpoint,
  /// and the restarted run writes them again). Throws std::invalid_argument for a column name
  /// that is empty or holds a comma, a quote or a line break, std::runtime_error when the file
  /// cannot be written or resumed.
  SeriesFile(const std::string& path, const std::vector<std::string>& columns, long long keep_rows = -1);

  /// \brief Appends one row, \p values = the time (s), then one value per column, and flushes it.
  /// Throws std::invalid_argument for a row of another length, std::runtime_error on a write error.
  void write(const std::vector<double>& values);

  /// \brief Rows in the file (kept and written), the header not counted.
  long long rows() const { return rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::size_t width_ = 0;  ///< values per row, the time included
  std::ofstream out_;
  long long rows_ = 0;
};

}  // namespace oredem

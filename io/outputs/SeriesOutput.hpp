#pragma once
/// \file
/// \brief Output `series`: series.csv, one row per output frame: energies, particle count and
/// mass, fines, breakage events, timestep, per wall force, torque, spin torque, power and work
/// (columns in io/RunSeries.hpp), then the mass balance and the feed and discharge
/// (io/FeedSeries.hpp). Progress: rows written, and the time of the last (for the rates of the
/// next row).

#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>

#include "io/FeedSeries.hpp"
#include "io/RunOutput.hpp"
#include "io/RunSeries.hpp"
#include "io/SeriesFile.hpp"

namespace oredem::io {

class SeriesOutput final : public RunOutput {
 public:
  std::string name() const override { return "series"; }
  void open(const Simulation& sim, const RunOutputContext& context, const std::vector<long long>* resume) override {
    if (resume && resume->size() != 1 && resume->size() != 2)
      throw std::runtime_error("the checkpoint holds no row count for series.csv");
    materials_ = feed_materials(context.case_description);
    std::vector<std::string> columns = run_series_columns(sim.walls());
    const std::vector<std::string> feed = feed_series_columns(sim, materials_);
    columns.insert(columns.end(), feed.begin(), feed.end());
    try {
      series_.emplace((std::filesystem::path(context.dir) / "series.csv").string(), columns, resume ? (*resume)[0] : -1);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    // A restart takes the records up to the last row's time again (NaN: no row yet, none).
    double last = std::numeric_limits<double>::quiet_NaN();
    if (resume && resume->size() == 2) std::memcpy(&last, &(*resume)[1], sizeof last);
    ledger_.emplace(sim);
    if (last == last) ledger_->advance(sim, last);
    last_ = ledger_->totals();
    last_.time = last;
  }
  void frame(const Simulation& sim) override {
    std::vector<double> row = run_series_row(sim);
    ledger_->advance(sim, sim.time());
    const std::vector<double> feed = feed_series_row(sim, materials_, last_, ledger_->totals());
    row.insert(row.end(), feed.begin(), feed.end());
    series_->write(row);
    last_ = ledger_->totals();
  }
  std::vector<long long> progress() const override {
    long long bits = 0;
    std::memcpy(&bits, &last_.time, sizeof bits);
    return {series_->rows(), bits};
  }

 private:
  std::optional<SeriesFile> series_;
  std::vector<int> materials_;
  std::optional<FeedLedger> ledger_;
  FeedTotals last_;  ///< the totals at the last row
};

}  // namespace oredem::io

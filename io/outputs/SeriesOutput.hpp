#pragma once
/// \file
/// \brief Output `series`: series.csv, one row per output frame: energies, particle count and
/// mass, fines, breakage events, timestep, and per wall force, torque, spin torque, power and
/// work (columns in io/RunSeries.hpp). Progress: rows written.

#include <filesystem>
#include <optional>

#include "io/RunOutput.hpp"
#include "io/RunSeries.hpp"
#include "io/SeriesFile.hpp"

namespace oredem::io {

class SeriesOutput final : public RunOutput {
 public:
  std::string name() const override { return "series"; }
  void open(const Simulation& sim, const RunOutputContext& context, const std::vector<long long>* resume) override {
    if (resume && resume->size() != 1) throw std::runtime_error("the checkpoint holds no row count for series.csv");
    try {
      series_.emplace((std::filesystem::path(context.dir) / "series.csv").string(), run_series_columns(sim.walls()),
                      resume ? (*resume)[0] : -1);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  void frame(const Simulation& sim) override { series_->write(run_series_row(sim)); }
  std::vector<long long> progress() const override { return {series_->rows()}; }

 private:
  std::optional<SeriesFile> series_;
};

}  // namespace oredem::io

#pragma once
/// \file
/// \brief The columns and rows of `oredem run`'s series.csv (written by io/SeriesFile.hpp).

#include <string>
#include <vector>

#include "core/WallStore.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

/// \brief The columns after time_s: the energies (J), the live particles, their mass and the
/// tracked fines' (kg), the breakage events and the timestep (s), then per wall `wall_<name>_`
/// force and torque (x, y, z), spin torque, power and work.
std::vector<std::string> run_series_columns(const WallStore& walls);

/// \brief The row of \p sim now: its time, then one value per run_series_columns entry.
std::vector<double> run_series_row(const Simulation& sim);

}  // namespace oredem

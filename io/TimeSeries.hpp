#pragma once
/// \file
/// \brief CSV time series (one row per sample, flushed at once so a running case can be plotted):
/// a generic writer with unit-carrying column names, the standard series of a run (kinetic
/// energy, wall forces, torques and power), and the particles' kinetic energy on the device.

#include <fstream>
#include <string>
#include <vector>

#include "core/ParticleStore.hpp"
#include "core/Vec3.hpp"

namespace oredem {

/// \brief A CSV file with a header line; values written with 17 significant digits.
class TimeSeries {
 public:
  /// \brief Creates (truncates) \p path and writes the header "time_s,<columns...>". Column names
  /// should end with their unit (kinetic_energy_J, wall0_force_x_N). Throws std::runtime_error if
  /// the file cannot be opened, std::invalid_argument for a name with a comma, quote or newline.
  TimeSeries(const std::string& path, const std::vector<std::string>& columns);

  /// \brief Appends one row and flushes it; throws std::invalid_argument if \p values does not
  /// have one entry per column.
  void write(double time_s, const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
};

/// \brief Load on one wall at a sample time (world frame, torque about the wall's reference point).
struct WallSample {
  Vec3 force;         ///< N
  Vec3 torque;        ///< N m
  double power = 0;   ///< W, power the wall delivers to the particles
};

/// \brief Kinetic energy of the live particles, J.
struct KineticEnergy {
  double translational = 0, rotational = 0;
  double total() const { return translational + rotational; }
};

/// \brief Sums 1/2 m v^2 and 1/2 w . (I w) (body-frame principal inertia) over live particles,
/// on the device.
KineticEnergy kinetic_energy(const ParticleStore& particles);

/// \brief The standard series of a run: time_s, kinetic_energy_J, translational_kinetic_energy_J,
/// rotational_kinetic_energy_J, then per wall w: wall<w>_force_{x,y,z}_N, wall<w>_torque_{x,y,z}_N_m,
/// wall<w>_power_W, then total_power_W.
class RunSeries {
 public:
  RunSeries(const std::string& path, int num_walls);
  /// \brief Appends one row; throws std::invalid_argument unless walls.size() == num_walls.
  void write(double time_s, const KineticEnergy& energy, const std::vector<WallSample>& walls);
  int num_walls() const { return num_walls_; }
  static std::vector<std::string> column_names(int num_walls);

 private:
  int num_walls_;
  TimeSeries series_;
};

}  // namespace oredem

#include "io/TimeSeries.hpp"

#include <cstdio>
#include <stdexcept>

namespace oredem {

TimeSeries::TimeSeries(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), columns_(columns), out_(path, std::ios::trunc) {
  if (!out_) throw std::runtime_error("TimeSeries: cannot open " + path + " for writing");
  out_ << "time_s";
  for (const std::string& c : columns_) {
    if (c.empty() || c.find_first_of(",\"\n\r") != std::string::npos)
      throw std::invalid_argument("TimeSeries " + path + ": invalid column name '" + c + "'");
    out_ << ',' << c;
  }
  out_ << '\n' << std::flush;
}

void TimeSeries::write(double time_s, const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("TimeSeries " + path_ + ": " + std::to_string(values.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", time_s);
  out_ << buf;
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out_ << ',' << buf;
  }
  out_ << '\n' << std::flush;
  if (!out_) throw std::runtime_error("TimeSeries: cannot write to " + path_);
}

KineticEnergy kinetic_energy(const ParticleStore& particles) {
  const auto alive = particles.alive;
  const auto mass = particles.mass;
  const auto velocity = particles.velocity, omega = particles.angular_velocity, inertia = particles.inertia;
  const auto orientation = particles.orientation;
  KineticEnergy e;
  Kokkos::parallel_reduce(
      "oredem::kinetic_energy", Kokkos::RangePolicy<ExecutionSpace>(0, particles.num_slots()),
      KOKKOS_LAMBDA(const int s, double& translational, double& rotational) {
        if (!alive(s)) return;
        translational += 0.5 * mass(s) * norm2(velocity(s));
        const Vec3 wb = rotate_inverse(orientation(s), omega(s));
        rotational += 0.5 * dot(wb, hadamard(inertia(s), wb));
      },
      e.translational, e.rotational);
  return e;
}

std::vector<std::string> RunSeries::column_names(int num_walls) {
  std::vector<std::string> c = {"kinetic_energy_J", "translational_kinetic_energy_J", "rotational_kinetic_energy_J"};
  for (int w = 0; w < num_walls; ++w) {
    const std::string p = "wall" + std::to_string(w) + "_";
    for (const char* axis : {"x", "y", "z"}) c.push_back(p + "force_" + axis + "_N");
    for (const char* axis : {"x", "y", "z"}) c.push_back(p + "torque_" + axis + "_N_m");
    c.push_back(p + "power_W");
  }
  c.push_back("total_power_W");
  return c;
}

RunSeries::RunSeries(const std::string& path, int num_walls)
    : num_walls_(num_walls), series_(path, column_names(num_walls)) {}

void RunSeries::write(double time_s, const KineticEnergy& energy, const std::vector<WallSample>& walls) {
  if (static_cast<int>(walls.size()) != num_walls_)
    throw std::invalid_argument("RunSeries: " + std::to_string(walls.size()) + " wall samples for " +
                                std::to_string(num_walls_) + " walls");
  std::vector<double> row = {energy.total(), energy.translational, energy.rotational};
  double power = 0;
  for (const WallSample& w : walls) {
    for (int i = 0; i < 3; ++i) row.push_back(w.force[i]);
    for (int i = 0; i < 3; ++i) row.push_back(w.torque[i]);
    row.push_back(w.power);
    power += w.power;
  }
  row.push_back(power);
  series_.write(time_s, row);
}

}  // namespace oredem

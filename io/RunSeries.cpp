#include "io/RunSeries.hpp"

namespace oredem {

std::vector<std::string> run_series_columns(const WallStore& walls) {
  std::vector<std::string> c{"translational_kinetic_energy_J", "rotational_kinetic_energy_J", "kinetic_energy_J",
                             "potential_energy_J", "absorbed_energy_J", "wall_work_J", "particles",
                             "particle_mass_kg", "fines_mass_kg", "fines_energy_J", "breakage_events", "timestep_s"};
  for (int w = 0; w < walls.num_walls(); ++w) {
    const std::string n = "wall_" + walls.wall(w).name + "_";
    for (const char* k : {"force_x_N", "force_y_N", "force_z_N", "torque_x_N_m", "torque_y_N_m", "torque_z_N_m",
                          "spin_torque_N_m", "power_W", "work_J"})
      c.push_back(n + k);
  }
  return c;
}

std::vector<double> run_series_row(const Simulation& sim) {
  const EnergyReport e = sim.energies();
  std::vector<double> r{sim.time(), e.translational, e.rotational, e.translational + e.rotational, e.potential,
                        e.absorbed, e.wall_work, static_cast<double>(sim.particles().num_alive()),
                        e.particle_mass, sim.fines_mass(), e.fines, static_cast<double>(sim.breakage_events()),
                        sim.timestep()};
  for (const WallReport& w : sim.wall_reports()) {
    for (int d = 0; d < 3; ++d) r.push_back(w.force[d]);
    for (int d = 0; d < 3; ++d) r.push_back(w.torque[d]);
    r.insert(r.end(), {w.spin_torque, w.power, w.work});
  }
  return r;
}

}  // namespace oredem

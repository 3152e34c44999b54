// CSV time series: header with units, one flushed row per sample, full precision; the run series
// columns; kinetic energy against hand-computed values.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "io/TimeSeries.hpp"
#include "tests/io/test_output_hdf5.hpp"

using namespace oredem;
using namespace oredem_test_io;

namespace oredem_test_timeseries {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace oredem_test_timeseries

using namespace oredem_test_timeseries;

TEST_CASE("timeseries: header, rows flushed at once, 17 digits", "[io][timeseries]") {
  TempDir dir("timeseries");
  const std::string path = dir / "series.csv";
  TimeSeries series(path, {"kinetic_energy_J", "wall0_force_x_N"});
  CHECK(lines(path) == std::vector<std::string>{"time_s,kinetic_energy_J,wall0_force_x_N"});
  series.write(0.1, {1.0 / 3.0, -2.5});
  // Read while the writer is still open: the row is already on disk.
  const auto l = lines(path);
  REQUIRE(l.size() == 2);
  CHECK(l[1] == "0.10000000000000001,0.33333333333333331,-2.5");
  double t = 0, e = 0;
  char comma;
  std::istringstream(l[1]) >> t >> comma >> e;
  CHECK(t == 0.1);
  CHECK(e == 1.0 / 3.0);
  CHECK_THROWS_AS(series.write(0.2, {1.0}), std::invalid_argument);
  CHECK_THROWS_AS(TimeSeries(dir / "bad.csv", {"a,b"}), std::invalid_argument);
  CHECK_THROWS_AS(TimeSeries(dir / "no/such/folder.csv", {"a"}), std::runtime_error);
}

TEST_CASE("timeseries: run series columns and totals", "[io][timeseries]") {
  TempDir dir("runseries");
  const std::string path = dir / "run.csv";
  RunSeries series(path, 2);
  WallSample a, b;
  a.force = {1, 2, 3};
  a.torque = {0.5, 0, -0.5};
  a.power = 10;
  b.power = -4;
  series.write(1.5, KineticEnergy{2, 0.5}, {a, b});
  const auto l = lines(path);
  REQUIRE(l.size() == 2);
  CHECK(l[0] ==
        "time_s,kinetic_energy_J,translational_kinetic_energy_J,rotational_kinetic_energy_J,"
        "wall0_force_x_N,wall0_force_y_N,wall0_force_z_N,wall0_torque_x_N_m,wall0_torque_y_N_m,wall0_torque_z_N_m,"
        "wall0_power_W,wall1_force_x_N,wall1_force_y_N,wall1_force_z_N,wall1_torque_x_N_m,wall1_torque_y_N_m,"
        "wall1_torque_z_N_m,wall1_power_W,total_power_W");
  CHECK(l[1] == "1.5,2.5,2,0.5,1,2,3,0.5,0,-0.5,10,0,0,0,0,0,0,-4,6");
  CHECK_THROWS_AS(series.write(2, KineticEnergy{}, {a}), std::invalid_argument);
}

TEST_CASE("timeseries: kinetic energy of live particles, rotation with body-frame inertia", "[io][timeseries]") {
  ParticleStore particles;
  ParticleInit p;
  p.mass = 2;
  p.velocity = {3, 0, 4};  // 1/2 2 25 = 25 J
  p.inertia = {1, 2, 3};
  p.orientation = Quat::from_axis_angle({0, 0, 1}, 0.5 * math::pi);  // body x is world y
  p.angular_velocity = {0, 2, 0};  // about body x: 1/2 1 4 = 2 J
  ParticleInit dead = p;
  dead.velocity = {100, 0, 0};
  particles.insert({p, dead});
  particles.remove({1});
  const KineticEnergy e = kinetic_energy(particles);
  CHECK(e.translational == Approx(25.0));
  CHECK(e.rotational == Approx(2.0));
  CHECK(e.total() == Approx(27.0));
}

// The series writer of `oredem run` (io/SeriesFile.hpp): header with units, one flushed row per
// sample at full precision, refused column names and rows, an unopenable path, and the resume
// after a restart (keeps the checkpoint's rows, drops later ones, appends); the run's checkpoint
// schema (io/RunCheckpoint.hpp) read back as written, and refused when an array is missing or
// malformed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/RunCheckpoint.hpp"
#include "io/RunOutput.hpp"
#include "io/SeriesFile.hpp"
#include "tests/io/test_output_hdf5.hpp"

using namespace oredem;
using namespace oredem_test_io;

namespace oredem_test_series {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace oredem_test_series

using namespace oredem_test_series;

TEST_CASE("series file: header, rows flushed at once, 17 digits", "[io][series]") {
  TempDir dir("series");
  const std::string path = dir / "series.csv";
  SeriesFile series(path, {"kinetic_energy_J", "wall_plate_force_x_N"});
  CHECK(lines(path) == std::vector<std::string>{"time_s,kinetic_energy_J,wall_plate_force_x_N"});
  CHECK(series.rows() == 0);
  series.write({0.1, 1.0 / 3.0, -2.5});
  // Read while the writer is still open: the row is already on disk.
  const auto l = lines(path);
  REQUIRE(l.size() == 2);
  CHECK(l[1] == "0.10000000000000001,0.33333333333333331,-2.5");
  double t = 0, e = 0;
  char comma;
  std::istringstream(l[1]) >> t >> comma >> e;
  CHECK(t == 0.1);
  CHECK(e == 1.0 / 3.0);
  CHECK(series.rows() == 1);
  // One value per column and the time: a short or long row is refused, and not written.
  CHECK_THROWS_AS(series.write({0.2, 1.0}), std::invalid_argument);
  CHECK_THROWS_AS(series.write({0.2, 1.0, 2.0, 3.0}), std::invalid_argument);
  CHECK(lines(path).size() == 2);
  CHECK(series.rows() == 1);
}

TEST_CASE("series file: bad column names and an unopenable path are refused", "[io][series]") {
  TempDir dir("series_bad");
  for (const std::string bad : {"a,b", "say \"J\"", "two\nlines", "cr\r", ""}) {
    INFO("column '" << bad << "'");
    CHECK_THROWS_AS(SeriesFile(dir / "bad.csv", {"ok_J", bad}), std::invalid_argument);
  }
  CHECK_THROWS_AS(SeriesFile(dir / "no/such/folder.csv", {"a_J"}), std::runtime_error);
}

TEST_CASE("series file: a restart keeps the checkpoint's rows and appends after them", "[io][series]") {
  TempDir dir("series_resume");
  const std::string path = dir / "series.csv";
  const std::vector<std::string> columns{"e_J"};
  {
    SeriesFile first(path, columns);
    for (int k = 0; k < 4; ++k) first.write({0.5 * k, 10.0 + k});
  }
  // The checkpoint recorded 2 rows: the 2 written after it go, the restarted run writes on.
  {
    SeriesFile resumed(path, columns, 2);
    CHECK(resumed.rows() == 2);
    CHECK(lines(path) == std::vector<std::string>{"time_s,e_J", "0,10", "0.5,11"});
    resumed.write({1.0, 20.0});
    CHECK(resumed.rows() == 3);
  }
  CHECK(lines(path) == std::vector<std::string>{"time_s,e_J", "0,10", "0.5,11", "1,20"});
  // Resuming with every row kept leaves the file as it was.
  { SeriesFile all(path, columns, 3); }
  CHECK(lines(path).size() == 4);

  // What cannot be resumed: another case's columns, fewer rows than recorded, no file.
  CHECK_THROWS_AS(SeriesFile(path, {"other_J"}, 1), std::runtime_error);
  CHECK_THROWS_AS(SeriesFile(path, columns, 4), std::runtime_error);
  CHECK_THROWS_AS(SeriesFile(dir / "missing.csv", columns, 0), std::runtime_error);
  // A refused resume leaves the file alone.
  CHECK(lines(path).size() == 4);
  { SeriesFile none(path, columns, 0); }
  CHECK(lines(path) == std::vector<std::string>{"time_s,e_J"});
}

TEST_CASE("run checkpoint schema: read back as written; missing or malformed arrays are refused", "[io][checkpoint]") {
  SimulationSnapshot s;
  s.time = 0.125;
  s.timestep = 1e-6;
  s.skin = 2e-4;
  s.absorbed = 3.5;
  s.steps = 125000;
  s.rebuilds = 17;
  s.breakage_events = 4;
  s.pp_keys = {ContactKey{1, 2}, ContactKey{3, 7}};
  s.pw_keys = {ContactKey{5, 11}};
  s.pw_history.resize(1);
  s.pw_history[0].normal_force = 0.75;
  s.fines.resize(2);
  s.fines[1].mass = 1e-6;
  s.fresh_slots = {8, 9};
  s.handover_parent = {0, -1};
  s.handover_budget = {0.25};
  RunProgress progress;
  progress.frames = 5;
  progress.outputs["frames"] = {5, 4};
  progress.outputs["series"] = {6};
  progress.outputs["size_distribution"] = {};
  const CheckpointExtras x = run_checkpoint_extras(s, progress, "tiny");

  RunProgress run;
  const SimulationSnapshot r = run_snapshot_from(x, run, "c.h5");
  CHECK(r.time == s.time);
  CHECK(r.timestep == s.timestep);
  CHECK(r.skin == s.skin);
  CHECK(r.absorbed == s.absorbed);
  CHECK(r.steps == s.steps);
  CHECK(r.rebuilds == s.rebuilds);
  CHECK(r.breakage_events == s.breakage_events);
  REQUIRE(r.pp_keys.size() == 2);
  CHECK(r.pp_keys[1] == ContactKey{3, 7});
  REQUIRE(r.pw_history.size() == 1);
  CHECK(r.pw_history[0].normal_force == 0.75);
  REQUIRE(r.fines.size() == 2);
  CHECK(r.fines[1].mass == 1e-6);
  CHECK(r.fresh_slots == s.fresh_slots);
  CHECK(r.handover_parent == s.handover_parent);
  CHECK(r.handover_budget == s.handover_budget);
  CHECK(run.frames == 5);
  CHECK(run.outputs == progress.outputs);

  // A checkpoint written before the outputs were a list: particle frames, wall frames and series
  // rows in one array, read as the outputs `frames` and `series`.
  CheckpointExtras old = x;
  old.add_int64s("run_frames_walls_rows", std::vector<std::int64_t>{7, 3, 8});
  run_snapshot_from(old, run, "c.h5");
  CHECK(run.frames == 7);
  CHECK(run.outputs.at("frames") == std::vector<long long>{7, 3});
  CHECK(run.outputs.at("series") == std::vector<long long>{8});

  // Not a run's checkpoint (an array missing), a malformed state, a record cut short.
  CHECK_THROWS_WITH(run_snapshot_from(CheckpointExtras{}, run, "c.h5"), Catch::Contains("c.h5 is not a checkpoint of oredem run"));
  CheckpointExtras bad = x;
  bad.add_int64s("run_output_frames", std::vector<std::int64_t>{1, 2});
  CHECK_THROWS_WITH(run_snapshot_from(bad, run, "c.h5"), Catch::Contains("malformed run state"));
  bad = x;
  bad.add_bytes("contact_pp_keys", std::vector<std::uint8_t>(sizeof(ContactKey) + 1));
  CHECK_THROWS_WITH(run_snapshot_from(bad, run, "c.h5"), Catch::Contains("not a whole record"));
}

TEST_CASE("run outputs: each has a name of its own that a checkpoint can key", "[io][series]") {
  const auto outputs = oredem::io::make_run_outputs();
  REQUIRE(outputs.size() >= 3);
  std::vector<std::string> names;
  for (const auto& o : outputs) {
    const std::string n = o->name();
    CAPTURE(n);
    CHECK_FALSE(n.empty());
    CHECK(std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }));
    CHECK(std::count(names.begin(), names.end(), n) == 0);
    names.push_back(n);
  }
}

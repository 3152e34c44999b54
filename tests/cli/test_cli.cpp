// The oredem executable (OREDEM_EXE): bad arguments and bad case files give one line on stderr
// starting "oredem:" and exit code 2; a tiny case writes its outputs; a run stopped halfway and
// restarted ends bit-identical to an uninterrupted one; progress lines on stderr; SIGINT and
// SIGTERM stop a run with a checkpoint it can be restarted from.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/ParticleStore.hpp"
#include "core/ShapeStore.hpp"
#include "io/Checkpoint.hpp"
#include "io/RunCheckpoint.hpp"

// Last: <signal.h> defines si_value, a parameter name in core/Units.hpp.
#include <csignal>

extern char** environ;

namespace fs = std::filesystem;

namespace {

/// A fresh folder for this test process.
fs::path work_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("oredem_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int code = -1;
  std::string err;
};

/// Runs `oredem ARGS` in \p dir (OpenMP threads unbound, so Kokkos prints no advice).
Result run(const fs::path& dir, const std::string& args) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = "cd '" + dir.string() + "' && OMP_PROC_BIND=false '" + std::string(OREDEM_EXE) + "' " + args +
                          " >/dev/null 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err);
  return r;
}

/// The command must fail with exit code 2 and one line on stderr starting "oredem:" holding \p fragment.
void check_one_line_error(const fs::path& dir, const std::string& args, const std::string& fragment) {
  const Result r = run(dir, args);
  INFO("oredem " << args << "\nstderr: " << r.err);
  CHECK(r.code == 2);
  CHECK(r.err.rfind("oredem:", 0) == 0);
  REQUIRE(!r.err.empty());
  CHECK(r.err.find('\n') == r.err.size() - 1);
  CHECK(r.err.find(fragment) != std::string::npos);
}

const std::string kTiny = R"(# a tiny case: 12 particles (polyhedra and spheres) in a box over a turning plate
materials:
  ore: { density: 2930 kg/m3, young_modulus: 1e7 Pa, breakage: unbreakable }
  steel: { density: 7800 kg/m3, young_modulus: 1e9 Pa, breakage: unbreakable }
pairs:
  - { materials: [ore, ore], static_friction: 0.8, dynamic_friction: 0.8, restitution: 0.3 }
  - { materials: [ore, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }
settings:
  duration: 0.01 s
  output_interval: 0.0025 s
  seed: 5
  timestep: 2e-6 s
shapes:
  ore: { type: generated, preset: 1 }
  ball: { type: sphere }
walls:
  box: { material: steel, mesh: { type: box, centre: [0, 0, 10 mm], size: [24 mm, 24 mm, 20 mm] } }
  plate:
    material: steel
    mesh: { type: plane, centre: [0, 0, 1 mm], normal: [0, 0, 1], size: [20 mm, 20 mm] }
    motion: { type: rotation, speed: 100 rpm }
particles:
  - type: lattice
    shape: [{ name: ore, fraction: 0.7 }, { name: ball, fraction: 0.3 }]
    material: ore
    size_range: [4 mm, 5 mm]
    region: { box: { min: [-11, -11, 1.5 mm], max: [11, 11, 19 mm] } }
    count: 12
    velocity: [0, 0, -0.3 m/s]
)";

void write_case(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string replaced(std::string text, const std::string& old, const std::string& now) {
  const auto at = text.find(old);
  REQUIRE(at != std::string::npos);
  return text.replace(at, old.size(), now);
}

/// Host copies of a checkpoint's particle fields.
struct Particles {
  std::vector<oredem::Vec3> x, v, w;
  std::vector<oredem::Quat> q;
  int slots = 0;
};

template <class V>
std::vector<typename V::non_const_value_type> host(const V& view, int n) {
  std::vector<typename V::non_const_value_type> out(n);
  Kokkos::View<typename V::non_const_value_type*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(out.data(), n);
  Kokkos::deep_copy(h, Kokkos::subview(view, Kokkos::pair<int, int>(0, n)));
  return out;
}

Particles read_particles(const fs::path& checkpoint) {
  oredem::ParticleStore particles;
  oredem::ShapeStore shapes;
  oredem::read_checkpoint(checkpoint.string(), particles, shapes);
  Particles p;
  p.slots = particles.num_slots();
  p.x = host(particles.position, p.slots);
  p.v = host(particles.velocity, p.slots);
  p.w = host(particles.angular_velocity, p.slots);
  p.q = host(particles.orientation, p.slots);
  return p;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Polls \p done every 10 ms for at most \p seconds of wall time; true once it holds.
bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

/// `oredem ARGS` running in \p dir, started with fork + exec (no shell between, so a signal sent
/// to pid reaches oredem itself), stdout and stderr to files in \p dir. Killed (SIGKILL) if the
/// test leaves it running, e.g. when a REQUIRE fails.
class Child {
 public:
  Child(const fs::path& dir, const std::vector<std::string>& args)
      : out_(dir / "child_stdout.txt"), err_(dir / "child_stderr.txt") {
    // Everything the child needs is built before fork: between fork and exec a child of this
    // multithreaded process (Kokkos' OpenMP threads) may only make async-signal-safe calls.
    std::vector<std::string> argv_s{OREDEM_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<std::string> env_s{"OMP_PROC_BIND=false"};  // unbound threads: no Kokkos advice
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "OMP_PROC_BIND=", 14) != 0) env_s.emplace_back(*e);
    std::vector<char*> argv, envp;
    for (auto& a : argv_s) argv.push_back(a.data());
    for (auto& e : env_s) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    const std::string dir_s = dir.string(), out_s = out_.string(), err_s = err_.string();
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      const int o = ::open(out_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o < 0 || e < 0 || ::chdir(dir_s.c_str()) != 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  pid_t pid() const { return pid_; }
  std::string err() const { return read_text(err_); }
  std::string out() const { return read_text(out_); }

  /// Sends \p sig (while the child has not been reaped, so the pid is still its own).
  void signal(int sig) const {
    REQUIRE(pid_ > 0);
    REQUIRE(::kill(pid_, sig) == 0);
  }

  /// Waits at most \p seconds for the child to end; its waitpid status, or -1 when it did not
  /// end in time (then it is killed).
  int wait(double seconds) {
    int status = -1;
    const bool ended = wait_until(
        [&] {
          const pid_t r = ::waitpid(pid_, &status, WNOHANG);
          return r == pid_ || r < 0;
        },
        seconds);
    if (!ended) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      status = -1;
    }
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  fs::path out_, err_;
};

/// The simulated time recorded in a checkpoint of `oredem run`, s.
double checkpoint_time(const fs::path& checkpoint) {
  oredem::ParticleStore particles;
  oredem::ShapeStore shapes;
  oredem::CheckpointExtras extras;
  oredem::read_checkpoint(checkpoint.string(), particles, shapes, &extras);
  oredem::RunProgress run;
  return oredem::run_snapshot_from(extras, run, checkpoint.string()).time;
}

}  // namespace

TEST_CASE("oredem run: bad arguments and bad case files", "[cli]") {
  const fs::path d = work_dir("run_errors");
  write_case(d / "tiny.yaml", kTiny);
  check_one_line_error(d, "frobnicate", "unknown command 'frobnicate'");
  check_one_line_error(d, "run", "missing the case file");
  check_one_line_error(d, "run tiny.yaml --bogus", "unknown option '--bogus'");
  check_one_line_error(d, "run tiny.yaml --checkpoint-every 2m", "--checkpoint-every");
  check_one_line_error(d, "run tiny.yaml --restart nothing.h5", "no such file nothing.h5");
  check_one_line_error(d, "run missing.yaml", "missing.yaml: no such case file");
  check_one_line_error(d, "run tiny.yaml extra.yaml", "unexpected argument 'extra.yaml'");

  write_case(d / "unknown_key.yaml", replaced(kTiny, "  seed: 5", "  sed: 5"));
  check_one_line_error(d, "run unknown_key.yaml", "unknown_key.yaml:12: key 'settings.sed': unknown key 'sed' (did you mean 'seed'?)");
  write_case(d / "material.yaml", replaced(kTiny, "    material: ore\n", "    material: oar\n"));
  check_one_line_error(d, "run material.yaml", "material.yaml:26: key 'particles[0].material': unknown material 'oar'");
  write_case(d / "negative.yaml", replaced(kTiny, "[4 mm, 5 mm]", "[-4 mm, 5 mm]"));
  check_one_line_error(d, "run negative.yaml", "negative.yaml:27: key 'particles[0].size_range[0]': must be positive");
  write_case(d / "unit.yaml", replaced(kTiny, "duration: 0.01 s", "duration: 0.01 kg"));
  check_one_line_error(d, "run unit.yaml", "unit.yaml:10: key 'settings.duration': wrong dimension");
  write_case(d / "shape.yaml", replaced(kTiny, "name: ball,", "name: bal,"));
  check_one_line_error(d, "run shape.yaml", "shape.yaml:25: key 'particles[0].shape[1].name': unknown shape 'bal'");
  write_case(d / "syntax.yaml", replaced(kTiny, "  seed: 5", "  seed: [5"));
  check_one_line_error(d, "run syntax.yaml", "syntax.yaml:");
  // Found only once the scene is built (after Kokkos started): still one line.
  write_case(d / "timestep.yaml", replaced(kTiny, "  timestep: 2e-6 s", "  timestep: 1e-3 s"));
  check_one_line_error(d, "run timestep.yaml --quiet", "timestep.yaml:13: key 'settings.timestep': the timestep");
  write_case(d / "spacing.yaml", replaced(kTiny, "    count: 12", "    count: 12\n    spacing: 1 mm"));
  check_one_line_error(d, "run spacing.yaml --quiet", "spacing.yaml:30: key 'particles[0].spacing': the spacing");
  write_case(d / "crowded.yaml", replaced(kTiny, "    count: 12", "    count: 5000"));
  check_one_line_error(d, "run crowded.yaml --quiet", "crowded.yaml:28: key 'particles[0].region': the region holds");
}

TEST_CASE("oredem model: bad arguments give one line and exit code 2", "[cli]") {
  const fs::path d = work_dir("model_errors");
  check_one_line_error(d, "model --material unobtainium --size 5.5mm --out m --no-plot", "no material 'unobtainium'");
  check_one_line_error(d, "model --material copper_ore --out m --no-plot", "missing required option --size");
  check_one_line_error(d, "model --material copper_ore --size 5.5kg --out m --no-plot", "option --size");
  check_one_line_error(d, "model --material copper_ore --size 5.5mm --out m --colour red", "unknown option '--colour'");
}

TEST_CASE("oredem model echoes the size, x_min and impact energy in the units they were written in", "[cli]") {
  const fs::path d = work_dir("model_units");
  // The same quantities in two spellings: the echo follows each, the numbers (CSVs) do not change.
  const std::vector<std::pair<std::string, std::vector<std::string>>> spellings{
      {"--size 5.5mm --min-size 0.55mm --impact-energy 85.6J/kg",
       {"copper_ore at 5.5 mm ", "x_min = 0.55 mm ", "repeated impacts at 85.6 J/kg ", "0.275 mm  (r_b d"}},
      {"--size 0.55cm --min-size 550um --impact-energy 0.0856kJ/kg",
       {"copper_ore at 0.55 cm ", "x_min = 550 um ", "repeated impacts at 0.0856 kJ/kg ", "0.0275 cm  (r_b d"}}};
  for (std::size_t k = 0; k < spellings.size(); ++k) {
    const std::string out = "m" + std::to_string(k);
    const std::string cmd = "cd '" + d.string() + "' && '" + std::string(OREDEM_EXE) +
                            "' model --material copper_ore --no-plot --out " + out + " " + spellings[k].first +
                            " > " + out + ".txt";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const std::string text = read_text(d / (out + ".txt"));
    INFO(spellings[k].first << "\n" << text);
    for (const std::string& echo : spellings[k].second) CHECK(text.find(echo) != std::string::npos);
    CHECK(text.find("0.0055 m") == std::string::npos);
  }
  for (const char* csv : {"breakage_probability.csv", "t_values.csv", "repeated_impacts.csv", "primary_progeny.csv"}) {
    INFO(csv);
    CHECK(read_text(d / "m0" / csv) == read_text(d / "m1" / csv));
  }
}

TEST_CASE("oredem run with no thread binding set prints only its own lines, not Kokkos' advice", "[cli]") {
  const fs::path d = work_dir("binding");
  write_case(d / "tiny.yaml", kTiny);
  // Neither OMP_PROC_BIND nor OMP_PLACES in the child's environment (run() sets OMP_PROC_BIND).
  const std::string cmd = "cd '" + d.string() + "' && env -u OMP_PROC_BIND -u OMP_PLACES '" + std::string(OREDEM_EXE) +
                          "' run tiny.yaml --out out > all.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string text = read_text(d / "all.txt");
  INFO(text);
  CHECK(text.find("OMP_PROC_BIND") == std::string::npos);
  CHECK(text.find("Kokkos") == std::string::npos);
  CHECK(text.find("oredem run tiny.yaml: finished") != std::string::npos);
}

TEST_CASE("oredem report cut-progeny: a table per shape and x_min, one-line errors", "[cli][report]") {
  const fs::path d = work_dir("report");
  check_one_line_error(d, "report frobnicate", "unknown report 'frobnicate'");
  check_one_line_error(d, "report cut-progeny --material steel", "does not follow the Tavares model");
  check_one_line_error(d, "report cut-progeny --shape 5", "--shape");
  check_one_line_error(d, "report cut-progeny --options 0.6,1", "--options");
  check_one_line_error(d, "report cut-progeny --x-min-ratio ten", "--x-min-ratio");
  check_one_line_error(d, "report cut-progeny --parent cell", "--parent");
  check_one_line_error(d, "report cut-progeny --correction 1,2", "--correction");
  check_one_line_error(d, "report cut-progeny --ratios 2,x", "--ratios");
  // One shape and two x_min ratios: two rows, each with the requested and the measured percent
  // passing at the same sizes.
  const std::string cmd = "cd '" + d.string() + "' && '" + std::string(OREDEM_EXE) +
                          "' report cut-progeny --material copper_ore --shape 1 --x-min-ratio 10,22 --breakages 3 > table.txt";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::istringstream table(read_text(d / "table.txt"));
  std::string line;
  int rows = 0, req = 0, got = 0;
  while (std::getline(table, line)) {
    rows += line.rfind("copper_ore, shape #1, x_min = d/", 0) == 0 && line.find("3 cuts") != std::string::npos;
    req += line.rfind("   req:", 0) == 0;
    got += line.rfind("   got:", 0) == 0;
  }
  CHECK(rows == 2);
  CHECK(req == 2);
  CHECK(got == 2);
}

TEST_CASE("oredem run: a tiny case writes frames, series and a checkpoint", "[cli]") {
  const fs::path d = work_dir("tiny");
  write_case(d / "tiny.yaml", kTiny);
  const Result r = run(d, "run tiny.yaml --out out --quiet");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const fs::path out = d / "out";
  for (const char* f : {"particles_000000.h5", "particles_000004.h5", "walls_000000.h5", "particles.xmf", "walls.xmf",
                        "centres.xmf", "series.csv", "checkpoint.h5", "size_distribution.csv",
                        "size_distribution_mass.csv"})
    CHECK(fs::is_regular_file(out / f));
  CHECK_FALSE(fs::exists(out / "particles_000005.h5"));
  const std::string series = read_text(out / "series.csv");
  const std::string header = series.substr(0, series.find('\n'));
  std::string expected = "time_s,translational_kinetic_energy_J,rotational_kinetic_energy_J,kinetic_energy_J,"
                         "potential_energy_J,absorbed_energy_J,wall_work_J,particles,particle_mass_kg,fines_mass_kg,"
                         "fines_energy_J,breakage_events,timestep_s";
  for (const char* w : {"box", "plate"})
    for (const char* k : {"force_x_N", "force_y_N", "force_z_N", "torque_x_N_m", "torque_y_N_m", "torque_z_N_m",
                          "spin_torque_N_m", "power_W", "work_J"})
      expected += std::string(",wall_") + w + "_" + k;
  // Then the mass balance (io/FeedSeries.hpp), in all and for the one particle material.
  for (const char* prefix : {"mass_", "ore_mass_"}) {
    for (const char* k : {"initial_kg", "fed_kg", "in_dem_kg", "fines_kg", "discharged_kg", "lost_kg", "balance_residual"})
      expected += std::string(",") + prefix + k;
    if (std::string(prefix) == "mass_") expected += ",lost_particles";
  }
  CHECK(header == expected);
  int rows = 0;
  for (char c : series) rows += c == '\n';
  CHECK(rows == 1 + 5);  // header, t = 0 and every 2.5 ms to 10 ms
  const std::string xmf = read_text(out / "particles.xmf");
  CHECK(xmf.find("particles_000004.h5") != std::string::npos);
  CHECK(read_particles(out / "checkpoint.h5").slots == 12);

  // Default output folder: out/<case name>.
  REQUIRE(run(d, "run tiny.yaml --quiet").code == 0);
  CHECK(fs::is_regular_file(d / "out" / "tiny" / "series.csv"));
}

TEST_CASE("oredem run: a restarted run ends bit-identical to an uninterrupted one", "[cli]") {
  const fs::path d = work_dir("restart");
  write_case(d / "full.yaml", kTiny);
  write_case(d / "half.yaml", replaced(kTiny, "duration: 0.01 s", "duration: 0.005 s"));
  REQUIRE(run(d, "run full.yaml --out full --quiet").code == 0);
  REQUIRE(run(d, "run half.yaml --out split --quiet --checkpoint-every 1ms").code == 0);
  const Result r = run(d, "run full.yaml --out split --quiet --restart split/checkpoint.h5");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);

  const Particles a = read_particles(d / "full" / "checkpoint.h5");
  const Particles b = read_particles(d / "split" / "checkpoint.h5");
  REQUIRE(a.slots == 12);
  CHECK(b.slots == a.slots);
  CHECK(same_bits(a.x, b.x));
  CHECK(same_bits(a.v, b.v));
  CHECK(same_bits(a.w, b.w));
  CHECK(same_bits(a.q, b.q));
  // The series continues where the checkpoint left it: the same rows as the uninterrupted run.
  CHECK(read_text(d / "full" / "series.csv") == read_text(d / "split" / "series.csv"));
  CHECK(fs::is_regular_file(d / "split" / "particles_000004.h5"));
  CHECK(read_text(d / "split" / "particles.xmf").find("particles_000004.h5") != std::string::npos);
}

/// A feed case: an inlet of two materials and two shapes into a box whose floor has a hole, an
/// outlet below it and a sensor across the box.
const std::string kFeed = R"(# feed and discharge
materials:
  ore: { density: 2930 kg/m3, young_modulus: 1e7 Pa, breakage: unbreakable }
  heavy: { density: 4500 kg/m3, young_modulus: 1e7 Pa, breakage: unbreakable }
  steel: { density: 7800 kg/m3, young_modulus: 1e9 Pa, breakage: unbreakable }
pairs:
  - { materials: [ore, ore], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [ore, heavy], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [heavy, heavy], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [ore, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [heavy, steel], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }
  - { materials: [steel, steel], static_friction: 0.3, dynamic_friction: 0.3, restitution: 0.3 }
settings:
  duration: 0.06 s
  output_interval: 0.01 s
  seed: 9
shapes:
  ore: { type: generated, preset: 1 }
  ball: { type: sphere }
walls:
  floor:
    material: steel
    mesh: { type: annulus, centre: [0, 0, 0], normal: [0, 0, 1], inner_radius: 8 mm, outer_radius: 30 mm }
  side: { material: steel, mesh: { type: cylinder, radius: 30 mm, height: 60 mm } }
inlets:
  top:
    area: { disc: { centre: [0, 0, 50 mm], normal: [0, 0, -1], radius: 20 mm } }
    mass_rate: 0.1 kg/s
    sizes: { classes: [[3 mm, 4 mm, 0.5], [4 mm, 5 mm, 0.5]] }
    shape: [{ name: ore, fraction: 0.5 }, { name: ball, fraction: 0.5 }]
    blend: [{ material: ore, fraction: 0.7 }, { material: heavy, fraction: 0.3 }]
    velocity: [0, 0, -1 m/s]
outlets:
  hole: { half_space: { point: [0, 0, -10 mm], normal: [0, 0, -1] } }
sensors:
  middle: { point: [0, 0, 20 mm], normal: [0, 0, -1] }
)";

TEST_CASE("oredem run: a feed case restarted mid-feed ends bit-identical; its ledger closes; bad entries give one line",
          "[cli][feed]") {
  const fs::path d = work_dir("feed");
  write_case(d / "full.yaml", kFeed);
  write_case(d / "half.yaml", replaced(kFeed, "duration: 0.06 s", "duration: 0.03 s"));
  const Result full = run(d, "run full.yaml --out full --quiet");
  INFO("stderr: " << full.err);
  REQUIRE(full.code == 0);
  CHECK(full.err.empty());  // a feasible rate: no inlet blocked, nothing lost
  REQUIRE(run(d, "run half.yaml --out split --quiet").code == 0);
  const Result r = run(d, "run full.yaml --out split --quiet --restart split/checkpoint.h5");
  INFO("restart stderr: " << r.err);
  REQUIRE(r.code == 0);
  const Particles a = read_particles(d / "full" / "checkpoint.h5");
  const Particles b = read_particles(d / "split" / "checkpoint.h5");
  CHECK(a.slots > 30);  // the inlet fed, and fed after the restart too (below)
  CHECK(b.slots == a.slots);
  CHECK(same_bits(a.x, b.x));
  CHECK(same_bits(a.v, b.v));
  CHECK(same_bits(a.q, b.q));
  for (const char* f : {"series.csv", "discharge.csv", "crossings.csv", "product_size_distribution.csv"})
    CHECK(read_text(d / "full" / f) == read_text(d / "split" / f));

  // The ledger's residual column is round-off at every row; something was fed after the
  // restart's time and something discharged.
  std::istringstream series(read_text(d / "full" / "series.csv"));
  std::string line;
  std::getline(series, line);
  std::vector<std::string> columns;
  {
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');) columns.push_back(c);
  }
  auto column = [&columns](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    REQUIRE(it != columns.end());
    return static_cast<std::size_t>(it - columns.begin());
  };
  const std::size_t residual = column("mass_balance_residual"), fed = column("inlet_top_fed_kg"),
                    out = column("mass_discharged_kg"), time = column("time_s");
  double fed_at_half = -1, fed_end = 0, discharged = 0;
  int rows = 0;
  while (std::getline(series, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) v.push_back(std::stod(c));
    REQUIRE(v.size() == columns.size());
    CHECK(std::fabs(v[residual]) < 1e-12);
    if (std::fabs(v[time] - 0.03) < 1e-4) fed_at_half = v[fed];
    fed_end = v[fed];
    discharged = v[out];
    ++rows;
  }
  CHECK(rows == 7);
  CHECK(fed_end > fed_at_half);
  CHECK(fed_at_half > 0);
  CHECK(discharged > 0);

  // Bad entries: one line with the file, the line and the key, exit code 2.
  write_case(d / "table.yaml", replaced(kFeed, "[[3 mm, 4 mm, 0.5], [4 mm, 5 mm, 0.5]]", "[[4 mm, 5 mm, 0.5], [3 mm, 4 mm, 0.5]]"));
  check_one_line_error(d, "run table.yaml", "table.yaml:29: key 'inlets.top.sizes.classes");
  write_case(d / "blend.yaml", replaced(kFeed, "fraction: 0.3 }]", "fraction: 0.4 }]"));
  check_one_line_error(d, "run blend.yaml", "blend.yaml:31: key 'inlets.top.blend");
  write_case(d / "outside.yaml", replaced(kFeed, "centre: [0, 0, 50 mm]", "centre: [0, 0, 500 mm]"));
  check_one_line_error(d, "run outside.yaml", "outside.yaml:27: key 'inlets.top.area");
  write_case(d / "unit.yaml", replaced(kFeed, "mass_rate: 0.1 kg/s", "mass_rate: 0.1 m/s"));
  check_one_line_error(d, "run unit.yaml", "unit.yaml:28: key 'inlets.top.mass_rate'");
  // Found when the scene is built: the inlet's largest particles do not fit its area.
  write_case(d / "small.yaml", replaced(kFeed, "radius: 20 mm }", "radius: 2 mm }"));
  check_one_line_error(d, "run small.yaml --quiet", "small.yaml:27: key 'inlets.top.area'");
}

TEST_CASE("oredem run: the shipped breakage example keeps its mass in particles plus tracked fines", "[cli][breakage]") {
  const fs::path d = work_dir("impact_breakage");
  const std::string example = std::string(OREDEM_SOURCE_DIR) + "/cases/examples/impact_breakage.yaml";
  const Result r = run(d, "run " + example + " --out out --quiet");
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  // series.csv: particle_mass_kg + fines_mass_kg is the initial mass on every row; breakage happened.
  std::istringstream series(read_text(d / "out" / "series.csv"));
  std::string line;
  REQUIRE(std::getline(series, line));
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  auto column = [&header](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    REQUIRE(it != header.end());
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_mass = column("particle_mass_kg"), c_fines = column("fines_mass_kg"),
                    c_events = column("breakage_events"), c_n = column("particles");
  const std::size_t c_ke = column("kinetic_energy_J"), c_pe = column("potential_energy_J"),
                    c_fines_e = column("fines_energy_J"), c_absorbed = column("absorbed_energy_J"),
                    c_work = column("wall_work_J");
  double m0 = -1, last_events = 0, last_fines = 0, last_n = 0, e0 = 0, ke0 = 0, last_fines_e = 0, worst = 0;
  int rows = 0;
  while (std::getline(series, line)) {
    std::vector<double> v;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) v.push_back(std::stod(c));
    REQUIRE(v.size() == header.size());
    const double m = v[c_mass] + v[c_fines];
    // The energy balance: the walls' work = the change of kinetic + potential energy, the
    // fines' included, + the contacts' absorbed energy.
    const double e = v[c_ke] + v[c_pe] + v[c_fines_e];
    if (m0 < 0) {
      m0 = m;
      e0 = e;
      ke0 = v[c_ke];
    }
    CHECK(m == Approx(m0).epsilon(1e-12));
    worst = std::max(worst, std::abs(v[c_work] - (e - e0) - v[c_absorbed]));
    last_fines_e = v[c_fines_e];
    last_events = v[c_events];
    last_fines = v[c_fines];
    last_n = v[c_n];
    ++rows;
  }
  CHECK(rows >= 15);
  CHECK(last_events > 10);      // about half of the 64 particles break at 312 J/kg
  CHECK(last_n > 64);           // fragments replaced them
  CHECK(last_fines > 0);        // and some cells went below x_min
  CHECK(last_fines_e > 0);      // taking energy with them
  // It closes to about 1e-7 of the impact's kinetic energy (the contact work is summed with the
  // step's mean velocities: an error of second order in dt); 1e-5 leaves room for other thread
  // counts and compilers and still fails if the fines' energy (about 2e-4 of it) were left out.
  INFO("worst energy imbalance " << worst << " J of " << ke0 << " J, fines took " << last_fines_e << " J");
  CHECK(ke0 > 0);
  CHECK(last_fines_e > 10 * 1e-5 * ke0);
  CHECK(worst <= 1e-5 * ke0);
  // The size distribution ends at 100% passing and includes the fines.
  const std::string psd = read_text(d / "out" / "size_distribution.csv");
  CHECK(psd.rfind("sieve_mm,all,copper_ore,copper_ore/particles0\n", 0) == 0);
  CHECK(fs::is_regular_file(d / "out" / "size_distribution_mass.csv"));
}

TEST_CASE("oredem run without --quiet shows progress: simulated time, steps per second and an ETA", "[cli][progress]") {
  // Progress lines come every ~2 s of wall time, so the run is made far longer than that (10 s
  // simulated: minutes of wall time) and stopped by a signal once the first line is out.
  const fs::path d = work_dir("progress");
  const double duration = 10;  // s, as in the case below
  write_case(d / "long.yaml",
             replaced(replaced(kTiny, "duration: 0.01 s", "duration: 10 s"), "output_interval: 0.0025 s", "output_interval: 1 s"));
  Child child(d, {"run", "long.yaml", "--out", "out"});
  const std::regex progress(R"(oredem: t = (\S+) / (\S+) s \((\S+)%\), step (\d+), (\S+) steps/s, (\S+) particle-steps/s, )"
                            R"((\d+) particles, (\d+) breakages, ETA (\d+):(\d\d):(\d\d)\n)");
  std::smatch m;
  std::string err;
  const bool shown = wait_until(
      [&] {
        err = child.err();
        return std::regex_search(err, m, std::regex(R"(oredem: t = [^\n]*\n)"));
      },
      60);
  INFO("stderr: " << err);
  REQUIRE(shown);  // no progress line within 60 s
  child.signal(SIGINT);
  const int status = child.wait(60);
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 130));

  // The start line, then the progress line with its numbers.
  CHECK(err.rfind("oredem: run long.yaml: 12 particles, ", 0) == 0);
  CHECK(err.find("timestep 2e-06 s (shorter once fragments appear), about 5000000 steps to 10 s\n") != std::string::npos);
  REQUIRE(std::regex_search(err, m, progress));
  const double t = std::stod(m[1]), end = std::stod(m[2]), percent = std::stod(m[3]);
  const double step = std::stod(m[4]), rate = std::stod(m[5]), particle_rate = std::stod(m[6]);
  const double eta = 3600.0 * std::stod(m[9]) + 60.0 * std::stod(m[10]) + std::stod(m[11]);
  CHECK(end == duration);
  CHECK(t > 0);
  CHECK(t < duration);
  CHECK(std::abs(percent - 100 * t / duration) <= 0.051);  // printed with one decimal
  CHECK(step == Approx(t / 2e-6).epsilon(1e-5));           // a fixed 2 us timestep
  CHECK(rate > 0);
  CHECK(particle_rate == Approx(12 * rate).epsilon(1e-3));
  CHECK(std::stoi(m[7]) == 12);
  CHECK(std::stoi(m[8]) == 0);
  // The ETA is the remaining simulated time at the rate so far: elapsed = step / rate (from
  // step 0), rate of simulated time = t / elapsed. Rounded to 1 s; rate has 4 digits.
  const double expected_eta = (duration - t) * (step / rate) / t;
  CHECK(std::abs(eta - expected_eta) <= 1 + 1e-3 * expected_eta);
}

TEST_CASE("oredem run: SIGINT and SIGTERM stop a run with a checkpoint; --restart ends bit-identical", "[cli][signal]") {
  const fs::path d = work_dir("signal");
  // 20000 steps (about 3 s on 2 threads): long enough that a signal sent once the first frame
  // after t = 0 is out lands mid-run; frames every 0.5 ms so that comes early.
  const std::string text = replaced(replaced(kTiny, "duration: 0.01 s", "duration: 0.04 s"), "output_interval: 0.0025 s",
                                    "output_interval: 0.0005 s");
  write_case(d / "sig.yaml", text);
  REQUIRE(run(d, "run sig.yaml --out full --quiet").code == 0);
  const Particles full = read_particles(d / "full" / "checkpoint.h5");
  REQUIRE(full.slots == 12);
  const std::string full_series = read_text(d / "full" / "series.csv");

  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string name = sig == SIGINT ? "int" : "term";
    {
      INFO("signal SIG" << (sig == SIGINT ? "INT" : "TERM"));
      const fs::path out = d / name;
      Child child(d, {"run", "sig.yaml", "--out", name, "--quiet"});
      // The frame at 0.5 ms is written inside the step loop, after the handlers are installed.
      const bool stepping = wait_until([&] { return fs::exists(out / "particles_000001.h5"); }, 60);
      INFO("stderr: " << child.err());
      REQUIRE(stepping);  // the run never reached its second frame within 60 s
      child.signal(sig);
      const int status = child.wait(60);
      REQUIRE(status != -1);  // it did not exit within 60 s of the signal
      CHECK_FALSE(WIFSIGNALED(status));
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 130);
      const std::string said = child.out();
      CHECK(said.find("stopped by a signal") != std::string::npos);
      CHECK(said.find("continue with: oredem run sig.yaml --out " + name + " --restart " + name + "/checkpoint.h5") !=
            std::string::npos);
      CHECK(child.err().empty());

      // Stopped halfway: the checkpoint is at a time before the end, with all 12 particles.
      REQUIRE(fs::is_regular_file(out / "checkpoint.h5"));
      const double stopped_at = checkpoint_time(out / "checkpoint.h5");
      CHECK(stopped_at > 0);
      CHECK(stopped_at < 0.04);
      CHECK(read_particles(out / "checkpoint.h5").slots == 12);

      const Result r = run(d, "run sig.yaml --out " + name + " --quiet --restart " + name + "/checkpoint.h5");
      INFO("restart stderr: " << r.err);
      REQUIRE(r.code == 0);
      const Particles b = read_particles(out / "checkpoint.h5");
      CHECK(b.slots == full.slots);
      CHECK(same_bits(full.x, b.x));
      CHECK(same_bits(full.v, b.v));
      CHECK(same_bits(full.w, b.w));
      CHECK(same_bits(full.q, b.q));
      CHECK(read_text(out / "series.csv") == full_series);
    }
  }
}

TEST_CASE("oredem run: random placement fills its region without overlaps, the same for the same seed", "[cli]") {
  // A lattice layer at the bottom and 120 randomly placed particles (shape mix, size range) in a
  // region overlapping it; no gravity and no velocity, so after a few steps without contact the
  // checkpoint holds the placed centres. Every bounding sphere must lie in its generator's box and
  // meet no other particle's, and the seed must decide the placement.
  std::string text = replaced(kTiny, "duration: 0.01 s", "duration: 2e-5 s");
  text = replaced(text, "output_interval: 0.0025 s", "output_interval: 1e-5 s");
  text = replaced(text, "  seed: 5\n", "  seed: 5\n  gravity: [0, 0, 0]\n");
  // The lattice keeps kTiny's region (the box below); the random generator fills the same box.
  text = replaced(text, "    count: 12\n    velocity: [0, 0, -0.3 m/s]\n",
                  "    count: 12\n"
                  "  - type: random\n"
                  "    shape: [{ name: ore, fraction: 0.5 }, { name: ball, fraction: 0.5 }]\n"
                  "    material: ore\n"
                  "    size_range: [2 mm, 3 mm]\n"
                  "    region: { box: { min: [-11, -11, 1.5 mm], max: [11, 11, 19 mm] } }\n"
                  "    count: 120\n");
  const fs::path d = work_dir("random");
  write_case(d / "a.yaml", text);
  write_case(d / "b.yaml", text);
  write_case(d / "c.yaml", replaced(text, "seed: 5", "seed: 6"));
  write_case(d / "full.yaml", replaced(text, "count: 120", "count: 2000"));
  for (const char* name : {"a", "b", "c"}) {
    const Result r = run(d, std::string("run ") + name + ".yaml --out " + name + " --quiet");
    INFO(name << ": " << r.err);
    REQUIRE(r.code == 0);
  }
  oredem::ParticleStore particles;
  oredem::ShapeStore shapes;
  oredem::read_checkpoint((d / "a" / "checkpoint.h5").string(), particles, shapes);
  const int n = particles.num_slots();
  REQUIRE(n == 132);
  const auto x = host(particles.position, n);
  const auto shape = host(particles.shape, n);
  const oredem::HostShapeAccessor acc = shapes.host_accessor();
  const double lo[3] = {-0.011, -0.011, 0.0015}, hi[3] = {0.011, 0.011, 0.019};
  int outside = 0, overlapping = 0;
  for (int i = 0; i < n; ++i) {
    const double r = acc.bounding_radius(shape[i]);
    for (int k = 0; k < 3; ++k) outside += x[i][k] - r < lo[k] - 1e-12 || x[i][k] + r > hi[k] + 1e-12;
    for (int j = 0; j < i; ++j) {
      const double reach = r + acc.bounding_radius(shape[j]);
      overlapping += oredem::norm2(x[i] - x[j]) < reach * reach;
    }
  }
  CHECK(outside == 0);
  CHECK(overlapping == 0);
  const Particles a = read_particles(d / "a" / "checkpoint.h5");
  const Particles b = read_particles(d / "b" / "checkpoint.h5");
  const Particles c = read_particles(d / "c" / "checkpoint.h5");
  CHECK(same_bits(a.x, b.x));
  CHECK_FALSE(same_bits(a.x, c.x));
  // Too many for the region: one line at the region's line, saying how far it got.
  const Result r = run(d, "run full.yaml --quiet");
  INFO(r.err);
  CHECK(r.code == 2);
  const std::size_t region = text.find("    region:", text.find("type: random"));
  const long line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(region), '\n');
  CHECK(r.err.find("full.yaml:" + std::to_string(line) + ": key 'particles[1].region': random placement put ") !=
        std::string::npos);
  CHECK(r.err.find("of count 2000 particles in the region") != std::string::npos);
}

TEST_CASE("oredem run --resume: a fragmentation case run in pieces gives the whole run's result", "[cli][resume]") {
  // Two energies, 8 originals each, 4 per run: 4 runs. Run 2 and 4's records are taken away, as
  // if the process had been stopped in them; --resume keeps runs 1 and 3 and runs the others.
  const fs::path dir = work_dir("resume");
  const std::string materials = std::string(OREDEM_SOURCE_DIR) + "/cases/materials.yaml";
  const std::string text = "materials_file: " + materials + R"(
verification:
  type: drop_weight_fragmentation
  material: copper_ore
  size_range: [4.75 mm, 6.30 mm]
  shape: { preset: 1, seed: 7 }
  energies: [750, 1500 J/kg]
  particles_per_energy: 8
  stations_per_run: 4
  seed: 13
  min_size: 0.55 mm
  plate_material: steel
  weight_mass_ratio: 50
  gap: 0.05
)";
  write_case(dir / "frag.yaml", text);
  REQUIRE(run(dir, "run frag.yaml --out whole --quiet").code == 0);
  for (int k = 0; k < 4; ++k) REQUIRE(fs::exists(dir / "whole" / "runs" / ("run_" + std::to_string(k) + ".bin")));
  fs::create_directories(dir / "pieces");
  fs::copy(dir / "whole" / "runs", dir / "pieces" / "runs");
  fs::remove(dir / "pieces" / "runs" / "run_1.bin");
  fs::remove(dir / "pieces" / "runs" / "run_3.bin");
  const Result resumed = run(dir, "run frag.yaml --out pieces --resume");
  INFO("stderr: " << resumed.err);
  REQUIRE(resumed.code == 0);
  CHECK(resumed.err.find("(run 1 of 4: 750 J/kg): kept from") != std::string::npos);
  CHECK(resumed.err.find("(run 3 of 4: 1500 J/kg): kept from") != std::string::npos);
  CHECK(resumed.err.find("(run 2 of 4: 750 J/kg): done") != std::string::npos);
  for (const char* f : {"verification.csv", "particles.csv", "verification_curve.csv"}) {
    INFO(f);
    const std::string a = read_text(dir / "whole" / f), b = read_text(dir / "pieces" / f);
    CHECK(!a.empty());
    CHECK(a == b);
  }
  // Records of another set of runs are refused, with what to do.
  write_case(dir / "frag2.yaml", replaced(text, "stations_per_run: 4", "stations_per_run: 8"));
  const Result other = run(dir, "run frag2.yaml --out pieces --resume --quiet");
  CHECK(other.code != 0);
  CHECK(other.err.find("remove") != std::string::npos);
  // --resume is not the restart of an ordinary run.
  write_case(dir / "tiny.yaml", kTiny);
  check_one_line_error(dir, "run tiny.yaml --resume", "--resume is for a fragmentation verification case");
}

// `oredem run`: a DEM run of a case file, with frames for ParaView, a CSV series, checkpoints
// and restarts.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

#include "apps/Cli.hpp"
#include "apps/Commands.hpp"
#include "cases/scene/CaseScene.hpp"
#include "cases/verification/driver/Verification.hpp"
#include "core/Units.hpp"
#include "io/CaseFile.hpp"
#include "io/Checkpoint.hpp"
#include "io/RunOutput.hpp"
#include "io/RunCheckpoint.hpp"
#include "engine/Simulation.hpp"

// Last: <signal.h> defines si_value, a parameter name in core/Units.hpp.
#include <csignal>

namespace oredem::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kRunUsage =
    "usage: oredem run CASE.yaml [--out DIR] [--restart CHECKPOINT] [--checkpoint-every T] [--resume] [--quiet]\n"
    "  CASE.yaml             the case file (schema: io/CaseFile.hpp; examples: cases/examples/)\n"
    "  --out DIR             output folder (default out/<case name>): particles_*.h5 + particles.xmf,\n"
    "                        walls_*.h5 + walls.xmf, centres.xmf, series.csv, checkpoint.h5\n"
    "  --restart CHECKPOINT  continue from a checkpoint.h5 of this case to its duration, appending\n"
    "                        to the frames and series.csv in DIR\n"
    "  --checkpoint-every T  also write DIR/checkpoint.h5 every T of simulated time, e.g. 0.1s\n"
    "                        (it is always written at the end and on SIGINT/SIGTERM)\n"
    "  --resume              a fragmentation verification case: keep the runs already done in\n"
    "                        DIR/runs/ and run the others (the result is that of one whole run)\n"
    "  --quiet               no progress lines on stderr\n"
    "Threads: OMP_NUM_THREADS.\n";

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

std::string clock(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

struct RunOptions {
  std::string case_file, out_dir, restart;
  double checkpoint_every = 0;
  bool quiet = false;
};

/// Fed, held, discharged and lost, per material and in all, and the ledger's closure.
void print_feed_summary(const Simulation& sim, const io::CaseDescription& c) {
  if (sim.num_inlets() == 0 && sim.outlet_names().empty() && sim.lost_count() == 0) return;
  const MassBalance b = sim.mass_balance();
  std::printf("  mass balance (kg): initial + fed = in the DEM + tracked fines + discharged + lost\n");
  auto row = [&](const char* name, int m) {
    auto v = [&](const std::vector<double>& x) { return m < 0 ? b.total(x) : x[m]; };
    std::printf("    %-16s %.9g + %.9g = %.9g + %.9g + %.9g + %.9g (residual %.2g)\n", name, v(b.initial), v(b.fed),
                v(b.in_dem), v(b.fines), v(b.discharged), v(b.lost), b.residual(m));
  };
  row("all", -1);
  for (std::size_t m = 0; m < c.materials.materials.size(); ++m)
    if (b.initial[m] + b.fed[m] > 0) row(c.materials.materials[m].name.c_str(), static_cast<int>(m));
  for (int k = 0; k < sim.num_inlets(); ++k) {
    const InletProgress& p = sim.inlet_progress(k);
    const double deficit = sim.inlet_deficit(k);
    std::printf("  inlet %s: fed %lld particles, %.6g kg%s\n", sim.inlet(k).name.c_str(), p.fed_count, p.fed_mass,
                deficit > (sim.inlet(k).schedule.by_count ? 1.0 : sim.inlet(k).composition.mean_particle_mass())
                    ? (", still owing " + std::to_string(deficit) + (sim.inlet(k).schedule.by_count ? " particles" : " kg") +
                       " (blocked)").c_str()
                    : "");
  }
  if (sim.lost_count() > 0)
    std::printf("  warning: %lld particles were lost (left the domain); they are in discharge.csv with exit 'lost'\n",
                sim.lost_count());
}

int run_case(const io::CaseDescription& c, const RunOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  Simulation sim(c.materials, scene::simulation_settings(c));
  scene::SceneCounts counts;
  RunProgress run;
  SimulationSnapshot snapshot;
  const bool restart = !o.restart.empty();
  if (restart) {
    CheckpointExtras extras;
    try {
      read_checkpoint(o.restart, sim.particles(), sim.shapes(), &extras);
    } catch (const std::runtime_error& e) {
      throw CliError(std::string("run: --restart: ") + e.what());
    }
    try {
      snapshot = run_snapshot_from(extras, run, o.restart);
    } catch (const std::runtime_error& e) {
      throw CliError(std::string("run: ") + e.what());
    }
    counts.particles = sim.particles().num_alive();
    counts.shapes = sim.shapes().num_shapes();
  } else {
    counts = scene::add_case_particles(c, sim);
  }
  scene::add_case_walls(c, sim);
  scene::add_case_feed(c, sim);
  sim.prepare();
  if (restart) {
    try {
      sim.restore(snapshot);
    } catch (const std::invalid_argument& e) {
      throw CliError("run: --restart " + o.restart + " does not fit " + c.file + ": " + e.what());
    }
  } else {
    scene::check_timestep(c, sim);
  }

  // Output and checkpoints are scheduled in simulated time: the timestep shrinks when breakage
  // makes smaller particles. Frame k is at k x output_interval (to the step that reaches it).
  const double dt = sim.timestep();
  const double duration = c.settings.duration, interval = c.settings.output_interval;
  // A small fraction of a step: times within it of a target count as reaching it.
  auto reached = [&sim](double target) { return sim.time() >= target - 1e-6 * sim.timestep(); };
  auto steps_to = [&sim](double target) {
    return std::max(1LL, static_cast<long long>(std::ceil((target - sim.time()) / sim.timestep() - 1e-6)));
  };
  const fs::path dir(o.out_dir);
  const std::string checkpoint_path = (dir / "checkpoint.h5").string();

  std::error_code made;
  fs::create_directories(dir, made);
  if (!fs::is_directory(dir)) throw CliError("run: cannot create the output folder " + o.out_dir);
  // The outputs (io/RunOutputs.cpp), each resumed on a restart from its progress in the checkpoint.
  std::vector<std::unique_ptr<io::RunOutput>> outputs = io::make_run_outputs();
  const io::RunOutputContext context{c, o.out_dir, o.quiet};
  for (auto& output : outputs) {
    const auto saved = run.outputs.find(output->name());
    const std::vector<long long> none;
    const std::vector<long long>* resume = restart ? (saved != run.outputs.end() ? &saved->second : &none) : nullptr;
    try {
      output->open(sim, context, resume);
    } catch (const std::exception& e) {
      throw CliError(std::string("run: ") + (restart ? "--restart: " : "") + "output " + output->name() + ": " + e.what());
    }
  }
  long long frames = restart ? run.frames : 0;

  double last_output_time = -1;
  auto write_output = [&] {
    last_output_time = sim.time();
    for (auto& output : outputs) output->frame(sim);
    ++frames;
  };
  auto write_state = [&] {
    RunProgress p;
    p.frames = frames;
    for (const auto& output : outputs) p.outputs[output->name()] = output->progress();
    write_checkpoint(checkpoint_path, sim.particles(), sim.shapes(), run_checkpoint_extras(sim.snapshot(), p, c.name));
  };

  const long long start_steps = sim.steps();
  const double start_time = sim.time();
  if (!o.quiet)
    std::fprintf(stderr, "oredem: run %s: %d particles, %d shapes, %d walls, timestep %.4g s (shorter once fragments "
                 "appear), about %.0f steps to %.6g s%s\n",
                 c.file.c_str(), counts.particles, counts.shapes, sim.walls().num_walls(), dt,
                 std::ceil((duration - sim.time()) / dt), duration, restart ? " (restarted)" : "");
  if (!restart) write_output();
  // The next frame: the frames written so far are at 0, interval, 2 interval, ...
  double next_output = static_cast<double>(frames) * interval;
  while (reached(next_output)) next_output += interval;
  double next_checkpoint = o.checkpoint_every > 0 ? (std::floor(sim.time() / o.checkpoint_every + 1e-9) + 1) * o.checkpoint_every
                                                  : std::numeric_limits<double>::infinity();

  g_stop_signal = 0;
  auto old_int = std::signal(SIGINT, on_stop_signal);
  auto old_term = std::signal(SIGTERM, on_stop_signal);
  const auto loop_start = Clock::now();
  auto last_report = loop_start;
  constexpr long long chunk = 20;  // steps between looks at the clock and the stop flag
  bool stopped = false;
  while (!reached(duration)) {
    const double target = std::min({duration, next_output, next_checkpoint});
    sim.step(static_cast<int>(std::min(chunk, steps_to(target))));
    if (reached(next_output)) {
      write_output();
      while (reached(next_output)) next_output += interval;
    }
    if (reached(next_checkpoint) && !reached(duration)) {
      write_state();
      while (reached(next_checkpoint)) next_checkpoint += o.checkpoint_every;
    }
    for (const std::string& w : sim.take_warnings()) std::fprintf(stderr, "oredem: warning: %s\n", w.c_str());
    if (g_stop_signal) {
      stopped = true;
      break;
    }
    const auto now = Clock::now();
    if (!o.quiet && std::chrono::duration<double>(now - last_report).count() >= 2.0) {
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - loop_start).count();
      const double rate = (sim.steps() - start_steps) / elapsed;
      const double sim_rate = (sim.time() - start_time) / elapsed;  // simulated s per wall s
      std::fprintf(stderr,
                   "oredem: t = %.6g / %.6g s (%.1f%%), step %lld, %.4g steps/s, %.4g particle-steps/s, %d particles, "
                   "%lld breakages, ETA %s\n",
                   sim.time(), duration, 100.0 * sim.time() / duration, static_cast<long long>(sim.steps()), rate,
                   rate * sim.particles().num_alive(), sim.particles().num_alive(),
                   static_cast<long long>(sim.breakage_events()), clock((duration - sim.time()) / sim_rate).c_str());
    }
  }
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  // The final state is always in a frame, a series row and the checkpoint.
  if (!stopped && sim.steps() > start_steps && last_output_time != sim.time()) write_output();
  write_state();
  for (auto& output : outputs) output->finish(sim);

  const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  std::printf("oredem run %s: %s at t = %.6g s after %lld steps (%lld this run), %d particles, %d neighbour-list "
              "builds, %.3g s wall time; results in %s\n",
              c.file.c_str(), stopped ? "stopped by a signal" : "finished", sim.time(), static_cast<long long>(sim.steps()),
              static_cast<long long>(sim.steps() - start_steps), sim.particles().num_alive(), sim.rebuilds(), wall_s,
              o.out_dir.c_str());
  for (const std::string& w : sim.take_warnings()) std::fprintf(stderr, "oredem: warning: %s\n", w.c_str());
  print_feed_summary(sim, c);
  if (sim.late_rebuilds() > 0)
    std::printf("  warning: %lld times the neighbour lists were found outrun at a check, %lld steps in all, in which a "
                "contact may have been missed (a body sped up faster than the check interval allowed for: "
                "Simulation::lists_outrun)\n",
                static_cast<long long>(sim.late_rebuilds()), static_cast<long long>(sim.late_rebuild_steps()));
  if (stopped) {
    std::printf("  continue with: oredem run %s --out %s --restart %s\n", c.file.c_str(), o.out_dir.c_str(),
                checkpoint_path.c_str());
    return 130;
  }
  return 0;
}

}  // namespace

int run_command(int argc, char** argv) {
  Options opt("run", argc, argv, 2, {"out", "restart", "checkpoint-every"}, {"quiet", "resume", "help"}, 1);
  if (opt.flag("help")) {
    std::fputs(kRunUsage, stdout);
    return 0;
  }
  if (opt.positional().empty()) throw CliError("run: missing the case file (usage: oredem run CASE.yaml [options]; see --help)");
  RunOptions o;
  o.case_file = opt.positional()[0];
  o.quiet = opt.flag("quiet");
  if (opt.has("checkpoint-every")) {
    o.checkpoint_every = opt.quantity("checkpoint-every", static_cast<int>(Quantity::time));
    if (!(o.checkpoint_every > 0)) throw CliError("run: option --checkpoint-every: must be positive");
  }
  o.restart = opt.get("restart", "");
  std::error_code ec;
  if (!o.restart.empty() && !fs::is_regular_file(o.restart, ec))
    throw CliError("run: option --restart: no such file " + o.restart);

  // A breakage verification case (a `verification:` section) has its own driver.
  if (verification::is_verification_case(o.case_file)) {
    if (!o.restart.empty() || o.checkpoint_every > 0)
      throw CliError("run: a verification case (" + o.case_file + ") takes neither --restart nor --checkpoint-every");
    const verification::VerificationCase c = verification::read_verification_case(o.case_file);  // before Kokkos starts
    verification::VerificationOptions vo;
    vo.out_dir = opt.get("out", "");
    vo.quiet = o.quiet;
    vo.resume = opt.flag("resume");
    int kokkos_argc = 1;
    char* kokkos_argv[] = {argv[0], nullptr};
    Kokkos::ScopeGuard kokkos(kokkos_argc, kokkos_argv);
    verification::run_verification(c, vo);
    return 0;
  }

  if (opt.flag("resume"))
    throw CliError("run: --resume is for a fragmentation verification case; continue a run with --restart CHECKPOINT");
  // The case is read (and every error in it reported) before Kokkos starts.
  const io::CaseDescription c = io::read_case_file(o.case_file);
  o.out_dir = opt.get("out", (fs::path("out") / c.name).string());

  int kokkos_argc = 1;
  char* kokkos_argv[] = {argv[0], nullptr};
  Kokkos::ScopeGuard kokkos(kokkos_argc, kokkos_argv);
  return run_case(c, o);
}

}  // namespace oredem::cli

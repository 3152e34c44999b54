// oredem command-line program: `oredem <command> [options]`.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "apps/Cli.hpp"
#include "apps/Commands.hpp"

namespace {

constexpr const char* kUsage =
    "oredem: DEM of polyhedral particles with Tavares breakage\n"
    "usage: oredem <command> [options]\n"
    "commands:\n"
    "  model   the analytical breakage model of one material and size (CSV + PNG)\n"
    "  run     a DEM run of a case file (frames for ParaView, series.csv, checkpoints)\n"
    "  report  studies printed as tables (cut-progeny: the fragmenter's progeny per shape and ore)\n"
    "run `oredem <command> --help` for its options\n";

/// Kokkos' OpenMP start prints four lines of advice when OMP_PROC_BIND is not set. With neither
/// OMP_PROC_BIND nor OMP_PLACES set, the OpenMP runtime does not bind its threads, which is also
/// what suits a shared machine (a bound thread waits for its core while others are free); so say
/// false, what the runtime does anyway, before any command starts Kokkos. A user's own binding
/// (either variable) is kept.
void default_thread_binding() {
  if (std::getenv("OMP_PROC_BIND") == nullptr && std::getenv("OMP_PLACES") == nullptr)
    ::setenv("OMP_PROC_BIND", "false", 0);
}

}  // namespace

int main(int argc, char* argv[]) {
  default_thread_binding();
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "model") return oredem::cli::model_command(argc, argv);
    if (command == "run") return oredem::cli::run_command(argc, argv);
    if (command == "report") return oredem::cli::report_command(argc, argv);
    std::fprintf(stderr, "oredem: unknown command '%s' (commands: model, run, report)\n", command.c_str());
    return 2;
  } catch (const std::exception& e) {
    // Every bad input ends here as one line: CliError, case-file errors (file:line: key ...),
    // unit errors.
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "oredem: %s\n", msg.c_str());
    return 2;
  }
}

#pragma once
/// \file
/// \brief The subcommands of the oredem program; each returns the process exit code and throws
/// CliError (or a case-file error) for bad input.

namespace oredem::cli {

/// \brief `oredem model`: the analytical Tavares model of one material and size.
int model_command(int argc, char** argv);

/// \brief `oredem run`: a DEM run of a case file (frames, series.csv, checkpoints, restart).
/// Initialises Kokkos itself (the other commands do not need it). Returns 0, or 130 when a
/// signal stopped the run (a checkpoint is written first).
int run_command(int argc, char** argv);

/// \brief `oredem report NAME`: a study printed as a table (cut-progeny).
int report_command(int argc, char** argv);

}  // namespace oredem::cli

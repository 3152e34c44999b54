#pragma once
/// \file
/// \brief The subcommands of the oredem program; each returns the process exit code and throws
/// CliError (or a case-file error) for bad input.

namespace oredem::cli {

/// \brief `oredem model`: the analytical Tavares model of one material and size.
int model_command(int argc, char** argv);

}  // namespace oredem::cli

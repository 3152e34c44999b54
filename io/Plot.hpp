#pragma once
/// \file
/// \brief Running the shipped matplotlib scripts (io/plot/*.py) that turn CSV outputs into PNGs.
/// Plotting is a convenience: callers treat a failure as a warning (the CSV files are the result).

#include <string>
#include <vector>

namespace oredem::io {

/// \brief The folder of the shipped data (cases/, io/plot/): $OREDEM_DATA_DIR when set, else the
/// source tree this program was built from.
std::string data_dir();

/// \brief io/plot/<name> under data_dir().
std::string plot_script(const std::string& name);

/// \brief Runs \p script with \p args under $OREDEM_PYTHON, else /usr/bin/python3 (Debian's
/// python3-matplotlib), else python3; arguments are shell-quoted. With \p quiet its output is
/// discarded. Returns whether it exited with 0; \p command (if given) receives the command line.
bool run_python_script(const std::string& script, const std::vector<std::string>& args, bool quiet = false,
                       std::string* command = nullptr);

}  // namespace oredem::io

#include "io/Plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace oredem::io {

namespace {

std::string python_for_plots() {
  if (const char* p = std::getenv("OREDEM_PYTHON"); p && *p) return p;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string data_dir() {
  if (const char* d = std::getenv("OREDEM_DATA_DIR"); d && *d) return d;
  return OREDEM_SOURCE_DIR;
}

std::string plot_script(const std::string& name) { return (std::filesystem::path(data_dir()) / "io" / "plot" / name).string(); }

bool run_python_script(const std::string& script, const std::vector<std::string>& args, bool quiet,
                       std::string* command) {
  std::string cmd = python_for_plots() + " " + shell_quote(script);
  for (const std::string& a : args) cmd += " " + shell_quote(a);
  if (command) *command = cmd;
  if (quiet) cmd += " >/dev/null 2>&1";
  std::fflush(stdout);
  std::fflush(stderr);
  return std::system(cmd.c_str()) == 0;
}

}  // namespace oredem::io

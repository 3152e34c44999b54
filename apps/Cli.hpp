#pragma once
/// \file
/// \brief Command-line options of the oredem subcommands: `--key value` or `--key=value`, each
/// known key declared up front, errors as one line (CliError) that main prints before exiting 2.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace oredem::cli {

/// \brief A bad command line; the message is one line, ready to print after "oredem: ".
class CliError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Parsed options of one subcommand.
class Options {
 public:
  /// \brief Parses argv[first..argc) against the keys that take a value and the flags
  /// (keys without '--'). Throws CliError for an unknown option, a missing value, a repeat,
  /// or a stray positional argument beyond \p max_positional.
  Options(const std::string& command, int argc, char** argv, int first, const std::vector<std::string>& value_keys,
          const std::vector<std::string>& flag_keys, int max_positional = 0);

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  bool flag(const std::string& key) const { return flags_.count(key) > 0; }
  /// \brief The value of a required option; CliError names it when missing.
  const std::string& required(const std::string& key) const;
  /// \brief The value of an option, or \p fallback.
  std::string get(const std::string& key, const std::string& fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  const std::string& command() const { return command_; }

  /// \brief A quantity option (e.g. "5.5mm") in SI; CliError names the option on a bad value.
  double quantity(const std::string& key, int quantity_kind) const;
  /// \brief \p si_value shown in the unit option \p key was written in: "5.5 mm" for --size 5.5mm
  /// (%g with \p significant_digits).
  std::string in_given_unit(const std::string& key, double si_value, int quantity_kind, int significant_digits = 6) const;
  /// \brief A positive integer option.
  int positive_integer(const std::string& key, int fallback) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> flags_;
  std::vector<std::string> positional_;
};

}  // namespace oredem::cli

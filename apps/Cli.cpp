#include "apps/Cli.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/Units.hpp"
#include "io/QuantityText.hpp"

namespace oredem::cli {

Options::Options(const std::string& command, int argc, char** argv, int first, const std::vector<std::string>& value_keys,
                 const std::vector<std::string>& flag_keys, int max_positional)
    : command_(command) {
  auto known = [](const std::vector<std::string>& keys, const std::string& k) {
    return std::find(keys.begin(), keys.end(), k) != keys.end();
  };
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) {
      if (static_cast<int>(positional_.size()) >= max_positional)
        throw CliError(command + ": unexpected argument '" + arg + "' (options start with --; see oredem " + command +
                       " --help)");
      positional_.push_back(arg);
      continue;
    }
    std::string key = arg.substr(2), value;
    bool has_value = false;
    if (auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
      has_value = true;
    }
    if (known(flag_keys, key)) {
      if (has_value) throw CliError(command + ": option --" + key + " takes no value");
      flags_[key] = true;
      continue;
    }
    if (!known(value_keys, key)) {
      std::string list;
      for (const auto& k : value_keys) list += " --" + k;
      for (const auto& k : flag_keys) list += " --" + k;
      throw CliError(command + ": unknown option '--" + key + "' (known:" + list + ")");
    }
    if (!has_value) {
      if (i + 1 >= argc) throw CliError(command + ": option --" + key + " needs a value");
      value = argv[++i];
    }
    if (values_.count(key)) throw CliError(command + ": option --" + key + " given twice");
    values_[key] = value;
  }
}

const std::string& Options::required(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw CliError(command_ + ": missing required option --" + key);
  return it->second;
}

std::string Options::get(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

double Options::quantity(const std::string& key, int quantity_kind) const {
  const std::string& text = required(key);
  try {
    return parse_quantity(text, static_cast<Quantity>(quantity_kind));
  } catch (const UnitError& e) {
    throw CliError(command_ + ": option --" + key + ": " + e.what());
  }
}

std::string Options::in_given_unit(const std::string& key, double si_value, int quantity_kind,
                                   int significant_digits) const {
  return io::format_in_unit(si_value, static_cast<Quantity>(quantity_kind), io::unit_part(get(key, "")),
                            significant_digits);
}

int Options::positive_integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const std::string& text = required(key);
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v <= 0 || v > 1000000000L)
    throw CliError(command_ + ": option --" + key + ": expected a positive integer, got '" + text + "'");
  return static_cast<int>(v);
}

}  // namespace oredem::cli

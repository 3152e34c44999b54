#include "io/QuantityText.hpp"

#include <cstdio>
#include <cstdlib>

namespace oredem::io {

std::string unit_part(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  std::strtod(begin, &end);
  if (end == begin) return {};
  std::string rest(end);
  const auto first = rest.find_first_not_of(" \t");
  return first == std::string::npos ? std::string() : rest.substr(first);
}

std::string format_in_unit(double si_value, Quantity q, const std::string& unit, int significant_digits) {
  const auto last = unit.find_last_not_of(" \t");
  const std::string u = last == std::string::npos ? std::string() : unit.substr(0, last + 1);
  double one = 0;  // SI value of one unit
  if (!u.empty()) {
    try {
      one = parse_quantity("1 " + u, q);
    } catch (const UnitError&) {
      one = 0;
    }
  }
  if (!(one > 0)) return format_quantity(si_value, q, significant_digits);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g %s", significant_digits, si_value / one, u.c_str());
  return buf;
}

}  // namespace oredem::io

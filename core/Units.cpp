#include "core/Units.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

namespace oredem {
namespace {

constexpr double kPi = 3.14159265358979323846;

constexpr Dimension kNone{0, 0, 0, 0};
constexpr Dimension kLength{1, 0, 0, 0};
constexpr Dimension kMass{0, 1, 0, 0};
constexpr Dimension kTime{0, 0, 1, 0};
constexpr Dimension kAngle{0, 0, 0, 1};
constexpr Dimension kEnergy{2, 1, -2, 0};
constexpr Dimension kForce{1, 1, -2, 0};
constexpr Dimension kPower{2, 1, -3, 0};
constexpr Dimension kPressure{-1, 1, -2, 0};
constexpr Dimension kPerTime{0, 0, -1, 0};

/// One symbol of the unit table: SI value of 1 symbol = coefficient * 10^exponent10.
struct UnitSymbol {
  const char* symbol;
  double coefficient;
  int exponent10;
  Dimension dimension;
};

// clang-format off
const std::array kSymbols{
  UnitSymbol{"m", 1, 0, kLength},   UnitSymbol{"mm", 1, -3, kLength}, UnitSymbol{"cm", 1, -2, kLength},
  UnitSymbol{"um", 1, -6, kLength}, UnitSymbol{"\xC2\xB5m", 1, -6, kLength}, UnitSymbol{"\xCE\xBCm", 1, -6, kLength},
  UnitSymbol{"nm", 1, -9, kLength}, UnitSymbol{"km", 1, 3, kLength},
  UnitSymbol{"kg", 1, 0, kMass},    UnitSymbol{"g", 1, -3, kMass},    UnitSymbol{"mg", 1, -6, kMass},
  UnitSymbol{"t", 1, 3, kMass},
  UnitSymbol{"s", 1, 0, kTime},     UnitSymbol{"ms", 1, -3, kTime},   UnitSymbol{"us", 1, -6, kTime},
  UnitSymbol{"\xC2\xB5s", 1, -6, kTime}, UnitSymbol{"\xCE\xBCs", 1, -6, kTime},
  UnitSymbol{"min", 60, 0, kTime},  UnitSymbol{"h", 3600, 0, kTime},
  UnitSymbol{"J", 1, 0, kEnergy},   UnitSymbol{"kJ", 1, 3, kEnergy},  UnitSymbol{"MJ", 1, 6, kEnergy},
  UnitSymbol{"Wh", 3.6, 3, kEnergy}, UnitSymbol{"kWh", 3.6, 6, kEnergy},
  UnitSymbol{"N", 1, 0, kForce},    UnitSymbol{"kN", 1, 3, kForce},   UnitSymbol{"MN", 1, 6, kForce},
  UnitSymbol{"Pa", 1, 0, kPressure}, UnitSymbol{"kPa", 1, 3, kPressure}, UnitSymbol{"MPa", 1, 6, kPressure},
  UnitSymbol{"GPa", 1, 9, kPressure},
  UnitSymbol{"W", 1, 0, kPower},    UnitSymbol{"kW", 1, 3, kPower},   UnitSymbol{"MW", 1, 6, kPower},
  UnitSymbol{"rad", 1, 0, kAngle},  UnitSymbol{"deg", kPi / 180, 0, kAngle},
  UnitSymbol{"\xC2\xB0", kPi / 180, 0, kAngle}, UnitSymbol{"rev", 2 * kPi, 0, kAngle},
  UnitSymbol{"rpm", 2 * kPi / 60, 0, kAngle / kTime},
  UnitSymbol{"Hz", 1, 0, kPerTime}, UnitSymbol{"kHz", 1, 3, kPerTime},
  UnitSymbol{"%", 1, -2, kNone},
};
// clang-format on

const UnitSymbol* find_symbol(std::string_view s) {
  for (const auto& u : kSymbols)
    if (s == u.symbol) return &u;
  return nullptr;
}

std::string known_symbols() {
  std::string out;
  for (const auto& u : kSymbols) {
    if (!out.empty()) out += ' ';
    out += u.symbol;
  }
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_symbol_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || u >= 0x80;  // UTF-8: µ, μ, °
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

const char* article(const char* word) {
  switch (word[0]) {
    case 'a': case 'e': case 'i': case 'o': case 'u': return "an";
    default: return "a";
  }
}

constexpr std::array kAllQuantities{
    Quantity::dimensionless, Quantity::percent, Quantity::length, Quantity::area, Quantity::volume,
    Quantity::mass, Quantity::time, Quantity::energy, Quantity::specific_energy,
    Quantity::inverse_specific_energy, Quantity::pressure, Quantity::density, Quantity::angle,
    Quantity::angular_velocity, Quantity::velocity, Quantity::acceleration, Quantity::mass_flow,
    Quantity::power, Quantity::moment_of_inertia, Quantity::force, Quantity::torque,
    Quantity::stiffness, Quantity::frequency};

/// "a mass (kg)", for what a unit turned out to be.
std::string describe_unit(std::string_view unit_text, const ParsedUnit& u) {
  for (Quantity q : kAllQuantities) {
    if (q == Quantity::percent) continue;
    if (dimension_of(q) == u.dimension) {
      const char* name = quantity_name(q);
      if (unit_text.empty()) return std::string(article(name)) + " " + name;
      return std::string(article(name)) + " " + name + " (" + std::string(unit_text) + ")";
    }
  }
  return "a quantity in " + dimension_string(u.dimension) + " (" + std::string(unit_text) + ")";
}

std::string describe_expected(Quantity q) {
  const char* name = quantity_name(q);
  std::string out = std::string(article(name)) + " " + name;
  if (si_unit(q)[0] != '\0') out += std::string(" (") + si_unit(q) + ")";
  return out;
}

/// Whether a unit of dimension \p u may stand for quantity \p q.
bool accepts(Quantity q, const ParsedUnit& u) {
  const Dimension want = dimension_of(q);
  if (q == Quantity::angular_velocity)
    return u.dimension == want || (u.dimension == kPerTime && !u.has_hertz);
  return u.dimension == want;
}

/// Number at the start of \p s: mantissa text (sign, digits, point) and decimal exponent.
struct ScannedNumber {
  std::string mantissa;
  long exponent = 0;
  std::size_t length = 0;  ///< characters consumed, 0 when there is no number
};

ScannedNumber scan_number(std::string_view s) {
  ScannedNumber n;
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    if (s[i] == '-') n.mantissa += '-';
    ++i;
  }
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) n.mantissa += s[i++], ++digits;
  if (i < s.size() && s[i] == '.') {
    n.mantissa += s[i++];
    while (i < s.size() && is_digit(s[i])) n.mantissa += s[i++], ++digits;
  }
  if (digits == 0) return {};
  // An exponent only when 'e' is followed by digits ("5e8"); "5 e" leaves the 'e' to the unit.
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    int sign = 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) sign = s[j++] == '-' ? -1 : 1;
    if (j < s.size() && is_digit(s[j])) {
      long e = 0;
      while (j < s.size() && is_digit(s[j])) {
        if (e < 100000) e = e * 10 + (s[j] - '0');
        ++j;
      }
      n.exponent = sign * e;
      i = j;
    }
  }
  n.length = i;
  return n;
}

double to_double(const ScannedNumber& n, long extra_exponent, std::string_view text) {
  const std::string s = n.mantissa + "e" + std::to_string(n.exponent + extra_exponent);
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw UnitError("number out of range in " + quoted(text));
  return v;
}

}  // namespace

double ParsedUnit::factor() const { return coefficient * std::pow(10.0, exponent10); }

Dimension dimension_of(Quantity q) {
  switch (q) {
    case Quantity::dimensionless: return kNone;
    case Quantity::percent: return kNone;
    case Quantity::length: return kLength;
    case Quantity::area: return kLength.pow(2);
    case Quantity::volume: return kLength.pow(3);
    case Quantity::mass: return kMass;
    case Quantity::time: return kTime;
    case Quantity::energy: return kEnergy;
    case Quantity::specific_energy: return kEnergy / kMass;
    case Quantity::inverse_specific_energy: return kMass / kEnergy;
    case Quantity::pressure: return kPressure;
    case Quantity::density: return kMass / kLength.pow(3);
    case Quantity::angle: return kAngle;
    case Quantity::angular_velocity: return kAngle / kTime;
    case Quantity::velocity: return kLength / kTime;
    case Quantity::acceleration: return kLength / kTime.pow(2);
    case Quantity::mass_flow: return kMass / kTime;
    case Quantity::power: return kPower;
    case Quantity::moment_of_inertia: return kMass * kLength.pow(2);
    case Quantity::force: return kForce;
    case Quantity::torque: return kForce * kLength;
    case Quantity::stiffness: return kForce / kLength;
    case Quantity::frequency: return kPerTime;
  }
  return kNone;
}

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::dimensionless: return "dimensionless number";
    case Quantity::percent: return "percentage";
    case Quantity::length: return "length";
    case Quantity::area: return "area";
    case Quantity::volume: return "volume";
    case Quantity::mass: return "mass";
    case Quantity::time: return "time";
    case Quantity::energy: return "energy";
    case Quantity::specific_energy: return "specific energy";
    case Quantity::inverse_specific_energy: return "inverse specific energy";
    case Quantity::pressure: return "pressure";
    case Quantity::density: return "density";
    case Quantity::angle: return "angle";
    case Quantity::angular_velocity: return "angular velocity";
    case Quantity::velocity: return "velocity";
    case Quantity::acceleration: return "acceleration";
    case Quantity::mass_flow: return "mass flow";
    case Quantity::power: return "power";
    case Quantity::moment_of_inertia: return "moment of inertia";
    case Quantity::force: return "force";
    case Quantity::torque: return "torque";
    case Quantity::stiffness: return "stiffness";
    case Quantity::frequency: return "frequency";
  }
  return "quantity";
}

const char* si_unit(Quantity q) {
  switch (q) {
    case Quantity::dimensionless: return "";
    case Quantity::percent: return "%";
    case Quantity::length: return "m";
    case Quantity::area: return "m^2";
    case Quantity::volume: return "m^3";
    case Quantity::mass: return "kg";
    case Quantity::time: return "s";
    case Quantity::energy: return "J";
    case Quantity::specific_energy: return "J/kg";
    case Quantity::inverse_specific_energy: return "kg/J";
    case Quantity::pressure: return "Pa";
    case Quantity::density: return "kg/m^3";
    case Quantity::angle: return "rad";
    case Quantity::angular_velocity: return "rad/s";
    case Quantity::velocity: return "m/s";
    case Quantity::acceleration: return "m/s^2";
    case Quantity::mass_flow: return "kg/s";
    case Quantity::power: return "W";
    case Quantity::moment_of_inertia: return "kg*m^2";
    case Quantity::force: return "N";
    case Quantity::torque: return "N*m";
    case Quantity::stiffness: return "N/m";
    case Quantity::frequency: return "Hz";
  }
  return "";
}

std::string dimension_string(const Dimension& d) {
  const std::array<std::pair<const char*, int>, 4> parts{
      {{"kg", d.mass}, {"m", d.length}, {"s", d.time}, {"rad", d.angle}}};
  std::string num, den;
  int den_terms = 0;
  for (const auto& [sym, e] : parts) {
    if (e == 0) continue;
    std::string& out = e > 0 ? num : den;
    if (!out.empty()) out += '*';
    out += sym;
    const int a = e > 0 ? e : -e;
    if (a != 1) out += "^" + std::to_string(a);
    if (e < 0) ++den_terms;
  }
  if (num.empty()) num = "1";
  if (den.empty()) return num;
  return num + "/" + (den_terms > 1 ? "(" + den + ")" : den);
}

ParsedUnit parse_unit(std::string_view text) {
  ParsedUnit out;
  const std::string_view s = trim(text);
  std::size_t i = 0;
  enum class Op { first, multiply, implicit, divide } op = Op::first;
  bool divided = false;
  auto fail = [&](const std::string& why) -> UnitError {
    return UnitError(why + " in unit " + quoted(s));
  };
  while (i < s.size()) {
    // One term: a symbol (or the numeral 1) and an optional integer exponent.
    std::size_t start = i;
    std::string_view symbol;
    const UnitSymbol* entry = nullptr;
    if (s[i] == '%') {
      symbol = s.substr(i, 1);
      ++i;
    } else if (is_symbol_char(s[i])) {
      while (i < s.size() && is_symbol_char(s[i])) ++i;
      symbol = s.substr(start, i - start);
    } else if (s[i] == '1' && (i + 1 == s.size() || !is_digit(s[i + 1]))) {
      symbol = s.substr(i, 1);
      ++i;
    } else {
      throw fail("unexpected " + quoted(s.substr(i, 1)));
    }
    if (symbol != "1") {
      entry = find_symbol(symbol);
      if (!entry)
        throw UnitError("unknown unit " + quoted(symbol) + (symbol == s ? std::string() : " in " + quoted(s)) +
                        " (known: " + known_symbols() + ")");
    }
    int power = 1;
    {
      std::size_t j = i;
      const bool caret = j < s.size() && s[j] == '^';
      if (caret) ++j;
      int sign = 1;
      if (j < s.size() && (s[j] == '-' || s[j] == '+')) sign = s[j++] == '-' ? -1 : 1;
      if (j < s.size() && is_digit(s[j])) {
        int p = 0;
        while (j < s.size() && is_digit(s[j])) {
          if (p < 1000) p = p * 10 + (s[j] - '0');
          ++j;
        }
        if (p == 0 || p > 99) throw fail("bad exponent");
        power = sign * p;
        i = j;
      } else if (caret) {
        throw fail("'^' without an integer exponent");
      }
    }
    if (op == Op::divide) {
      power = -power;
      divided = true;
    } else if (divided) {
      throw fail("ambiguous product after '/' (write kg/m/s for kg/(m*s), or put the product first)");
    }
    if (entry) {
      out.coefficient *= std::pow(entry->coefficient, power);
      out.exponent10 += entry->exponent10 * power;
      out.dimension = out.dimension * entry->dimension.pow(power);
      if (entry->dimension == kPerTime) out.has_hertz = true;
    }
    // The operator before the next term.
    const std::size_t before_spaces = i;
    while (i < s.size() && is_space(s[i])) ++i;
    if (i == s.size()) break;
    if (s[i] == '*' || s[i] == '/') {
      const char op_char = s[i];
      op = op_char == '/' ? Op::divide : Op::multiply;
      ++i;
      while (i < s.size() && is_space(s[i])) ++i;
      if (i == s.size()) throw fail(std::string("missing term after '") + op_char + "'");
    } else if (i > before_spaces) {
      op = Op::implicit;
    } else {
      throw fail("unexpected " + quoted(s.substr(i, 1)));
    }
  }
  return out;
}

double parse_quantity(std::string_view text, Quantity expected, std::string_view default_unit) {
  const std::string_view s = trim(text);
  if (s.empty()) throw UnitError("empty value where " + describe_expected(expected) + " is expected");
  const ScannedNumber n = scan_number(s);
  if (n.length == 0)
    throw UnitError("expected a number with a unit for " + describe_expected(expected) + ", got " + quoted(s));
  const std::string_view unit_text = trim(s.substr(n.length));
  if (!unit_text.empty() && !(is_space(s[n.length]) || is_symbol_char(s[n.length]) || s[n.length] == '%'))
    throw UnitError("bad number " + quoted(s));

  ParsedUnit u;
  if (unit_text.empty()) {
    if (expected == Quantity::dimensionless || expected == Quantity::percent) {
      return to_double(n, 0, s);
    }
    if (default_unit.empty()) {
      const char* name = quantity_name(expected);
      throw UnitError(std::string(article(name)) + " " + name + " needs a unit (e.g. '" + std::string(s) + " " +
                      si_unit(expected) + "'), got the bare number " + quoted(s));
    }
    u = parse_unit(default_unit);
    if (!accepts(expected, u))
      throw UnitError("default unit " + quoted(default_unit) + " is not " + describe_expected(expected));
  } else {
    u = parse_unit(unit_text);
    if (!accepts(expected, u)) {
      std::string why = "wrong dimension in " + quoted(s) + ": expected " + describe_expected(expected) + ", got " +
                        describe_unit(unit_text, u);
      if (expected == Quantity::angular_velocity && u.has_hertz)
        why += " (Hz is ambiguous for a rotation rate: write rpm or rad/s)";
      throw UnitError(why);
    }
  }
  long e10 = u.exponent10;
  if (expected == Quantity::percent) e10 += 2;  // a fraction written with a unit, expressed in percent
  double v = to_double(n, e10, s);
  if (u.coefficient != 1.0) v *= u.coefficient;
  if (!std::isfinite(v)) throw UnitError("number out of range in " + quoted(s));
  return v;
}

std::string format_quantity(double value_si, Quantity q, int significant_digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, value_si);
  std::string out(buf);
  const char* unit = si_unit(q);
  if (unit[0] != '\0') out += std::string(" ") + unit;
  return out;
}

}  // namespace oredem

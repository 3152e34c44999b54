#pragma once
/// \file
/// \brief Physical units of case files: "5.5 mm", "616 rpm", "2 t/h", "2930 kg/m3" parsed into SI
/// values checked against the quantity the caller expects, and SI values formatted for messages.
///
/// Grammar of a quantity string: a decimal number (sign, digits, optional fraction and exponent;
/// no inf/nan), optional spaces, then a unit. A unit is a product of terms separated by `*`, `/`
/// or spaces (`kg/m3`, `m/s^2`, `kg*m^2`, `kg m2`, `J/kg`, `1/s`): `/` divides by the term after
/// it, and once a `/` has appeared every later term must follow a `/` too (`kg/m/s`), so that
/// `kg/m*s`, which readers take either way, is refused. A term is a symbol from the table below
/// (or the numeral 1), optionally followed by an integer exponent written `^2`, `^-1` or just `2`.
/// Symbols are matched whole, case-sensitively (`ms` is a millisecond, `Ms` is unknown).
///
/// | dimension | symbols |
/// |---|---|
/// | length | m, mm, cm, um (µm), nm, km |
/// | mass | kg, g, mg, t (tonne) |
/// | time | s, ms, us (µs), min, h |
/// | energy | J, kJ, MJ, Wh, kWh |
/// | force | N, kN, MN |
/// | pressure | Pa, kPa, MPa, GPa |
/// | power | W, kW, MW |
/// | angle | rad, deg (°), rev |
/// | angular velocity | rpm (= rev/min) |
/// | frequency | Hz, kHz |
/// | dimensionless | % (= 0.01) |
///
/// The angle is kept as its own base dimension so that an angle or an angular velocity must say
/// which unit it is in: "46 deg", "616 rpm", "64.5 rad/s". As an angular velocity, `1/s` is read
/// as rad/s, but Hz is refused (1 Hz is 2 pi rad/s as a rotation rate and 1/s as a frequency:
/// write rpm or rad/s). A frequency accepts 1/s and Hz, not rpm.
///
/// A bare number (no unit) is accepted where a dimensionless number or a percentage is expected;
/// for any other quantity only when the caller names a default unit (`parse_quantity("5.5",
/// Quantity::length, "mm")`), which must itself have the expected dimension.
///
/// Powers of ten are applied to the decimal exponent of the number before it is converted, so
/// "8.073 mm" gives exactly the double nearest to 0.008073 (the same as writing "8.073e-3 m").

#include <stdexcept>
#include <string>
#include <string_view>

namespace oredem {

/// \brief Exponents of the base dimensions length (m), mass (kg), time (s) and angle (rad).
struct Dimension {
  int length = 0;
  int mass = 0;
  int time = 0;
  int angle = 0;

  constexpr bool operator==(const Dimension& o) const {
    return length == o.length && mass == o.mass && time == o.time && angle == o.angle;
  }
  constexpr bool operator!=(const Dimension& o) const { return !(*this == o); }
  constexpr Dimension operator*(const Dimension& o) const {
    return {length + o.length, mass + o.mass, time + o.time, angle + o.angle};
  }
  constexpr Dimension operator/(const Dimension& o) const {
    return {length - o.length, mass - o.mass, time - o.time, angle - o.angle};
  }
  constexpr Dimension pow(int p) const { return {length * p, mass * p, time * p, angle * p}; }
};

/// \brief The kinds of quantity a case file can hold; each has a dimension and an SI unit.
enum class Quantity {
  dimensionless,            ///< pure number ("%" is accepted and means 0.01)
  percent,                  ///< a percentage, stored in percent (0-100): "67.7 %" or 67.7
  length,                   ///< m
  area,                     ///< m^2
  volume,                   ///< m^3
  mass,                     ///< kg
  time,                     ///< s
  energy,                   ///< J
  specific_energy,          ///< J/kg
  inverse_specific_energy,  ///< kg/J (the S of the Ab-t10 model)
  pressure,                 ///< Pa (also moduli: Young's modulus)
  density,                  ///< kg/m^3
  angle,                    ///< rad
  angular_velocity,         ///< rad/s
  velocity,                 ///< m/s
  acceleration,             ///< m/s^2
  mass_flow,                ///< kg/s
  power,                    ///< W
  moment_of_inertia,        ///< kg*m^2
  force,                    ///< N
  torque,                   ///< N*m
  stiffness,                ///< N/m
  frequency,                ///< 1/s (Hz)
};

/// \brief A bound checked on a number or quantity read from a case file.
enum class Bound {
  any,
  positive,      ///< > 0
  non_negative,  ///< >= 0
};

/// \brief Error in a quantity or unit string; the message says what is wrong and quotes the text.
class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// \brief A unit parsed from text: SI value = number * coefficient * 10^exponent10.
struct ParsedUnit {
  double coefficient = 1;  ///< non-decimal part of the factor (60 for min, pi/180 for deg)
  int exponent10 = 0;      ///< decimal part of the factor (-3 for mm, 3 for t)
  Dimension dimension;     ///< SI dimension of the unit
  bool has_hertz = false;  ///< written with Hz (refused as an angular velocity)

  /// \brief The whole factor to SI, coefficient * 10^exponent10.
  double factor() const;
};

/// \brief The SI dimension of a kind of quantity.
Dimension dimension_of(Quantity q);

/// \brief Its name for messages: "length", "specific energy", ...
const char* quantity_name(Quantity q);

/// \brief Its SI unit as written in messages: "m", "J/kg", "rad/s", "%", "" (dimensionless).
const char* si_unit(Quantity q);

/// \brief A dimension written in base SI units, e.g. "kg/m^3", "m/s^2", "rad/s", "1" when none.
std::string dimension_string(const Dimension& d);

/// \brief Parses a unit ("kg/m3", "m/s^2", "rpm"); throws UnitError for an unknown symbol or bad
/// syntax. An empty string is the dimensionless unit 1.
ParsedUnit parse_unit(std::string_view unit);

/// \brief Parses "number unit" into an SI value of the expected quantity (percent stays in
/// percent). \p default_unit, when not empty, is the unit of a bare number; otherwise a bare
/// number is accepted only for Quantity::dimensionless and Quantity::percent. Throws UnitError
/// (unknown unit, bad number, wrong dimension, missing unit).
double parse_quantity(std::string_view text, Quantity expected, std::string_view default_unit = {});

/// \brief An SI value with its SI unit for messages: "0.0055 m", "64.5067 rad/s", "67.7 %".
/// \p significant_digits as in printf's %g.
std::string format_quantity(double value_si, Quantity q, int significant_digits = 6);

}  // namespace oredem

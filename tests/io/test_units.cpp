// Units: every symbol of the table, compound units, bare numbers, bad units, wrong dimensions.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/Units.hpp"

using oredem::parse_quantity;
using oredem::Quantity;
using oredem::UnitError;

namespace {
constexpr double kPi = 3.14159265358979323846;

/// The message of the UnitError that parse_quantity(text, q) throws ("" if none).
std::string unit_error(const std::string& text, Quantity q, const std::string& default_unit = "") {
  try {
    parse_quantity(text, q, default_unit);
  } catch (const UnitError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("units: every symbol of the table converts to SI", "[io][units]") {
  // Decimal factors are applied to the number's exponent: results are the nearest doubles.
  CHECK(parse_quantity("1 m", Quantity::length) == 1.0);
  CHECK(parse_quantity("5.5 mm", Quantity::length) == 5.5e-3);
  CHECK(parse_quantity("8.073 mm", Quantity::length) == 8.073e-3);
  CHECK(parse_quantity("2.5 cm", Quantity::length) == 2.5e-2);
  CHECK(parse_quantity("250 um", Quantity::length) == 250e-6);
  CHECK(parse_quantity("250 \xC2\xB5m", Quantity::length) == 250e-6);
  CHECK(parse_quantity("3 nm", Quantity::length) == 3e-9);
  CHECK(parse_quantity("1.2 km", Quantity::length) == 1.2e3);
  CHECK(parse_quantity("2.78 kg", Quantity::mass) == 2.78);
  CHECK(parse_quantity("12 g", Quantity::mass) == 12e-3);
  CHECK(parse_quantity("12 mg", Quantity::mass) == 12e-6);
  CHECK(parse_quantity("1.5 t", Quantity::mass) == 1.5e3);
  CHECK(parse_quantity("0.005 s", Quantity::time) == 0.005);
  CHECK(parse_quantity("5 ms", Quantity::time) == 5e-3);
  CHECK(parse_quantity("3 us", Quantity::time) == 3e-6);
  CHECK(parse_quantity("2 min", Quantity::time) == 120.0);
  CHECK(parse_quantity("1.5 h", Quantity::time) == 5400.0);
  CHECK(parse_quantity("3.05 J", Quantity::energy) == 3.05);
  CHECK(parse_quantity("2 kJ", Quantity::energy) == 2e3);
  CHECK(parse_quantity("2 MJ", Quantity::energy) == 2e6);
  CHECK(parse_quantity("1 kWh", Quantity::energy) == Approx(3.6e6));
  CHECK(parse_quantity("1 Wh", Quantity::energy) == Approx(3.6e3));
  CHECK(parse_quantity("10 N", Quantity::force) == 10.0);
  CHECK(parse_quantity("10 kN", Quantity::force) == 1e4);
  CHECK(parse_quantity("10 MN", Quantity::force) == 1e7);
  CHECK(parse_quantity("5e8 Pa", Quantity::pressure) == 5e8);
  CHECK(parse_quantity("101.3 kPa", Quantity::pressure) == 101.3e3);
  CHECK(parse_quantity("500 MPa", Quantity::pressure) == 5e8);
  CHECK(parse_quantity("0.1 GPa", Quantity::pressure) == 1e8);
  CHECK(parse_quantity("200 W", Quantity::power) == 200.0);
  CHECK(parse_quantity("1.5 kW", Quantity::power) == 1500.0);
  CHECK(parse_quantity("2 MW", Quantity::power) == 2e6);
  CHECK(parse_quantity("0.5 rad", Quantity::angle) == 0.5);
  CHECK(parse_quantity("46 deg", Quantity::angle) == Approx(46 * kPi / 180).epsilon(1e-15));
  CHECK(parse_quantity("46\xC2\xB0", Quantity::angle) == Approx(0.802851455917391));
  CHECK(parse_quantity("0.5 rev", Quantity::angle) == Approx(kPi));
  CHECK(parse_quantity("616 rpm", Quantity::angular_velocity) == Approx(64.50737).epsilon(1e-6));
  CHECK(parse_quantity("616 rpm", Quantity::angular_velocity) == Approx(616 * 2 * kPi / 60).epsilon(1e-15));
  CHECK(parse_quantity("50 Hz", Quantity::frequency) == 50.0);
  CHECK(parse_quantity("2 kHz", Quantity::frequency) == 2e3);
  CHECK(parse_quantity("67.7 %", Quantity::percent) == 67.7);
  CHECK(parse_quantity("67.7 %", Quantity::dimensionless) == 0.677);
}

TEST_CASE("units: compound units", "[io][units]") {
  CHECK(parse_quantity("2930 kg/m3", Quantity::density) == 2930.0);
  CHECK(parse_quantity("7800 kg/m^3", Quantity::density) == 7800.0);
  CHECK(parse_quantity("2.93 g/cm3", Quantity::density) == Approx(2930.0).epsilon(1e-15));
  CHECK(parse_quantity("85.6 J/kg", Quantity::specific_energy) == 85.6);
  CHECK(parse_quantity("1 kWh/t", Quantity::specific_energy) == Approx(3600.0));
  CHECK(parse_quantity("0.0123 kg/J", Quantity::inverse_specific_energy) == 0.0123);
  CHECK(parse_quantity("9.81 m/s2", Quantity::acceleration) == 9.81);
  CHECK(parse_quantity("9.81 m/s^2", Quantity::acceleration) == 9.81);
  CHECK(parse_quantity("9.81 m s^-2", Quantity::acceleration) == 9.81);
  CHECK(parse_quantity("40.1 m/s", Quantity::velocity) == 40.1);
  CHECK(parse_quantity("2 t/h", Quantity::mass_flow) == Approx(0.5555555555555556).epsilon(1e-15));
  CHECK(parse_quantity("0.5 kg/s", Quantity::mass_flow) == 0.5);
  CHECK(parse_quantity("1.304 kg m2", Quantity::moment_of_inertia) == 1.304);
  CHECK(parse_quantity("1.304 kg*m^2", Quantity::moment_of_inertia) == 1.304);
  CHECK(parse_quantity("1.304 kg * m^2", Quantity::moment_of_inertia) == 1.304);
  CHECK(parse_quantity("3 N*m", Quantity::torque) == 3.0);
  CHECK(parse_quantity("3 N m", Quantity::energy) == 3.0);
  CHECK(parse_quantity("1e6 N/m", Quantity::stiffness) == 1e6);
  CHECK(parse_quantity("5 mm2", Quantity::area) == Approx(5e-6).epsilon(1e-15));
  CHECK(parse_quantity("2 cm3", Quantity::volume) == Approx(2e-6).epsilon(1e-15));
  CHECK(parse_quantity("64.5 rad/s", Quantity::angular_velocity) == 64.5);
  CHECK(parse_quantity("64.5 1/s", Quantity::angular_velocity) == 64.5);  // 1/s read as rad/s
  CHECK(parse_quantity("10 1/s", Quantity::frequency) == 10.0);
  CHECK(parse_quantity("10 s^-1", Quantity::frequency) == 10.0);
  CHECK(parse_quantity("360 deg/s", Quantity::angular_velocity) == Approx(2 * kPi));
  // Several divisors: W/kg/s is J/kg/s^2... and W/(kg/s) = J/kg: "kW/t/h" is not that, so test
  // a plain chain: J/kg/s is a specific power (no named quantity), checked through parse_unit.
  const oredem::ParsedUnit u = oredem::parse_unit("J/kg/s");
  CHECK(u.dimension == oredem::Dimension{2, 0, -3, 0});
  CHECK(u.factor() == 1.0);
  CHECK(oredem::parse_unit("kWh/t").factor() == Approx(3600.0));
  CHECK(oredem::parse_unit("").dimension == oredem::Dimension{});
  CHECK(oredem::parse_unit("m^-1").dimension == oredem::Dimension{-1, 0, 0, 0});
}

TEST_CASE("units: signs, exponents and spacing of the number", "[io][units]") {
  CHECK(parse_quantity("5.5mm", Quantity::length) == 5.5e-3);
  CHECK(parse_quantity("  5.5   mm  ", Quantity::length) == 5.5e-3);
  CHECK(parse_quantity("-3 mm", Quantity::length) == -3e-3);
  CHECK(parse_quantity("+3 mm", Quantity::length) == 3e-3);
  CHECK(parse_quantity(".5 m", Quantity::length) == 0.5);
  CHECK(parse_quantity("5. m", Quantity::length) == 5.0);
  CHECK(parse_quantity("1E-3 m", Quantity::length) == 1e-3);
  CHECK(parse_quantity("1.5e+2 mm", Quantity::length) == 0.15);
  CHECK(parse_quantity("8.3e-7 s", Quantity::time) == 8.3e-7);
}

TEST_CASE("units: bare numbers", "[io][units]") {
  CHECK(parse_quantity("1.219", Quantity::dimensionless) == 1.219);
  CHECK(parse_quantity("67.7", Quantity::percent) == 67.7);  // a bare percentage is in percent
  CHECK(parse_quantity("0.05", Quantity::dimensionless) == 0.05);
  // Other quantities need a unit, unless the caller names a default unit.
  const std::string e = unit_error("5.5", Quantity::length);
  CHECK(contains(e, "a length needs a unit"));
  CHECK(contains(e, "'5.5'"));
  CHECK(parse_quantity("5.5", Quantity::length, "mm") == 5.5e-3);
  CHECK(parse_quantity("616", Quantity::angular_velocity, "rpm") == Approx(64.50737).epsilon(1e-6));
  CHECK(parse_quantity("5.5 m", Quantity::length, "mm") == 5.5);  // an explicit unit wins
  CHECK(contains(unit_error("5.5", Quantity::length, "kg"), "default unit 'kg' is not a length (m)"));
  CHECK(contains(unit_error("46", Quantity::angle), "an angle needs a unit"));
}

TEST_CASE("units: bad numbers and unknown units", "[io][units]") {
  CHECK(contains(unit_error("5 furlong", Quantity::length), "unknown unit 'furlong'"));
  CHECK(contains(unit_error("5 x", Quantity::length), "unknown unit 'x' (known: m mm"));
  CHECK(contains(unit_error("5 Mm", Quantity::length), "unknown unit 'Mm'"));
  CHECK(contains(unit_error("5 KG", Quantity::mass), "unknown unit 'KG'"));  // case-sensitive
  CHECK(contains(unit_error("2930 kg/m3x", Quantity::density), "unknown unit 'm'") == false);
  CHECK(contains(unit_error("2930 kg/m3x", Quantity::density), "unexpected 'x'"));
  CHECK(contains(unit_error("2930 kg/", Quantity::density), "missing term after '/'"));
  CHECK(contains(unit_error("9.81 m/s^", Quantity::acceleration), "'^' without an integer exponent"));
  CHECK(contains(unit_error("9.81 m/s^0", Quantity::acceleration), "bad exponent"));
  CHECK(contains(unit_error("1 kg/m*s", Quantity::mass_flow), "ambiguous product after '/'"));
  CHECK(contains(unit_error("1 kg/m s", Quantity::mass_flow), "ambiguous product after '/'"));
  CHECK(contains(unit_error("mm", Quantity::length), "expected a number with a unit for a length (m), got 'mm'"));
  CHECK(contains(unit_error("%", Quantity::percent), "expected a number"));
  CHECK(contains(unit_error("", Quantity::length), "empty value"));
  CHECK(contains(unit_error("inf m", Quantity::length), "expected a number"));
  CHECK(contains(unit_error("nan", Quantity::dimensionless), "expected a number"));
  CHECK(contains(unit_error("5.5.5 mm", Quantity::length), "bad number '5.5.5 mm'"));
  CHECK(contains(unit_error("1e999 m", Quantity::length), "number out of range"));
  CHECK(contains(unit_error("5 ,mm", Quantity::length), "unexpected ','"));
}

TEST_CASE("units: wrong dimensions", "[io][units]") {
  CHECK(contains(unit_error("5 kg", Quantity::length), "wrong dimension in '5 kg': expected a length (m), got a mass (kg)"));
  CHECK(contains(unit_error("2930 kg/m2", Quantity::density), "expected a density (kg/m^3), got a quantity in kg/m^2 (kg/m2)"));
  CHECK(contains(unit_error("85.6 J", Quantity::specific_energy), "expected a specific energy (J/kg), got an energy (J)"));
  CHECK(contains(unit_error("5 mm", Quantity::dimensionless), "expected a dimensionless number, got a length (mm)"));
  CHECK(contains(unit_error("5 mm", Quantity::percent), "expected a percentage (%), got a length (mm)"));
  CHECK(contains(unit_error("46 deg", Quantity::dimensionless), "got an angle (deg)"));
  CHECK(contains(unit_error("2 t/h", Quantity::power), "got a mass flow (t/h)"));
  // Hz is refused as an angular velocity, rpm as a frequency.
  const std::string hz = unit_error("10 Hz", Quantity::angular_velocity);
  CHECK(contains(hz, "expected an angular velocity (rad/s), got a frequency (Hz)"));
  CHECK(contains(hz, "write rpm or rad/s"));
  CHECK(contains(unit_error("616 rpm", Quantity::frequency), "expected a frequency (Hz), got an angular velocity (rpm)"));
  CHECK(contains(unit_error("46 deg", Quantity::angular_velocity), "got an angle (deg)"));
}

TEST_CASE("units: names, SI units and formatting", "[io][units]") {
  using oredem::format_quantity;
  CHECK(format_quantity(0.0055, Quantity::length) == "0.0055 m");
  CHECK(format_quantity(parse_quantity("616 rpm", Quantity::angular_velocity), Quantity::angular_velocity) ==
        "64.5074 rad/s");
  CHECK(format_quantity(67.7, Quantity::percent) == "67.7 %");
  CHECK(format_quantity(0.5, Quantity::dimensionless) == "0.5");
  CHECK(format_quantity(2930, Quantity::density) == "2930 kg/m^3");
  CHECK(format_quantity(1.0 / 3.0, Quantity::mass_flow, 3) == "0.333 kg/s");
  CHECK(oredem::dimension_string(oredem::dimension_of(Quantity::pressure)) == "kg/(m*s^2)");
  CHECK(oredem::dimension_string(oredem::dimension_of(Quantity::moment_of_inertia)) == "kg*m^2");
  CHECK(oredem::dimension_string(oredem::dimension_of(Quantity::frequency)) == "1/s");
  CHECK(oredem::dimension_string(oredem::dimension_of(Quantity::dimensionless)) == "1");
  CHECK(std::string(oredem::quantity_name(Quantity::specific_energy)) == "specific energy");
  CHECK(std::string(oredem::si_unit(Quantity::acceleration)) == "m/s^2");
}

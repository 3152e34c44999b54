#pragma once
/// \file
/// \brief Quantities as the user wrote them: the unit part of a quantity's text (a sequence's
/// bare numbers take the unit written last in it) and an SI value shown back in that unit, so
/// that `--size 5.5mm` is echoed as "5.5 mm", not "0.0055 m".

#include <string>

#include "core/Units.hpp"

namespace oredem::io {

/// \brief The unit part of a scalar quantity's text: "5.5 mm" and "5.5mm" -> "mm", "2000 J/kg"
/// -> "J/kg", "5.5" (or no number) -> "".
std::string unit_part(const std::string& text);

/// \brief \p si_value in \p unit, with it: "5.5 mm" (\p significant_digits as in printf's %g);
/// format_quantity's SI form when \p unit is empty or not a unit of \p q.
std::string format_in_unit(double si_value, Quantity q, const std::string& unit, int significant_digits = 6);

}  // namespace oredem::io

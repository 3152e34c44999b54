#pragma once
/// \file
/// \brief The timestep rule of spec section 7: each contact type's loading phase lasts
/// t_load = (pi/2) sqrt(m*/K_c); dt = min over contact types of min(t_load / N_load, eps t_load / 4).

#include "core/Math.hpp"

namespace oredem {

/// \brief Duration of the loading phase of a linear-spring contact, (pi/2) sqrt(m*/K_c).
KOKKOS_INLINE_FUNCTION double loading_time(double reduced_mass, double kc) { return 0.5 * math::pi * math::sqrt(reduced_mass / kc); }

/// \brief The timestep that resolves one contact type: min(t_load / N_load, eps t_load / 4).
KOKKOS_INLINE_FUNCTION double contact_timestep(double reduced_mass, double kc, double restitution, int loading_steps = 15) {
  const double t = loading_time(reduced_mass, kc);
  return math::min(t / loading_steps, restitution * t / 4.0);
}

}  // namespace oredem

#pragma once
/// \file
/// \brief What a contact law knows of each side of a contact, whatever the law.

#include "core/Material.hpp"
#include "core/Math.hpp"

namespace oredem {

/// \brief One side of a contact: its material's elastic constants and density, the particle's size
/// and mass. A wall side carries the wall material's constants with the particle's size (spec
/// section 7: both sides of a particle-wall contact use the particle's size) and is flagged
/// `wall`: a law that needs a radius or a mass takes it as infinite.
struct ContactSide {
  double young = 0;    ///< Pa
  double poisson = 0;  ///< nu (NaN when the material gives none: hertz_mindlin refuses those)
  double density = 0;  ///< kg/m3
  double size = 0;     ///< sieve size of the particle, m
  double mass = 0;     ///< kg (unused for a wall)
  bool wall = false;
};

/// \brief The side of particle \p i of material \p material in a contact.
KOKKOS_INLINE_FUNCTION ContactSide particle_side(const MaterialProperties& material, double size, double mass) {
  ContactSide s;
  s.young = material.young_modulus;
  s.poisson = material.poisson_ratio;
  s.density = material.density;
  s.size = size;
  s.mass = mass;
  return s;
}

/// \brief The wall side of a contact of a particle of size \p particle_size with a wall of
/// material \p material.
KOKKOS_INLINE_FUNCTION ContactSide wall_side(const MaterialProperties& material, double particle_size) {
  ContactSide s = particle_side(material, particle_size, 0.0);
  s.wall = true;
  return s;
}

/// \brief The reduced mass m_i m_j / (m_i + m_j); the particle's mass against a wall.
KOKKOS_INLINE_FUNCTION double reduced_mass(const ContactSide& i, const ContactSide& j) {
  if (j.wall) return i.mass;
  if (i.wall) return j.mass;
  return i.mass * j.mass / (i.mass + j.mass);
}

/// \brief What the breakage trigger sums for one particle over its contacts (kernels/
/// BreakageTrigger.hpp): E_cs,i m_i = force_squared / (2 K_c,i) + energy. A law whose energy on
/// side i is F_n^2 / (2 K_c,i), K_c,i = Y_i d_i the same for all of the particle's contacts
/// (hysteretic_linear), adds F_n^2; any other law adds its energy in J.
struct StoredEnergySum {
  double force_squared = 0;  ///< N^2
  double energy = 0;         ///< J
};

}  // namespace oredem

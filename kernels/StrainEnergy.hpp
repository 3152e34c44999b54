#pragma once
/// \file
/// \brief Each particle's specific strain energy E_cs (spec shared/spec/BREAKAGE_MODEL.md section
/// 3), summed over its contacts in the contact-force pass (AccumulateContactForces), in the fixed
/// order of its full particle row, then its wall row (bit-reproducible):
///     E_cs,i = ( sum over its contacts c of F_n,c^2 / (2 K_c,i) ) / m_i,   K_c,i = Y_i d_i
/// with the hysteretic linear law, or with any law the energy its contacts store on the particle's
/// side (the law's add_stored_energy, kernels/ContactLaws.hpp). The breakage trigger reads it.

#include <Kokkos_Core.hpp>

#include "core/Material.hpp"
#include "core/Types.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLaws.hpp"
#include "kernels/laws/ContactSide.hpp"

namespace oredem {

/// \brief What E_cs needs beyond the contacts' pair indices; `strain_energy` empty: not computed.
struct StrainEnergy {
  Kokkos::View<double*, MemorySpace> strain_energy;  ///< out, J/kg
  Kokkos::View<const double*, MemorySpace> mass, size;
  Kokkos::View<const int*, MemorySpace> material;
  Kokkos::View<const MaterialProperties*, MemorySpace> materials;
  Kokkos::View<const ContactHistory*, MemorySpace> pp_history, pw_history;
  /// false when every material pair in use has the hysteretic linear law: then each contact adds
  /// F_n^2 and no pair's law is looked up (the members below are not read).
  bool other_laws = false;
  Kokkos::View<const MaterialPairProperties**, MemorySpace> pairs;
  Kokkos::View<const int*, MemorySpace> triangle_wall, wall_material;

  KOKKOS_INLINE_FUNCTION bool enabled() const { return strain_energy.extent(0) > 0; }

  /// \brief Particle \p i's side in its contacts (only read with other_laws).
  KOKKOS_INLINE_FUNCTION ContactSide own(int i) const {
    return other_laws ? particle_side(materials(material(i)), size(i), mass(i)) : ContactSide{};
  }

  /// \brief Adds \p i's particle-particle contact \p pair with particle \p j.
  KOKKOS_INLINE_FUNCTION void add_pair(int i, int j, int pair, const ContactSide& own_side, StoredEnergySum& sum) const {
    const ContactHistory& h = pp_history(pair);
    if (!other_laws) {
      sum.force_squared += h.normal_force * h.normal_force;
      return;
    }
    const int mi = material(i), mj = material(j);
    const MaterialPairProperties& props = pairs(mi, mj);
    const ContactSide other = particle_side(materials(mj), size(j), mass(j));
    visit_contact_law(props.law, [&](auto law) { law.add_stored_energy(h, own_side, other, props, sum); });
  }

  /// \brief Adds \p i's contact \p pair with wall triangle \p t.
  KOKKOS_INLINE_FUNCTION void add_wall(int i, int t, int pair, const ContactSide& own_side, StoredEnergySum& sum) const {
    const ContactHistory& h = pw_history(pair);
    if (!other_laws) {
      sum.force_squared += h.normal_force * h.normal_force;
      return;
    }
    const int mi = material(i), mw = wall_material(triangle_wall(t));
    const MaterialPairProperties& props = pairs(mi, mw);
    const ContactSide other = wall_side(materials(mw), size(i));
    visit_contact_law(props.law, [&](auto law) { law.add_stored_energy(h, own_side, other, props, sum); });
  }

  /// \brief Writes E_cs of particle \p i (0 for a dead or massless slot, \p live false).
  KOKKOS_INLINE_FUNCTION void store(int i, bool live, const StoredEnergySum& sum) const {
    if (!live || !(mass(i) > 0)) {
      strain_energy(i) = 0;
      return;
    }
    const double k_own = materials(material(i)).young_modulus * size(i);  // K_c,i = Y_i d_i
    strain_energy(i) = other_laws ? (sum.force_squared / (2.0 * k_own) + sum.energy) / mass(i)
                                  : sum.force_squared / (2.0 * k_own) / mass(i);
  }
};

}  // namespace oredem

#pragma once
/// \file
/// \brief The contact law of spec section 7 (`contact_law: hysteretic_linear`, the default):
/// Walton-Braun hysteretic linear spring normal force (3.29)-(3.33), linear tangential spring with
/// a Coulomb limit (3.34)-(3.36), the Loading N-Steps timestep rule.

#include "core/Material.hpp"
#include "core/Timestep.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ConvexContact.hpp"
#include "kernels/laws/ContactSide.hpp"

namespace oredem {

struct HystereticLinear {
  /// \brief The force on side j of a contact of geometry \p g, \p v_rel the velocity of j's
  /// surface relative to i's at the contact point; updates the history \p h.
  KOKKOS_INLINE_FUNCTION static Vec3 force(const ContactGeometry& g, const Vec3& v_rel, const ContactSide& i,
                                           const ContactSide& j, const MaterialPairProperties& props, double dt,
                                           ContactHistory& h) {
    const ContactStiffness k = contact_stiffness(i.young, i.size, j.young, j.size, props.restitution);
    const double fn = HystereticLinearSpring::normal_force(g.spring_overlap(), h.overlap, h.normal_force, k.kc, k.kd);
    return tangential_force_and_history(g, v_rel, dt, props.tangential_stiffness_ratio * k.kc, fn, fn, props, h);
  }

  /// \brief Side \p own's share of the energy its contact stores: F_n^2 / (2 K_c,own), springs in
  /// series splitting it by stiffness (spec section 3). Added as F_n^2: K_c,own = Y d is the
  /// particle's own for all its contacts, and the trigger divides once.
  KOKKOS_INLINE_FUNCTION static void add_stored_energy(const ContactHistory& h, const ContactSide&, const ContactSide&,
                                                       const MaterialPairProperties&, StoredEnergySum& sum) {
    sum.force_squared += h.normal_force * h.normal_force;
  }

  /// \brief The Loading N-Steps rule (spec section 7) for a contact of sides \p i and \p j of
  /// reduced mass \p m_star.
  KOKKOS_INLINE_FUNCTION static double critical_timestep(const ContactSide& i, const ContactSide& j, double m_star,
                                  const MaterialPairProperties& props, int loading_steps) {
    const ContactStiffness k = contact_stiffness(i.young, i.size, j.young, j.size, props.restitution);
    return contact_timestep(m_star, k.kc, props.restitution, loading_steps);
  }
};

}  // namespace oredem

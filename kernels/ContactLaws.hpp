#pragma once
/// \file
/// \brief The contact laws a material pair can use (`contact_law:` of a pair in a materials
/// file), in one list.
///
/// A law is a small type in kernels/laws/ (trivially copyable, no state) with:
/// - `force(geometry, v_rel, side_i, side_j, pair, dt, history)`: the force on side j, on the
///   device, updating the pair's ContactHistory (kernels/ContactLaw.hpp; a law uses the fields it
///   needs: a new law that needs more adds them there);
/// - `add_stored_energy(history, own, other, pair, sum)`: the elastic energy its contact stores on
///   side `own`, which the breakage trigger sums (kernels/BreakageTrigger.hpp);
/// - `critical_timestep(side_i, side_j, reduced_mass, pair, loading_steps)`: the timestep that
///   resolves one contact of that type, on the host (Simulation::rule_timestep).
/// Its parameters are the pair's MaterialPairProperties and the sides' material constants
/// (ContactSide, kernels/laws/ContactSide.hpp).
///
/// A third law: its file in kernels/laws/, an enumerator in ContactLawKind (core/Material.hpp),
/// a case in visit_contact_law below, and its name in io/MaterialsFile.cpp's `kLaws` (with the
/// keys it reads).

#include "core/Material.hpp"
#include "kernels/laws/HertzMindlin.hpp"
#include "kernels/laws/HystereticLinear.hpp"

namespace oredem {

/// \brief Calls \p f with the law of kind \p kind (a default-constructed object of its type) and
/// returns what it returns.
template <class F>
KOKKOS_INLINE_FUNCTION decltype(auto) visit_contact_law(ContactLawKind kind, F&& f) {
  switch (kind) {
    case ContactLawKind::hertz_mindlin: return f(HertzMindlin{});
    case ContactLawKind::hysteretic_linear: break;
  }
  return f(HystereticLinear{});
}

/// \brief The name a materials file gives the law.
inline const char* contact_law_name(ContactLawKind kind) {
  switch (kind) {
    case ContactLawKind::hertz_mindlin: return "hertz_mindlin";
    case ContactLawKind::hysteretic_linear: break;
  }
  return "hysteretic_linear";
}

}  // namespace oredem

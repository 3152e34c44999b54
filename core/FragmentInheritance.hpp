#pragma once
/// \file
/// \brief What a fragment takes over from the parent it was cut from, beyond the velocity field,
/// spin, material and original that every fragment keeps (spec BREAKAGE_MODEL.md section 4). A
/// study switch (cases/verification/studies/BELOW_E50.md); `none` is the spec's rule and the
/// default. One choice of three, not two booleans: the variants are studied one at a time, and
/// both at once would hand the parent's weakness over twice.
///
///   none           fragments draw their own fracture energies for their own sizes, and their
///                  contacts start from zero force at the current overlap (spec section 3).
///   damage         (Tavares materials) a fragment's fracture energy is its own draw for its size
///                  times the parent's surviving fraction 1 - D_total = E_parent / E0_parent, its
///                  current fracture energy over its undamaged one (the draw for its own size and
///                  id, recomputed: the draws are counter-based, so nothing per particle is stored
///                  and checkpoints carry it for free). A fragment's own E0 is its undamaged draw,
///                  so the surviving fraction passes down the generations cumulatively. Clamped to
///                  at most 1.
///   stored_energy  the parent's stored elastic energy above its fracture energy, (E_cs - E) m, is
///                  handed to the fragments' contacts with the parent's other neighbours (walls and
///                  particles that are not fragments of the same breakage step): on the first
///                  force pass each such contact starts at the normal force lambda K_c s instead of
///                  0, with one lambda per parent such that the energy in the fragments' own springs,
///                  sum F^2 / (2 K_c,i), is (E_cs - E) m; lambda <= 1 (the loading envelope K_c s,
///                  which the spec warns against: it would break every small fragment at once), the
///                  rest is lost as before. Contacts between two fresh fragments start at zero.

#include <string>

namespace oredem {

enum class FragmentInheritance { none, damage, stored_energy };

/// \brief "none", "damage" or "stored_energy", as written in case files.
inline const char* fragment_inheritance_name(FragmentInheritance f) {
  switch (f) {
    case FragmentInheritance::none: return "none";
    case FragmentInheritance::damage: return "damage";
    case FragmentInheritance::stored_energy: return "stored_energy";
  }
  return "?";
}

}  // namespace oredem

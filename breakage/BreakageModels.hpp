#pragma once
/// \file
/// \brief The list of breakage models: the one place that maps a material's BreakageModelKind to
/// its model, for the device trigger (kernels/BreakageTrigger.hpp), the host (a new particle's
/// state, a broken particle's progeny: engine/Simulation.cpp, engine/stages/Breakage.cpp) and
/// the verification's analytical references (cases/verification/driver/Comparison.cpp).
///
/// A model is a trivially copyable struct of its parameters with KOKKOS_INLINE_FUNCTION members
/// (the interface is listed in breakage/TavaresModel.hpp): initial_state, its device trigger
/// on_step (its damage rule and breakage decision around the shared event bookkeeping of
/// breakage/StressingEvent.hpp), progeny and
/// min_breakage_ratio, and for the verification fresh_breakage_probability. One double per
/// particle is its state (the particle store's `fracture_energy` slot): Tavares keeps the current
/// fracture energy there, Ab-t10 the cumulative specific energy E_cum.
///
/// A material (core/Material.hpp, MaterialProperties) keeps one parameter struct per model beside
/// its `model` kind (not a union: the structs stay plain and trivially copyable for the device,
/// and the existing code names them directly); only the chosen model's struct is written by the
/// materials reader (io/MaterialsFile.cpp) and read through visit_breakage_model.
///
/// Adding a third model:
///   1. its parameters struct in breakage/Parameters.hpp and its enumerator in BreakageModelKind;
///   2. its model struct with the interface, in its own header (as breakage/AbT10.hpp);
///   3. a member of that parameters type in MaterialProperties (core/Material.hpp);
///   4. one case in visit_breakage_model below;
///   5. its keys in io/MaterialsFile.cpp (kModels and a read_<model> function);
///   6. for the verification: its population curves (breakage/Population.hpp: repeated_impact_broken,
///      varying_impacts_broken overloads for the model).
/// The trigger, the insertion of particles and fragments, the cut and the verification's
/// probability references then work through visit_breakage_model without further change.

#include "breakage/AbT10.hpp"
#include "breakage/Parameters.hpp"
#include "breakage/TavaresModel.hpp"
#include "core/Material.hpp"

namespace oredem::breakage {

/// \brief Whether particles of a material of this kind can break (and so need the trigger).
KOKKOS_INLINE_FUNCTION constexpr bool is_breakable(BreakageModelKind kind) {
  return kind != BreakageModelKind::unbreakable;
}

/// \brief Calls \p f with the model of material \p m (a TavaresModel, an AbT10Model, ...) built
/// from its own parameters; returns false (and does not call \p f) for an unbreakable material.
/// \p f is typically a generic lambda, `[&](const auto& model) { ... }`; on the device too.
template <class F>
KOKKOS_INLINE_FUNCTION bool visit_breakage_model(const MaterialProperties& m, F&& f) {
  switch (m.model) {
    case BreakageModelKind::tavares: f(TavaresModel{m.tavares}); return true;
    case BreakageModelKind::ab_t10: f(AbT10Model{m.ab_t10}); return true;
    case BreakageModelKind::unbreakable: return false;
  }
  return false;
}

}  // namespace oredem::breakage

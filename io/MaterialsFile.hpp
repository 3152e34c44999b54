#pragma once
/// \file
/// \brief Materials files: the `materials:` map and `pairs:` list of a YAML file (or of a case
/// file that embeds them) read into a MaterialLibrary, with line-numbered errors (CaseError).
///
/// Format (the shipped cases/materials.yaml is the full example):
///
///     materials:
///       copper_ore:
///         density: 2930 kg/m3                # > 0
///         young_modulus: 5e8 Pa              # > 0
///         poisson_ratio: 0.25                # optional, in (-1, 0.5); a hertz_mindlin pair needs it
///         breakage:                          # required
///           model: tavares                   # tavares | ab_t10 | unbreakable
///           e_inf: 213.5 J/kg                # > 0
///           d0: 8.073 mm                     # > 0
///           phi: 1.219                       # > 0
///           sigma: 0.799                     # > 0
///           e_max: none                      # optional: none / empty (no truncation) or > 0 J/kg
///           gamma: 5.0                       # > 0
///           A: 67.7 %                        # in (0, 100]; a bare number is percent too
///           b_prime: 0.029                   # > 0
///           tn: { t1.2: [0.51, 11.95], ... } # alpha, beta > 0 for each of t1.2 t1.5 t2 t4 t25 t50 t75
///           min_specific_energy: 0.1 J/kg    # optional, default 0.1 J/kg, > 0
///           min_breakage_ratio: 0.05         # optional, default 0.05 (1/20), in (0, 1)
///       steel:
///         density: 7800 kg/m3
///         young_modulus: 1e11 Pa
///         breakage: unbreakable              # or { model: unbreakable }
///     pairs:                                 # optional; one entry per unordered pair
///       - materials: [copper_ore, steel]     # known materials; [steel, steel] is allowed
///         contact_law: hysteretic_linear     # optional: hysteretic_linear (default) | hertz_mindlin
///         static_friction: 0.5               # >= 0
///         dynamic_friction: 0.5              # >= 0
///         tangential_stiffness_ratio: 1      # optional, default 1, > 0; hysteretic_linear only
///         restitution: 0.3                   # in (0, 1]
///
/// An Ab-t10 material (spec section 6, breakage/AbT10.hpp) has `model: ab_t10` with
///
///         breakage:
///           model: ab_t10
///           M: 50 %                          # maximum t10, in (0, 100]
///           S: 0.02 kg/J                     # > 0: breakage rate per cumulative J/kg at d_ref (3.39)
///           d_ref: 10 mm                     # > 0: reference size
///           e_min_ref: 2 J/kg                # >= 0: threshold E_min at d_ref, E_min = e_min_ref d_ref / d (3.42)
///           tn: { t1.2: [0.51, 11.95], ... } # required: its progeny's t_n from its t10 (3.26)
///           min_specific_energy: 0.1 J/kg    # optional, as for tavares (its stressing events)
///           min_breakage_ratio: 0.05         # optional, as for tavares
///
/// all stored in the material's AbT10Parameters (its TavaresParameters stay unset and unread).
/// Dimensional values need their units. Unknown keys are errors.

#include <string>
#include <utility>
#include <vector>

#include "core/Material.hpp"
#include "io/CaseReader.hpp"

namespace oredem::io {

/// \brief The tn keys of a breakage block, in the order of breakage::tn_ratio(k).
const std::vector<std::string>& tn_keys();

/// \brief Reads one material from its map \p node (the value of `materials.NAME`).
Material read_material(const std::string& name, const CaseNode& node);

/// \brief Reads the `materials:` map (required) and the `pairs:` sequence (optional) of \p parent,
/// a map that may hold other keys (a case file); the caller checks \p parent's other keys.
MaterialLibrary read_material_library(const CaseNode& parent);

/// \brief Reads a materials file: a map of `materials:` and `pairs:` only.
MaterialLibrary load_materials_file(const std::string& path);

/// \brief The contact parameters of the pair (\p a, \p b) in either order, or nullptr.
const MaterialPairProperties* find_pair(const MaterialLibrary& library, const std::string& a, const std::string& b);

/// \brief The contact parameters of the pair (\p a, \p b) in either order; throws
/// std::out_of_range naming both materials when the library has no such pair.
const MaterialPairProperties& pair_properties(const MaterialLibrary& library, const std::string& a,
                                              const std::string& b);

/// \brief The same by material index (MaterialLibrary::find); throws std::out_of_range.
const MaterialPairProperties& pair_properties(const MaterialLibrary& library, int a, int b);

/// \brief The unordered pairs of the library's materials that have no contact parameters.
std::vector<std::pair<std::string, std::string>> missing_pairs(const MaterialLibrary& library);

}  // namespace oredem::io

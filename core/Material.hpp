#pragma once
/// \file
/// \brief Materials and material pairs. The device-usable part is a plain struct; names and the
/// table that maps them live on the host.

#include <limits>
#include <string>
#include <vector>

#include "breakage/Parameters.hpp"

namespace oredem {

/// \brief The properties of one material that kernels need (trivially copyable).
struct MaterialProperties {
  double density = 0;        ///< kg/m3
  double young_modulus = 0;  ///< Young's modulus Y, Pa (hysteretic_linear: contact stiffness K = Y d)
  /// Poisson's ratio nu; NaN when the material gives none (only hertz_mindlin pairs need it, and
  /// Simulation refuses such a pair of a material without one).
  double poisson_ratio = std::numeric_limits<double>::quiet_NaN();
  breakage::BreakageModelKind model = breakage::BreakageModelKind::unbreakable;
  breakage::TavaresParameters tavares;
  breakage::AbT10Parameters ab_t10;
};

/// \brief A named material.
struct Material {
  std::string name;
  MaterialProperties props;
};

/// \brief The contact law of a material pair (kernels/ContactLaws.hpp lists them).
enum class ContactLawKind : int {
  hysteretic_linear = 0,  ///< spec section 7: Walton-Braun normal spring, linear tangential spring
  hertz_mindlin = 1,      ///< Hertz normal force with Tsuji damping, Mindlin tangential stiffness
};

/// \brief Contact parameters of a pair of materials (spec section 7).
struct MaterialPairProperties {
  double static_friction = 0;
  double dynamic_friction = 0;
  double tangential_stiffness_ratio = 1;  ///< r_K = K_t / K_c (hysteretic_linear only)
  double restitution = 0;                 ///< eps
  ContactLawKind law = ContactLawKind::hysteretic_linear;
  /// hertz_mindlin: Tsuji's damping ratio alpha(eps), set from the restitution when the pair
  /// table is uploaded (Simulation::upload_tables); unused by hysteretic_linear.
  double damping = 0;
};

/// \brief A named pair of materials (order does not matter).
struct MaterialPair {
  std::string first, second;
  MaterialPairProperties props;
};

/// \brief All materials and pairs of a case or materials file.
struct MaterialLibrary {
  std::vector<Material> materials;
  std::vector<MaterialPair> pairs;

  /// \brief Index of the material called \p name, or -1.
  int find(const std::string& name) const {
    for (std::size_t i = 0; i < materials.size(); ++i)
      if (materials[i].name == name) return static_cast<int>(i);
    return -1;
  }
};

}  // namespace oredem

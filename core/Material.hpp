#pragma once
/// \file
/// \brief Materials and material pairs. The device-usable part is a plain struct; names and the
/// table that maps them live on the host.

#include <string>
#include <vector>

#include "breakage/Parameters.hpp"

namespace oredem {

/// \brief The properties of one material that kernels need (trivially copyable).
struct MaterialProperties {
  double density = 0;        ///< kg/m3
  double young_modulus = 0;  ///< bulk Young's modulus Y, Pa (contact stiffness K = Y d)
  breakage::BreakageModelKind model = breakage::BreakageModelKind::unbreakable;
  breakage::TavaresParameters tavares;
  breakage::AbT10Parameters ab_t10;
};

/// \brief A named material.
struct Material {
  std::string name;
  MaterialProperties props;
};

/// \brief Contact parameters of a pair of materials (spec section 7).
struct MaterialPairProperties {
  double static_friction = 0;
  double dynamic_friction = 0;
  double tangential_stiffness_ratio = 1;  ///< r_K = K_t / K_c
  double restitution = 0;                 ///< eps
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

#pragma once
/// \file
/// \brief What the engine's own files share (not for use outside engine/).

#include <stdexcept>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Material.hpp"
#include "core/Types.hpp"

namespace oredem::engine_detail {

using Policy = Kokkos::RangePolicy<ExecutionSpace>;

/// \brief The pair table of a library: entry (a, b) points at the contact parameters of materials
/// a and b (either order), or is null when the library has none.
inline std::vector<std::vector<const MaterialPairProperties*>> pair_lookup(const MaterialLibrary& library) {
  const std::size_t nm = library.materials.size();
  std::vector<std::vector<const MaterialPairProperties*>> table(nm, std::vector<const MaterialPairProperties*>(nm));
  for (const MaterialPair& p : library.pairs) {
    const int a = library.find(p.first), b = library.find(p.second);
    if (a < 0 || b < 0) throw std::invalid_argument("material pair " + p.first + "/" + p.second + ": unknown material");
    table[a][b] = table[b][a] = &p.props;
  }
  return table;
}

}  // namespace oredem::engine_detail

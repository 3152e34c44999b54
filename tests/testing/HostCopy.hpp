#pragma once
// Host copies of device Views for the tests and benchmarks: as a mirror View, or as a vector.
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"

namespace oredem::test {

/// A host copy of a device View.
template <class V>
auto host(const V& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);
}

/// A host copy of a rank-1 device View as a vector.
template <class V>
std::vector<typename V::non_const_value_type> to_vector(const V& v) {
  const auto h = host(v);
  return std::vector<typename V::non_const_value_type>(h.data(), h.data() + h.extent(0));
}

}  // namespace oredem::test

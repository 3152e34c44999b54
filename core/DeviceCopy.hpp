#pragma once
/// \file
/// \brief The one helper that copies a host vector into a new device View (set-up and the host's
/// few uploads: tables, wall meshes, patched slots, restored contacts).

#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"

namespace oredem {

/// \brief A device copy of \p v, labelled \p label.
template <class T>
Kokkos::View<T*, MemorySpace> to_device(const std::string& label, const std::vector<T>& v) {
  Kokkos::View<T*, MemorySpace> d(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), v.size());
  Kokkos::View<const T*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(v.data(), v.size());
  Kokkos::deep_copy(d, h);
  return d;
}

}  // namespace oredem

#pragma once
/// \file
/// \brief Scalar and small vector types used everywhere in oredem. SI units throughout.

#include <type_traits>

#include <Kokkos_Core.hpp>

namespace oredem {

/// \brief The floating-point type of all physical quantities.
using Real = double;

/// \brief Execution and memory spaces the simulation runs in (the default Kokkos device).
using ExecutionSpace = Kokkos::DefaultExecutionSpace;
using MemorySpace = ExecutionSpace::memory_space;
using HostSpace = Kokkos::HostSpace;
/// \brief Whether the kernels run on the host's threads (OpenMP, Serial): the CPU-only paths of
/// the kernels (chunked pair loops, prefetch hints) are chosen on it at compile time.
inline constexpr bool executes_on_host = std::is_same<ExecutionSpace, Kokkos::DefaultHostExecutionSpace>::value;

}  // namespace oredem

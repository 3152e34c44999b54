#pragma once
/// \file
/// \brief Scalar and small vector types used everywhere in oredem. SI units throughout.

#include <Kokkos_Core.hpp>

namespace oredem {

/// \brief The floating-point type of all physical quantities.
using Real = double;

/// \brief Execution and memory spaces the simulation runs in (the default Kokkos device).
using ExecutionSpace = Kokkos::DefaultExecutionSpace;
using MemorySpace = ExecutionSpace::memory_space;
using HostSpace = Kokkos::HostSpace;

}  // namespace oredem

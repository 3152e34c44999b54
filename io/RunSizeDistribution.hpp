#pragma once
/// \file
/// \brief The product size distribution at the end of `oredem run`: every live particle and the
/// tracked fines, by square-hole sieve size, for the whole system, each material and each
/// (material, particle group) (io/SizeDistribution.hpp).

#include <string>

#include "io/CaseFile.hpp"
#include "engine/Simulation.hpp"

namespace oredem::io {

/// \brief Writes DIR/size_distribution.csv (+ _mass.csv) and its PNG (a plotting failure is a
/// warning); groups are named particles0, particles1, ... after the case's generators.
void write_run_size_distribution(const Simulation& sim, const CaseDescription& c, const std::string& dir, bool quiet);

}  // namespace oredem::io

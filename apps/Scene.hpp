#pragma once
/// \file
/// \brief Builds the scene of a parsed case file (io/CaseFile.hpp) in a Simulation: shapes scaled
/// to the generators' sieve sizes, particles on lattices, walls. Errors found only now (a lattice
/// spacing below the particles' bounding diameter, a region too small, a timestep above the
/// rule's) are CaseErrors at the case file's line.

#include <cstdint>

#include "io/CaseFile.hpp"
#include "engine/Simulation.hpp"

namespace oredem::cli {

/// \brief The simulation settings of a case.
SimulationSettings simulation_settings(const io::CaseDescription& c);

/// \brief What add_case_particles created.
struct SceneCounts {
  int particles = 0;
  int shapes = 0;  ///< shape store entries: one per distinct (shape, size class)
};

/// \brief Number of size classes a size_range is binned into (at most; fewer for fewer particles).
constexpr int kMaxSizeClasses = 64;

/// \brief Adds the shapes and particles of every generator to \p sim (reproducible from
/// settings.seed). One shape store entry per distinct (shape, sieve size); a size_range is split
/// into min(64, count) classes of equal width, each particle drawing its class uniformly and
/// taking the class's central size. Lattice sites are filled x fastest, then y, then layer by
/// layer in z.
SceneCounts add_case_particles(const io::CaseDescription& c, Simulation& sim);

/// \brief Adds the case's walls.
void add_case_walls(const io::CaseDescription& c, Simulation& sim);

/// \brief After prepare(): a fixed timestep above the Loading N-Steps rule's is a CaseError at
/// settings.timestep.
void check_timestep(const io::CaseDescription& c, const Simulation& sim);

}  // namespace oredem::cli

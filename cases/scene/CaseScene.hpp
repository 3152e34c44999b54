#pragma once
/// \file
/// \brief Builds the scene of a parsed case file (io/CaseFile.hpp) in a Simulation: shapes scaled
/// to the generators' sieve sizes, particles on lattices, walls. Errors found only now (a lattice
/// spacing below the particles' bounding diameter, a region too small, a timestep above the
/// rule's) are CaseErrors at the case file's line. Used by `oredem run`; it sits with the cases
/// because it is what turns a case file into its scene.

#include <cstdint>

#include "io/CaseFile.hpp"
#include "engine/Simulation.hpp"

namespace oredem::scene {

/// \brief The simulation settings of a case.
SimulationSettings simulation_settings(const io::CaseDescription& c);

/// \brief What add_case_particles created.
struct SceneCounts {
  int particles = 0;
  int shapes = 0;  ///< shape store entries: one per distinct (shape, size class)
};

/// \brief Adds the shapes and particles of every generator to \p sim (reproducible from
/// settings.seed). One shape store entry per distinct (shape, sieve size); a size_range is split
/// into size classes (SizeClasses, ParticleDraws.hpp). Lattice sites are filled x fastest, then
/// y, then layer by layer in z.
SceneCounts add_case_particles(const io::CaseDescription& c, Simulation& sim);

/// \brief Adds the case's walls.
void add_case_walls(const io::CaseDescription& c, Simulation& sim);

/// \brief Adds the case's inlets, outlets, sensors and domain (settings.domain, or auto: the box
/// of the walls, particles and inlets grown by half its largest side on every side). Call after
/// add_case_particles and add_case_walls, before prepare(). An inlet the engine refuses (its
/// largest particles do not fit its area) is a CaseError at its area.
void add_case_feed(const io::CaseDescription& c, Simulation& sim);

/// \brief After prepare(): a fixed timestep above the Loading N-Steps rule's is a CaseError at
/// settings.timestep.
void check_timestep(const io::CaseDescription& c, const Simulation& sim);

}  // namespace oredem::scene

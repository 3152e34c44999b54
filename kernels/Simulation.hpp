#pragma once
/// \file
/// \brief The step pipeline of a DEM run (shared/design/ARCHITECTURE.md): broad phase (rebuilt
/// when the Verlet skin is used up), contact history remap, narrow phase + contact law per
/// pair, deterministic per-particle sums, integration. Device data stays on the device; the
/// host sees scalars (energies, the rebuild decision) and whatever is copied for output.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Material.hpp"
#include "core/ParticleStore.hpp"
#include "core/ShapeStore.hpp"
#include "core/Types.hpp"
#include "kernels/ContactForces.hpp"
#include "kernels/ContactHistory.hpp"
#include "kernels/NeighborList.hpp"

namespace oredem {

/// \brief Settings of a run that are not particles, shapes or walls.
struct SimulationSettings {
  Vec3 gravity{0, 0, -9.81};  ///< m/s2
  double timestep = 0;        ///< s; 0: from the Loading N-Steps rule
  int loading_steps = 15;     ///< N_load of the timestep rule
  double skin = 0;            ///< Verlet skin, m; 0: 0.2 x the smallest particle size
};

/// \brief Walls as the contact loop sees them for now: fixed triangles (velocity 0, always on).
struct FixedWallKinematics {
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(int, const Vec3&) const { return Vec3{}; }
  KOKKOS_INLINE_FUNCTION bool active(int) const { return true; }
};

/// \brief Energies of the system (J), summed on the device.
struct EnergyReport {
  double translational = 0, rotational = 0, potential = 0;  ///< potential: -m g . x
  double absorbed = 0;  ///< work absorbed by contacts since the start (dissipated + stored)
};

/// \brief A particle to add, placed by the centroid and body orientation of a stored shape;
/// mass, inertia and size follow from the shape and the material's density.
struct ParticleSpec {
  int shape = 0, material = 0;
  Vec3 position;     ///< centroid, m
  Quat orientation;  ///< body frame (the shape store's principal frame) to world
  Vec3 velocity, angular_velocity;
};

/// \brief A DEM run: particles, shapes, materials, walls, the step loop.
class Simulation {
 public:
  Simulation(MaterialLibrary materials, SimulationSettings settings);

  ShapeStore& shapes() { return shapes_; }
  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  const MaterialLibrary& materials() const { return library_; }

  /// \brief Adds particles of stored shapes (one batch); returns their slots.
  std::vector<int> add_particles(const std::vector<ParticleSpec>& specs);

  /// \brief Adds a fixed wall made of world triangles, of material \p material; returns its index.
  int add_fixed_wall(const std::vector<Triangle>& triangles, int material);

  /// \brief Uploads shapes, materials and walls, sets the timestep and builds the lists. Call
  /// after adding particles and walls, and again after adding more.
  void prepare();

  /// \brief Advances \p n steps.
  void step(int n = 1);

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double timestep() const { return dt_; }
  double skin() const { return skin_; }
  /// \brief Number of neighbour-list builds so far.
  int rebuilds() const { return rebuilds_; }
  /// \brief Wall-contact candidates beyond the per-particle capacity so far (should be 0).
  int wall_contact_overflow() const;

  /// \brief Energies, summed on the device.
  EnergyReport energies() const;
  /// \brief The timestep the Loading N-Steps rule gives for the particles and walls present.
  double rule_timestep() const;

 private:
  void upload_tables();
  void build_lists();
  void compute_forces();
  void integrate();

  MaterialLibrary library_;
  SimulationSettings settings_;
  ShapeStore shapes_;
  ParticleStore particles_;

  Kokkos::View<MaterialProperties*, MemorySpace> materials_;
  Kokkos::View<MaterialPairProperties**, MemorySpace> pair_table_;

  std::vector<Triangle> host_triangles_;
  std::vector<int> host_triangle_wall_, host_wall_material_;
  Kokkos::View<Triangle*, MemorySpace> triangles_;
  Kokkos::View<int*, MemorySpace> triangle_wall_, sharp_edges_, wall_material_;

  Kokkos::View<double*, MemorySpace> radius_;  ///< bounding radius per slot (-1: dead)
  BroadPhase broad_{0.0};
  bool lists_built_ = false;
  Kokkos::View<int*, MemorySpace> pp_row_, pw_row_;
  Kokkos::View<ContactKey*, MemorySpace> pp_keys_, pw_keys_;
  PairArrays pp_, pw_;
  Kokkos::View<int*, MemorySpace> overflow_;
  Kokkos::View<double*, MemorySpace> absorbed_total_;  ///< one value, accumulated every step

  double dt_ = 0, skin_ = 0, time_ = 0;
  std::int64_t steps_ = 0;
  int rebuilds_ = 0;
};

/// \brief Which edges of each triangle of a mesh are sharp (bit e for the edge from vertex e to
/// e + 1): boundary edges and convex edges (the neighbour bends away from the normal side);
/// flat and concave edges are not, so a particle sliding over them feels only faces.
std::vector<int> sharp_edge_flags(const std::vector<Triangle>& triangles, double cos_flat = 0.9999);

}  // namespace oredem

#pragma once
/// \file
/// \brief The particle store: one labelled Kokkos View per field ("oredem::<field>"), indexed by
/// slot. A particle keeps its slot and its id for life; removed particles leave a dead slot
/// (alive = 0) that a later insertion reuses (lowest slot first, so runs are reproducible).
/// Insertions and removals are batched: one upload per batch.

#include <cstdint>
#include <limits>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"
#include "core/Vec3.hpp"

namespace oredem {

/// \brief Everything needed to create one particle (host side).
struct ParticleInit {
  Vec3 position, velocity, angular_velocity;
  Quat orientation;
  double mass = 0;
  Vec3 inertia;  ///< principal moments of inertia, body frame, kg m2
  double size = 0;  ///< square-hole sieve size, m
  int shape = 0, material = 0;
  std::int64_t origin = -1;  ///< id of the original particle this one descends from (-1: itself)
  int group = 0;  ///< class of the original particle (the case's particle group; fragments inherit it)
  /// Breakage state (optional; the defaults make a particle that never breaks).
  double fracture_energy = std::numeric_limits<double>::infinity();  ///< the model's state: fracture energy (Tavares) or E_cum (Ab-t10), J/kg (+inf: unbreakable)
  int unbreakable_at_size = 0;         ///< 1: never queued for breakage (cannot be cut at its size)
};

/// \brief Device arrays of all particles.
class ParticleStore {
 public:
  template <class T>
  using View = Kokkos::View<T*, MemorySpace>;

  View<Vec3> position, velocity, angular_velocity, force, torque, inertia;
  View<Quat> orientation;
  View<double> mass, size;
  View<int> shape, material, alive;
  /// group: the original particle's class (index of the case's particle group), inherited by fragments.
  View<int> group;
  View<std::int64_t> id, origin;
  /// Breakage state (spec BREAKAGE_MODEL.md sections 1-3), kept by kernels/BreakageTrigger.hpp:
  /// fracture_energy: the breakage model's state slot (breakage/BreakageModels.hpp): Tavares, the
  /// current specific fracture energy E, J/kg, after the damage of past events; Ab-t10, the
  /// cumulative specific energy E_cum, J/kg (0 at creation); +inf for unbreakable materials. The
  /// name stays for the checkpoints and outputs that carry it. event_peak: the largest E_cs of the current stressing event
  /// (of the last one once it ended), J/kg; strain_energy: E_cs of the last step, J/kg.
  View<double> fracture_energy, event_peak, strain_energy;
  /// in_event: 1 while a stressing event lasts; broken: 1 once E_cs reached E (the particle was
  /// queued for breakage; it is never queued again); unbreakable_at_size: 1 for a particle that
  /// must never be queued (e.g. no valid tessellation at its size).
  View<int> in_event, broken, unbreakable_at_size;

  explicit ParticleStore(int capacity = 0) { reserve(capacity); }

  /// \brief Number of slots in use (alive or dead); kernels loop over [0, num_slots()).
  int num_slots() const { return num_slots_; }
  /// \brief Number of live particles.
  int num_alive() const { return num_slots_ - static_cast<int>(free_slots_.size()); }
  /// \brief Allocated slots.
  int capacity() const { return static_cast<int>(position.extent(0)); }
  /// \brief The id the next inserted particle gets.
  std::int64_t next_id() const { return next_id_; }

  /// \brief Grows every field to at least \p n slots, keeping the contents.
  void reserve(int n);

  /// \brief Inserts a batch (one upload); returns the slots used, in order. Ids are assigned
  /// consecutively from next_id().
  std::vector<int> insert(const std::vector<ParticleInit>& batch);

  /// \brief Removes the particles in \p slots (marks them dead, zeroes their mass-like fields).
  void remove(const std::vector<int>& slots);

  /// \brief Ids of an empty store start at \p first (default 0): runs that together make one
  /// population (a verification case run as one simulation per energy) keep their ids distinct,
  /// and with them the fracture energies and cuts keyed by id. Throws once particles were added.
  void start_ids_at(std::int64_t first);

  /// \brief Restores the bookkeeping after a checkpoint load of the device arrays.
  void restore_bookkeeping(int num_slots, std::int64_t next_id);

 private:
  int num_slots_ = 0;
  std::int64_t next_id_ = 0;
  std::vector<int> free_slots_;  ///< dead slots, kept sorted descending (back = lowest)
};

}  // namespace oredem

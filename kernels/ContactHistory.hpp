#pragma once
/// \file
/// \brief Contact history carried across neighbour-list rebuilds, keyed by identity: a
/// particle-particle pair by the two particles' ids, a particle-triangle pair by the particle's
/// id and the triangle's index (triangles are stable). Particles never change slots, so after a
/// build the new pair (i, j) looks for j in the old row i (rows are sorted: binary search) and
/// takes its history when the stored key matches (a reused slot has a new id, so its history is
/// not inherited). A patch needs no remap: pairs that last keep their slots
/// (kernels/PairRows.hpp).

#include <cstdint>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/NeighborList.hpp"

namespace oredem {

/// \brief Identity of a contact: (id of i, id of j) or (id of i, triangle index).
struct ContactKey {
  std::int64_t a = -1, b = -1;
  KOKKOS_INLINE_FUNCTION bool operator==(const ContactKey& o) const { return a == o.a && b == o.b; }
};

/// \brief Keys of the pairs of a list (-1, -1 for a free slot); \p second_is_particle: the
/// neighbour is a particle (use its id) or a triangle (use its index).
inline void fill_contact_keys(const PairList& pairs, const Kokkos::View<const std::int64_t*, MemorySpace>& id,
                              bool second_is_particle, const Kokkos::View<ContactKey*, MemorySpace>& keys) {
  Kokkos::parallel_for(
      "oredem::fill_contact_keys", Kokkos::RangePolicy<ExecutionSpace>(0, pairs.num_pairs()), KOKKOS_LAMBDA(const int p) {
        const int i = pairs.rows(p), j = pairs.neighbors(p);
        keys(p) = i < 0 ? ContactKey{} : ContactKey{id(i), second_is_particle ? id(j) : static_cast<std::int64_t>(j)};
      });
}

/// \brief The keys of the slots \p slots (\p num of them) of \p pairs, as fill_contact_keys.
inline void fill_contact_keys_of(const PairList& pairs, const Kokkos::View<const int*, MemorySpace>& slots, int num,
                                 const Kokkos::View<const std::int64_t*, MemorySpace>& id, bool second_is_particle,
                                 const Kokkos::View<ContactKey*, MemorySpace>& keys) {
  Kokkos::parallel_for(
      "oredem::fill_contact_keys_of", Kokkos::RangePolicy<ExecutionSpace>(0, num), KOKKOS_LAMBDA(const int k) {
        const int p = slots(k);
        const int i = pairs.rows(p), j = pairs.neighbors(p);
        keys(p) = i < 0 ? ContactKey{} : ContactKey{id(i), second_is_particle ? id(j) : static_cast<std::int64_t>(j)};
      });
}

/// \brief New history for the pairs of \p new_pairs, after a build, from the lists before it:
/// pair (i, j) looks for j in the old row i of \p old_rows (the full particle list, or the
/// particles' triangle rows) and takes that pair's history where the stored key matches (a reused
/// slot has a new id, so its history is not inherited). Each new pair's touching byte: 1 where
/// its history is not the no-contact form (history_apart).
inline void remap_contact_history(const PairIncidenceList& old_rows, const Kokkos::View<const ContactKey*, MemorySpace>& old_keys,
                                  const Kokkos::View<const ContactHistory*, MemorySpace>& old_history,
                                  const PairList& new_pairs, const Kokkos::View<const ContactKey*, MemorySpace>& new_keys,
                                  const Kokkos::View<ContactHistory*, MemorySpace>& new_history,
                                  const Kokkos::View<unsigned char*, MemorySpace>& new_touching) {
  const int num_old_rows = old_rows.num_rows();
  Kokkos::parallel_for(
      "oredem::remap_contact_history", Kokkos::RangePolicy<ExecutionSpace>(0, new_pairs.num_pairs()),
      KOKKOS_LAMBDA(const int p) {
        const int i = new_pairs.rows(p), j = new_pairs.neighbors(p);
        ContactHistory h{};
        if (i >= 0 && i < num_old_rows) {
          const int e = old_rows.find(i, j);
          if (e >= 0 && old_keys(old_rows.pairs(e)) == new_keys(p)) h = old_history(old_rows.pairs(e));
        }
        new_history(p) = h;
        new_touching(p) = history_apart(h) ? 0 : 1;
      });
}

}  // namespace oredem

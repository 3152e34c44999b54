#pragma once
/// \file
/// \brief Contact history carried across neighbour-list rebuilds, keyed by identity: a
/// particle-particle pair by the two particles' ids, a particle-triangle pair by the particle's
/// id and the triangle's index (triangles are stable). Slots never move, so the new pair
/// (i, j) looks for j in the old row i (rows are sorted: binary search) and takes its history
/// when the stored key matches (a reused slot has a new id, so its history is not inherited).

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

/// \brief Fills row(pair) = i for every pair of a CRS list.
inline void fill_pair_rows(const NeighborList& list, const Kokkos::View<int*, MemorySpace>& row) {
  const auto offsets = list.offsets;
  Kokkos::parallel_for(
      "oredem::fill_pair_rows", Kokkos::RangePolicy<ExecutionSpace>(0, list.num_rows()), KOKKOS_LAMBDA(const int i) {
        for (int p = offsets(i); p < offsets(i + 1); ++p) row(p) = i;
      });
}

/// \brief Keys of the pairs of a list; \p second_is_particle: j is a particle (use its id) or a
/// triangle (use j).
inline void fill_contact_keys(const NeighborList& list, const Kokkos::View<const int*, MemorySpace>& row,
                              const Kokkos::View<const std::int64_t*, MemorySpace>& id, bool second_is_particle,
                              const Kokkos::View<ContactKey*, MemorySpace>& keys) {
  const auto neighbors = list.neighbors;
  Kokkos::parallel_for(
      "oredem::fill_contact_keys", Kokkos::RangePolicy<ExecutionSpace>(0, list.num_pairs()), KOKKOS_LAMBDA(const int p) {
        const int j = neighbors(p);
        keys(p) = ContactKey{id(row(p)), second_is_particle ? id(j) : static_cast<std::int64_t>(j)};
      });
}

/// \brief New history for the pairs of \p new_list from the old list's history, and each new
/// pair's touching byte: 1 where its history is not the no-contact form (history_apart).
/// \p kept_rows (optional, BroadPhase::rows_kept_pairs after a patch): rows whose pairs are the old
/// row's, in order, between slots the patch did not change (the same particles): their history
/// is copied by position, without a key search.
inline void remap_contact_history(const NeighborList& old_list, const Kokkos::View<const ContactKey*, MemorySpace>& old_keys,
                                  const Kokkos::View<const ContactHistory*, MemorySpace>& old_history,
                                  const NeighborList& new_list, const Kokkos::View<const int*, MemorySpace>& new_row,
                                  const Kokkos::View<const ContactKey*, MemorySpace>& new_keys,
                                  const Kokkos::View<ContactHistory*, MemorySpace>& new_history,
                                  const Kokkos::View<unsigned char*, MemorySpace>& new_touching,
                                  const Kokkos::View<const int*, MemorySpace>& kept_rows = {}) {
  const int old_rows = old_list.num_rows();
  const auto old_offsets = old_list.offsets;
  const auto old_neighbors = old_list.neighbors;
  const auto new_neighbors = new_list.neighbors;
  const auto new_offsets = new_list.offsets;
  const int num_kept = static_cast<int>(kept_rows.extent(0));
  Kokkos::parallel_for(
      "oredem::remap_contact_history", Kokkos::RangePolicy<ExecutionSpace>(0, new_list.num_pairs()),
      KOKKOS_LAMBDA(const int p) {
        const int i = new_row(p), j = new_neighbors(p);
        ContactHistory h{};
        if (i < num_kept && i < old_rows && kept_rows(i)) {
          h = old_history(old_offsets(i) + (p - new_offsets(i)));
        } else if (i < old_rows) {
          int lo = old_offsets(i), hi = old_offsets(i + 1);
          while (lo < hi) {
            const int mid = (lo + hi) / 2;
            if (old_neighbors(mid) < j)
              lo = mid + 1;
            else
              hi = mid;
          }
          if (lo < old_offsets(i + 1) && old_neighbors(lo) == j && old_keys(lo) == new_keys(p)) h = old_history(lo);
        }
        new_history(p) = h;
        new_touching(p) = history_apart(h) ? 0 : 1;
      });
}

}  // namespace oredem

#pragma once
/// \file
/// \brief Contact history carried across neighbour-list rebuilds, keyed by identity: a
/// particle-particle pair by the two particles' ids, a particle-triangle pair by the particle's
/// id and the triangle's index (triangles are stable). Particles never change slots, so after a
/// build the new pair (i, j) looks for j in the old row i (rows are sorted: binary search) and
/// takes its history when the stored key matches (a reused slot has a new id, so its history is
/// not inherited). A patch needs no remap: pairs that last keep their slots
/// (kernels/PairRows.hpp).

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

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

/// \brief Contacts held by key outside the lists (a checkpoint's), as the "lists before" of
/// remap_contact_history: each contact in the row of the slot its first particle has now (the
/// lower slot of a particle pair: a key whose particles changed order is turned round), sorted
/// by the other slot or the triangle, with its key and history. The same remap then serves a
/// rebuild, a restart and, later, particles that move to other slots (migration, re-sorting):
/// \p slot_id gives the id of every slot now.
struct KeyedContacts {
  PairIncidenceList rows;
  Kokkos::View<ContactKey*, MemorySpace> keys;
  Kokkos::View<ContactHistory*, MemorySpace> history;
};

inline KeyedContacts keyed_contacts(const std::vector<ContactKey>& keys, const std::vector<ContactHistory>& history,
                                    const std::vector<std::int64_t>& slot_id, bool second_is_particle) {
  std::unordered_map<std::int64_t, int> slot_of;
  slot_of.reserve(slot_id.size());
  for (std::size_t s = 0; s < slot_id.size(); ++s) slot_of[slot_id[s]] = static_cast<int>(s);
  struct Entry {
    int row, neighbor;
    ContactKey key;
    ContactHistory history;
  };
  std::vector<Entry> entries;
  entries.reserve(keys.size());
  for (std::size_t c = 0; c < keys.size(); ++c) {
    const auto a = slot_of.find(keys[c].a);
    if (a == slot_of.end()) continue;
    Entry e{a->second, static_cast<int>(keys[c].b), keys[c], history[c]};
    if (second_is_particle) {
      const auto b = slot_of.find(keys[c].b);
      if (b == slot_of.end()) continue;
      e.neighbor = b->second;
      if (e.neighbor < e.row) {
        std::swap(e.row, e.neighbor);
        std::swap(e.key.a, e.key.b);
      }
    }
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& x, const Entry& y) { return x.row < y.row || (x.row == y.row && x.neighbor < y.neighbor); });
  const int rows = static_cast<int>(slot_id.size()), m = static_cast<int>(entries.size());
  std::vector<int> begin(rows, 0), end(rows, 0), neighbors(m), pairs(m);
  std::vector<ContactKey> sorted_keys(m);
  std::vector<ContactHistory> sorted_history(m);
  for (int k = 0; k < m; ++k) {
    neighbors[k] = entries[k].neighbor;
    pairs[k] = k;
    sorted_keys[k] = entries[k].key;
    sorted_history[k] = entries[k].history;
    ++end[entries[k].row];
  }
  for (int r = 0, at = 0; r < rows; ++r) {
    begin[r] = at;
    at += end[r];
    end[r] = at;
  }
  KeyedContacts out;
  out.rows = PairIncidenceList{to_device("oredem::keyed_contacts::begin", begin), to_device("oredem::keyed_contacts::end", end),
                               to_device("oredem::keyed_contacts::neighbors", neighbors),
                               to_device("oredem::keyed_contacts::pairs", pairs)};
  out.keys = to_device("oredem::keyed_contacts::keys", sorted_keys);
  out.history = to_device("oredem::keyed_contacts::history", sorted_history);
  return out;
}

}  // namespace oredem

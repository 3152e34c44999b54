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
#include <vector>

#include <Kokkos_Core.hpp>
#include <Kokkos_Sort.hpp>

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

namespace keyed_detail {

/// \brief The first position in sorted[0, n) not less than \p v.
KOKKOS_INLINE_FUNCTION int lower_bound(const Kokkos::View<std::int64_t*, MemorySpace>& sorted, int n, std::int64_t v) {
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (sorted(mid) < v)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

/// \brief The slot of a particle id (-1 where no slot has it).
struct SlotOf {
  Kokkos::View<std::int64_t*, MemorySpace> sorted;  ///< the slots' ids, ascending
  Kokkos::View<int*, MemorySpace> slot_at;          ///< the slot of each sorted id
  int n;
  KOKKOS_INLINE_FUNCTION int operator()(std::int64_t id) const {
    const int p = lower_bound(sorted, n, id);
    return p < n && sorted(p) == id ? slot_at(p) : -1;
  }
};

}  // namespace keyed_detail

/// \brief keyed_contacts of contacts on the device: every step on the device (the slots' ids
/// sorted, each key's slots found by binary search, the contacts counted and placed per row and
/// each row sorted by its other side), so that it serves a restart and, later, particles that
/// migrate or are re-sorted. \p slot_id holds the id of every slot now (unique: a particle keeps
/// its id for life, and a dead slot the id it had); contacts whose particles have no slot are
/// dropped. The result depends only on the input, not on the thread count.
inline KeyedContacts keyed_contacts(const Kokkos::View<const ContactKey*, MemorySpace>& keys,
                                    const Kokkos::View<const ContactHistory*, MemorySpace>& history,
                                    const Kokkos::View<const std::int64_t*, MemorySpace>& slot_id, bool second_is_particle) {
  using Policy = Kokkos::RangePolicy<ExecutionSpace>;
  using IntView = Kokkos::View<int*, MemorySpace>;
  const int n = static_cast<int>(slot_id.extent(0)), m = static_cast<int>(keys.extent(0));
  // id -> slot: the ids sorted, and the slot at each sorted position.
  Kokkos::View<std::int64_t*, MemorySpace> sorted(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::ids"), n);
  Kokkos::deep_copy(sorted, slot_id);
  if (n > 1) Kokkos::sort(sorted);
  const IntView slot_at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::slot_at"), n);
  Kokkos::parallel_for(
      "oredem::keyed_contacts::slot_at", Policy(0, n),
      KOKKOS_LAMBDA(const int s) { slot_at(keyed_detail::lower_bound(sorted, n, slot_id(s))) = s; });
  const keyed_detail::SlotOf slot_of{sorted, slot_at, n};

  // Each contact's row and other side (the lower slot first for a particle pair), counted per row.
  const IntView row(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::row"), m);
  const IntView other(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::other"), m);
  const IntView count("oredem::keyed_contacts::count", n);
  Kokkos::parallel_for(
      "oredem::keyed_contacts::find_slots", Policy(0, m), KOKKOS_LAMBDA(const int c) {
        int a = slot_of(keys(c).a), b = static_cast<int>(keys(c).b);
        if (second_is_particle) {
          b = a < 0 ? -1 : slot_of(keys(c).b);
          if (b >= 0 && b < a) {
            const int t = a;
            a = b;
            b = t;
          }
        }
        const bool kept = a >= 0 && b >= 0;
        row(c) = kept ? a : -1;
        other(c) = b;
        if (kept) Kokkos::atomic_add(&count(a), 1);
      });
  const IntView offsets("oredem::keyed_contacts::offsets", n + 1);
  const int kept = broadphase::exclusive_scan("oredem::keyed_contacts::scan", count, offsets);

  // Placed per row (in any order), then each row sorted by its other side.
  const IntView fill("oredem::keyed_contacts::fill", n);
  const IntView source(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::source"), kept);
  KeyedContacts out;
  out.rows.begin = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::begin"), n);
  out.rows.end = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::end"), n);
  out.rows.neighbors = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::neighbors"), kept);
  out.rows.pairs = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::pairs"), kept);
  out.keys = Kokkos::View<ContactKey*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::keyed_contacts::keys"), kept);
  out.history = Kokkos::View<ContactHistory*, MemorySpace>("oredem::keyed_contacts::history", kept);
  const KeyedContacts o = out;
  Kokkos::parallel_for(
      "oredem::keyed_contacts::place", Policy(0, m), KOKKOS_LAMBDA(const int c) {
        const int r = row(c);
        if (r < 0) return;
        const int e = offsets(r) + Kokkos::atomic_fetch_add(&fill(r), 1);
        o.rows.neighbors(e) = other(c);
        source(e) = c;
      });
  Kokkos::parallel_for(
      "oredem::keyed_contacts::sort_rows", Policy(0, n), KOKKOS_LAMBDA(const int r) {
        const int b = offsets(r), e = offsets(r + 1);
        o.rows.begin(r) = b;
        o.rows.end(r) = e;
        for (int k = b + 1; k < e; ++k) {  // insertion sort: rows are short, and their sides unique
          const int v = o.rows.neighbors(k), src = source(k);
          int q = k - 1;
          while (q >= b && o.rows.neighbors(q) > v) {
            o.rows.neighbors(q + 1) = o.rows.neighbors(q);
            source(q + 1) = source(q);
            --q;
          }
          o.rows.neighbors(q + 1) = v;
          source(q + 1) = src;
        }
      });
  Kokkos::parallel_for(
      "oredem::keyed_contacts::gather", Policy(0, kept), KOKKOS_LAMBDA(const int e) {
        const int c = source(e);
        ContactKey k = keys(c);
        if (second_is_particle && slot_id(row(c)) != k.a) {  // turned round: the lower slot first
          const std::int64_t t = k.a;
          k.a = k.b;
          k.b = t;
        }
        o.keys(e) = k;
        o.history(e) = history(c);
        o.rows.pairs(e) = e;
      });
  return out;
}

/// \brief The same for a checkpoint's contacts, held on the host.
inline KeyedContacts keyed_contacts(const std::vector<ContactKey>& keys, const std::vector<ContactHistory>& history,
                                    const Kokkos::View<const std::int64_t*, MemorySpace>& slot_id, bool second_is_particle) {
  return keyed_contacts(to_device("oredem::keyed_contacts::saved_keys", keys),
                        to_device("oredem::keyed_contacts::saved_history", history), slot_id, second_is_particle);
}

}  // namespace oredem

#pragma once
/// \file
/// \brief The storage of the contact lists that a patch edits in place: pairs in slots that stay
/// put (PairSlots), and rows with room (RowStorage), so that adding and removing particles costs
/// O(changed entries), not O(list entries).
///
/// - A pair keeps its slot from the list update that made it to the one that drops it, so its
///   per-pair data (force, history, key, separation horizon) never moves while it lasts. A slot
///   freed by a removal is reused by a later patch (the lowest free slots first, so the layout
///   depends only on the sequence of changes); the slot count grows past the free slots only.
///   A free slot has row -1, and every pair loop skips it.
/// - A row (a particle's neighbours, a triangle's particles) has a begin, an end and a room: a row
///   that gains entries merges them in place while they fit, and otherwise moves, with room to
///   spare, to the end of the entry storage; the space it leaves is reclaimed by the next build.
///   Rows stay sorted by neighbour, so every sum over a row has one order whatever the history of
///   patches: the same as after a build over the same state.
/// - Storage grows geometrically and keeps its contents (grow_keeping); a build starts it compact,
///   with room for the patches to come.

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "core/DeviceCopy.hpp"
#include "core/Types.hpp"
#include "kernels/BroadPhaseCrs.hpp"
#include "kernels/GrowingBuffer.hpp"

namespace oredem {

/// \brief Pairs by slot: pair p joins rows(p) (a particle; the lower slot of a particle pair) and
/// neighbors(p) (the higher particle, or a triangle). rows(p) = -1: a free slot.
struct PairList {
  Kokkos::View<int*, MemorySpace> rows;
  Kokkos::View<int*, MemorySpace> neighbors;

  /// \brief Slots in use, free ones included (the range of a pair loop), on host or device.
  KOKKOS_INLINE_FUNCTION int num_pairs() const { return static_cast<int>(rows.extent(0)); }
  /// \brief Whether slot \p p holds a pair.
  KOKKOS_INLINE_FUNCTION bool used(int p) const { return rows(p) >= 0; }
};

/// \brief A neighbour list whose entries refer to pairs stored elsewhere: per row, its neighbours
/// ascending with the pair of each (a particle's particle pairs, a particle's or a triangle's
/// particle-triangle pairs). Row i is entries [begin(i), end(i)).
struct PairIncidenceList {
  Kokkos::View<int*, MemorySpace> begin;      ///< per row
  Kokkos::View<int*, MemorySpace> end;        ///< per row
  Kokkos::View<int*, MemorySpace> neighbors;  ///< ascending within each row
  Kokkos::View<int*, MemorySpace> pairs;      ///< pair index of each entry

  /// \brief Number of rows, on host or device.
  KOKKOS_INLINE_FUNCTION int num_rows() const { return static_cast<int>(begin.extent(0)); }
  /// \brief Number of neighbours of row i.
  KOKKOS_INLINE_FUNCTION int num_neighbors(int i) const { return end(i) - begin(i); }
  /// \brief The n-th neighbour of row i (ascending in n).
  KOKKOS_INLINE_FUNCTION int neighbor(int i, int n) const { return neighbors(begin(i) + n); }
  /// \brief The index of the pair (row i, its n-th neighbour) in the owning list.
  KOKKOS_INLINE_FUNCTION int pair_index(int i, int n) const { return pairs(begin(i) + n); }
  /// \brief The entry of neighbour \p j in row \p i, or -1 (binary search).
  KOKKOS_INLINE_FUNCTION int find(int i, int j) const {
    const int e = broadphase::first_not_less(neighbors.data(), begin(i), end(i), j);
    return e < end(i) && neighbors(e) == j ? e : -1;
  }
};

/// \brief Owner of a PairList's slots (see the file comment).
class PairSlots {
 public:
  /// \brief The pairs now (slots [0, size())).
  PairList list() const {
    const Kokkos::pair<int, int> used(0, size_);
    return PairList{Kokkos::subview(rows_, used), Kokkos::subview(neighbors_, used)};
  }
  int size() const { return size_; }
  int num_free() const { return static_cast<int>(free_.size()); }

  /// \brief After a build: the pairs (rows(p), neighbors(p)), p < n, no free slot; room for the
  /// patches to come.
  void assign(const Kokkos::View<int*, MemorySpace>& rows, const Kokkos::View<int*, MemorySpace>& neighbors, int n) {
    reserve_fresh(n + n / 4 + 64);
    const Kokkos::pair<int, int> used(0, n);
    Kokkos::deep_copy(Kokkos::subview(rows_, used), Kokkos::subview(rows, used));
    Kokkos::deep_copy(Kokkos::subview(neighbors_, used), Kokkos::subview(neighbors, used));
    size_ = n;
    free_.clear();
  }

  /// \brief Frees the pairs \p freed (distinct, on the device; \p num of them): their slots get
  /// row and neighbour -1 and become reusable.
  void release(const Kokkos::View<int*, MemorySpace>& freed, int num) {
    if (num == 0) return;
    auto rows = rows_;
    auto neighbors = neighbors_;
    Kokkos::parallel_for(
        "oredem::pair_slots::release", broadphase::Policy(0, num), KOKKOS_LAMBDA(const int k) {
          rows(freed(k)) = -1;
          neighbors(freed(k)) = -1;
        });
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(freed, Kokkos::pair<int, int>(0, num)));
    std::vector<int> add(h.data(), h.data() + num);
    std::sort(add.begin(), add.end());
    std::vector<int> merged(free_.size() + add.size());
    std::merge(free_.begin(), free_.end(), add.begin(), add.end(), merged.begin());
    free_.swap(merged);
  }

  /// \brief Slots for \p m new pairs, on the device: the lowest free slots first, then new ones
  /// past the end (the storage grows, keeping its contents). The caller writes their rows and
  /// neighbours (write()).
  Kokkos::View<int*, MemorySpace> allocate(int m) {
    const int reused = std::min<int>(m, static_cast<int>(free_.size()));
    std::vector<int> slots(free_.begin(), free_.begin() + reused);
    free_.erase(free_.begin(), free_.begin() + reused);
    for (int k = reused; k < m; ++k) slots.push_back(size_ + (k - reused));
    const int grown = size_ + (m - reused);
    grow_keeping(rows_, size_, grown, "oredem::pair_slots::rows");
    grow_keeping(neighbors_, size_, grown, "oredem::pair_slots::neighbors");
    size_ = grown;
    return to_device("oredem::pair_slots::allocated", slots);
  }

  /// \brief Writable views of the storage (for the kernel that fills allocated slots).
  const Kokkos::View<int*, MemorySpace>& rows_storage() const { return rows_; }
  const Kokkos::View<int*, MemorySpace>& neighbors_storage() const { return neighbors_; }

 private:
  void reserve_fresh(int n) {
    if (n <= static_cast<int>(rows_.extent(0))) return;
    rows_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::pair_slots::rows"), n);
    neighbors_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::pair_slots::neighbors"), n);
  }

  Kokkos::View<int*, MemorySpace> rows_, neighbors_;
  int size_ = 0;
  std::vector<int> free_;  ///< ascending
};

/// \brief What one patch does to the rows of a RowStorage: rows that keep their entries whose
/// pair is still used and gain others (`edited`, ascending, with their gained entries grouped by
/// `gain_offsets` and ascending within each), and rows whose entries are all new (`fresh`,
/// ascending, entries grouped by `fresh_offsets`, ascending within each). Rows to empty are
/// emptied before (RowStorage::empty()).
struct RowEdits {
  Kokkos::View<int*, MemorySpace> edited, gain_offsets, gain_neighbors, gain_pairs;
  Kokkos::View<int*, MemorySpace> fresh, fresh_offsets, fresh_neighbors, fresh_pairs;
  int num_edited = 0, num_fresh = 0;
};

/// \brief Owner of a PairIncidenceList's rows with room (see the file comment).
class RowStorage {
 public:
  /// \brief The rows now.
  PairIncidenceList list() const {
    const Kokkos::pair<int, int> rows(0, rows_);
    const Kokkos::pair<int, int> used(0, used_);
    return PairIncidenceList{Kokkos::subview(begin_, rows), Kokkos::subview(end_, rows), Kokkos::subview(neighbors_, used),
                             Kokkos::subview(pairs_, used)};
  }
  int num_rows() const { return rows_; }
  /// \brief Entries of the storage in use, the space that moved rows left included.
  int used_entries() const { return used_; }

  /// \brief After a build: \p n rows in compressed-row form (\p offsets, n + 1 of them), compact.
  void assign(const Kokkos::View<int*, MemorySpace>& offsets, const Kokkos::View<int*, MemorySpace>& neighbors,
              const Kokkos::View<int*, MemorySpace>& pairs, int n) {
    int total = 0;
    if (n > 0) Kokkos::deep_copy(total, Kokkos::subview(offsets, n));
    // New storage every build: the engine's remap reads the rows before it while it fills the
    // new pairs' history (kernels/ContactHistory.hpp).
    const int row_room = n + n / 4 + 64, entry_room = total + total / 4 + 256;
    begin_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::begin"), row_room);
    end_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::end"), row_room);
    room_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::room"), row_room);
    neighbors_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::neighbors"), entry_room);
    pairs_ = Kokkos::View<int*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::pairs"), entry_room);
    auto b = begin_, e = end_, r = room_;
    Kokkos::parallel_for(
        "oredem::rows::assign", broadphase::Policy(0, n), KOKKOS_LAMBDA(const int i) {
          b(i) = offsets(i);
          e(i) = offsets(i + 1);
          r(i) = offsets(i + 1);
        });
    const Kokkos::pair<int, int> used(0, total);
    Kokkos::deep_copy(Kokkos::subview(neighbors_, used), Kokkos::subview(neighbors, used));
    Kokkos::deep_copy(Kokkos::subview(pairs_, used), Kokkos::subview(pairs, used));
    rows_ = n;
    used_ = total;
  }

  /// \brief Makes the rows [num_rows(), n) exist, empty (rows are never taken away).
  void add_rows(int n) {
    if (n <= rows_) return;
    grow_keeping(begin_, rows_, n, "oredem::rows::begin");
    grow_keeping(end_, rows_, n, "oredem::rows::end");
    grow_keeping(room_, rows_, n, "oredem::rows::room");
    auto b = begin_, e = end_, r = room_;
    Kokkos::parallel_for(
        "oredem::rows::add", broadphase::Policy(rows_, n), KOKKOS_LAMBDA(const int i) { b(i) = e(i) = r(i) = 0; });
    rows_ = n;
  }

  /// \brief Empties the rows \p rows (on the device, \p num of them, each < num_rows()).
  void empty(const Kokkos::View<int*, MemorySpace>& rows, int num) {
    auto b = begin_, e = end_;
    Kokkos::parallel_for(
        "oredem::rows::empty", broadphase::Policy(0, num), KOKKOS_LAMBDA(const int k) { e(rows(k)) = b(rows(k)); });
  }

  /// \brief Applies \p edits: an edited row drops its entries whose pair \p pairs no longer uses
  /// and merges in its gains, in place where they fit, else moved to the end with room; a fresh
  /// row is written at the end with room.
  void apply(const RowEdits& edits, const PairList& pairs) {
    const int ne = edits.num_edited, nf = edits.num_fresh;
    if (ne + nf == 0) return;
    auto b = begin_, e = end_, r = room_;
    auto nb = neighbors_, pr = pairs_;
    const auto edited = edits.edited, go = edits.gain_offsets, gn = edits.gain_neighbors, gp = edits.gain_pairs;
    const auto fresh = edits.fresh, fo = edits.fresh_offsets;
    const auto used_by = pairs.rows;
    // Per row, the room it needs at the end (0: its entries fit where it is).
    broadphase::IntView need(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::need"), ne + nf);
    broadphase::IntView at(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::rows::at"), ne + nf + 1);
    Kokkos::parallel_for(
        "oredem::rows::need", broadphase::Policy(0, ne + nf), KOKKOS_LAMBDA(const int k) {
          int length;
          if (k < ne) {
            const int i = edited(k);
            int kept = 0;
            for (int q = b(i); q < e(i); ++q) kept += used_by(pr(q)) >= 0 ? 1 : 0;
            length = kept + go(k + 1) - go(k);
            if (b(i) + length <= r(i)) {
              need(k) = 0;
              return;
            }
          } else {
            length = fo(k - ne + 1) - fo(k - ne);
          }
          need(k) = length + length / 2 + 4;
        });
    const int total = broadphase::exclusive_scan("oredem::rows::need_scan", need, at);
    const int base = used_;
    grow_keeping(neighbors_, used_, used_ + total, "oredem::rows::neighbors");
    grow_keeping(pairs_, used_, used_ + total, "oredem::rows::pairs");
    used_ += total;
    nb = neighbors_;
    pr = pairs_;
    Kokkos::parallel_for(
        "oredem::rows::edit", broadphase::Policy(0, ne), KOKKOS_LAMBDA(const int k) {
          const int i = edited(k);
          // The entries kept, compacted to the front of the row (order kept).
          int w = b(i);
          for (int q = b(i); q < e(i); ++q)
            if (used_by(pr(q)) >= 0) {
              nb(w) = nb(q);
              pr(w) = pr(q);
              ++w;
            }
          const int kept = w - b(i), g0 = go(k), g = go(k + 1) - g0;
          if (need(k) == 0) {
            // Merged in place from the back: kept [b, b + kept), gains [g0, g0 + g).
            int a = b(i) + kept - 1, c = g - 1, out = b(i) + kept + g - 1;
            while (c >= 0) {
              if (a >= b(i) && nb(a) > gn(g0 + c)) {
                nb(out) = nb(a);
                pr(out) = pr(a);
                --a;
              } else {
                nb(out) = gn(g0 + c);
                pr(out) = gp(g0 + c);
                --c;
              }
              --out;
            }
            e(i) = b(i) + kept + g;
            return;
          }
          const int to = base + at(k);
          int a = b(i), c = 0, out = to;
          while (a < b(i) + kept || c < g) {
            if (c >= g || (a < b(i) + kept && nb(a) < gn(g0 + c))) {
              nb(out) = nb(a);
              pr(out) = pr(a);
              ++a;
            } else {
              nb(out) = gn(g0 + c);
              pr(out) = gp(g0 + c);
              ++c;
            }
            ++out;
          }
          b(i) = to;
          e(i) = out;
          r(i) = to + need(k);
        });
    const auto fn = edits.fresh_neighbors, fp = edits.fresh_pairs;
    Kokkos::parallel_for(
        "oredem::rows::fresh", broadphase::Policy(0, nf), KOKKOS_LAMBDA(const int k) {
          const int i = fresh(k);
          const int to = base + at(ne + k);
          int out = to;
          for (int q = fo(k); q < fo(k + 1); ++q, ++out) {
            nb(out) = fn(q);
            pr(out) = fp(q);
          }
          b(i) = to;
          e(i) = out;
          r(i) = to + need(ne + k);
        });
  }

 private:
  Kokkos::View<int*, MemorySpace> begin_, end_, room_;
  Kokkos::View<int*, MemorySpace> neighbors_, pairs_;
  int rows_ = 0;
  int used_ = 0;
};

}  // namespace oredem

#pragma once
/// \file
/// \brief Building blocks of the broad phase's compressed-row (CRS) lists: exclusive scan,
/// the capacity-hinted search-and-fill with its refill path, merging a list with a transposed
/// one, and per-row sorting. Device code only uses Kokkos and the project's own math helpers.

#include <Kokkos_Core.hpp>

#include <string>

#include "core/Math.hpp"
#include "core/Types.hpp"

namespace oredem::broadphase {

using IntView = Kokkos::View<int*, MemorySpace>;
using Policy = Kokkos::RangePolicy<ExecutionSpace>;

/// \brief Rows of column indices in compressed-row form: row i is items(offsets(i) .. offsets(i+1)-1).
struct CrsRows {
  IntView offsets;  ///< number of rows + 1
  IntView items;    ///< exactly offsets(rows) entries
};

/// \brief First position p in [begin, end) of the ascending array a with a[p] >= value.
KOKKOS_INLINE_FUNCTION int first_not_less(const int* a, int begin, int end, int value) {
  while (begin < end) {
    const int mid = begin + (end - begin) / 2;
    if (a[mid] < value) {
      begin = mid + 1;
    } else {
      end = mid;
    }
  }
  return begin;
}

/// \brief Sorts a[0 .. n-1] ascending in place: insertion sort for short rows, heapsort
/// (iterative, no recursion, no extra memory) for long ones.
KOKKOS_INLINE_FUNCTION void sort_ascending(int* a, int n) {
  if (n <= 24) {
    for (int k = 1; k < n; ++k) {
      const int v = a[k];
      int m = k - 1;
      while (m >= 0 && a[m] > v) {
        a[m + 1] = a[m];
        --m;
      }
      a[m + 1] = v;
    }
    return;
  }
  // Heapsort: sift-down on a max-heap.
  auto sift = [a](int root, int size) {
    while (true) {
      int child = 2 * root + 1;
      if (child >= size) return;
      if (child + 1 < size && a[child + 1] > a[child]) ++child;
      if (a[root] >= a[child]) return;
      math::swap(a[root], a[child]);
      root = child;
    }
  };
  for (int start = n / 2 - 1; start >= 0; --start) sift(start, n);
  for (int end = n - 1; end > 0; --end) {
    math::swap(a[0], a[end]);
    sift(0, end);
  }
}

/// \brief offsets(i) = counts(0) + ... + counts(i-1) for i <= n (offsets has n+1 entries);
/// returns the total offsets(n) on the host.
inline int exclusive_scan(const std::string& label, const IntView& counts, const IntView& offsets) {
  const int n = static_cast<int>(counts.extent(0));
  if (n == 0) {
    Kokkos::deep_copy(offsets, 0);
    return 0;
  }
  Kokkos::parallel_scan(
      label, Policy(0, n), KOKKOS_LAMBDA(const int i, int& update, const bool is_final) {
        const int c = counts(i);
        if (is_final) {
          offsets(i) = update;
          if (i == n - 1) offsets(n) = update + c;
        }
        update += c;
      });
  int total = 0;
  Kokkos::deep_copy(total, Kokkos::subview(offsets, n));
  return total;
}

/// \brief What one capacity-hinted search reports.
struct SearchReport {
  long long tests = 0;  ///< candidates looked at (grid entries visited), summed over rows
  int max_row = 0;      ///< longest row found
  bool refilled = false;
};

/// \brief Runs \p search on every row and returns its hits as CRS rows (unsorted within a row).
///
/// `search(i, emit)` (a device functor, `template <class Emit> int operator()(int, Emit&) const`)
/// calls `emit(j)` once per hit of row i and returns the number of candidates it looked at.
/// Count and fill are fused: hits go into a buffer of \p capacity entries per row while they
/// are counted. The counts are scanned into offsets; if no row overflowed, the buffer is
/// compacted, otherwise the refill path allocates the exact size and runs the search again
/// writing at the offsets, and \p capacity grows to the longest row (plus a margin) so that the
/// next build fits.
template <class Search>
CrsRows search_rows(const std::string& label, int num_rows, const Search& search, int& capacity, SearchReport& report) {
  Kokkos::Profiling::pushRegion(label);
  const int cap = math::max(capacity, 1);
  IntView counts(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::count"), num_rows);
  IntView tests(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::tests"), num_rows);
  IntView buffer(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::buffer"),
                 static_cast<size_t>(num_rows) * static_cast<size_t>(cap));
  Kokkos::parallel_for(
      label + "::count_fill", Policy(0, num_rows), KOKKOS_LAMBDA(const int i) {
        int c = 0;
        const size_t base = static_cast<size_t>(i) * static_cast<size_t>(cap);
        auto emit = [&](int j) {
          if (c < cap) buffer(base + c) = j;
          ++c;
        };
        tests(i) = search(i, emit);
        counts(i) = c;
      });
  int max_row = 0;
  long long total_tests = 0;
  Kokkos::parallel_reduce(
      label + "::max_row", Policy(0, num_rows),
      KOKKOS_LAMBDA(const int i, int& m) { m = math::max(m, counts(i)); }, Kokkos::Max<int>(max_row));
  Kokkos::parallel_reduce(
      label + "::tests", Policy(0, num_rows),
      KOKKOS_LAMBDA(const int i, long long& s) { s += tests(i); }, total_tests);

  CrsRows rows;
  rows.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::offsets"), num_rows + 1);
  const int total = exclusive_scan(label + "::scan", counts, rows.offsets);
  rows.items = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::items"), total);
  auto offsets = rows.offsets;
  auto items = rows.items;
  report.tests += total_tests;
  report.max_row = math::max(report.max_row, max_row);
  if (max_row <= cap) {
    Kokkos::parallel_for(
        label + "::compact", Policy(0, num_rows), KOKKOS_LAMBDA(const int i) {
          const size_t base = static_cast<size_t>(i) * static_cast<size_t>(cap);
          const int begin = offsets(i);
          const int c = offsets(i + 1) - begin;
          for (int k = 0; k < c; ++k) items(begin + k) = buffer(base + k);
        });
  } else {
    report.refilled = true;
    Kokkos::parallel_for(
        label + "::refill", Policy(0, num_rows), KOKKOS_LAMBDA(const int i) {
          int p = offsets(i);
          auto emit = [&](int j) { items(p++) = j; };
          search(i, emit);
        });
    capacity = max_row + max_row / 4 + 1;
  }
  Kokkos::Profiling::popRegion();
  return rows;
}

/// \brief Rows over \p num_rows rows holding, for row i, the items of a's row i followed by
/// every row index t of \p b whose row contains i (b's items are row indices of the result).
/// Unsorted within a row (the transposed part lands in atomic order): call sort_rows after.
inline CrsRows merge_with_transpose(const std::string& label, int num_rows, const CrsRows& a, const CrsRows& b) {
  Kokkos::Profiling::pushRegion(label);
  const int b_rows = static_cast<int>(b.offsets.extent(0)) - 1;
  auto a_off = a.offsets;
  auto a_items = a.items;
  auto b_off = b.offsets;
  auto b_items = b.items;
  IntView counts(label + "::count", num_rows);
  Kokkos::parallel_for(
      label + "::count_own", Policy(0, num_rows),
      KOKKOS_LAMBDA(const int i) { Kokkos::atomic_add(&counts(i), a_off(i + 1) - a_off(i)); });
  Kokkos::parallel_for(
      label + "::count_transposed", Policy(0, b_rows), KOKKOS_LAMBDA(const int t) {
        for (int k = b_off(t); k < b_off(t + 1); ++k) Kokkos::atomic_add(&counts(b_items(k)), 1);
      });
  CrsRows rows;
  rows.offsets = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::offsets"), num_rows + 1);
  const int total = exclusive_scan(label + "::scan", counts, rows.offsets);
  rows.items = IntView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label + "::items"), total);
  auto offsets = rows.offsets;
  auto items = rows.items;
  // counts becomes the cursor of the transposed part of each row.
  Kokkos::parallel_for(
      label + "::fill_own", Policy(0, num_rows), KOKKOS_LAMBDA(const int i) {
        const int begin = offsets(i);
        const int c = a_off(i + 1) - a_off(i);
        for (int k = 0; k < c; ++k) items(begin + k) = a_items(a_off(i) + k);
        counts(i) = begin + c;
      });
  Kokkos::parallel_for(
      label + "::fill_transposed", Policy(0, b_rows), KOKKOS_LAMBDA(const int t) {
        for (int k = b_off(t); k < b_off(t + 1); ++k) {
          const int p = Kokkos::atomic_fetch_add(&counts(b_items(k)), 1);
          items(p) = t;
        }
      });
  Kokkos::Profiling::popRegion();
  return rows;
}

/// \brief Sorts every row of \p rows ascending (this makes the lists independent of the order
/// in which threads found or scattered the entries).
inline void sort_rows(const std::string& label, const CrsRows& rows) {
  const int n = static_cast<int>(rows.offsets.extent(0)) - 1;
  auto offsets = rows.offsets;
  auto items = rows.items;
  Kokkos::parallel_for(
      label, Policy(0, n), KOKKOS_LAMBDA(const int i) {
        const int begin = offsets(i);
        sort_ascending(items.data() + begin, offsets(i + 1) - begin);
      });
}

}  // namespace oredem::broadphase

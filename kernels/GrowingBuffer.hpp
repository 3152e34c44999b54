#pragma once
/// \file
/// \brief Grow-only device storage for arrays whose length changes at every list update (the
/// per-pair arrays, the contact keys, the per-slot poses): a list build or patch takes the first
/// n entries of a buffer that is reallocated only when n exceeds its capacity, and then grows
/// geometrically (to 1.5 n), so a run of patches after breakages reuses the same memory.

#include <string>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"

namespace oredem {

/// \brief \p v grown to at least \p n entries, its first \p used kept (to 1.5 n where it must
/// reallocate).
template <class T>
void grow_keeping(Kokkos::View<T*, MemorySpace>& v, int used, int n, const std::string& label) {
  if (n <= static_cast<int>(v.extent(0))) return;
  const long long grown = static_cast<long long>(n) + n / 2 + 16;
  Kokkos::View<T*, MemorySpace> w(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), static_cast<std::size_t>(grown));
  if (used > 0) {
    const Kokkos::pair<int, int> kept(0, used);
    Kokkos::deep_copy(Kokkos::subview(w, kept), Kokkos::subview(v, kept));
  }
  v = w;
}

/// \brief One grow-only buffer: view(n) is its first n entries.
template <class T>
class GrowingBuffer {
 public:
  /// \brief The first \p n entries, labelled \p label where a reallocation is needed (to
  /// 1.5 n); contents are not kept across a reallocation, and new storage is not initialised.
  Kokkos::View<T*, MemorySpace> view(int n, const std::string& label) {
    if (n > capacity()) {
      const long long grown = static_cast<long long>(n) + n / 2 + 16;
      storage_ = Kokkos::View<T*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label),
                                               static_cast<std::size_t>(grown));
      ++allocations_;
    }
    return Kokkos::subview(storage_, Kokkos::pair<int, int>(0, n));
  }
  /// \brief As view(), but a reallocation keeps the first \p used entries (a patch of the lists
  /// grows arrays whose entries stay where they are).
  Kokkos::View<T*, MemorySpace> view_keeping(int n, int used, const std::string& label) {
    if (n > capacity()) {
      grow_keeping(storage_, used, n, label);
      ++allocations_;
    }
    return Kokkos::subview(storage_, Kokkos::pair<int, int>(0, n));
  }
  /// \brief Makes the capacity at least \p n entries (exactly \p n where it reallocates; contents
  /// not kept).
  void reserve(int n, const std::string& label) {
    if (n <= capacity()) return;
    storage_ = Kokkos::View<T*, MemorySpace>(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), static_cast<std::size_t>(n));
    ++allocations_;
  }
  /// \brief Entries allocated.
  int capacity() const { return static_cast<int>(storage_.extent(0)); }
  /// \brief Whether \p v is a view into this buffer's storage.
  bool holds(const Kokkos::View<T*, MemorySpace>& v) const { return v.data() != nullptr && v.data() == storage_.data(); }
  /// \brief Allocations made so far.
  int allocations() const { return allocations_; }

 private:
  Kokkos::View<T*, MemorySpace> storage_;
  int allocations_ = 0;
};

/// \brief Two grow-only buffers used in turn, for an array whose new contents are computed from
/// its old ones (a remap reads the old keys or history while it writes the new).
template <class T>
class PingPongBuffer {
 public:
  /// \brief The first \p n entries of the buffer that does not hold \p current. A buffer
  /// smaller than the other is first grown to the other's capacity (when it is next used, whatever
  /// \p n), so the two are the same size again one use after a growth, and a length that fits
  /// one fits both.
  Kokkos::View<T*, MemorySpace> other(const Kokkos::View<T*, MemorySpace>& current, int n, const std::string& label) {
    const int k = buffers_[0].holds(current) ? 1 : 0;
    buffers_[k].reserve(buffers_[1 - k].capacity(), label);
    return buffers_[k].view(n, label);
  }
  /// \brief The first \p n entries of the buffer that holds \p current, whose first \p used
  /// entries are kept (GrowingBuffer::view_keeping).
  Kokkos::View<T*, MemorySpace> current_keeping(const Kokkos::View<T*, MemorySpace>& current, int n, int used,
                                                const std::string& label) {
    const int k = buffers_[1].holds(current) ? 1 : 0;
    return buffers_[k].view_keeping(n, used, label);
  }
  /// \brief Allocations made so far (both buffers).
  int allocations() const { return buffers_[0].allocations() + buffers_[1].allocations(); }

 private:
  GrowingBuffer<T> buffers_[2];
};

}  // namespace oredem

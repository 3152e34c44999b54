#pragma once
/// \file
/// \brief One owner of a contact list's per-pair data, by pair slot (kernels/PairRows.hpp): each
/// pair's force, contact point, touching byte and history (PairArrays), its contact key, and for
/// particle pairs the separation horizons (kernels/SeparationBound.hpp). The broad phase owns the
/// pairs and rows; this store follows them through the three ways they change, with one remap
/// (kernels/ContactHistory.hpp) for the two that carry history by key:
///
/// - rebuild(): a build numbered the pairs afresh; every slot gets its key and the history its
///   pair had before (looked up in the rows before the build), or none;
/// - patch(): a patch kept the slots of the pairs that last; the slots it freed and made are
///   cleared and keyed, nothing else is touched (O(changed entries));
/// - restore(): a restart; every slot gets the history a checkpoint kept for its key.
///
/// Storage only grows (kernels/GrowingBuffer.hpp): an update that fits allocates nothing.

#include <cstdint>
#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Types.hpp"
#include "kernels/ContactForces.hpp"
#include "kernels/ContactHistory.hpp"
#include "kernels/GrowingBuffer.hpp"
#include "kernels/PairRows.hpp"

namespace oredem {

class ContactStore {
 public:
  /// \brief \p second_is_particle: the pairs' second side is a particle (its id in the key) or a
  /// triangle (its index); \p label names the store's allocations.
  ContactStore(bool second_is_particle, std::string label) : second_is_particle_(second_is_particle), label_(std::move(label)) {}

  /// \brief The per-pair arrays, one entry per slot of the list.
  const PairArrays& arrays() const { return arrays_; }
  /// \brief The contact key of each slot ((-1, -1) for a free one).
  const Kokkos::View<ContactKey*, MemorySpace>& keys() const { return keys_; }
  /// \brief The separation horizon of each slot; empty where the store keeps none.
  const Kokkos::View<std::int64_t*, MemorySpace>& horizons() const { return horizon_; }

  /// \brief After a build of \p pairs: every slot keyed (ids \p id), its history the one its pair
  /// had in the store before (the pair (i, j) looked up in row i of \p old_rows, the lists before
  /// the build) where \p carry, else none; horizons all 0 where \p with_horizons, else none kept.
  void rebuild(const PairList& pairs, const PairIncidenceList& old_rows, const Kokkos::View<const std::int64_t*, MemorySpace>& id,
               bool carry, bool with_horizons) {
    const int n = pairs.num_pairs();
    const auto old_keys = keys_;
    const auto old_history = arrays_.history;
    // The keys and the history in the buffers the old ones are not in (the remap reads those).
    keys_ = key_buffers_.other(keys_, n, label_ + "::keys");
    fill_contact_keys(pairs, id, second_is_particle_, keys_);
    storage_.resize(arrays_, n, carry);  // where carried, the remap writes every slot's history
    if (carry) remap_contact_history(old_rows, old_keys, old_history, pairs, keys_, arrays_.history, arrays_.touching);
    horizons_on_ = with_horizons;
    if (with_horizons) {
      horizon_ = horizon_buffer_.view(n, label_ + "::separation_horizon");
      Kokkos::deep_copy(horizon_, std::int64_t(0));
    } else {
      horizon_ = Kokkos::View<std::int64_t*, MemorySpace>();
    }
  }

  /// \brief After a patch of \p pairs that freed the slots \p freed and made the slots \p made
  /// (a reused slot is in both): the arrays grown, their entries kept; those slots without
  /// contact, history or horizon, and keyed. A lasting pair's horizon stays valid: the paths of
  /// its particles go on growing.
  void patch(const PairList& pairs, const Kokkos::View<int*, MemorySpace>& freed, int num_freed,
             const Kokkos::View<int*, MemorySpace>& made, int num_made, const Kokkos::View<const std::int64_t*, MemorySpace>& id) {
    const int n = pairs.num_pairs();
    const int before = static_cast<int>(arrays_.touching.extent(0));
    storage_.grow(arrays_, n);
    keys_ = key_buffers_.current_keeping(keys_, n, before, label_ + "::keys");
    clear_pairs(arrays_, freed, num_freed);
    clear_pairs(arrays_, made, num_made);
    fill_contact_keys_of(pairs, freed, num_freed, id, second_is_particle_, keys_);
    fill_contact_keys_of(pairs, made, num_made, id, second_is_particle_, keys_);
    if (horizons_on_) {
      horizon_ = horizon_buffer_.view_keeping(n, before, label_ + "::separation_horizon");
      auto horizon = horizon_;
      Kokkos::parallel_for(
          "oredem::contact_store::new_horizons", Kokkos::RangePolicy<ExecutionSpace>(0, num_made),
          KOKKOS_LAMBDA(const int k) { horizon(made(k)) = 0; });
    }
  }

  /// \brief A restart: every slot of \p pairs (keyed by the build before) takes the history that
  /// \p saved holds for its key, or none.
  void restore(const PairList& pairs, const KeyedContacts& saved) {
    remap_contact_history(saved.rows, saved.keys, saved.history, pairs, keys_, arrays_.history, arrays_.touching);
  }

  /// \brief Host copies of the contacts that carry history: the touching ones, and the separated
  /// ones whose narrow-phase axis (the next step's warm start) is kept.
  void contacts_with_history(std::vector<ContactKey>& keys, std::vector<ContactHistory>& history) const {
    auto k = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), keys_);
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), arrays_.history);
    keys.clear();
    history.clear();
    for (std::size_t p = 0; p < k.extent(0); ++p) {
      if (k(p).a < 0) continue;  // a free slot
      if (!(h(p).overlap > 0) && norm2(h(p).normal) == 0) continue;
      keys.push_back(k(p));
      history.push_back(h(p));
    }
  }

  /// \brief The previous step's history kept for a kernel that writes every slot's from it
  /// (PairStorage::swap_history).
  void swap_history() { storage_.swap_history(arrays_); }

  /// \brief Allocations made so far (every array).
  int allocations() const { return storage_.allocations() + key_buffers_.allocations() + horizon_buffer_.allocations(); }

 private:
  bool second_is_particle_;
  std::string label_;
  PairArrays arrays_;
  PairStorage storage_;
  Kokkos::View<ContactKey*, MemorySpace> keys_;
  PingPongBuffer<ContactKey> key_buffers_;
  bool horizons_on_ = false;
  Kokkos::View<std::int64_t*, MemorySpace> horizon_;
  GrowingBuffer<std::int64_t> horizon_buffer_;
};

}  // namespace oredem

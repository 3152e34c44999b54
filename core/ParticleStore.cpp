#include "core/ParticleStore.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace oredem {

namespace {

template <class V>
void grow(V& v, const char* label, int n) {
  if (v.data() == nullptr)
    v = V(Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string(label)), n);  // a char* would read as a pointer
  else
    Kokkos::resize(v, n);
}

}  // namespace

void ParticleStore::reserve(int n) {
  if (n <= capacity() && position.data() != nullptr) return;
  grow(position, "oredem::position", n);
  grow(velocity, "oredem::velocity", n);
  grow(angular_velocity, "oredem::angular_velocity", n);
  grow(force, "oredem::force", n);
  grow(torque, "oredem::torque", n);
  grow(inertia, "oredem::inertia", n);
  grow(orientation, "oredem::orientation", n);
  grow(mass, "oredem::mass", n);
  grow(size, "oredem::size", n);
  grow(shape, "oredem::shape", n);
  grow(material, "oredem::material", n);
  grow(alive, "oredem::alive", n);
  grow(id, "oredem::id", n);
  grow(origin, "oredem::origin", n);
  grow(group, "oredem::group", n);
  grow(fracture_energy, "oredem::fracture_energy", n);
  grow(event_peak, "oredem::event_peak", n);
  grow(strain_energy, "oredem::strain_energy", n);
  grow(in_event, "oredem::in_event", n);
  grow(broken, "oredem::broken", n);
  grow(unbreakable_at_size, "oredem::unbreakable_at_size", n);
}

std::vector<int> ParticleStore::insert(const std::vector<ParticleInit>& batch) {
  const int n = static_cast<int>(batch.size());
  std::vector<int> slots(n);
  int fresh = 0;
  for (int k = 0; k < n; ++k) {
    if (!free_slots_.empty()) {
      slots[k] = free_slots_.back();
      free_slots_.pop_back();
    } else {
      slots[k] = num_slots_ + fresh++;
    }
  }
  if (num_slots_ + fresh > capacity()) reserve(std::max(num_slots_ + fresh, 2 * capacity()));
  num_slots_ += fresh;
  if (n == 0) return slots;

  // Stage the batch on the host, upload it once, scatter it into its slots on the device.
  Kokkos::View<ParticleInit*, HostSpace> h_batch(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::insert_batch"), n);
  Kokkos::View<int*, HostSpace> h_slots("oredem::insert_slots", n);
  Kokkos::View<std::int64_t*, HostSpace> h_ids("oredem::insert_ids", n);
  for (int k = 0; k < n; ++k) {
    h_batch(k) = batch[k];
    h_slots(k) = slots[k];
    h_ids(k) = next_id_ + k;
  }
  next_id_ += n;
  auto d_batch = Kokkos::create_mirror_view_and_copy(MemorySpace(), h_batch);
  auto d_slots = Kokkos::create_mirror_view_and_copy(MemorySpace(), h_slots);
  auto d_ids = Kokkos::create_mirror_view_and_copy(MemorySpace(), h_ids);

  auto position_ = position, velocity_ = velocity, angular_velocity_ = angular_velocity, force_ = force,
       torque_ = torque, inertia_ = inertia;
  auto orientation_ = orientation;
  auto mass_ = mass, size_ = size;
  auto shape_ = shape, material_ = material, alive_ = alive;
  auto id_ = id, origin_ = origin;
  auto group_ = group;  // locals: the lambda must not capture this
  auto fracture_energy_ = fracture_energy, event_peak_ = event_peak, strain_energy_ = strain_energy;
  auto in_event_ = in_event, broken_ = broken, unbreakable_at_size_ = unbreakable_at_size;
  Kokkos::parallel_for(
      "oredem::ParticleStore::insert", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int k) {
        const ParticleInit& p = d_batch(k);
        const int s = d_slots(k);
        position_(s) = p.position;
        velocity_(s) = p.velocity;
        angular_velocity_(s) = p.angular_velocity;
        orientation_(s) = p.orientation;
        force_(s) = Vec3{};
        torque_(s) = Vec3{};
        inertia_(s) = p.inertia;
        mass_(s) = p.mass;
        size_(s) = p.size;
        shape_(s) = p.shape;
        material_(s) = p.material;
        alive_(s) = 1;
        id_(s) = d_ids(k);
        origin_(s) = p.origin >= 0 ? p.origin : d_ids(k);
        group_(s) = p.group;
        fracture_energy_(s) = p.fracture_energy;
        event_peak_(s) = 0;
        strain_energy_(s) = 0;
        in_event_(s) = 0;
        broken_(s) = 0;
        unbreakable_at_size_(s) = p.unbreakable_at_size;
      });
  return slots;
}

void ParticleStore::remove(const std::vector<int>& slots) {
  const int n = static_cast<int>(slots.size());
  if (n == 0) return;
  Kokkos::View<int*, HostSpace> h_slots("oredem::remove_slots", n);
  for (int k = 0; k < n; ++k) {
    if (slots[k] < 0 || slots[k] >= num_slots_) throw std::out_of_range("ParticleStore::remove: slot out of range");
    h_slots(k) = slots[k];
    free_slots_.push_back(slots[k]);
  }
  std::sort(free_slots_.begin(), free_slots_.end(), std::greater<int>());
  free_slots_.erase(std::unique(free_slots_.begin(), free_slots_.end()), free_slots_.end());
  auto d_slots = Kokkos::create_mirror_view_and_copy(MemorySpace(), h_slots);
  auto alive_ = alive;
  auto mass_ = mass;
  auto velocity_ = velocity, angular_velocity_ = angular_velocity;
  Kokkos::parallel_for(
      "oredem::ParticleStore::remove", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int k) {
        const int s = d_slots(k);
        alive_(s) = 0;
        mass_(s) = 0;
        velocity_(s) = Vec3{};
        angular_velocity_(s) = Vec3{};
      });
}

void ParticleStore::start_ids_at(std::int64_t first) {
  if (num_slots_ != 0 || next_id_ != 0)
    throw std::logic_error("ParticleStore::start_ids_at: particles were added already");
  if (first < 0) throw std::invalid_argument("ParticleStore::start_ids_at: negative first id");
  next_id_ = first;
}

void ParticleStore::restore_bookkeeping(int num_slots, std::int64_t next_id) {
  reserve(num_slots);
  num_slots_ = num_slots;
  next_id_ = next_id;
  free_slots_.clear();
  auto h_alive = Kokkos::create_mirror_view_and_copy(HostSpace(), alive);
  for (int s = num_slots - 1; s >= 0; --s)
    if (!h_alive(s)) free_slots_.push_back(s);
}

}  // namespace oredem

// Stage `lists`: the neighbour lists and the per-pair data brought up to date (a build, or a patch
// of the slots that changed), the contact history carried over by key, and the device-side check
// that says when the Verlet skin is used up.
#include <algorithm>
#include <cmath>

#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

using engine_detail::Policy;

void Simulation::update_lists() {
  if (lists_outrun()) build_lists();
}

void Simulation::build_lists(const std::vector<int>& changed) {
  Kokkos::Profiling::pushRegion("oredem::build_lists");
  if (!changed.empty() && lists_built_ && patch_lists(changed)) {
    ++patches_;
    reset_list_guard();
    Kokkos::Profiling::popRegion();
    return;
  }
  const int n = particles_.num_slots();
  // Grow-only storage (kernels/GrowingBuffer.hpp): a list update whose arrays fit reallocates none.
  radius_ = radius_buffer_.view(n, "oredem::bounding_radius");
  {
    auto radius = radius_;
    auto alive = particles_.alive;
    auto shape = particles_.shape;
    const DeviceShapeAccessor shapes = shapes_.device_accessor();
    Kokkos::parallel_for(
        "oredem::bounding_radii", Policy(0, n),
        KOKKOS_LAMBDA(const int i) { radius(i) = alive(i) ? shapes.bounding_radius(shape(i)) : -1.0; });
  }
  // What the remap reads of the lists before: their rows (a build makes new ones).
  const PairIncidenceList old_full = broad_.particle_full(), old_triangles = broad_.particle_triangles();

  // The store's arrays may be longer than its slots (capacity grows by doubling): the broad
  // phase sees the slots only.
  const Kokkos::pair<int, int> slots(0, n);
  const auto x = Kokkos::subview(particles_.position, slots);
  const auto alive = Kokkos::subview(particles_.alive, slots);
  // A full build takes the skin of the particles present now: fragments are smaller than the
  // particles of the start, and a skin sized for those would give each fragment a neighbourhood
  // of dozens of candidates (and every patch as many entries to copy). The first build after
  // prepare() or restore() keeps the skin they set (restore: the checkpoint's, as the run that
  // wrote it had it until its next build).
  if (settings_.skin <= 0 && lists_built_) {
    const double skin = rule_skin();
    if (skin != skin_) {
      skin_ = skin;
      broad_.set_skin(skin_);
    }
  }
  broad_.build(x, radius_, alive, walls_.triangles());
  ++rebuilds_;

  // Separation bounds (kernels/SeparationBound.hpp) where some shape is a polyhedron.
  bool polyhedra = false;
  if (settings_.separation_bounds) {
    const auto shapes = shapes_.host_accessor();
    for (int s = 0; s < shapes_.num_shapes() && !polyhedra; ++s) polyhedra = shapes.kind(s) != ShapeKind::sphere;
  }
  const bool bounds = polyhedra && n > 0;
  // The per-pair part: keys, per-pair arrays, and the contact history carried over from the
  // lists before.
  pp_contacts_.rebuild(broad_.particle_pairs(), old_full, particles_.id, lists_built_, bounds);
  pw_contacts_.rebuild(broad_.wall_pairs(), old_triangles, particles_.id, lists_built_, false);
  lists_built_ = true;
  reset_list_guard();

  // The separation bounds' paths: the poses now, every path 0 (and every horizon, above).
  if (bounds) {
    path_ = path_buffer_.view(n, "oredem::path");
    Kokkos::deep_copy(path_, std::int64_t(0));
    pose_x_ = pose_x_buffer_.view(n, "oredem::previous_position");
    pose_q_ = pose_q_buffer_.view(n, "oredem::previous_orientation");
    Kokkos::deep_copy(pose_x_, Kokkos::subview(particles_.position, slots));
    Kokkos::deep_copy(pose_q_, Kokkos::subview(particles_.orientation, slots));
  } else {
    path_ = Kokkos::View<std::int64_t*, MemorySpace>();
    pose_x_ = Kokkos::View<Vec3*, MemorySpace>();
    pose_q_ = Kokkos::View<Quat*, MemorySpace>();
  }
  Kokkos::Profiling::popRegion();
}

bool Simulation::patch_lists(const std::vector<int>& changed) {
  const int n = particles_.num_slots();
  const int n_before = static_cast<int>(radius_.extent(0));  // the slots at the last list update
  // The changed slots' bounding radii, and those of the slots new since (all of them changed).
  std::vector<int> touched;
  for (int c : changed)
    if (c >= 0 && c < n) touched.push_back(c);
  for (int i = n_before; i < n; ++i) touched.push_back(i);
  std::sort(touched.begin(), touched.end());  // each slot once: one thread writes it
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  const auto d_touched = to_device("oredem::patch_touched_slots", touched);
  const int num_touched = static_cast<int>(touched.size());
  radius_ = radius_buffer_.view_keeping(n, n_before, "oredem::bounding_radius");
  {
    auto radius = radius_;
    auto alive = particles_.alive;
    auto shape = particles_.shape;
    const DeviceShapeAccessor shapes = shapes_.device_accessor();
    Kokkos::parallel_for(
        "oredem::patch_bounding_radii", Policy(0, num_touched), KOKKOS_LAMBDA(const int k) {
          const int i = d_touched(k);
          radius(i) = alive(i) ? shapes.bounding_radius(shape(i)) : -1.0;
        });
  }
  const Kokkos::pair<int, int> slots(0, n);
  // The displacements of the slots not changed are not checked here: the step after a list
  // update reads the lists' guard (reset_list_guard), which rebuilds where they are used up.
  if (!broad_.patch(Kokkos::subview(particles_.position, slots), radius_, Kokkos::subview(particles_.alive, slots),
                    walls_.triangles(), changed, false))
    return false;

  // Pairs that last keep their slots and everything in them; the slots freed and made are
  // cleared and keyed (kernels/ContactStore.hpp).
  const BroadPhase::PatchReport& report = broad_.last_patch();
  pp_contacts_.patch(broad_.particle_pairs(), report.freed_pairs, report.num_freed_pairs, report.new_pairs,
                     report.num_new_pairs, particles_.id);
  pw_contacts_.patch(broad_.wall_pairs(), report.freed_wall_pairs, report.num_freed_wall_pairs, report.new_wall_pairs,
                     report.num_new_wall_pairs, particles_.id);

  // Separation bounds: a changed slot's path starts from its pose now.
  if (path_.extent(0) > 0) {
    path_ = path_buffer_.view_keeping(n, n_before, "oredem::path");
    pose_x_ = pose_x_buffer_.view_keeping(n, n_before, "oredem::previous_position");
    pose_q_ = pose_q_buffer_.view_keeping(n, n_before, "oredem::previous_orientation");
    auto path = path_;
    auto pose_x = pose_x_;
    auto pose_q = pose_q_;
    auto x = particles_.position;
    auto q = particles_.orientation;
    Kokkos::parallel_for(
        "oredem::patch_paths", Policy(0, num_touched), KOKKOS_LAMBDA(const int k) {
          const int i = d_touched(k);
          path(i) = 0;
          pose_x(i) = x(i);
          pose_q(i) = q(i);
        });
  }
  return true;
}

void Simulation::reset_list_guard() {
  const auto guard = guard_;
  Kokkos::parallel_for(
      "oredem::list_guard_reset", Policy(0, 1), KOKKOS_LAMBDA(const int) {
        guard(0) = 0;
        guard(3) = -1;
      });
  next_check_ = steps_;  // the step after a build checks, and sets the interval
  check_interval_ = 1;
}

bool Simulation::lists_outrun() {
  const Kokkos::pair<int, int> slots(0, particles_.num_slots());
  const auto x = Kokkos::subview(particles_.position, slots);
  const auto alive = Kokkos::subview(particles_.alive, slots);
  if (broad_.shape_changed(x, radius_, walls_.triangles())) return true;
  const auto guard = guard_;
  const auto moved = guard_moved_;
  broad_.displacement2(x, radius_, alive, walls_.triangles(), moved);
  const double half_skin2 = math::square(0.5 * skin_);
  const double now = static_cast<double>(steps_);
  Kokkos::parallel_for(
      "oredem::list_guard", Policy(0, 1), KOKKOS_LAMBDA(const int) {
        guard(0) = math::max(guard(0), moved());
        if (!(guard(0) <= half_skin2) && guard(3) < 0) guard(3) = now;
      });
  if (steps_ < next_check_) return false;

  // The check: the guard and the fastest particle or wall vertex, in one copy.
  const int np = slots.second;
  const auto v = particles_.velocity;
  const auto tw = walls_.triangle_wall();
  const auto triangles = walls_.triangles();
  const DeviceWallAccessor kin = walls_.accessor();
  const int nt = static_cast<int>(triangles.extent(0));
  Kokkos::parallel_reduce(
      "oredem::list_guard_speed", Policy(0, np + nt),
      KOKKOS_LAMBDA(const int k, double& m) {
        if (k < np) {
          if (alive(k)) m = math::max(m, norm2(v(k)));
          return;
        }
        const Triangle t = triangles(k - np);
        const int w = tw(k - np);
        m = math::max(m, math::max(norm2(kin.velocity_at(w, t.a)),
                                   math::max(norm2(kin.velocity_at(w, t.b)), norm2(kin.velocity_at(w, t.c)))));
      },
      Kokkos::Max<double, MemorySpace>(guard_speed2_));
  const auto speed2 = guard_speed2_;
  Kokkos::parallel_for("oredem::list_guard_pack", Policy(0, 1), KOKKOS_LAMBDA(const int) { guard(2) = speed2(); });
  Kokkos::deep_copy(guard_host_, guard_);
  ++host_syncs_;
  const double moved2 = guard_host_(0), fastest2 = guard_host_(2), outrun_step = guard_host_(3);
  if (!(moved2 <= half_skin2)) {
    if (outrun_step >= 0 && outrun_step < now) {
      ++late_rebuilds_;
      late_rebuild_steps_ += steps_ - static_cast<std::int64_t>(outrun_step);
    }
    return true;
  }
  // Steps until the fastest body, at twice its speed now, could use up the rest of skin/2.
  const double room = 0.5 * skin_ - std::sqrt(moved2);
  const double per_step = 2.0 * std::sqrt(fastest2) * dt_;
  const double k = per_step > 0 ? std::floor(room / per_step) : static_cast<double>(kMaxCheckInterval);
  check_interval_ = static_cast<int>(std::max(1.0, std::min(k, static_cast<double>(kMaxCheckInterval))));
  next_check_ = steps_ + check_interval_;
  return false;
}

int Simulation::list_array_allocations() const {
  return pp_contacts_.allocations() + pw_contacts_.allocations() + path_buffer_.allocations() + pose_x_buffer_.allocations() +
         pose_q_buffer_.allocations() + radius_buffer_.allocations();
}

}  // namespace oredem

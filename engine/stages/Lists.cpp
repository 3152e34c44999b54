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
  const NeighborList old_pp = broad_.particle_pairs(), old_pw = broad_.particle_triangles();
  const auto old_pp_keys = pp_keys_, old_pw_keys = pw_keys_;
  const PairArrays old_pp_arrays = pp_, old_pw_arrays = pw_;

  // The store's arrays may be longer than its slots (capacity grows by doubling): the broad
  // phase sees the slots only.
  const Kokkos::pair<int, int> slots(0, n);
  const auto x = Kokkos::subview(particles_.position, slots);
  const auto alive = Kokkos::subview(particles_.alive, slots);
  if (!changed.empty() && broad_.patch(x, radius_, alive, walls_.triangles(), changed)) {
    ++patches_;
  } else {
    // A full build takes the skin of the particles present now: fragments are smaller than
    // the particles of the start, and a skin sized for those would give each fragment a
    // neighbourhood of dozens of candidates (and every patch as many entries to copy). The
    // first build after prepare() or restore() keeps the skin they set (restore: the
    // checkpoint's, as the run that wrote it had it until its next build).
    if (settings_.skin <= 0 && lists_built_) {
      const double skin = rule_skin();
      if (skin != skin_) {
        skin_ = skin;
        broad_.set_skin(skin_);
      }
    }
    broad_.build(x, radius_, alive, walls_.triangles());
    ++rebuilds_;
  }

  // The per-pair part: pair rows, contact keys, per-pair arrays, and the contact history
  // carried over from the lists before.
  const NeighborList& pp = broad_.particle_pairs();
  const NeighborList& pw = broad_.particle_triangles();

  pp_row_ = pp_row_buffer_.view(pp.num_pairs(), "oredem::pp_row");
  pw_row_ = pw_row_buffer_.view(pw.num_pairs(), "oredem::pw_row");
  fill_pair_rows(pp, pp_row_);
  fill_pair_rows(pw, pw_row_);
  // The keys and the history in the buffers the old ones are not in (the remap reads those).
  pp_keys_ = pp_key_buffers_.other(pp_keys_, pp.num_pairs(), "oredem::pp_keys");
  pw_keys_ = pw_key_buffers_.other(pw_keys_, pw.num_pairs(), "oredem::pw_keys");
  fill_contact_keys(pp, pp_row_, particles_.id, true, pp_keys_);
  fill_contact_keys(pw, pw_row_, particles_.id, false, pw_keys_);
  pp_storage_.resize(pp_, pp.num_pairs(), lists_built_);  // remapped below: every pair's history written
  pw_storage_.resize(pw_, pw.num_pairs(), lists_built_);
  if (lists_built_) {
    // After a patch, the rows it kept take their history by position (no key search).
    remap_contact_history(old_pp, old_pp_keys, old_pp_arrays.history, pp, pp_row_, pp_keys_, pp_.history, pp_.touching,
                          broad_.rows_kept_pairs());
    remap_contact_history(old_pw, old_pw_keys, old_pw_arrays.history, pw, pw_row_, pw_keys_, pw_.history, pw_.touching,
                          broad_.rows_kept_triangles());
  }
  lists_built_ = true;
  reset_list_guard();

  // Separation bounds (kernels/SeparationBound.hpp): the poses now, every path and horizon 0.
  bool polyhedra = false;
  if (settings_.separation_bounds) {
    const auto shapes = shapes_.host_accessor();
    for (int s = 0; s < shapes_.num_shapes() && !polyhedra; ++s) polyhedra = shapes.kind(s) != ShapeKind::sphere;
  }
  if (polyhedra && n > 0) {
    pp_horizon_ = horizon_buffer_.view(pp.num_pairs(), "oredem::pp_separation_horizon");
    path_ = path_buffer_.view(n, "oredem::path");
    Kokkos::deep_copy(pp_horizon_, std::int64_t(0));
    Kokkos::deep_copy(path_, std::int64_t(0));
    pose_x_ = pose_x_buffer_.view(n, "oredem::previous_position");
    pose_q_ = pose_q_buffer_.view(n, "oredem::previous_orientation");
    Kokkos::deep_copy(pose_x_, Kokkos::subview(particles_.position, slots));
    Kokkos::deep_copy(pose_q_, Kokkos::subview(particles_.orientation, slots));
  } else {
    pp_horizon_ = Kokkos::View<std::int64_t*, MemorySpace>();
    path_ = Kokkos::View<std::int64_t*, MemorySpace>();
    pose_x_ = Kokkos::View<Vec3*, MemorySpace>();
    pose_q_ = Kokkos::View<Quat*, MemorySpace>();
  }
  Kokkos::Profiling::popRegion();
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
  return pp_storage_.allocations() + pw_storage_.allocations() + pp_key_buffers_.allocations() +
         pw_key_buffers_.allocations() + pp_row_buffer_.allocations() + pw_row_buffer_.allocations() +
         horizon_buffer_.allocations() + path_buffer_.allocations() + pose_x_buffer_.allocations() +
         pose_q_buffer_.allocations() + radius_buffer_.allocations();
}

}  // namespace oredem

// Stage `contact_forces`: particle-particle and particle-wall contacts by each pair's law
// (kernels/ContactForces.hpp), then each particle's deterministic sums; the separation bounds'
// particle paths that let apart pairs skip the narrow phase.
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/ContactForces.hpp"

namespace oredem {

using engine_detail::Policy;

ParticlePaths Simulation::particle_paths() const {
  return {particles_.position, particles_.orientation, pose_x_, pose_q_, radius_, path_};
}

void Simulation::bound_motion() {
  if (pp_contacts_.horizons().extent(0) == 0) return;
  const ParticlePaths paths = particle_paths();
  Kokkos::parallel_for(
      "oredem::particle_paths", Policy(0, static_cast<int>(paths.path.extent(0))), KOKKOS_LAMBDA(const int i) {
        if (paths.radius(i) < 0) return;  // dead at the last list update
        paths.path(i) = paths.next(i);
        paths.x_prev(i) = paths.x(i);
        paths.q_prev(i) = paths.q(i);
      });
}

std::int64_t Simulation::pairs_kept_apart() const {
  if (pp_contacts_.horizons().extent(0) == 0) return 0;
  const ParticlePaths paths = particle_paths();
  auto horizon = pp_contacts_.horizons();
  auto touching = pp_contacts_.arrays().touching;
  const PairList list = broad_.particle_pairs();
  std::int64_t count = 0;
  Kokkos::parallel_reduce(
      "oredem::pairs_kept_apart", Policy(0, list.num_pairs()),
      KOKKOS_LAMBDA(const int pair, std::int64_t& c) {
        const int i = list.rows(pair), j = list.neighbors(pair);
        if (i < 0 || touching(pair) || paths.radius(i) < 0 || paths.radius(j) < 0) return;
        const double reach = paths.radius(i) + paths.radius(j);
        if (norm2(paths.x(j) - paths.x(i)) >= reach * reach) return;  // idle: not a candidate of the narrow phase
        if (still_apart(horizon(pair), paths.next(i), paths.next(j))) ++c;  // the paths of the next force pass
      },
      count);
  return count;
}

void Simulation::compute_forces() {
  const int n = particles_.num_slots();
  const ParticleState state{particles_.position, particles_.velocity, particles_.angular_velocity,
                            particles_.orientation, particles_.size, particles_.mass, particles_.shape,
                            particles_.material, particles_.alive, fresh_pending_ ? fresh_ : Kokkos::View<int*, MemorySpace>()};
  const DeviceShapeAccessor shapes = shapes_.device_accessor();

  const int num_pairs = broad_.particle_pairs().num_pairs();
  using PairForces = ParticlePairForces;
  bound_motion();
  const PairArrays& pp = pp_contacts_.arrays();
  const PairForces pair_forces{state, shapes, materials_, pair_table_, broad_.particle_pairs(), pp, dt_, radius_,
                               pp_contacts_.horizons(), path_};
  // Dynamic chunks: the cost of a pair ranges from a distance test (bounding spheres apart) to
  // GJK/EPA on two many-vertex fragments, and the fragments of a breakage sit in a few rows, so
  // equal static shares leave one thread waiting for the other (measured in a fragmentation run).
  // Each pair writes only its own entries: the result does not depend on the schedule.
  Kokkos::parallel_for("oredem::particle_pair_forces",
                       Kokkos::RangePolicy<ExecutionSpace, Kokkos::Schedule<Kokkos::Dynamic>>(
                           0, PairChunks<PairForces>::num_chunks(num_pairs)),
                       PairChunks<PairForces>{pair_forces, num_pairs});

  WallContactInput<DeviceWallAccessor> walls{walls_.triangles(), walls_.triangle_wall(), sharp_edges_, wall_material_,
                                             walls_.accessor()};
  pw_contacts_.swap_history();  // the wall kernel reads the previous step's history, writes this step's
  const PairArrays& pw = pw_contacts_.arrays();
  ParticleWallForces<DeviceWallAccessor> wall_forces{state, shapes, materials_, pair_table_, broad_.wall_pairs(),
                                                     broad_.particle_triangles(), walls, pw, dt_};
  Kokkos::parallel_for("oredem::particle_wall_forces", Policy(0, broad_.wall_pairs().num_pairs()), wall_forces);

  if (fresh_pending_ && !handover_budget_.empty()) hand_over_stored_energy();  // fragment_inheritance stored_energy

  AccumulateContactForces sum{particles_.position, particles_.alive, broad_.particle_full(), pp.force, pp.point,
                              pp.touching, broad_.particle_triangles(), pw.force, pw.point, pw.touching,
                              particles_.force, particles_.torque, StrainEnergy{}};
  if (strain_energy_wanted())
    sum.ecs = StrainEnergy{particles_.strain_energy, particles_.mass, particles_.size, particles_.material, materials_,
                           pp.history, pw.history, other_laws_, pair_table_, walls_.triangle_wall(), wall_material_};
  Kokkos::parallel_for("oredem::accumulate_contact_forces", Policy(0, n), sum);
  if (fresh_pending_) {
    // The fragments' contacts have started; from now on they follow the law as any other.
    auto fresh = fresh_;
    const auto slots = to_device("oredem::fresh_slots", fresh_slots_);
    Kokkos::parallel_for(
        "oredem::fresh_fragments_done", Policy(0, static_cast<int>(slots.extent(0))), KOKKOS_LAMBDA(const int k) { fresh(slots(k)) = 0; });
    fresh_slots_.clear();
    fresh_pending_ = false;
  }
}

}  // namespace oredem

// Stage `walls`: each wall's force, torque, power and work from its contacts, the absorbed energy's
// balance, and the free-spinning walls turned by their torque. Stage `clock`: the step's time, and
// the walls moved to it.
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

using engine_detail::Policy;

void Simulation::account_energy() {
  // Contact work of this step: absorbed = -sum over pairs of f_j . (v_j - v_i) dt at the contact
  // points, with the particles' step-averaged velocities (so that the work a particle receives is
  // exactly its kinetic energy change under symplectic Euler) and the walls' velocities. Per
  // particle, the sum over its contacts of f . (v_mean + w_mean x (c - x0)) is F . v_mean +
  // T . w_mean (T taken about x0, as accumulate_contact_forces does), which integrate() sums into
  // particle_work_ and this stage takes off absorbed_; the walls' side of their contacts is their
  // power, added here. So
  //     absorbed = (work done by the walls) - (work received by the particles),
  // with no pass over the pairs.
  const int nw = walls_.num_walls();
  const auto absorbed = absorbed_, particle_work = particle_work_, wall_work = wall_work_;
  if (nw == 0) {
    Kokkos::parallel_for("oredem::absorbed_energy", Policy(0, 1), KOKKOS_LAMBDA(const int) { absorbed() -= particle_work(); });
    return;
  }

  // Each wall sums its triangles' pairs in the fixed order of the triangle-side list.
  const PairIncidenceList tp = broad_.triangle_particles();
  auto force = pw_contacts_.arrays().force, point = pw_contacts_.arrays().point;
  auto begin = wall_triangle_begin_;
  auto reports = wall_reports_;
  auto spin = spin_torque_;
  const DeviceWallAccessor kin = walls_.accessor();
  const double dt = dt_;
  Kokkos::parallel_reduce(
      "oredem::wall_reports", Policy(0, nw), KOKKOS_LAMBDA(const int w, double& work) {
        WallReport r;
        r.work = reports(w).work;
        for (int t = begin(w); t < begin(w + 1); ++t) {
          for (int k = 0; k < tp.num_neighbors(t); ++k) {
            const int pair = tp.pair_index(t, k);
            const Vec3 f = force(pair), c = point(pair);  // force on the wall
            r.force += f;
            r.torque += cross(c, f);
            r.spin_torque += kin.torque_about_spin_axis(w, c, f);
            r.power -= dot(f, kin.velocity_at(w, c));
          }
        }
        r.work += r.power * dt;
        reports(w) = r;
        spin(w) = r.spin_torque;
        work += r.power * dt;
      },
      wall_work_);
  // The particles' side first, then the walls': one rounding order for every run.
  Kokkos::parallel_for(
      "oredem::absorbed_energy", Policy(0, 1), KOKKOS_LAMBDA(const int) {
        absorbed() -= particle_work();
        absorbed() += wall_work();
      });
}

void Simulation::update_walls() {
  account_energy();
  if (walls_.num_walls() > 0) walls_.advance_free_spin(spin_torque_, dt_);
}

void Simulation::advance_clock() {
  time_ += dt_;
  ++steps_;
  walls_.update(time_);
}

}  // namespace oredem

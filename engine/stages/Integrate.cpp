// Stage `integrate`: translation and rotation of every particle over the step
// (kernels/RigidBody.hpp), and the contact work the particles received.
#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/RigidBody.hpp"

namespace oredem {

using engine_detail::Policy;

void Simulation::integrate() {
  const int n = particles_.num_slots();
  auto x = particles_.position, v = particles_.velocity, w = particles_.angular_velocity;
  auto q = particles_.orientation;
  auto f = particles_.force, t = particles_.torque, inertia = particles_.inertia;
  auto mass = particles_.mass;
  auto alive = particles_.alive;
  const Vec3 g = settings_.gravity;
  const double dt = dt_;
  integrated_dt_ = dt_;  // the sinks' "before the step" (a breakage later in the step may shorten dt_)
  // Also sums the work the contacts did on the particles over the step, F . v_mean + T . w_mean
  // (see account_energy).
  Kokkos::parallel_reduce(
      "oredem::integrate", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& contact_work) {
        if (!alive(i)) return;
        Vec3 xi = x(i), vi = v(i), wi = w(i);
        const Vec3 v0 = vi, w0 = wi;  // the step's start
        Quat qi = q(i);
        const Vec3 fi = f(i), ti = t(i);
        advance_translation(xi, vi, fi, mass(i), g, dt);
        advance_rotation(qi, wi, ti, inertia(i), dt);
        contact_work += (dot(fi, 0.5 * (v0 + vi)) + dot(ti, 0.5 * (w0 + wi))) * dt;
        x(i) = xi;
        v(i) = vi;
        w(i) = wi;
        q(i) = qi;
      },
      particle_work_);  // the particles' side of the contact work, taken off absorbed_ by account_energy
}

}  // namespace oredem

// The drop weight's energy ledger, step by step (LedgerTracker.hpp).
#include "cases/verification/driver/LedgerTracker.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/RigidBody.hpp"

namespace oredem::verification {

void LedgerTracker::update(const Simulation& sim, const Kokkos::View<double*, Kokkos::HostSpace>& strain_energy) {
  const ParticleStore& ps = sim.particles();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.position);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.velocity);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.angular_velocity);
  auto q = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.orientation);
  auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.inertia);
  auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.mass);
  auto size = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.size);
  auto force = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.force);
  auto torque = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.torque);
  const bool first = v_prev_.empty();
  sim.touching_contacts(false, pp_keys_, pp_history_);
  sim.touching_contacts(true, pw_keys_, pw_history_);
  std::vector<Energies> e(stations_.size());
  for (Station& st : stations_) st.now.clear();
  auto contact = [&](std::int64_t a, std::int64_t b, int k, const ContactHistory& h, double k_i, double k_j,
                     double rk, bool ore_side, int where) {
    const double kc = k_i * k_j / (k_i + k_j), fn = h.normal_force;
    if (!(fn > 0) && !(h.overlap > 0)) return;
    Energies& s = e[k];
    if (ore_side) {
      s.stored += fn * fn / (2 * k_i);
      (where == 0 ? s.top : s.bottom) += fn * fn / (2 * k_i);
      s.steel += fn * fn / (2 * k_j);
      s.contacts += fn > 0;
    } else {
      s.steel += fn * fn / (2 * kc);  // steel on steel: the weight on the anvil
    }
    s.tangential += norm2(h.tangential_force) / (2 * rk * kc);
    if (where == 0 && fn > 0) s.weight_touches = true;
    double f0 = 0, s0 = 0;
    for (const LastContact& l : stations_[k].last)
      if (l.a == a && l.b == b) {
        f0 = l.force;
        s0 = l.overlap;
      }
    s.normal_work += 0.5 * (fn + f0) * (h.overlap - s0);
    stations_[k].now.push_back(LastContact{a, b, fn, h.overlap});
  };
  for (std::size_t c = 0; c < pp_keys_.size(); ++c) {
    const ContactKey& key = pp_keys_[c];
    const Role a = role(key.a), b = role(key.b);
    if (a.station < 0 || a.station != b.station) continue;
    const Station& st = stations_[a.station];
    contact(key.a, key.b, a.station, pp_history_[c], y_ore_ * size(st.particle), y_steel_ * size(st.weight),
            rk_ore_steel_, true, 0);
  }
  for (std::size_t c = 0; c < pw_keys_.size(); ++c) {
    const ContactKey& key = pw_keys_[c];
    const Role a = role(key.a);
    if (a.station < 0) continue;
    const Station& st = stations_[a.station];
    const bool ore = a.weight == 0;
    const double d = size(ore ? st.particle : st.weight);
    contact(key.a, -1, a.station, pw_history_[c], (ore ? y_ore_ : y_steel_) * d, y_steel_ * d,
            ore ? rk_ore_steel_ : rk_steel_steel_, ore, 1);
  }
  // A contact that ended since the last step: its force went to zero at about its last overlap.
  for (Station& st : stations_) st.last.swap(st.now);

  const int n = ps.num_slots();
  if (first) {
    v_prev_.assign(n, Vec3{});
    w_prev_.assign(n, Vec3{});
  }
  for (std::size_t k = 0; k < stations_.size(); ++k) {
    Station& st = stations_[k];
    DropWeightLedger& L = *st.ledger;
    const int ip = st.particle, iw = st.weight;
    const double g = kGravity;
    const double ke_pt = 0.5 * mass(ip) * norm2(v(ip)), ke_pr = rotational_energy(q(ip), inertia(ip), w(ip));
    const double ke_wt = 0.5 * mass(iw) * norm2(v(iw)), ke_wr = rotational_energy(q(iw), inertia(iw), w(iw));
    const double potential = g * (mass(ip) * x(ip).z + mass(iw) * x(iw).z);
    if (!L.touched && st.started && e[k].weight_touches) {
      L.touched = true;
      L.weight_ke_touch = st.prev_weight_ke;
      L.particle_ke_touch = st.prev_particle_ke;
      st.potential_touch = st.prev_potential;
      st.q_particle_touch = q(ip);
      st.q_weight_touch = q(iw);
      st.touch_time = sim.time() - sim.timestep();  // the start of the step of first contact
    }
    if (L.touched) {
      // The contact work of this step on the two bodies (symplectic Euler: exactly their
      // kinetic energy change but for gravity's).
      double work = 0;
      for (const int i : {ip, iw})
        work += (dot(force(i), 0.5 * (v_prev_[i] + v(i))) + dot(torque(i), 0.5 * (w_prev_[i] + w(i)))) * dt_;
      st.absorbed -= work;
      st.normal_work += e[k].normal_work;
      if (!st.stopped && strain_energy(ip) > st.peak_energy) {
        st.peak_energy = strain_energy(ip);
        L.stored = strain_energy(ip) * mass(ip);
        L.stored_contacts = e[k].stored;
        L.stored_top = e[k].top;
        L.stored_bottom = e[k].bottom;
        L.steel = e[k].steel;
        L.tangential_spring = e[k].tangential;
        L.particle_translational = ke_pt;
        L.particle_rotational = ke_pr;
        L.weight_translational = ke_wt;
        L.weight_lateral = 0.5 * mass(iw) * (v(iw).x * v(iw).x + v(iw).y * v(iw).y);
        L.weight_rotational = ke_wr;
        L.gravity_work = st.potential_touch - potential;
        L.absorbed = st.absorbed;
        L.normal_work = st.normal_work;
        L.normal_dissipation = st.normal_work - (e[k].stored + e[k].steel);
        L.friction = st.absorbed - st.normal_work - e[k].tangential;
        L.residual = L.weight_ke_touch + L.particle_ke_touch + L.gravity_work -
                     (ke_pt + ke_pr + ke_wt + ke_wr + st.absorbed);
        auto turn = [](const Quat& a, const Quat& b) {
          const Quat d = a * conj(b);
          return 2 * std::acos(std::min(1.0, std::fabs(d.w)));
        };
        L.particle_turn = turn(q(ip), st.q_particle_touch);
        L.weight_turn = turn(q(iw), st.q_weight_touch);
        L.contacts = e[k].contacts;
        L.peak_time = sim.time() - st.touch_time;
      }
      // The weight has left: its contact with the particle ended, or its force fell to the floor
      // of the unloading law, 0.001 K_c s (an eps = 0.3 contact unloads on the slope K_c / eps^2
      // and keeps 91% of its peak overlap: the floor's force, a few 1e-4 of the peak, then holds
      // the contact for the milliseconds the weight takes to rise clear of it, doing no work to
      // speak of). Its spring energy below 1e-4 of its peak is a force below 1% of the peak's.
      st.top_peak = std::max(st.top_peak, e[k].top);
      const bool left = (st.in_contact && !e[k].weight_touches) || (st.stopped && e[k].top < 1e-4 * st.top_peak);
      if (left && !L.rebounded) {
        L.rebounded = true;
        L.rebound = ke_wt + ke_wr;
      }
    }
    st.in_contact = e[k].weight_touches;
    st.started = true;
    st.prev_weight_ke = ke_wt + ke_wr;
    st.prev_particle_ke = ke_pt + ke_pr;
    st.prev_potential = potential;
  }
  if (static_cast<int>(v_prev_.size()) < n) {
    v_prev_.resize(n);
    w_prev_.resize(n);
  }
  for (int i = 0; i < n; ++i) {
    v_prev_[i] = v(i);
    w_prev_[i] = w(i);
  }
}

}  // namespace oredem::verification

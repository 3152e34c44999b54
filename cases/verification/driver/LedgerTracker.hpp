#pragma once
/// \file
/// \brief The drop weight's energy ledger (DropWeightLedger, Verification.hpp) kept by the
/// verification driver while a drop weight case runs.

#include <cstdint>
#include <vector>

#include <Kokkos_Core.hpp>

#include "cases/verification/driver/Verification.hpp"
#include "engine/Simulation.hpp"

namespace oredem::verification {

/// \brief The drop weight's energy ledger of every station (DropWeightLedger), kept from host
/// copies of the bodies and of the contacts' histories (Simulation::snapshot) on every step.
/// Only the drop_weight driver asks for it: it costs a host pass over the contacts per step.
class LedgerTracker {
 public:
  struct LastContact {
    std::int64_t a = -1, b = -1;
    double force = 0, overlap = 0;
  };
  struct Station {
    int particle = 0, weight = 0;  ///< slots
    std::int64_t particle_id = 0, weight_id = 0;
    DropWeightLedger* ledger = nullptr;
    bool started = false;    ///< the step before first touch has been seen (prev_* hold it)
    bool stopped = false;    ///< peak bookkeeping over (the station's weight turned back)
    double prev_weight_ke = 0, prev_particle_ke = 0, prev_potential = 0;
    double touch_time = 0, potential_touch = 0, absorbed = 0, normal_work = 0, peak_energy = -1;
    Quat q_particle_touch, q_weight_touch;
    bool in_contact = false;  ///< the weight touched the particle on the last step
    double top_peak = 0;      ///< the largest energy of the particle's spring at the weight's contact, J
    /// Its contacts (ids; a wall contact keyed by (particle id, -1): its triangle may change on a
    /// flat wall while it goes on) with F_n and s_n: on the last step, and on this one.
    std::vector<LastContact> last, now;
  };

  LedgerTracker(const VerificationCase& c, double dt) : dt_(dt) {
    const MaterialLibrary& lib = c.materials;
    y_ore_ = lib.materials[c.material].props.young_modulus;
    y_steel_ = lib.materials[c.plate_material].props.young_modulus;
    auto ratio = [&](int a, int b) {
      for (const MaterialPair& pr : lib.pairs)
        if ((pr.first == lib.materials[a].name && pr.second == lib.materials[b].name) ||
            (pr.second == lib.materials[a].name && pr.first == lib.materials[b].name))
          return pr.props.tangential_stiffness_ratio;
      return 1.0;
    };
    rk_ore_steel_ = ratio(c.material, c.plate_material);
    rk_steel_steel_ = ratio(c.plate_material, c.plate_material);
  }

  void add(int particle, int weight, std::int64_t particle_id, std::int64_t weight_id, DropWeightLedger* ledger) {
    Station s;
    s.particle = particle;
    s.weight = weight;
    s.particle_id = particle_id;
    s.weight_id = weight_id;
    s.ledger = ledger;
    *ledger = DropWeightLedger{};
    stations_.push_back(s);
    // Ids of one run are dense (the originals, then their weights).
    std::int64_t lo = first_id_, hi = first_id_ + static_cast<std::int64_t>(role_.size());
    if (role_.empty()) lo = hi = particle_id;
    const std::int64_t new_lo = std::min({lo, particle_id, weight_id}), new_hi = std::max({hi, particle_id + 1, weight_id + 1});
    std::vector<Role> grown(new_hi - new_lo);
    for (std::int64_t i = lo; i < hi; ++i) grown[i - new_lo] = role_[i - lo];
    grown[particle_id - new_lo] = Role{static_cast<int>(stations_.size()) - 1, 0};
    grown[weight_id - new_lo] = Role{static_cast<int>(stations_.size()) - 1, 1};
    role_.swap(grown);
    first_id_ = new_lo;
  }
  Station& station(int k) { return stations_[k]; }
  int size() const { return static_cast<int>(stations_.size()); }

  /// \brief One step's bookkeeping, after the step (\p strain_energy: the trigger's E_cs per slot).
  void update(const Simulation& sim, const Kokkos::View<double*, Kokkos::HostSpace>& strain_energy);

 private:
  struct Energies {
    double stored = 0, top = 0, bottom = 0, steel = 0, tangential = 0, normal_work = 0;
    int contacts = 0;
    bool weight_touches = false;
  };
  double dt_ = 0, y_ore_ = 0, y_steel_ = 0, rk_ore_steel_ = 1, rk_steel_steel_ = 1;
  struct Role {
    int station = -1, weight = 0;
  };
  std::vector<Station> stations_;
  std::int64_t first_id_ = 0;
  std::vector<Role> role_;  ///< per id - first_id_: its station and whether it is the weight
  Role role(std::int64_t id) const {
    const std::int64_t k = id - first_id_;
    return k >= 0 && k < static_cast<std::int64_t>(role_.size()) ? role_[k] : Role{};
  }
  std::vector<ContactKey> pp_keys_, pw_keys_;
  std::vector<ContactHistory> pp_history_, pw_history_;
  std::vector<Vec3> v_prev_, w_prev_;
};

}  // namespace oredem::verification

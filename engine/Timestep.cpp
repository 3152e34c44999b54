// The timestep and skin rules of a run: each contact type's own law decides its timestep
// (kernels/ContactLaws.hpp), over the particle classes and walls present.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "engine/EngineDetail.hpp"
#include "engine/Simulation.hpp"
#include "kernels/ContactLaws.hpp"

namespace oredem {

using engine_detail::pair_lookup;
using engine_detail::Policy;

double Simulation::rule_timestep() const {
  const int n = particles_.num_slots();
  auto mass = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.mass);
  auto size = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.size);
  auto material = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.material);
  auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.alive);
  std::set<int> particle_materials;
  for (int s = 0; s < n; ++s)
    if (alive(s)) particle_materials.insert(material(s));
  std::map<std::pair<int, double>, double> lightest;  // (material, size) -> smallest mass
  for (int s = 0; s < n; ++s) {
    if (!alive(s)) continue;
    auto key = std::make_pair(material(s), size(s));
    auto it = lightest.find(key);
    if (it == lightest.end() || mass(s) < it->second) lightest[key] = mass(s);
  }
  // The inlets' smallest particles, present or to come.
  add_inlet_lightest(lightest, particle_materials);
  return timestep_for(lightest, particle_materials);
}

double Simulation::timestep_for(const std::map<std::pair<int, double>, double>& lightest,
                                const std::set<int>& particle_materials) const {
  // Contact types: each (material, size) class of particle against every particle material
  // (reduced mass m/2, the partner taken at the same size: the stiffest and lightest case) and
  // every wall material (whole mass, both sides at the particle's size), each by its pair's law.
  std::set<int> wall_materials;
  for (int w = 0; w < walls_.num_walls(); ++w) wall_materials.insert(walls_.wall(w).material);
  double dt = std::numeric_limits<double>::infinity();
  const auto pairs = pair_lookup(library_);
  auto pair_of = [&pairs](int a, int b) { return pairs[a][b]; };
  for (const auto& [key, m] : lightest) {
    const auto& [mi, d] = key;
    const MaterialProperties& props_i = library_.materials[mi].props;
    const ContactSide side_i = particle_side(props_i, d, m);
    for (int mj : particle_materials) {
      const MaterialPairProperties* props = pair_of(mi, mj);
      if (!props) continue;
      const ContactSide side_j = particle_side(library_.materials[mj].props, d, m);
      visit_contact_law(props->law, [&](auto law) {
        dt = std::min(dt, law.critical_timestep(side_i, side_j, 0.5 * m, *props, settings_.loading_steps));
      });
    }
    for (int mw : wall_materials) {
      const MaterialPairProperties* props = pair_of(mi, mw);
      if (!props) continue;
      const ContactSide side_w = wall_side(library_.materials[mw].props, d);
      visit_contact_law(props->law, [&](auto law) {
        dt = std::min(dt, law.critical_timestep(side_i, side_w, m, *props, settings_.loading_steps));
      });
    }
  }
  return dt;
}

double Simulation::rule_skin() const {
  const int n = particles_.num_slots();
  auto size = particles_.size;
  auto alive = particles_.alive;
  double min_size = std::numeric_limits<double>::max();
  Kokkos::parallel_reduce(
      "oredem::smallest_size", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& m) {
        if (alive(i)) m = math::min(m, size(i));
      },
      Kokkos::Min<double>(min_size));
  min_size = std::min(min_size, inlet_smallest_size());
  return min_size < std::numeric_limits<double>::max() ? 0.2 * min_size : skin_;
}

}  // namespace oredem

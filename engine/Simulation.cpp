// The host engine of a run (shared/design/ARCHITECTURE.md): what a run holds, how particles and
// walls are added, and step(), the step as a list of named stages (engine/stages/, one file each).
#include "engine/Simulation.hpp"

#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "breakage/BreakageModels.hpp"
#include "breakage/FractureEnergy.hpp"
#include "core/DeviceCopy.hpp"
#include "engine/EngineDetail.hpp"
#include "kernels/ContactLaws.hpp"
#include "kernels/RigidBody.hpp"

namespace oredem {

using engine_detail::pair_lookup;
using engine_detail::Policy;

Simulation::Simulation(MaterialLibrary materials, SimulationSettings settings)
    : library_(std::move(materials)), settings_(settings) {}

std::vector<int> Simulation::add_particles(const std::vector<ParticleSpec>& specs) {
  std::vector<int> slots = insert_specs(specs);
  // After the first step the ledger counts them as fed (before it, they are the initial mass).
  if (initial_mass_set_) {
    fed_mass_.resize(library_.materials.size(), 0.0);
    auto mass = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.mass);
    for (std::size_t k = 0; k < specs.size(); ++k) fed_mass_[specs[k].material] += mass(slots[k]);
  }
  return slots;
}

std::vector<int> Simulation::insert_specs(const std::vector<ParticleSpec>& specs) {
  const HostShapeAccessor shapes = shapes_.host_accessor();
  std::vector<ParticleInit> batch;
  batch.reserve(specs.size());
  for (const ParticleSpec& s : specs) {
    if (s.shape < 0 || s.shape >= shapes_.num_shapes())
      throw std::invalid_argument("add_particles: no shape with index " + std::to_string(s.shape));
    if (s.material < 0 || s.material >= static_cast<int>(library_.materials.size()))
      throw std::invalid_argument("add_particles: no material with index " + std::to_string(s.material));
    const double rho = library_.materials[s.material].props.density;
    if (breakage::is_breakable(library_.materials[s.material].props.model)) breakable_present_ = true;
    ParticleInit p;
    p.position = s.position;
    p.velocity = s.velocity;
    p.angular_velocity = s.angular_velocity;
    p.orientation = normalized(s.orientation);
    p.mass = rho * shapes.volume(s.shape);
    p.inertia = rho * shapes.principal_inertia(s.shape);
    p.size = shapes.sieve_size(s.shape);
    p.shape = s.shape;
    p.group = s.group;
    p.material = s.material;
    const MaterialProperties& mat = library_.materials[s.material].props;
    // Its model's initial state (Tavares: its own fracture energy for its size, Ab-t10: E_cum = 0),
    // from a draw keyed by the id insert() will give it.
    const std::uint64_t id = static_cast<std::uint64_t>(particles_.next_id()) + batch.size();
    breakage::visit_breakage_model(mat, [&](const auto& model) {
      p.fracture_energy = model.initial_state(p.size, breakage::counter_uniform(settings_.breakage_seed, id));
    });
    batch.push_back(p);
  }
  return particles_.insert(batch);
}

int Simulation::add_wall(Wall wall) {
  if (wall.material < 0 || wall.material >= static_cast<int>(library_.materials.size()))
    throw std::invalid_argument("wall '" + wall.name + "': no material with index " + std::to_string(wall.material));
  const int w = walls_.add(std::move(wall));
  // Sharp edges from the body-frame mesh: a rigid motion keeps them.
  const TriangleMesh& mesh = walls_.wall(w).mesh;
  std::vector<Triangle> body(mesh.triangles.size());
  for (std::size_t t = 0; t < body.size(); ++t) body[t] = mesh.triangle(static_cast<int>(t));
  const std::vector<int> flags = sharp_edge_flags(body);
  host_sharp_edges_.insert(host_sharp_edges_.end(), flags.begin(), flags.end());
  return w;
}

int Simulation::add_fixed_wall(const std::vector<Triangle>& triangles, int material) {
  Wall wall;
  wall.name = "wall" + std::to_string(walls_.num_walls());
  for (const Triangle& t : triangles) {
    const int v = static_cast<int>(wall.mesh.vertices.size());
    wall.mesh.vertices.insert(wall.mesh.vertices.end(), {t.a, t.b, t.c});
    wall.mesh.triangles.push_back({v, v + 1, v + 2});
  }
  wall.mesh.weld_vertices();
  wall.mesh.update_normals();
  wall.motion = WallMotion::fixed();
  wall.material = material;
  return add_wall(std::move(wall));
}

std::vector<WallReport> Simulation::wall_reports() const {
  std::vector<WallReport> out(walls_.num_walls());
  if (out.empty() || wall_reports_.extent(0) == 0) return out;
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), wall_reports_);
  for (std::size_t w = 0; w < out.size(); ++w) out[w] = h(w);
  return out;
}

void Simulation::upload_tables() {
  const int nm = static_cast<int>(library_.materials.size());
  auto h_mat = Kokkos::View<MaterialProperties*, HostSpace>("oredem::materials_host", nm);
  for (int m = 0; m < nm; ++m) h_mat(m) = library_.materials[m].props;
  materials_ = Kokkos::View<MaterialProperties*, MemorySpace>("oredem::materials", nm);
  Kokkos::deep_copy(materials_, h_mat);

  auto h_pairs = Kokkos::View<MaterialPairProperties**, HostSpace>("oredem::material_pairs_host", nm, nm);
  const auto known = pair_lookup(library_);
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      if (known[a][b]) h_pairs(a, b) = *known[a][b];
  // Every pair of materials that can meet must be defined.
  std::set<int> used;
  for (int w = 0; w < walls_.num_walls(); ++w) used.insert(walls_.wall(w).material);
  if (particles_.num_slots() > 0) {
    auto material = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.material);
    auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.alive);
    for (int s = 0; s < particles_.num_slots(); ++s)
      if (alive(s)) used.insert(material(s));
  }
  other_laws_ = false;
  for (int a : used)
    for (int b : used) {
      const std::string names = library_.materials[a].name + " / " + library_.materials[b].name;
      if (!known[a][b])
        throw std::invalid_argument("no contact parameters for the material pair " + names + " (add it under pairs:)");
      const MaterialPairProperties& props = *known[a][b];
      if (props.law == ContactLawKind::hysteretic_linear) continue;
      other_laws_ = true;
      for (int m : {a, b}) {
        const double nu = library_.materials[m].props.poisson_ratio;
        if (!(nu > -1 && nu < 0.5))
          throw std::invalid_argument("material pair " + names + ": contact_law " + contact_law_name(props.law) +
                                      " needs the Poisson's ratio of " + library_.materials[m].name +
                                      " (poisson_ratio, between -1 and 0.5)");
      }
      if (settings_.fragment_inheritance == FragmentInheritance::stored_energy)
        throw std::invalid_argument("material pair " + names + ": fragment_inheritance stored_energy hands the parent's "
                                    "energy over as linear springs (K_c s), which contact_law " +
                                    contact_law_name(props.law) + " does not have; use hysteretic_linear or another "
                                    "fragment_inheritance");
    }
  // Tsuji's damping ratio of each Hertz-Mindlin pair, from its restitution (once per table).
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b)
      if (known[a][b] && known[a][b]->law == ContactLawKind::hertz_mindlin)
        h_pairs(a, b).damping = b < a ? h_pairs(b, a).damping : HertzMindlin::tsuji_damping(known[a][b]->restitution);
  pair_table_ = Kokkos::View<MaterialPairProperties**, MemorySpace>("oredem::material_pairs", nm, nm);
  Kokkos::deep_copy(pair_table_, h_pairs);
}

void Simulation::prepare() {
  shapes_.upload();
  upload_tables();
  walls_.update(time_);
  sharp_edges_ = to_device("oredem::triangle_sharp_edges", host_sharp_edges_);
  std::vector<int> wall_material(walls_.num_walls()), triangle_begin(walls_.num_walls() + 1);
  for (int w = 0; w < walls_.num_walls(); ++w) wall_material[w] = walls_.wall(w).material;
  for (int w = 0; w <= walls_.num_walls(); ++w) triangle_begin[w] = walls_.triangle_begin(w);
  wall_material_ = to_device("oredem::wall_material", wall_material);
  wall_triangle_begin_ = to_device("oredem::wall_triangle_begin", triangle_begin);
  if (static_cast<int>(wall_reports_.extent(0)) != walls_.num_walls()) {
    // Keep the accumulated work of the walls that were there before.
    if (wall_reports_.data() == nullptr)
      wall_reports_ = Kokkos::View<WallReport*, MemorySpace>("oredem::wall_reports", walls_.num_walls());
    else
      Kokkos::resize(wall_reports_, walls_.num_walls());
    spin_torque_ = Kokkos::View<double*, MemorySpace>("oredem::wall_spin_torque", walls_.num_walls());
  }

  const int n = particles_.num_slots();
  particle_materials_.clear();
  if (n > 0) {
    auto material = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.material);
    auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.alive);
    for (int s = 0; s < n; ++s)
      if (alive(s)) particle_materials_.insert(material(s));
  }
  for (const InletState& st : inlets_)
    for (const BlendComponent& b : st.spec.composition.blend())
      if (b.mass_fraction > 0) particle_materials_.insert(b.material);
  breakable_present_ = false;
  for (int m : particle_materials_)
    if (breakage::is_breakable(library_.materials[m].props.model)) breakable_present_ = true;
  if (n > 0 || !inlets_.empty()) {
    dt_ = settings_.timestep > 0 ? settings_.timestep : rule_timestep();
    if (!(dt_ > 0) || !std::isfinite(dt_)) throw std::invalid_argument("cannot derive a timestep: no contact type present");
    skin_ = settings_.skin > 0 ? settings_.skin : rule_skin();
  }
  broad_ = BroadPhase(skin_, broad_.capacity());
  lists_built_ = false;
  build_lists();
  prepare_feed();
}

/// The stages of a step, in order. Each is a member of Simulation in the file of its name under
/// engine/stages/, run inside a Kokkos profiling region of its name. A new stage: its file there,
/// its member declared in engine/Simulation.hpp, and its line here.
struct Stage {
  const char* name;
  void (Simulation::*run)();
};
const Stage kStages[] = {
    {"oredem::lists", &Simulation::update_lists},               // stages/Lists.cpp
    {"oredem::contact_forces", &Simulation::compute_forces},    // stages/ContactForces.cpp
    {"oredem::breakage_trigger", &Simulation::trigger_breakage},  // stages/BreakageTrigger.cpp
    {"oredem::integrate", &Simulation::integrate},              // stages/Integrate.cpp
    {"oredem::walls", &Simulation::update_walls},               // stages/Walls.cpp
    {"oredem::clock", &Simulation::advance_clock},              // stages/Walls.cpp
    {"oredem::breakage", &Simulation::break_particles},         // stages/Breakage.cpp
    {"oredem::sinks", &Simulation::discharge_particles},        // stages/Sinks.cpp
    {"oredem::sources", &Simulation::feed_particles},           // stages/Sources.cpp
};

void Simulation::step(int n) {
  if (!lists_built_) throw std::logic_error("Simulation::step: call prepare() first");
  if (!initial_mass_set_) set_initial_mass();
  for (int s = 0; s < n; ++s) {
    for (const Stage& stage : kStages) {
      Kokkos::Profiling::pushRegion(stage.name);
      (this->*stage.run)();
      Kokkos::Profiling::popRegion();
    }
  }
}

void Simulation::remove_particles(const std::vector<int>& slots) {
  // The ledger counts them as discharged (without a record: no outlet took them).
  if (initial_mass_set_) {
    discharged_mass_.resize(library_.materials.size(), 0.0);
    auto mass = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.mass);
    auto material = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.material);
    auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), particles_.alive);
    for (int s : slots)
      if (s >= 0 && s < particles_.num_slots() && alive(s)) discharged_mass_[material(s)] += mass(s);
  }
  particles_.remove(slots);
  if (lists_built_) build_lists(slots);  // patched (or rebuilt where the broad phase refuses a patch)
}

std::vector<int> Simulation::breakage_queue() const {
  std::vector<int> out(queue_size_);
  if (queue_size_ == 0) return out;
  auto h = Kokkos::create_mirror_view_and_copy(
      HostSpace(), Kokkos::subview(queue_, Kokkos::pair<int, int>(0, queue_size_)));
  for (int k = 0; k < queue_size_; ++k) out[k] = h(k);
  return out;
}

EnergyReport Simulation::energies() const {
  EnergyReport e;
  const int n = particles_.num_slots();
  auto x = particles_.position, v = particles_.velocity, w = particles_.angular_velocity;
  auto q = particles_.orientation;
  auto inertia = particles_.inertia;
  auto mass = particles_.mass;
  auto alive = particles_.alive;
  const Vec3 g = settings_.gravity;
  Kokkos::parallel_reduce(
      "oredem::energy_translational", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& s) { s += alive(i) ? 0.5 * mass(i) * norm2(v(i)) : 0.0; }, e.translational);
  Kokkos::parallel_reduce(
      "oredem::energy_rotational", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& s) { s += alive(i) ? rotational_energy(q(i), inertia(i), w(i)) : 0.0; },
      e.rotational);
  Kokkos::parallel_reduce(
      "oredem::energy_potential", Policy(0, n),
      KOKKOS_LAMBDA(const int i, double& s) { s += alive(i) ? -mass(i) * dot(g, x(i)) : 0.0; }, e.potential);
  Kokkos::parallel_reduce(
      "oredem::particle_mass", Policy(0, n), KOKKOS_LAMBDA(const int i, double& s) { s += alive(i) ? mass(i) : 0.0; },
      e.particle_mass);
  Kokkos::deep_copy(e.absorbed, absorbed_);
  e.fines = fines_energy();
  for (const WallReport& r : wall_reports()) e.wall_work += r.work;
  return e;
}

void Simulation::touching_contacts(bool walls, std::vector<ContactKey>& keys,
                                   std::vector<ContactHistory>& history) const {
  const PairArrays& pairs = walls ? pw_contacts_.arrays() : pp_contacts_.arrays();
  auto k = Kokkos::create_mirror_view_and_copy(HostSpace(), walls ? pw_contacts_.keys() : pp_contacts_.keys());
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), pairs.history);
  auto t = Kokkos::create_mirror_view_and_copy(HostSpace(), pairs.touching);
  keys.clear();
  history.clear();
  for (std::size_t p = 0; p < k.extent(0) && p < h.extent(0); ++p) {
    if (!t(p) && !(h(p).overlap > 0) && !(h(p).normal_force > 0)) continue;
    keys.push_back(k(p));
    history.push_back(h(p));
  }
}

}  // namespace oredem

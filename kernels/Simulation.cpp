#include "kernels/Simulation.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "breakage/BreakageModels.hpp"
#include "breakage/FractureEnergy.hpp"
#include "core/Timestep.hpp"
#include "kernels/BreakageTrigger.hpp"
#include "kernels/RigidBody.hpp"

namespace oredem {

namespace {
using Policy = Kokkos::RangePolicy<ExecutionSpace>;

template <class T>
Kokkos::View<T*, MemorySpace> upload_vector(const std::string& label, const std::vector<T>& v) {
  Kokkos::View<T*, MemorySpace> d(Kokkos::view_alloc(Kokkos::WithoutInitializing, label), v.size());
  Kokkos::View<const T*, HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(v.data(), v.size());
  Kokkos::deep_copy(d, h);
  return d;
}
// The pair table of a library: entry (a, b) points at the contact parameters of materials a and b
// (either order), or is null when the library has none.
std::vector<std::vector<const MaterialPairProperties*>> pair_lookup(const MaterialLibrary& library) {
  const std::size_t nm = library.materials.size();
  std::vector<std::vector<const MaterialPairProperties*>> table(nm, std::vector<const MaterialPairProperties*>(nm));
  for (const MaterialPair& p : library.pairs) {
    const int a = library.find(p.first), b = library.find(p.second);
    if (a < 0 || b < 0) throw std::invalid_argument("material pair " + p.first + "/" + p.second + ": unknown material");
    table[a][b] = table[b][a] = &p.props;
  }
  return table;
}

}  // namespace

Simulation::Simulation(MaterialLibrary materials, SimulationSettings settings)
    : library_(std::move(materials)), settings_(settings) {}

std::vector<int> Simulation::add_particles(const std::vector<ParticleSpec>& specs) {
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
      const MaterialPairProperties& pp = *known[a][b];
      if (pp.law == ContactLawKind::hysteretic_linear) continue;
      other_laws_ = true;
      for (int m : {a, b}) {
        const double nu = library_.materials[m].props.poisson_ratio;
        if (!(nu > -1 && nu < 0.5))
          throw std::invalid_argument("material pair " + names + ": contact_law " + contact_law_name(pp.law) +
                                      " needs the Poisson's ratio of " + library_.materials[m].name +
                                      " (poisson_ratio, between -1 and 0.5)");
      }
      if (settings_.fragment_inheritance == FragmentInheritance::stored_energy)
        throw std::invalid_argument("material pair " + names + ": fragment_inheritance stored_energy hands the parent's "
                                    "energy over as linear springs (K_c s), which contact_law " +
                                    contact_law_name(pp.law) + " does not have; use hysteretic_linear or another "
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
      const MaterialPairProperties* pp = pair_of(mi, mj);
      if (!pp) continue;
      const ContactSide side_j = particle_side(library_.materials[mj].props, d, m);
      visit_contact_law(pp->law, [&](auto law) {
        dt = std::min(dt, law.critical_timestep(side_i, side_j, 0.5 * m, *pp, settings_.loading_steps));
      });
    }
    for (int mw : wall_materials) {
      const MaterialPairProperties* pp = pair_of(mi, mw);
      if (!pp) continue;
      const ContactSide side_w = wall_side(library_.materials[mw].props, d);
      visit_contact_law(pp->law, [&](auto law) {
        dt = std::min(dt, law.critical_timestep(side_i, side_w, m, *pp, settings_.loading_steps));
      });
    }
  }
  return dt;
}

void Simulation::prepare() {
  shapes_.upload();
  upload_tables();
  walls_.update(time_);
  sharp_edges_ = upload_vector("oredem::triangle_sharp_edges", host_sharp_edges_);
  std::vector<int> wall_material(walls_.num_walls()), triangle_begin(walls_.num_walls() + 1);
  for (int w = 0; w < walls_.num_walls(); ++w) wall_material[w] = walls_.wall(w).material;
  for (int w = 0; w <= walls_.num_walls(); ++w) triangle_begin[w] = walls_.triangle_begin(w);
  wall_material_ = upload_vector("oredem::wall_material", wall_material);
  wall_triangle_begin_ = upload_vector("oredem::wall_triangle_begin", triangle_begin);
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
  breakable_present_ = false;
  for (int m : particle_materials_)
    if (breakage::is_breakable(library_.materials[m].props.model)) breakable_present_ = true;
  if (n > 0) {
    dt_ = settings_.timestep > 0 ? settings_.timestep : rule_timestep();
    if (!(dt_ > 0) || !std::isfinite(dt_)) throw std::invalid_argument("cannot derive a timestep: no contact type present");
    skin_ = settings_.skin > 0 ? settings_.skin : rule_skin();
  }
  broad_ = BroadPhase(skin_, broad_.capacity());
  lists_built_ = false;
  build_lists();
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
  return min_size < std::numeric_limits<double>::max() ? 0.2 * min_size : skin_;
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
  const NeighborList old_pp = broad_.particlePairs(), old_pw = broad_.particleTriangles();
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
        broad_.setSkin(skin_);
      }
    }
    broad_.build(x, radius_, alive, walls_.triangles());
    ++rebuilds_;
  }

  // The per-pair part: pair rows, contact keys, per-pair arrays, and the contact history
  // carried over from the lists before.
  const NeighborList& pp = broad_.particlePairs();
  const NeighborList& pw = broad_.particleTriangles();

  pp_row_ = pp_row_buffer_.view(pp.numPairs(), "oredem::pp_row");
  pw_row_ = pw_row_buffer_.view(pw.numPairs(), "oredem::pw_row");
  fill_pair_rows(pp, pp_row_);
  fill_pair_rows(pw, pw_row_);
  // The keys and the history in the buffers the old ones are not in (the remap reads those).
  pp_keys_ = pp_key_buffers_.other(pp_keys_, pp.numPairs(), "oredem::pp_keys");
  pw_keys_ = pw_key_buffers_.other(pw_keys_, pw.numPairs(), "oredem::pw_keys");
  fill_contact_keys(pp, pp_row_, particles_.id, true, pp_keys_);
  fill_contact_keys(pw, pw_row_, particles_.id, false, pw_keys_);
  pp_storage_.resize(pp_, pp.numPairs(), lists_built_);  // remapped below: every pair's history written
  pw_storage_.resize(pw_, pw.numPairs(), lists_built_);
  if (lists_built_) {
    // After a patch, the rows it kept take their history by position (no key search).
    remap_contact_history(old_pp, old_pp_keys, old_pp_arrays.history, pp, pp_row_, pp_keys_, pp_.history, pp_.touching,
                          broad_.rowsKeptPairs());
    remap_contact_history(old_pw, old_pw_keys, old_pw_arrays.history, pw, pw_row_, pw_keys_, pw_.history, pw_.touching,
                          broad_.rowsKeptTriangles());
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
    pp_horizon_ = horizon_buffer_.view(pp.numPairs(), "oredem::pp_separation_horizon");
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

ParticlePaths Simulation::particle_paths() const {
  return {particles_.position, particles_.orientation, pose_x_, pose_q_, radius_, path_};
}

void Simulation::bound_motion() {
  if (pp_horizon_.extent(0) == 0) return;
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
  if (pp_horizon_.extent(0) == 0) return 0;
  const ParticlePaths paths = particle_paths();
  auto horizon = pp_horizon_;
  auto touching = pp_.touching;
  auto row = pp_row_;
  const NeighborList list = broad_.particlePairs();
  std::int64_t count = 0;
  Kokkos::parallel_reduce(
      "oredem::pairs_kept_apart", Policy(0, list.numPairs()),
      KOKKOS_LAMBDA(const int pair, std::int64_t& c) {
        const int i = row(pair), j = list.neighbors(pair);
        if (touching(pair) || paths.radius(i) < 0 || paths.radius(j) < 0) return;
        const double reach = paths.radius(i) + paths.radius(j);
        if (norm2(paths.x(j) - paths.x(i)) >= reach * reach) return;  // idle: not a candidate of the narrow phase
        if (still_apart(horizon(pair), paths.next(i), paths.next(j))) ++c;  // the paths of the next force pass
      },
      count);
  return count;
}

void Simulation::compute_forces() {
  Kokkos::Profiling::pushRegion("oredem::contact_forces");
  const int n = particles_.num_slots();
  const ParticleState state{particles_.position, particles_.velocity, particles_.angular_velocity,
                            particles_.orientation, particles_.size, particles_.mass, particles_.shape,
                            particles_.material, particles_.alive, fresh_pending_ ? fresh_ : Kokkos::View<int*, MemorySpace>()};
  const DeviceShapeAccessor shapes = shapes_.device_accessor();

  const int num_pairs = broad_.particlePairs().numPairs();
  using PairForces = ParticlePairForces;
  bound_motion();
  const PairForces pair_forces{state,   shapes, materials_, pair_table_, broad_.particlePairs(), pp_row_, pp_, dt_, radius_,
                               pp_horizon_, path_};
  // Dynamic chunks: the cost of a pair ranges from a distance test (bounding spheres apart) to
  // GJK/EPA on two many-vertex fragments, and the fragments of a breakage sit in a few rows, so
  // equal static shares leave one thread waiting for the other (a tenth of a fragmentation run).
  // Each pair writes only its own entries: the result does not depend on the schedule.
  Kokkos::parallel_for("oredem::particle_pair_forces",
                       Kokkos::RangePolicy<ExecutionSpace, Kokkos::Schedule<Kokkos::Dynamic>>(
                           0, PairChunks<PairForces>::num_chunks(num_pairs)),
                       PairChunks<PairForces>{pair_forces, num_pairs});

  WallContactInput<DeviceWallAccessor> walls{walls_.triangles(), walls_.triangle_wall(), sharp_edges_, wall_material_,
                                             walls_.accessor()};
  pw_storage_.swap_history(pw_);  // the wall kernel reads the previous step's history, writes this step's
  ParticleWallForces<DeviceWallAccessor> wall_forces{state, shapes, materials_, pair_table_, broad_.particleTriangles(),
                                                     pw_row_, walls, pw_, dt_};
  Kokkos::parallel_for("oredem::particle_wall_forces", Policy(0, broad_.particleTriangles().numPairs()), wall_forces);

  if (fresh_pending_ && !handover_budget_.empty()) hand_over_stored_energy();  // fragment_inheritance stored_energy

  AccumulateContactForces sum{particles_.position, particles_.alive, broad_.particleFull(), pp_.force, pp_.point,
                              pp_.touching, broad_.particleTriangles(), pw_.force, pw_.point, pw_.touching,
                              particles_.force, particles_.torque};
  Kokkos::parallel_for("oredem::accumulate_contact_forces", Policy(0, n), sum);
  if (fresh_pending_) {
    // The fragments' contacts have started; from now on they follow the law as any other.
    Kokkos::deep_copy(fresh_, 0);
    fresh_pending_ = false;
  }
  Kokkos::Profiling::popRegion();
}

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
  const PairIncidenceList tp = broad_.triangleParticles();
  auto force = pw_.force, point = pw_.point;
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
          for (int k = 0; k < tp.numNeighbor(t); ++k) {
            const int pair = tp.getPair(t, k);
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

void Simulation::integrate() {
  const int n = particles_.num_slots();
  auto x = particles_.position, v = particles_.velocity, w = particles_.angular_velocity;
  auto q = particles_.orientation;
  auto f = particles_.force, t = particles_.torque, inertia = particles_.inertia;
  auto mass = particles_.mass;
  auto alive = particles_.alive;
  const Vec3 g = settings_.gravity;
  const double dt = dt_;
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

void Simulation::step(int n) {
  if (!lists_built_) throw std::logic_error("Simulation::step: call prepare() first");
  for (int s = 0; s < n; ++s) {
    if (lists_outrun()) build_lists();
    compute_forces();
    trigger_breakage();
    integrate();
    account_energy();
    if (walls_.num_walls() > 0) walls_.advance_free_spin(spin_torque_, dt_);
    time_ += dt_;
    ++steps_;
    walls_.update(time_);
    if (queue_size_ > 0 && settings_.replace_broken) replace_broken();
  }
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
  if (broad_.shapeChanged(x, radius_, walls_.triangles())) return true;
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
      Kokkos::Max<double>(guard_speed2_));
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

void Simulation::trigger_breakage() {
  if (!breakable_present_ && !settings_.strain_energy_always) {
    // Nothing can break: no E_cs, event or damage to follow (about 6% of a settled bed's step).
    queue_size_ = 0;
    return;
  }
  const int n = particles_.num_slots();
  if (static_cast<int>(queued_.extent(0)) < n) {
    queued_ = Kokkos::View<int*, MemorySpace>("oredem::breakage_queued", n);
    queue_ = Kokkos::View<int*, MemorySpace>("oredem::breakage_queue", n);
  }
  BreakageTrigger trigger{particles_.alive, particles_.material, particles_.mass, particles_.size, materials_,
                          broad_.particleFull(), pp_.history, pp_.touching, broad_.particleTriangles(), pw_.force,
                          pw_.history,
                          particles_.fracture_energy, particles_.event_peak, particles_.strain_energy,
                          particles_.in_event, particles_.broken, particles_.unbreakable_at_size, queued_,
                          settings_.breakage_min_size, particles_.id, settings_.breakage_seed,
                          other_laws_, pair_table_, walls_.triangle_wall(), wall_material_};
  Kokkos::parallel_for("oredem::breakage_trigger", Policy(0, n), trigger);
  int count = 0;
  auto queued = queued_;
  Kokkos::parallel_reduce(
      "oredem::breakage_count", Policy(0, n), KOKKOS_LAMBDA(const int i, int& c) { c += queued(i); }, count);
  ++host_syncs_;
  if (count > 0) Kokkos::parallel_scan("oredem::breakage_queue_fill", Policy(0, n), BreakageQueueFill{queued_, queue_});
  queue_size_ = count;
  breakage_events_ += count;
}

void Simulation::remove_particles(const std::vector<int>& slots) {
  particles_.remove(slots);
  if (lists_built_) build_lists(slots);  // patched (or rebuilt where the broad phase refuses a patch)
}

int Simulation::list_array_allocations() const {
  return pp_storage_.allocations() + pw_storage_.allocations() + pp_key_buffers_.allocations() +
         pw_key_buffers_.allocations() + pp_row_buffer_.allocations() + pw_row_buffer_.allocations() +
         horizon_buffer_.allocations() + path_buffer_.allocations() + pose_x_buffer_.allocations() +
         pose_q_buffer_.allocations() + radius_buffer_.allocations();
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

namespace detail {

// Host copies of the contacts of one list that carry history: the touching ones, and the
// separated ones whose narrow-phase axis (the warm start of the next step) is kept.
void contacts_with_history(const Kokkos::View<ContactKey*, MemorySpace>& keys, const PairArrays& pairs,
                       std::vector<ContactKey>& out_keys, std::vector<ContactHistory>& out_history) {
  auto k = Kokkos::create_mirror_view_and_copy(HostSpace(), keys);
  auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), pairs.history);
  out_keys.clear();
  out_history.clear();
  for (std::size_t p = 0; p < k.extent(0); ++p) {
    if (!(h(p).overlap > 0) && norm2(h(p).normal) == 0) continue;
    out_keys.push_back(k(p));
    out_history.push_back(h(p));
  }
}

// History of the pairs of a fresh list from keyed host data (binary search in sorted keys).
void assign_history(const std::vector<ContactKey>& keys, const std::vector<ContactHistory>& history,
                    const Kokkos::View<ContactKey*, MemorySpace>& pair_keys, const PairArrays& pairs) {
  std::vector<int> order(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto less = [](const ContactKey& x, const ContactKey& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); };
  std::sort(order.begin(), order.end(), [&](int x, int y) { return less(keys[x], keys[y]); });
  std::vector<ContactKey> sorted_keys(keys.size());
  std::vector<ContactHistory> sorted_history(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    sorted_keys[i] = keys[order[i]];
    sorted_history[i] = history[order[i]];
  }
  auto d_keys = upload_vector("oredem::restore_keys", sorted_keys);
  auto d_history = upload_vector("oredem::restore_history", sorted_history);
  const int n = static_cast<int>(sorted_keys.size());
  auto out = pairs.history;
  Kokkos::parallel_for(
      "oredem::restore_contact_history", Policy(0, static_cast<int>(pair_keys.extent(0))), KOKKOS_LAMBDA(const int p) {
        const ContactKey k = pair_keys(p);
        int lo = 0, hi = n;
        while (lo < hi) {
          const int mid = (lo + hi) / 2;
          const ContactKey m = d_keys(mid);
          if (m.a < k.a || (m.a == k.a && m.b < k.b))
            lo = mid + 1;
          else
            hi = mid;
        }
        out(p) = (lo < n && d_keys(lo) == k) ? d_history(lo) : ContactHistory{};
      });
}

}  // namespace detail

void Simulation::touching_contacts(bool walls, std::vector<ContactKey>& keys,
                                   std::vector<ContactHistory>& history) const {
  const PairArrays& pairs = walls ? pw_ : pp_;
  auto k = Kokkos::create_mirror_view_and_copy(HostSpace(), walls ? pw_keys_ : pp_keys_);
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

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.time = time_;
  s.timestep = dt_;
  s.skin = skin_;
  Kokkos::deep_copy(s.absorbed, absorbed_);
  s.steps = steps_;
  s.rebuilds = rebuilds_;
  detail::contacts_with_history(pp_keys_, pp_, s.pp_keys, s.pp_history);
  detail::contacts_with_history(pw_keys_, pw_, s.pw_keys, s.pw_history);
  for (int w = 0; w < walls_.num_walls(); ++w) s.wall_spins.push_back(walls_.spin_state(w));
  s.wall_reports = wall_reports();
  s.breakage_events = breakage_events_;
  s.breakage_log = breakage_log_;
  s.fines = fines_;
  if (fresh_pending_) {
    auto h = Kokkos::create_mirror_view_and_copy(HostSpace(), fresh_);
    for (int i = 0; i < static_cast<int>(h.extent(0)); ++i)
      if (h(i)) s.fresh_slots.push_back(i);
    if (!handover_budget_.empty()) {
      auto hp = Kokkos::create_mirror_view_and_copy(HostSpace(), handover_parent_);
      for (int i : s.fresh_slots) s.handover_parent.push_back(hp(i));
      s.handover_budget = handover_budget_;
    }
  }
  return s;
}

void Simulation::restore(const SimulationSnapshot& s) {
  if (!lists_built_) throw std::logic_error("Simulation::restore: call prepare() first");
  if (static_cast<int>(s.wall_spins.size()) != walls_.num_walls() ||
      static_cast<int>(s.wall_reports.size()) != walls_.num_walls())
    throw std::invalid_argument("restore: the checkpoint has " + std::to_string(s.wall_spins.size()) +
                                " walls, the case " + std::to_string(walls_.num_walls()));
  time_ = s.time;
  dt_ = s.timestep;
  skin_ = s.skin;
  Kokkos::deep_copy(absorbed_, s.absorbed);
  steps_ = s.steps;
  breakage_events_ = s.breakage_events;
  breakage_log_ = s.breakage_log;
  fines_ = s.fines;
  queue_size_ = 0;
  for (int w = 0; w < walls_.num_walls(); ++w)
    if (walls_.wall(w).motion.has_free_spin()) walls_.set_spin_state(w, s.wall_spins[w]);
  if (walls_.num_walls() > 0) {
    auto h = Kokkos::create_mirror_view(wall_reports_);
    for (int w = 0; w < walls_.num_walls(); ++w) h(w) = s.wall_reports[w];
    Kokkos::deep_copy(wall_reports_, h);
  }
  walls_.update(time_);
  broad_ = BroadPhase(skin_, broad_.capacity());
  lists_built_ = false;  // the build below keeps the checkpoint's skin
  build_lists();
  rebuilds_ = s.rebuilds;
  mark_fresh(s.fresh_slots);
  handover_budget_ = s.handover_budget;
  if (!handover_budget_.empty()) set_handover(s.fresh_slots, s.handover_parent);
  detail::assign_history(s.pp_keys, s.pp_history, pp_keys_, pp_);
  detail::assign_history(s.pw_keys, s.pw_history, pw_keys_, pw_);
  pp_.mark_touching_from_history();
}

std::vector<int> sharp_edge_flags(const std::vector<Triangle>& triangles, double cos_flat) {
  // Edges matched by their end points (exact coordinates: meshes share vertices).
  auto key = [](const Vec3& a, const Vec3& b) {
    std::array<double, 6> k{a.x, a.y, a.z, b.x, b.y, b.z};
    std::array<double, 6> r{b.x, b.y, b.z, a.x, a.y, a.z};
    return std::min(k, r);
  };
  std::map<std::array<double, 6>, std::vector<std::pair<int, int>>> edges;
  const int nt = static_cast<int>(triangles.size());
  auto vertex = [&](int t, int e) { return e == 0 ? triangles[t].a : e == 1 ? triangles[t].b : triangles[t].c; };
  for (int t = 0; t < nt; ++t)
    for (int e = 0; e < 3; ++e) edges[key(vertex(t, e), vertex(t, (e + 1) % 3))].push_back({t, e});
  std::vector<int> flags(nt, 0);
  for (const auto& [k, uses] : edges) {
    for (const auto& [t, e] : uses) {
      bool sharp = uses.size() < 2;  // a boundary edge
      for (const auto& [u, f] : uses) {
        if (u == t) continue;
        const Vec3 opposite = vertex(u, (f + 2) % 3);
        const bool flat = dot(triangles[t].normal, triangles[u].normal) >= cos_flat;
        // Convex when the neighbour bends away behind this triangle's plane.
        const bool convex = dot(triangles[t].normal, opposite - triangles[t].a) < 0;
        if (!flat && convex) sharp = true;
      }
      if (sharp) flags[t] |= 1 << e;
    }
  }
  return flags;
}

}  // namespace oredem

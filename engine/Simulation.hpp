#pragma once
/// \file
/// \brief The host engine of a DEM run (shared/design/ARCHITECTURE.md): what a run holds, and
/// its step as a list of named stages (Simulation::step, engine/Simulation.cpp), each in a file of
/// its name under engine/stages/: lists, contact_forces, breakage_trigger, integrate, walls,
/// clock, breakage, sinks (outlets, sensors, the domain) and sources (inlets). The stages launch the device kernels of kernels/; device data stays on the
/// device, and the host reads scalars only at the lists' checks, the breakage queue's count and
/// output.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/Material.hpp"
#include "core/FragmentInheritance.hpp"
#include "core/ParticleStore.hpp"
#include "core/ShapeStore.hpp"
#include "core/WallStore.hpp"
#include "core/Types.hpp"
#include "engine/Feed.hpp"
#include "kernels/ContactForces.hpp"
#include "kernels/ContactHistory.hpp"
#include "kernels/ContactStore.hpp"
#include "kernels/GrowingBuffer.hpp"
#include "kernels/NeighborList.hpp"

namespace oredem {

/// \brief Settings of a run that are not particles, shapes or walls.
struct SimulationSettings {
  Vec3 gravity{0, 0, -9.81};  ///< m/s2
  double timestep = 0;        ///< s; 0: from the Loading N-Steps rule
  int loading_steps = 15;     ///< N_load of the timestep rule
  /// Verlet skin, m; 0: 0.2 x the smallest particle size present, taken again at each full
  /// build of the lists (so it follows the fragments of a breakage run down).
  double skin = 0;
  /// Seed of the fracture energies drawn at insertion: particle id k gets
  /// E = fracture_energy_quantile(tavares, counter_uniform(breakage_seed, k), size).
  std::uint64_t breakage_seed = 0;
  /// Minimum global size x_min (sieve size, m): particles smaller than this never break nor take
  /// damage, and tessellation cells smaller than this leave the DEM as tracked fines.
  double breakage_min_size = 0;
  /// true: particles that break are cut into fragments at the end of the step (breakage/CutParent.hpp)
  /// and the fragments replace them; false: they stay, flagged `broken` (trigger only).
  bool replace_broken = true;
  /// true: every step computes each particle's specific strain energy E_cs (ParticleStore::
  /// strain_energy) even when no particle's material can break; false: the trigger kernel runs
  /// only while some particle has a breakable (Tavares) material, and strain_energy is not
  /// updated otherwise.
  bool strain_energy_always = false;
  /// true: a polyhedron pair found apart along its last separating axis is not tested again
  /// while its bodies' motion since cannot have closed the gap (kernels/SeparationBound.hpp;
  /// the same result); false: every pair whose bounding spheres overlap goes through the narrow
  /// phase on every step.
  bool separation_bounds = true;
  /// What a fragment takes over from its parent (core/FragmentInheritance.hpp): none (the spec's
  /// rule, the default), damage (its draw times the parent's surviving fraction) or
  /// stored_energy (the parent's E_cs above its fracture energy handed to the fragments'
  /// contacts with the parent's neighbours). A study switch: cases/verification/studies/BELOW_E50.md.
  FragmentInheritance fragment_inheritance = FragmentInheritance::none;
};

/// \brief A tessellation cell below the minimum global size: it leaves the DEM as tracked fines
/// (spec section 3), and every size distribution includes it.
struct FinesRecord {
  double mass = 0;           ///< kg
  double size = 0;           ///< square-hole sieve size, m
  int material = 0, group = 0;
  std::int64_t origin = -1;  ///< id of the original particle it descends from
  std::int64_t parent = -1;  ///< id of the particle it was cut from
  double time = 0;           ///< s
  Vec3 velocity;             ///< of its centroid when it left, m/s (the parent's velocity field there)
  /// Kinetic energy it took out of the DEM, J: 1/2 m |velocity|^2 plus its spin (the parent's
  /// angular velocity) about its own centroid, so that fragments plus fines carry the parent's
  /// kinetic energy.
  double kinetic_energy = 0;
  double potential_energy = 0;  ///< -m g . x of its centroid when it left, J
};

/// \brief A cell of a broken parent leaving as tracked fines: its mass (rho \p volume), the
/// parent's velocity field at its centroid, its kinetic energy (that motion plus its spin at the
/// parent's angular velocity about its own centroid, from the cell's inertia) and its potential
/// energy -m g . x. The parent: centre of mass \p x, velocity \p v, angular velocity \p w (world),
/// orientation \p q; the cell: \p volume, \p centroid and \p unit_inertia (about its centroid,
/// unit density, row-major) in the parent's body frame. Size, material and identities are left to
/// the caller. (A plain array: this header is compiled for the device, Eigen is kept out of it.)
FinesRecord fines_leaving(double volume, const Vec3& centroid, const std::array<double, 9>& unit_inertia, double rho,
                          const Vec3& x, const Vec3& v, const Vec3& w, const Quat& q, const Vec3& gravity);

/// \brief One particle queued for breakage and what became of it.
struct BreakageRecord {
  double time = 0;                          ///< s
  std::int64_t parent = -1, origin = -1;    ///< ids of the particle and of its original
  int material = 0, group = 0;
  double size = 0, mass = 0;                ///< of the parent: sieve size m, kg
  double strain_energy = 0;                 ///< E_cs on the step it broke, J/kg
  int fragments = 0, fines = 0;             ///< particles and fines cells it became
  bool cut = false;                         ///< false: it could not be cut (kept, marked unbreakable at its size)
};

/// \brief Energies of the system (J), summed on the device.
struct EnergyReport {
  double translational = 0, rotational = 0, potential = 0;  ///< potential: -m g . x
  double absorbed = 0;    ///< work absorbed by all contacts since the start (dissipated + stored), J
  double wall_work = 0;   ///< work done by all walls on the particles since the start, J
  double particle_mass = 0;  ///< mass of the particles in the run, kg (tracked fines not included)
  /// Kinetic plus potential energy the tracked fines took out of the DEM when they left, J: the
  /// balance is wall_work = (kinetic + potential + fines) - (their initial values) + absorbed.
  double fines = 0;
};

/// \brief What one wall felt on the last step.
struct WallReport {
  Vec3 force;                ///< force of the particles on the wall, N
  Vec3 torque;               ///< its torque about the world origin, N m
  double spin_torque = 0;    ///< torque about the wall's free-spin axis, N m (0 without free spin)
  double power = 0;          ///< power the wall delivers to the particles, W (sum of F . v_wall)
  double work = 0;           ///< that power integrated since the start, J
};

/// \brief The simulation's own state beyond particles, shapes and wall geometry, as host data
/// for a checkpoint: with it, a restarted run continues bit-identically.
struct SimulationSnapshot {
  double time = 0, timestep = 0, skin = 0, absorbed = 0;
  std::int64_t steps = 0;
  int rebuilds = 0;
  std::vector<ContactKey> pp_keys, pw_keys;  ///< the touching contacts, keyed by identity
  std::vector<ContactHistory> pp_history, pw_history;
  std::vector<FreeSpin> wall_spins;      ///< per wall (the initial state for walls without free spin)
  std::vector<WallReport> wall_reports;  ///< per wall, with the work done so far
  std::int64_t breakage_events = 0;      ///< particles queued for breakage since the start
  std::vector<BreakageRecord> breakage_log;
  std::vector<FinesRecord> fines;
  std::vector<int> fresh_slots;  ///< fragments created on the last step whose contacts have not started yet
  /// fragment_inheritance stored_energy: per entry of fresh_slots, the index of its parent among
  /// the handed-over budgets (-1: none), and per parent the energy to hand over, J.
  std::vector<int> handover_parent;
  std::vector<double> handover_budget;
  /// Feed and discharge: per inlet its progress, its feed stream's and its placement's generator
  /// states, and its shape entries (triples: prototype, size bin, shape store id); the records
  /// of what left; the masses fed, discharged and lost per material (kg) and the initial mass.
  std::vector<InletProgress> inlet_progress;
  std::vector<std::string> inlet_streams, inlet_placements;
  std::vector<std::vector<std::int64_t>> inlet_shapes;
  std::vector<DischargeRecord> discharges;
  std::vector<CrossingRecord> crossings;
  std::vector<double> initial_mass, fed_mass, discharged_mass, lost_mass;
  std::vector<double> domain;  ///< lo then hi (6 values), empty without a domain
};

/// \brief A particle to add, placed by the centroid and body orientation of a stored shape;
/// mass, inertia and size follow from the shape and the material's density.
struct ParticleSpec {
  int shape = 0, material = 0;
  Vec3 position;     ///< centroid, m
  Quat orientation;  ///< body frame (the shape store's principal frame) to world
  Vec3 velocity, angular_velocity;
  int group = 0;  ///< the original particle's class (case particle group)
};

/// \brief A DEM run: particles, shapes, materials, walls, the step loop.
class Simulation {
 public:
  Simulation(MaterialLibrary materials, SimulationSettings settings);

  ShapeStore& shapes() { return shapes_; }
  const ShapeStore& shapes() const { return shapes_; }
  ParticleStore& particles() { return particles_; }
  const ParticleStore& particles() const { return particles_; }
  const MaterialLibrary& materials() const { return library_; }

  /// \brief Adds particles of stored shapes (one batch); returns their slots.
  std::vector<int> add_particles(const std::vector<ParticleSpec>& specs);

  /// \brief Adds a wall (mesh, motion, material, on/off times); returns its index.
  int add_wall(Wall wall);
  /// \brief Adds a fixed wall made of world triangles, of material \p material; returns its index.
  int add_fixed_wall(const std::vector<Triangle>& triangles, int material);
  WallStore& walls() { return walls_; }
  const WallStore& walls() const { return walls_; }
  /// \brief Force, torque, power and work of every wall on the last step (small host copy).
  std::vector<WallReport> wall_reports() const;

  /// \brief Uploads shapes, materials and walls, sets the timestep and builds the lists. Call
  /// after adding particles and walls, and again after adding more.
  void prepare();

  /// \brief Advances \p n steps.
  void step(int n = 1);

  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  double timestep() const { return dt_; }
  double skin() const { return skin_; }
  /// \brief Number of neighbour-list builds so far.
  int rebuilds() const { return rebuilds_; }
  /// \brief Blocking reads of device results by the host made by step() since the start of this
  /// process (on a GPU each waits for the device to drain): the lists' check, the breakage
  /// queue's count, the breakage host work. Energies and work stay on the device.
  std::int64_t host_syncs() const { return host_syncs_; }
  /// \brief Lists' checks in which the host found that the lists had been outrun (a particle or
  /// wall vertex beyond skin/2 from its reference) on a step before the check, and the steps run
  /// so; both 0 when the check interval's prediction held (see lists_outrun()).
  std::int64_t late_rebuilds() const { return late_rebuilds_; }
  std::int64_t late_rebuild_steps() const { return late_rebuild_steps_; }
  /// \brief Number of times the lists were patched (BroadPhase::patch) after a breakage instead
  /// of rebuilt, since the start of this process (not counted in rebuilds()).
  int list_patches() const { return patches_; }
  /// \brief Wall-clock seconds replace_broken() spent bringing the lists up to date (patch or
  /// build, pair rows, keys and history remap included), since the start of this process.
  double list_update_seconds() const { return list_update_seconds_; }
  /// \brief Allocations made so far by the grow-only storage of the per-pair and per-slot arrays
  /// of the lists (kernels/GrowingBuffer.hpp): a list update whose arrays fit makes none.
  int list_array_allocations() const;
  /// \brief The broad phase (its lists), for tests and benchmarks.
  const BroadPhase& broad_phase() const { return broad_; }
  /// \brief Per-pair arrays of the particle-particle pairs (the broad phase's half list) and of
  /// the particle-triangle pairs (its particle-triangle list), for tests.
  const PairArrays& particle_pair_arrays() const { return pp_contacts_.arrays(); }
  const PairArrays& wall_pair_arrays() const { return pw_contacts_.arrays(); }

  /// \brief The slots the particles that broke on the last step (E_cs >= E) had, ascending (host
  /// copy). With replace_broken they have been replaced by their fragments at the end of that step
  /// (the slots may now hold fragments: use breakage_log() for what broke); without it a broken
  /// particle stays in the run as it was, flagged `broken` so that it is never queued again.
  std::vector<int> breakage_queue() const;
  /// \brief Number of particles queued for breakage since the start.
  std::int64_t breakage_events() const { return breakage_events_; }
  /// \brief Every breakage so far, in order (host data).
  const std::vector<BreakageRecord>& breakage_log() const { return breakage_log_; }
  /// \brief The tracked fines so far, in order (host data).
  const std::vector<FinesRecord>& fines() const { return fines_; }
  /// \brief Removes the particles in \p slots (one batch) and patches them out of the lists
  /// (BroadPhase::patch; a full build where the broad phase refuses the patch).
  void remove_particles(const std::vector<int>& slots);
  /// \brief Total mass of the tracked fines so far, kg.
  double fines_mass() const;

  // Feed and discharge (engine/Feed.hpp; stages `sinks` and `sources`, engine/stages/). Add them
  // before prepare().
  /// \brief Adds an inlet; returns its index. Throws std::invalid_argument for a material, a
  /// prototype or a schedule that does not fit, or a particle that cannot fit the inlet.
  int add_inlet(Inlet inlet);
  /// \brief Adds an outlet (it removes and records every particle whose centre enters it);
  /// returns its index.
  int add_outlet(const std::string& name, const OutletGeometry& geometry);
  /// \brief Adds a sensor plane (it records every centre that crosses it); returns its index.
  int add_sensor(const std::string& name, const SensorGeometry& geometry);
  /// \brief A particle whose centre leaves \p box (or is not finite) is removed and recorded as
  /// lost. Without a domain nothing is lost.
  void set_domain(const DomainBox& box);
  bool has_domain() const { return has_domain_; }
  const DomainBox& domain() const { return domain_; }
  int num_inlets() const { return static_cast<int>(inlets_.size()); }
  const Inlet& inlet(int k) const { return inlets_[k].spec; }
  const InletProgress& inlet_progress(int k) const { return inlets_[k].progress; }
  /// \brief What inlet \p k owed at its last insertion and could not place: kg, or particles
  /// when it feeds by count. Below one particle unless it is blocked (choke feeding); carried to
  /// its next insertion.
  double inlet_deficit(int k) const;
  const std::vector<std::string>& outlet_names() const { return outlet_names_; }
  const std::vector<std::string>& sensor_names() const { return sensor_names_; }
  /// \brief Every particle that left through an outlet or was lost, in order.
  const std::vector<DischargeRecord>& discharges() const { return discharges_; }
  /// \brief Every crossing of a sensor, in order.
  const std::vector<CrossingRecord>& crossings() const { return crossings_; }
  /// \brief Number of particles lost so far.
  long long lost_count() const { return lost_count_; }
  /// \brief Warnings for the user since the last call (an inlet blocked, the first particle
  /// lost), each once; the run prints them.
  std::vector<std::string> take_warnings() { return std::exchange(warnings_, {}); }
  /// \brief The mass ledger now (copies the particles' masses to the host).
  MassBalance mass_balance() const;
  /// \brief Kinetic plus potential energy the tracked fines took with them, J.
  double fines_energy() const;
  /// \brief Wall-clock seconds the host spent replacing broken particles (queue transfer, cutting,
  /// reinsertion, list rebuild), since the start of this process.
  double breakage_host_seconds() const { return breakage_host_seconds_; }

  /// \brief Candidate pairs (bounding spheres overlapping, no contact on the last step) that the
  /// next force pass will skip as still apart along the axis that separated them
  /// (kernels/SeparationBound.hpp); 0 without separation_bounds or polyhedra.
  std::int64_t pairs_kept_apart() const;

  /// \brief Energies, summed on the device.
  EnergyReport energies() const;

  /// \brief Host copies of the contacts that carry a force or an overlap after the last step, keyed
  /// by identity (ContactKey: the particles' ids; a wall contact: particle id, triangle), with
  /// their histories: particle-particle (\p walls false) or particle-wall contacts. For diagnostics
  /// (the drop weight's energy ledger, cases/verification/driver/LedgerTracker.hpp): it copies the list's whole pair
  /// arrays to the host (no copy on a host backend), not a thing for every step of a production run.
  void touching_contacts(bool walls, std::vector<ContactKey>& keys, std::vector<ContactHistory>& history) const;

  /// \brief The state a checkpoint needs besides particles, shapes and walls (host copies).
  SimulationSnapshot snapshot() const;
  /// \brief Continues from a snapshot: call after the particles, shapes and walls of the
  /// checkpoint are in place and after prepare(); keeps the snapshot's timestep and skin.
  void restore(const SimulationSnapshot& snapshot);
  /// \brief The timestep the Loading N-Steps rule gives for the particles and walls present.
  double rule_timestep() const;
  /// \brief The skin rule: 0.2 x the smallest size of the particles present (the current skin
  /// when there is none).
  double rule_skin() const;

  // Stages of a step (in step()'s order: update_lists, compute_forces, trigger_breakage,
  // integrate, update_walls, advance_clock, break_particles, discharge_particles,
  // feed_particles) and their parts, public because nvcc refuses device lambdas in private
  // members.
  void upload_tables();
  /// \brief Stage `lists`: a build when lists_outrun().
  void update_lists();
  /// \brief Stage `walls`: account_energy(), then the free-spinning walls turned by their torque.
  void update_walls();
  /// \brief Stage `clock`: the time and step count advanced, the walls moved to the new time.
  void advance_clock();
  /// \brief Stage `breakage`: replace_broken() on a step where particles broke (with replace_broken).
  void break_particles();
  /// \brief Stage `sinks`: the particles whose centres entered an outlet or left the domain are
  /// recorded and removed, the sensors' crossings recorded (every step with outlets or sensors,
  /// every kMaxCheckInterval steps with a domain alone).
  void discharge_particles();
  /// \brief Stage `sources`: each inlet due inserts what it owes, where it finds room.
  void feed_particles();
  /// \brief Inserts what inlet \p k owes at the current time; returns the slots filled.
  std::vector<int> feed_inlet(int k);
  /// \brief The live particles whose bounding spheres reach the box [lo, hi] (centres and
  /// bounding radii, host copies), and the active walls' triangles that do.
  void obstacles_near(const Vec3& lo, const Vec3& hi, std::vector<Vec3>& centres,
                      std::vector<double>& radii, std::vector<Triangle>& triangles) const;
  /// \brief Brings the neighbour lists and the per-pair data up to date: a full build, or, when
  /// \p changed lists the slots removed or inserted since the lists were made and the broad phase
  /// allows it, those slots patched in (BroadPhase::patch). The contact history is carried over
  /// either way.
  void build_lists(const std::vector<int>& changed = {});
  /// \brief build_lists' patch: the slots \p changed patched into the lists in O(their entries)
  /// (pairs that last keep their slots and per-pair data; the freed and new slots cleared, the new
  /// ones keyed). False where the broad phase refuses (then build).
  bool patch_lists(const std::vector<int>& changed);
  /// \brief Whether the lists must be rebuilt before this step's forces. The displacement test
  /// runs on the device every step, into a guard (the largest squared displacement since the
  /// build, and the first step it passed (skin/2)^2); the host reads the guard only every k steps,
  /// k = the steps the fastest particle or wall vertex (at twice its speed at the check) needs to
  /// use up what is left of skin/2, at most kMaxCheckInterval. Where the lists would have been
  /// rebuilt on a step between two checks, the next check says so (late_rebuilds()) and rebuilds.
  bool lists_outrun();
  static constexpr int kMaxCheckInterval = 32;
  /// \brief After a build: the guard cleared, and the next step checks.
  void reset_list_guard();
  void compute_forces();
  /// \brief Adds to each particle's path its motion bound since the last force pass
  /// (kernels/SeparationBound.hpp) and keeps its pose now for the next; nothing without
  /// separation horizons. Called by compute_forces().
  void bound_motion();
  /// \brief The separation bounds' particle paths and poses (empty without them).
  ParticlePaths particle_paths() const;
  /// \brief Stressing events, damage and the breakage queue from the E_cs compute_forces() wrote
  /// (kernels/BreakageTrigger.hpp).
  void trigger_breakage();
  /// \brief Whether the step needs each particle's E_cs: some particle can break, or
  /// strain_energy_always.
  bool strain_energy_wanted() const { return breakable_present_ || settings_.strain_energy_always; }
  void account_energy();
  void integrate();
  /// \brief Cuts the particles queued on this step into fragments (breakage/CutParent.hpp) and
  /// replaces them in one batch: fragments keep the parent's velocity field, spin, material,
  /// original and class; their contacts start from zero force at the current overlap.
  void replace_broken();
  /// \brief Flags \p slots as fresh fragments for the next force pass.
  void mark_fresh(const std::vector<int>& slots);
  /// \brief fragment_inheritance stored_energy: fresh fragment \p slots[k] hands over for the
  /// parent entry \p parent[k] of the budgets (-1: none).
  void set_handover(const std::vector<int>& slots, const std::vector<int>& parent);
  /// \brief fragment_inheritance stored_energy: after the first force pass of fresh fragments
  /// (their contacts at zero normal force), sets the normal force of each contact of a fragment
  /// with a particle that is not fresh, or with a wall, to lambda K_c s, lambda per parent such that
  /// the fragments' own springs store the parent's budget (at most lambda = 1). Called by
  /// compute_forces() before the per-particle sums.
  void hand_over_stored_energy();
  /// \brief The energy handed over by the last hand_over_stored_energy(), J (the sum over the
  /// parents of lambda^2 W), and the budgets it had to hand over, J.
  double handed_over_energy() const { return handed_over_; }
  double handover_budget_total() const { return handover_budget_total_; }

 private:
  MaterialLibrary library_;
  SimulationSettings settings_;
  ShapeStore shapes_;
  ParticleStore particles_;

  Kokkos::View<MaterialProperties*, MemorySpace> materials_;
  Kokkos::View<MaterialPairProperties**, MemorySpace> pair_table_;

  WallStore walls_;
  std::vector<int> host_sharp_edges_;
  Kokkos::View<int*, MemorySpace> sharp_edges_, wall_material_, wall_triangle_begin_;
  Kokkos::View<WallReport*, MemorySpace> wall_reports_;
  Kokkos::View<double*, MemorySpace> spin_torque_;

  Kokkos::View<double*, MemorySpace> radius_;  ///< bounding radius per slot (-1: dead)
  BroadPhase broad_{0.0};
  bool lists_built_ = false;
  // The per-pair data of the two lists (kernels/ContactStore.hpp).
  ContactStore pp_contacts_{true, "oredem::pp"}, pw_contacts_{false, "oredem::pw"};
  // Grow-only storage of the per-slot arrays below (build_lists takes their first entries).
  GrowingBuffer<std::int64_t> path_buffer_;
  GrowingBuffer<Vec3> pose_x_buffer_;
  GrowingBuffer<Quat> pose_q_buffer_;
  GrowingBuffer<double> radius_buffer_;
  /// Separation bounds (kernels/SeparationBound.hpp; the pairs' horizons are in pp_contacts_): per
  /// slot the path since the last list build and the pose at the last force pass (or list
  /// update). Empty when separation_bounds is off or no shape is a polyhedron.
  Kokkos::View<std::int64_t*, MemorySpace> path_;
  Kokkos::View<Vec3*, MemorySpace> pose_x_;
  Kokkos::View<Quat*, MemorySpace> pose_q_;

  Kokkos::View<int*, MemorySpace> queued_, queue_;  ///< per slot: broke this step; the slots that did
  int queue_size_ = 0;
  std::int64_t breakage_events_ = 0;
  std::vector<BreakageRecord> breakage_log_;
  std::vector<FinesRecord> fines_;
  double breakage_host_seconds_ = 0;
  /// Per slot: 1 for a particle inserted by replace_broken() whose contacts have not been seen
  /// yet (the next force pass starts them at zero force at the current overlap).
  Kokkos::View<int*, MemorySpace> fresh_;
  std::vector<int> fresh_slots_;  ///< the slots fresh_ marks (mark_fresh), cleared with it
  bool fresh_pending_ = false;
  /// fragment_inheritance stored_energy, while fresh_pending_: per slot the index of its parent in
  /// handover_budget_ (-1: none), and per parent the energy (E_cs - E) m to hand over, J.
  Kokkos::View<int*, MemorySpace> handover_parent_;
  std::vector<double> handover_budget_;
  double handed_over_ = 0, handover_budget_total_ = 0;
  std::set<int> particle_materials_;  ///< materials of the particles present at prepare()
  bool breakable_present_ = false;     ///< some particle (at prepare or added since) has a Tavares material
  bool other_laws_ = false;            ///< some material pair in use has a law other than hysteretic_linear
  double timestep_for(const std::map<std::pair<int, double>, double>& lightest, const std::set<int>& particle_materials) const;

  /// Device scalars of the step: contact work absorbed since the start (J), and this step's
  /// contact work on the particles and wall work (J), so that no step reads them back.
  Kokkos::View<double, MemorySpace> absorbed_{"oredem::absorbed_energy"}, particle_work_{"oredem::particle_work"},
      wall_work_{"oredem::wall_work"};
  /// The lists' guard (lists_outrun): [0] largest squared displacement since the build, [2] the
  /// check's speed bound squared, [3] the first step the guard passed (skin/2)^2 (-1: not yet);
  /// one copy to the host per check. Beside it the reductions' own results.
  Kokkos::View<double*, MemorySpace> guard_{"oredem::list_guard", 4};
  Kokkos::View<double, MemorySpace> guard_moved_{"oredem::list_guard_moved"}, guard_speed2_{"oredem::list_guard_speed"};
  Kokkos::View<double*, HostSpace> guard_host_{"oredem::list_guard_host", 4};
  std::int64_t next_check_ = 0;
  int check_interval_ = 1;
  std::int64_t host_syncs_ = 0, late_rebuilds_ = 0, late_rebuild_steps_ = 0;
  double dt_ = 0, skin_ = 0, time_ = 0;
  std::int64_t steps_ = 0;
  int rebuilds_ = 0;
  int patches_ = 0;
  double list_update_seconds_ = 0;

  /// An inlet at run time: its description, its stream of feed particles, the generator of its
  /// placements and velocities, its progress, and per prototype the unit-size body (principal
  /// frame, sieve size 1) that each particle's shape is scaled from.
  struct InletState {
    Inlet spec;
    FeedStream stream;
    std::mt19937_64 placement;
    InletProgress progress;
    std::vector<FeedUnitShape> units;  ///< per prototype
    double largest_radius = 0;  ///< bounding radius of its largest particle, m
    std::map<std::pair<int, long long>, int> shapes;  ///< (prototype, size bin) -> shape store id
  };
  std::vector<InletState> inlets_;
  std::vector<std::string> outlet_names_, sensor_names_;
  std::vector<OutletGeometry> outlets_host_;
  std::vector<SensorGeometry> sensors_host_;
  Kokkos::View<OutletGeometry*, MemorySpace> outlets_;
  Kokkos::View<SensorGeometry*, MemorySpace> sensors_;
  bool has_domain_ = false;
  DomainBox domain_;
  Kokkos::View<int*, MemorySpace> exit_code_, sink_crossed_;  ///< per slot: what the sinks found (kernels/Sinks.hpp)
  std::vector<std::string> warnings_;  ///< not yet taken by take_warnings()
  double integrated_dt_ = 0;           ///< the step the last integrate() took, s
  std::vector<DischargeRecord> discharges_;
  std::vector<CrossingRecord> crossings_;
  long long lost_count_ = 0;
  bool initial_mass_set_ = false;
  std::vector<double> initial_mass_, fed_mass_, discharged_mass_, lost_mass_;  ///< per material, kg
  /// The shape entry of inlet \p k's prototype \p prototype at size bin \p bin (made on first use).
  int inlet_shape(int k, int prototype, long long bin);
  /// The smallest particle each inlet can feed, per (material, size): for the timestep rule.
  void add_inlet_lightest(std::map<std::pair<int, double>, double>& lightest, std::set<int>& materials) const;
  /// add_particles without the ledger (inlets count what they feed themselves).
  std::vector<int> insert_specs(const std::vector<ParticleSpec>& specs);
  /// At prepare(): the outlets and sensors on the device, each inlet's insertion interval.
  void prepare_feed();
  /// restore()'s part for feed and discharge.
  void restore_feed(const SimulationSnapshot& s);
  /// The initial mass of the ledger: what is in the run at its first step.
  void set_initial_mass();
  /// The smallest sieve size any inlet can feed (+inf without inlets).
  double inlet_smallest_size() const;
};

}  // namespace oredem

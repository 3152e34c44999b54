// The verification runs (Verification.hpp): single impacts, drop weight tests and repeated
// impacts in the DEM, compared with the analytical Tavares model.
#include "cases/verification/driver/Verification.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Kokkos_Core.hpp>

#include "breakage/Population.hpp"
#include "breakage/Progeny.hpp"
#include "cases/scene/ParticleDraws.hpp"
#include "cases/verification/driver/LedgerTracker.hpp"
#include "cases/verification/driver/VerificationOutput.hpp"
#include "core/ConvexPolyhedron.hpp"
#include "core/RestingPose.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "core/WallMotion.hpp"
#include "io/Plot.hpp"
#include "kernels/RigidBody.hpp"
#include "engine/Simulation.hpp"

namespace oredem::verification {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kPrismSides = 24;
constexpr double kGuidedInertiaFactor = 1e12;  ///< a guided drop weight's moments of inertia over its own
constexpr double kSpentEnergyFraction = 0.05;  ///< fragmentation: a weight with less energy left is done

/// Lowest and highest z of a body-frame polyhedron turned by \p q, about its centroid.
void z_extent(const ConvexPolyhedron& body, const Quat& q, double& lo, double& hi) {
  lo = 1e300;
  hi = -1e300;
  for (const Vec3& v : body.vertices) {
    const double z = rotate(q, v).z;
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
}

/// A regular prism of \p sides about the z axis, radius \p r (circumscribed), height \p h, centred.
ConvexPolyhedron make_prism(double r, double h, int sides) {
  std::vector<Vec3> pts;
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    pts.push_back(Vec3{r * std::cos(a), r * std::sin(a), -0.5 * h});
    pts.push_back(Vec3{r * std::cos(a), r * std::sin(a), 0.5 * h});
  }
  return convex_hull(pts);
}

/// Host copies of the particle fields the drivers look at.
struct HostParticles {
  Kokkos::View<double*, Kokkos::HostSpace> strain_energy, event_peak, size, mass;
  Kokkos::View<int*, Kokkos::HostSpace> in_event, broken, alive, material;
  Kokkos::View<std::int64_t*, Kokkos::HostSpace> id, origin;
  Kokkos::View<Vec3*, Kokkos::HostSpace> velocity;
  void fetch(const ParticleStore& p, bool all) {
    strain_energy = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.strain_energy);
    event_peak = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.event_peak);
    in_event = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.in_event);
    broken = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.broken);
    alive = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.alive);
    id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.id);
    velocity = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.velocity);
    if (all) {
      size = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.size);
      mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.mass);
      material = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.material);
      origin = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.origin);
    }
  }
};

/// One original particle and where its first contact stands.
struct Original {
  int slot = 0;
  std::int64_t id = 0;
  int energy = 0;  ///< index into VerificationCase::energies
  double size = 0, mass = 0;
  int shape = 0;
  Vec3 site;  ///< lattice site (x, y)
  int weight_slot = -1;  ///< drop weight
  double fracture_energy = 0;  ///< at the start, J/kg
  double peak = 0;             ///< largest E_cs of its first event (of the last drop), J/kg
  /// Single impact: the share of E a rigid particle stores in its own spring (rigid_impact_share)
  /// in its orientation; NaN otherwise.
  double rigid_share = std::nan("");
  bool touched = false, done = false, broken = false;
  bool gone = false;  ///< removed from the run (repeated impacts)
  // fragmentation: the progeny sieved when its station finished
  bool harvested = false;
  double progeny_mass = 0, progeny_passing[3] = {0, 0, 0};  ///< kg; passing d/10, d/4, d/2
  DropWeightLedger ledger;  ///< drop_weight: where its weight's energy went
  /// Broken, and it has progeny to sieve (not a parent the fragmenter could not cut).
  bool sieved() const { return broken && progeny_mass > 0; }
};
static_assert(std::is_trivially_copyable<Original>::value, "a run's record stores its originals byte for byte");

/// What a fragmentation run leaves for --resume (DIR/runs/run_<k>.bin, beside its originals'
/// records and the ids of those it cut).
struct RunRecord {
  std::uint64_t magic = 0x6f726564656d5231ull;  // "oredemR1"
  std::int64_t run = 0, runs = 0, members = 0, first_member = 0, next_id = 0, steps = 0, breakage_events = 0, cut = 0;
  double simulated_time = 0, timestep_first = 0, timestep_last = 0, breakage_host_seconds = 0, wall_seconds = 0;
};

class Driver {
 public:
  Driver(const VerificationCase& c, const VerificationOptions& o, std::string dir)
      : c_(c), o_(o), rng_(c.seed), dir_(std::move(dir)) {}

  VerificationResult run();

 private:
  SimulationSettings settings() const;
  void build_scene(Simulation& sim);
  /// Steps until every original not yet done has finished its first stressing event (or the
  /// step limit); updates touched/done/broken.
  void run_first_contacts(Simulation& sim, const char* what);
  /// Drop weight fragmentation: steps until every weight has been stopped by its particle.
  void run_until_weights_stop(Simulation& sim, int poll_steps, bool harvest);
  /// Drop weight, `weight: guided`: takes the weights' sideways velocity off (the guide's rails).
  void guide_weights(Simulation& sim, HostParticles& h) const;
  void harvest_stations(Simulation& sim, const HostParticles& h, const std::vector<int>& stations);
  void update_states(Simulation& sim, HostParticles& h);
  void probability_rows(VerificationResult& r) const;
  void fragmentation_rows(VerificationResult& r) const;
  void repeated_impacts(Simulation& sim, VerificationResult& r);
  void place_for_drop(Simulation& sim);
  double impact_speed(const Original& p) const;
  double time_limit() const;
  void progress(const Simulation& sim, const std::string& what, bool force = false);

  const VerificationCase& c_;
  const VerificationOptions& o_;
  std::mt19937_64 rng_;
  std::string dir_;  ///< the case's output folder
  std::string run_record_path(std::size_t k) const {
    return (fs::path(dir_) / "runs" / ("run_" + std::to_string(k) + ".bin")).string();
  }
  /// Writes run \p k's record (its originals as they ended, the originals it cut, its totals).
  void save_run(std::size_t k, const RunRecord& totals) const;
  /// Reads run \p k's record into the originals, cut_ and \p totals; false when there is none.
  /// A record of another case or set of runs is an error.
  bool load_run(std::size_t k, RunRecord& totals);
  std::vector<Original> originals_;
  /// The originals of the simulation being run (indices into originals_, ascending): all of them,
  /// except for fragmentation, which runs one simulation per energy (see run()).
  std::vector<int> members_;
  std::string run_label_;  ///< which of several runs this is, for the progress lines
  std::set<std::int64_t> cut_;  ///< originals cut at least once (fragmentation), over all runs
  double kept_seconds_ = 0;      ///< wall time of the runs kept by --resume, as they recorded it
  std::vector<ConvexPolyhedron> body_;  ///< per shape id (empty for the weight)
  std::vector<Quat> orientation_;       ///< per original, as drawn (drop weight: resting)
  double weight_mass_ = 0;
  double contact_time_ = 0;  ///< an upper estimate of one contact's duration, s
  double max_approach_time_ = 0;
  Clock::time_point start_ = Clock::now(), last_report_ = Clock::now();
  Clock::time_point run_start_ = Clock::now();  ///< of the simulation being run
};

SimulationSettings Driver::settings() const {
  SimulationSettings s;
  const bool drop_weight = c_.type == VerificationType::drop_weight || c_.type == VerificationType::drop_weight_fragmentation;
  s.gravity = drop_weight ? Vec3{0, 0, -kGravity} : Vec3{0, 0, 0};
  s.timestep = 0;
  s.loading_steps = c_.loading_steps;
  s.breakage_seed = c_.seed;
  s.breakage_min_size = c_.min_size;
  s.replace_broken = c_.replace_broken;
  s.fragment_inheritance = c_.fragment_inheritance;
  return s;
}

double Driver::impact_speed(const Original& p) const {
  const double e = c_.energies[p.energy];
  if (c_.type == VerificationType::single_impact || c_.type == VerificationType::repeated_impacts) return std::sqrt(2 * e);
  return std::sqrt(2 * e * p.mass / weight_mass_);  // E m_k = M g h = M v^2 / 2
}

void Driver::build_scene(Simulation& sim) {
  const bool drop_weight = c_.type == VerificationType::drop_weight || c_.type == VerificationType::drop_weight_fragmentation;
  const int n_energies = static_cast<int>(c_.energies.size());
  const int n = c_.particles_per_energy * n_energies;
  const MaterialProperties& ore = c_.materials.materials[c_.material].props;
  const MaterialProperties& steel = c_.materials.materials[c_.plate_material].props;

  // Size classes: one stored shape per class (the same shape ids in every run's simulation).
  const bool first_run = originals_.empty();
  const ConvexPolyhedron prototype = generate_particle_shape(c_.shape, c_.shape_seed);
  const scene::SizeClasses classes(c_.size_min, c_.size_max, n);
  std::vector<int> class_shape(classes.count());
  double r_max = 0;
  for (int k = 0; k < classes.count(); ++k) {
    ConvexPolyhedron p = prototype;
    scale_to_sieve_size(p, classes.size(k));
    class_shape[k] = sim.shapes().add(p);
    if (first_run) body_.push_back(sim.shapes().polyhedron(class_shape[k]));
    r_max = std::max(r_max, body_[class_shape[k]].bounding_radius());
  }

  // Originals (all of them, on the first run): size class, then orientation, drawn in order.
  if (first_run) {
    originals_.resize(n);
    orientation_.resize(n);
    double mass_sum = 0;
    for (int i = 0; i < n; ++i) {
      Original& p = originals_[i];
      p.energy = i / c_.particles_per_energy;
      p.shape = class_shape[classes.draw(rng_)];
      orientation_[i] = scene::random_rotation(rng_);
      // On the anvil: the stable face it tips onto from the drawn orientation (body frame: the
      // centre of mass is the origin).
      if (drop_weight && c_.resting) orientation_[i] = resting_pose(body_[p.shape], Vec3{}, orientation_[i]).orientation;
      const double volume = sim.shapes().frame_change(p.shape).volume;
      p.mass = ore.density * volume;
      mass_sum += p.mass;
    }
    weight_mass_ = c_.weight_mass_ratio * mass_sum / n;
  }
  const std::vector<Quat>& orientation = orientation_;

  // The weight of a drop weight test.
  int weight_shape = -1;
  double weight_radius = 0, weight_height = 0;
  if (drop_weight) {
    // Squat (height about its diameter) so that neighbouring weights stay far apart, and wide
    // enough to cover the particle.
    const double area_factor = 0.5 * kPrismSides * std::sin(2 * M_PI / kPrismSides);  // area / r^2
    weight_radius = std::max(1.2 * r_max, std::cbrt(weight_mass_ / (2 * steel.density * area_factor)));
    weight_height = weight_mass_ / (steel.density * area_factor * weight_radius * weight_radius);
    weight_shape = sim.shapes().add(make_prism(weight_radius, weight_height, kPrismSides));
    if (first_run) body_.push_back(ConvexPolyhedron{});
  }

  // Lattice of this run's originals: far enough apart that neighbours never meet during their
  // first contact.
  const int m = static_cast<int>(members_.size());
  const double weight_bounding = std::hypot(weight_radius, 0.5 * weight_height);
  const double pitch = 2.2 * std::max(r_max, drop_weight ? weight_bounding : 0.0) + 2 * r_max;
  const int columns = static_cast<int>(std::ceil(std::sqrt(double(m)) - 1e-9));
  std::vector<ParticleSpec> specs;
  std::vector<ParticleSpec> weights;
  for (int site = 0; site < m; ++site) {
    const int i = members_[site];
    Original& p = originals_[i];
    p.site = Vec3{pitch * (site % columns), pitch * (site / columns), 0};
    double lo, hi;
    z_extent(body_[p.shape], orientation[i], lo, hi);
    p.size = sim.shapes().host_accessor().sieve_size(p.shape);
    ParticleSpec s;
    s.shape = p.shape;
    s.material = c_.material;
    s.orientation = orientation[i];
    s.group = p.energy;
    const double gap = c_.gap * p.size;
    if (drop_weight) {
      s.position = p.site + Vec3{0, 0, -lo};  // resting on the anvil (lowest vertex at z = 0)
      const double top = hi - lo;
      ParticleSpec w;
      w.shape = weight_shape;
      w.material = c_.plate_material;
      w.orientation = sim.shapes().frame_change(weight_shape).rotation;
      w.position = p.site + Vec3{0, 0, top + gap + 0.5 * weight_height} + sim.shapes().frame_change(weight_shape).centroid;
      const double v = impact_speed(p);
      const double v0 = std::sqrt(std::max(0.0, v * v - 2 * kGravity * gap));
      w.velocity = Vec3{0, 0, -v0};
      w.group = p.energy;
      weights.push_back(w);
      max_approach_time_ = std::max(max_approach_time_, gap / std::max(v, 1e-3));
    } else {
      s.position = p.site + Vec3{0, 0, gap - lo};
      const double v = impact_speed(p);
      s.velocity = Vec3{0, 0, -v};
      max_approach_time_ = std::max(max_approach_time_, gap / v);
    }
    specs.push_back(s);
  }
  const std::vector<int> slots = sim.add_particles(specs);
  for (int site = 0; site < m; ++site) originals_[members_[site]].slot = slots[site];
  if (drop_weight) {
    const std::vector<int> ws = sim.add_particles(weights);
    for (int site = 0; site < m; ++site) originals_[members_[site]].weight_slot = ws[site];
    if (c_.weight_guided) {
      // A tester's guide keeps its weight from turning: moments of inertia 1e12 times the
      // prism's (it turns 1e-12 as far as a free one, its spin holds 1e-12 of the energy).
      // Sideways the rails hold it: guide_weights.
      auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().inertia);
      for (const int slot : ws) inertia(slot) = kGuidedInertiaFactor * inertia(slot);
      Kokkos::deep_copy(sim.particles().inertia, inertia);
    }
  }
  {
    auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().id);
    auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().mass);
    auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().inertia);
    for (int i : members_) {
      Original& p = originals_[i];
      p.id = id(p.slot);
      p.mass = mass(p.slot);
      if (c_.type == VerificationType::single_impact)
        p.rigid_share = rigid_impact_share(body_[p.shape], orientation[i], p.mass, inertia(p.slot), ore.young_modulus,
                                           steel.young_modulus);
    }
  }

  // The plate (anvil), covering the lattice with a margin.
  const int rows = (m + columns - 1) / columns;
  Wall plate;
  plate.name = drop_weight ? "anvil" : "plate";
  const Vec3 centre{0.5 * pitch * (columns - 1), 0.5 * pitch * (rows - 1), 0};
  plate.mesh = make_plane(centre, Vec3{0, 0, 1}, 0.5 * pitch * columns + pitch, 0.5 * pitch * rows + pitch);
  plate.motion = WallMotion::fixed();
  plate.material = c_.plate_material;
  sim.add_wall(plate);

  // An upper estimate of a contact's duration: a half period of the particle on its own spring
  // (drop weight: of the weight on the particle's spring), times 1 + 1/eps for the unloading.
  double m_max = 0, d_min = 1e300;
  for (const Original& p : originals_) {
    m_max = std::max(m_max, p.mass);
    d_min = std::min(d_min, p.size);
  }
  const double k_min = ore.young_modulus * d_min;
  const double moving = drop_weight ? weight_mass_ : m_max;
  contact_time_ = M_PI * std::sqrt(moving / (0.5 * k_min)) * 4.0;
}

double Driver::time_limit() const { return 2.0 * max_approach_time_ + 10.0 * contact_time_; }

void Driver::progress(const Simulation& sim, const std::string& what, bool force) {
  if (o_.quiet) return;
  const auto now = Clock::now();
  if (!force && std::chrono::duration<double>(now - last_report_).count() < 2.0) return;
  last_report_ = now;
  const double run_seconds = std::chrono::duration<double>(now - run_start_).count();
  double v_max = 0;
  {
    auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().velocity);
    auto alive = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().alive);
    for (int i = 0; i < sim.particles().num_slots(); ++i)
      if (alive(i)) v_max = std::max(v_max, norm(v(i)));
  }
  std::fprintf(stderr, "oredem: verification %s%s: %s, t = %.4g s, step %lld, dt %.3g s, %d particles (fastest %.3g m/s), "
               "%lld breakages (host time %.3g s, %.1f%% of this run), %d list builds, skin %.3g m, %.1f s\n", c_.name.c_str(),
               run_label_.c_str(), what.c_str(), sim.time(), static_cast<long long>(sim.steps()), sim.timestep(),
               sim.particles().num_alive(), v_max, static_cast<long long>(sim.breakage_events()), sim.breakage_host_seconds(),
               percent_of(sim.breakage_host_seconds(), run_seconds), sim.rebuilds(), sim.skin(),
               std::chrono::duration<double>(now - start_).count());
}

void Driver::update_states(Simulation& sim, HostParticles& h) {
  h.fetch(sim.particles(), false);
  for (Original& p : originals_) {
    if (p.done || p.gone) continue;
    const bool present = h.alive(p.slot) && h.id(p.slot) == p.id;
    if (!present || h.broken(p.slot)) {  // the trigger fired (and, with replacement, it was cut)
      p.touched = p.done = p.broken = true;
      if (present) p.peak = std::max(p.peak, h.strain_energy(p.slot));
      continue;
    }
    if (h.in_event(p.slot)) p.touched = true;
    else if (p.touched) p.done = true;
    p.peak = std::max(p.peak, h.strain_energy(p.slot));
  }
}

void Driver::run_first_contacts(Simulation& sim, const char* what) {
  HostParticles h;
  const double t_end = sim.time() + time_limit();
  int pending = 0;
  for (;;) {
    update_states(sim, h);
    pending = 0;
    for (const Original& p : originals_) pending += !(p.done || p.gone);
    if (pending == 0 || sim.time() >= t_end) break;
    sim.step(1);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s, %d originals still in their first contact", what, pending);
    progress(sim, buf);
  }
  if (pending > 0)
    std::fprintf(stderr, "oredem: verification %s: warning: %d originals had not finished their first contact after %.3g s "
                         "(counted as they stand)\n", c_.name.c_str(), pending, time_limit());
}

void Driver::guide_weights(Simulation& sim, HostParticles& h) const {
  // The guide's rails: each weight of this run keeps to the vertical, its sideways velocity
  // taken off at each poll (its turning is prevented by its moments of inertia, build_scene).
  bool changed = false;
  for (const int i : members_) {
    Vec3& v = h.velocity(originals_[i].weight_slot);
    changed = changed || v.x != 0 || v.y != 0;
    v.x = v.y = 0;
  }
  if (changed) Kokkos::deep_copy(sim.particles().velocity, h.velocity);
}

void Driver::run_until_weights_stop(Simulation& sim, int poll_steps, bool harvest) {
  HostParticles h;
  const double t_end = sim.time() + time_limit();
  std::vector<int> stopped(originals_.size(), 0);
  int pending = 0, late = 0;
  // The energy ledger (drop_weight only: it polls every step, and no particle is replaced).
  std::unique_ptr<LedgerTracker> ledger;
  std::vector<int> ledger_station(originals_.size(), -1);
  if (c_.type == VerificationType::drop_weight && poll_steps == 1) {
    ledger = std::make_unique<LedgerTracker>(c_, sim.timestep());
    const auto ids = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().id);
    for (const int i : members_) {
      Original& p = originals_[i];
      ledger_station[i] = ledger->size();
      ledger->add(p.slot, p.weight_slot, p.id, ids(p.weight_slot), &p.ledger);
    }
  }
  for (;;) {
    h.fetch(sim.particles(), harvest);
    if (c_.weight_guided) guide_weights(sim, h);
    if (ledger) ledger->update(sim, h.strain_energy);
    pending = 0;
    std::vector<int> finished;
    for (const int i : members_) {
      Original& p = originals_[i];
      if (!stopped[i]) {
        const bool present = h.alive(p.slot) && h.id(p.slot) == p.id;
        if (!present || h.broken(p.slot)) p.broken = true;
        if (present) p.peak = std::max(p.peak, h.strain_energy(p.slot));
        // The weight has been stopped (or thrown back) by the particle or its fragments: the
        // compression is over (a light particle may lose contact for a moment on the way, so
        // the particle's own stressing events do not tell). Gravity only speeds a weight up
        // downwards, so vz >= 0 means a contact turned it (also when the particle slipped out
        // and the weight hit the anvil).
        const bool last = sim.time() >= t_end;
        // Fragmentation also ends once the weight has spent 95% of its energy: a weight whose
        // fragments were squeezed out from under it can otherwise fall freely for tens of ms.
        const double v_impact = impact_speed(p);
        const bool spent = harvest && norm2(h.velocity(p.weight_slot)) < kSpentEnergyFraction * v_impact * v_impact;
        if (h.velocity(p.weight_slot).z >= 0 || spent || last) {
          stopped[i] = 1;
          if (ledger) ledger->station(ledger_station[i]).stopped = true;
          if (harvest) finished.push_back(i);
          if (h.velocity(p.weight_slot).z < 0 && !spent) {
            ++late;
            std::fprintf(stderr, "oredem: verification %s: warning: the weight of station %d (%.4g J/kg, %s) was "
                                 "still moving down at %.3g m/s after %.3g s\n", c_.name.c_str(), i,
                         c_.energies[p.energy], p.broken ? "broken" : "unbroken", h.velocity(p.weight_slot).z,
                         time_limit());
          }
        }
      }
      pending += !stopped[i];
    }
    if (!finished.empty()) harvest_stations(sim, h, finished);
    if (pending == 0 || sim.time() >= t_end) break;
    sim.step(poll_steps);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%d weights still crushing", pending);
    progress(sim, buf);
  }
  if (late > 0)
    std::fprintf(stderr, "oredem: verification %s: warning: %d weights were still moving down after %.3g s (counted "
                 "as they stood)\n", c_.name.c_str(), late, time_limit());
  if (ledger) {
    // The ledger's last entry: each weight's kinetic energy when it leaves its particle. The
    // unloading, on the stiffer slope K_c / eps^2, lasts about eps times the loading: step on for
    // at most the longest loading (first touch to peak) of any station.
    double loading = 0;
    for (int k = 0; k < ledger->size(); ++k) loading = std::max(loading, ledger->station(k).ledger->peak_time);
    const double t_rebound = sim.time() + loading;
    for (;;) {
      bool open = false;
      for (int k = 0; k < ledger->size(); ++k) {
        const LedgerTracker::Station& st = ledger->station(k);
        open = open || (st.ledger->touched && !st.ledger->rebounded);
      }
      if (!open || sim.time() >= t_rebound) break;
      sim.step(1);
      h.fetch(sim.particles(), false);
      if (c_.weight_guided) guide_weights(sim, h);
      ledger->update(sim, h.strain_energy);
    }
  }
}

void Driver::harvest_stations(Simulation& sim, const HostParticles& h, const std::vector<int>& stations) {
  // The progeny of each finished station (its original's fragments and tracked fines, all that
  // descends from it) is sieved now, and the station leaves the run: fewer particles to step.
  std::map<std::int64_t, int> station;
  for (int i : stations) station[originals_[i].id] = i;
  const double ratios[3] = {10, 4, 2};
  auto add = [&](int i, double mass, double size) {
    Original& p = originals_[i];
    p.progeny_mass += mass;
    for (int k = 0; k < 3; ++k)
      if (size <= p.size / ratios[k]) p.progeny_passing[k] += mass;
  };
  std::vector<int> leaving;
  for (int slot = 0; slot < sim.particles().num_slots(); ++slot) {
    if (!h.alive(slot)) continue;
    const std::int64_t origin = h.origin(slot) >= 0 ? h.origin(slot) : h.id(slot);
    const auto it = station.find(origin);
    if (it == station.end() || h.material(slot) != c_.material) continue;
    leaving.push_back(slot);
    if (h.id(slot) != origin) add(it->second, h.mass(slot), h.size(slot));  // progeny, not the original itself
  }
  for (const FinesRecord& f : sim.fines()) {
    const auto it = station.find(f.origin);
    if (it != station.end()) add(it->second, f.mass, f.size);
  }
  for (int i : stations) {
    originals_[i].harvested = true;
    leaving.push_back(originals_[i].weight_slot);
  }
  std::sort(leaving.begin(), leaving.end());
  sim.remove_particles(leaving);
}

void Driver::probability_rows(VerificationResult& r) const {
  const MaterialProperties& ore = c_.materials.materials[c_.material].props;
  const int k = static_cast<int>(c_.energies.size());
  const bool single = c_.type == VerificationType::single_impact;
  for (int e = 0; e < k; ++e) {
    VerificationRow row;
    row.energy = c_.energies[e];
    double p_sum = 0, rigid_sum = 0;
    for (const Original& p : originals_) {
      if (p.energy != e) continue;
      ++row.n_particles;
      row.broken += p.broken;
      p_sum += fresh_broken(ore, p.size, row.energy);
      if (single) rigid_sum += fresh_broken(ore, p.size, p.rigid_share * row.energy);
    }
    row.simulated = double(row.broken) / row.n_particles;
    set_banded(p_sum / row.n_particles, row.n_particles, k, row.analytical, row.band_low, row.band_high);
    if (single) {
      // The same particles as rigid bodies: each breaks with P0 at the energy it stores. The count
      // of independent particles with unequal probabilities has a variance below the binomial's at
      // their mean, and a band about the mean that contains the mean holds it at least as often as
      // for the binomial (Hoeffding 1956), so the binomial band is a conservative one (as for P0(E),
      // whose particles differ by size).
      set_banded(rigid_sum / row.n_particles, row.n_particles, k, row.analytical_rigid, row.rigid_band_low,
                 row.rigid_band_high);
    }
    r.rows.push_back(row);
  }
}

void Driver::fragmentation_rows(VerificationResult& r) const {
  const breakage::TavaresParameters& tp = c_.materials.materials[c_.material].props.tavares;
  for (int e = 0; e < static_cast<int>(c_.energies.size()); ++e) {
    VerificationRow row;
    row.energy = c_.energies[e];
    double mass = 0, passing[3] = {0, 0, 0}, model_w = 0, model[3] = {0, 0, 0}, p_sum = 0;
    int sieved = 0;  // broken originals with progeny: the sample of the t-values
    for (std::size_t i = 0; i < originals_.size(); ++i) {
      const Original& p = originals_[i];
      if (p.energy != e) continue;
      ++row.n_particles;
      const double p0 = breakage::single_impact_fraction_broken(tp, p.size, row.energy);
      p_sum += p0;
      // Model: the broken particles' mass-weighted t_n, each particle weighted by P0 m.
      const double t10 = breakage::ufrj_t10(tp, row.energy, p.size);
      const double w = p0 * p.mass;
      model_w += w;
      model[0] += w * t10;
      model[1] += w * breakage::tn_from_t10(tp, 3, t10);  // t4
      model[2] += w * breakage::tn_from_t10(tp, 2, t10);  // t2
      if (!p.broken) continue;
      ++row.broken;
      if (!cut_.count(p.id)) ++row.uncut;
      if (!p.sieved()) continue;
      ++sieved;
      mass += p.progeny_mass;
      for (int k = 0; k < 3; ++k) passing[k] += p.progeny_passing[k];
    }
    row.simulated = double(row.broken) / row.n_particles;
    row.analytical = p_sum / row.n_particles;
    const double nan = std::nan("");
    double* t[3] = {&row.t10, &row.t4, &row.t2};
    double* se[3] = {&row.t10_se, &row.t4_se, &row.t2_se};
    for (int k = 0; k < 3; ++k) {
      *t[k] = mass > 0 ? 100 * passing[k] / mass : nan;
      // The ratio estimator's standard error (VerificationRow::t2_se): residuals p_i - t m_i.
      double ss = 0;
      for (const Original& p : originals_)
        if (p.energy == e && p.sieved()) {
          const double res = p.progeny_passing[k] - passing[k] / mass * p.progeny_mass;
          ss += res * res;
        }
      *se[k] = sieved >= 2 ? 100 * std::sqrt(ss * sieved / (sieved - 1)) / mass : nan;
    }
    row.t10_model = model_w > 0 ? model[0] / model_w : nan;
    row.t4_model = model_w > 0 ? model[1] / model_w : nan;
    row.t2_model = model_w > 0 ? model[2] / model_w : nan;
    r.rows.push_back(row);
  }
}

void Driver::place_for_drop(Simulation& sim) {
  ParticleStore& ps = sim.particles();
  auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.position);
  auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.velocity);
  auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.angular_velocity);
  auto q = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.orientation);
  for (Original& p : originals_) {
    if (p.gone) continue;
    const Quat o = scene::random_rotation(rng_);
    double lo, hi;
    z_extent(body_[p.shape], o, lo, hi);
    x(p.slot) = p.site + Vec3{0, 0, c_.gap * p.size - lo};
    q(p.slot) = o;
    v(p.slot) = Vec3{0, 0, -impact_speed(p)};
    w(p.slot) = Vec3{0, 0, 0};
    p.touched = p.done = false;
  }
  Kokkos::deep_copy(ps.position, x);
  Kokkos::deep_copy(ps.velocity, v);
  Kokkos::deep_copy(ps.angular_velocity, w);
  Kokkos::deep_copy(ps.orientation, q);
}

void Driver::repeated_impacts(Simulation& sim, VerificationResult& r) {
  const MaterialProperties& ore = c_.materials.materials[c_.material].props;
  const int n = static_cast<int>(originals_.size());
  const double ek = c_.energies[0];
  // Analytical: the mean over the particles of the exact cumulative fraction broken.
  std::vector<double> analytical(c_.drops, 0.0), curve(c_.drops);
  for (const Original& p : originals_) {
    if (!repeated_broken(ore, p.size, ek, c_.drops, curve.data()))
      std::fprintf(stderr, "oredem: verification %s: warning: the analytical repeated-impact curve did not converge\n",
                   c_.name.c_str());
    for (int i = 0; i < c_.drops; ++i) analytical[i] += curve[i] / n;
  }
  // The second reference: the same particles as rigid bodies, each drop at the share of E it
  // stores in a random orientation (rigid_impact_share), damaged by that energy when it survives
  // (varying_impacts_broken). Averaged over random orientation sequences drawn apart from the run's
  // (so it does not depend on which particles broke): at least 1600 sequences in all. Each particle
  // draws from its own stream and its curve is summed in particle order afterwards, so the host
  // threads share the work (O(drops^2) bisections a sequence) and the result does not depend on
  // how many there are.
  std::vector<double> rigid(c_.drops, 0.0);
  {
    const MaterialProperties& steel = c_.materials.materials[c_.plate_material].props;
    auto inertia = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().inertia);
    const int sequences = std::max(1, (1600 + n - 1) / n);
    const int drops = c_.drops;
    std::vector<double> per_particle(static_cast<std::size_t>(n) * drops, 0.0);
    std::vector<int> converged(n, 1);
    Kokkos::parallel_for(
        "oredem::verification::rigid_repeated_impacts",
        Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace, Kokkos::Schedule<Kokkos::Dynamic>>(0, n), [&](const int i) {
          const Original& p = originals_[i];
          std::seed_seq seq{static_cast<std::uint32_t>(c_.seed), static_cast<std::uint32_t>(c_.seed >> 32), 0x7f4a7c15u,
                            static_cast<std::uint32_t>(i)};
          std::mt19937_64 orientations(seq);
          std::vector<double> energies(drops), cum(drops);
          for (int k = 0; k < sequences; ++k) {
            for (double& e : energies)
              e = ek * rigid_impact_share(body_[p.shape], scene::random_rotation(orientations), p.mass, inertia(p.slot),
                                          ore.young_modulus, steel.young_modulus);
            if (!varying_broken(ore, p.size, energies.data(), drops, cum.data())) converged[i] = 0;
            for (int d = 0; d < drops; ++d) per_particle[static_cast<std::size_t>(i) * drops + d] += cum[d] / sequences;
          }
        });
    Kokkos::fence();
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < drops; ++d) rigid[d] += per_particle[static_cast<std::size_t>(i) * drops + d] / n;
    if (std::count(converged.begin(), converged.end(), 0) > 0)
      std::fprintf(stderr, "oredem: verification %s: warning: the rigid-body repeated-impact curve did not converge\n",
                   c_.name.c_str());
  }
  int cumulative = 0;
  HostParticles h;
  for (int drop = 1; drop <= c_.drops; ++drop) {
    if (drop > 1) place_for_drop(sim);
    char what[64];
    std::snprintf(what, sizeof what, "drop %d/%d", drop, c_.drops);
    run_first_contacts(sim, what);
    // The broken originals and their fragments leave the run.
    h.fetch(sim.particles(), true);
    std::map<std::int64_t, int> leaving;
    for (Original& p : originals_) {
      if (p.gone || !p.broken) continue;
      p.gone = true;
      ++cumulative;
      leaving[p.id] = 1;
    }
    std::vector<int> slots;
    for (int s = 0; s < sim.particles().num_slots(); ++s) {
      if (!h.alive(s)) continue;
      const std::int64_t origin = h.origin(s) >= 0 ? h.origin(s) : h.id(s);
      if (leaving.count(origin) || leaving.count(h.id(s))) slots.push_back(s);
    }
    if (!slots.empty()) sim.remove_particles(slots);
    VerificationRow row;
    row.energy = ek;
    row.drop = drop;
    row.n_particles = n;
    row.broken = cumulative;
    row.simulated = double(cumulative) / n;
    set_banded(analytical[drop - 1], n, c_.drops, row.analytical, row.band_low, row.band_high);
    set_banded(rigid[drop - 1], n, c_.drops, row.analytical_rigid, row.rigid_band_low, row.rigid_band_high);
    r.rows.push_back(row);
    if (!o_.quiet)
      std::fprintf(stderr, "oredem: verification %s: drop %d/%d: %d of %d broken (%.3f; model %.3f), t = %.4g s, %.1f s\n",
                   c_.name.c_str(), drop, c_.drops, cumulative, n, row.simulated, row.analytical, sim.time(),
                   std::chrono::duration<double>(Clock::now() - start_).count());
    if (cumulative == n) {
      // Everything broke: the remaining drops break nothing more.
      for (int d = drop + 1; d <= c_.drops; ++d) {
        VerificationRow rest = row;
        rest.drop = d;
        set_banded(analytical[d - 1], n, c_.drops, rest.analytical, rest.band_low, rest.band_high);
        set_banded(rigid[d - 1], n, c_.drops, rest.analytical_rigid, rest.rigid_band_low, rest.rigid_band_high);
        r.rows.push_back(rest);
      }
      break;
    }
  }
}


void Driver::save_run(std::size_t k, const RunRecord& totals) const {
  RunRecord rec = totals;
  rec.run = static_cast<std::int64_t>(k);
  rec.members = static_cast<std::int64_t>(members_.size());
  rec.first_member = members_.empty() ? 0 : members_.front();
  std::vector<std::int64_t> cut;
  for (int i : members_)
    if (cut_.count(originals_[i].id)) cut.push_back(originals_[i].id);
  rec.cut = static_cast<std::int64_t>(cut.size());
  const fs::path path = run_record_path(k);
  fs::create_directories(path.parent_path());
  // Written whole, then renamed: a run stopped while writing leaves no half record.
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&rec), sizeof rec);
    for (int i : members_) out.write(reinterpret_cast<const char*>(&originals_[i]), sizeof(Original));
    out.write(reinterpret_cast<const char*>(cut.data()), static_cast<std::streamsize>(cut.size() * sizeof(std::int64_t)));
    if (!out) throw std::runtime_error("verification: cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

bool Driver::load_run(std::size_t k, RunRecord& totals) {
  const std::string path = run_record_path(k);
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  RunRecord rec;
  in.read(reinterpret_cast<char*>(&rec), sizeof rec);
  const bool same = in && rec.magic == RunRecord{}.magic && rec.run == static_cast<std::int64_t>(k) &&
                    rec.members == static_cast<std::int64_t>(members_.size()) &&
                    rec.first_member == (members_.empty() ? 0 : members_.front());
  if (!same)
    throw std::runtime_error("verification: " + path + " is not run " + std::to_string(k + 1) + "'s record of this case " +
                             "(another case, stations_per_run or build wrote it): remove " + dir_ + "/runs to start over");
  std::vector<Original> kept(members_.size());
  in.read(reinterpret_cast<char*>(kept.data()), static_cast<std::streamsize>(kept.size() * sizeof(Original)));
  std::vector<std::int64_t> cut(static_cast<std::size_t>(rec.cut));
  in.read(reinterpret_cast<char*>(cut.data()), static_cast<std::streamsize>(cut.size() * sizeof(std::int64_t)));
  if (!in) throw std::runtime_error("verification: " + path + " is cut short: remove it to run that run again");
  for (std::size_t m = 0; m < members_.size(); ++m) originals_[members_[m]] = kept[m];
  cut_.insert(cut.begin(), cut.end());
  totals = rec;
  return true;
}

VerificationResult Driver::run() {
  VerificationResult r;
  start_ = Clock::now();
  // The runs: one simulation of every original, except for fragmentation, which runs one per
  // energy, and per at most stations_per_run stations of it. Its stations never interact, and in
  // one simulation every station would step at the timestep the smallest fragment of any energy
  // needs, until the slowest station of any energy is done (bench/RESULTS.md, "One simulation
  // per energy"). Each run has its own timestep and ends when its own weights stop. The originals
  // are drawn once, in the same order either way, and ids run on from one run to the next, so
  // fracture energies and cuts (keyed by id) stay distinct draws.
  const int n_energies = static_cast<int>(c_.energies.size());
  const int n = c_.particles_per_energy * n_energies;
  const bool fragmentation = c_.type == VerificationType::drop_weight_fragmentation;
  std::vector<std::vector<int>> runs;
  for (int i = 0; i < n; ++i) {
    const bool next_run = runs.empty() || (fragmentation && (i % c_.particles_per_energy == 0 ||
                                                            static_cast<int>(runs.back().size()) == c_.stations_per_run));
    if (next_run) runs.emplace_back();
    runs.back().push_back(i);
  }
  std::int64_t next_id = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    members_ = runs[k];
    if (runs.size() > 1) {
      char label[96];
      std::snprintf(label, sizeof label, " (run %zu of %zu: %.4g J/kg)", k + 1, runs.size(),
                    c_.energies[runs[k].front() / c_.particles_per_energy]);
      run_label_ = label;
    }
    run_start_ = Clock::now();
    if (fragmentation && o_.resume && fs::exists(run_record_path(k))) {
      // The scene is built as the run built it (the first draws every original; each adds to the
      // driver's time limits), then the run's outcome is read instead of simulated.
      Simulation scene_only(c_.materials, settings());
      scene_only.particles().start_ids_at(next_id);
      build_scene(scene_only);
      RunRecord kept;
      if (load_run(k, kept)) {
        if (!o_.quiet)
          std::fprintf(stderr, "oredem: verification %s%s: kept from %s (%lld steps, %.1f s then)\n", c_.name.c_str(),
                       run_label_.c_str(), run_record_path(k).c_str(), static_cast<long long>(kept.steps),
                       kept.wall_seconds);
        r.steps += kept.steps;
        r.simulated_time += kept.simulated_time;
        if (k == 0) r.timestep_first = kept.timestep_first;
        r.timestep_last = k == 0 ? kept.timestep_last : std::min(r.timestep_last, kept.timestep_last);
        r.breakage_host_seconds += kept.breakage_host_seconds;
        r.breakage_events += kept.breakage_events;
        kept_seconds_ += kept.wall_seconds;
        next_id = kept.next_id;
        continue;
      }
    }
    Simulation sim(c_.materials, settings());
    sim.particles().start_ids_at(next_id);
    build_scene(sim);
    sim.prepare();
    const double timestep_first = sim.timestep();
    {
      auto e = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.particles().fracture_energy);
      for (int i : members_) originals_[i].fracture_energy = e(originals_[i].slot);
    }
    if (k == 0) r.timestep_first = sim.timestep();
    if (!o_.quiet)
      std::fprintf(stderr, "oredem: verification %s%s (%s): %zu originals at %zu energies, %d particles, timestep %.3g s, "
                   "skin %.3g m\n", c_.name.c_str(), run_label_.c_str(), type_name(c_.type), members_.size(),
                   runs.size() > 1 ? std::size_t(1) : c_.energies.size(), sim.particles().num_alive(), sim.timestep(),
                   sim.skin());
    switch (c_.type) {
      case VerificationType::single_impact:
        run_first_contacts(sim, "first contacts");
        break;
      case VerificationType::drop_weight:
        run_until_weights_stop(sim, 1, false);
        break;
      case VerificationType::drop_weight_fragmentation:
        run_until_weights_stop(sim, 10, true);
        for (const BreakageRecord& b : sim.breakage_log())
          if (b.parent == b.origin && b.cut) cut_.insert(b.origin);
        break;
      case VerificationType::repeated_impacts:
        repeated_impacts(sim, r);
        break;
    }
    if (!o_.quiet && runs.size() > 1) {
      const double seconds = std::chrono::duration<double>(Clock::now() - run_start_).count();
      std::fprintf(stderr, "oredem: verification %s%s: done: %lld steps, %.4g s simulated, %lld breakages, breakage host "
                   "time %.3g s (%.1f%% of the run's %.1f s)\n", c_.name.c_str(), run_label_.c_str(),
                   static_cast<long long>(sim.steps()), sim.time(), static_cast<long long>(sim.breakage_events()),
                   sim.breakage_host_seconds(), percent_of(sim.breakage_host_seconds(), seconds), seconds);
    }
    if (fragmentation) {
      RunRecord totals;
      totals.next_id = sim.particles().next_id();
      totals.steps = sim.steps();
      totals.breakage_events = sim.breakage_events();
      totals.simulated_time = sim.time();
      totals.timestep_first = timestep_first;
      totals.timestep_last = sim.timestep();
      totals.breakage_host_seconds = sim.breakage_host_seconds();
      totals.wall_seconds = std::chrono::duration<double>(Clock::now() - run_start_).count();
      save_run(k, totals);
    }
    // Steps, simulated time, breakage events and host time add up over the runs.
    r.steps += sim.steps();
    r.simulated_time += sim.time();
    r.timestep_last = k == 0 ? sim.timestep() : std::min(r.timestep_last, sim.timestep());
    r.breakage_host_seconds += sim.breakage_host_seconds();
    r.breakage_events += sim.breakage_events();
    next_id = sim.particles().next_id();
  }
  run_label_.clear();
  switch (c_.type) {
    case VerificationType::single_impact:
    case VerificationType::drop_weight: probability_rows(r); break;
    case VerificationType::drop_weight_fragmentation: fragmentation_rows(r); break;
    case VerificationType::repeated_impacts: break;  // its rows came with its run
  }
  // Runs kept from an earlier invocation (--resume) count with the time they took then.
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - start_).count() + kept_seconds_;
  for (const Original& p : originals_) {
    ParticleOutcome o{p.id, p.energy, c_.energies[p.energy], p.size, p.mass, p.fracture_energy, p.peak, p.rigid_share,
                      p.broken, 0, 0, 0, 0, p.ledger};
    const bool sieved = fragmentation && p.sieved();
    double* t[3] = {&o.t10, &o.t4, &o.t2};
    for (int k = 0; k < 3; ++k) *t[k] = sieved ? 100 * p.progeny_passing[k] / p.progeny_mass : std::nan("");
    o.progeny_mass = sieved ? p.progeny_mass : 0;
    r.particles.push_back(o);
  }
  return r;
}

}  // namespace

VerificationResult run_verification(const VerificationCase& c, const VerificationOptions& o) {
  std::string dir = o.out_dir;
  if (dir.empty()) dir = c.output.empty() ? (fs::path("out") / c.name).string() : c.output;
  Driver driver(c, o, dir);
  VerificationResult r = driver.run();
  fs::create_directories(dir);
  write_verification_files(c, r, dir);
  print_verification_table(c, r);
  std::printf("  wrote %s\n", r.csv.c_str());
  if (o.plot) {
    char title[200];
    std::snprintf(title, sizeof title, "%s: %s, %.4g-%.4g mm", c.name.c_str(),
                  c.materials.materials[c.material].name.c_str(), c.size_min * 1e3, c.size_max * 1e3);
    std::string cmd;
    if (!io::run_python_script(io::plot_script("plot_verification.py"), {r.csv, type_name(c.type), title}, false, &cmd))
      std::fprintf(stderr, "oredem: verification: warning: %s is written, but plotting failed (%s); install "
                           "python3-matplotlib\n", r.csv.c_str(), cmd.c_str());
  }
  std::fflush(stdout);
  return r;
}

}  // namespace oredem::verification

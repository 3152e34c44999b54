#pragma once
/// \file
/// \brief The breakage verification cases (shared/spec/MATERIALS_AND_CASES.md, "Verification
/// cases"): single impacts against a steel plate, drop weight tests (probability and
/// fragmentation) and repeated impacts, run as DEM and compared with the analytical Tavares model
/// (breakage/Population.hpp, breakage/Progeny.hpp). `oredem run` dispatches here when a case file
/// has a top-level `verification:` section; the shipped cases are cases/verification/*.yaml.
///
/// Case file (every error is `FILE:LINE: key 'a.b': message`; unknown keys are errors):
///
///     materials_file: ../materials.yaml   # or embedded materials: (+ pairs:)
///     verification:
///       type: single_impact       # single_impact | drop_weight | drop_weight_fragmentation | repeated_impacts
///       material: copper_ore      # the ore: a Tavares material, or an Ab-t10 one (below)
///       size_range: [4.75 mm, 6.3 mm]     # or size: 37.5 mm; uniform, binned in <= 64 classes
///       shape: { preset: 1, seed: 7 }     # generated shape #1..#4 of the spec (default preset 1, seed 7)
///       energies: [150, 300, 550, 1000, 2000 J/kg]  # specific impact energies (repeated_impacts: one)
///       particles_per_energy: 96  # originals per energy (repeated_impacts: the population)
///       drops: 20                 # repeated_impacts only: impacts per particle
///       seed: 42                  # sizes, orientations and (as breakage seed) fracture energies
///       min_size: 0.55 mm         # minimum global size x_min
///       plate_material: steel     # plate, anvil and drop weight (must be unbreakable)
///       gamma: 5.0                # optional: overrides the ore's damage constant
///       weight_mass_ratio: 100    # drop weight: mass of the weight / mean particle mass
///       gap: 0.05                 # start gap to the plate (or to the weight) over the particle size
///       orientation: resting      # drop weight: resting (default) | random; impacts: random only
///       weight: guided            # drop weight: guided (drop_weight's default) | free (fragmentation's)
///       replace_broken: false     # cut broken particles into fragments (fragmentation: always true)
///       loading_steps: 15         # N_load of the timestep rule
///       stations_per_run: 96      # fragmentation only: stations of one energy per simulation (default 96)
///       fragment_inheritance: none  # none (default) | damage | stored_energy: what fragments take
///                                 # from their parent (core/FragmentInheritance.hpp; a study switch,
///                                 # cases/verification/studies/BELOW_E50.md); needs replace_broken
///       output: out/verification/single_impact  # optional; default out/<case name>; --out wins
///
/// Ab-t10 ores (model: ab_t10, e.g. cases/materials_ab_t10.yaml) have the single_impact and
/// repeated_impacts types (not gamma; not the drop weight types: a station ends when its weight
/// turns back, before the particle's event ends, which is when Ab-t10 decides): their analytical curves are those of (3.39) through the same
/// breakage/BreakageModels.hpp visit: single impact the mean of 1 - exp(-S (d/d_ref) max(0, s E -
/// E_min(d))) over the particles (s = 1 for `analytical`, s = rigid_share for `analytical_rigid`),
/// repeated impacts (3.39) at E_cum = sum of max(0, s_k E - E_min) (repeated_impact_broken and
/// varying_impacts_broken for AbT10Model). The trigger decides at the end of the event (see
/// breakage/AbT10.hpp), so an Ab-t10 original counts as broken when its first event ends; its
/// `fracture_energy` in particles.csv is its initial state, E_cum = 0.
///
/// What is measured: an original counts as broken when the breakage trigger fired on it (E_cs
/// reached its fracture energy) during its first stressing event; what happens after that first
/// contact (rebounds, second hits) is not simulated any further for that particle. With
/// replace_broken false a broken particle stays in place, flagged, which gives the same count as
/// cutting it and is far cheaper (fragments shorten the timestep 20-fold).
///
/// Geometry: every particle of every energy is in one simulation (its `group` is the energy
/// index), except for fragmentation, which runs one simulation per energy, one after the other
/// (per `stations_per_run` stations of one energy: 288 per energy is three runs of 96): its
/// fragments shorten the timestep some 20-fold and each breakage updates the lists, so energies
/// that share one simulation would all step at the timestep of the smallest fragment of any of
/// them until the slowest station of any of them is done, and a list update after a breakage
/// costs in proportion to the lists of every station in the simulation. The originals are drawn
/// once either way, and ids run on from one run to the next. Stations sit on a square lattice
/// far enough apart that neighbours never meet, orientations
/// uniformly random from the seed, each started `gap` x size from the plate (its lowest vertex),
/// moving at v = sqrt(2 E) with no gravity (single and repeated impacts). Drop weight: the
/// particle rests on the anvil on a stable face (`orientation: resting`: the face it tips onto
/// from its random orientation, core/RestingPose.hpp; `random`: balanced on its lowest vertex as
/// drawn), a flat-ended steel prism (24 sides, diameter 1.2 x the largest
/// particle's bounding diameter, mass weight_mass_ratio x the mean particle mass, a rigid
/// particle of the plate material, free to move along z under gravity and its contacts; `weight:
/// guided` keeps it from turning (its moments of inertia 1e12 times the prism's) and from moving
/// sideways (its horizontal velocity taken off at every poll), as a tester's guide does; `free`
/// lets it turn and slide) starts `gap` above it at sqrt(2 E m_k / M) (gravity on), so
/// E = M g h / m_k for each particle k; a station is over when its weight is turned back (vz >= 0)
/// and, for fragmentation, also once the weight has spent 95% of its energy (the fragments are
/// then sieved and the station leaves the run). Repeated impacts: after the first contact of a drop has
/// ended for every survivor, the broken ones (and their fragments) leave the run, the survivors
/// are put back `gap` above the plate with a new random orientation, the impact velocity and no
/// spin.
///
/// Output in DIR: verification.csv, one row per energy (per drop for repeated impacts):
///   probabilities and repeated impacts: energy_J_per_kg,n_particles,simulated,analytical,band_low,band_high
///     (single and repeated impacts then also analytical_rigid,rigid_band_low,rigid_band_high,
///     ratio_to_p0: the reference of rigid particles at the share of E each stores, VerificationRow,
///     and simulated / P0(E))
///   fragmentation: energy_J_per_kg,n_particles,t10,t4,t2,t10_model,t4_model,t2_model,t10_se,t4_se,t2_se,
///     analytical (P0(E), whether E >= E50)
///   and last, verdict: pass, fail or reported (row_verdict); summary.csv (steps, wall time,
///   breakage host time and its share, rows failed);
/// and particles.csv, one row per original: id, energy, size, mass, initial fracture energy, peak
/// E_cs of its first stressing event, broken (0/1) (single impact: and its rigid_share). (band: the 99% exact binomial band about the analytical value, Bonferroni-widened for the
/// number of rows), and verification.png drawn by io/plot/plot_verification.py.
///
/// Drop weight (not fragmentation): ledger.csv, one row per original, where its weight's energy
/// went (DropWeightLedger; ParticleOutcome::ledger): the weight's kinetic energy at first touch E0
/// (J), the particle's peak stored energy (E_cs m, J) and every term as a share of E0 at that
/// peak: the particle's springs at the weight's and at the anvil's contact, the steel sides, the
/// tangential springs (which E_cs leaves out), the particle's and the weight's kinetic energy
/// (translation, of it sideways, spin), gravity's work, the work the contacts absorbed and its
/// normal and tangential dissipation, the balance's residual; the angles the particle and the
/// weight turned, and the weight's kinetic energy when it left the particle (rebound_share, its
/// contact's force below 1% of its peak; the
/// run steps on after the last weight turned, for at most the longest loading, to see it). It is
/// kept from host copies of the bodies and of the contacts' histories at every step (the driver
/// polls every step anyway; Simulation::touching_contacts): on 2 OpenMP threads of a quiet
/// machine the CI case's 480 stations stepped at 0.48 ms a step with it, 0.43 without (the
/// rebound adds some 1% of steps). What it found (issue 21 item 7): a free weight met the
/// particle's top vertex off its axis and turned and slid, taking 8% of E0 at the peak on
/// average (23% at the 90% quantile), so the particles stored a median 0.92 of E0 and P was P0
/// at about 0.84 E below E50; guided, the median is 0.97 and the 10% quantile 0.88, the rest
/// being the tangential springs (up to 12% at the 90% quantile), the weight's remaining motion and
/// the steel sides (0.3%).

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/FragmentInheritance.hpp"
#include "core/Material.hpp"
#include "core/ShapeGenerators.hpp"

namespace oredem::verification {

enum class VerificationType { single_impact, drop_weight, drop_weight_fragmentation, repeated_impacts };

/// \brief "single_impact", "drop_weight", ... as written in case files.
const char* type_name(VerificationType t);

/// \brief A parsed verification case (SI units).
struct VerificationCase {
  std::string file, name;  ///< the case file as given, and its stem
  VerificationType type = VerificationType::single_impact;
  MaterialLibrary materials;  ///< with the gamma override applied
  int material = 0;           ///< the ore
  int plate_material = 0;     ///< plate, anvil, weight
  double size_min = 0, size_max = 0;  ///< sieve sizes, m
  ParticleShapeParams shape;
  std::uint64_t shape_seed = 7;
  std::vector<double> energies;  ///< J/kg
  int particles_per_energy = 0;
  int drops = 1;
  std::uint64_t seed = 1;
  double min_size = 0;  ///< x_min, m
  double weight_mass_ratio = 100;
  double gap = 0.05;  ///< fraction of the particle size
  bool resting = false;  ///< drop weight: the particle lies on a stable face (else as drawn, on its lowest vertex)
  /// Drop weight: the weight does not turn (a tester's guide; `weight: guided`), else it is free
  /// to (`weight: free`). Default: guided for drop_weight, free for drop_weight_fragmentation.
  bool weight_guided = false;
  bool replace_broken = false;
  int loading_steps = 15;
  int stations_per_run = 96;  ///< fragmentation: at most this many stations (of one energy) per simulation
  FragmentInheritance fragment_inheritance = FragmentInheritance::none;  ///< what fragments take from their parent
  std::string output;  ///< output folder from the case ("" : out/<name>)
};

/// \brief Whether the YAML file at \p path has a top-level `verification:` key (syntax errors
/// are CaseErrors).
bool is_verification_case(const std::string& path);

/// \brief Reads and checks a verification case file; throws io::CaseError.
VerificationCase read_verification_case(const std::string& path);
/// \brief The same from text; relative files are looked up in \p base_dir.
VerificationCase read_verification_string(const std::string& text, const std::string& file_name,
                                          const std::string& base_dir = ".");

/// \brief One row of the result: an energy (or a drop of a repeated-impact run).
struct VerificationRow {
  double energy = 0;     ///< J/kg
  int drop = 0;          ///< repeated impacts: 1..drops
  int n_particles = 0;   ///< originals at this energy (the whole population for repeated impacts)
  int broken = 0;        ///< originals broken (cumulative for repeated impacts)
  double simulated = 0, analytical = 0;  ///< fractions broken
  double band_low = 0, band_high = 0;    ///< fractions, see binomial_band
  /// Single impact: the analytical fraction broken of rigid particles, each at the share of E it
  /// stores in its own spring in its orientation (the mean of P0(d, s E), s the particle's
  /// `rigid_share`), and its band. Repeated impacts: the same for the cumulative fraction, each
  /// drop at the share of a random orientation (breakage::varying_impacts_broken, averaged over
  /// orientation sequences drawn apart from the run's). NaN for the other types.
  double analytical_rigid = std::nan(""), rigid_band_low = std::nan(""), rigid_band_high = std::nan("");
  int uncut = 0;         ///< broken originals the fragmenter could not cut
  // fragmentation (percent passing d/n of the broken originals' progeny, mass-weighted)
  double t10 = 0, t4 = 0, t2 = 0, t10_model = 0, t4_model = 0, t2_model = 0;
  /// Standard errors of t10, t4, t2 over the broken originals (percentage points): t_n is a ratio
  /// of sums, sum of passing mass over sum of progeny mass, so se^2 = n/(n-1) sum_i (p_i - t m_i)^2
  /// / (sum_i m_i)^2 (delta method), over the n broken originals with progeny (a parent the
  /// fragmenter could not cut has none); NaN below two. It says how far the row can be
  /// from the model by chance alone (sampling of the originals' fracture energies, shapes, poses).
  double t10_se = 0, t4_se = 0, t2_se = 0;
  /// Whether `broken` lies in the band [low, high] (fractions of n_particles).
  bool broken_within(double low, double high) const {
    return broken >= low * n_particles - 1e-9 && broken <= high * n_particles + 1e-9;
  }
  bool in_band() const { return broken_within(band_low, band_high); }
  /// Single and repeated impacts: whether `broken` lies in the band about `analytical_rigid`.
  bool in_rigid_band() const { return broken_within(rigid_band_low, rigid_band_high); }
};

/// \brief How a row stands against the reference the DEM is verified against (spec
/// BREAKAGE_MODEL.md section 5).
enum class Verdict {
  pass,      ///< within its band (or, for fragmentation, within 25% of the model)
  fail,      ///< outside it
  reported,  ///< reported, not barred: fragmentation below E50, or where the model's t2 is at most 5%
};

/// \brief "pass", "fail", "reported".
const char* verdict_name(Verdict v);

/// \brief The row's verdict against the decided reference of its case type:
/// - single and repeated impacts: the band about the rigid-body reference (analytical_rigid);
/// - drop weight: the band about P0(E);
/// - fragmentation: barred where at least half the particles are expected to break (the row's
///   analytical P0 >= 0.5, i.e. E >= E50 at their sizes) and the model's t2 exceeds 5%; there t4
///   and t2 must both lie within 25% of the model (3.23), (3.26). Other rows are reported.
Verdict row_verdict(VerificationType t, const VerificationRow& row);

/// \brief Simulated over P0(E) at the impact energy (single and repeated impacts: how far the
/// stored-energy share puts the DEM below the full-energy curve); NaN where P0 is 0.
inline double ratio_to_p0(const VerificationRow& row) {
  return row.analytical > 0 ? row.simulated / row.analytical : std::nan("");
}

/// \brief Where the drop weight's energy went at one station (drop_weight only; ledger.csv): every
/// term in J, from the host state at each step (the driver polls every step). E0 =
/// weight_ke_touch, the weight's kinetic energy (translation + spin) on the step before its first
/// contact with the particle; "at the peak" is the step of the particle's largest E_cs before the
/// station ends (its weight turned back). Balance from first touch to the peak:
///     E0 + particle_ke_touch + gravity_work = particle and weight kinetic energy + absorbed
///     absorbed = stored + steel + tangential_spring + normal_dissipation + friction
/// `absorbed` is the work the station's contact forces took from its two bodies, summed step by
/// step as F . v_mean + T . w_mean (the simulation's own definition, Simulation::account_energy);
/// `normal_work` the work on the contacts' normal springs (trapezoid in the histories' F_n and
/// s_n, step to step), so normal_dissipation = normal_work - (stored + steel) and friction =
/// absorbed - normal_work - tangential_spring (tangential springs' work less what they hold:
/// sliding). residual closes the first line; it is not zero by construction.
struct DropWeightLedger {
  bool touched = false;  ///< the weight met the particle
  double weight_ke_touch = 0, particle_ke_touch = 0;  ///< J
  double peak_time = 0;  ///< s from first touch to the peak
  double stored = 0;     ///< peak E_cs x m: the particle's own springs, as the breakage trigger saw it
  double stored_contacts = 0;  ///< the same summed on the host from the contacts' histories, sum F_n^2 / (2 Y_i d_i)
  double stored_top = 0, stored_bottom = 0;  ///< of stored_contacts: the weight's contact, the anvil's
  double steel = 0;              ///< the steel sides of those contacts, sum F_n^2 / (2 K_steel)
  double tangential_spring = 0;  ///< sum |F_t|^2 / (2 K_t) of the station's contacts
  double particle_translational = 0, particle_rotational = 0;
  double weight_translational = 0, weight_lateral = 0, weight_rotational = 0;  ///< lateral: of translational, x and y
  double gravity_work = 0;  ///< M g (fall of the weight) + m g (fall of the particle), touch to peak
  double absorbed = 0, normal_work = 0, normal_dissipation = 0, friction = 0, residual = 0;
  double particle_turn = 0, weight_turn = 0;  ///< rad turned from first touch to the peak
  int contacts = 0;       ///< the particle's contacts at the peak
  bool rebounded = false;  ///< the weight left the particle before the run ended
  /// The weight's kinetic energy when it left the particle, J: when their contact ended or its
  /// force fell below 1% of its peak (the unloading law's floor, 0.001 K_c s, then holds it).
  double rebound = 0;
  /// \brief \p x over E0 (NaN before a touch).
  double share(double x) const { return weight_ke_touch > 0 ? x / weight_ke_touch : std::nan(""); }
};

/// \brief What became of one original (the last drop's event for repeated impacts).
struct ParticleOutcome {
  std::int64_t id = 0;
  int energy_index = 0;
  double energy = 0, size = 0, mass = 0;  ///< J/kg, m, kg
  double fracture_energy = 0;  ///< at the start, J/kg
  double peak = 0;             ///< largest E_cs of its first stressing event, J/kg
  /// Single impact: the share of E a rigid particle in its orientation stores in its own spring
  /// at the peak of a frictionless impact (m_eff / m at its lowest vertex, times Y_w / (Y_i + Y_w));
  /// NaN for the other types.
  double rigid_share = std::nan("");
  bool broken = false;
  /// fragmentation, broken originals: percent of its progeny's mass passing d/10, d/4, d/2 of its
  /// own size, and that mass (kg; its fragments plus tracked fines: equals `mass` when nothing
  /// was lost); NaN and 0 otherwise
  double t10 = 0, t4 = 0, t2 = 0, progeny_mass = 0;
  DropWeightLedger ledger;  ///< drop_weight: where its weight's energy went (ledger.csv)
};

struct VerificationResult {
  std::vector<VerificationRow> rows;
  std::vector<ParticleOutcome> particles;  ///< written to particles.csv
  std::string csv;  ///< path of verification.csv
  long long steps = 0;                          ///< summed over the runs (fragmentation: several)
  double simulated_time = 0, wall_seconds = 0;  ///< simulated_time: summed over the runs
  double timestep_first = 0, timestep_last = 0;
  double breakage_host_seconds = 0;  ///< host time spent replacing broken particles (Simulation::breakage_host_seconds)
  long long breakage_events = 0;
};

struct VerificationOptions {
  std::string out_dir;  ///< "" : the case's output, or out/<name>
  bool quiet = false;   ///< no progress on stderr
  bool plot = true;     ///< draw verification.png (a failure is a warning)
};

/// \brief Runs the case (Kokkos must be initialised), writes DIR/verification.csv (+ .png) and
/// prints a table; returns the rows.
VerificationResult run_verification(const VerificationCase& c, const VerificationOptions& o);

/// \brief The share of a frictionless impact's energy E = v^2 / 2 that a rigid particle stores in
/// its own spring at the peak of the compression, when it meets a stiff plate of normal +z with
/// its lowest vertex, moving straight down without spin: m_eff / m times Y_w / (Y_i + Y_w).
///
/// The contact impulse P at the vertex (r from the centre of mass) stops the vertex's approach at
/// P = m_eff v, with 1 / m_eff = 1 / m + (r x z)^T I^-1 (r x z); the kinetic energy left then
/// (translation and spin) is m v^2 / 2 - m_eff v^2 / 2, so the contact's springs hold
/// m_eff v^2 / 2, which springs in series split by stiffness (K_i = Y_i d, K_w = Y_w d; spec
/// section 3). This is the instantaneous answer, with the lever arm of the vertex as it first
/// touches: a particle that turns during the contact, or that a second vertex stops, stores more.
/// \p body: its body frame (centroid at the origin, principal axes); \p q: body to world;
/// \p inertia: principal moments, kg m^2. An orientation with several vertices tied lowest (a face
/// or an edge down) takes the first of them, not their centroid.
double rigid_impact_share(const ConvexPolyhedron& body, const Quat& q, double mass, const Vec3& inertia,
                          double young_particle, double young_plate);

/// \brief The exact binomial band [lo, hi] (counts) of Binomial(n, p): lo the alpha/2 quantile,
/// hi the 1 - alpha/2 quantile (smallest x with CDF(x) >= q).
std::pair<int, int> binomial_band(int n, double p, double alpha);

}  // namespace oredem::verification

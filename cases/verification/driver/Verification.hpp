#pragma once
/// \file
/// \brief The driver of the breakage verification cases (VerificationCase.hpp): builds each
/// case's scene, runs it as DEM and compares it with the analytical model (Comparison.hpp);
/// `oredem run` calls it for a case file with a `verification:` section. What it writes:
/// VerificationOutput.hpp.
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

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cases/verification/driver/Comparison.hpp"
#include "cases/verification/driver/VerificationCase.hpp"

namespace oredem::verification {

/// \brief Gravity of the drop weight tests, m/s2 (the impacts run without gravity).
constexpr double kGravity = 9.81;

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
  /// Fragmentation: keep the runs (energies x stations_per_run) already done in DIR/runs/ (each
  /// run writes its record there when it ends) and simulate only the others, so that a case of
  /// hours is run in pieces; the result is the one an uninterrupted run gives, byte for byte.
  bool resume = false;
};

/// \brief Runs the case (Kokkos must be initialised), writes DIR/verification.csv (+ .png) and
/// prints a table; returns the rows.
VerificationResult run_verification(const VerificationCase& c, const VerificationOptions& o);

}  // namespace oredem::verification

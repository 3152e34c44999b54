#pragma once
/// \file
/// \brief What a verification run writes and prints.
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

#include <string>

#include "cases/verification/driver/Verification.hpp"

namespace oredem::verification {

/// \brief \p part as a percentage of \p whole (0 when whole is not positive): the breakage host
/// time's share of a run's wall time.
inline double percent_of(double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

/// \brief Writes DIR/verification.csv (its path into r.csv), particles.csv, verification_curve.csv,
/// summary.csv and, for the drop weight, ledger.csv; throws std::runtime_error when a file cannot
/// be written.
void write_verification_files(const VerificationCase& c, VerificationResult& r, const std::string& dir);

/// \brief The rows as a table on stdout, with the run's steps, times and breakage host time.
void print_verification_table(const VerificationCase& c, const VerificationResult& r);

}  // namespace oredem::verification

#pragma once
/// \file
/// \brief The analytical comparison of the verification cases: the analytical references by the
/// ore's breakage model (Tavares or Ab-t10, breakage/BreakageModels.hpp), the rigid-body share of
/// an impact's energy, the exact binomial band about a reference, and each row's verdict against
/// the reference the spec decides (BREAKAGE_MODEL.md section 5).

#include <cmath>
#include <utility>

#include "cases/verification/driver/VerificationCase.hpp"
#include "core/ConvexPolyhedron.hpp"
#include "core/Material.hpp"

namespace oredem::verification {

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

/// \brief Whether a case's rows carry the rigid-body reference (VerificationRow::analytical_rigid):
/// single and repeated impacts.
bool has_rigid_reference(VerificationType t);

/// \brief The fraction of fresh particles of size \p d (m) broken by one event of peak \p e (J/kg):
/// Tavares P0(e) of (3.7), Ab-t10 (3.39) at E_cum = max(0, e - E_min(d)).
double fresh_broken(const MaterialProperties& ore, double d, double e);

/// \brief The cumulative fraction broken after 1..n impacts at \p ek (breakage::repeated_impact_broken
/// of the ore's model); false when a root was not found.
bool repeated_broken(const MaterialProperties& ore, double d, double ek, int n, double* cumulative);

/// \brief The same for impact energies \p ek[0..n-1] that vary (breakage::varying_impacts_broken).
bool varying_broken(const MaterialProperties& ore, double d, const double* ek, int n, double* cumulative);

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

/// \brief Sets \p value to the analytical fraction \p p of a row of \p n particles and [\p low,
/// \p high] to its 99% exact binomial band (fractions), Bonferroni-widened for \p rows rows: the
/// band about P0(E) and the one about the rigid-body reference alike.
void set_banded(double p, int n, int rows, double& value, double& low, double& high);

}  // namespace oredem::verification

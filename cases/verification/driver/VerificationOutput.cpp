// What a verification run writes and prints (VerificationOutput.hpp).
#include "cases/verification/driver/VerificationOutput.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <Kokkos_Core.hpp>

#include "breakage/Progeny.hpp"

namespace oredem::verification {

namespace {

namespace fs = std::filesystem;

void write_csv(const VerificationCase& c, const VerificationResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("verification: cannot write " + path);
  const bool fragmentation = c.type == VerificationType::drop_weight_fragmentation;
  const bool rigid = has_rigid_reference(c.type);
  out << (fragmentation ? "energy_J_per_kg,n_particles,t10,t4,t2,t10_model,t4_model,t2_model,t10_se,t4_se,t2_se"
                        : "energy_J_per_kg,n_particles,simulated,analytical,band_low,band_high")
      << (rigid ? ",analytical_rigid,rigid_band_low,rigid_band_high,ratio_to_p0" : "")
      << (fragmentation ? ",analytical" : "") << ",verdict\n";
  char buf[320];
  for (const VerificationRow& row : r.rows) {
    if (fragmentation)
      std::snprintf(buf, sizeof buf, "%.10g,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g", row.energy,
                    row.broken, row.t10, row.t4, row.t2, row.t10_model, row.t4_model, row.t2_model, row.t10_se,
                    row.t4_se, row.t2_se);
    else
      std::snprintf(buf, sizeof buf, "%.10g,%d,%.10g,%.10g,%.10g,%.10g", row.energy, row.n_particles, row.simulated,
                    row.analytical, row.band_low, row.band_high);
    out << buf;
    if (rigid) {
      std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g,%.10g", row.analytical_rigid, row.rigid_band_low,
                    row.rigid_band_high, ratio_to_p0(row));
      out << buf;
    }
    if (fragmentation) {
      std::snprintf(buf, sizeof buf, ",%.10g", row.analytical);
      out << buf;
    }
    out << ',' << verdict_name(row_verdict(c.type, row)) << '\n';
  }
  if (!out) throw std::runtime_error("verification: error writing " + path);
}

/// The analytical curve at 61 log-spaced energies over the case's range (x 1/1.5 .. x 1.5), averaged
/// over the actual particles, for the plot: verification_curve.csv.
void write_curve_csv(const VerificationCase& c, const VerificationResult& r, const std::string& path) {
  const MaterialProperties& ore = c.materials.materials[c.material].props;
  const breakage::TavaresParameters& tp = ore.tavares;  // fragmentation only (a Tavares ore)
  const bool fragmentation = c.type == VerificationType::drop_weight_fragmentation;
  if (c.type == VerificationType::repeated_impacts || r.particles.empty()) return;
  std::ofstream out(path);
  if (!out) return;
  const bool single = c.type == VerificationType::single_impact;
  out << (fragmentation ? "energy_J_per_kg,t10_model,t4_model,t2_model" : "energy_J_per_kg,analytical")
      << (single ? ",analytical_rigid" : "") << '\n';
  const double lo = c.energies.front() / 1.5, hi = c.energies.back() * 1.5;
  char buf[160];
  for (int k = 0; k <= 60; ++k) {
    const double e = lo * std::pow(hi / lo, k / 60.0);
    double p_sum = 0, w_sum = 0, t[3] = {0, 0, 0}, rigid_sum = 0;
    for (const ParticleOutcome& p : r.particles) {
      const double p0 = fresh_broken(ore, p.size, e);
      p_sum += p0;
      if (single) rigid_sum += fresh_broken(ore, p.size, p.rigid_share * e);
      if (!fragmentation) continue;
      const double t10 = breakage::ufrj_t10(tp, e, p.size), w = p0 * p.mass;
      w_sum += w;
      t[0] += w * t10;
      t[1] += w * breakage::tn_from_t10(tp, 3, t10);
      t[2] += w * breakage::tn_from_t10(tp, 2, t10);
    }
    if (fragmentation)
      std::snprintf(buf, sizeof buf, "%.8g,%.8g,%.8g,%.8g", e, t[0] / w_sum, t[1] / w_sum, t[2] / w_sum);
    else if (single)
      std::snprintf(buf, sizeof buf, "%.8g,%.8g,%.8g", e, p_sum / r.particles.size(), rigid_sum / r.particles.size());
    else
      std::snprintf(buf, sizeof buf, "%.8g,%.8g", e, p_sum / r.particles.size());
    out << buf << '\n';
  }
}

void write_particles_csv(const VerificationCase& c, const VerificationResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("verification: cannot write " + path);
  const bool fragmentation = c.type == VerificationType::drop_weight_fragmentation;
  const bool single = c.type == VerificationType::single_impact;
  out << "id,energy_index,energy_J_per_kg,size_m,mass_kg,fracture_energy_J_per_kg,peak_strain_energy_J_per_kg,broken"
      << (fragmentation ? ",t10,t4,t2,progeny_mass_kg" : "") << (single ? ",rigid_share" : "") << '\n';
  char buf[320];
  for (const ParticleOutcome& p : r.particles) {
    int n = std::snprintf(buf, sizeof buf, "%lld,%d,%.10g,%.10g,%.10g,%.10g,%.10g,%d", static_cast<long long>(p.id),
                          p.energy_index, p.energy, p.size, p.mass, p.fracture_energy, p.peak, p.broken ? 1 : 0);
    if (fragmentation && p.progeny_mass > 0)
      std::snprintf(buf + n, sizeof buf - n, ",%.10g,%.10g,%.10g,%.10g", p.t10, p.t4, p.t2, p.progeny_mass);
    else if (fragmentation)
      std::snprintf(buf + n, sizeof buf - n, ",,,,");  // not broken: no progeny
    else if (single)
      std::snprintf(buf + n, sizeof buf - n, ",%.10g", p.rigid_share);
    out << buf << '\n';
  }
}

/// Drop weight: ledger.csv, one row per original (DropWeightLedger): the terms in J, then the
/// shares of E0 (the weight's kinetic energy at first touch).
void write_ledger_csv(const VerificationResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("verification: cannot write " + path);
  out << "id,energy_index,energy_J_per_kg,size_m,mass_kg,broken,touched,weight_ke_touch_J,particle_ke_touch_J,"
         "peak_time_s,stored_J,stored_share,stored_contacts_J,stored_top_share,stored_bottom_share,steel_share,"
         "tangential_spring_share,particle_translational_share,particle_rotational_share,weight_translational_share,"
         "weight_lateral_share,weight_rotational_share,gravity_work_share,absorbed_share,normal_work_share,"
         "normal_dissipation_share,friction_share,residual_share,particle_turn_rad,weight_turn_rad,contacts,rebounded,"
         "rebound_share\n";
  char buf[1024];
  for (const ParticleOutcome& p : r.particles) {
    const DropWeightLedger& L = p.ledger;
    std::snprintf(buf, sizeof buf,
                  "%lld,%d,%.10g,%.10g,%.10g,%d,%d,%.10g,%.10g,%.6g,%.10g,%.8g,%.10g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,"
                  "%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.8g,%.6g,%.6g,%d,%d,%.8g\n",
                  static_cast<long long>(p.id), p.energy_index, p.energy, p.size, p.mass, p.broken ? 1 : 0,
                  L.touched ? 1 : 0, L.weight_ke_touch, L.particle_ke_touch, L.peak_time, L.stored, L.share(L.stored),
                  L.stored_contacts, L.share(L.stored_top), L.share(L.stored_bottom), L.share(L.steel),
                  L.share(L.tangential_spring), L.share(L.particle_translational), L.share(L.particle_rotational),
                  L.share(L.weight_translational), L.share(L.weight_lateral), L.share(L.weight_rotational),
                  L.share(L.gravity_work), L.share(L.absorbed), L.share(L.normal_work), L.share(L.normal_dissipation),
                  L.share(L.friction), L.share(L.residual), L.particle_turn, L.weight_turn, L.contacts,
                  L.rebounded ? 1 : 0, L.share(L.rebound));
    out << buf;
  }
  if (!out) throw std::runtime_error("verification: error writing " + path);
}

/// The run as a whole (quantity,value rows): what scripts/verify puts beside each case's table.
void write_summary_csv(const VerificationCase& c, const VerificationResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("verification: cannot write " + path);
  int failed = 0, reported = 0;
  for (const VerificationRow& row : r.rows) {
    const Verdict v = row_verdict(c.type, row);
    failed += v == Verdict::fail;
    reported += v == Verdict::reported;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "quantity,value\ncase,%s\ntype,%s\nmaterial,%s\nthreads,%d\nrows,%zu\nrows_failed,%d\n"
                "rows_reported,%d\nsteps,%lld\nsimulated_time_s,%.6g\nwall_time_s,%.6g\nbreakage_events,%lld\n"
                "breakage_host_time_s,%.6g\nbreakage_host_share_percent,%.4g\n",
                c.name.c_str(), type_name(c.type), c.materials.materials[c.material].name.c_str(),
                Kokkos::DefaultExecutionSpace().concurrency(), r.rows.size(), failed, reported, r.steps,
                r.simulated_time, r.wall_seconds, r.breakage_events, r.breakage_host_seconds,
                percent_of(r.breakage_host_seconds, r.wall_seconds));
  out << buf;
  if (!out) throw std::runtime_error("verification: error writing " + path);
}

void print_table(const VerificationCase& c, const VerificationResult& r) {
  const bool fragmentation = c.type == VerificationType::drop_weight_fragmentation;
  const bool repeated = c.type == VerificationType::repeated_impacts;
  std::printf("oredem verification %s (%s, %s): %lld steps, %.4g s simulated, dt %.3g..%.3g s, %.1f s wall time\n",
              c.name.c_str(), type_name(c.type), c.materials.materials[c.material].name.c_str(), r.steps,
              r.simulated_time, r.timestep_first, r.timestep_last, r.wall_seconds);
  std::printf("  %lld breakage events; host time replacing broken particles %.3g s (%.1f%% of the wall time)\n",
              r.breakage_events, r.breakage_host_seconds,
              percent_of(r.breakage_host_seconds, r.wall_seconds));
  if (fragmentation) {
    // Simulated +- its standard error (over the broken originals), then the model.
    // Verdict: t4 and t2 within 25% of the model where P0 >= 0.5 (E >= E50) and the model's t2 > 5%.
    std::printf("  %10s %5s %6s %6s %14s %8s %14s %8s %14s %8s  %s\n", "E J/kg", "n", "broken", "P0", "t10 +- se",
                "t10_mod", "t4 +- se", "t4_mod", "t2 +- se", "t2_mod", "verdict");
    for (const VerificationRow& row : r.rows)
      std::printf("  %10.4g %5d %6d %6.3f %7.3f +-%5.2f %8.3f %7.3f +-%5.2f %8.3f %7.3f +-%5.2f %8.3f  %s%s\n",
                  row.energy, row.n_particles, row.broken, row.analytical, row.t10, row.t10_se, row.t10_model, row.t4,
                  row.t4_se, row.t4_model, row.t2, row.t2_se, row.t2_model, verdict_name(row_verdict(c.type, row)),
                  row.uncut ? "  (some uncut)" : "");
  } else {
    const bool rigid = has_rigid_reference(c.type);
    // The verdict is against the decided reference: the rigid-body share's for impacts, P0(E) for
    // the drop weight; impacts show P0(E) beside it, with simulated / P0(E).
    std::printf("  %10s %5s %5s %6s %9s %10s %16s%s  %s\n", repeated ? "drop" : "E J/kg", "n", "broken", "sim",
                rigid ? "P0(E)" : "analytical", "", "99% band", rigid ? "  sim/P0   rigid-body share of E: analytical, band" : "",
                "verdict");
    for (const VerificationRow& row : r.rows) {
      std::printf("  %10.4g %5d %5d %6.3f %9.3f %10s [%.3f, %.3f]", repeated ? double(row.drop) : row.energy,
                  row.n_particles, row.broken, row.simulated, row.analytical, row.in_band() ? "in band" : "OUT",
                  row.band_low, row.band_high);
      if (rigid)
        std::printf("  %6.3f   %9.3f %10s [%.3f, %.3f]", ratio_to_p0(row), row.analytical_rigid,
                    row.in_rigid_band() ? "in band" : "OUT", row.rigid_band_low, row.rigid_band_high);
      std::printf("  %s\n", verdict_name(row_verdict(c.type, row)));
    }
  }
}

}  // namespace

void write_verification_files(const VerificationCase& c, VerificationResult& r, const std::string& dir) {
  r.csv = (fs::path(dir) / "verification.csv").string();
  write_csv(c, r, r.csv);
  write_particles_csv(c, r, (fs::path(dir) / "particles.csv").string());
  write_curve_csv(c, r, (fs::path(dir) / "verification_curve.csv").string());
  write_summary_csv(c, r, (fs::path(dir) / "summary.csv").string());
  if (c.type == VerificationType::drop_weight) write_ledger_csv(r, (fs::path(dir) / "ledger.csv").string());
}

void print_verification_table(const VerificationCase& c, const VerificationResult& r) { print_table(c, r); }

}  // namespace oredem::verification

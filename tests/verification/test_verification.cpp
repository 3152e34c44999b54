// The breakage verification suite: the CI versions of cases/verification/ run as DEM and held to
// the references the spec decides (BREAKAGE_MODEL.md section 5, row_verdict): single and repeated
// impacts to the rigid-body stored-energy reference, the drop weight to P0(E), fragmentation to
// the UFRJ t4 and t2 within 25% at and above E50. Each within an exact binomial band (or the 25%
// bar), so each can fail. Registered on 2 OpenMP threads only (tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "cases/verification/driver/Verification.hpp"
#include "breakage/AbT10.hpp"
#include "breakage/FractureEnergy.hpp"
#include "core/ShapeGenerators.hpp"
#include "io/CaseReader.hpp"

using namespace oredem;
using namespace oredem::verification;

namespace {

std::string case_path(const std::string& name) {
  return std::string(OREDEM_SOURCE_DIR) + "/cases/verification/" + name;
}

VerificationResult run_case(const std::string& name) {
  const VerificationCase c = read_verification_case(case_path(name));
  VerificationOptions o;
  o.out_dir = "verification_out/" + c.name;
  o.quiet = true;
  o.plot = false;
  const auto t0 = std::chrono::steady_clock::now();
  VerificationResult r = run_verification(c, o);
  std::printf("  [%s: %.1f s]\n", name.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

/// \brief \p text with the first \p from replaced by \p to (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

/// \brief The rows of a CSV file with a header line, as column -> text (no quoting: oredem's own CSVs).
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    return cells;
  };
  std::string line;
  REQUIRE(std::getline(in, line));
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    REQUIRE(cells.size() == header.size());
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

/// Which analytical value a check holds the rows to: P0 at the full energy, or the rigid-body
/// reference (VerificationRow::analytical_rigid), which lies below it.
enum class Reference { full_energy, rigid_body };

std::string table(const VerificationResult& r, Reference ref = Reference::full_energy) {
  const bool rigid = ref == Reference::rigid_body;
  std::ostringstream s;
  for (const VerificationRow& row : r.rows)
    s << "E " << row.energy << " drop " << row.drop << ": " << row.broken << "/" << row.n_particles << " = "
      << row.simulated << (rigid ? ", rigid-body analytical " : ", analytical ")
      << (rigid ? row.analytical_rigid : row.analytical) << ", band [" << (rigid ? row.rigid_band_low : row.band_low)
      << ", " << (rigid ? row.rigid_band_high : row.band_high) << "]"
      << ((rigid ? row.in_rigid_band() : row.in_band()) ? "" : " OUT") << "\n";
  return s.str();
}

/// Every row (at least one) of at least 96 particles within the band about \p ref.
void check_in_band(const VerificationResult& r, Reference ref = Reference::full_energy) {
  INFO(table(r, ref));
  REQUIRE(!r.rows.empty());
  for (const VerificationRow& row : r.rows) {
    INFO("E " << row.energy << " J/kg, drop " << row.drop << ": " << row.broken << " of " << row.n_particles);
    CHECK(row.n_particles >= 96);
    if (ref == Reference::full_energy) {
      CHECK(row.in_band());
    } else {
      CHECK(row.analytical_rigid < row.analytical);
      CHECK(row.in_rigid_band());
    }
    // The same verdict as the report's (scripts/verify), whose rules the two impact types share.
    CHECK(row_verdict(ref == Reference::full_energy ? VerificationType::drop_weight : VerificationType::single_impact,
                      row) == Verdict::pass);
  }
}

/// 1 / m_eff - 1 / m = u^T I_w^-1 u for u = r x z, with the world-frame inertia tensor I_w = R diag(I)
/// R^T inverted by cofactors: the world-frame computation, against the body-frame diagonal one.
double world_frame_inverse_mass_term(const Quat& q, const Vec3& inertia, const Vec3& u) {
  const Vec3 e[3] = {rotate(q, Vec3{1, 0, 0}), rotate(q, Vec3{0, 1, 0}), rotate(q, Vec3{0, 0, 1})};
  const double moments[3] = {inertia.x, inertia.y, inertia.z};
  double m[3][3] = {};
  for (int k = 0; k < 3; ++k) {
    const double c[3] = {e[k].x, e[k].y, e[k].z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] += moments[k] * c[a] * c[b];
  }
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  double inv[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const int a1 = (b + 1) % 3, a2 = (b + 2) % 3, b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      inv[a][b] = (m[a1][b1] * m[a2][b2] - m[a1][b2] * m[a2][b1]) / det;
    }
  const double v[3] = {u.x, u.y, u.z};
  double sum = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) sum += v[a] * inv[a][b] * v[b];
  return sum;
}
}  // namespace

TEST_CASE("rigid-body share of a vertex impact against a plate", "[verification][single_impact]") {
  const double lx = 0.010, ly = 0.014, lz = 0.020, density = 2700, y_ore = 5e8, y_steel = 1e11;
  const ConvexPolyhedron box = make_box(lx, ly, lz);
  const double mass = density * lx * ly * lz;
  const Vec3 inertia{mass / 12 * (ly * ly + lz * lz), mass / 12 * (lx * lx + lz * lz), mass / 12 * (lx * lx + ly * ly)};
  const double springs = y_steel / (y_ore + y_steel);
  SECTION("a corner straight below the centre stores the springs' share of E") {
    // The body diagonal (lx, ly, lz) turned onto -z: that corner is lowest, with no lever arm.
    const Vec3 a = normalized(Vec3{lx, ly, lz}), b{0, 0, -1};
    const Quat q = Quat::from_axis_angle(cross(a, b), std::acos(dot(a, b)));
    CHECK(rigid_impact_share(box, q, mass, inertia, y_ore, y_steel) == Approx(springs).epsilon(1e-12));
  }
  SECTION("a generic orientation: the body-frame formula equals the world-frame one") {
    double lowest = 1;
    for (const double angle : {0.4, 1.1, 2.3}) {
      const Quat q = Quat::from_axis_angle(Vec3{1, 2, 3}, angle);
      Vec3 r{0, 0, 1e300};  // the lowest of the eight corners
      for (int k = 0; k < 8; ++k) {
        const Vec3 c = rotate(q, Vec3{(k & 1 ? 0.5 : -0.5) * lx, (k & 2 ? 0.5 : -0.5) * ly, (k & 4 ? 0.5 : -0.5) * lz});
        if (c.z < r.z) r = c;
      }
      const double expected = 1 / (1 / mass + world_frame_inverse_mass_term(q, inertia, cross(r, Vec3{0, 0, 1}))) / mass * springs;
      INFO("angle " << angle);
      CHECK(rigid_impact_share(box, q, mass, inertia, y_ore, y_steel) == Approx(expected).epsilon(1e-10));
      CHECK(expected < springs);
      lowest = std::min(lowest, expected);
    }
    CHECK(lowest < 0.8 * springs);  // an off-centre corner among them: a real lever arm
  }
}

TEST_CASE("exact binomial bands", "[verification][band]") {
  // Binomial(100, 0.5): P(X <= 36) = 0.0033, P(X <= 37) = 0.0060; P(X <= 62) = 0.9940, P(X <= 63) = 0.9967.
  CHECK(binomial_band(100, 0.5, 0.01) == std::make_pair(37, 63));
  CHECK(binomial_band(96, 0.0, 0.01) == std::make_pair(0, 0));
  CHECK(binomial_band(96, 1.0, 0.01) == std::make_pair(96, 96));
  // Bonferroni: a smaller alpha gives a band at least as wide.
  const auto a = binomial_band(96, 0.3, 0.01), b = binomial_band(96, 0.3, 0.002);
  CHECK(b.first <= a.first);
  CHECK(b.second >= a.second);
  // Binomial(20, 0.1): P(X = 0) = 0.1216 > 0.005, so the lower end is 0; P(X <= 6) = 0.9976 >= 0.995.
  CHECK(binomial_band(20, 0.1, 0.01) == std::make_pair(0, 6));
}

TEST_CASE("verification case files: errors name the file, the line and the key", "[verification][case]") {
  const std::string base = std::string(OREDEM_SOURCE_DIR) + "/cases/verification";
  const std::string good =
      "materials_file: ../materials.yaml\n"  // 1
      "verification:\n"                      // 2
      "  type: single_impact\n"              // 3
      "  material: copper_ore\n"             // 4
      "  size_range: [4.75, 6.3 mm]\n"       // 5
      "  energies: [100, 200 J/kg]\n"        // 6
      "  particles_per_energy: 96\n"         // 7
      "  min_size: 0.55 mm\n";               // 8
  const VerificationCase c = read_verification_string(good, "good.yaml", base);
  CHECK(c.type == VerificationType::single_impact);
  CHECK(c.size_min == Approx(4.75e-3));
  CHECK(c.size_max == Approx(6.3e-3));
  REQUIRE(c.energies.size() == 2);
  CHECK(c.energies[1] == Approx(200));
  CHECK(c.min_size == Approx(0.55e-3));
  CHECK(!c.replace_broken);

  auto error_of = [&](const std::string& text) -> io::CaseError {
    try {
      read_verification_string(text, "bad.yaml", base);
    } catch (const io::CaseError& e) {
      return e;
    }
    FAIL("no error for:\n" << text);
    return io::CaseError("", 0, "", "");
  };
  auto replace = [&](const std::string& from, const std::string& to) { return replaced(good, from, to); };
  {
    const io::CaseError e = error_of(replace("  min_size: 0.55 mm\n", "  min_size: 0.55 J\n"));
    CHECK(e.file() == "bad.yaml");
    CHECK(e.line() == 8);
    CHECK(e.key() == "verification.min_size");
  }
  {
    const io::CaseError e = error_of(replace("  type: single_impact\n", "  type: single_impacts\n"));
    CHECK(e.line() == 3);
    CHECK(e.key() == "verification.type");
    CHECK(std::string(e.what()).find("did you mean 'single_impact'") != std::string::npos);
  }
  {
    const io::CaseError e = error_of(replace("  energies: [100, 200 J/kg]\n", "  energies: [300, 200 J/kg]\n"));
    CHECK(e.line() == 6);
    CHECK(e.key() == "verification.energies");
  }
  {
    const io::CaseError e = error_of(good + "  particle_per_energy: 5\n");
    CHECK(e.line() == 9);
    CHECK(std::string(e.what()).find("particles_per_energy") != std::string::npos);
  }
  {
    const io::CaseError e = error_of(replace("  material: copper_ore\n", "  material: steel\n"));
    CHECK(e.line() == 4);
    CHECK(e.key() == "verification.material");
  }
  {
    const io::CaseError e = error_of(replace("  min_size: 0.55 mm\n", ""));
    CHECK(e.line() == 2);
    CHECK(e.key() == "verification.min_size");
  }
  {
    // Only a particle on an anvil can rest on a face; drop weight cases rest by default.
    const io::CaseError e = error_of(good + "  orientation: resting\n");
    CHECK(e.line() == 9);
    CHECK(e.key() == "verification.orientation");
    CHECK(!c.resting);
    const VerificationCase dw = read_verification_string(replace("  type: single_impact\n", "  type: drop_weight\n"),
                                                         "dw.yaml", base);
    CHECK(dw.resting);
    const VerificationCase dw_random = read_verification_string(
        replace("  type: single_impact\n", "  type: drop_weight\n") + "  orientation: random\n", "dw.yaml", base);
    CHECK(!dw_random.resting);
    const io::CaseError bad = error_of(good + "  orientation: upright\n");
    CHECK(bad.line() == 9);
  }
  {
    // stations_per_run: fragmentation only, a positive integer.
    const io::CaseError e = error_of(good + "  stations_per_run: 10\n");
    CHECK(e.line() == 9);
    CHECK(e.key() == "verification.stations_per_run");
    const std::string frag = replace("  type: single_impact\n", "  type: drop_weight_fragmentation\n");
    CHECK(read_verification_string(frag, "f.yaml", base).stations_per_run == 96);
    CHECK(read_verification_string(frag + "  stations_per_run: 12\n", "f.yaml", base).stations_per_run == 12);
    const io::CaseError zero = error_of(frag + "  stations_per_run: 0\n");
    CHECK(zero.line() == 9);
    CHECK(zero.key() == "verification.stations_per_run");
  }
  // Every shipped case parses (every file of cases/verification), and the single impacts of the
  // spec's populations are there, with x_min = d / 10 of their mean size.
  int shipped = 0;
  for (const auto& entry : std::filesystem::directory_iterator(case_path(""))) {
    if (entry.path().extension() != ".yaml") continue;
    ++shipped;
    INFO(entry.path().string());
    CHECK_NOTHROW(read_verification_case(entry.path().string()));
  }
  CHECK(shipped >= 19);
  for (const char* name : {"single_impact.yaml", "single_impact_granulite.yaml", "single_impact_limestone_1.yaml",
                           "single_impact_limestone_2.yaml", "single_impact_copper_2mm.yaml",
                           "single_impact_copper_28.9mm.yaml"}) {
    INFO(name);
    const VerificationCase c = read_verification_case(case_path(name));
    CHECK(c.type == VerificationType::single_impact);
    CHECK(c.particles_per_energy >= 96);
    CHECK(c.energies.size() == 5);
    CHECK(c.min_size == Approx(0.1 * 0.5 * (c.size_min + c.size_max)).epsilon(0.05));
  }
}

// Single impact: the same particles as rigid bodies, each breaking with P0(d, s E) at the share s
// of E it stores in its drawn orientation (rigid_impact_share). A rigid polyhedron turns during the
// contact and stores less than E, so P0(E) itself is only reported beside it (ratio_to_p0). The
// DEM may lie a little above this reference at the higher energies: s is the share at the instant
// the lowest vertex touches, a lower bound (a particle that turns, or that a second vertex stops,
// stores more). Numbers for this and other seeds: cases/verification/RESULTS.md.
TEST_CASE("single impact: breakage probability within the binomial band of rigid particles' P0 at their energy share",
          "[verification][single_impact]") {
  const VerificationResult r = run_case("single_impact_ci.yaml");
  REQUIRE(r.rows.size() == 5);
  check_in_band(r, Reference::rigid_body);
  for (std::size_t k = 1; k < r.rows.size(); ++k) CHECK(r.rows[k].analytical_rigid > r.rows[k - 1].analytical_rigid);
  // Every original has its share, at most the springs' split Y_w / (Y_i + Y_w) (a vertex straight
  // below the centre) and above the smallest a box-like body can give.
  const VerificationCase c = read_verification_case(case_path("single_impact_ci.yaml"));
  const double y_ore = c.materials.materials[c.material].props.young_modulus;
  const double y_plate = c.materials.materials[c.plate_material].props.young_modulus;
  for (const ParticleOutcome& p : r.particles) {
    CHECK(p.rigid_share > 0.2);
    CHECK(p.rigid_share <= y_plate / (y_ore + y_plate) * (1 + 1e-12));
  }
  // verification.csv carries P0(E), simulated / P0(E) and the verdict of every row.
  const std::vector<std::map<std::string, std::string>> csv = read_csv(r.csv);
  REQUIRE(csv.size() == r.rows.size());
  for (std::size_t k = 0; k < csv.size(); ++k) {
    INFO("row " << k);
    CHECK(std::stod(csv[k].at("ratio_to_p0")) == Approx(r.rows[k].simulated / r.rows[k].analytical).epsilon(1e-9));
    CHECK(csv[k].at("verdict") == "pass");
  }
}

// Drop weight: the particle lies on a stable face (the one it tips onto from its random
// orientation) and the weight squeezes it, so it stores about all of E: P0(E) is the reference.
TEST_CASE("drop weight: breakage probability of 5.5 mm copper ore within the binomial band of P0",
          "[verification][drop_weight]") {
  check_in_band(run_case("drop_weight_ci.yaml"));
}

// Repeated impacts: each drop at the share of E a rigid particle stores in a fresh random
// orientation, damaged by that energy when it survives (breakage::varying_impacts_broken, averaged
// over 1600 orientation sequences drawn apart from the run's). Gamma 2.5 and 10 bracket the
// damage constant: a damage rule applied at the wrong energy, or not at all, moves the curve out.
TEST_CASE("repeated impacts: cumulative broken within the binomial band of rigid particles at their energy shares",
          "[verification][repeated_impacts]") {
  SECTION("copper") { check_in_band(run_case("repeated_impacts_copper_ci.yaml"), Reference::rigid_body); }
  SECTION("limestone #1") { check_in_band(run_case("repeated_impacts_limestone_ci.yaml"), Reference::rigid_body); }
  SECTION("limestone #1, gamma 2.5") { check_in_band(run_case("repeated_impacts_limestone_gamma2.5_ci.yaml"), Reference::rigid_body); }
  SECTION("limestone #1, gamma 10") { check_in_band(run_case("repeated_impacts_limestone_gamma10_ci.yaml"), Reference::rigid_body); }
}

TEST_CASE("row verdicts follow the decided references", "[verification][verdict]") {
  VerificationRow row;
  row.n_particles = 100;
  row.broken = 40;
  row.analytical = 0.6;  // P0(E): the 40 broken are below its band
  row.band_low = 0.47;
  row.band_high = 0.73;
  row.analytical_rigid = 0.42;
  row.rigid_band_low = 0.29;
  row.rigid_band_high = 0.55;
  CHECK(row_verdict(VerificationType::single_impact, row) == Verdict::pass);
  CHECK(row_verdict(VerificationType::repeated_impacts, row) == Verdict::pass);
  CHECK(row_verdict(VerificationType::drop_weight, row) == Verdict::fail);
  row.broken = 60;
  CHECK(row_verdict(VerificationType::drop_weight, row) == Verdict::pass);
  CHECK(row_verdict(VerificationType::single_impact, row) == Verdict::fail);
  CHECK(ratio_to_p0(VerificationRow{}) != ratio_to_p0(VerificationRow{}));  // NaN where P0 is 0

  // Fragmentation: barred at P0 >= 0.5 where the model's t2 exceeds 5%, each of t4 and t2 within 25%.
  VerificationRow f;
  f.analytical = 0.5;
  f.t4_model = 10;
  f.t2_model = 30;
  f.t4 = 12.4;
  f.t2 = 22.6;
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::pass);
  f.t4 = 12.6;
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::fail);
  f.t4 = 10;
  f.t2 = 22.4;
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::fail);
  f.t2 = std::nan("");  // nothing broke: a barred row with no progeny fails
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::fail);
  f.analytical = 0.49;  // below E50: reported whatever the values
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::reported);
  f.analytical = 0.9;
  f.t2 = 30;
  f.t2_model = 5;
  CHECK(row_verdict(VerificationType::drop_weight_fragmentation, f) == Verdict::reported);
}

// Fragmentation runs one simulation per energy (cases/verification/driver/Verification.cpp). The runs must still make
// one population: the originals drawn as in a single simulation (compared with the drop weight
// probability case of the same seed, which draws them in one), ids that run on from one run to the
// next (so no two originals share an id, and with it a fracture-energy draw or a cut), and the
// same result on a second run. Small (2 per energy) so that it runs in CI.
TEST_CASE("drop weight fragmentation: one run per energy, one population", "[verification][fragmentation_runs]") {
  const std::string base = std::string(OREDEM_SOURCE_DIR) + "/cases/verification";
  const std::string text =
      "materials_file: ../materials.yaml\n"
      "verification:\n"
      "  type: drop_weight_fragmentation\n"
      "  material: copper_ore\n"
      "  size_range: [4.75 mm, 6.30 mm]\n"
      "  energies: [250, 1500 J/kg]\n"
      "  particles_per_energy: 2\n"
      "  seed: 13\n"
      "  min_size: 0.25 mm\n"
      "  plate_material: steel\n"
      "  weight_mass_ratio: 50\n";
  VerificationOptions o;
  o.quiet = true;
  o.plot = false;
  o.out_dir = "verification_out/fragmentation_runs";
  const VerificationCase c = read_verification_string(text, "fragmentation_runs.yaml", base);
  const VerificationResult a = run_verification(c, o);
  const VerificationResult b = run_verification(c, o);
  REQUIRE(a.rows.size() == 2);
  REQUIRE(a.particles.size() == 4);
  REQUIRE(a.breakage_events > 0);  // fragments were made, and took ids, in the first run
  // Ids: distinct, and the second energy's after every id the first run gave out (its two
  // originals, their weights and the fragments).
  CHECK(a.particles[0].id == 0);
  CHECK(a.particles[1].id == 1);
  CHECK(a.particles[2].id > 3);
  CHECK(a.particles[3].id == a.particles[2].id + 1);
  // Each original's fracture energy is the draw keyed by its own id (so distinct ids, distinct draws).
  const breakage::TavaresParameters& ore = c.materials.materials[c.material].props.tavares;
  for (const ParticleOutcome& q : a.particles) {
    INFO("original id " << q.id);
    CHECK(q.fracture_energy ==
          breakage::fracture_energy_quantile(ore, breakage::counter_uniform(c.seed, static_cast<std::uint64_t>(q.id)), q.size));
  }
  // The same originals as the single-simulation draw.
  const VerificationCase probability =
      read_verification_string(replaced(text, "drop_weight_fragmentation", "drop_weight"), "p.yaml", base);
  VerificationOptions po = o;
  po.out_dir = "verification_out/fragmentation_runs_probability";
  const VerificationResult p = run_verification(probability, po);
  REQUIRE(p.particles.size() == 4);
  for (int k = 0; k < 4; ++k) {
    INFO("original " << k);
    CHECK(a.particles[k].size == p.particles[k].size);
    CHECK(a.particles[k].mass == p.particles[k].mass);
    CHECK(a.particles[k].energy == p.particles[k].energy);
  }
  // Reproducible: the second run gives the same, bit for bit.
  CHECK(b.steps == a.steps);
  CHECK(b.breakage_events == a.breakage_events);
  for (int k = 0; k < 2; ++k) {
    INFO("E " << a.rows[k].energy);
    CHECK(b.rows[k].broken == a.rows[k].broken);
    CHECK((b.rows[k].t2 == a.rows[k].t2 || (std::isnan(a.rows[k].t2) && std::isnan(b.rows[k].t2))));
    CHECK((b.rows[k].t4 == a.rows[k].t4 || (std::isnan(a.rows[k].t4) && std::isnan(b.rows[k].t4))));
  }
  for (int k = 0; k < 4; ++k) CHECK(b.particles[k].peak == a.particles[k].peak);

  // Per original (particles.csv): a broken original's progeny (fragments plus tracked fines) has
  // its mass (the cells partition it: 1e-10 relative in volume, tests/fragmenter), and each row's
  // t_n is the progeny-mass-weighted mean of its originals' t_n, with the ratio estimator's
  // standard error, both recomputed here from the per-original values.
  int rows_with_se = 0;
  auto check_progeny = [&](const VerificationResult& v) {
    for (int k = 0; k < 2; ++k) {
      INFO("E " << v.rows[k].energy);
      double m = 0, w2 = 0, w4 = 0;
      int broken = 0;
      for (const ParticleOutcome& q : v.particles) {
        if (q.energy_index != k) continue;
        if (!q.broken) {
          CHECK(q.progeny_mass == 0);
          CHECK(std::isnan(q.t2));
          continue;
        }
        ++broken;
        CHECK(q.progeny_mass == Approx(q.mass).epsilon(1e-9));
        CHECK(q.t2 >= q.t4);
        CHECK(q.t4 >= q.t10);
        m += q.progeny_mass;
        w2 += q.progeny_mass * q.t2;
        w4 += q.progeny_mass * q.t4;
      }
      REQUIRE(broken == v.rows[k].broken);
      REQUIRE(v.rows[k].uncut == 0);  // every broken original was cut: each has progeny
      if (broken == 0) continue;
      CHECK(v.rows[k].t2 == Approx(w2 / m).epsilon(1e-12));
      CHECK(v.rows[k].t4 == Approx(w4 / m).epsilon(1e-12));
      if (broken < 2) {
        CHECK(std::isnan(v.rows[k].t2_se));
        continue;
      }
      ++rows_with_se;
      double ss = 0;
      for (const ParticleOutcome& q : v.particles)
        if (q.energy_index == k && q.broken) ss += std::pow(q.progeny_mass * (q.t2 - v.rows[k].t2), 2);
      CHECK(v.rows[k].t2_se == Approx(std::sqrt(ss * broken / (broken - 1)) / m).epsilon(1e-9));
    }
  };
  check_progeny(a);

  // One station per run (stations_per_run: 1): four runs, ids still running on, the same originals.
  const VerificationCase single = read_verification_string(text + "  stations_per_run: 1\n", "single.yaml", base);
  CHECK(single.stations_per_run == 1);
  VerificationOptions so = o;
  so.out_dir = "verification_out/fragmentation_runs_single";
  const VerificationResult one = run_verification(single, so);
  REQUIRE(one.particles.size() == 4);
  CHECK(one.particles[0].id == 0);
  for (int k = 1; k < 4; ++k) {
    INFO("original " << k);
    CHECK(one.particles[k].id >= one.particles[k - 1].id + 2);  // after the last run's original and weight
    CHECK(one.particles[k].size == p.particles[k].size);
    CHECK(one.particles[k].mass == p.particles[k].mass);
  }
  check_progeny(one);
  CHECK(rows_with_se > 0);  // stations_per_run 1: both originals of 1500 J/kg broke
}

// Fragmentation, barred as the spec decides (row_verdict): t4 and t2 of the broken originals'
// progeny within 25% of the UFRJ model (3.23), (3.26). The CI case holds one energy above E50
// (750 J/kg) at x_min = d/10; its file says why only that one and why that x_min leaves t4 and t2
// as they are. The full-size case bars every energy from E50 up (scripts/verify).
// Power: 288 originals, about 170 broken; the standard error of t4 is about 0.6 percentage points
// and of t2 about 1.3, against 25% bars of 2.2 pp (t4) and 6.5 pp (t2), so a deviation of 25% plus
// two standard errors fails with probability about 0.98. Progeny at the primary breakage function
// alone (no re-breakage: t4 about 3%, t2 about 13%) fails, and so does a cut whose progeny is
// truncated at x_min as well as at r_b d (t4 6.7% against 9.0%, measured before that was mended).
// The bar is close for t2: the DEM's t2 here lies 13% (full size) to 21% (this case) below the
// model (cases/verification/RESULTS.md), so a change that moves it out is worth a look, not a
// wider bar.
TEST_CASE("drop weight fragmentation: t4 and t2 follow the UFRJ model within 25% at and above E50",
          "[verification][fragmentation]") {
  const VerificationResult r = run_case("drop_weight_fragmentation_ci.yaml");
  std::ostringstream s;
  for (const VerificationRow& row : r.rows)
    s << "E " << row.energy << ": " << row.broken << "/" << row.n_particles << " broken (P0 " << row.analytical
      << "), t4 " << row.t4 << " +- " << row.t4_se << " (" << row.t4_model << "), t2 " << row.t2 << " +- " << row.t2_se
      << " (" << row.t2_model << ")\n";
  INFO(s.str());
  REQUIRE(r.rows.size() == 1);
  for (const VerificationRow& row : r.rows) {
    INFO("E " << row.energy << " J/kg");
    CHECK(row.n_particles >= 288);
    CHECK(row.uncut == 0);
    CHECK(row.analytical >= 0.5);  // every energy of the case is barred, none only reported
    CHECK(row_verdict(VerificationType::drop_weight_fragmentation, row) == Verdict::pass);
  }
}

// The Ab-t10 model (spec section 6, breakage/AbT10.hpp; material cases/materials_ab_t10.yaml): the
// DEM decides at the end of each stressing event, with the conditional probability of (3.39) at the
// peak E_cs, so the fraction broken follows (3.39) at the energy each particle stores. Held, like
// the Tavares cases, to the rigid-body reference: each particle at the share of E it stores in its
// orientation (single impact), each drop at the share of a fresh random orientation (repeated
// impacts, breakage::varying_impacts_broken for Ab-t10: E_cum = sum of max(0, s_k E - E_min)).
// Measured with the shipped seeds (2 threads): single impact 14, 32, 57, 72, 87 of 96 broken at
// 200-1500 J/kg against the rigid-body 0.125, 0.318, 0.494, 0.666, 0.882 and (3.39) at the stored
// peaks 0.143, 0.345, 0.533, 0.710, 0.912, all in band; seeds 13-16 in both bands at every energy
// (within 1.8 sigma of the stored-peak reference). Repeated impacts 23, 41, 55, 66, 73, 79, 86, 87,
// 90, 91 of 100 against the rigid-body 0.216 ... 0.909, all in band (the full energy's band is missed
// from drop 5 on, below it, like Tavares); seeds 13-15 in band at every drop, seed 16 above it at
// drop 3 (73 of 100 against 0.511). The DEM sits above the rigid-body reference (full size, 480 per
// energy: 0.152, 0.383, 0.560, 0.727, 0.904 against 0.121, 0.315, 0.496, 0.690, 0.877, 350 J/kg one
// particle above the band): the share at first touch is a lower bound of what a particle stores, and
// the E_min offset of (3.41) makes P more sensitive to it than P0 is; against (3.39) at the stored
// peaks the full size is within 1.8 sigma at every energy. Full-size repeated impacts (400): in the
// rigid-body band at every drop (378 broken after 10 drops against 0.910).
TEST_CASE("Ab-t10 single impact: breakage probability within the binomial band of rigid particles at their energy share",
          "[verification][single_impact][ab_t10]") {
  const VerificationResult r = run_case("single_impact_ab_t10_ci.yaml");
  REQUIRE(r.rows.size() == 5);
  check_in_band(r, Reference::rigid_body);
  for (std::size_t k = 1; k < r.rows.size(); ++k) {
    CHECK(r.rows[k].analytical_rigid > r.rows[k - 1].analytical_rigid);
    CHECK(r.rows[k].analytical > r.rows[k - 1].analytical);
  }
  // The reference spans the probabilities, so that a wrong trigger would show.
  CHECK(r.rows.front().analytical_rigid < 0.25);
  CHECK(r.rows.back().analytical_rigid > 0.75);
  // An Ab-t10 original starts at E_cum = 0 (the state slot that holds a Tavares fracture energy).
  for (const ParticleOutcome& p : r.particles) CHECK(p.fracture_energy == 0.0);
  // The tightest reference: (3.39) at the peak E_cs each original actually stored in its event
  // (the trigger decides from that peak at the event's end), in the same 99% band, per energy.
  const VerificationCase c = read_verification_case(case_path("single_impact_ab_t10_ci.yaml"));
  const breakage::AbT10Model model{c.materials.materials[c.material].props.ab_t10};
  for (std::size_t e = 0; e < r.rows.size(); ++e) {
    int n = 0, broken = 0;
    double p_sum = 0;
    for (const ParticleOutcome& p : r.particles) {
      if (p.energy_index != static_cast<int>(e)) continue;
      ++n;
      broken += p.broken;
      p_sum += model.fresh_breakage_probability(p.size, p.peak);
    }
    const auto band = binomial_band(n, p_sum / n, 0.01 / r.rows.size());
    INFO("E " << r.rows[e].energy << " J/kg: " << broken << " of " << n << " broken, (3.39) at the stored peaks "
              << p_sum / n << ", band [" << band.first << ", " << band.second << "]");
    CHECK(n == r.rows[e].n_particles);
    CHECK(broken >= band.first);
    CHECK(broken <= band.second);
  }
}

TEST_CASE("Ab-t10 repeated impacts: cumulative broken within the binomial band of rigid particles at their energy shares",
          "[verification][repeated_impacts][ab_t10]") {
  const VerificationResult r = run_case("repeated_impacts_ab_t10_ci.yaml");
  REQUIRE(r.rows.size() == 10);
  check_in_band(r, Reference::rigid_body);
  CHECK(r.rows.front().analytical_rigid < 0.35);
  CHECK(r.rows.back().analytical_rigid > 0.75);
}

TEST_CASE("Ab-t10 verification cases: the drop weight types and gamma are refused", "[verification][case][ab_t10]") {
  const std::string base =
      "materials_file: ../materials_ab_t10.yaml\n"
      "verification:\n"
      "  type: single_impact\n"
      "  material: ab_t10_ore\n"
      "  size: 5 mm\n"
      "  energies: [100 J/kg]\n"
      "  particles_per_energy: 4\n"
      "  min_size: 0.5 mm\n";
  const std::string dir = std::string(OREDEM_SOURCE_DIR) + "/cases/verification";
  CHECK(read_verification_string(base, "ok.yaml", dir).materials.materials[0].props.model ==
        breakage::BreakageModelKind::ab_t10);
  CHECK_THROWS_WITH(read_verification_string(replaced(base, "single_impact", "drop_weight_fragmentation"), "f.yaml", dir),
                    Catch::Contains("does not follow the Tavares model"));
  CHECK_THROWS_WITH(read_verification_string(replaced(base, "single_impact", "drop_weight") + "  weight_mass_ratio: 100\n",
                                             "d.yaml", dir),
                    Catch::Contains("single_impact and repeated_impacts"));
  CHECK_THROWS_WITH(read_verification_string(base + "  gamma: 5\n", "g.yaml", dir),
                    Catch::Contains("an Ab-t10 material has none"));
}

// Drop weight: where the weight's energy goes (DropWeightLedger, ledger.csv). A guided weight (the
// default: it neither turns nor moves sideways, as in a tester) squeezes its particle between two
// springs in series, so at the particle's peak its own springs hold all of the weight's kinetic
// energy at first touch (E0) but for the steel sides (at most Y_ore / Y_steel = 0.5% of it), the
// motion left in the two bodies (about m / M = 1%), the tangential springs, which E_cs leaves out
// (spec section 3), and friction; gravity adds M g delta (0.1%). Linear springs and Coulomb
// friction have no scale, so the share does not depend on E: the unbroken particles of the five
// energies are pooled (about 250; the broken ones' peaks were cut short at their fracture energy).
// Measured on this case (seed 12): median 0.970, 10% quantile 0.876 (the full-size case: 0.971 to
// 0.974 and 0.84 to 0.885 per energy). A free weight (`weight: free`) turned and slid off the
// particle's top vertex: median 0.915, 10% quantile 0.687; one that only does not turn: 0.960 and
// 0.775. The bars, median >= 0.95 and 10% quantile >= 0.80, lie some 6 and 9 standard errors of
// those quantiles below what the guided weight gives and above what either of the others gives.
// Every weight leaves its particle (its contact ended, or its force fell under 1% of the peak's)
// before the run ends. The balance closes to 6e-6 E0 (symplectic Euler: each step's kinetic energy change is the
// contact work plus m g . v_mean dt, and the potential changes by m g . v_new dt; the rotation
// integrator's own error): barred at 1e-4 E0. The stored energy the host sums from the contacts'
// histories is the trigger's E_cs m, the same sum in the same order.
TEST_CASE("drop weight: the energy ledger of the guided weight: the unbroken particles store nearly all of it",
          "[verification][drop_weight_ledger]") {
  const VerificationCase c = read_verification_case(case_path("drop_weight_ci.yaml"));
  REQUIRE(c.weight_guided);
  const VerificationResult r = run_case("drop_weight_ci.yaml");
  const double y_ore = c.materials.materials[c.material].props.young_modulus;
  const double y_steel = c.materials.materials[c.plate_material].props.young_modulus;
  double eps = 0;
  for (const MaterialPair& pr : c.materials.pairs)
    if ((pr.first == c.materials.materials[c.material].name && pr.second == c.materials.materials[c.plate_material].name) ||
        (pr.second == c.materials.materials[c.material].name && pr.first == c.materials.materials[c.plate_material].name))
      eps = pr.props.restitution;
  REQUIRE(eps > 0);
  std::vector<double> shares, rebounds;
  std::map<int, std::vector<double>> per_energy;
  for (const ParticleOutcome& p : r.particles) {
    const DropWeightLedger& L = p.ledger;
    INFO("original " << p.id << " at " << p.energy << " J/kg");
    REQUIRE(L.touched);
    // E0 is the weight's kinetic energy E m at first touch (it starts at the speed that gives it).
    CHECK(L.weight_ke_touch == Approx(p.energy * p.mass).epsilon(1e-3));
    CHECK(L.stored == Approx(p.peak * p.mass).epsilon(1e-12));
    CHECK(L.stored_contacts == Approx(L.stored).epsilon(1e-9));
    CHECK(std::fabs(L.share(L.residual)) < 1e-4);
    CHECK(L.steel > 0);
    CHECK(L.steel <= L.stored * y_ore / y_steel * (1 + 1e-9));
    CHECK(L.share(L.gravity_work) > 0);
    CHECK(L.share(L.gravity_work) < 0.01);
    CHECK(L.share(L.weight_rotational) < 1e-9);
    CHECK(L.share(L.weight_lateral) < 1e-9);
    CHECK(L.rebounded);
    if (p.broken) continue;
    CHECK(L.stored < p.fracture_energy * p.mass);
    rebounds.push_back(L.share(L.rebound));
    shares.push_back(L.share(L.stored));
    per_energy[p.energy_index].push_back(L.share(L.stored));
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const double k = q * (v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(k);
    return i + 1 < v.size() ? v[i] + (k - i) * (v[i + 1] - v[i]) : v[i];
  };
  REQUIRE(shares.size() >= 150);
  const double median = quantile(shares, 0.5), q10 = quantile(shares, 0.1);
  std::printf("  drop weight ledger: %zu unbroken, stored share median %.4f, 10%% quantile %.4f\n", shares.size(),
              median, q10);
  CHECK(median >= 0.95);
  CHECK(q10 >= 0.80);
  CHECK(median <= 1.0);
  // The unloading slope K_c / eps^2 gives back eps^2 of what the normal springs held (Walton and
  // Braun): the weight leaves with about eps^2 x the stored share (measured 0.086 against 0.087;
  // the tangential springs give back some more to a few, the 90% quantile is 0.16).
  const double rebound = quantile(rebounds, 0.5);
  std::printf("  drop weight ledger: rebound share median %.4f, eps^2 x stored share %.4f\n", rebound, eps * eps * median);
  CHECK(rebound == Approx(eps * eps * median).epsilon(0.15));
  // The share does not depend on E: each energy's median with at least 10 unbroken particles (its
  // standard error then under about 0.01) within 0.03 of the pooled one.
  for (const auto& [e, v] : per_energy) {
    INFO("energy " << c.energies[e] << " J/kg, " << v.size() << " unbroken");
    if (v.size() >= 10) CHECK(std::fabs(quantile(v, 0.5) - median) < 0.03);
  }
  // ledger.csv: one row per original, its shares as in the result.
  const std::vector<std::map<std::string, std::string>> csv =
      read_csv((std::filesystem::path(r.csv).parent_path() / "ledger.csv").string());
  REQUIRE(csv.size() == r.particles.size());
  for (std::size_t k = 0; k < csv.size(); ++k)
    CHECK(std::stod(csv[k].at("stored_share")) ==
          Approx(r.particles[k].ledger.share(r.particles[k].ledger.stored)).epsilon(1e-6));
}

// `weight: guided | free`: guided is drop_weight's default, free fragmentation's (its cases have
// not been run guided yet); an impact has no weight to guide.
TEST_CASE("verification case files: the drop weight's guide", "[verification][case]") {
  const std::string dir = std::string(OREDEM_SOURCE_DIR) + "/cases/verification";
  const std::string base =
      "materials_file: ../materials.yaml\n"
      "verification:\n"
      "  type: drop_weight\n"
      "  material: copper_ore\n"
      "  size: 5.5 mm\n"
      "  energies: [200 J/kg]\n"
      "  particles_per_energy: 4\n"
      "  min_size: 0.25 mm\n";
  CHECK(read_verification_string(base, "g.yaml", dir).weight_guided);
  CHECK_FALSE(read_verification_string(base + "  weight: free\n", "f.yaml", dir).weight_guided);
  CHECK_FALSE(read_verification_string(replaced(base, "drop_weight", "drop_weight_fragmentation"), "d.yaml", dir)
                  .weight_guided);
  CHECK(read_verification_string(replaced(base, "drop_weight", "drop_weight_fragmentation") + "  weight: guided\n",
                                 "d.yaml", dir)
            .weight_guided);
  CHECK_THROWS_WITH(read_verification_string(base + "  weight: sideways\n", "s.yaml", dir),
                    Catch::Contains("s.yaml:9") && Catch::Contains("weight"));
  CHECK_THROWS_WITH(read_verification_string(replaced(base, "drop_weight", "single_impact") + "  weight: guided\n",
                                             "i.yaml", dir),
                    Catch::Contains("only drop weight tests have a weight"));
}

// Case files of `oredem run` (io/CaseFile.hpp): a good case parsed to exact values, and every error
// path checked for file, line and key.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "io/CaseFile.hpp"

using oredem::Vec3;
using oredem::io::CaseDescription;
using oredem::io::CaseError;
using oredem::io::CaseShapeType;
using oredem::io::read_case_file;
using oredem::io::read_case_string;

namespace {

const std::string kCases = std::string(OREDEM_SOURCE_DIR) + "/cases";

// Line numbers of this text matter to the tests below: keep them.
const std::string kGood = R"(materials_file: materials.yaml
settings:
  duration: 0.5 s
  output_interval: 10 ms
  timestep: 1e-6 s
  loading_steps: 20
  gravity: [0, 0, -9.81 m/s2]
  seed: 42
  skin: 0.5 mm
  minimum_size: 0.5 mm
shapes:
  ore: { type: generated, preset: 1, seed: 7 }
  brick: { type: box, size: [1, 0.8, 0.6 mm] }
  die: { type: regular, kind: cube, edge: 2 mm }
  ball: { type: sphere }
walls:
  box:
    material: steel
    mesh: { type: box, centre: [0, 0, 20 mm], size: [40 mm, 40 mm, 40 mm] }
  cone:
    material: steel
    mesh: { type: frustum, bottom_radius: 50 mm, top_radius: 10 mm, height: 40 mm, facing: outward, segments: 16 }
    motion: { type: gyration_free_spin, speed: 616 rpm, inclination: 0.5 deg, pivot: [0, 0, -171.8 mm], moment_of_inertia: 1.304 kg m2, start_time: 2 s }
    on_time: 0.1 s
    off_time: 1 s
  plate:
    material: steel
    mesh: { type: plane, centre: [0, 0, 0], normal: [0, 0, 2], size: [60 mm, 40 mm] }
    motion: { type: rotation, speed: 60 rpm }
particles:
  - type: lattice
    shape: ore
    material: copper_ore
    size: 5.5 mm
    region: { box: { min: [-20, -20, 5 mm], max: [20, 20, 60 mm] } }
    count: 100
    velocity: [0, 0, -1 m/s]
  - type: lattice
    shape: [{ name: brick, fraction: 3 }, { name: ball, fraction: 1 }]
    material: granulite
    size_range: [4.75 mm, 6.3 mm]
    origin: [0, 0, 0.1 m]
    columns: [4, 5]
    count: 30
    spacing: 1 cm
    random_orientation: false
)";

bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

CaseDescription parse(const std::string& text) { return read_case_string(text, "case.yaml", kCases); }

/// The line (1-based) of kGood that holds \p text.
int line_of(const std::string& text) {
  const auto at = kGood.find(text);
  REQUIRE(at != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += kGood[i] == '\n';
  return line;
}

/// kGood with the line holding \p old replaced by \p replacement.
std::string edit(const std::string& old, const std::string& replacement) {
  const int line = line_of(old);
  std::string out, rest = kGood;
  for (int l = 1; !rest.empty(); ++l) {
    const auto nl = rest.find('\n');
    out += (l == line ? replacement : rest.substr(0, nl)) + "\n";
    rest = nl == std::string::npos ? std::string() : rest.substr(nl + 1);
  }
  return out;
}

/// Parsing \p text must throw a one-line CaseError at case.yaml:LINE for KEY holding \p fragment.
void check_error(const std::string& text, int line, const std::string& key, const std::string& fragment) {
  const std::string file = "case.yaml";
  try {
    parse(text);
  } catch (const CaseError& e) {
    const std::string what = e.what();
    INFO("what(): " << what);
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    CHECK(e.key() == key);
    CHECK(what.rfind(file + ":" + std::to_string(line) + ": key '" + key + "': ", 0) == 0);
    CHECK(what.find(fragment) != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
    return;
  }
  FAIL("no CaseError (expected one at line " << line << " for key '" << key << "')");
}

/// The line holding \p old replaced by \p replacement must give an error at that line.
void check_edit(const std::string& old, const std::string& replacement, const std::string& key, const std::string& fragment) {
  check_error(edit(old, replacement), line_of(old), key, fragment);
}

}  // namespace

TEST_CASE("case file: a good case is parsed to exact values", "[case_file]") {
  const CaseDescription c = parse(kGood);
  CHECK(c.name == "case");
  CHECK(c.materials.find("copper_ore") >= 0);
  CHECK(c.settings.duration == 0.5);
  CHECK(c.settings.output_interval == 0.01);
  CHECK(c.settings.timestep == 1e-6);
  CHECK(c.settings.timestep_at.line == line_of("  timestep: 1e-6 s"));
  CHECK(c.settings.timestep_at.key == "settings.timestep");
  CHECK(c.settings.loading_steps == 20);
  CHECK(same(c.settings.gravity, Vec3{0, 0, -9.81}));
  CHECK(c.settings.seed == 42);
  CHECK(c.settings.skin == 0.5e-3);
  CHECK(c.settings.minimum_size == 0.5e-3);
  CHECK(c.settings.minimum_size_at.line == line_of("  minimum_size: 0.5 mm"));

  REQUIRE(c.shapes.size() == 4);
  CHECK(c.shapes[0].name == "ore");
  CHECK(c.shapes[0].type == CaseShapeType::generated);
  CHECK(c.shapes[0].prototype.num_vertices() == 25);
  CHECK(c.shapes[1].type == CaseShapeType::box);
  CHECK(c.shapes[1].prototype.num_vertices() == 8);
  CHECK(c.shapes[2].prototype.num_faces() == 6);
  CHECK(c.shapes[3].is_sphere());

  REQUIRE(c.walls.size() == 3);
  CHECK(c.walls[0].name == "box");
  CHECK(c.walls[0].material == c.materials.find("steel"));
  CHECK(c.walls[0].mesh.num_triangles() == 12);
  CHECK(c.walls[0].motion.holds<oredem::FixedMotion>());
  const oredem::WallMotion& cone = c.walls[1].motion;
  REQUIRE(cone.holds<oredem::GyrationWithFreeSpin>());
  const oredem::Gyration& gyration = cone.get<oredem::GyrationWithFreeSpin>().gyration;
  CHECK(gyration.precession_speed == Approx(616 * 2 * M_PI / 60).epsilon(1e-15));
  CHECK(gyration.inclination == Approx(0.5 * M_PI / 180).epsilon(1e-15));
  CHECK(same(gyration.pivot, Vec3{0, 0, -0.1718}));
  CHECK(cone.spin_state().moment_of_inertia == 1.304);
  CHECK(cone.start_time == 2.0);
  CHECK(c.walls[1].on_time == 0.1);
  CHECK(c.walls[1].off_time == 1.0);
  CHECK(c.walls[2].mesh.num_triangles() == 2);
  CHECK(same(c.walls[2].mesh.normals[0], Vec3{0, 0, 1}));
  CHECK(c.walls[2].motion.get<oredem::AxisRotation>().angular_speed == Approx(2 * M_PI).epsilon(1e-15));
  CHECK(std::isinf(c.walls[0].on_time));

  REQUIRE(c.particles.size() == 2);
  const auto& a = c.particles[0];
  CHECK(a.shapes.size() == 1);
  CHECK(a.shapes[0].shape == 0);
  CHECK(a.material == c.materials.find("copper_ore"));
  CHECK(a.size_min == 0.0055);
  CHECK(a.size_max == 0.0055);
  CHECK(a.has_region);
  CHECK(same(a.region_min, Vec3{-0.02, -0.02, 0.005}));
  CHECK(same(a.region_max, Vec3{0.02, 0.02, 0.06}));
  CHECK(*a.count == 100);
  CHECK(same(a.velocity, Vec3{0, 0, -1}));
  CHECK(a.random_orientation);
  CHECK(a.spacing == 0);
  const auto& b = c.particles[1];
  REQUIRE(b.shapes.size() == 2);
  CHECK(b.shapes[0].shape == 1);
  CHECK(b.shapes[0].fraction == 0.75);
  CHECK(b.shapes[1].shape == 3);
  CHECK(b.shapes[1].fraction == 0.25);
  CHECK(b.size_min == 0.00475);
  CHECK(b.size_max == 0.0063);
  CHECK_FALSE(b.has_region);
  CHECK(same(b.origin, Vec3{0, 0, 0.1}));
  CHECK(b.columns_x == 4);
  CHECK(b.columns_y == 5);
  CHECK(b.spacing == 0.01);
  CHECK(b.spacing_at.line == line_of("    spacing: 1 cm"));
  CHECK_FALSE(b.random_orientation);
}

TEST_CASE("case file: the shipped examples parse", "[case_file]") {
  for (const char* name : {"settling_bed", "turntable"}) {
    const CaseDescription c = read_case_file(kCases + "/examples/" + name + ".yaml");
    CHECK(c.name == name);
    CHECK_FALSE(c.particles.empty());
    CHECK_FALSE(c.walls.empty());
  }
}

TEST_CASE("case file: errors name the file, the line and the key", "[case_file]") {
  SECTION("unknown keys, with a suggestion") {
    check_edit("  duration: 0.5 s", "  duraton: 0.5 s", "settings.duraton", "did you mean 'duration'?");
    check_edit("settings:", "setings:", "setings", "did you mean 'settings'?");
    check_edit("    size: 5.5 mm", "    sise: 5.5 mm", "particles[0].sise", "did you mean 'size'?");
    check_edit("    motion: { type: rotation, speed: 60 rpm }", "    motion: { type: rotation, sped: 60 rpm }",
               "walls.plate.motion.sped", "did you mean 'speed'?");
  }
  SECTION("unknown names") {
    check_edit("    material: copper_ore", "    material: coper_ore", "particles[0].material", "did you mean 'copper_ore'?");
    check_edit("    material: granulite", "    material: granit", "particles[1].material", "unknown material 'granit'");
    check_edit("    shape: ore", "    shape: oar", "particles[0].shape", "unknown shape 'oar'");
    check_edit("  die: { type: regular, kind: cube, edge: 2 mm }", "  die: { type: regular, kind: cubes }",
               "shapes.die.kind", "did you mean 'cube'?");
    check_edit("  ore: { type: generated, preset: 1, seed: 7 }", "  ore: { type: generated, preset: 5 }",
               "shapes.ore.preset", "preset must be 1, 2, 3 or 4");
  }
  SECTION("negative and zero sizes") {
    check_edit("    size: 5.5 mm", "    size: -5.5 mm", "particles[0].size", "must be positive");
    check_edit("  brick: { type: box, size: [1, 0.8, 0.6 mm] }", "  brick: { type: box, size: [1, 0, 0.6 mm] }",
               "shapes.brick.size[1]", "must be positive");
    check_edit("  duration: 0.5 s", "  duration: 0 s", "settings.duration", "must be positive");
    check_edit("  minimum_size: 0.5 mm", "  minimum_size: 0 mm", "settings.minimum_size", "must be positive");
    // Breakable ore without the minimum global size: refused, at the settings block.
    check_error(edit("  minimum_size: 0.5 mm", ""), line_of("settings:"), "settings", "minimum_size is required");
    check_edit("    size_range: [4.75 mm, 6.3 mm]", "    size_range: [6.3 mm, 4.75 mm]", "particles[1].size_range",
               "must not be smaller");
  }
  SECTION("missing required keys") {
    check_error(edit("  duration: 0.5 s", "  # no duration"), line_of("settings:"), "settings.duration",
                "missing required key");
    check_error(edit("    material: copper_ore", "    # no material"), line_of("  - type: lattice\n    shape: ore"),
                "particles[0].material", "missing required key");
    check_error(edit("    count: 30", "    # no count"), line_of("  - type: lattice\n    shape: ["),
                "particles[1].count", "missing required key");
  }
  SECTION("bad units") {
    check_edit("  duration: 0.5 s", "  duration: 0.5 m", "settings.duration", "expected a time");
    check_edit("  gravity: [0, 0, -9.81 m/s2]", "  gravity: [0, 0, -9.81]", "settings.gravity[0]", "unit");
    check_edit("    motion: { type: rotation, speed: 60 rpm }", "    motion: { type: rotation, speed: 1 Hz }",
               "walls.plate.motion.speed", "Hz");
    check_edit("    size: 5.5 mm", "    size: 5.5", "particles[0].size", "unit");
  }
  SECTION("files not found") {
    check_edit("materials_file: materials.yaml", "materials_file: no_such_materials.yaml", "materials_file",
               "file not found");
    check_edit("  ball: { type: sphere }", "  ball: { type: mesh, file: rock.stl }", "shapes.ball.file", "file not found");
    CHECK_THROWS_WITH(read_case_file("/no/such/case.yaml"),
                      Catch::Contains("/no/such/case.yaml") && Catch::Contains("no such case file"));
  }
  SECTION("inconsistent values") {
    check_edit("    off_time: 1 s", "    off_time: 0.05 s", "walls.cone.off_time", "later than on_time");
    check_edit("  output_interval: 10 ms", "  output_interval: 1 s", "settings.output_interval", "longer than the duration");
    check_edit("    region: { box: { min: [-20, -20, 5 mm], max: [20, 20, 60 mm] } }",
               "    region: { box: { min: [-20, -20, 5 mm], max: [20, -30, 60 mm] } }", "particles[0].region.box.max",
               "must be above min");
    check_edit("    origin: [0, 0, 0.1 m]", "    origin: [0, 0, 0.1 m]\n    region: { box: { min: [0, 0, 0 m], max: [1, 1, 1 m] } }",
               "particles[1].origin", "without a region");
  }
}

namespace {

const std::string kPlateMotion = "    motion: { type: rotation, speed: 60 rpm }";

/// kGood with the plate moved by a table of positions: \p rows the lines after `positions:`.
std::string with_positions(const std::string& rows, const std::string& extra = "") {
  return edit(kPlateMotion, "    motion:\n      type: translation\n" + extra + "      positions:\n" + rows);
}

/// The line of kGood's plate motion: with_positions' `positions:` is 2 lines (+ extra lines) below it.
int positions_line(int extra_lines = 0) { return line_of(kPlateMotion) + 2 + extra_lines; }

}  // namespace

TEST_CASE("case file: a translation given as positions in time is the table's linear interpolation", "[case_file][motion]") {
  const CaseDescription c = parse(with_positions("        - [0 s, 0, 0, 0]\n"
                                                 "        - [0.1 s, 0, 0, -5 mm]\n"
                                                 "        - [0.3 s, 10, 0, -5 mm]\n"
                                                 "        - [400 ms, 10, 2, 1 mm]\n",
                                                 "      start_time: 50 ms\n"));
  REQUIRE(c.walls.size() == 3);
  const oredem::WallMotion& m = c.walls[2].motion;
  REQUIRE(m.holds<oredem::Translation>());
  CHECK(m.start_time == 0.05);
  const oredem::TabulatedTranslation& table = m.get<oredem::Translation>().table;
  REQUIRE(table.num_knots == 4);
  CHECK(table.time[3] == 0.4);
  CHECK(same(table.translation[2], Vec3{0.01, 0, -0.005}));

  // Hand-computed: at world time t the table is read at tau = t - 50 ms, linear in each segment.
  struct Expected {
    double t;
    Vec3 x, v;  // m, m/s
  };
  const Expected expected[] = {
      {0.02, {0, 0, 0}, {0, 0, 0}},                    // before start_time: the first row, at rest
      {0.10, {0, 0, -0.0025}, {0, 0, -0.05}},          // tau 0.05: halfway down the first segment
      {0.25, {0.005, 0, -0.005}, {0.05, 0, 0}},        // tau 0.2: halfway along x
      {0.40, {0.01, 0.001, -0.002}, {0, 0.02, 0.06}},  // tau 0.35: halfway up the last segment
      {0.50, {0.01, 0.002, 0.001}, {0, 0, 0}},         // tau 0.45: after the last row, held at rest
  };
  const Vec3 p{0.003, -0.02, 0.001};  // any point of the wall: a translation moves all alike
  for (const Expected& e : expected) {
    INFO("t = " << e.t << " s");
    const oredem::Pose pose = m.pose(e.t);
    CHECK(pose.rotation.w == 1.0);
    const Vec3 v = m.velocity_at(p, e.t);
    for (int d = 0; d < 3; ++d) {
      CHECK(pose.translation[d] == Approx(e.x[d]).margin(1e-15));
      CHECK(v[d] == Approx(e.v[d]).margin(1e-13));
    }
  }

  // The limit itself is accepted: max_knots rows.
  std::string rows;
  for (int k = 0; k < oredem::TabulatedTranslation::max_knots; ++k)
    rows += "        - [" + std::to_string(k) + " ms, 0, 0, " + std::to_string(k % 3) + " mm]\n";
  CHECK(parse(with_positions(rows)).walls[2].motion.get<oredem::Translation>().table.num_knots ==
        oredem::TabulatedTranslation::max_knots);
}

TEST_CASE("case file: errors of a translation given as positions name the line and the key", "[case_file][motion]") {
  const std::string k = "walls.plate.motion";
  const std::string row0 = "        - [0 s, 0, 0, 0]\n";
  const int first_row = positions_line() + 1;
  SECTION("velocity or positions, exactly one") {
    check_error(with_positions(row0 + "        - [0.1 s, 0, 0, -5 mm]\n", "      velocity: [0, 0, -1 m/s]\n"),
                positions_line(1), k + ".positions", "give velocity or positions, not both");
    check_edit(kPlateMotion, "    motion: { type: translation }", k + ".velocity", "missing required key (or positions");
    check_edit(kPlateMotion, "    motion: { type: translation, position: [[0 s, 0, 0, 0]] }", k + ".position",
               "did you mean 'positions'?");
  }
  SECTION("times must increase strictly") {
    check_error(with_positions(row0 + "        - [0.2 s, 0, 0, -5 mm]\n        - [0.1 s, 0, 0, -5 mm]\n"), first_row + 2,
                k + ".positions[2][0]", "times must increase strictly from row to row: '0.1 s' is not after the previous row's '0.2 s'");
    check_error(with_positions(row0 + "        - [100 ms, 0, 0, -5 mm]\n        - [0.1 s, 0, 0, -5 mm]\n"), first_row + 2,
                k + ".positions[2][0]", "times must increase strictly");
    check_error(with_positions("        - [-1 s, 0, 0, 0]\n        - [0.1 s, 0, 0, -5 mm]\n"), first_row,
                k + ".positions[0][0]", "must not be negative");
  }
  SECTION("a row is 4 numbers [t, x, y, z]") {
    check_error(with_positions(row0 + "        - [0.1 s, 0, -5 mm]\n"), first_row + 1, k + ".positions[1]",
                "a row must hold 4 values [t, x, y, z]");
    check_error(with_positions(row0 + "        - [0.1 s, 0, 0, 0, -5 mm]\n"), first_row + 1, k + ".positions[1]",
                "got 5");
    check_error(with_positions(row0 + "        - 0.1 s\n"), first_row + 1, k + ".positions[1]",
                "a row must be a sequence [t, x, y, z]");
    check_error(with_positions(row0 + "        - [0.1 s, 0, down, -5 mm]\n"), first_row + 1, k + ".positions[1][2]",
                "'down'");
    check_error(with_positions(row0 + "        - [0.1, 0, 0, -5 mm]\n"), first_row + 1, k + ".positions[1][0]",
                "needs a unit");
    check_error(with_positions(row0 + "        - [0.1 s, 0, 0, -5]\n"), first_row + 1, k + ".positions[1][1]",
                "write the unit once");
    check_error(with_positions(row0 + "        - [0.1 s, 0, 0, -5 s]\n"), first_row + 1, k + ".positions[1][1]",
                "length");
  }
  SECTION("at least 2 rows, at most max_knots") {
    check_error(with_positions(row0), positions_line(), k + ".positions", "needs at least 2 rows [t, x, y, z], got 1");
    check_edit(kPlateMotion, "    motion: { type: translation, positions: [] }", k + ".positions", "got 0");
    check_edit(kPlateMotion, "    motion: { type: translation, positions: 5 mm }", k + ".positions",
               "expected a sequence of rows [t, x, y, z]");
    std::string rows;
    for (int r = 0; r <= oredem::TabulatedTranslation::max_knots; ++r)
      rows += "        - [" + std::to_string(r) + " ms, 0, 0, 1 mm]\n";
    check_error(with_positions(rows), positions_line(), k + ".positions",
                "at most 32 rows (the knot limit of a tabulated translation), got 33");
  }
}

TEST_CASE("case file: a composed motion is its two motions one after the other", "[case_file][motion]") {
  const std::string composed = "    motion: { type: composed, start_time: 0.1 s, motions: [{ type: rotation, speed: 60 rpm, "
                               "point: [0, 10 mm, 0] }, { type: translation, velocity: [0, 0, -1 m/s] }] }";
  const CaseDescription c = parse(edit(kPlateMotion, composed));
  const oredem::WallMotion& m = c.walls[2].motion;
  REQUIRE(m.composed());
  CHECK(m.get<oredem::AxisRotation>().angular_speed == Approx(2 * M_PI).epsilon(1e-15));
  CHECK_FALSE(m.get_outer<oredem::Translation>().tabulated());
  CHECK(m.start_time == 0.1);
  // By hand at t = 0.35 s (tau 0.25 s): a quarter turn (60 rpm) about +z through (0, 10 mm, 0),
  // then 0.25 m down. The point (10 mm, 10 mm, 0) turns to (0, 20 mm, 0) and drops.
  const Vec3 x = m.pose(0.35).apply(Vec3{0.01, 0.01, 0});
  CHECK(x.x == Approx(0.0).margin(1e-15));
  CHECK(x.y == Approx(0.02).margin(1e-15));
  CHECK(x.z == Approx(-0.25).margin(1e-15));
  const Vec3 v = m.velocity_at(x, 0.35);  // 2 pi rad/s about the moved axis, plus 1 m/s down
  CHECK(v.x == Approx(-2 * M_PI * 0.01).margin(1e-12));
  CHECK(v.y == Approx(0.0).margin(1e-12));
  CHECK(v.z == Approx(-1.0).margin(1e-12));
  const std::string k = "walls.plate.motion";
  check_edit(kPlateMotion, "    motion: { type: composed, motions: [{ type: rotation, speed: 60 rpm }] }", k + ".motions",
             "expected a sequence of 2");
  check_edit(kPlateMotion,
             "    motion: { type: composed, motions: [{ type: free_spin, moment_of_inertia: 1 kg m2 }, { type: rotation, "
             "speed: 1 rpm }] }",
             k + ".motions[0].type", "free_spin");
  check_edit(kPlateMotion,
             "    motion: { type: composed, motions: [{ type: rotation, speed: 60 rpm, start_time: 1 s }, { type: "
             "translation, velocity: [0, 0, 1 m/s] }] }",
             k + ".motions[0].start_time", "give start_time once");
}

TEST_CASE("case file: particles of type random need a region and a count, and take no lattice keys", "[case_file]") {
  const std::string lattice = "  - type: lattice\n    shape: ore";
  const std::string random = edit(lattice.substr(0, lattice.find('\n')), "  - type: random");
  const CaseDescription c = parse(random);
  REQUIRE(c.particles.size() == 2);
  CHECK(c.particles[0].random_placement);
  CHECK_FALSE(c.particles[1].random_placement);
  CHECK(*c.particles[0].count == 100);
  CHECK(same(c.particles[0].region_max, Vec3{0.02, 0.02, 0.06}));
  // Line numbers are those of kGood (edit() replaces one line by one).
  const int at = line_of(lattice);
  const auto edit2 = [&](const std::string& old, const std::string& now) {
    std::string t = random;
    const auto p = t.find(old);
    REQUIRE(p != std::string::npos);
    return t.replace(p, old.size(), now);
  };
  check_error(edit2("    count: 100\n", "    # no count\n"), at, "particles[0].count", "missing required key");
  check_error(edit2("    region: { box: { min: [-20, -20, 5 mm], max: [20, 20, 60 mm] } }\n", "    origin: [0, 0, 0]\n"),
              line_of("    region: { box: { min: [-20, -20, 5 mm]"), "particles[0].origin", "unknown key");
  check_error(edit2("    count: 100\n", "    count: 100\n    spacing: 1 cm\n"), line_of("    count: 100") + 1,
              "particles[0].spacing", "unknown key");
}

TEST_CASE("case file: settings.fragment_inheritance is none by default, damage or stored_energy", "[case_file]") {
  CHECK(parse(kGood).settings.fragment_inheritance == oredem::FragmentInheritance::none);
  CHECK(parse(edit("  minimum_size: 0.5 mm", "  minimum_size: 0.5 mm\n  fragment_inheritance: damage"))
            .settings.fragment_inheritance == oredem::FragmentInheritance::damage);
  CHECK(parse(edit("  minimum_size: 0.5 mm", "  minimum_size: 0.5 mm\n  fragment_inheritance: stored_energy"))
            .settings.fragment_inheritance == oredem::FragmentInheritance::stored_energy);
  CHECK(parse(edit("  minimum_size: 0.5 mm", "  minimum_size: 0.5 mm\n  fragment_inheritance: none"))
            .settings.fragment_inheritance == oredem::FragmentInheritance::none);
  check_error(edit("  minimum_size: 0.5 mm", "  minimum_size: 0.5 mm\n  fragment_inheritance: damaged"),
              line_of("  minimum_size: 0.5 mm") + 1, "settings.fragment_inheritance", "damage");
}

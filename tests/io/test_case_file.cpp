// Case files of `oredem run` (io/CaseFile.hpp): a good case parsed to exact values, and every error
// path checked for file, line and key.
#include <catch2/catch.hpp>

#include <algorithm>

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

/// The line (1-based) of \p base that holds \p text.
int line_in(const std::string& base, const std::string& text) {
  const auto at = base.find(text);
  REQUIRE(at != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += base[i] == '\n';
  return line;
}

/// \p base with the line holding \p old replaced by \p replacement.
std::string edit_in(const std::string& base, const std::string& old, const std::string& replacement) {
  const int line = line_in(base, old);
  std::string out, rest = base;
  for (int l = 1; !rest.empty(); ++l) {
    const auto nl = rest.find('\n');
    out += (l == line ? replacement : rest.substr(0, nl)) + "\n";
    rest = nl == std::string::npos ? std::string() : rest.substr(nl + 1);
  }
  return out;
}

/// The line (1-based) of kGood that holds \p text.
int line_of(const std::string& text) { return line_in(kGood, text); }

/// kGood with the line holding \p old replaced by \p replacement.
std::string edit(const std::string& old, const std::string& replacement) { return edit_in(kGood, old, replacement); }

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
  // The feed examples: inlets instead of (or beside) generators, an outlet each.
  for (const char* name : {"blend_feed", "hopper_discharge"}) {
    const CaseDescription c = read_case_file(kCases + "/examples/" + name + ".yaml");
    CHECK(c.name == name);
    CHECK(c.inlets.size() == 1);
    CHECK(c.outlets.size() == 1);
    CHECK_FALSE(c.walls.empty());
  }
  // hopper_discharge.yaml is what cases/examples/hopper/hopper.py writes for spheres at D/d = 7;
  // its plug opens the orifice at 1 s.
  const CaseDescription hopper = read_case_file(kCases + "/examples/hopper_discharge.yaml");
  const auto plug = std::find_if(hopper.walls.begin(), hopper.walls.end(), [](const oredem::Wall& w) { return w.name == "plug"; });
  REQUIRE(plug != hopper.walls.end());
  CHECK(plug->off_time == 1.0);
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

namespace {

// A case fed by inlets only (no particles:), with outlets, sensors, a domain, and a flat-bottomed
// hopper floor (an annulus) plugged by a disc. Line numbers matter to the tests below: keep them.
const std::string kFeed = R"(materials_file: materials.yaml
settings:
  duration: 0.5 s
  output_interval: 10 ms
  minimum_size: 0.5 mm
  domain: { min: [-1, -1, -2 m], max: [1, 1, 2 m] }
shapes:
  ore: { type: generated, preset: 1, seed: 7 }
  ball: { type: sphere }
walls:
  bin:
    material: steel
    mesh: { type: box, centre: [0, 0, 0.2 m], size: [0.4 m, 0.4 m, 0.4 m] }
  floor:
    material: steel
    mesh: { type: annulus, centre: [0, 0, 0.05 m], inner_radius: 30 mm, outer_radius: 0.15 m, segments: 24 }
  plug:
    material: steel
    mesh: { type: disc, centre: [0, 0, 0.05 m], radius: 30 mm, segments: 24 }
    off_time: 0.2 s
inlets:
  feeder:
    area:
      rectangle: { centre: [0, 0, 0.35 m], normal: [0, 0, -2], u_direction: [1, 0, 1], size: [0.1 m, 50 mm] }
    mass_rate: 5 t/h
    start_time: 0.1 s
    stop_time: 2 s
    total_mass: 10 kg
    insertion_interval: auto
    sizes:
      passing:
        - [4 mm, 0 %]
        - [6 mm, 40 %]
        - [8 mm, 100]
    shape: [{ name: ore, fraction: 0.7 }, { name: ball, fraction: 0.3 }]
    blend:
      - { material: copper_ore, fraction: 0.6 }
      - { material: granulite, fraction: 0.4 }
    velocity: [0, 0, -1 m/s]
    velocity_spread: 0.1 m/s
    random_orientation: false
  drip:
    area: { disc: { centre: [0.1, 0, 0.3 m], normal: [0, 0, -1], radius: 20 mm } }
    count_rate: 200 1/s
    total_count: 1000
    insertion_interval: 5 ms
    sizes:
      classes: [[4 mm, 6 mm, 0.25], [6, 8 mm, 0.75]]
    shape: ore
    material: limestone_1
  cloud:
    area: { box: { min: [-0.1, -0.1, 0.2 m], max: [0.1, 0.1, 0.3 m] } }
    mass_rate: 1 kg/s
    sizes: { passing: [[5 mm, 0 %], [10 mm, 100 %]] }
    shape: ball
    material: copper_ore
outlets:
  chute: { box: { min: [-0.03, -0.03, -0.2 m], max: [0.03, 0.03, 0 m] } }
  below: { half_space: { point: [0, 0, -0.5 m], normal: [0, 0, -3] } }
sensors:
  orifice: { point: [0, 0, 0.04 m], normal: [0, 0, -1], radius: 30 mm }
  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }
)";

int feed_line(const std::string& text) { return line_in(kFeed, text); }

/// The line of kFeed holding \p old replaced by \p replacement must give an error at that line.
void check_feed_edit(const std::string& old, const std::string& replacement, const std::string& key,
                     const std::string& fragment) {
  check_error(edit_in(kFeed, old, replacement), feed_line(old), key, fragment);
}

bool near(const Vec3& a, const Vec3& b) { return norm(a - b) <= 1e-15 * (1 + norm(b)); }

}  // namespace

TEST_CASE("case file: inlets, outlets, sensors and the domain are parsed to SI values", "[case_file][feed]") {
  using oredem::InletArea;
  using oredem::OutletRegion;
  const CaseDescription c = parse(kFeed);
  CHECK(c.particles.empty());
  REQUIRE(c.settings.domain.has_value());
  CHECK(same(c.settings.domain->lo, Vec3{-1, -1, -2}));
  CHECK(same(c.settings.domain->hi, Vec3{1, 1, 2}));
  CHECK(c.settings.domain_at.key == "settings.domain");
  CHECK(c.settings.domain_at.line == feed_line("  domain:"));
  CHECK_FALSE(parse(edit_in(kFeed, "  domain: { min", "  domain: auto")).settings.domain.has_value());
  CHECK_FALSE(parse(edit_in(kFeed, "  domain: { min", "")).settings.domain.has_value());

  // The hopper floor and its plug: facing up, the plug's rim on the floor's hole bit for bit.
  REQUIRE(c.walls.size() == 3);
  const oredem::TriangleMesh& floor = c.walls[1].mesh;
  const oredem::TriangleMesh& plug = c.walls[2].mesh;
  CHECK(floor.num_triangles() == 48);
  CHECK(plug.num_triangles() == 24);
  for (const Vec3& n : floor.normals) CHECK(near(n, Vec3{0, 0, 1}));
  for (const Vec3& n : plug.normals) CHECK(near(n, Vec3{0, 0, 1}));
  for (int k = 0; k < 24; ++k) {
    CHECK(same(floor.vertices[k], plug.vertices[k]));
    CHECK(floor.vertices[k].z == 0.05);
  }
  CHECK(floor.area() == Approx(0.5 * 24 * std::sin(2 * M_PI / 24) * (0.15 * 0.15 - 0.03 * 0.03)).epsilon(1e-14));
  CHECK(c.walls[2].off_time == 0.2);

  REQUIRE(c.inlets.size() == 3);
  const auto& f = c.inlets[0];
  CHECK(f.name == "feeder");
  CHECK(f.at.key == "inlets.feeder");
  CHECK(f.at.line == feed_line("  feeder:"));
  CHECK(f.geometry_at.key == "inlets.feeder.area");
  CHECK(f.geometry_at.line == feed_line("  feeder:") + 1);
  CHECK(f.geometry.kind == InletArea::rectangle);
  CHECK(same(f.geometry.centre, Vec3{0, 0, 0.35}));
  CHECK(same(f.geometry.normal, Vec3{0, 0, -1}));
  CHECK(near(f.geometry.u_direction, Vec3{1, 0, 0}));  // [1, 0, 1] made orthogonal to the normal
  CHECK(dot(f.geometry.u_direction, f.geometry.normal) == 0);
  CHECK(f.geometry.size_u == 0.1);
  CHECK(f.geometry.size_v == 0.05);
  CHECK_FALSE(f.schedule.by_count);
  CHECK(f.schedule.rate == Approx(5000.0 / 3600).epsilon(1e-15));
  CHECK(f.schedule.start_time == 0.1);
  CHECK(f.schedule.stop_time == 2.0);
  CHECK(f.schedule.total == 10.0);
  CHECK(f.schedule.interval == 0);
  REQUIRE(f.sizes.has_value());
  CHECK(f.sizes->min_size() == 0.004);
  CHECK(f.sizes->max_size() == 0.008);
  CHECK(f.sizes->mass_passing(0.006) == Approx(0.4).epsilon(1e-14));
  REQUIRE(f.shapes.size() == 2);
  CHECK(f.shapes[0].shape == 0);
  CHECK(f.shapes[0].fraction == 0.7);
  CHECK(f.shapes[1].shape == 1);
  CHECK(f.shapes[1].fraction == 0.3);
  REQUIRE(f.blend.size() == 2);
  CHECK(f.blend[0].material == c.materials.find("copper_ore"));
  CHECK(f.blend[0].mass_fraction == 0.6);
  CHECK(f.blend[1].material == c.materials.find("granulite"));
  CHECK(f.blend[1].mass_fraction == 0.4);
  CHECK(same(f.velocity, Vec3{0, 0, -1}));
  CHECK(f.velocity_spread == 0.1);
  CHECK_FALSE(f.random_orientation);

  const auto& d = c.inlets[1];
  CHECK(d.name == "drip");
  CHECK(d.geometry.kind == InletArea::disc);
  CHECK(same(d.geometry.centre, Vec3{0.1, 0, 0.3}));
  CHECK(same(d.geometry.normal, Vec3{0, 0, -1}));
  CHECK(d.geometry.radius == 0.02);
  CHECK(d.schedule.by_count);
  CHECK(d.schedule.rate == 200);
  CHECK(d.schedule.total == 1000);
  CHECK(d.schedule.interval == 0.005);
  CHECK(d.schedule.start_time == 0);
  CHECK(std::isinf(d.schedule.stop_time));
  REQUIRE(d.sizes->pieces().size() == 2);
  CHECK(d.sizes->pieces()[1].lower == 0.006);
  CHECK(d.sizes->pieces()[1].upper == 0.008);
  CHECK(d.sizes->mass_passing(0.006) == Approx(0.25).epsilon(1e-14));
  REQUIRE(d.shapes.size() == 1);
  CHECK(d.shapes[0].fraction == 1);
  REQUIRE(d.blend.size() == 1);
  CHECK(d.blend[0].material == c.materials.find("limestone_1"));
  CHECK(d.blend[0].mass_fraction == 1);
  CHECK(same(d.velocity, Vec3{}));
  CHECK(d.velocity_spread == 0);
  CHECK(d.random_orientation);

  const auto& b = c.inlets[2];
  CHECK(b.geometry.kind == InletArea::box);
  CHECK(same(b.geometry.box_min, Vec3{-0.1, -0.1, 0.2}));
  CHECK(same(b.geometry.box_max, Vec3{0.1, 0.1, 0.3}));
  CHECK(b.schedule.rate == 1);
  CHECK(std::isinf(b.schedule.total));
  CHECK(b.sizes->mass_passing(std::sqrt(0.005 * 0.01)) == Approx(0.5).epsilon(1e-14));  // linear in log size

  REQUIRE(c.outlets.size() == 2);
  CHECK(c.outlets[0].name == "chute");
  CHECK(c.outlets[0].at.key == "outlets.chute");
  CHECK(c.outlets[0].geometry.kind == OutletRegion::box);
  CHECK(same(c.outlets[0].geometry.box_min, Vec3{-0.03, -0.03, -0.2}));
  CHECK(same(c.outlets[0].geometry.box_max, Vec3{0.03, 0.03, 0}));
  CHECK(c.outlets[1].geometry.kind == OutletRegion::half_space);
  CHECK(same(c.outlets[1].geometry.point, Vec3{0, 0, -0.5}));
  CHECK(same(c.outlets[1].geometry.normal, Vec3{0, 0, -1}));

  REQUIRE(c.sensors.size() == 2);
  CHECK(c.sensors[0].name == "orifice");
  CHECK(c.sensors[0].at.line == feed_line("  orifice:"));
  CHECK(same(c.sensors[0].geometry.point, Vec3{0, 0, 0.04}));
  CHECK(same(c.sensors[0].geometry.normal, Vec3{0, 0, -1}));
  CHECK(c.sensors[0].geometry.radius == 0.03);
  CHECK(c.sensors[1].geometry.radius == 0);
  CHECK(same(c.sensors[1].geometry.normal, Vec3{0, 0, 1}));
}

TEST_CASE("case file: particles are optional with an inlet, required without", "[case_file][feed]") {
  const std::string inlet = "inlets:\n"
                            "  feeder:\n"
                            "    area: { disc: { centre: [0, 0, 30 mm], normal: [0, 0, -1], radius: 10 mm } }\n"
                            "    count_rate: 100 1/s\n"
                            "    sizes: { classes: [[4 mm, 6 mm, 1]] }\n"
                            "    shape: ore\n"
                            "    material: copper_ore\n";
  const std::string particles = kGood.substr(kGood.find("particles:"));
  const std::string no_particles = kGood.substr(0, kGood.find("particles:"));
  const CaseDescription c = parse(no_particles + inlet);
  CHECK(c.particles.empty());
  REQUIRE(c.inlets.size() == 1);
  CHECK(c.inlets[0].geometry.radius == 0.01);
  CHECK(parse(no_particles + inlet + "particles: []\n").particles.empty());
  CHECK(parse(kGood + inlet).particles.size() == 2);  // both kinds of source
  check_error(no_particles, 1, "particles", "missing required key (or inlets)");
  check_error(no_particles + "particles: []\n", line_of("particles:"), "particles", "needs at least one generator");
  // An inlet's breakable ore needs the minimum global size too.
  check_error(edit_in(no_particles + inlet, "  minimum_size: 0.5 mm", ""), line_of("settings:"), "settings",
              "material 'copper_ore' breaks");
}

TEST_CASE("case file: errors of inlets, outlets, sensors and the domain name the line and the key", "[case_file][feed]") {
  const std::string feeder = "inlets.feeder";
  SECTION("size tables") {
    check_feed_edit("        - [6 mm, 40 %]", "        - [4 mm, 40 %]", feeder + ".sizes.passing[1]",
                    "row 1: sieve size 0.004 m is not above row 0's 0.004 m (sizes must increase strictly)");
    check_feed_edit("        - [8 mm, 100]", "        - [8 mm, 30 %]", feeder + ".sizes.passing[2]",
                    "cumulative passing cannot decrease");
    check_feed_edit("        - [4 mm, 0 %]", "        - [4 mm, 10 %]", feeder + ".sizes.passing[0]", "must start at 0 % passing");
    check_feed_edit("        - [8 mm, 100]", "        - [8 mm]", feeder + ".sizes.passing[2]",
                    "a row must be [sieve size, % passing]");
    check_feed_edit("        - [8 mm, 100]", "        - [8, 100]", feeder + ".sizes.passing[2][0]", "needs a unit");
    check_feed_edit("      classes: [[4 mm, 6 mm, 0.25], [6, 8 mm, 0.75]]", "      classes: [[4 mm, 6 mm, 0.25], [6, 8 mm, 0.7]]",
                    "inlets.drip.sizes.classes", "sum to 0.95, not 1");
    check_feed_edit("      classes: [[4 mm, 6 mm, 0.25], [6, 8 mm, 0.75]]", "      classes: [[4 mm, 6 mm, 0.25], [5, 8 mm, 0.75]]",
                    "inlets.drip.sizes.classes[1]", "size class 1: lower bound");
    const std::string classes = "      classes: [[4 mm, 6 mm, 0.25], [6, 8 mm, 0.75]]";
    check_error(edit_in(kFeed, classes, classes + "\n      passing: [[4 mm, 0 %], [8 mm, 100 %]]"), feed_line(classes) + 1,
                "inlets.drip.sizes.passing", "give one of passing or classes, not both classes and passing");
  }
  SECTION("blend and shape mix") {
    const std::string blend = "    blend:";
    check_error(edit_in(kFeed, "      - { material: granulite, fraction: 0.4 }", "      - { material: granulite, fraction: 0.5 }"),
                feed_line(blend), feeder + ".blend", "the mass fractions sum to 1.1, not 1 (within 1e-9)");
    check_feed_edit("      - { material: granulite, fraction: 0.4 }", "      - { material: granite, fraction: 0.4 }",
                    feeder + ".blend[1].material", "unknown material 'granite'");
    check_feed_edit("      - { material: granulite, fraction: 0.4 }", "      - { material: copper_ore, fraction: 0.4 }",
                    feeder + ".blend[1].material", "already in the blend");
    check_feed_edit("      - { material: granulite, fraction: 0.4 }", "      - { material: granulite, fraction: 1.4 }",
                    feeder + ".blend[1].fraction", "at most 1");
    check_error(edit_in(kFeed, blend, "    material: steel\n" + blend), feed_line(blend) + 1, feeder + ".blend",
                "give material or blend, not both");
    const std::string mix = "    shape: [{ name: ore, fraction: 0.7 }, { name: ball, fraction: 0.3 }]";
    check_feed_edit(mix, "    shape: [{ name: ore, fraction: 0.7 }, { name: ball, fraction: 0.2 }]", feeder + ".shape",
                    "the number fractions sum to 0.9, not 1 (within 1e-9)");
    check_feed_edit(mix, "    shape: [{ name: ore, fraction: 0.7 }, { name: bal, fraction: 0.3 }]", feeder + ".shape[1].name",
                    "unknown shape 'bal'");
  }
  SECTION("rates, totals and times") {
    check_feed_edit("    mass_rate: 5 t/h", "    mass_rate: 5 m/s", feeder + ".mass_rate", "expected a mass flow");
    check_feed_edit("    count_rate: 200 1/s", "    count_rate: 200 rpm", "inlets.drip.count_rate", "frequency");
    check_feed_edit("    mass_rate: 5 t/h", "    mass_rate: -5 t/h", feeder + ".mass_rate", "must be positive");
    check_error(edit_in(kFeed, "    mass_rate: 5 t/h", "    mass_rate: 5 t/h\n    count_rate: 10 1/s"),
                feed_line("    mass_rate: 5 t/h") + 1, feeder + ".count_rate", "give mass_rate or count_rate, not both");
    check_error(edit_in(kFeed, "    mass_rate: 5 t/h", ""), feed_line("  feeder:"), feeder + ".mass_rate",
                "missing required key (or count_rate)");
    check_feed_edit("    total_mass: 10 kg", "    total_count: 10", feeder + ".total_count",
                    "goes with count_rate (with mass_rate, give total_mass)");
    check_feed_edit("    total_count: 1000", "    total_mass: 1 kg", "inlets.drip.total_mass", "goes with mass_rate");
    check_feed_edit("    stop_time: 2 s", "    stop_time: 50 ms", feeder + ".stop_time", "must be later than start_time");
    check_feed_edit("    insertion_interval: auto", "    insertion_interval: 0 s", feeder + ".insertion_interval",
                    "must be positive");
    check_feed_edit("    velocity_spread: 0.1 m/s", "    velocity_spread: -0.1 m/s", feeder + ".velocity_spread",
                    "must not be negative");
  }
  SECTION("areas") {
    const std::string rect = "      rectangle: { centre: [0, 0, 0.35 m], normal: [0, 0, -2], u_direction: [1, 0, 1], size: [0.1 m, 50 mm] }";
    check_feed_edit(rect, "      rectangle: { centre: [0, 0, 0.35 m], normal: [0, 0, 0], size: [0.1 m, 50 mm] }",
                    feeder + ".area.rectangle.normal", "a direction must not be zero");
    check_feed_edit(rect, "      rectangle: { centre: [0, 0, 0.35 m], normal: [0, 0, -1], u_direction: [0, 0, 3], size: [0.1 m, 50 mm] }",
                    feeder + ".area.rectangle.u_direction", "must not be parallel to the normal");
    check_feed_edit(rect, "      rectangle: { centre: [0, 0, 0.35 m], normal: [0, 0, -1], size: [0.1 m, 0 mm] }",
                    feeder + ".area.rectangle.size[1]", "must be positive");
    check_error(edit_in(kFeed, rect, rect + "\n      disc: { centre: [0, 0, 0.35 m], normal: [0, 0, -1], radius: 1 mm }"),
                feed_line(rect) + 1, feeder + ".area.disc", "give one of rectangle, disc or box, not both rectangle and disc");
    check_feed_edit("    area: { disc: { centre: [0.1, 0, 0.3 m], normal: [0, 0, -1], radius: 20 mm } }",
                    "    area: { disc: { centre: [0.1, 0, 0.3 m], normal: [0, 0, -1], radius: 0 mm } }",
                    "inlets.drip.area.disc.radius", "must be positive");
    check_feed_edit("    area: { box: { min: [-0.1, -0.1, 0.2 m], max: [0.1, 0.1, 0.3 m] } }",
                    "    area: { box: { min: [-0.1, -0.1, 0.2 m], max: [0.1, 0.1, 0.1 m] } }", "inlets.cloud.area.box.max",
                    "must be above min in every coordinate");
    check_feed_edit("    area: { box: { min: [-0.1, -0.1, 0.2 m], max: [0.1, 0.1, 0.3 m] } }", "    area: { }",
                    "inlets.cloud.area", "give one of rectangle, disc or box");
  }
  SECTION("an inlet outside every wall") {
    const std::string disc = "    area: { disc: { centre: [0.1, 0, 0.3 m], normal: [0, 0, -1], radius: 20 mm } }";
    check_feed_edit(disc, "    area: { disc: { centre: [0.5, 0, 0.3 m], normal: [0, 0, -1], radius: 20 mm } }", "inlets.drip.area",
                    "the inlet lies outside every wall (walls' bounding box [-0.2 m, -0.2 m, 0 m] to [0.2 m, 0.2 m, 0.4 m]): "
                    "particles would fall out of the domain (its centre is [0.5 m, 0 m, 0.3 m])");
    check_feed_edit("    area: { box: { min: [-0.1, -0.1, 0.2 m], max: [0.1, 0.1, 0.3 m] } }",
                    "    area: { box: { min: [-0.1, -0.1, 0.4 m], max: [0.1, 0.1, 0.5 m] } }", "inlets.cloud.area",
                    "the inlet lies outside every wall");
    // On the bounding box is inside.
    CHECK_NOTHROW(parse(edit_in(kFeed, disc, "    area: { disc: { centre: [0.2, 0, 0.4 m], normal: [0, 0, -1], radius: 20 mm } }")));
    // Only the floor: flat in z, so it does not bound the inlets' height.
    const std::string walls = kFeed.substr(kFeed.find("walls:"), kFeed.find("inlets:") - kFeed.find("walls:"));
    const std::string floor_only =
        "walls:\n  floor:\n    material: steel\n    mesh: { type: plane, centre: [0, 0, 0], normal: [0, 0, 1], size: [1 m, 1 m] }\n";
    std::string text = kFeed;
    CHECK(parse(text.replace(text.find(walls), walls.size(), floor_only)).walls.size() == 1);
    text = kFeed;
    text.replace(text.find(walls), walls.size(), "");
    check_error(text, line_in(text, "  feeder:") + 1, "inlets.feeder.area",
                "the inlet lies outside every wall (the case has no walls)");
  }
  SECTION("outlets, sensors, domain") {
    check_feed_edit("  chute: { box: { min: [-0.03, -0.03, -0.2 m], max: [0.03, 0.03, 0 m] } }",
                    "  chute: { box: { min: [-0.03, -0.03, -0.2 m], max: [0.03, 0.03, -0.3 m] } }", "outlets.chute.box.max",
                    "must be above min in every coordinate");
    check_feed_edit("  below: { half_space: { point: [0, 0, -0.5 m], normal: [0, 0, -3] } }",
                    "  below: { half_space: { point: [0, 0, -0.5 m], normal: [0, 0, 0] } }", "outlets.below.half_space.normal",
                    "a direction must not be zero");
    check_feed_edit("  below: { half_space: { point: [0, 0, -0.5 m], normal: [0, 0, -3] } }",
                    "  below: { half_space: { point: [0, 0, -0.5 m] } }", "outlets.below.half_space.normal", "missing required key");
    check_feed_edit("  below: { half_space: { point: [0, 0, -0.5 m], normal: [0, 0, -3] } }",
                    "  below: { half_plane: { point: [0, 0, -0.5 m], normal: [0, 0, -3] } }", "outlets.below.half_plane",
                    "did you mean 'half_space'?");
    check_feed_edit("  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }", "  level: { point: [0, 0, 0.1 m], normal: [0, 0, 0] }",
                    "sensors.level.normal", "a direction must not be zero");
    check_feed_edit("  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }",
                    "  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1], radius: -1 mm }", "sensors.level.radius",
                    "must not be negative");
    check_feed_edit("  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }", "  le vel: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }",
                    "sensors.le vel", "a sensor name may hold letters, digits");
    check_feed_edit("  level: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }", "  orifice: { point: [0, 0, 0.1 m], normal: [0, 0, 1] }",
                    "sensors.orifice", "duplicate key");
    check_feed_edit("  domain: { min: [-1, -1, -2 m], max: [1, 1, 2 m] }", "  domain: { min: [-1, -1, -2 m], max: [1, -1, 2 m] }",
                    "settings.domain.max", "must be above min in every coordinate");
    check_feed_edit("  domain: { min: [-1, -1, -2 m], max: [1, 1, 2 m] }", "  domain: everything", "settings.domain",
                    "expected auto or { min: [x, y, z], max: [x, y, z] }");
  }
  SECTION("disc and annulus walls") {
    const std::string floor =
        "    mesh: { type: annulus, centre: [0, 0, 0.05 m], inner_radius: 30 mm, outer_radius: 0.15 m, segments: 24 }";
    check_feed_edit(floor, "    mesh: { type: annulus, centre: [0, 0, 0.05 m], inner_radius: 0.15 m, outer_radius: 0.15 m }",
                    "walls.floor.mesh.inner_radius", "must be below outer_radius");
    check_feed_edit(floor, "    mesh: { type: annulus, inner_radius: 30 mm, outer_radius: 0.15 m, normal: [0, 0, 0] }",
                    "walls.floor.mesh.normal", "a direction must not be zero");
    check_feed_edit(floor, "    mesh: { type: annulus, inner_radius: 30 mm, outer_radius: 0.15 m, segments: 2 }",
                    "walls.floor.mesh.segments", "must be between 3 and 100000");
    check_feed_edit(floor, "    mesh: { type: annulus, inner_radius: 30 mm, outer_radius: 0.15 m, radius: 1 mm }",
                    "walls.floor.mesh.radius", "unknown key");
    check_feed_edit("    mesh: { type: disc, centre: [0, 0, 0.05 m], radius: 30 mm, segments: 24 }",
                    "    mesh: { type: disk, radius: 30 mm }", "walls.plug.mesh.type", "did you mean 'disc'?");
  }
}

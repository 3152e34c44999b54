// Materials files: the shipped cases/materials.yaml read into exact numbers, the optional forms,
// and every validation error with its file, line and key.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "io/MaterialsFile.hpp"

using oredem::MaterialLibrary;
using oredem::breakage::BreakageModelKind;
using oredem::io::CaseError;
using oredem::io::CaseReader;
using oredem::io::load_materials_file;

namespace {

const std::string kSource = OREDEM_SOURCE_DIR;
const std::string kData = kSource + "/tests/io/data/";

template <class F>
void check_error(F&& f, const std::string& file, int line, const std::string& key, const std::string& fragment) {
  try {
    f();
  } catch (const CaseError& e) {
    const std::string what = e.what();
    INFO("what(): " << what);
    CHECK(e.file() == file);
    CHECK(e.line() == line);
    CHECK(e.key() == key);
    const std::string prefix =
        file + ":" + std::to_string(line) + ": " + (key.empty() ? std::string() : "key '" + key + "': ");
    CHECK(what.rfind(prefix, 0) == 0);
    CHECK(what.find(fragment) != std::string::npos);
    return;
  }
  FAIL("no CaseError was thrown (expected one at " << file << ":" << line << " for key '" << key << "')");
}

/// A valid materials file; the error tests change one line of it.
const std::string kBase = R"(materials:
  ore:
    density: 2930 kg/m3
    young_modulus: 5e8 Pa
    breakage:
      model: tavares
      e_inf: 213.5 J/kg
      d0: 8.073 mm
      phi: 1.219
      sigma: 0.799
      gamma: 5.0
      A: 67.7 %
      b_prime: 0.029
      tn:
        t1.2: [0.51, 11.95]
        t1.5: [1.07, 13.87]
        t2: [1.01, 8.09]
        t4: [1.08, 3.03]
        t25: [1.01, 0.53]
        t50: [1.03, 0.36]
        t75: [1.03, 0.30]
  steel:
    density: 7800 kg/m3
    young_modulus: 1e11 Pa
    breakage: unbreakable
pairs:
  - materials: [ore, steel]
    static_friction: 0.5
    dynamic_friction: 0.5
    restitution: 0.3
)";

/// kBase with the first \p from replaced by \p to (which must occur).
std::string with(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

/// The 1-based line of the first occurrence of \p fragment in \p text.
int line_of(const std::string& text, const std::string& fragment) {
  const auto at = text.find(fragment);
  REQUIRE(at != std::string::npos);
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

/// Reads \p text as a materials file called "inline.yaml" (only materials: and pairs: allowed).
MaterialLibrary read(const std::string& text) {
  const auto root = CaseReader::from_string(text, "inline.yaml").root();
  root.check_keys({"materials", "pairs"});
  return oredem::io::read_material_library(root);
}

/// Checks that reading \p text fails at the line holding \p at_fragment, for \p key.
void check_text_error(const std::string& text, const std::string& at_fragment, const std::string& key,
                      const std::string& message) {
  check_error([&] { read(text); }, "inline.yaml", line_of(text, at_fragment), key, message);
}

}  // namespace

TEST_CASE("materials: the shipped cases/materials.yaml, copper ore value by value", "[io][materials]") {
  const MaterialLibrary lib = load_materials_file(kSource + "/cases/materials.yaml");
  REQUIRE(lib.materials.size() == 5);
  const int i = lib.find("copper_ore");
  REQUIRE(i >= 0);
  const auto& cu = lib.materials[static_cast<std::size_t>(i)].props;
  CHECK(cu.density == 2930.0);
  CHECK(cu.young_modulus == 5e8);
  CHECK(cu.model == BreakageModelKind::tavares);
  const auto& t = cu.tavares;
  CHECK(t.e_inf == 213.5);
  CHECK(t.d0 == 8.073e-3);
  CHECK(t.phi == 1.219);
  CHECK(t.sigma == 0.799);
  CHECK(t.e_max == 0.0);  // none: no truncation
  CHECK(t.gamma == 5.0);
  CHECK(t.A == 67.7);
  CHECK(t.b_prime == 0.029);
  const double alpha[] = {0.51, 1.07, 1.01, 1.08, 1.01, 1.03, 1.03};
  const double beta[] = {11.95, 13.87, 8.09, 3.03, 0.53, 0.36, 0.30};
  for (int k = 0; k < oredem::breakage::kNumTn; ++k) {
    INFO("t" << oredem::breakage::tn_ratio(k));
    CHECK(t.alpha[k] == alpha[k]);
    CHECK(t.beta[k] == beta[k]);
  }
  CHECK(t.min_specific_energy == 0.1);
  CHECK(t.min_breakage_ratio == 0.05);
}

TEST_CASE("materials: the shipped file, the other ores, steel and every pair", "[io][materials]") {
  const MaterialLibrary lib = load_materials_file(kSource + "/cases/materials.yaml");
  auto props = [&](const char* name) -> const oredem::MaterialProperties& {
    const int i = lib.find(name);
    REQUIRE(i >= 0);
    return lib.materials[static_cast<std::size_t>(i)].props;
  };
  const auto& gr = props("granulite");
  CHECK(gr.density == 2790.0);
  CHECK(gr.tavares.e_inf == 130.7);
  CHECK(gr.tavares.d0 == 1.10e-3);
  CHECK(gr.tavares.phi == 1.990);
  CHECK(gr.tavares.sigma == 0.903);
  CHECK(gr.tavares.gamma == 5.4);
  CHECK(gr.tavares.A == 47.5);
  CHECK(gr.tavares.b_prime == 0.027);
  CHECK(gr.tavares.alpha[0] == 0.43);
  CHECK(gr.tavares.beta[6] == 0.31);
  const auto& l1 = props("limestone_1");
  CHECK(l1.density == 2710.0);
  CHECK(l1.tavares.e_inf == 7.0);
  CHECK(l1.tavares.d0 == 0.1);
  CHECK(l1.tavares.phi == 0.8);
  CHECK(l1.tavares.sigma == 0.801);
  CHECK(l1.tavares.A == 53.3);
  CHECK(l1.tavares.b_prime == 0.033);
  CHECK(l1.tavares.alpha[6] == 1.92);
  CHECK(l1.tavares.beta[0] == 7.78);
  const auto& l2 = props("limestone_2");
  CHECK(l2.density == 2980.0);
  CHECK(l2.tavares.e_inf == 150.0);
  CHECK(l2.tavares.d0 == 0.79e-3);
  CHECK(l2.tavares.phi == 1.3);
  CHECK(l2.tavares.sigma == 0.600);
  CHECK(l2.tavares.gamma == 5.0);
  CHECK(l2.tavares.A == 63.4);
  CHECK(l2.tavares.alpha[0] == 0.08);
  CHECK(l2.tavares.beta[6] == 0.22);
  for (const char* ore : {"copper_ore", "granulite", "limestone_1", "limestone_2"}) {
    INFO(ore);
    CHECK(props(ore).young_modulus == 5e8);
    CHECK(props(ore).model == BreakageModelKind::tavares);
    CHECK(props(ore).tavares.e_max == 0.0);
  }
  const auto& steel = props("steel");
  CHECK(steel.density == 7800.0);
  CHECK(steel.young_modulus == 1e11);
  CHECK(steel.model == BreakageModelKind::unbreakable);

  // Every pair is there, in either order, with the spec's contact parameters.
  CHECK(lib.pairs.size() == 15);
  CHECK(oredem::io::missing_pairs(lib).empty());
  const char* ores[] = {"copper_ore", "granulite", "limestone_1", "limestone_2"};
  for (const char* a : ores) {
    for (const char* b : ores) {
      INFO(a << " / " << b);
      const auto& p = oredem::io::pair_properties(lib, a, b);
      CHECK(p.static_friction == 0.8);
      CHECK(p.dynamic_friction == 0.8);
      CHECK(p.tangential_stiffness_ratio == 1.0);
      CHECK(p.restitution == 0.3);
    }
    for (const auto& p : {oredem::io::pair_properties(lib, a, "steel"), oredem::io::pair_properties(lib, "steel", a)}) {
      CHECK(p.static_friction == 0.5);
      CHECK(p.dynamic_friction == 0.5);
      CHECK(p.tangential_stiffness_ratio == 1.0);
      CHECK(p.restitution == 0.3);
    }
  }
  const auto& ss = oredem::io::pair_properties(lib, lib.find("steel"), lib.find("steel"));
  CHECK(ss.static_friction == 0.3);
  CHECK(ss.dynamic_friction == 0.3);
  CHECK(ss.restitution == 0.3);
}

TEST_CASE("materials: optional forms, Ab-t10 and defaults", "[io][materials]") {
  const MaterialLibrary lib = load_materials_file(kData + "materials_small.yaml");
  REQUIRE(lib.materials.size() == 3);
  const auto& ore = lib.materials[0].props;
  CHECK(lib.materials[0].name == "ore");
  CHECK(ore.density == 2930.0);
  CHECK(ore.young_modulus == 5e8);
  CHECK(ore.tavares.e_max == 2000.0);
  CHECK(ore.tavares.A == 67.7);
  CHECK(ore.tavares.alpha[3] == 1.08);
  CHECK(ore.tavares.min_specific_energy == 0.1);  // defaults
  CHECK(ore.tavares.min_breakage_ratio == 0.05);
  const auto& jk = lib.materials[1].props;
  CHECK(jk.model == BreakageModelKind::ab_t10);
  CHECK(jk.ab_t10.M == 55.0);
  CHECK(jk.ab_t10.S == 0.0123);
  CHECK(jk.ab_t10.d_ref == 0.01);
  CHECK(jk.ab_t10.e_min_ref == 0.5);
  CHECK(jk.ab_t10.min_specific_energy == 0.2);  // its own parameters, not the Tavares ones
  CHECK(jk.ab_t10.min_breakage_ratio == 0.04);
  CHECK(jk.ab_t10.alpha[3] == 1.08);
  CHECK(jk.ab_t10.beta[6] == 0.30);
  CHECK(jk.tavares.alpha[3] == 0.0);  // left unset
  CHECK(lib.materials[2].props.model == BreakageModelKind::unbreakable);
  const auto& p = oredem::io::pair_properties(lib, "ball", "ore");
  CHECK(p.dynamic_friction == 0.4);
  CHECK(p.tangential_stiffness_ratio == 1.0);  // default
  CHECK(oredem::io::pair_properties(lib, "ball", "ball").tangential_stiffness_ratio == 0.8);
  CHECK(oredem::io::find_pair(lib, "ore", "jk_ore") == nullptr);
  const auto missing = oredem::io::missing_pairs(lib);
  REQUIRE(missing.size() == 4);
  CHECK(missing[0] == std::make_pair(std::string("ore"), std::string("ore")));
  try {
    oredem::io::pair_properties(lib, "ore", "jk_ore");
    FAIL("no error for a missing pair");
  } catch (const std::out_of_range& e) {
    CHECK(std::string(e.what()) == "no contact parameters for the materials 'ore' and 'jk_ore': add the pair to the 'pairs:' list");
  }
  CHECK_THROWS_AS(oredem::io::pair_properties(lib, 0, 7), std::out_of_range);
}

TEST_CASE("materials: a case file can embed materials beside its own keys", "[io][materials]") {
  const std::string text = "name: bed\n" + kBase + "seed: 3\n";
  const auto root = CaseReader::from_string(text, "case.yaml").root();
  const MaterialLibrary lib = oredem::io::read_material_library(root);
  CHECK(lib.materials.size() == 2);
  CHECK(lib.pairs.size() == 1);
  CHECK(root.integer("seed") == 3);
}

TEST_CASE("materials: errors in files name the file, line and key", "[io][materials]") {
  const std::string unknown = kData + "materials_unknown_pair.yaml";
  check_error([&] { load_materials_file(unknown); }, unknown, 12, "pairs[1].materials[1]",
              "unknown material 'steal'; materials: ore");
  const std::string dup = kData + "materials_duplicate.yaml";
  check_error([&] { load_materials_file(dup); }, dup, 7, "materials.ore", "duplicate key (first at line 3)");
  const std::string syntax = kData + "syntax_error.yaml";
  check_error([&] { load_materials_file(syntax); }, syntax, 5, "", "YAML syntax error");
}

TEST_CASE("materials: every validation error", "[io][materials]") {
  SECTION("unknown top-level key, with a suggestion") {
    check_text_error(with("pairs:", "pair:"), "pair:", "pair", "unknown key 'pair' (did you mean 'pairs'?)");
  }
  SECTION("unknown material key, with a suggestion") {
    check_text_error(with("    density: 2930", "    densty: 2930"), "densty", "materials.ore.densty",
                     "unknown key 'densty' (did you mean 'density'?); allowed keys: density, young_modulus, poisson_ratio, breakage");
  }
  SECTION("unknown breakage key") {
    check_text_error(with("      phi: 1.219", "      phi: 1.219\n      e_infinity: 3 J/kg"), "e_infinity",
                     "materials.ore.breakage.e_infinity", "unknown key 'e_infinity'");
  }
  SECTION("missing required keys name the parent's line") {
    check_text_error(with("      sigma: 0.799\n", ""), "    breakage:", "materials.ore.breakage.sigma", "missing required key");
    check_text_error(with("    density: 2930 kg/m3\n", ""), "  ore:", "materials.ore.density", "missing required key");
    check_text_error(with("    breakage: unbreakable\n", ""), "  steel:", "materials.steel.breakage", "missing required key");
    check_text_error(with("    restitution: 0.3\n", ""), "  - materials:", "pairs[0].restitution", "missing required key");
    check_error([] { read("pairs: []\n"); }, "inline.yaml", 1, "materials", "missing required key");
  }
  SECTION("tn keys: each present exactly once") {
    check_text_error(with("        t25: [1.01, 0.53]\n", ""), "      tn:", "materials.ore.breakage.tn.t25",
                     "missing required key");
    check_text_error(with("        t25: [1.01, 0.53]", "        t4: [1.01, 0.53]"), "t4: [1.01, 0.53]",
                     "materials.ore.breakage.tn.t4", "duplicate key (first at line 18)");
    check_text_error(with("        t25: [1.01, 0.53]", "        t10: [1.01, 0.53]"), "t10",
                     "materials.ore.breakage.tn.t10", "unknown key 't10'");
    check_text_error(with("        t4: [1.08, 3.03]", "        t4: [1.08]"), "t4:", "materials.ore.breakage.tn.t4",
                     "expected a sequence of 2 values, got 1");
    std::string scalar_tn = kBase;
    const auto from = scalar_tn.find("      tn:\n");
    scalar_tn.replace(from, scalar_tn.find("  steel:") - from, "      tn: 3\n");
    check_text_error(scalar_tn, "tn: 3", "materials.ore.breakage.tn", "expected a map of keys, got the value '3'");
  }
  SECTION("alpha and beta must be positive") {
    check_text_error(with("[1.08, 3.03]", "[0, 3.03]"), "[0, 3.03]", "materials.ore.breakage.tn.t4[0]",
                     "must be positive, got 0");
    check_text_error(with("[1.08, 3.03]", "[1.08, -3.03]"), "[1.08, -3.03]", "materials.ore.breakage.tn.t4[1]",
                     "must be positive, got -3.03");
  }
  SECTION("sigma, density and other parameters must be positive") {
    check_text_error(with("sigma: 0.799", "sigma: 0"), "sigma:", "materials.ore.breakage.sigma", "must be positive, got 0");
    check_text_error(with("density: 2930 kg/m3", "density: -2930 kg/m3"), "density:", "materials.ore.density",
                     "must be positive, got '-2930 kg/m3'");
    check_text_error(with("d0: 8.073 mm", "d0: 0 mm"), "d0:", "materials.ore.breakage.d0", "must be positive");
    check_text_error(with("A: 67.7 %", "A: 167.7 %"), "A:", "materials.ore.breakage.A", "must not exceed 100 %");
    check_text_error(with("restitution: 0.3", "restitution: 1.3"), "restitution:", "pairs[0].restitution",
                     "must not exceed 1");
    check_text_error(with("static_friction: 0.5", "static_friction: -0.5"), "static_friction:",
                     "pairs[0].static_friction", "must not be negative, got -0.5");
    check_text_error(with("b_prime: 0.029", "b_prime: 0.029\n      min_breakage_ratio: 1.5"), "min_breakage_ratio",
                     "materials.ore.breakage.min_breakage_ratio", "must be below 1");
  }
  SECTION("e_max: none, empty or a positive specific energy") {
    CHECK(read(with("gamma: 5.0", "gamma: 5.0\n      e_max:")).materials[0].props.tavares.e_max == 0.0);
    CHECK(read(with("gamma: 5.0", "gamma: 5.0\n      e_max: none")).materials[0].props.tavares.e_max == 0.0);
    CHECK(read(with("gamma: 5.0", "gamma: 5.0\n      e_max: 1 kJ/kg")).materials[0].props.tavares.e_max == 1000.0);
    check_text_error(with("gamma: 5.0", "gamma: 5.0\n      e_max: 0 J/kg"), "e_max", "materials.ore.breakage.e_max",
                     "must be positive, got '0 J/kg'");
    check_text_error(with("gamma: 5.0", "gamma: 5.0\n      e_max: lots"), "e_max", "materials.ore.breakage.e_max",
                     "expected a number with a unit for a specific energy (J/kg), got 'lots'");
  }
  SECTION("bad units and wrong dimensions") {
    check_text_error(with("e_inf: 213.5 J/kg", "e_inf: 213.5 J/kilo"), "e_inf", "materials.ore.breakage.e_inf",
                     "unknown unit 'kilo'");
    check_text_error(with("e_inf: 213.5 J/kg", "e_inf: 213.5 J"), "e_inf", "materials.ore.breakage.e_inf",
                     "expected a specific energy (J/kg), got an energy (J)");
    check_text_error(with("density: 2930 kg/m3", "density: 2930"), "density:", "materials.ore.density",
                     "a density needs a unit");
    check_text_error(with("young_modulus: 5e8 Pa", "young_modulus: 5e8 N"), "5e8 N", "materials.ore.young_modulus",
                     "expected a pressure (Pa), got a force (N)");
  }
  SECTION("wrong types") {
    check_text_error(with("phi: 1.219", "phi: {a: 1}"), "phi:", "materials.ore.breakage.phi", "expected a number, got a map");
    check_text_error(with("  ore:\n", "  ore: 3\n  unused:\n"), "ore: 3", "materials.ore", "expected a map of keys, got the value '3'");
    const std::string map_pairs = kBase.substr(0, kBase.find("pairs:")) + "pairs: {a: 1}\n";
    check_text_error(map_pairs, "pairs:", "pairs", "expected a sequence, got a map");
  }
  SECTION("breakage models") {
    check_text_error(with("model: tavares", "model: tavars"), "model:", "materials.ore.breakage.model",
                     "unknown value 'tavars' (did you mean 'tavares'?); allowed: tavares, ab_t10, unbreakable");
    check_text_error(with("breakage: unbreakable", "breakage: tavares"), "breakage: tavares", "materials.steel.breakage",
                     "the tavares model needs its parameters");
    check_text_error(with("breakage: unbreakable", "breakage: {model: unbreakable, e_inf: 3 J/kg}"), "breakage: {",
                     "materials.steel.breakage.e_inf", "unknown key 'e_inf'");
    // An Ab-t10 material needs its progeny's t_n (3.26).
    check_text_error(with("breakage: unbreakable", "breakage: {model: ab_t10, M: 50 %, S: 0.01 kg/J, d_ref: 1 mm, e_min_ref: 0 J/kg}"),
                     "breakage: {", "materials.steel.breakage.tn", "missing required key");
    check_text_error(with("breakage: unbreakable", "breakage: {model: ab_t10, M: 50 %, S: 0.01, d_ref: 1 mm, e_min_ref: 0 J/kg}"),
                     "breakage: {", "materials.steel.breakage.S", "an inverse specific energy needs a unit");
  }
  SECTION("pairs: unknown material, duplicates, wrong size") {
    check_text_error(with("[ore, steel]", "[ore, steal]"), "[ore, steal]", "pairs[0].materials[1]",
                     "unknown material 'steal' (did you mean 'steel'?); materials: ore, steel");
    const std::string twice = kBase + "  - { materials: [steel, ore], static_friction: 0.5, dynamic_friction: 0.5, restitution: 0.3 }\n";
    check_text_error(twice, "[steel, ore]", "pairs[1].materials", "duplicate pair 'steel'/'ore' (first at line 27)");
    check_text_error(with("[ore, steel]", "[ore, steel, ore]"), "[ore, steel, ore]", "pairs[0].materials",
                     "expected a sequence of 2 values, got 3");
    check_text_error(with("    dynamic_friction: 0.5\n", "    dynamic_friction: 0.5\n    friction: 0.5\n"), "    friction",
                     "pairs[0].friction", "unknown key 'friction'");
  }
  SECTION("duplicate material") {
    check_text_error(with("  steel:", "  ore:"), "  ore:\n    density: 7800", "materials.ore", "duplicate key (first at line 2)");
  }
}

TEST_CASE("materials: contact_law and poisson_ratio, and their errors", "[io][materials]") {
  const std::string hertz = with("    restitution: 0.3", "    contact_law: hertz_mindlin\n    restitution: 0.3");
  const std::string both_nu = [&] {
    std::string t = hertz;
    t.replace(t.find("    young_modulus: 5e8 Pa"), 25, "    young_modulus: 5e8 Pa\n    poisson_ratio: 0.25");
    t.replace(t.find("    young_modulus: 1e11 Pa"), 26, "    young_modulus: 1e11 Pa\n    poisson_ratio: 0.3");
    return t;
  }();
  SECTION("the default law is hysteretic_linear, and a material may give no Poisson's ratio") {
    const MaterialLibrary lib = read(kBase);
    CHECK(lib.pairs[0].props.law == oredem::ContactLawKind::hysteretic_linear);
    CHECK(std::isnan(lib.materials[0].props.poisson_ratio));
  }
  SECTION("hertz_mindlin with both Poisson's ratios") {
    const MaterialLibrary lib = read(both_nu);
    CHECK(lib.pairs[0].props.law == oredem::ContactLawKind::hertz_mindlin);
    CHECK(lib.materials[0].props.poisson_ratio == 0.25);
    CHECK(lib.materials[1].props.poisson_ratio == 0.3);
  }
  SECTION("hertz_mindlin without a material's Poisson's ratio: at the pair's material") {
    check_text_error(hertz, "[ore, steel]", "pairs[0].materials[0]",
                     "contact_law hertz_mindlin needs the Poisson's ratio of material 'ore': add poisson_ratio to it");
  }
  SECTION("hertz_mindlin refuses tangential_stiffness_ratio") {
    const std::string t = [&] {
      std::string u = both_nu;
      u.replace(u.find("    restitution: 0.3"), 20, "    tangential_stiffness_ratio: 0.8\n    restitution: 0.3");
      return u;
    }();
    check_text_error(t, "tangential_stiffness_ratio", "pairs[0].tangential_stiffness_ratio",
                     "tangential_stiffness_ratio is for hysteretic_linear");
  }
  SECTION("an unknown law names the known ones") {
    check_text_error(with("    restitution: 0.3", "    contact_law: hertz\n    restitution: 0.3"), "contact_law",
                     "pairs[0].contact_law", "hertz_mindlin");
  }
  SECTION("Poisson's ratio between -1 and 0.5") {
    check_text_error(with("    young_modulus: 5e8 Pa", "    young_modulus: 5e8 Pa\n    poisson_ratio: 0.5"),
                     "poisson_ratio", "materials.ore.poisson_ratio", "must lie between -1 and 0.5");
    check_text_error(with("    young_modulus: 5e8 Pa", "    young_modulus: 5e8 Pa\n    poisson_ratio: -1"),
                     "poisson_ratio", "materials.ore.poisson_ratio", "must lie between -1 and 0.5");
  }
}

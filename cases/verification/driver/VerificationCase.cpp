// Verification case files (VerificationCase.hpp): the `verification:` section parsed with
// io/CaseReader (FILE:LINE: key errors).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "breakage/Parameters.hpp"
#include "cases/verification/driver/VerificationCase.hpp"
#include "core/Units.hpp"
#include "io/CaseFile.hpp"
#include "io/CaseReader.hpp"
#include "io/MaterialsFile.hpp"
#include "io/QuantityText.hpp"

namespace oredem::verification {

namespace {

namespace fs = std::filesystem;
using oredem::Bound;
using io::CaseError;
using io::CaseNode;
using io::CaseReader;

/// A sequence of quantities; a bare number takes the unit of the last element that has one.
std::vector<double> quantities(const CaseNode& node, Quantity q, Bound bound) {
  const std::vector<CaseNode> e = node.expect_sequence().elements();
  if (e.empty()) node.fail("needs at least one value");
  std::string unit;
  for (const CaseNode& x : e)
    if (x.is_scalar())
      if (std::string u = io::unit_part(x.as_string()); !u.empty()) unit = u;
  std::vector<double> out;
  for (const CaseNode& x : e) out.push_back(x.as_quantity(q, bound, unit));
  return out;
}

VerificationCase read_case(const CaseReader& reader, const std::string& base_dir) {
  const CaseNode root = reader.root().expect_map();
  root.check_keys({"materials", "pairs", "materials_file", "verification"});
  VerificationCase c;
  c.file = reader.file();
  c.name = fs::path(reader.file()).stem().string();
  c.materials = io::read_case_materials(root, base_dir);

  const CaseNode v = root.map("verification");
  v.check_keys({"type", "material", "size", "size_range", "shape", "energies", "energy", "particles_per_energy", "drops",
                "seed", "min_size", "plate_material", "gamma", "weight_mass_ratio", "gap", "replace_broken",
                "loading_steps", "orientation", "stations_per_run", "weight", "fragment_inheritance", "output"});
  c.type = v.enumeration("type", io::Choices<VerificationType>{
                                     {"single_impact", VerificationType::single_impact},
                                     {"drop_weight", VerificationType::drop_weight},
                                     {"drop_weight_fragmentation", VerificationType::drop_weight_fragmentation},
                                     {"repeated_impacts", VerificationType::repeated_impacts}});
  const bool repeated = c.type == VerificationType::repeated_impacts;
  const bool fragmentation = c.type == VerificationType::drop_weight_fragmentation;
  const bool drop_weight = c.type == VerificationType::drop_weight || fragmentation;

  const CaseNode mat = v.child("material");
  c.material = io::material_index(c.materials, mat);
  MaterialProperties& ore = c.materials.materials[c.material].props;
  // Tavares: every type. Ab-t10: single and repeated impacts, against its (3.39). Not the drop
  // weight: a station is over when its weight turns back, at the peak of the compression, before
  // the particle's event has ended and so before Ab-t10 decides (breakage/AbT10.hpp); nor
  // fragmentation, whose reference is the Tavares UFRJ progeny (3.23).
  const bool ab_t10 = ore.model == breakage::BreakageModelKind::ab_t10;
  if (ore.model != breakage::BreakageModelKind::tavares && !(ab_t10 && !drop_weight))
    mat.fail("material '" + c.materials.materials[c.material].name + "' does not follow the Tavares model" +
             (ab_t10 ? " (an Ab-t10 material has single_impact and repeated_impacts cases)" : "") +
             ": the verification compares with its analytical curves");
  if (const auto g = v.optional_child("gamma")) {
    if (ab_t10) g->fail("gamma is the Tavares damage constant: an Ab-t10 material has none");
    ore.tavares.gamma = g->as_number(Bound::positive);
  }

  const auto plate = v.optional_child("plate_material");
  c.plate_material = plate ? io::material_index(c.materials, *plate) : c.materials.find("steel");
  if (c.plate_material < 0) v.fail("plate_material is required (this library has no material 'steel')");
  if (c.materials.materials[c.plate_material].props.model != breakage::BreakageModelKind::unbreakable)
    (plate ? *plate : v).fail("the plate material '" + c.materials.materials[c.plate_material].name +
                              "' must be unbreakable (breakage: unbreakable)");
  if (!io::find_pair(c.materials, c.materials.materials[c.material].name, c.materials.materials[c.plate_material].name))
    v.fail("the materials have no contact parameters for the pair " + c.materials.materials[c.material].name + " / " +
           c.materials.materials[c.plate_material].name);
  if (drop_weight && !io::find_pair(c.materials, c.materials.materials[c.plate_material].name,
                                    c.materials.materials[c.plate_material].name))
    v.fail("a drop weight needs contact parameters for the pair " + c.materials.materials[c.plate_material].name +
           " / " + c.materials.materials[c.plate_material].name);

  if (v.has("size") == v.has("size_range")) v.fail("give size or size_range (one of them)");
  if (const auto s = v.optional_child("size")) {
    c.size_min = c.size_max = s->as_quantity(Quantity::length, Bound::positive);
  } else {
    const CaseNode r = v.child("size_range");
    const std::vector<double> sr = quantities(r.expect_sequence(2), Quantity::length, Bound::positive);
    if (!(sr[0] < sr[1])) r.fail("the smaller size comes first and must be below the larger");
    c.size_min = sr[0];
    c.size_max = sr[1];
  }

  c.shape = spec_particle_shape(1);
  if (const auto sh = v.optional_child("shape")) {
    sh->expect_map();
    sh->check_keys({"preset", "seed"});
    if (const auto p = sh->optional_child("preset")) {
      const long long k = p->as_integer();
      if (k < 1 || k > 4) p->fail("preset must be 1, 2, 3 or 4 (the spec's shapes #1-#4), got " + std::to_string(k));
      c.shape = spec_particle_shape(static_cast<int>(k));
    }
    c.shape_seed = static_cast<std::uint64_t>(sh->integer_or("seed", 7, Bound::non_negative));
  }

  if (repeated) {
    if (v.has("energies")) v.child("energies").fail("repeated_impacts takes one energy: energy: 94.7 J/kg");
    c.energies = {v.quantity("energy", Quantity::specific_energy, Bound::positive)};
    c.drops = static_cast<int>(v.integer("drops", Bound::positive));
    if (c.drops > 1000) v.child("drops").fail("must be at most 1000");
  } else {
    if (v.has("energy")) v.child("energy").fail("this type takes a list: energies: [a, b, c J/kg]");
    if (v.has("drops")) v.child("drops").fail("only repeated_impacts takes drops");
    c.energies = quantities(v.child("energies"), Quantity::specific_energy, Bound::positive);
    for (std::size_t k = 1; k < c.energies.size(); ++k)
      if (!(c.energies[k] > c.energies[k - 1])) v.child("energies").fail("the energies must increase");
  }
  const CaseNode ppe = v.child("particles_per_energy");
  const long long n = ppe.as_integer(Bound::positive);
  if (n > 100000) ppe.fail("must be at most 100000");
  c.particles_per_energy = static_cast<int>(n);
  c.seed = static_cast<std::uint64_t>(v.integer_or("seed", 1, Bound::non_negative));
  const CaseNode ms = v.child("min_size");
  c.min_size = ms.as_quantity(Quantity::length, Bound::positive);
  if (!(c.min_size < c.size_min)) ms.fail("the minimum global size must be below the particle size");
  if (const auto w = v.optional_child("weight_mass_ratio")) {
    if (!drop_weight) w->fail("only drop weight tests have a weight");
    c.weight_mass_ratio = w->as_number(Bound::positive);
    if (c.weight_mass_ratio < 5) w->fail("the weight must be much heavier than the particle (a ratio of at least 5)");
  }
  c.weight_guided = c.type == VerificationType::drop_weight;
  if (const auto w = v.optional_child("weight")) {
    if (!drop_weight) w->fail("only drop weight tests have a weight");
    c.weight_guided = w->as_enum(io::Choices<bool>{{"guided", true}, {"free", false}});
  }
  if (const auto g = v.optional_child("gap")) {
    c.gap = g->as_number(Bound::positive);
    if (c.gap > 2) g->fail("is a fraction of the particle size, at most 2");
  }
  c.resting = drop_weight;
  if (const auto o = v.optional_child("orientation")) {
    c.resting = o->as_enum(io::Choices<bool>{{"resting", true}, {"random", false}});
    if (c.resting && !drop_weight) o->fail("only a particle on an anvil (drop weight tests) can rest; impacts use random");
  }
  c.replace_broken = fragmentation;
  if (const auto r = v.optional_child("replace_broken")) {
    c.replace_broken = r->as_bool();
    if (fragmentation && !c.replace_broken) r->fail("fragmentation needs the fragments: replace_broken must be true");
  }
  if (const auto r = v.optional_child("stations_per_run")) {
    if (!fragmentation) r->fail("only drop_weight_fragmentation splits its stations over several simulations");
    const long long k = r->as_integer(Bound::positive);
    if (k > 100000) r->fail("must be at most 100000");
    c.stations_per_run = static_cast<int>(k);
  }
  if (const auto f = v.optional_child("fragment_inheritance")) {
    if (!c.replace_broken) f->fail("only a case that cuts its broken particles (replace_broken) has fragments");
    c.fragment_inheritance = f->as_enum(io::Choices<FragmentInheritance>{{"none", FragmentInheritance::none},
                                                                         {"damage", FragmentInheritance::damage},
                                                                         {"stored_energy", FragmentInheritance::stored_energy}});
  }
  c.loading_steps = static_cast<int>(v.integer_or("loading_steps", 15, Bound::positive));
  if (c.loading_steps > 1000) v.child("loading_steps").fail("must be at most 1000");
  c.output = v.string_or("output", "");
  return c;
}

}  // namespace

const char* type_name(VerificationType t) {
  switch (t) {
    case VerificationType::single_impact: return "single_impact";
    case VerificationType::drop_weight: return "drop_weight";
    case VerificationType::drop_weight_fragmentation: return "drop_weight_fragmentation";
    case VerificationType::repeated_impacts: return "repeated_impacts";
  }
  return "?";
}

bool is_verification_case(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  const CaseReader reader = CaseReader::from_file(path);
  const CaseNode root = reader.root();
  return root.is_map() && root.has("verification");
}

VerificationCase read_verification_case(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw CaseError(path, 0, "", "no such case file");
  const CaseReader reader = CaseReader::from_file(path);
  const std::string dir = fs::path(path).parent_path().string();
  return read_case(reader, dir.empty() ? "." : dir);
}

VerificationCase read_verification_string(const std::string& text, const std::string& file_name,
                                          const std::string& base_dir) {
  return read_case(CaseReader::from_string(text, file_name), base_dir);
}

}  // namespace oredem::verification

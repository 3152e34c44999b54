#include "io/MaterialsFile.hpp"

#include <stdexcept>

namespace oredem::io {
namespace {

using breakage::BreakageModelKind;
using breakage::kNumTn;

const Choices<ContactLawKind> kLaws{
    {"hysteretic_linear", ContactLawKind::hysteretic_linear},
    {"hertz_mindlin", ContactLawKind::hertz_mindlin},
};

const Choices<BreakageModelKind> kModels{
    {"tavares", BreakageModelKind::tavares},
    {"ab_t10", BreakageModelKind::ab_t10},
    {"unbreakable", BreakageModelKind::unbreakable},
};

/// The t_n description of either model (\p p: TavaresParameters or AbT10Parameters).
template <class ProgenyParameters>
void read_tn(const CaseNode& tn, ProgenyParameters& p) {
  tn.check_keys(tn_keys());
  for (int k = 0; k < kNumTn; ++k) {
    const CaseNode ab = tn.child(tn_keys()[static_cast<std::size_t>(k)]);
    const std::vector<double> v = ab.as_numbers(2, Bound::positive);
    p.alpha[k] = v[0];
    p.beta[k] = v[1];
  }
}

/// The practical parameters of spec sections 3 and 9, which both models have (each in its own
/// parameters: \p p is TavaresParameters or AbT10Parameters).
template <class ModelParameters>
void read_practical(const CaseNode& b, ModelParameters& p) {
  p.min_specific_energy = b.quantity_or("min_specific_energy", Quantity::specific_energy, 0.1, Bound::positive);
  if (const auto r = b.optional_child("min_breakage_ratio")) {
    p.min_breakage_ratio = r->as_quantity(Quantity::dimensionless, Bound::positive);
    r->require(p.min_breakage_ratio < 1, "must be below 1 (a fraction of the parent's size)");
  }
}

double read_percent(const CaseNode& b, const std::string& key) {
  const CaseNode c = b.child(key);
  const double v = c.as_quantity(Quantity::percent, Bound::positive);
  c.require(v <= 100, "must not exceed 100 %");
  return v;
}

void read_tavares(const CaseNode& b, breakage::TavaresParameters& p) {
  b.check_keys({"model", "e_inf", "d0", "phi", "sigma", "e_max", "gamma", "A", "b_prime", "tn",
                "min_specific_energy", "min_breakage_ratio"});
  p.e_inf = b.quantity("e_inf", Quantity::specific_energy, Bound::positive);
  p.d0 = b.quantity("d0", Quantity::length, Bound::positive);
  p.phi = b.number("phi", Bound::positive);
  p.sigma = b.number("sigma", Bound::positive);
  p.e_max = 0;  // no truncation
  if (const auto e = b.optional_child("e_max")) {
    if (!e->is_null() && !(e->is_scalar() && e->as_string() == "none"))
      p.e_max = e->as_quantity(Quantity::specific_energy, Bound::positive);
  }
  p.gamma = b.number("gamma", Bound::positive);
  p.A = read_percent(b, "A");
  p.b_prime = b.number("b_prime", Bound::positive);
  read_tn(b.map("tn"), p);
  read_practical(b, p);
}

void read_ab_t10(const CaseNode& b, MaterialProperties& m) {
  b.check_keys({"model", "M", "S", "d_ref", "e_min_ref", "tn", "min_specific_energy", "min_breakage_ratio"});
  m.ab_t10.M = read_percent(b, "M");
  m.ab_t10.S = b.quantity("S", Quantity::inverse_specific_energy, Bound::positive);
  m.ab_t10.d_ref = b.quantity("d_ref", Quantity::length, Bound::positive);
  m.ab_t10.e_min_ref = b.quantity("e_min_ref", Quantity::specific_energy, Bound::non_negative);
  read_tn(b.map("tn"), m.ab_t10);  // its progeny: t_n from its t10 by (3.26)
  read_practical(b, m.ab_t10);
}

void read_breakage(const CaseNode& b, MaterialProperties& m) {
  if (b.is_scalar()) {
    m.model = b.as_enum(kModels);
    if (m.model != BreakageModelKind::unbreakable)
      b.fail("the " + b.as_string() + " model needs its parameters: write a map with 'model: " + b.as_string() +
             "' and them");
    return;
  }
  b.expect_map();
  m.model = b.enumeration("model", kModels);
  switch (m.model) {
    case BreakageModelKind::tavares: read_tavares(b, m.tavares); break;
    case BreakageModelKind::ab_t10: read_ab_t10(b, m); break;
    case BreakageModelKind::unbreakable: b.check_keys({"model"}); break;
  }
}

std::vector<std::string> material_names(const std::vector<Material>& materials) {
  std::vector<std::string> names;
  for (const auto& m : materials) names.push_back(m.name);
  return names;
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

bool same_pair(const MaterialPair& p, const std::string& a, const std::string& b) {
  return (p.first == a && p.second == b) || (p.first == b && p.second == a);
}

MaterialPair read_pair(const CaseNode& node, const std::vector<Material>& materials) {
  node.expect_map();
  node.check_keys({"materials", "contact_law", "static_friction", "dynamic_friction", "tangential_stiffness_ratio",
                   "restitution"});
  const std::vector<CaseNode> names = node.child("materials").expect_sequence(2).elements();
  MaterialPair pair;
  const std::vector<std::string> known = material_names(materials);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string name = names[i].as_string();
    bool found = false;
    for (const auto& k : known) found = found || k == name;
    if (!found) names[i].fail("unknown material '" + name + "'" + did_you_mean(name, known) + "; materials: " + join(known));
    (i == 0 ? pair.first : pair.second) = name;
  }
  if (const auto law = node.optional_child("contact_law")) pair.props.law = law->as_enum(kLaws);
  pair.props.static_friction = node.number("static_friction", Bound::non_negative);
  pair.props.dynamic_friction = node.number("dynamic_friction", Bound::non_negative);
  if (pair.props.law == ContactLawKind::hertz_mindlin) {
    if (const auto r = node.optional_child("tangential_stiffness_ratio"))
      r->fail("contact_law hertz_mindlin takes its tangential stiffness from Mindlin (8 G* sqrt(R* s)): "
              "tangential_stiffness_ratio is for hysteretic_linear");
    // The law needs both materials' Poisson's ratios: say so here, at the pair's line.
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string& name = i == 0 ? pair.first : pair.second;
      for (const auto& m : materials)
        if (m.name == name && !(m.props.poisson_ratio > -1))
          names[i].fail("contact_law hertz_mindlin needs the Poisson's ratio of material '" + name +
                        "': add poisson_ratio to it");
    }
  } else {
    pair.props.tangential_stiffness_ratio = node.number_or("tangential_stiffness_ratio", 1.0, Bound::positive);
  }
  const CaseNode e = node.child("restitution");
  pair.props.restitution = e.as_number(Bound::positive);
  e.require(pair.props.restitution <= 1, "must not exceed 1");
  return pair;
}

}  // namespace

const std::vector<std::string>& tn_keys() {
  static const std::vector<std::string> keys{"t1.2", "t1.5", "t2", "t4", "t25", "t50", "t75"};
  return keys;
}

Material read_material(const std::string& name, const CaseNode& node) {
  node.expect_map();
  node.check_keys({"density", "young_modulus", "poisson_ratio", "breakage"});
  Material m;
  m.name = name;
  m.props.density = node.quantity("density", Quantity::density, Bound::positive);
  m.props.young_modulus = node.quantity("young_modulus", Quantity::pressure, Bound::positive);
  if (const auto nu = node.optional_child("poisson_ratio")) {
    m.props.poisson_ratio = nu->as_number();
    nu->require(m.props.poisson_ratio > -1 && m.props.poisson_ratio < 0.5, "must lie between -1 and 0.5");
  }
  read_breakage(node.child("breakage"), m.props);
  return m;
}

MaterialLibrary read_material_library(const CaseNode& parent) {
  MaterialLibrary lib;
  const CaseNode materials = parent.map("materials");
  for (const auto& [name, node] : materials.entries())  // entries() refuses duplicate names
    lib.materials.push_back(read_material(name, node));
  if (lib.materials.empty()) materials.fail("no materials");

  if (const auto pairs = parent.optional_child("pairs")) {
    std::vector<int> lines;  // line of each pair, for duplicate messages
    for (const CaseNode& node : pairs->elements()) {
      MaterialPair p = read_pair(node, lib.materials);
      for (std::size_t i = 0; i < lib.pairs.size(); ++i)
        if (same_pair(lib.pairs[i], p.first, p.second))
          node.child("materials").fail("duplicate pair '" + p.first + "'/'" + p.second + "' (first at line " +
                                       std::to_string(lines[i]) + ")");
      lib.pairs.push_back(std::move(p));
      lines.push_back(node.line());
    }
  }
  return lib;
}

MaterialLibrary load_materials_file(const std::string& path) {
  const CaseReader reader = CaseReader::from_file(path);
  const CaseNode root = reader.root();
  root.expect_map();
  root.check_keys({"materials", "pairs"});
  return read_material_library(root);
}

const MaterialPairProperties* find_pair(const MaterialLibrary& library, const std::string& a, const std::string& b) {
  for (const auto& p : library.pairs)
    if (same_pair(p, a, b)) return &p.props;
  return nullptr;
}

const MaterialPairProperties& pair_properties(const MaterialLibrary& library, const std::string& a,
                                              const std::string& b) {
  if (const auto* p = find_pair(library, a, b)) return *p;
  throw std::out_of_range("no contact parameters for the materials '" + a + "' and '" + b +
                          "': add the pair to the 'pairs:' list");
}

const MaterialPairProperties& pair_properties(const MaterialLibrary& library, int a, int b) {
  const int n = static_cast<int>(library.materials.size());
  if (a < 0 || a >= n || b < 0 || b >= n)
    throw std::out_of_range("material index out of range: " + std::to_string(a) + ", " + std::to_string(b) +
                            " (the library has " + std::to_string(n) + " materials)");
  return pair_properties(library, library.materials[static_cast<std::size_t>(a)].name,
                         library.materials[static_cast<std::size_t>(b)].name);
}

std::vector<std::pair<std::string, std::string>> missing_pairs(const MaterialLibrary& library) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t i = 0; i < library.materials.size(); ++i)
    for (std::size_t j = i; j < library.materials.size(); ++j) {
      const auto& a = library.materials[i].name;
      const auto& b = library.materials[j].name;
      if (!find_pair(library, a, b)) out.emplace_back(a, b);
    }
  return out;
}

}  // namespace oredem::io

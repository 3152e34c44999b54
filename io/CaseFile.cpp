#include "io/CaseFile.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/ShapeGenerators.hpp"
#include "core/TriangleMesh.hpp"
#include "io/MaterialsFile.hpp"
#include "io/QuantityText.hpp"

namespace oredem::io {

namespace {

namespace fs = std::filesystem;

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

CaseLocation location(const CaseNode& n) { return {n.file(), n.line(), n.key()}; }

/// The quantities of elements \p e (of one sequence); bare numbers take the unit written last
/// among them. \p example is a sequence like \p e with that unit once, for the error's hint.
std::vector<double> quantities(const std::vector<CaseNode>& e, Quantity q, Bound bound, const std::string& example) {
  std::string unit;
  for (const CaseNode& c : e)
    if (c.is_scalar())
      if (std::string u = unit_part(c.as_string()); !u.empty()) unit = u;
  std::vector<double> out;
  if (unit.empty() && q != Quantity::dimensionless) {
    // [0, 0, 0] needs no unit.
    bool zeros = true;
    for (const CaseNode& c : e) zeros = zeros && c.is_scalar() && c.as_number() == 0;
    if (zeros) return std::vector<double>(e.size(), 0.0);
  }
  for (const CaseNode& c : e) {
    try {
      out.push_back(c.as_quantity(q, bound, unit));
    } catch (const CaseError& err) {
      if (unit.empty() && q != Quantity::dimensionless)
        c.fail(err.message() + " (write the unit once, e.g. " + example + ")");
      throw;
    }
  }
  return out;
}

/// \p n quantities of a sequence; bare numbers take the unit written last in the sequence.
std::vector<double> quantities(const CaseNode& node, Quantity q, std::size_t n, Bound bound = Bound::any) {
  node.expect_sequence(n);
  return quantities(node.elements(), q, bound, "[0, 0, 1 " + std::string(si_unit(q)) + "]");
}

Vec3 vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

Vec3 vector_or(const CaseNode& parent, const std::string& key, Quantity q, const Vec3& fallback) {
  const auto c = parent.optional_child(key);
  return c ? vector_quantity(*c, q) : fallback;
}

Vec3 direction_or(const CaseNode& parent, const std::string& key, const Vec3& fallback) {
  const auto c = parent.optional_child(key);
  if (!c) return fallback;
  const Vec3 d = vector_quantity(*c, Quantity::dimensionless);
  if (!(norm(d) > 0)) c->fail("a direction must not be zero");
  return normalized(d);
}

/// \p node's `min` and `max` (lengths), with max above min in every coordinate.
void read_box(const CaseNode& node, Vec3& lo, Vec3& hi) {
  node.expect_map();
  node.check_keys({"min", "max"});
  lo = vector_quantity(node.child("min"), Quantity::length);
  hi = vector_quantity(node.child("max"), Quantity::length);
  for (int d = 0; d < 3; ++d)
    if (!(hi[d] > lo[d])) node.child("max").fail("must be above min in every coordinate");
}

/// A required unit direction at \p parent's \p key: zero is refused.
Vec3 direction(const CaseNode& parent, const std::string& key) {
  parent.child(key);  // required
  return direction_or(parent, key, Vec3{});
}

/// Names of walls, inlets, outlets and sensors: they become parts of series column names
/// ("wall_<name>_...", "inlet_<name>_...").
void check_name(const std::string& name, const CaseNode& n, const std::string& what) {
  bool plain = !name.empty();
  for (char c : name) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  if (!plain) n.fail(what + " name may hold letters, digits, '_' and '-' only");
}

std::string format_point(const Vec3& p) {
  return "[" + format_quantity(p.x, Quantity::length, 4) + ", " + format_quantity(p.y, Quantity::length, 4) + ", " +
         format_quantity(p.z, Quantity::length, 4) + "]";
}

// ---- settings ----

CaseSettings read_settings(const CaseNode& root) {
  const CaseNode s = root.map("settings");
  s.check_keys({"duration", "output_interval", "timestep", "loading_steps", "gravity", "seed", "skin", "minimum_size",
                "fragment_inheritance", "domain"});
  CaseSettings out;
  out.duration = s.quantity("duration", Quantity::time, Bound::positive);
  out.output_interval = s.quantity("output_interval", Quantity::time, Bound::positive);
  out.timestep_at = location(s);
  if (const auto t = s.optional_child("timestep")) {
    out.timestep_at = location(*t);
    out.timestep = (t->is_scalar() && t->as_string() == "auto") ? 0.0 : t->as_quantity(Quantity::time, Bound::positive);
  }
  out.loading_steps = static_cast<int>(s.integer_or("loading_steps", 15, Bound::positive));
  if (out.loading_steps > 1000000) s.child("loading_steps").fail("must be at most 1000000");
  out.gravity = vector_or(s, "gravity", Quantity::acceleration, Vec3{0, 0, -9.81});
  out.seed = static_cast<std::uint64_t>(s.integer_or("seed", 1, Bound::non_negative));
  if (const auto k = s.optional_child("skin"))
    out.skin = (k->is_scalar() && k->as_string() == "auto") ? 0.0 : k->as_quantity(Quantity::length, Bound::positive);
  out.minimum_size_at = location(s);
  if (const auto m = s.optional_child("minimum_size")) {
    out.minimum_size_at = location(*m);
    out.minimum_size = m->as_quantity(Quantity::length, Bound::positive);
  }
  if (const auto f = s.optional_child("fragment_inheritance"))
    out.fragment_inheritance = f->as_enum(Choices<FragmentInheritance>{{"none", FragmentInheritance::none},
                                                                       {"damage", FragmentInheritance::damage},
                                                                       {"stored_energy", FragmentInheritance::stored_energy}});
  out.domain_at = location(s);
  if (const auto d = s.optional_child("domain")) {
    out.domain_at = location(*d);
    if (!(d->is_scalar() && d->as_string() == "auto")) {
      if (!d->is_map()) d->fail("expected auto or { min: [x, y, z], max: [x, y, z] }, got " + d->describe());
      DomainBox box;
      read_box(*d, box.lo, box.hi);
      out.domain = box;
    }
  }
  if (out.output_interval > out.duration) s.child("output_interval").fail("is longer than the duration");
  return out;
}

// ---- shapes ----

CaseShape read_shape(const std::string& name, const CaseNode& n, const std::string& base_dir) {
  n.expect_map();
  CaseShape out;
  out.name = name;
  out.at = location(n);
  out.type = n.enumeration("type", Choices<CaseShapeType>{{"generated", CaseShapeType::generated},
                                                          {"box", CaseShapeType::box},
                                                          {"regular", CaseShapeType::regular},
                                                          {"sphere", CaseShapeType::sphere},
                                                          {"mesh", CaseShapeType::mesh}});
  try {
    switch (out.type) {
      case CaseShapeType::generated: {
        n.check_keys({"type", "preset", "vertical_aspect_ratio", "horizontal_aspect_ratio", "corners",
                      "superquadric_degree", "seed"});
        const std::vector<std::string> params{"vertical_aspect_ratio", "horizontal_aspect_ratio", "corners",
                                              "superquadric_degree"};
        ParticleShapeParams p;
        if (const auto preset = n.optional_child("preset")) {
          for (const auto& k : params)
            if (n.has(k)) n.child(k).fail("give either preset or the four shape parameters, not both");
          const long long k = preset->as_integer();
          if (k < 1 || k > 4) preset->fail("preset must be 1, 2, 3 or 4 (the spec's shapes #1-#4), got " + std::to_string(k));
          p = spec_particle_shape(static_cast<int>(k));
        } else {
          if (!n.has(params[0]))
            n.child("preset").fail("missing required key (or give vertical_aspect_ratio, horizontal_aspect_ratio, "
                                   "corners and superquadric_degree)");
          p.vertical_aspect_ratio = n.number("vertical_aspect_ratio", Bound::positive);
          p.horizontal_aspect_ratio = n.number("horizontal_aspect_ratio", Bound::positive);
          const long long corners = n.integer("corners", Bound::positive);
          if (corners < 6 || corners > 1000) n.child("corners").fail("must be between 6 and 1000");
          p.corners = static_cast<int>(corners);
          p.superquadric_degree = n.number("superquadric_degree", Bound::positive);
          if (!(p.superquadric_degree > 1)) n.child("superquadric_degree").fail("must be above 1 (a convex superquadric)");
        }
        const auto seed = static_cast<std::uint64_t>(n.integer_or("seed", 1, Bound::non_negative));
        out.prototype = generate_particle_shape(p, seed);
        break;
      }
      case CaseShapeType::box: {
        n.check_keys({"type", "size"});
        const std::vector<double> s = quantities(n.child("size"), Quantity::length, 3, Bound::positive);
        out.prototype = make_box(s[0], s[1], s[2]);
        break;
      }
      case CaseShapeType::regular: {
        n.check_keys({"type", "kind", "edge"});
        const auto kind = n.enumeration("kind", Choices<RegularPolyhedron>{{"tetrahedron", RegularPolyhedron::tetrahedron},
                                                                           {"cube", RegularPolyhedron::cube},
                                                                           {"octahedron", RegularPolyhedron::octahedron},
                                                                           {"dodecahedron", RegularPolyhedron::dodecahedron},
                                                                           {"icosahedron", RegularPolyhedron::icosahedron}});
        const double edge = n.quantity_or("edge", Quantity::length, 1.0, Bound::positive);
        out.prototype = make_regular_polyhedron(kind, edge);
        break;
      }
      case CaseShapeType::sphere: n.check_keys({"type"}); break;
      case CaseShapeType::mesh: {
        n.check_keys({"type", "file", "scale"});
        const std::string file = existing_file(n.child("file"), base_dir);
        const double scale = n.number_or("scale", 1.0, Bound::positive);
        try {
          out.prototype = shape_from_mesh_file(file, scale);
        } catch (const CaseError&) {
          throw;
        } catch (const std::exception& e) {
          n.child("file").fail(e.what());
        }
        break;
      }
    }
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    n.fail(std::string("cannot build the shape: ") + e.what());
  }
  return out;
}

// ---- walls ----

TriangleMesh read_wall_mesh(const CaseNode& n, const std::string& base_dir) {
  n.expect_map();
  const std::string type = n.enumeration("type", {"box", "plane", "cylinder", "frustum", "disc", "annulus", "file"});
  const Choices<Facing> facings{{"inward", Facing::inward}, {"outward", Facing::outward}};
  const Choices<Ends> ends{{"open", Ends::open}, {"capped", Ends::capped}};
  TriangleMesh mesh;
  try {
    if (type == "box") {
      n.check_keys({"type", "centre", "size", "facing"});
      const Vec3 size = vec3(quantities(n.child("size"), Quantity::length, 3, Bound::positive));
      mesh = make_box_mesh(vector_or(n, "centre", Quantity::length, Vec3{}), 0.5 * size,
                           n.enumeration_or("facing", facings, Facing::inward));
    } else if (type == "plane") {
      n.check_keys({"type", "centre", "normal", "size", "u_direction"});
      const std::vector<double> size = quantities(n.child("size"), Quantity::length, 2, Bound::positive);
      n.child("normal");  // required
      const Vec3 nd = direction_or(n, "normal", Vec3{0, 0, 1});
      mesh = make_plane(vector_or(n, "centre", Quantity::length, Vec3{}), nd, 0.5 * size[0], 0.5 * size[1],
                        vector_or(n, "u_direction", Quantity::dimensionless, Vec3{}));
    } else if (type == "cylinder" || type == "frustum") {
      const bool cyl = type == "cylinder";
      if (cyl)
        n.check_keys({"type", "radius", "height", "base", "axis", "segments", "facing", "ends"});
      else
        n.check_keys({"type", "bottom_radius", "top_radius", "height", "base", "axis", "segments", "facing", "ends"});
      const double r0 = cyl ? n.quantity("radius", Quantity::length, Bound::positive)
                            : n.quantity("bottom_radius", Quantity::length, Bound::non_negative);
      const double r1 = cyl ? r0 : n.quantity("top_radius", Quantity::length, Bound::non_negative);
      if (!cyl && !(r0 > 0 || r1 > 0)) n.child("top_radius").fail("one of the radii must be positive");
      const double h = n.quantity("height", Quantity::length, Bound::positive);
      const long long segments = n.integer_or("segments", 48, Bound::positive);
      if (segments < 3 || segments > 100000) n.child("segments").fail("must be between 3 and 100000");
      mesh = make_frustum_mesh(r0, r1, h, static_cast<int>(segments), n.enumeration_or("facing", facings, Facing::inward),
                               n.enumeration_or("ends", ends, Ends::open));
      const Vec3 axis = direction_or(n, "axis", Vec3{0, 0, 1});
      mesh.transform(rotation_between(Vec3{0, 0, 1}, axis), vector_or(n, "base", Quantity::length, Vec3{}));
    } else if (type == "disc" || type == "annulus") {
      const bool disc = type == "disc";
      if (disc)
        n.check_keys({"type", "centre", "normal", "radius", "segments"});
      else
        n.check_keys({"type", "centre", "normal", "inner_radius", "outer_radius", "segments"});
      const long long segments = n.integer_or("segments", 48, Bound::positive);
      if (segments < 3 || segments > 100000) n.child("segments").fail("must be between 3 and 100000");
      if (disc) {
        mesh = make_disc_mesh(n.quantity("radius", Quantity::length, Bound::positive), static_cast<int>(segments));
      } else {
        const double ri = n.quantity("inner_radius", Quantity::length, Bound::positive);
        const double ro = n.quantity("outer_radius", Quantity::length, Bound::positive);
        if (!(ri < ro)) n.child("inner_radius").fail("must be below outer_radius");
        mesh = make_annulus_mesh(ri, ro, static_cast<int>(segments));
      }
      // Built about +z at the origin and placed like a cylinder, so that a disc and an annulus of
      // the same centre, normal and segments share their rim's vertices exactly.
      const Vec3 nd = direction_or(n, "normal", Vec3{0, 0, 1});
      mesh.transform(rotation_between(Vec3{0, 0, 1}, nd), vector_or(n, "centre", Quantity::length, Vec3{}));
    } else {
      n.check_keys({"type", "file", "scale", "flip"});
      const std::string file = existing_file(n.child("file"), base_dir);
      try {
        mesh = read_triangle_mesh(file, n.number_or("scale", 1.0, Bound::positive));
      } catch (const CaseError&) {
        throw;
      } catch (const std::exception& e) {
        n.child("file").fail(e.what());
      }
      if (n.boolean_or("flip", false)) mesh.flip();
    }
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    n.fail(std::string("cannot build the mesh: ") + e.what());
  }
  if (mesh.num_triangles() == 0) n.fail("the mesh has no triangles");
  if (const std::string bad = mesh.check(); !bad.empty()) n.fail("bad mesh: " + bad);
  return mesh;
}

/// The keys of one `motion:` map, for the motion's own read() (core/motions/): each error names
/// the file, the line and the key.
class CaseMotionReader final : public MotionReader {
 public:
  explicit CaseMotionReader(const CaseNode& n) : n_(n) {}
  bool has(const std::string& key) const override { return n_.has(key); }
  double quantity(const std::string& key, Quantity q, Bound bound) const override { return n_.quantity(key, q, bound); }
  double quantity_or(const std::string& key, Quantity q, double fallback, Bound bound) const override {
    return n_.quantity_or(key, q, fallback, bound);
  }
  Vec3 vector(const std::string& key, Quantity q) const override { return vector_quantity(n_.child(key), q); }
  Vec3 vector_or(const std::string& key, Quantity q, const Vec3& fallback) const override {
    return io::vector_or(n_, key, q, fallback);
  }
  Vec3 direction_or(const std::string& key, const Vec3& fallback) const override {
    return io::direction_or(n_, key, fallback);
  }
  /// Rows [t, x, y, z]: t is a time with its unit in every row; x, y, z a vector like any other
  /// (bare numbers take the unit written last among the three).
  std::vector<TimedVector> time_table(const std::string& key, Quantity q, int min_rows, int max_rows) const override {
    const CaseNode table = n_.child(key);
    const std::string example = "[0.1 s, 0, 0, -5 " + std::string(si_unit(q)) + "]";
    if (!table.is_sequence()) table.fail("expected a sequence of rows [t, x, y, z], e.g. [[0 s, 0, 0, 0], " + example + "]");
    const std::vector<CaseNode> rows = table.elements();
    if (static_cast<int>(rows.size()) < min_rows)
      table.fail("needs at least " + std::to_string(min_rows) + " rows [t, x, y, z], got " + std::to_string(rows.size()));
    if (static_cast<int>(rows.size()) > max_rows)
      table.fail("at most " + std::to_string(max_rows) + " rows (the knot limit of a tabulated translation), got " +
                 std::to_string(rows.size()));
    std::vector<TimedVector> out;
    std::string previous;  // the previous row's time as written
    for (const CaseNode& row : rows) {
      if (!row.is_sequence()) row.fail("a row must be a sequence [t, x, y, z], e.g. " + example);
      const std::vector<CaseNode> e = row.elements();
      if (e.size() != 4)
        row.fail("a row must hold 4 values [t, x, y, z] (a time, then the displacement), got " + std::to_string(e.size()));
      const double t = e[0].as_quantity(Quantity::time, Bound::non_negative);
      if (!out.empty() && !(t > out.back().time))
        e[0].fail("times must increase strictly from row to row: '" + e[0].as_string() + "' is not after the previous row's '" +
                  previous + "'");
      previous = e[0].as_string();
      out.push_back({t, vec3(quantities({e[1], e[2], e[3]}, q, Bound::any, example))});
    }
    return out;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& message) const override {
    if (const auto c = n_.optional_child(key)) c->fail(message);
    if (key.empty()) n_.fail(message);
    throw CaseError(n_.file(), n_.line(), n_.key() + "." + key, message);
  }

 private:
  const CaseNode& n_;
};

/// A wall's motion: one of WallMotionList's types (core/WallMotion.hpp), each reading its own
/// keys, or `composed`: two prescribed ones, the first carrying the mesh, the second carrying the
/// result (WallMotion::compose), with the start time given once, for the composition.
WallMotion read_motion(const CaseNode& n) {
  n.expect_map();
  std::vector<std::string> types = WallMotion::type_names();
  types.push_back("composed");
  const std::string type = n.enumeration("type", types);
  try {
    if (type == "composed") {
      n.check_keys({"type", "motions", "start_time"});
      const CaseNode list = n.child("motions");
      list.expect_sequence(2);
      const double start = n.quantity_or("start_time", Quantity::time, 0.0, Bound::non_negative);
      std::vector<std::string> prescribed;
      for (const std::string& t : WallMotion::type_names())
        if (t != "fixed" && WallMotion::prescribed_type(t)) prescribed.push_back(t);
      WallMotion parts[2];
      const std::vector<CaseNode> e = list.elements();
      for (int k = 0; k < 2; ++k) {
        e[k].expect_map();
        e[k].enumeration("type", prescribed);
        if (e[k].has("start_time")) e[k].child("start_time").fail("give start_time once, for the composed motion");
        parts[k] = read_motion(e[k]);
        parts[k].start_time = start;
      }
      return WallMotion::compose(parts[0], parts[1]);
    }
    std::vector<std::string> keys = WallMotion::keys(type);
    keys.insert(keys.begin(), "type");
    n.check_keys(keys);
    const bool timed = std::find(keys.begin(), keys.end(), "start_time") != keys.end();
    const double start = timed ? n.quantity_or("start_time", Quantity::time, 0.0, Bound::non_negative) : 0.0;
    return WallMotion::read(type, CaseMotionReader(n), start);
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    n.fail(std::string("bad motion: ") + e.what());
  }
}

Wall read_wall(const std::string& name, const CaseNode& n, const MaterialLibrary& lib, const std::string& base_dir) {
  n.expect_map();
  n.check_keys({"material", "mesh", "motion", "on_time", "off_time"});
  check_name(name, n, "a wall");
  Wall w;
  w.name = name;
  w.material = material_index(lib, n.child("material"));
  w.mesh = read_wall_mesh(n.child("mesh"), base_dir);
  if (const auto m = n.optional_child("motion")) w.motion = read_motion(*m);
  w.on_time = n.quantity_or("on_time", Quantity::time, -std::numeric_limits<double>::infinity());
  w.off_time = n.quantity_or("off_time", Quantity::time, std::numeric_limits<double>::infinity());
  if (!(w.off_time > w.on_time)) n.child("off_time").fail("must be later than on_time");
  return w;
}

// ---- particles ----

int shape_index(const std::vector<CaseShape>& shapes, const CaseNode& node) {
  const std::string name = node.as_string();
  std::vector<std::string> known;
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    if (shapes[s].name == name) return static_cast<int>(s);
    known.push_back(shapes[s].name);
  }
  node.fail("unknown shape '" + name + "'" + did_you_mean(name, known) + "; shapes: " + join(known));
}

/// What a shape mix's fractions must add up to.
enum class MixSum {
  normalize,  ///< any positive weights, divided by their sum (particles: `fraction: 3` and `1`)
  one         ///< fractions that sum to 1 within 1e-9 (inlets, like their blend and size classes)
};

/// `shape:` of a generator or an inlet: a shape name, or a mix [{name, fraction}, ...] by number.
std::vector<CaseShapeFraction> read_shape_mix(const CaseNode& shape, const std::vector<CaseShape>& shapes, MixSum sum) {
  std::vector<CaseShapeFraction> out;
  if (!shape.is_sequence()) {
    out.push_back({shape_index(shapes, shape), 1.0});
    return out;
  }
  double total = 0;
  for (const CaseNode& e : shape.elements()) {
    e.expect_map();
    e.check_keys({"name", "fraction"});
    out.push_back({shape_index(shapes, e.child("name")), e.number("fraction", Bound::positive)});
    if (sum == MixSum::one && out.back().fraction > 1) e.child("fraction").fail("a number fraction must be at most 1");
    total += out.back().fraction;
  }
  if (out.empty()) shape.fail("needs at least one shape");
  if (sum == MixSum::one) {
    if (!(std::abs(total - 1) <= 1e-9))
      shape.fail("the number fractions sum to " + format_quantity(total, Quantity::dimensionless, 12) +
                 ", not 1 (within 1e-9)");
  } else {
    for (auto& f : out) f.fraction /= total;
  }
  return out;
}

CaseLattice read_lattice(const CaseNode& n, const CaseDescription& c) {
  n.expect_map();
  const std::string type = n.enumeration("type", {"lattice", "random"});
  CaseLattice g;
  g.random_placement = type == "random";
  std::vector<std::string> keys{"type", "shape", "material", "size", "size_range", "region",
                                "count", "velocity", "angular_velocity", "random_orientation"};
  if (!g.random_placement) keys.insert(keys.end(), {"origin", "columns", "spacing"});  // lattice sites
  n.check_keys(keys);
  g.at = location(n);
  g.shapes = read_shape_mix(n.child("shape"), c.shapes, MixSum::normalize);
  g.material = material_index(c.materials, n.child("material"));
  const auto size = n.optional_child("size");
  const auto range = n.optional_child("size_range");
  if (size && range) range->fail("give size or size_range, not both");
  if (size) {
    g.size_min = g.size_max = size->as_quantity(Quantity::length, Bound::positive);
  } else if (range) {
    const std::vector<double> r = quantities(*range, Quantity::length, 2, Bound::positive);
    if (!(r[1] >= r[0])) range->fail("the second size must not be smaller than the first");
    g.size_min = r[0];
    g.size_max = r[1];
  } else {
    n.child("size").fail("missing required key (or size_range)");
  }
  if (const auto region = n.optional_child("region")) {
    region->expect_map();
    region->check_keys({"box"});
    read_box(region->map("box"), g.region_min, g.region_max);
    g.has_region = true;
    g.region_at = location(*region);
    for (const char* k : {"origin", "columns"})
      if (n.has(k)) n.child(k).fail("is for a lattice without a region");
  } else {
    if (g.random_placement) n.fail("type random places the particles in a region: give region");
    g.origin = vector_quantity(n.child("origin"), Quantity::length);
    if (const auto cols = n.optional_child("columns")) {
      cols->expect_sequence(2);
      const auto e = cols->elements();
      const long long cx = e[0].as_integer(Bound::positive), cy = e[1].as_integer(Bound::positive);
      if (cx > 100000 || cy > 100000) cols->fail("too many columns");
      g.columns_x = static_cast<int>(cx);
      g.columns_y = static_cast<int>(cy);
    }
    n.child("count");  // required without a region
  }
  if (g.random_placement) n.child("count");  // required: random placement does not fill the region
  if (const auto count = n.optional_child("count")) {
    g.count = count->as_integer(Bound::positive);
    if (*g.count > 100000000LL) count->fail("at most 100000000 particles per generator");
    if (!g.has_region) g.region_at = location(*count);
  }
  g.spacing_at = g.at;
  if (const auto s = n.optional_child("spacing")) {
    g.spacing = s->as_quantity(Quantity::length, Bound::positive);
    g.spacing_at = location(*s);
  }
  g.velocity = vector_or(n, "velocity", Quantity::velocity, Vec3{});
  g.angular_velocity = vector_or(n, "angular_velocity", Quantity::angular_velocity, Vec3{});
  g.random_orientation = n.boolean_or("random_orientation", true);
  return g;
}

// ---- inlets, outlets, sensors ----

/// The missing-key error for \p key of \p parent, naming the alternative: `key 'a.key': missing
/// required key (or other)`.
CaseError missing_one_of(const CaseNode& parent, const std::string& key, const std::string& other) {
  return CaseError(parent.file(), parent.line(), parent.key().empty() ? key : parent.key() + "." + key,
                   "missing required key (or " + other + ")");
}

/// The one entry of a map that must hold exactly one of \p kinds (checked by check_keys).
std::pair<std::string, CaseNode> one_of(const CaseNode& n, const std::vector<std::string>& kinds) {
  n.expect_map();
  n.check_keys(kinds);
  const auto entries = n.entries();
  std::string list;
  for (std::size_t k = 0; k < kinds.size(); ++k) list += (k == 0 ? "" : k + 1 == kinds.size() ? " or " : ", ") + kinds[k];
  if (entries.empty()) n.fail("give one of " + list);
  if (entries.size() > 1) entries[1].second.fail("give one of " + list + ", not both " + entries[0].first + " and " + entries[1].first);
  return entries[0];
}

/// The 0-based index that a FeedSizeDistribution message starts with after \p word ("row 2: ..."),
/// or -1.
int leading_index(const std::string& message, const std::string& word) {
  if (message.rfind(word, 0) != 0) return -1;
  const std::size_t first = word.size();
  std::size_t end = first;
  while (end < message.size() && end < first + 9 && std::isdigit(static_cast<unsigned char>(message[end]))) ++end;
  return end > first ? std::stoi(message.substr(first, end - first)) : -1;
}

/// A size table's rows, each a sequence of \p width values (\p example shows one).
std::vector<CaseNode> table_rows(const CaseNode& table, std::size_t width, const std::string& what, const std::string& example) {
  if (!table.is_sequence()) table.fail("expected a sequence of rows " + what + ", e.g. " + example + ", got " + table.describe());
  const std::vector<CaseNode> rows = table.elements();
  for (const CaseNode& row : rows)
    if (!row.is_sequence() || row.yaml().size() != width) row.fail("a row must be " + what + ", e.g. " + example);
  return rows;
}

/// Builds a size distribution; its errors name their 0-based row, which becomes the row's node.
template <class Build>
FeedSizeDistribution size_distribution(const CaseNode& table, const std::vector<CaseNode>& rows, const std::string& word,
                                       Build&& build) {
  try {
    return build();
  } catch (const std::invalid_argument& e) {
    const int k = leading_index(e.what(), word);
    if (k >= 0 && k < static_cast<int>(rows.size())) rows[k].fail(e.what());
    table.fail(e.what());
  }
}

FeedSizeDistribution read_feed_sizes(const CaseNode& sizes) {
  const auto [kind, table] = one_of(sizes, {"passing", "classes"});
  if (kind == "passing") {
    const std::vector<CaseNode> rows = table_rows(table, 2, "[sieve size, % passing]", "[6 mm, 40 %]");
    std::vector<PassingRow> r;
    for (const CaseNode& row : rows) {
      const std::vector<CaseNode> e = row.elements();
      r.push_back({e[0].as_quantity(Quantity::length, Bound::positive), e[1].as_quantity(Quantity::percent, Bound::non_negative)});
    }
    return size_distribution(table, rows, "row ", [&] { return FeedSizeDistribution::from_passing_table(r); });
  }
  const std::vector<CaseNode> rows = table_rows(table, 3, "[lower size, upper size, mass fraction]", "[4 mm, 6 mm, 0.4]");
  std::vector<SizeClass> r;
  for (const CaseNode& row : rows) {
    const std::vector<CaseNode> e = row.elements();
    const std::vector<double> d = quantities({e[0], e[1]}, Quantity::length, Bound::positive, "[4, 6 mm, 0.4]");
    r.push_back({d[0], d[1], e[2].as_number(Bound::non_negative)});
  }
  return size_distribution(table, rows, "size class ", [&] { return FeedSizeDistribution::from_size_classes(r); });
}

/// An inlet's `area:`; \p reference is the point that must lie among the walls.
InletGeometry read_inlet_area(const CaseNode& area, Vec3& reference) {
  const auto [kind, g] = one_of(area, {"rectangle", "disc", "box"});
  g.expect_map();
  InletGeometry out;
  if (kind == "box") {
    out.kind = InletArea::box;
    read_box(g, out.box_min, out.box_max);
    reference = 0.5 * (out.box_min + out.box_max);
    return out;
  }
  if (kind == "rectangle")
    g.check_keys({"centre", "normal", "u_direction", "size"});
  else
    g.check_keys({"centre", "normal", "radius"});
  out.centre = vector_quantity(g.child("centre"), Quantity::length);
  out.normal = direction(g, "normal");
  reference = out.centre;
  if (kind == "disc") {
    out.kind = InletArea::disc;
    out.radius = g.quantity("radius", Quantity::length, Bound::positive);
    return out;
  }
  out.kind = InletArea::rectangle;
  const std::vector<double> size = quantities(g.child("size"), Quantity::length, 2, Bound::positive);
  out.size_u = size[0];
  out.size_v = size[1];
  Vec3 u, v;
  perpendicular_frame(out.normal, u, v);
  if (const auto ud = g.optional_child("u_direction")) {
    const Vec3 d = direction_or(g, "u_direction", Vec3{});
    const Vec3 w = d - dot(d, out.normal) * out.normal;  // exactly in the plane
    if (!(norm(w) > 1e-9)) ud->fail("must not be parallel to the normal");
    u = normalized(w);
  }
  out.u_direction = u;
  return out;
}

/// An inlet must feed among the walls: outside their box its particles fall out of the domain.
/// A direction in which the box is flat (a single floor plane) does not bound the inlet.
void check_inlet_among_walls(const CaseNode& area, const Vec3& point, const std::vector<Wall>& walls) {
  const std::string consequence = ": particles would fall out of the domain";
  if (walls.empty()) area.fail("the inlet lies outside every wall (the case has no walls)" + consequence);
  Vec3 lo, hi;
  walls[0].mesh.bounding_box(lo, hi);
  for (const Wall& w : walls) {
    Vec3 a, b;
    w.mesh.bounding_box(a, b);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], a[d]);
      hi[d] = std::max(hi[d], b[d]);
    }
  }
  const double tolerance = 1e-9 * norm(hi - lo);
  for (int d = 0; d < 3; ++d) {
    if (!(hi[d] - lo[d] > tolerance)) continue;
    if (point[d] < lo[d] - tolerance || point[d] > hi[d] + tolerance)
      area.fail("the inlet lies outside every wall (walls' bounding box " + format_point(lo) + " to " + format_point(hi) +
                ")" + consequence + " (its centre is " + format_point(point) + ")");
  }
}

CaseInlet read_inlet(const std::string& name, const CaseNode& n, const CaseDescription& c) {
  n.expect_map();
  check_name(name, n, "an inlet");
  n.check_keys({"area", "mass_rate", "count_rate", "start_time", "stop_time", "total_mass", "total_count",
                "insertion_interval", "sizes", "shape", "material", "blend", "velocity", "velocity_spread",
                "random_orientation"});
  CaseInlet in;
  in.name = name;
  in.at = location(n);
  const CaseNode area = n.child("area");
  in.geometry_at = location(area);
  Vec3 reference;
  in.geometry = read_inlet_area(area, reference);

  InletSchedule& s = in.schedule;
  const auto mass_rate = n.optional_child("mass_rate"), count_rate = n.optional_child("count_rate");
  if (mass_rate && count_rate) count_rate->fail("give mass_rate or count_rate, not both");
  if (!mass_rate && !count_rate) throw missing_one_of(n, "mass_rate", "count_rate");
  s.by_count = count_rate.has_value();
  s.rate = s.by_count ? count_rate->as_quantity(Quantity::frequency, Bound::positive)
                      : mass_rate->as_quantity(Quantity::mass_flow, Bound::positive);
  s.start_time = n.quantity_or("start_time", Quantity::time, 0.0, Bound::non_negative);
  if (const auto stop = n.optional_child("stop_time")) {
    s.stop_time = stop->as_quantity(Quantity::time, Bound::non_negative);
    if (!(s.stop_time > s.start_time)) stop->fail("must be later than start_time");
  }
  if (const auto total = n.optional_child("total_mass")) {
    if (s.by_count) total->fail("goes with mass_rate (with count_rate, give total_count)");
    s.total = total->as_quantity(Quantity::mass, Bound::positive);
  }
  if (const auto total = n.optional_child("total_count")) {
    if (!s.by_count) total->fail("goes with count_rate (with mass_rate, give total_mass)");
    s.total = static_cast<double>(total->as_integer(Bound::positive));
  }
  if (const auto i = n.optional_child("insertion_interval"))
    s.interval = (i->is_scalar() && i->as_string() == "auto") ? 0.0 : i->as_quantity(Quantity::time, Bound::positive);

  in.sizes = read_feed_sizes(n.map("sizes"));
  in.shapes = read_shape_mix(n.child("shape"), c.shapes, MixSum::one);

  const auto material = n.optional_child("material"), blend = n.optional_child("blend");
  if (material && blend) blend->fail("give material or blend, not both");
  if (material) {
    in.blend.push_back({material_index(c.materials, *material), 1.0});
  } else if (blend) {
    if (!blend->is_sequence())
      blend->fail("expected a sequence [{material: a, fraction: 0.6}, {material: b, fraction: 0.4}], got " + blend->describe());
    double total = 0;
    for (const CaseNode& e : blend->elements()) {
      e.expect_map();
      e.check_keys({"material", "fraction"});
      const int m = material_index(c.materials, e.child("material"));
      for (const CaseBlendEntry& b : in.blend)
        if (b.material == m) e.child("material").fail("material '" + e.child("material").as_string() + "' is already in the blend");
      const double f = e.number("fraction", Bound::non_negative);
      if (f > 1) e.child("fraction").fail("a mass fraction must be at most 1");
      in.blend.push_back({m, f});
      total += f;
    }
    if (in.blend.empty()) blend->fail("needs at least one material");
    if (!(std::abs(total - 1) <= 1e-9))
      blend->fail("the mass fractions sum to " + format_quantity(total, Quantity::dimensionless, 12) + ", not 1 (within 1e-9)");
  } else {
    throw missing_one_of(n, "material", "blend");
  }

  in.velocity = vector_or(n, "velocity", Quantity::velocity, Vec3{});
  in.velocity_spread = n.quantity_or("velocity_spread", Quantity::velocity, 0.0, Bound::non_negative);
  in.random_orientation = n.boolean_or("random_orientation", true);
  check_inlet_among_walls(area, reference, c.walls);
  return in;
}

CaseOutlet read_outlet(const std::string& name, const CaseNode& n) {
  n.expect_map();
  check_name(name, n, "an outlet");
  CaseOutlet out;
  out.name = name;
  out.at = location(n);
  const auto [kind, g] = one_of(n, {"box", "half_space"});
  OutletGeometry& o = out.geometry;
  if (kind == "box") {
    o.kind = OutletRegion::box;
    read_box(g, o.box_min, o.box_max);
  } else {
    o.kind = OutletRegion::half_space;
    g.expect_map();
    g.check_keys({"point", "normal"});
    o.point = vector_quantity(g.child("point"), Quantity::length);
    o.normal = direction(g, "normal");
  }
  return out;
}

CaseSensor read_sensor(const std::string& name, const CaseNode& n) {
  n.expect_map();
  check_name(name, n, "a sensor");
  n.check_keys({"point", "normal", "radius"});
  CaseSensor out;
  out.name = name;
  out.at = location(n);
  out.geometry.point = vector_quantity(n.child("point"), Quantity::length);
  out.geometry.normal = direction(n, "normal");
  out.geometry.radius = n.quantity_or("radius", Quantity::length, 0.0, Bound::non_negative);
  return out;
}

CaseDescription read_case(const CaseReader& reader, const std::string& base_dir) {
  const CaseNode root = reader.root().expect_map();
  root.check_keys({"materials", "pairs", "materials_file", "settings", "shapes", "walls", "particles", "inlets",
                   "outlets", "sensors"});
  CaseDescription c;
  c.file = reader.file();
  c.name = fs::path(reader.file()).stem().string();
  c.materials = read_case_materials(root, base_dir);
  c.settings = read_settings(root);
  const CaseNode shapes = root.map("shapes");
  for (const auto& [name, node] : shapes.entries()) c.shapes.push_back(read_shape(name, node, base_dir));
  if (c.shapes.empty()) shapes.fail("needs at least one shape");
  if (const auto walls = root.optional_child("walls")) {
    walls->expect_map();
    for (const auto& [name, node] : walls->entries()) c.walls.push_back(read_wall(name, node, c.materials, base_dir));
  }
  if (const auto inlets = root.optional_child("inlets")) {
    inlets->expect_map();
    for (const auto& [name, node] : inlets->entries()) c.inlets.push_back(read_inlet(name, node, c));
  }
  if (const auto outlets = root.optional_child("outlets")) {
    outlets->expect_map();
    for (const auto& [name, node] : outlets->entries()) c.outlets.push_back(read_outlet(name, node));
  }
  if (const auto sensors = root.optional_child("sensors")) {
    sensors->expect_map();
    for (const auto& [name, node] : sensors->entries()) c.sensors.push_back(read_sensor(name, node));
  }
  // Particles come from generators, inlets or both.
  if (const auto particles = root.optional_child("particles")) {
    for (const CaseNode& g : particles->elements()) c.particles.push_back(read_lattice(g, c));
    if (c.particles.empty() && c.inlets.empty()) particles->fail("needs at least one generator (or give inlets)");
  } else if (c.inlets.empty()) {
    throw missing_one_of(root, "particles", "inlets");
  }
  // Breakable particles need the minimum global size: it bounds the fragments (smaller cells
  // leave the DEM as tracked fines) and so the timestep.
  if (!(c.settings.minimum_size > 0)) {
    std::vector<int> used;
    for (const CaseLattice& g : c.particles) used.push_back(g.material);
    for (const CaseInlet& in : c.inlets)
      for (const CaseBlendEntry& b : in.blend) used.push_back(b.material);
    for (const int k : used) {
      const Material& m = c.materials.materials[k];
      if (m.props.model != breakage::BreakageModelKind::unbreakable)
        throw c.settings.minimum_size_at.error("settings.minimum_size is required: material '" + m.name +
                                               "' breaks (give the smallest fragment size the run resolves, e.g. "
                                               "minimum_size: 0.5 mm; smaller cells become tracked fines)");
    }
  }
  return c;
}

}  // namespace

std::string existing_file(const CaseNode& node, const std::string& base_dir) {
  const std::string text = node.as_string();
  fs::path p(text);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) node.fail("file not found: " + p.string());
  return p.string();
}

int material_index(const MaterialLibrary& lib, const CaseNode& node) {
  const std::string name = node.as_string();
  const int m = lib.find(name);
  if (m >= 0) return m;
  std::vector<std::string> known;
  for (const auto& mat : lib.materials) known.push_back(mat.name);
  node.fail("unknown material '" + name + "'" + did_you_mean(name, known) + "; materials: " + join(known));
}

Vec3 vector_quantity(const CaseNode& node, Quantity q) { return vec3(quantities(node, q, 3)); }

CaseDescription read_case_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw CaseError(path, 0, "", "no such case file");
  const CaseReader reader = CaseReader::from_file(path);
  return read_case(reader, fs::path(path).parent_path().string().empty() ? "." : fs::path(path).parent_path().string());
}

CaseDescription read_case_string(const std::string& text, const std::string& file_name, const std::string& base_dir) {
  return read_case(CaseReader::from_string(text, file_name), base_dir);
}

MaterialLibrary read_case_materials(const CaseNode& root, const std::string& base_dir) {
  if (const auto mf = root.optional_child("materials_file")) {
    if (root.has("materials")) root.child("materials").fail("give materials or materials_file, not both");
    if (root.has("pairs")) root.child("pairs").fail("pairs belong in the materials file named by materials_file");
    return load_materials_file(existing_file(*mf, base_dir));
  }
  return read_material_library(root);
}

}  // namespace oredem::io

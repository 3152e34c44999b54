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

// ---- settings ----

CaseSettings read_settings(const CaseNode& root) {
  const CaseNode s = root.map("settings");
  s.check_keys({"duration", "output_interval", "timestep", "loading_steps", "gravity", "seed", "skin", "minimum_size",
                "fragment_inheritance"});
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
  const std::string type = n.enumeration("type", {"box", "plane", "cylinder", "frustum", "file"});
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
  bool plain = !name.empty();
  for (char c : name) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  if (!plain) n.fail("a wall name may hold letters, digits, '_' and '-' only");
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
  const CaseNode shape = n.child("shape");
  if (shape.is_sequence()) {
    double total = 0;
    for (const CaseNode& e : shape.elements()) {
      e.expect_map();
      e.check_keys({"name", "fraction"});
      g.shapes.push_back({shape_index(c.shapes, e.child("name")), e.number("fraction", Bound::positive)});
      total += g.shapes.back().fraction;
    }
    if (g.shapes.empty()) shape.fail("needs at least one shape");
    for (auto& f : g.shapes) f.fraction /= total;
  } else {
    g.shapes.push_back({shape_index(c.shapes, shape), 1.0});
  }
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
    const CaseNode box = region->map("box");
    box.check_keys({"min", "max"});
    g.region_min = vector_quantity(box.child("min"), Quantity::length);
    g.region_max = vector_quantity(box.child("max"), Quantity::length);
    for (int d = 0; d < 3; ++d)
      if (!(g.region_max[d] > g.region_min[d])) box.child("max").fail("must be above min in every coordinate");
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

CaseDescription read_case(const CaseReader& reader, const std::string& base_dir) {
  const CaseNode root = reader.root().expect_map();
  root.check_keys({"materials", "pairs", "materials_file", "settings", "shapes", "walls", "particles"});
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
  const CaseNode particles = root.child("particles");
  for (const CaseNode& g : particles.elements()) c.particles.push_back(read_lattice(g, c));
  if (c.particles.empty()) particles.fail("needs at least one generator");
  // Breakable particles need the minimum global size: it bounds the fragments (smaller cells
  // leave the DEM as tracked fines) and so the timestep.
  if (!(c.settings.minimum_size > 0)) {
    for (const CaseLattice& g : c.particles) {
      const Material& m = c.materials.materials[g.material];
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

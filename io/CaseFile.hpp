#pragma once
/// \file
/// \brief Case files of `oredem run`: a YAML file parsed into a plain CaseDescription (materials,
/// settings, named shapes, named walls, particle generators, inlets, outlets and sensors);
/// cases/scene/CaseScene.hpp builds the Simulation from it. Every error is a CaseError
/// `FILE:LINE: key 'a.b': message` (one line).
/// The shipped, commented examples are cases/examples/settling_bed.yaml,
/// cases/examples/turntable.yaml and, for inlets, outlets and sensors, cases/examples/blend_feed.yaml.
///
/// Schema (SI values with units everywhere a dimension applies; unknown keys are errors):
///
///     materials: {...}              # embedded, the format of io/MaterialsFile.hpp, or instead
///     materials_file: materials.yaml  # relative to the case file's folder
///     settings:
///       duration: 0.5 s             # required, > 0
///       output_interval: 0.01 s     # required, > 0: a particle + wall frame and a series row
///       timestep: auto              # auto (the Loading N-Steps rule) or e.g. 1e-6 s; a value larger
///                                   # than the rule's is refused once the scene is built
///       loading_steps: 15           # optional, default 15 (N_load of the rule), integer > 0
///       gravity: [0, 0, -9.81 m/s2] # optional, default [0, 0, -9.81 m/s2]
///       seed: 42                    # optional, default 1, integer >= 0: orientations, sizes, shape mix
///       skin: auto                  # auto (0.2 x the smallest particle size) or e.g. 0.5 mm
///       minimum_size: 0.5 mm        # minimum global size x_min (required when a particle material
///                                   # breaks, by model tavares or ab_t10, io/MaterialsFile.hpp):
///                                   # smaller particles never break, smaller fragment cells leave
///                                   # the DEM as tracked fines
///       fragment_inheritance: none  # optional, default none | damage | stored_energy: what a
///                                   # fragment takes over from its parent (core/FragmentInheritance.hpp)
///       domain: auto                # optional, default auto (the box of the walls, particles and
///                                   # inlets, grown by half its largest side on every side), or
///                                   # { min: [x, y, z m], max: [x, y, z m] }: a particle whose
///                                   # centre leaves it is removed as lost
///     shapes:                       # required, named; sizes are set by the particle generators
///       ore:    { type: generated, preset: 1, seed: 7 }   # spec shapes #1..#4, or instead of preset
///               # vertical_aspect_ratio, horizontal_aspect_ratio, corners, superquadric_degree
///       brick:  { type: box, size: [1 mm, 0.8 mm, 0.6 mm] }   # proportions only (rescaled)
///       die:    { type: regular, kind: cube }   # tetrahedron|cube|octahedron|dodecahedron|icosahedron
///       ball:   { type: sphere }
///       rock:   { type: mesh, file: rock.stl, scale: 0.001 }  # convex hull of the file's vertices
///     walls:                        # optional, named (names: letters, digits, '_', '-')
///       box:
///         material: steel           # required
///         mesh:                     # required; lengths with units
///           type: box               # box: centre, size [a, b, c], facing inward (default) | outward
///           # plane:    centre, normal, size [a, b] (side lengths), u_direction (optional)
///           # cylinder: radius, height, base (centre of the bottom, default origin), axis (default
///           #           +z), segments (default 48), facing inward|outward (default inward),
///           #           ends open|capped (default open)
///           # frustum:  bottom_radius, top_radius, height, base, axis, segments, facing, ends
///           # disc:     centre (default origin), normal (default +z), radius, segments (default
///           #           48): a regular polygon facing along the normal
///           # annulus:  centre, normal, inner_radius, outer_radius, segments: a flat ring facing
///           #           along the normal; its hole's vertices are those of the disc of the same
///           #           centre, normal, radius and segments, and its rim those of a cylinder or
///           #           frustum of that radius whose base is the centre and axis the normal
///           #           (a flat-bottomed hopper: an annulus floor with a disc plug switched off
///           #           by off_time)
///           # file:     file (STL/OBJ, relative to the case file), scale (default 1), flip (false)
///           centre: [0, 0, 20 mm]
///           size: [40 mm, 40 mm, 40 mm]
///         motion:                   # optional, default fixed; all but fixed and free_spin take
///                                   # start_time (0 s)
///           type: fixed             # fixed
///           # translation:  velocity [vx, vy, vz m/s], or instead positions: 2..32 rows
///           #               [t, x, y, z], e.g. [[0 s, 0, 0, 0], [0.1 s, 0, 0, -5 mm]]: the
///           #               displacement at motion time t (strictly increasing, a unit in every
///           #               row), linear in between, held before the first and after the last row
///           # rotation:     speed "60 rpm", axis (default +z), point (default origin), angle (0 deg)
///           # gyration:     speed (precession), inclination "0.5 deg", axis, pivot, offset (0 m),
///           #               phase (0 deg)
///           # free_spin:    moment_of_inertia "1.304 kg m2", axis, point, speed (initial, 0 rpm)
///           # gyration_free_spin: the gyration keys plus moment_of_inertia and spin_speed
///           # composed:     motions, two of translation / rotation / gyration (one kind
///           #               twice too), without start_time: the first moves the mesh, the
///           #               second moves the result (a rotor turning on a moving frame)
///           # (each type's keys are in its file in core/motions/)
///         on_time: 0 s              # optional: the wall takes part for on_time <= t < off_time
///         off_time: 0.4 s           # optional
///     particles:                    # a list of generators; required unless there is an inlet
///       - type: lattice
///         shape: ore                # a shape name, or a mix: [{name: ore, fraction: 0.7}, ...]
///         material: copper_ore
///         size: 5.5 mm              # sieve size, or size_range: [4.75 mm, 6.3 mm] (uniform,
///                                   # binned into at most 64 size classes)
///         region: { box: { min: [-20 mm, -20 mm, 5 mm], max: [20 mm, 20 mm, 60 mm] } }
///         count: 200                # optional with a region (default: fill it), required without:
///         # origin: [x, y, z mm]    #   first site, then columns [nx, ny] sites per layer
///         # columns: [10, 10]       #   (default: a square layer of ceil(cbrt(count)) sites a side)
///         spacing: 7 mm             # optional lattice pitch, >= the largest bounding diameter
///                                   # (default 1.05 x that diameter)
///         velocity: [0, 0, -0.1 m/s]       # optional, default 0
///         angular_velocity: [0, 0, 0 rad/s]  # optional, default 0
///         random_orientation: true  # optional, default true
///       - type: random              # uniform random centres in a region instead of a lattice:
///         shape: ore                # region (a box) and count required, no origin, columns or
///         material: copper_ore      # spacing; no bounding sphere overlaps another particle's
///         size: 5.5 mm              # (of this generator or an earlier one) or leaves the box.
///         region: { box: { min: [-20 mm, -20 mm, 5 mm], max: [20 mm, 20 mm, 60 mm] } }
///         count: 100                # random sequential placement fills up to about a third of
///                                   # the box with bounding spheres; beyond, an error says so
///     inlets:                       # optional, named (names like walls'): particles fed during the run
///       feeder:
///         area:                     # exactly one of (the centre, or the box's centre, must lie
///                                   # within the walls' bounding box: core/FeedRegions.hpp):
///           rectangle: { centre: [0, 0, 0.2 m], normal: [0, 0, -1], u_direction: [1, 0, 0],
///                        size: [0.1 m, 0.05 m] }   # normal: the direction particles enter along;
///                                   # u_direction (optional, the first side) is made orthogonal
///                                   # to it and must not be parallel to it
///           # disc:   { centre, normal, radius }
///           # box:    { min: [...], max: [...] }   # particles appear inside the volume
///         mass_rate: 5 t/h          # or count_rate: 200 1/s (particles per second); exactly one
///         start_time: 0 s           # optional, default 0
///         stop_time: 2 s            # optional, default never; later than start_time
///         total_mass: 10 kg         # optional, with mass_rate (or total_count: 1000 with count_rate)
///         insertion_interval: auto  # optional: auto or a time between insertions, e.g. 5 ms
///         sizes:                    # by mass, exactly one of:
///           passing: [[4 mm, 0 %], [6 mm, 40 %], [8 mm, 100 %]]  # sieve size and cumulative %
///                                   # passing: sizes increasing, passing never decreasing, from 0 %
///                                   # at the smallest size to 100 % (core/FeedComposition.hpp)
///           # classes: [[4 mm, 6 mm, 0.4], [6 mm, 8 mm, 0.6]]   # lower, upper, mass fraction (sum 1)
///         shape: ore                # a shape name or a mix [{name: ore, fraction: 0.7}, ...] by
///                                   # number, the fractions summing to 1
///         material: copper_ore      # or blend: [{material: a, fraction: 0.6}, {material: b,
///                                   # fraction: 0.4}] by mass, the fractions summing to 1
///         velocity: [0, 0, -1 m/s]  # optional, default 0
///         velocity_spread: 0.1 m/s  # optional, default 0
///         random_orientation: true  # optional, default true
///     outlets:                      # optional, named: remove and record the particles whose centre
///       chute:                      # enters them; exactly one of
///         box: { min: [-0.1, -0.1, -0.3 m], max: [0.1, 0.1, -0.2 m] }
///         # half_space: { point: [0, 0, -0.2 m], normal: [0, 0, -1] }  # the side the normal points to
///     sensors:                      # optional, named: count the centres crossing a plane
///       section: { point: [0, 0, 0.1 m], normal: [0, 0, -1], radius: 0.1 m }  # radius optional
///                                   # (default 0: the whole plane); crossing along the normal
///                                   # counts +1, against it -1
///
/// Vectors are sequences of three quantities; an element without a unit takes the unit of the
/// last element that has one (`[0, 0, -9.81 m/s2]`, `[10, 20, 5 mm]`), and at least one needs it
/// (except for the zero vector: `[0, 0, 0]`). Directions (normals, axes, u_direction) are
/// normalized; a zero direction is an error.
/// Everything random is drawn from settings.seed (std::mt19937_64 with our own uniform mapping,
/// so the same on every standard library).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/ConvexPolyhedron.hpp"
#include "core/FeedComposition.hpp"
#include "core/FeedRegions.hpp"
#include "core/FragmentInheritance.hpp"
#include "core/Material.hpp"
#include "core/Vec3.hpp"
#include "core/WallStore.hpp"
#include "io/CaseReader.hpp"

namespace oredem::io {

/// \brief Where a value came from, for errors found after parsing (timestep, lattice spacing).
struct CaseLocation {
  std::string file;
  int line = 0;
  std::string key;
  /// \brief The CaseError at this place.
  CaseError error(const std::string& message) const { return CaseError(file, line, key, message); }
};

/// \brief The `settings:` block, in SI.
struct CaseSettings {
  double duration = 0;         ///< s
  double output_interval = 0;  ///< s
  double timestep = 0;         ///< s; 0: auto
  int loading_steps = 15;
  Vec3 gravity{0, 0, -9.81};   ///< m/s2
  std::uint64_t seed = 1;
  double skin = 0;             ///< m; 0: auto
  double minimum_size = 0;     ///< x_min, m; 0: not given (allowed only without breakable particles)
  FragmentInheritance fragment_inheritance = FragmentInheritance::none;
  CaseLocation timestep_at;    ///< settings.timestep (or settings when absent)
  CaseLocation minimum_size_at;  ///< settings.minimum_size (or settings when absent)
  /// settings.domain: the box outside which a particle is lost; absent (or `auto`): the box of
  /// the walls, particles and inlets at the start, grown by half its largest side on every side
  /// (cases/scene/CaseScene.cpp).
  std::optional<DomainBox> domain;
  CaseLocation domain_at;
};

/// \brief The kinds of `shapes:` entries.
enum class CaseShapeType { generated, box, regular, sphere, mesh };

/// \brief One named shape: a prototype polyhedron of arbitrary size (scaled by the generators to
/// their sieve sizes), or a sphere.
struct CaseShape {
  std::string name;
  CaseShapeType type = CaseShapeType::generated;
  ConvexPolyhedron prototype;  ///< empty for a sphere
  CaseLocation at;
  bool is_sphere() const { return type == CaseShapeType::sphere; }
};

/// \brief One shape of a generator's mix with its number fraction (the fractions sum to 1).
struct CaseShapeFraction {
  int shape = 0;  ///< index into CaseDescription::shapes
  double fraction = 1;
};

/// \brief A `particles:` generator: a lattice (type lattice) or random centres in a region (type
/// random).
struct CaseLattice {
  bool random_placement = false;  ///< type random: uniform random centres in the region, no overlaps
  std::vector<CaseShapeFraction> shapes;
  int material = 0;            ///< index into the material library
  double size_min = 0, size_max = 0;  ///< sieve size range, m (equal for a single size)
  bool has_region = false;
  Vec3 region_min, region_max;  ///< m, with has_region
  std::optional<long long> count;
  Vec3 origin;                  ///< m, first site when there is no region
  int columns_x = 0, columns_y = 0;  ///< sites per layer without a region (0: square default)
  double spacing = 0;           ///< m; 0: 1.05 x the largest bounding diameter
  Vec3 velocity, angular_velocity;
  bool random_orientation = true;
  CaseLocation at;              ///< particles[i]
  CaseLocation spacing_at;      ///< particles[i].spacing (or particles[i])
  CaseLocation region_at;       ///< particles[i].region or particles[i].count
};

/// \brief One material of an inlet's ore blend.
struct CaseBlendEntry {
  int material = 0;  ///< index into the material library
  double mass_fraction = 1;
};

/// \brief An `inlets:` entry (named), in SI: where, how much and when, what.
struct CaseInlet {
  std::string name;
  InletGeometry geometry;
  InletSchedule schedule;
  std::optional<FeedSizeDistribution> sizes;  ///< always set by the reader
  std::vector<CaseBlendEntry> blend;          ///< mass fractions, summing to 1
  std::vector<CaseShapeFraction> shapes;      ///< number fractions, summing to 1
  Vec3 velocity;                              ///< m/s
  double velocity_spread = 0;                 ///< m/s
  bool random_orientation = true;
  CaseLocation at;           ///< inlets.<name>
  CaseLocation geometry_at;  ///< inlets.<name>.area (errors found when the scene is built)
};

/// \brief An `outlets:` entry (named).
struct CaseOutlet {
  std::string name;
  OutletGeometry geometry;
  CaseLocation at;
};

/// \brief A `sensors:` entry (named).
struct CaseSensor {
  std::string name;
  SensorGeometry geometry;
  CaseLocation at;
};

/// \brief A parsed case file.
struct CaseDescription {
  std::string file;  ///< the case file's path as given
  std::string name;  ///< its stem ("settling_bed")
  MaterialLibrary materials;
  CaseSettings settings;
  std::vector<CaseShape> shapes;
  std::vector<Wall> walls;  ///< meshes in world coordinates at rest, motions in SI
  std::vector<CaseLattice> particles;
  std::vector<CaseInlet> inlets;
  std::vector<CaseOutlet> outlets;
  std::vector<CaseSensor> sensors;
};

/// \brief Reads and checks a case file; throws CaseError (FILE:LINE: key 'a.b': message).
CaseDescription read_case_file(const std::string& path);

/// \brief The same from text; relative files are looked up in \p base_dir.
CaseDescription read_case_string(const std::string& text, const std::string& file_name, const std::string& base_dir = ".");

/// \brief A vector of three quantities (see the file comment for the unit rule).
Vec3 vector_quantity(const CaseNode& node, Quantity q);

/// \brief A file named at \p node, relative to the case file's folder \p base_dir; fails at the
/// node when there is no such file.
std::string existing_file(const CaseNode& node, const std::string& base_dir);

/// \brief A case's materials: the file its `materials_file` names (relative to \p base_dir), or its
/// embedded `materials:` and `pairs:` (not both).
MaterialLibrary read_case_materials(const CaseNode& root, const std::string& base_dir);

/// \brief The index in \p lib of the material named at \p node; fails at the node (with a
/// suggestion and the list of materials) for an unknown name.
int material_index(const MaterialLibrary& lib, const CaseNode& node);

}  // namespace oredem::io

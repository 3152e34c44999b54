#pragma once
/// \file
/// \brief Feed and discharge of a run, as the engine holds them: inlets (a region, a schedule and
/// a feed composition), outlets, sensors and the domain, the records of what left, and the mass
/// balance. The stages `sinks` and `sources` (engine/stages/Sinks.cpp, Sources.cpp) run them;
/// Simulation::add_inlet / add_outlet / add_sensor / set_domain add them before prepare().

#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/ConvexPolyhedron.hpp"
#include "core/FeedComposition.hpp"
#include "core/FeedRegions.hpp"

namespace oredem {

/// \brief Inlet particles take sizes on a geometric grid of this ratio minus 1, from the feed's
/// smallest size: each (shape, size) a particle can have is one shape store entry, and a
/// continuum of sizes would make one per particle. A drawn size moves to the nearest grid size,
/// at most 0.1 % away, which moves the mass distribution's cumulative curve by at most 0.001
/// times its density per unit ln(size) (below 0.01 for any class narrower than a root-2 sieve
/// interval and far below the Kolmogorov-Smirnov bands of thousands of particles).
inline constexpr double kFeedSizeStep = 0.002;
/// \brief The size of bin \p bin of a feed whose smallest size is \p smallest, m.
double feed_bin_size(double smallest, long long bin);
/// \brief The bin nearest \p size (in ln size).
long long feed_size_bin(double smallest, double size);
/// \brief Most sensors a run may have (each takes two bits of a per-particle flag word).
inline constexpr int kMaxSensors = 15;

/// \brief A shape an inlet feeds: a sphere, or a convex polyhedron of any size that the inlet
/// scales to each particle's sieve size.
struct FeedPrototype {
  bool sphere = false;
  ConvexPolyhedron polyhedron;  ///< empty for a sphere
};

/// \brief A prototype at sieve size 1, in its principal frame: what an inlet scales each of its
/// particles' shapes from.
struct FeedUnitShape {
  ConvexPolyhedron body;       ///< empty for a sphere
  PrincipalFrameChange frame;  ///< how the prototype (at sieve size 1) was moved into it
  double volume = 0, bounding_radius = 0;  ///< at sieve size 1
  Vec3 inertia;                            ///< principal moments at unit size and density
};
FeedUnitShape unit_shape(const FeedPrototype& prototype);

/// \brief Volume over sieve size cubed of a prototype: the FeedShape::volume_per_size3 of the
/// composition an Inlet carries for it (add_inlet refuses any other value).
double volume_per_size3(const FeedPrototype& prototype);

/// \brief An inlet as given (see core/FeedRegions.hpp and core/FeedComposition.hpp).
struct Inlet {
  std::string name;
  InletGeometry geometry;
  InletSchedule schedule;
  /// Sizes, ore blend and shape mix. Its BlendComponent::material are material indices of the
  /// run; its FeedShape::shape index `prototypes`.
  FeedComposition composition;
  std::vector<FeedPrototype> prototypes;
  Vec3 velocity;               ///< m/s
  double velocity_spread = 0;  ///< m/s: each particle adds a vector uniform in a ball of this radius
  bool random_orientation = true;
  std::uint64_t seed = 0;      ///< of its feed stream and its placement
  int group = 0;               ///< the class its particles carry (size distributions' groups)
};

/// \brief One particle that left the DEM: through an outlet (its index), or lost (outlet -1).
struct DischargeRecord {
  double time = 0;           ///< s, the end of the step on which its centre entered
  int outlet = -1;           ///< outlet index, -1: lost (left the domain, or not finite)
  int material = 0, group = 0;
  double mass = 0;           ///< kg
  double size = 0;           ///< sieve size, m
  std::int64_t id = -1, origin = -1;
  int generation = 0;        ///< 0: unbroken (id == origin), 1: a fragment
  Vec3 position, velocity;   ///< of its centre when it left
};

/// \brief One crossing of a sensor plane.
struct CrossingRecord {
  double time = 0;
  int sensor = 0;
  int direction = 0;         ///< +1 along the sensor's normal, -1 against it
  int material = 0, group = 0;
  double mass = 0, size = 0;
  std::int64_t id = -1, origin = -1;
  int generation = 0;
};

/// \brief The mass ledger of a run, kg, per material: initial + fed = in the DEM + tracked fines
/// + discharged + lost (Simulation::mass_balance).
struct MassBalance {
  std::vector<double> initial, fed, in_dem, fines, discharged, lost;  ///< per material, kg
  /// \brief (initial + fed) - (in_dem + fines + discharged + lost) over (initial + fed) (0 when
  /// both are 0), of material \p m or of the whole run (m < 0).
  double residual(int m = -1) const;
  static double total(const std::vector<double>& v);
};

/// \brief An inlet's progress, as a checkpoint keeps it.
struct InletProgress {
  double fed_mass = 0;      ///< kg
  long long fed_count = 0;
  double last_time = -1;    ///< s, of the last insertion
  double next_time = 0;     ///< s, of the next insertion
  double interval = 0;      ///< s between insertions (set at the run's first prepare())
  int warned = 0;           ///< 1 once the deficit was reported
  int has_pending = 0;      ///< 1: `pending` was drawn and not yet placed
  FeedParticle pending;
};

}  // namespace oredem

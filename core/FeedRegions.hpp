#pragma once
/// \file
/// \brief Where particles enter and leave a run (plain data, SI units, host and device): inlet
/// areas and volumes, outlet regions, sensor planes, and the domain box outside which a particle
/// is lost. The engine's stages `sources` and `sinks` (engine/stages/) use them; the case file's
/// `inlets:`, `outlets:`, `sensors:` and `settings.domain` fill them (io/CaseFile.hpp).
///
/// Every test here is on a particle's *centre*: an outlet takes a particle whose centre is in it,
/// a sensor counts a centre that crosses its plane, the domain loses a centre outside it.

#include <cstdint>
#include <limits>
#include <string>

#include <Kokkos_Core.hpp>

#include "core/Vec3.hpp"

namespace oredem {

/// \brief The kinds of inlet: an area particles enter through (a rectangle or a disc with a
/// normal), or a box volume they appear in.
enum class InletArea : int { rectangle = 0, disc = 1, box = 2 };

/// \brief An inlet's geometry. A rectangle or disc is a plane through `centre` with unit
/// `normal`: particles are placed on the side the normal points to, each touching the plane
/// (centre at its bounding radius from it) and wholly inside the rectangle or disc. A box places
/// them wholly inside [box_min, box_max].
struct InletGeometry {
  InletArea kind = InletArea::rectangle;
  Vec3 centre;                 ///< m (rectangle, disc)
  Vec3 normal{0, 0, -1};       ///< unit (rectangle, disc): the direction particles enter along
  Vec3 u_direction{1, 0, 0};   ///< unit, normal to `normal` (rectangle): its first side
  double size_u = 0, size_v = 0;  ///< rectangle side lengths, m
  double radius = 0;           ///< disc radius, m
  Vec3 box_min, box_max;       ///< m (box)

  /// \brief The second side of a rectangle: normal x u_direction.
  KOKKOS_INLINE_FUNCTION Vec3 v_direction() const { return cross(normal, u_direction); }
  /// \brief The axis-aligned box that holds every centre of a particle of bounding radius up to
  /// \p r placed by this inlet, m.
  void bounds(double r, Vec3& lo, Vec3& hi) const;
  /// \brief Whether a particle of bounding radius \p r fits (a position exists).
  bool fits(double r) const;
  /// \brief The centre for uniform draws \p a, \p b, \p c in [0, 1) of a particle of bounding
  /// radius \p r (it must fit): uniform over the centres that keep it inside.
  Vec3 place(double r, double a, double b, double c) const;
};

/// \brief How much an inlet feeds and when.
struct InletSchedule {
  bool by_count = false;     ///< true: `rate` is particles/s and `total` a count
  double rate = 0;           ///< kg/s, or particles/s with by_count, > 0
  double start_time = 0;     ///< s
  double stop_time = std::numeric_limits<double>::infinity();  ///< s
  double total = std::numeric_limits<double>::infinity();      ///< kg, or a count with by_count
  /// Time between insertions, s; 0: automatic (engine/stages/Sources.cpp says how it is chosen).
  double interval = 0;

  /// \brief What should have been fed by time \p t: kg, or a count with by_count.
  double target(double t) const {
    const double end = t < stop_time ? t : stop_time;
    const double owed = end > start_time ? rate * (end - start_time) : 0.0;
    return owed < total ? owed : total;
  }
};

/// \brief The kinds of outlet region.
enum class OutletRegion : int { box = 0, half_space = 1 };

/// \brief An outlet: removes every particle whose centre enters it and records it.
struct OutletGeometry {
  OutletRegion kind = OutletRegion::box;
  Vec3 box_min, box_max;   ///< m (box)
  Vec3 point, normal;      ///< m and unit (half_space): it holds the centres x with (x - point) . normal > 0

  KOKKOS_INLINE_FUNCTION bool contains(const Vec3& x) const {
    if (kind == OutletRegion::box)
      return x.x >= box_min.x && x.x <= box_max.x && x.y >= box_min.y && x.y <= box_max.y && x.z >= box_min.z &&
             x.z <= box_max.z;
    return dot(x - point, normal) > 0;
  }
};

/// \brief A sensor: a plane through `point` with unit `normal`, optionally bounded by a disc of
/// `radius` about `point` (radius 0: unbounded). A centre crosses it on a step when it is on
/// opposite sides of the plane before and after the step, and the point where its path meets
/// the plane lies within the disc; the direction is +1 along the normal, -1 against it.
struct SensorGeometry {
  Vec3 point, normal;
  double radius = 0;  ///< m; 0: the whole plane

  /// \brief +1, -1 or 0 for a centre that moved from \p before to \p after.
  KOKKOS_INLINE_FUNCTION int crossing(const Vec3& before, const Vec3& after) const {
    const double a = dot(before - point, normal), b = dot(after - point, normal);
    const int dir = (a <= 0 && b > 0) ? 1 : (a > 0 && b <= 0) ? -1 : 0;
    if (dir == 0 || !(radius > 0)) return dir;
    const double t = a / (a - b);
    const Vec3 hit = before + t * (after - before);
    const Vec3 off = hit - point - dot(hit - point, normal) * normal;
    return norm2(off) <= radius * radius ? dir : 0;
  }
};

/// \brief The domain: a particle whose centre leaves this box (or is not finite) is lost.
struct DomainBox {
  Vec3 lo, hi;  ///< m
  KOKKOS_INLINE_FUNCTION bool contains(const Vec3& x) const {
    return x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z;
  }
};

}  // namespace oredem

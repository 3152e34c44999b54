#pragma once
/// \file
/// \brief Skipping polyhedron pairs that are still apart along the axis that separated them.
///
/// In a settled bed most candidate pairs whose bounding spheres overlap are apart, and the narrow
/// phase finds them so along last step's axis (the trial-axis test of kernels/ConvexContact.hpp:
/// the pair's relative pose and two support searches; a fifth of a box bed's step). Their bodies
/// hardly move from one step to the next, so the answer is known without the test:
///
/// - Each force pass adds to each particle's path a bound of how far any point of its hull moved
///   since the last force pass (`motion_bound`): |x - x_prev| + R 2 |vec(q q_prev*)|, where
///   2 |vec| = 2 sin(theta/2) is the chord through which a point at unit distance from the origin
///   moves when the body turns by theta, and R is the bounding radius about the body origin. The
///   path is an integer count of `path_unit` (rounded up at each step): sums and differences of
///   it are exact, however long the run.
/// - Projections on a fixed axis are 1-Lipschitz: when no point of either body moved by more than
///   its path grew, the gap between the two bodies' projections on the axis shrank by at most the
///   growth of path_i + path_j.
/// - A pair found apart along its trial axis by a gap g (ContactGeometry::separation) keeps the
///   horizon path_i + path_j + g (g rounded down, `separation_horizon`). At a later force pass,
///   while path_i + path_j < horizon (`still_apart`) the gap is still positive: the pair is apart
///   along the same axis, as the trial-axis test would find, and it is not tested; its history
///   (the axis and the support hint) stays as it is. Otherwise the pair goes through the narrow
///   phase, which sets a new horizon (0, never skip, unless its trial axis separates it again).
///   Nothing is written for a skipped pair, and steps on which its bounding spheres were apart
///   (the pair idle) count too: the paths grew.
/// - Each list build or patch sets the paths and every horizon to 0.
///
/// The trial-axis test of a skipped pair would have returned "not touching" along the same axis;
/// only the support hint it would have written (the vertex a later support search climbs from,
/// on shapes of 16 vertices or more) may differ, which changes where a climb starts but not the
/// height of the vertex it ends at (up to the round-off of a tie between two vertices of B, seen
/// from A's frame). SimulationSettings::separation_bounds = false turns the skip
/// off (tests/engine/test_separation_bounds.cpp runs beds both ways and compares them bit for bit).

#include <cstdint>

#include <Kokkos_Core.hpp>

#include "core/Math.hpp"
#include "core/Types.hpp"
#include "core/Vec3.hpp"

namespace oredem {

/// The unit of the particles' paths, m: gaps below it never let a pair be skipped; a path can
/// grow to 9.2e18 units (9200 m) between two list builds.
inline constexpr double path_unit = 1e-15;

/// \brief How far any point of a body of bounding radius \p radius (about its origin) moved from
/// pose (\p x_prev, \p q_prev) to pose (\p x, \p q), at most, m. Unit quaternions; a relative
/// margin of 1e-12 covers the round-off.
KOKKOS_INLINE_FUNCTION double motion_bound(const Vec3& x, const Quat& q, const Vec3& x_prev, const Quat& q_prev,
                                           double radius) {
  const Quat dq = q * conj(q_prev);
  const double chord = 2.0 * math::sqrt(dq.x * dq.x + dq.y * dq.y + dq.z * dq.z);
  return (norm(x - x_prev) + radius * chord) * (1.0 + 1e-12);
}

/// \brief \p length (m, >= 0) in path units, rounded up (at most 1e18: a body cannot move that far
/// in a step).
KOKKOS_INLINE_FUNCTION std::int64_t path_units_up(double length) {
  const double u = -math::floor(-length / path_unit);
  return u < 1e18 ? static_cast<std::int64_t>(u) : static_cast<std::int64_t>(1e18);
}

/// \brief The horizon of a pair found apart by \p gap (m; ContactGeometry::separation) when its
/// bodies' paths were \p path_i and \p path_j; 0 (never skip) without a gap.
KOKKOS_INLINE_FUNCTION std::int64_t separation_horizon(double gap, std::int64_t path_i, std::int64_t path_j) {
  if (!(gap > 0)) return 0;
  const double units = math::floor(gap / path_unit);  // gap < the pair's bounding radii: < 1e18 units
  return path_i + path_j + static_cast<std::int64_t>(units);
}

/// \brief Whether a pair of horizon \p horizon is still apart along the axis that separated it
/// when its bodies' paths are \p path_i and \p path_j.
KOKKOS_INLINE_FUNCTION bool still_apart(std::int64_t horizon, std::int64_t path_i, std::int64_t path_j) {
  return path_i + path_j < horizon;
}

/// \brief The particles' paths (path units) and their poses at the last force pass, with the
/// poses now: what a path will be at the next force pass.
struct ParticlePaths {
  Kokkos::View<const Vec3*, MemorySpace> x;
  Kokkos::View<const Quat*, MemorySpace> q;
  Kokkos::View<Vec3*, MemorySpace> x_prev;
  Kokkos::View<Quat*, MemorySpace> q_prev;
  Kokkos::View<const double*, MemorySpace> radius;  ///< bounding radius, -1 for a dead slot
  Kokkos::View<std::int64_t*, MemorySpace> path;

  /// \brief Slot \p i's path once it is advanced to the pose now.
  KOKKOS_INLINE_FUNCTION std::int64_t next(int i) const {
    return path(i) + path_units_up(motion_bound(x(i), q(i), x_prev(i), q_prev(i), radius(i)));
  }
};

}  // namespace oredem

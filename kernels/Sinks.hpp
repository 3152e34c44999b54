#pragma once
/// \file
/// \brief The device side of the stage `sinks` (engine/stages/Sinks.cpp): which particles' centres
/// entered an outlet or left the domain on the last step, and which crossed a sensor plane, as
/// per-slot flags with their count; then the flagged slots' data gathered for the host.

#include <cstdint>

#include <Kokkos_Core.hpp>

#include "core/FeedRegions.hpp"
#include "core/Types.hpp"

namespace oredem {

/// \brief exit(i): 0 stays, k + 1 entered outlet k (the first in their order), kLostExit left the
/// domain or is not finite; crossed(i): bit 2s set when it crossed sensor s along its normal, bit
/// 2s + 1 against it. The reduction counts the slots with either.
struct SinkFlags {
  static constexpr int kLostExit = -1;
  Kokkos::View<const Vec3*, MemorySpace> x, v;
  Kokkos::View<const int*, MemorySpace> alive;
  Kokkos::View<const OutletGeometry*, MemorySpace> outlets;
  Kokkos::View<const SensorGeometry*, MemorySpace> sensors;
  DomainBox domain;
  int has_domain = 0;
  double dt = 0;  ///< the step the integrator took: the centre was at x - v dt before it (x advanced by v dt)
  /// Per slot, 1 for a fragment made on this step (empty: none): it had no position before the
  /// step, so it crosses no sensor on it.
  Kokkos::View<const int*, MemorySpace> fresh;
  Kokkos::View<int*, MemorySpace> exit, crossed;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int& count) const {
    int e = 0, c = 0;
    if (alive(i)) {
      const Vec3 xi = x(i);
      for (int k = 0; k < static_cast<int>(outlets.extent(0)) && e == 0; ++k)
        if (outlets(k).contains(xi)) e = k + 1;
      if (e == 0 && has_domain && !domain.contains(xi)) e = kLostExit;
      if (sensors.extent(0) > 0 && !(fresh.extent(0) > static_cast<std::size_t>(i) && fresh(i))) {
        const Vec3 before = xi - dt * v(i);
        for (int s = 0; s < static_cast<int>(sensors.extent(0)); ++s) {
          const int d = sensors(s).crossing(before, xi);
          if (d > 0) c |= 1 << (2 * s);
          if (d < 0) c |= 1 << (2 * s + 1);
        }
      }
    }
    exit(i) = e;
    crossed(i) = c;
    if (e != 0 || c != 0) ++count;
  }
};

/// \brief A flagged slot's data, for the host's records.
struct SinkEvent {
  int slot = 0, exit = 0, crossed = 0, material = 0, group = 0;
  double mass = 0, size = 0;
  std::int64_t id = -1, origin = -1;
  Vec3 x, v;
};

/// \brief The flagged slots in ascending order, with their data (a scan over the slots).
struct SinkGather {
  using value_type = int;
  Kokkos::View<const int*, MemorySpace> exit, crossed, material, group;
  Kokkos::View<const double*, MemorySpace> mass, size;
  Kokkos::View<const std::int64_t*, MemorySpace> id, origin;
  Kokkos::View<const Vec3*, MemorySpace> x, v;
  Kokkos::View<SinkEvent*, MemorySpace> events;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int& offset, const bool final) const {
    if (exit(i) == 0 && crossed(i) == 0) return;
    if (final) {
      SinkEvent ev;
      ev.slot = i;
      ev.exit = exit(i);
      ev.crossed = crossed(i);
      ev.material = material(i);
      ev.group = group(i);
      ev.mass = mass(i);
      ev.size = size(i);
      ev.id = id(i);
      ev.origin = origin(i);
      ev.x = x(i);
      ev.v = v(i);
      events(offset) = ev;
    }
    ++offset;
  }
};

/// \brief Flags the live particles whose bounding spheres (radius(i)) reach the box [lo, hi]
/// grown by `reach`, counting them (a scan of the flags, BreakageQueueFill, then lists them).
struct ObstacleFlags {
  Kokkos::View<const Vec3*, MemorySpace> x;
  Kokkos::View<const double*, MemorySpace> radius;
  Kokkos::View<const int*, MemorySpace> alive;
  Vec3 lo, hi;
  double reach = 0;
  Kokkos::View<int*, MemorySpace> near;

  KOKKOS_INLINE_FUNCTION void operator()(const int i, int& count) const {
    int f = 0;
    if (alive(i)) {
      const Vec3 p = x(i);
      const double dx = p.x < lo.x ? lo.x - p.x : (p.x > hi.x ? p.x - hi.x : 0.0);
      const double dy = p.y < lo.y ? lo.y - p.y : (p.y > hi.y ? p.y - hi.y : 0.0);
      const double dz = p.z < lo.z ? lo.z - p.z : (p.z > hi.z ? p.z - hi.z : 0.0);
      const double r = radius(i) + reach;
      f = dx * dx + dy * dy + dz * dz <= r * r ? 1 : 0;
    }
    near(i) = f;
    count += f;
  }
};

}  // namespace oredem

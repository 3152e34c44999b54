#pragma once
/// \file
/// \brief Translation of a wall, at a constant velocity or through a table of positions in time.
///
/// Case file: `type: translation` with `velocity: [vx, vy, vz m/s]`, or instead `positions:`,
/// 2 to 32 rows [t, x, y, z] (e.g. [[0 s, 0, 0, 0], [0.1 s, 0, 0, -5 mm]]): the displacement at
/// motion time t (strictly increasing, a unit in every row), linear in between, held before the
/// first and after the last row.

#include <stdexcept>
#include <string>
#include <vector>

#include "core/motions/Motion.hpp"

namespace oredem {

/// \brief Translation at constant velocity: translation(t) = velocity * t.
struct ConstantVelocityTranslation {
  Vec3 velocity;
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    RigidKinematics k;
    k.pose.translation = t * velocity;
    k.origin = k.pose.translation;
    k.origin_velocity = velocity;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief Translation given as a piecewise-linear table of (time, translation) knots, times
/// strictly increasing. Before the first knot the wall holds the first translation, after the
/// last one the last, at rest; in [t_k, t_k+1) it moves at the slope of that segment.
struct TabulatedTranslation {
  static constexpr int max_knots = 32;  ///< the knots live in a fixed-size device array
  int num_knots = 0;
  double time[max_knots] = {};
  Vec3 translation[max_knots] = {};

  /// \brief Host: builds the table; throws std::invalid_argument when it is empty, longer than
  /// max_knots, of unequal lengths or not strictly increasing in time.
  static TabulatedTranslation from_table(const std::vector<double>& times, const std::vector<Vec3>& translations) {
    if (times.empty() || times.size() != translations.size())
      throw std::invalid_argument("TabulatedTranslation: need as many translations as times, at least one");
    if (times.size() > std::size_t(max_knots))
      throw std::invalid_argument("TabulatedTranslation: at most " + std::to_string(max_knots) + " knots, got " +
                                  std::to_string(times.size()));
    TabulatedTranslation m;
    m.num_knots = static_cast<int>(times.size());
    for (int k = 0; k < m.num_knots; ++k) {
      if (k > 0 && !(times[k] > times[k - 1]))
        throw std::invalid_argument("TabulatedTranslation: times must increase strictly (knot " + std::to_string(k) + ")");
      m.time[k] = times[k];
      m.translation[k] = translations[k];
    }
    return m;
  }

  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    RigidKinematics k;
    if (num_knots == 0) return k;
    if (!(t >= time[0])) {
      k.pose.translation = translation[0];
    } else if (!(t < time[num_knots - 1])) {
      k.pose.translation = translation[num_knots - 1];
    } else {
      int lo = 0, hi = num_knots - 1;  // time[lo] <= t < time[hi]
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (time[mid] <= t)
          lo = mid;
        else
          hi = mid;
      }
      const double dt = time[hi] - time[lo];
      k.origin_velocity = (translation[hi] - translation[lo]) / dt;
      k.pose.translation = translation[lo] + (t - time[lo]) * k.origin_velocity;
    }
    k.origin = k.pose.translation;
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }
};

/// \brief A wall's translation: the table where it has knots, else the constant velocity (one
/// case-file type, `translation`, takes either).
struct Translation {
  static constexpr const char* type = "translation";
  static constexpr bool prescribed = true;
  static constexpr bool timed = true;
  static constexpr bool free_spin = false;

  ConstantVelocityTranslation steady;
  TabulatedTranslation table;

  /// \brief At constant velocity \p v.
  static Translation at_velocity(const Vec3& v) {
    Translation m;
    m.steady.velocity = v;
    return m;
  }
  /// \brief Through the knots (TabulatedTranslation::from_table; throws as it does).
  static Translation through(const std::vector<double>& times, const std::vector<Vec3>& translations) {
    Translation m;
    m.table = TabulatedTranslation::from_table(times, translations);
    return m;
  }

  KOKKOS_INLINE_FUNCTION bool tabulated() const { return table.num_knots > 0; }
  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double tau) const {
    return tabulated() ? table.kinematics(tau) : steady.kinematics(tau);
  }

  static std::vector<std::string> keys() { return {"velocity", "positions"}; }
  static Translation read(const MotionReader& in) {
    const bool velocity = in.has("velocity"), positions = in.has("positions");
    if (velocity && positions) in.fail("positions", "give velocity or positions, not both");
    if (!velocity && !positions)
      in.fail("velocity", "missing required key (or positions: rows [t, x, y, z] of the wall's displacement in time)");
    if (velocity) return at_velocity(in.vector("velocity", Quantity::velocity));
    // One row would be a fixed offset, not a motion.
    std::vector<double> times;
    std::vector<Vec3> displacements;
    for (const TimedVector& row : in.time_table("positions", Quantity::length, 2, TabulatedTranslation::max_knots)) {
      times.push_back(row.time);
      displacements.push_back(row.value);
    }
    return through(times, displacements);
  }
};

}  // namespace oredem

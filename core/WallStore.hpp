#pragma once
/// \file
/// \brief All walls of a case: body-frame meshes and motions on the device, the world triangles
/// of every wall in one flat device array (moved by update(t)), and the wall velocity field for
/// the contact loop.

#include <limits>
#include <string>
#include <vector>

#include "core/ShapeView.hpp"
#include "core/TriangleMesh.hpp"
#include "core/Types.hpp"
#include "core/WallMotion.hpp"

namespace oredem {

/// \brief One wall as the case sets it up (host).
struct Wall {
  std::string name;
  TriangleMesh mesh;  ///< body frame = world frame at rest; particles on the normal side
  WallMotion motion;
  int material = 0;  ///< index into the material library
  double on_time = -std::numeric_limits<double>::infinity();  ///< active for on_time <= t < off_time
  double off_time = std::numeric_limits<double>::infinity();
};

/// \brief Per wall, what update(t) computed: pose and velocity field, on/off, free-spin axis.
struct WallState {
  RigidKinematics kinematics;
  Vec3 spin_point;      ///< a point of the free-spin axis (world)
  Vec3 spin_direction;  ///< its unit direction; zero when the wall has no free spin
  int active = 0;       ///< 1 when on_time <= t < off_time
};

/// \brief Read access to the walls for kernels in memory space \p Space (copy it by value),
/// valid for the time of the last WallStore::update.
template <class Space>
struct WallAccessor {
  Kokkos::View<const WallState*, Space> state;
  Kokkos::View<const int*, Space> triangle_wall_;
  Kokkos::View<const int*, Space> material_;

  /// \brief The wall that triangle \p t belongs to.
  KOKKOS_INLINE_FUNCTION int wall_of(int t) const { return triangle_wall_(t); }
  /// \brief Velocity of wall \p wall's material at world point \p p, m/s.
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(int wall, const Vec3& p) const { return state(wall).kinematics.velocity_at(p); }
  /// \brief True when the wall takes part in contacts now (its triangles stay in the array when
  /// it is off: the contact loop must skip them).
  KOKKOS_INLINE_FUNCTION bool active(int wall) const { return state(wall).active != 0; }
  /// \brief Material index of the wall.
  KOKKOS_INLINE_FUNCTION int material(int wall) const { return material_(wall); }
  /// \brief Angular velocity of the wall, rad/s.
  KOKKOS_INLINE_FUNCTION Vec3 angular_velocity(int wall) const { return state(wall).kinematics.omega; }
  /// \brief Body to world pose of the wall.
  KOKKOS_INLINE_FUNCTION Pose pose(int wall) const { return state(wall).kinematics.pose; }
  /// \brief Torque about the wall's free-spin axis of force \p f applied at world point \p p
  /// (0 for a wall without free spin): the quantity advance_free_spin takes, summed over contacts.
  KOKKOS_INLINE_FUNCTION double torque_about_spin_axis(int wall, const Vec3& p, const Vec3& f) const {
    const WallState& s = state(wall);
    return dot(cross(p - s.spin_point, f), s.spin_direction);
  }
};

using DeviceWallAccessor = WallAccessor<MemorySpace>;

/// \brief The walls of a case.
///
/// Set-up: add() walls on the host; the first update() after an add uploads them (explicit,
/// named copies). Every step: forces (reading triangles() and accessor()), then
/// advance_free_spin(...) with the torques about the spin axes, then update(t + dt). Triangles of
/// wall w are [triangle_begin(w), triangle_begin(w + 1)) in the flat arrays, in the order of its
/// mesh. The displacement marker is set by the first update after an upload and by
/// mark_displacement_reference().
class WallStore {
 public:
  using TriangleView = Kokkos::View<Triangle*, MemorySpace>;
  using IntView = Kokkos::View<int*, MemorySpace>;

  WallStore() = default;

  /// \brief Adds a wall; returns its index. Throws std::invalid_argument (naming the wall) for an
  /// invalid mesh, a duplicate name, off_time <= on_time or a negative material.
  int add(Wall wall);

  int num_walls() const { return static_cast<int>(walls_.size()); }
  int num_triangles() const { return triangle_begin_.empty() ? 0 : triangle_begin_.back(); }
  /// \brief First triangle of wall \p w in the flat arrays (w = num_walls() gives the total).
  int triangle_begin(int w) const { return triangle_begin_[w]; }
  /// \brief Index of the wall named \p name, -1 when there is none.
  int find(const std::string& name) const;
  /// \brief The wall as added (its motion's free-spin state is the initial one: see spin_state).
  const Wall& wall(int w) const { return walls_[w]; }

  /// \brief Moves every wall to time \p t: per-wall kinematics, then the world triangles.
  void update(double t);
  /// \brief Time of the last update (NaN before the first).
  double time() const { return time_; }

  /// \brief World triangles of all walls (valid after update).
  Kokkos::View<const Triangle*, MemorySpace> triangles() const { return triangles_; }
  /// \brief Triangle -> wall index.
  Kokkos::View<const int*, MemorySpace> triangle_wall() const { return triangle_wall_; }
  /// \brief Device accessor (velocity_at, active, ...) for the time of the last update.
  DeviceWallAccessor accessor() const { return {state_, triangle_wall_, material_}; }

  /// \brief Advances wall \p w's free spin by \p dt under \p torque_about_axis (one-thread device
  /// kernel; no-op for walls without free spin). Takes effect at the next update.
  void advance_free_spin(int w, double torque_about_axis, double dt);
  /// \brief The same for every wall at once, torques already on the device (one entry per wall).
  void advance_free_spin(Kokkos::View<const double*, MemorySpace> torque_per_wall, double dt);
  /// \brief Wall \p w's current free-spin state (explicit device-to-host copy).
  FreeSpin spin_state(int w) const;
  /// \brief Replaces wall \p w's free-spin state (angle, speed, axis, inertia) with \p spin, e.g.
  /// from a checkpoint (explicit host-to-device copy of that wall's motion; before the first
  /// upload the host copy is changed). Throws std::out_of_range for a bad index and
  /// std::invalid_argument for a wall without free spin. Takes effect at the next update.
  void set_spin_state(int w, const FreeSpin& spin);

  /// \brief Records every wall's current pose as the displacement reference.
  void mark_displacement_reference();
  /// \brief Per wall, max over its vertices of |x(now) - x(mark)| (device reduction, host result).
  std::vector<double> displacement_since_mark() const;
  /// \brief The largest of displacement_since_mark() (0 without walls).
  double max_displacement_since_mark() const;

  /// \brief Explicit device-to-host copies for output and tests.
  std::vector<Triangle> triangles_to_host() const;
  std::vector<WallState> states_to_host() const;

  // Implementation (public only because device lambdas may not live in private members).
  void upload();
  void compute_states(double t);
  void move_triangles();

 private:
  std::vector<Wall> walls_;
  std::vector<int> triangle_begin_{0};
  std::vector<int> vertex_begin_{0};
  bool uploaded_ = false;
  bool mark_pending_ = true;
  double time_ = std::numeric_limits<double>::quiet_NaN();

  Kokkos::View<Vec3*, MemorySpace> body_vertices_;
  Kokkos::View<Vec3*, MemorySpace> body_normals_;
  IntView triangle_vertices_;  ///< 3 global vertex indices per triangle
  IntView triangle_wall_;
  IntView vertex_begin_device_;
  IntView material_;
  Kokkos::View<double*, MemorySpace> on_time_, off_time_;
  Kokkos::View<WallMotion*, MemorySpace> motions_;
  Kokkos::View<WallState*, MemorySpace> state_;
  Kokkos::View<Pose*, MemorySpace> mark_;
  TriangleView triangles_;
};

}  // namespace oredem

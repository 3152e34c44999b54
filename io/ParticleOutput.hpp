#pragma once
/// \file
/// \brief Results for ParaView: particles as polyhedra in world coordinates and wall triangles,
/// one HDF5 file per output frame, with XDMF 2 sidecars (Temporal collections, rewritten after
/// every frame so that a run still going can be opened).
///
/// Run folder DIR (SI units everywhere; each dataset's name ends with its unit). A frame's file is
/// written as NAME.tmp and renamed once complete, and never opened again by the writer, so
/// ParaView may hold earlier frames open while the run goes on.
///   DIR/particles_NNNNNN.h5   (root attribute time_s)
///       points_m                     [V][3] float64  world vertex positions of all live particles
///       topology                     [C]    int64    XDMF Mixed: per face 3, n, v_0 .. v_{n-1}
///       face_particle_id             [F]    int64    cell data (one value per polygon face)
///       face_origin_id               [F]    int64      id of the original particle of a fragment
///       face_material                [F]    int32
///       face_size_m                  [F]    float64    sieve size
///       face_speed_m_per_s           [F]    float64    |velocity| of the particle
///       point_velocity_m_per_s       [V][3] float64  point data: v + w x (x - position)
///       particle_position_m          [P][3] float64  one entry per live particle (centres)
///       particle_velocity_m_per_s    [P][3] float64
///       particle_angular_velocity_rad_per_s [P][3] float64 (world frame)
///       particle_id, particle_origin_id [P] int64; particle_material [P] int32;
///       particle_size_m, particle_speed_m_per_s [P] float64
///   DIR/particles.xmf  the polyhedra (cell and point data above)
///   DIR/centres.xmf    the particle centres as a Polyvertex grid (glyphs, tables)
///   DIR/walls_NNNNNN.h5 (root attribute time_s) points_m [3T][3], topology [T][3] int64,
///                      wall_id [T] int32, normal [T][3]
///   DIR/walls.xmf      the wall triangles
/// Live particles appear in slot order. Spheres are drawn as icospheres (42 vertices,
/// 80 triangles, radius-scaled, rotated with the particle so that spin shows).

#include <string>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/ParticleStore.hpp"
#include "core/ShapeStore.hpp"
#include "core/ShapeView.hpp"
#include "core/Types.hpp"

namespace oredem {

/// \brief Writer of particle and wall frames into a run folder (HDF5 + XDMF sidecars).
class ParticleOutput {
 public:
  using HostTriangles = Kokkos::View<const Triangle*, HostSpace>;

  /// \brief Creates \p dir if needed; frames are numbered from 0 (files of an earlier run in
  /// \p dir are overwritten frame by frame; the sidecars list only this writer's frames).
  explicit ParticleOutput(const std::string& dir);

  /// \brief Writes one frame of the live particles at simulation time \p time_s: world vertices
  /// computed on the device, one named copy per array to the host, then the frame's file; rewrites
  /// particles.xmf and centres.xmf. The shape store must be uploaded.
  void write_particles(double time_s, const ParticleStore& particles, const ShapeStore& shapes);

  /// \brief Writes one frame of wall triangles (world coordinates) with the wall id of each
  /// triangle; rewrites walls.xmf. Throws std::invalid_argument if the sizes differ.
  void write_walls(double time_s, const HostTriangles& triangles, const std::vector<int>& wall_ids);
  /// \brief As above, from a std::vector.
  void write_walls(double time_s, const std::vector<Triangle>& triangles, const std::vector<int>& wall_ids);

  /// \brief Continues a run in the same folder (a restart): takes frames [0, \p particle_frames)
  /// and [0, \p wall_frames) of the files already there as this writer's own (their time and
  /// sizes read back from each file), so that the next frames are numbered after them and the
  /// sidecars list them all; later frames of the earlier run are overwritten as the run goes on.
  /// Call before writing any frame. Throws std::runtime_error naming a missing or unreadable file.
  void resume(int particle_frames, int wall_frames);

  /// \brief Frames written so far.
  int num_particle_frames() const { return static_cast<int>(particle_frames_.size()); }
  int num_wall_frames() const { return static_cast<int>(wall_frames_.size()); }
  const std::string& directory() const { return dir_; }

  /// \brief Number of icosphere vertices and triangles a sphere is drawn with.
  static constexpr int sphere_vertices = 42, sphere_faces = 80;

 private:
  struct ParticleFrame {
    double time;
    long long points, faces, connectivity, particles;
  };
  struct WallFrame {
    double time;
    long long triangles;
  };
  void write_particle_xdmf() const;
  void write_centre_xdmf() const;
  void write_wall_xdmf() const;

  std::string dir_;
  std::vector<ParticleFrame> particle_frames_;
  std::vector<WallFrame> wall_frames_;
  Kokkos::View<Vec3*, MemorySpace> sphere_vertices_;  ///< unit icosphere
  Kokkos::View<int*, MemorySpace> sphere_triangles_;  ///< 3 per face, CCW from outside
};

/// \brief Vertices (unit radius) and CCW triangles of the once-subdivided icosahedron.
void unit_icosphere(std::vector<Vec3>& vertices, std::vector<int>& triangles);

}  // namespace oredem

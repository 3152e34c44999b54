#pragma once
/// \file
/// \brief Checkpoints (HDF5): every particle field for slots [0, num_slots), the store's
/// bookkeeping, the shape store (body-frame polyhedra and sphere radii) and named extra arrays of
/// the caller (random-number state, contact history, wall states, clock), read back bit-exactly.
///
/// File layout (root attributes format = "oredem-checkpoint", version = 1):
///   /particles  attributes num_slots, next_id; datasets position [N][3], velocity, angular_velocity,
///               force, torque, inertia [N][3] float64; orientation [N][4] (w, x, y, z); mass, size
///               [N] float64; shape, material, alive [N] int32; id, origin [N] int64
///   /shapes     attribute num_shapes; kind, radius; vertex_begin, face_begin, face_vertex_begin,
///               edge_begin [S+1]; vertices [V][3]; face_vertex_offsets (per shape, local, as in
///               ShapeAccessor); face_vertices; face_normals [F][3]; face_offsets [F]; edges [E][2];
///               frame_centroid [S][3], frame_rotation [S][4], frame_moments [S][3], frame_volume [S]
///               (each shape's PrincipalFrameChange when it was first added); volume [S],
///               principal_inertia [S][3], sieve_size [S] (the stored mass properties; files
///               without them fall back to frame_volume, frame_moments and the body's sieve size)
///   /extra/doubles/NAME, /extra/ints/NAME, /extra/int64s/NAME, /extra/bytes/NAME  1-D arrays
/// The file is written to PATH.tmp and renamed, so a crash leaves the previous checkpoint intact.

#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include <Kokkos_Core.hpp>

#include "core/ConvexPolyhedron.hpp"
#include "core/ParticleStore.hpp"
#include "core/ShapeStore.hpp"
#include "core/Types.hpp"

namespace oredem {

/// \brief Named host arrays a checkpoint carries besides the particles and shapes.
class CheckpointExtras {
 public:
  /// \brief Adds (or replaces) an array; names are HDF5 link names (no '/', not empty).
  void add_doubles(const std::string& name, const std::vector<double>& values);
  void add_ints(const std::string& name, const std::vector<int>& values);
  void add_int64s(const std::string& name, const std::vector<std::int64_t>& values);
  void add_bytes(const std::string& name, const std::vector<std::uint8_t>& values);
  void add_bytes(const std::string& name, const void* data, std::size_t size);

  /// \brief The same from a rank-1 Kokkos View of the matching value type, in any memory space
  /// (a device View is copied to the host here, explicitly).
  template <class V>
  std::enable_if_t<Kokkos::is_view<V>::value> add_doubles(const std::string& name, const V& values) {
    add_doubles(name, to_vector<double>(values));
  }
  template <class V>
  std::enable_if_t<Kokkos::is_view<V>::value> add_ints(const std::string& name, const V& values) {
    add_ints(name, to_vector<int>(values));
  }
  template <class V>
  std::enable_if_t<Kokkos::is_view<V>::value> add_int64s(const std::string& name, const V& values) {
    add_int64s(name, to_vector<std::int64_t>(values));
  }
  template <class V>
  std::enable_if_t<Kokkos::is_view<V>::value> add_bytes(const std::string& name, const V& values) {
    add_bytes(name, to_vector<std::uint8_t>(values));
  }

  /// \brief The array \p name; throws std::out_of_range naming it (and the kind) if absent.
  const std::vector<double>& doubles(const std::string& name) const;
  const std::vector<int>& ints(const std::string& name) const;
  const std::vector<std::int64_t>& int64s(const std::string& name) const;
  const std::vector<std::uint8_t>& bytes(const std::string& name) const;

  bool has_doubles(const std::string& name) const { return doubles_.count(name) > 0; }
  bool has_ints(const std::string& name) const { return ints_.count(name) > 0; }
  bool has_int64s(const std::string& name) const { return int64s_.count(name) > 0; }
  bool has_bytes(const std::string& name) const { return bytes_.count(name) > 0; }

  const std::map<std::string, std::vector<double>>& all_doubles() const { return doubles_; }
  const std::map<std::string, std::vector<int>>& all_ints() const { return ints_; }
  const std::map<std::string, std::vector<std::int64_t>>& all_int64s() const { return int64s_; }
  const std::map<std::string, std::vector<std::uint8_t>>& all_bytes() const { return bytes_; }

 private:
  template <class T, class V>
  static std::vector<T> to_vector(const V& values) {
    static_assert(V::rank == 1, "CheckpointExtras: a rank-1 View is expected");
    static_assert(std::is_same<typename V::non_const_value_type, T>::value, "CheckpointExtras: wrong value type");
    std::vector<T> out(values.extent(0));
    Kokkos::View<T*, HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> host(out.data(), out.size());
    Kokkos::deep_copy(host, values);
    return out;
  }

  std::map<std::string, std::vector<double>> doubles_;
  std::map<std::string, std::vector<int>> ints_;
  std::map<std::string, std::vector<std::int64_t>> int64s_;
  std::map<std::string, std::vector<std::uint8_t>> bytes_;
};

/// \brief One stored shape as read from a checkpoint (body frame, bit-exact).
struct CheckpointShape {
  ShapeKind kind = ShapeKind::polyhedron;
  double radius = 0;        ///< sphere radius (0 for a polyhedron), m
  ConvexPolyhedron body;    ///< the polyhedron in its body frame (empty for a sphere)
  PrincipalFrameChange frame;  ///< how it was moved into the body frame when first added
  double volume = 0;           ///< m3, as stored
  Vec3 principal_inertia;      ///< per unit density, m5, as stored
  double sieve_size = 0;       ///< m, as stored
};

/// \brief What read_checkpoint found besides the arrays it restored.
struct CheckpointInfo {
  int num_slots = 0;
  std::int64_t next_id = 0;
  std::vector<CheckpointShape> shapes;
  /// \brief Always empty now: shapes are re-added exactly as stored (ShapeStore::add_in_body_frame),
  /// so no particle needs realigning. Kept for callers that check it.
  std::vector<int> realigned_shapes;
};

/// \brief Writes a checkpoint of \p particles, \p shapes and \p extras to \p path (copies the
/// device arrays of slots [0, num_slots) to the host, one named copy per field). Throws
/// std::runtime_error if the file cannot be written.
void write_checkpoint(const std::string& path, const ParticleStore& particles, const ShapeStore& shapes,
                      const CheckpointExtras& extras = {});

/// \brief Reads a checkpoint into an empty shape store and a particle store (whose contents are
/// replaced: fields of slots [0, num_slots) uploaded, bookkeeping restored) and the extras.
/// Shapes are re-added exactly as stored (ShapeStore::add_in_body_frame / add_sphere: bit-exact,
/// nothing recomputed) and uploaded. Throws std::runtime_error with the path and the reason for a
/// missing file, a file that is not HDF5 or not an oredem checkpoint, a version mismatch, or a
/// missing or mis-sized dataset; std::invalid_argument if \p shapes is not empty.
CheckpointInfo read_checkpoint(const std::string& path, ParticleStore& particles, ShapeStore& shapes,
                               CheckpointExtras* extras = nullptr);

/// \brief Reads only the shapes and extras of a checkpoint (no device arrays touched).
CheckpointInfo read_checkpoint_shapes(const std::string& path, CheckpointExtras* extras = nullptr);

}  // namespace oredem

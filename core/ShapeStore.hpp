#pragma once
/// \file
/// \brief The shape store: all shapes (polyhedra in their principal frame, spheres) as flat
/// Kokkos arrays with per-shape offsets, grown on the host and uploaded in batches.

#include <string>
#include <vector>

#include "core/ConvexPolyhedron.hpp"
#include "core/ShapeView.hpp"
#include "core/Types.hpp"

namespace oredem {

/// \brief Read access to the store's arrays in memory space \p Space (copy it into kernels by
/// value). Shape s owns vertices [vertex_begin(s), vertex_begin(s+1)), faces [face_begin(s),
/// face_begin(s+1)), face_vertex_offsets [face_begin(s) + s, face_begin(s+1) + s] (local, from 0),
/// face_vertices from face_vertex_begin(s) (local vertex indices), edges [edge_begin(s),
/// edge_begin(s+1)) as pairs of local vertex indices, vertex_neighbor_offsets [vertex_begin(s) + s,
/// vertex_begin(s+1) + s] (local, from 0) into vertex_neighbors from 2 edge_begin(s) (local vertex
/// indices: each edge once from either end). Valid until the next upload().
template <class Space>
struct ShapeAccessor {
  template <class T>
  using View = Kokkos::View<const T*, Space>;
  int num_shapes = 0;
  View<Vec3> vertices, face_normals, principal_inertia_;
  View<double> face_offsets, bounding_radius_, radius_, volume_, sieve_size_;
  View<int> face_vertex_offsets, face_vertices, edges, vertex_begin, face_begin, face_vertex_begin, edge_begin, kind_;
  View<int> vertex_neighbor_offsets, vertex_neighbors;

  /// \brief The shape as the narrow phase sees it (body frame).
  KOKKOS_INLINE_FUNCTION ConvexShapeView view(int s) const {
    ConvexShapeView v;
    v.kind = static_cast<ShapeKind>(kind_(s));
    const int vb = vertex_begin(s), fb = face_begin(s), eb = edge_begin(s);
    v.num_vertices = vertex_begin(s + 1) - vb;
    v.vertices = vertices.data() + vb;
    v.num_faces = face_begin(s + 1) - fb;
    v.face_normals = face_normals.data() + fb;
    v.face_offsets = face_offsets.data() + fb;
    v.face_vertex_offsets = face_vertex_offsets.data() + fb + s;
    v.face_vertices = face_vertices.data() + face_vertex_begin(s);
    v.num_edges = edge_begin(s + 1) - eb;
    v.edges = edges.data() + 2 * eb;
    v.vertex_neighbor_offsets = vertex_neighbor_offsets.data() + vb + s;
    v.vertex_neighbors = vertex_neighbors.data() + 2 * eb;
    v.bounding_radius = bounding_radius_(s);
    v.radius = radius_(s);
    return v;
  }
  KOKKOS_INLINE_FUNCTION ShapeKind kind(int s) const { return static_cast<ShapeKind>(kind_(s)); }
  /// \brief Volume, m3.
  KOKKOS_INLINE_FUNCTION double volume(int s) const { return volume_(s); }
  /// \brief Principal moments of inertia per unit density (body x, y, z), m5.
  KOKKOS_INLINE_FUNCTION Vec3 principal_inertia(int s) const { return principal_inertia_(s); }
  /// \brief Square-hole sieve size, m.
  KOKKOS_INLINE_FUNCTION double sieve_size(int s) const { return sieve_size_(s); }
  /// \brief Largest distance of a body point from the centroid, m.
  KOKKOS_INLINE_FUNCTION double bounding_radius(int s) const { return bounding_radius_(s); }
  /// \brief Sphere radius (0 for a polyhedron), m.
  KOKKOS_INLINE_FUNCTION double radius(int s) const { return radius_(s); }
};

using DeviceShapeAccessor = ShapeAccessor<MemorySpace>;
using HostShapeAccessor = ShapeAccessor<Kokkos::HostSpace>;

/// \brief One growable field: a host array with amortised (doubling) growth and its device copy,
/// uploaded by explicit, named copies of the part not yet uploaded.
template <class T>
class ShapeColumn {
 public:
  using DeviceView = Kokkos::View<T*, MemorySpace>;
  using HostView = Kokkos::View<T*, Kokkos::HostSpace>;

  explicit ShapeColumn(const std::string& field)
      : label_("oredem::shape_" + field), host_(label_ + "_host", 0), device_(label_, 0) {}

  std::size_t size() const { return size_; }
  const T& operator[](std::size_t i) const { return host_(i); }
  void push_back(const T& value) {
    reserve(size_ + 1);
    host_(size_++) = value;
  }
  /// \brief Grows the host capacity to at least \p n (doubling).
  void reserve(std::size_t n);
  /// \brief Copies the entries added since the last upload to the device (all of them when the
  /// device array had to be reallocated).
  void upload();
  bool needs_upload() const { return uploaded_ != size_; }
  const DeviceView& device() const { return device_; }
  const HostView& host() const { return host_; }

 private:
  std::string label_;
  HostView host_;
  DeviceView device_;
  std::size_t size_ = 0;
  std::size_t uploaded_ = 0;
};

template <class T>
void ShapeColumn<T>::reserve(std::size_t n) {
  if (n <= host_.extent(0)) return;
  std::size_t capacity = host_.extent(0) < 16 ? 16 : host_.extent(0);
  while (capacity < n) capacity *= 2;
  HostView grown(Kokkos::view_alloc(Kokkos::WithoutInitializing, label_ + "_host"), capacity);
  const Kokkos::pair<std::size_t, std::size_t> used(0, size_);
  if (size_ > 0) Kokkos::deep_copy(Kokkos::subview(grown, used), Kokkos::subview(host_, used));
  host_ = grown;
}

template <class T>
void ShapeColumn<T>::upload() {
  if (size_ > device_.extent(0)) {
    device_ = DeviceView(Kokkos::view_alloc(Kokkos::WithoutInitializing, label_), host_.extent(0));
    uploaded_ = 0;
  }
  if (uploaded_ < size_) {
    const Kokkos::pair<std::size_t, std::size_t> fresh(uploaded_, size_);
    Kokkos::deep_copy(Kokkos::subview(device_, fresh), Kokkos::subview(host_, fresh));
  }
  uploaded_ = size_;
}

/// \brief All shapes of a simulation.
///
/// add() / add_sphere() append on the host only; upload() makes the device arrays current with
/// one copy per field for everything added since the last upload (add many fragments, then
/// upload once). Polyhedra are stored in their principal frame; add() reports the frame change.
class ShapeStore {
 public:
  ShapeStore();

  /// \brief Appends a polyhedron (moved into its principal frame) and returns its shape id.
  /// If \p frame is given, it receives how the input was moved (see PrincipalFrameChange).
  /// Throws std::invalid_argument, storing nothing, for a vertex in fewer than three faces or an
  /// edge list that is not the faces' edges (this and add_in_body_frame: the support searches
  /// climb the vertex adjacency).
  int add(const ConvexPolyhedron& shape, PrincipalFrameChange* frame = nullptr);
  /// \brief Appends a polyhedron exactly as given, already in its body (principal) frame, with its
  /// stored mass properties (a shape read back from a checkpoint: nothing is recomputed, so a
  /// restart is bit-exact). \p frame is recorded as the shape's frame_change. Returns its id.
  /// Throws std::invalid_argument for an empty polyhedron or a non-positive volume.
  int add_in_body_frame(const ConvexPolyhedron& body, double volume, const Vec3& principal_inertia, double sieve_size,
                        const PrincipalFrameChange& frame);
  /// \brief Appends a sphere of radius r and returns its shape id.
  int add_sphere(double radius);
  /// \brief Reserves host room for \p shapes more shapes of about \p vertices_per_shape vertices.
  void reserve(int shapes, int vertices_per_shape = 32);

  /// \brief Copies what was added since the last upload to the device.
  void upload();
  bool needs_upload() const { return kind_.needs_upload(); }

  int num_shapes() const { return num_shapes_; }
  /// \brief Device accessor; throws std::logic_error if shapes were added since the last upload.
  DeviceShapeAccessor device_accessor() const;
  /// \brief Host accessor (always current).
  HostShapeAccessor host_accessor() const;
  /// \brief The stored shape s (body frame) rebuilt as a host polyhedron (empty for spheres).
  ConvexPolyhedron polyhedron(int s) const;
  /// \brief How shape s was moved into its body frame when added (identity for spheres).
  const PrincipalFrameChange& frame_change(int s) const { return frames_.at(s); }

 private:
  void push_polyhedron_arrays(const ConvexPolyhedron& body);
  void push_shape_scalars(ShapeKind kind, double bounding_radius, double radius, double volume, const Vec3& inertia,
                          double sieve);

  int num_shapes_ = 0;
  ShapeColumn<Vec3> vertices_{"vertices"}, face_normals_{"face_normals"}, principal_inertia_{"principal_inertia"};
  ShapeColumn<double> face_offsets_{"face_offsets"}, bounding_radius_{"bounding_radius"}, radius_{"radius"},
      volume_{"volume"}, sieve_size_{"sieve_size"};
  ShapeColumn<int> face_vertex_offsets_{"face_vertex_offsets"}, face_vertices_{"face_vertices"}, edges_{"edges"},
      vertex_begin_{"vertex_begin"}, face_begin_{"face_begin"}, face_vertex_begin_{"face_vertex_begin"},
      edge_begin_{"edge_begin"}, kind_{"kind"}, vertex_neighbor_offsets_{"vertex_neighbor_offsets"},
      vertex_neighbors_{"vertex_neighbors"};
  std::vector<PrincipalFrameChange> frames_;
};

}  // namespace oredem

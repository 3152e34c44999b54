#include "core/ShapeStore.hpp"

#include <stdexcept>
#include <string>

#include "core/MassProperties.hpp"
#include "core/SieveSize.hpp"

namespace oredem {

ShapeStore::ShapeStore() {
  vertex_begin_.push_back(0);
  face_begin_.push_back(0);
  face_vertex_begin_.push_back(0);
  edge_begin_.push_back(0);
}

void ShapeStore::reserve(int shapes, int vertices_per_shape) {
  const std::size_t s = num_shapes_ + shapes, v = vertices_.size() + std::size_t(shapes) * vertices_per_shape;
  const std::size_t f = face_offsets_.size() + std::size_t(shapes) * 2 * vertices_per_shape;  // F <= 2V - 4
  const std::size_t e = edges_.size() / 2 + std::size_t(shapes) * 3 * vertices_per_shape;    // E <= 3V - 6
  vertices_.reserve(v);
  face_normals_.reserve(f);
  face_offsets_.reserve(f);
  face_vertex_offsets_.reserve(f + s);
  face_vertices_.reserve(face_vertices_.size() + 2 * e);
  edges_.reserve(2 * e);
  vertex_neighbor_offsets_.reserve(v + s);
  vertex_neighbors_.reserve(vertex_neighbors_.size() + 2 * e);
  for (auto* c : {&vertex_begin_, &face_begin_, &face_vertex_begin_, &edge_begin_}) c->reserve(s + 1);
  kind_.reserve(s);
  for (auto* c : {&bounding_radius_, &radius_, &volume_, &sieve_size_}) c->reserve(s);
  principal_inertia_.reserve(s);
}

void ShapeStore::push_shape_scalars(ShapeKind kind, double bounding_radius, double radius, double volume,
                                    const Vec3& inertia, double sieve) {
  kind_.push_back(static_cast<int>(kind));
  bounding_radius_.push_back(bounding_radius);
  radius_.push_back(radius);
  volume_.push_back(volume);
  principal_inertia_.push_back(inertia);
  sieve_size_.push_back(sieve);
  vertex_begin_.push_back(static_cast<int>(vertices_.size()));
  face_begin_.push_back(static_cast<int>(face_offsets_.size()));
  face_vertex_begin_.push_back(static_cast<int>(face_vertices_.size()));
  edge_begin_.push_back(static_cast<int>(edges_.size() / 2));
}

void ShapeStore::push_polyhedron_arrays(const ConvexPolyhedron& body) {
  // The vertex adjacency first: the support searches climb it (kernels/ConvexContact.hpp), which
  // needs every vertex to be a corner (one inside an edge, with two neighbours, could stop a climb
  // short of the top). Checked before anything is stored, so that a refused shape leaves no trace.
  std::vector<int> loop_offsets{0}, loops;
  for (const auto& f : body.faces) {
    loops.insert(loops.end(), f.begin(), f.end());
    loop_offsets.push_back(static_cast<int>(loops.size()));
  }
  std::vector<int> offsets, neighbors;
  vertex_adjacency(body.num_vertices(), body.num_faces(), loop_offsets.data(), loops.data(), offsets, neighbors);
  for (int v = 0; v < body.num_vertices(); ++v)
    if (offsets[v + 1] - offsets[v] < 3)
      throw std::invalid_argument("ShapeStore: vertex " + std::to_string(v) + " of the polyhedron has " +
                                  std::to_string(offsets[v + 1] - offsets[v]) +
                                  " neighbours: not a corner (inside an edge or a face, or in no face)");
  // Each edge once from either end: the adjacency then starts at twice the shape's first edge.
  if (neighbors.size() != 2 * body.edges.size())
    throw std::invalid_argument("ShapeStore: the polyhedron's faces have " + std::to_string(neighbors.size() / 2) +
                                " edges, its edge list " + std::to_string(body.edges.size()));
  for (const Vec3& v : body.vertices) vertices_.push_back(v);
  int local = 0;
  for (int f = 0; f < body.num_faces(); ++f) {
    face_normals_.push_back(body.face_normals[f]);
    face_offsets_.push_back(body.face_offsets[f]);
    face_vertex_offsets_.push_back(local);
    for (int v : body.faces[f]) face_vertices_.push_back(v);
    local += static_cast<int>(body.faces[f].size());
  }
  face_vertex_offsets_.push_back(local);
  for (const auto& e : body.edges) {
    edges_.push_back(e[0]);
    edges_.push_back(e[1]);
  }
  for (int o : offsets) vertex_neighbor_offsets_.push_back(o);
  for (int n : neighbors) vertex_neighbors_.push_back(n);
}

int ShapeStore::add(const ConvexPolyhedron& shape, PrincipalFrameChange* frame) {
  ConvexPolyhedron body = shape;
  const PrincipalFrameChange change = to_principal_frame(body);
  push_polyhedron_arrays(body);
  push_shape_scalars(ShapeKind::polyhedron, body.bounding_radius(), 0.0, change.volume, change.principal_moments,
                     sieve_size(body));
  frames_.push_back(change);
  if (frame) *frame = change;
  return num_shapes_++;
}

int ShapeStore::add_in_body_frame(const ConvexPolyhedron& body, double volume, const Vec3& principal_inertia,
                                  double sieve, const PrincipalFrameChange& frame) {
  if (body.num_vertices() < 4 || body.num_faces() < 4)
    throw std::invalid_argument("ShapeStore::add_in_body_frame: not a polyhedron (fewer than 4 vertices or faces)");
  if (!(volume > 0)) throw std::invalid_argument("ShapeStore::add_in_body_frame: volume must be positive");
  push_polyhedron_arrays(body);
  push_shape_scalars(ShapeKind::polyhedron, body.bounding_radius(), 0.0, volume, principal_inertia, sieve);
  frames_.push_back(frame);
  return num_shapes_++;
}

int ShapeStore::add_sphere(double radius) {
  if (!(radius > 0)) throw std::invalid_argument("ShapeStore::add_sphere: radius must be positive");
  const MassProperties m = sphere_mass_properties(radius);
  face_vertex_offsets_.push_back(0);
  vertex_neighbor_offsets_.push_back(0);
  push_shape_scalars(ShapeKind::sphere, radius, radius, m.volume, Vec3{m.inertia(0, 0), m.inertia(1, 1), m.inertia(2, 2)},
                     sphere_sieve_size(radius));
  PrincipalFrameChange change;
  change.principal_moments = {m.inertia(0, 0), m.inertia(1, 1), m.inertia(2, 2)};
  change.volume = m.volume;
  frames_.push_back(change);
  return num_shapes_++;
}

void ShapeStore::upload() {
  vertices_.upload();
  face_normals_.upload();
  principal_inertia_.upload();
  for (auto* c : {&face_offsets_, &bounding_radius_, &radius_, &volume_, &sieve_size_}) c->upload();
  for (auto* c : {&face_vertex_offsets_, &face_vertices_, &edges_, &vertex_begin_, &face_begin_, &face_vertex_begin_,
                  &edge_begin_, &kind_, &vertex_neighbor_offsets_, &vertex_neighbors_})
    c->upload();
}

DeviceShapeAccessor ShapeStore::device_accessor() const {
  if (needs_upload() || vertices_.needs_upload())
    throw std::logic_error("ShapeStore::device_accessor: shapes were added since the last upload()");
  DeviceShapeAccessor a;
  a.num_shapes = num_shapes_;
  a.vertices = vertices_.device();
  a.face_normals = face_normals_.device();
  a.principal_inertia_ = principal_inertia_.device();
  a.face_offsets = face_offsets_.device();
  a.bounding_radius_ = bounding_radius_.device();
  a.radius_ = radius_.device();
  a.volume_ = volume_.device();
  a.sieve_size_ = sieve_size_.device();
  a.face_vertex_offsets = face_vertex_offsets_.device();
  a.face_vertices = face_vertices_.device();
  a.edges = edges_.device();
  a.vertex_begin = vertex_begin_.device();
  a.face_begin = face_begin_.device();
  a.face_vertex_begin = face_vertex_begin_.device();
  a.edge_begin = edge_begin_.device();
  a.kind_ = kind_.device();
  a.vertex_neighbor_offsets = vertex_neighbor_offsets_.device();
  a.vertex_neighbors = vertex_neighbors_.device();
  return a;
}

HostShapeAccessor ShapeStore::host_accessor() const {
  HostShapeAccessor a;
  a.num_shapes = num_shapes_;
  a.vertices = vertices_.host();
  a.face_normals = face_normals_.host();
  a.principal_inertia_ = principal_inertia_.host();
  a.face_offsets = face_offsets_.host();
  a.bounding_radius_ = bounding_radius_.host();
  a.radius_ = radius_.host();
  a.volume_ = volume_.host();
  a.sieve_size_ = sieve_size_.host();
  a.face_vertex_offsets = face_vertex_offsets_.host();
  a.face_vertices = face_vertices_.host();
  a.edges = edges_.host();
  a.vertex_begin = vertex_begin_.host();
  a.face_begin = face_begin_.host();
  a.face_vertex_begin = face_vertex_begin_.host();
  a.edge_begin = edge_begin_.host();
  a.kind_ = kind_.host();
  a.vertex_neighbor_offsets = vertex_neighbor_offsets_.host();
  a.vertex_neighbors = vertex_neighbors_.host();
  return a;
}

ConvexPolyhedron ShapeStore::polyhedron(int s) const {
  if (s < 0 || s >= num_shapes_) throw std::out_of_range("ShapeStore::polyhedron: no such shape");
  const ConvexShapeView v = host_accessor().view(s);
  ConvexPolyhedron p;
  p.vertices.assign(v.vertices, v.vertices + v.num_vertices);
  for (int f = 0; f < v.num_faces; ++f) {
    p.face_normals.push_back(v.face_normals[f]);
    p.face_offsets.push_back(v.face_offsets[f]);
    p.faces.emplace_back(v.face_vertices + v.face_vertex_offsets[f], v.face_vertices + v.face_vertex_offsets[f + 1]);
  }
  for (int e = 0; e < v.num_edges; ++e) p.edges.push_back({v.edges[2 * e], v.edges[2 * e + 1]});
  return p;
}

}  // namespace oredem

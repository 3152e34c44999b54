#include "io/Checkpoint.hpp"

#include <hdf5.h>

#include "io/Hdf5Types.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/SieveSize.hpp"

namespace oredem {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(Quat) == 4 * sizeof(double), "Quat must be four packed doubles");

using Int64 = std::int64_t;
constexpr const char* format_name = "oredem-checkpoint";
constexpr Int64 format_version = 2;  // 2: contact histories carry the narrow phase's simplex

using io_detail::h5_type;

/// Silences HDF5's own error printing while alive (we throw our own messages).
class QuietHdf5 {
 public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// An HDF5 identifier closed on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Where we are in the file, for error messages.
struct Place {
  std::string path;
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error("checkpoint " + path + ": " + what); }
};

// ---- writing ----

template <class T>
void write_array(const Place& at, hid_t g, const std::string& name, const T* data, hsize_t rows, hsize_t cols = 1) {
  const hsize_t dims[2] = {rows, cols};
  Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(g, name.c_str(), h5_type<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!space.valid() || !set.valid()) at.fail("cannot create dataset " + name);
  if (rows * cols > 0 && H5Dwrite(set.get(), h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    at.fail("cannot write dataset " + name);
}
void write_vec3s(const Place& at, hid_t g, const std::string& name, const Vec3* data, hsize_t rows) {
  write_array(at, g, name, reinterpret_cast<const double*>(data), rows, 3);
}
void write_quats(const Place& at, hid_t g, const std::string& name, const Quat* data, hsize_t rows) {
  write_array(at, g, name, reinterpret_cast<const double*>(data), rows, 4);
}

void write_int64_attribute(const Place& at, hid_t obj, const char* name, Int64 value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name, H5T_NATIVE_INT64, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0)
    at.fail(std::string("cannot write attribute ") + name);
}
void write_string_attribute(const Place& at, hid_t obj, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), value.data()) < 0)
    at.fail(std::string("cannot write attribute ") + name);
}

Handle create_group(const Place& at, hid_t parent, const char* name) {
  Handle g(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) at.fail(std::string("cannot create group ") + name);
  return g;
}

/// Slots [0, n) of a device field, one named copy to the host.
template <class V>
Kokkos::View<typename V::non_const_value_type*, HostSpace> download(const V& field, int n) {
  using T = typename V::non_const_value_type;
  Kokkos::View<T*, HostSpace> host(Kokkos::view_alloc(Kokkos::WithoutInitializing, field.label() + "_checkpoint"), n);
  Kokkos::deep_copy(host, Kokkos::subview(field, Kokkos::pair<int, int>(0, n)));
  return host;
}

// ---- reading ----

bool exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

Handle open_group(const Place& at, hid_t parent, const std::string& name) {
  if (!exists(parent, name)) at.fail("missing group " + name);
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) at.fail("cannot open group " + name);
  return g;
}

/// Reads a dataset of rank 1 (cols = 1) or 2 ([rows][cols]); rows < 0: any number of rows.
template <class T>
std::vector<T> read_array(const Place& at, hid_t g, const std::string& name, long long rows, hsize_t cols = 1) {
  if (!exists(g, name)) at.fail("missing dataset " + name);
  Handle set(H5Dopen2(g, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) at.fail("cannot open dataset " + name);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 1};
  if (rank != (cols == 1 ? 1 : 2) || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      (rank == 2 && dims[1] != cols))
    at.fail("dataset " + name + " has the wrong shape (expected " + (cols == 1 ? "1-D" : "[n][" + std::to_string(cols) + "]") + ")");
  if (rows >= 0 && dims[0] != static_cast<hsize_t>(rows))
    at.fail("dataset " + name + " has " + std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
  Handle type(H5Dget_type(set.get()), H5Tclose);
  if (H5Tequal(type.get(), h5_type<T>()) <= 0) at.fail("dataset " + name + " has the wrong element type");
  std::vector<T> out(dims[0] * cols);
  if (!out.empty() && H5Dread(set.get(), h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    at.fail("cannot read dataset " + name);
  return out;
}
std::vector<Vec3> read_vec3s(const Place& at, hid_t g, const std::string& name, long long rows) {
  const std::vector<double> flat = read_array<double>(at, g, name, rows, 3);
  std::vector<Vec3> out(flat.size() / 3);
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), flat.data(), flat.size() * sizeof(double));
  return out;
}
std::vector<Quat> read_quats(const Place& at, hid_t g, const std::string& name, long long rows) {
  const std::vector<double> flat = read_array<double>(at, g, name, rows, 4);
  std::vector<Quat> out(flat.size() / 4);
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), flat.data(), flat.size() * sizeof(double));
  return out;
}

Int64 read_int64_attribute(const Place& at, hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) at.fail(std::string("missing attribute ") + name);
  Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Int64 value = 0;
  if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0)
    at.fail(std::string("cannot read attribute ") + name);
  return value;
}
std::string read_string_attribute(const Place& at, hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return {};
  Handle attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) return {};
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), value.data()) < 0) at.fail(std::string("cannot read attribute ") + name);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

Handle open_checkpoint(const Place& at) {
  std::error_code ec;
  if (!std::filesystem::exists(at.path, ec)) at.fail("no such file");
  if (H5Fis_hdf5(at.path.c_str()) <= 0) at.fail("not an HDF5 file");
  Handle file(H5Fopen(at.path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) at.fail("cannot open the HDF5 file");
  if (read_string_attribute(at, file.get(), "format") != format_name)
    at.fail(std::string("not an oredem checkpoint (no attribute format = \"") + format_name + "\")");
  const Int64 version = read_int64_attribute(at, file.get(), "version");
  if (version != format_version)
    at.fail("checkpoint format version " + std::to_string(version) + ", this build reads version " +
            std::to_string(format_version));
  return file;
}

std::vector<CheckpointShape> read_shapes(const Place& at, hid_t file) {
  Handle g = open_group(at, file, "shapes");
  const Int64 s = read_int64_attribute(at, g.get(), "num_shapes");
  if (s < 0) at.fail("negative num_shapes");
  const auto kind = read_array<int>(at, g.get(), "kind", s);
  const auto radius = read_array<double>(at, g.get(), "radius", s);
  const auto vertex_begin = read_array<int>(at, g.get(), "vertex_begin", s + 1);
  const auto face_begin = read_array<int>(at, g.get(), "face_begin", s + 1);
  const auto face_vertex_begin = read_array<int>(at, g.get(), "face_vertex_begin", s + 1);
  const auto edge_begin = read_array<int>(at, g.get(), "edge_begin", s + 1);
  const int nv = vertex_begin[s], nf = face_begin[s], nfv = face_vertex_begin[s], ne = edge_begin[s];
  const auto vertices = read_vec3s(at, g.get(), "vertices", nv);
  const auto face_normals = read_vec3s(at, g.get(), "face_normals", nf);
  const auto face_offsets = read_array<double>(at, g.get(), "face_offsets", nf);
  const auto face_vertex_offsets = read_array<int>(at, g.get(), "face_vertex_offsets", nf + s);
  const auto face_vertices = read_array<int>(at, g.get(), "face_vertices", nfv);
  const auto edges = read_array<int>(at, g.get(), "edges", ne, 2);
  const auto centroid = read_vec3s(at, g.get(), "frame_centroid", s);
  const auto rotation = read_quats(at, g.get(), "frame_rotation", s);
  const auto moments = read_vec3s(at, g.get(), "frame_moments", s);
  const auto volume = read_array<double>(at, g.get(), "frame_volume", s);
  // Stored mass properties (files written before they were added fall back to the frame's).
  const bool has_mass = exists(g.get(), "volume") && exists(g.get(), "principal_inertia") && exists(g.get(), "sieve_size");
  const auto stored_volume = has_mass ? read_array<double>(at, g.get(), "volume", s) : volume;
  const auto stored_inertia = has_mass ? read_vec3s(at, g.get(), "principal_inertia", s) : moments;
  const auto stored_sieve = has_mass ? read_array<double>(at, g.get(), "sieve_size", s) : std::vector<double>(s, -1.0);

  std::vector<CheckpointShape> shapes(s);
  for (int k = 0; k < s; ++k) {
    CheckpointShape& c = shapes[k];
    if (kind[k] != static_cast<int>(ShapeKind::polyhedron) && kind[k] != static_cast<int>(ShapeKind::sphere))
      at.fail("shape " + std::to_string(k) + " has an unknown kind");
    c.kind = static_cast<ShapeKind>(kind[k]);
    c.radius = radius[k];
    c.frame = {centroid[k], rotation[k], moments[k], volume[k]};
    c.volume = stored_volume[k];
    c.principal_inertia = stored_inertia[k];
    c.sieve_size = stored_sieve[k];
    const bool ordered = vertex_begin[k] <= vertex_begin[k + 1] && face_begin[k] <= face_begin[k + 1] &&
                         face_vertex_begin[k] <= face_vertex_begin[k + 1] && edge_begin[k] <= edge_begin[k + 1] &&
                         vertex_begin[0] == 0 && face_begin[0] == 0 && face_vertex_begin[0] == 0 && edge_begin[0] == 0;
    if (!ordered) at.fail("shape offsets are not ascending at shape " + std::to_string(k));
    if (c.kind == ShapeKind::sphere) continue;
    ConvexPolyhedron& p = c.body;
    p.vertices.assign(vertices.begin() + vertex_begin[k], vertices.begin() + vertex_begin[k + 1]);
    const int* offsets = face_vertex_offsets.data() + face_begin[k] + k;
    const int* loops = face_vertices.data() + face_vertex_begin[k];
    const int faces = face_begin[k + 1] - face_begin[k];
    if (offsets[faces] != face_vertex_begin[k + 1] - face_vertex_begin[k])
      at.fail("face vertex offsets of shape " + std::to_string(k) + " do not match face_vertex_begin");
    for (int f = 0; f < faces; ++f) {
      if (offsets[f] > offsets[f + 1]) at.fail("face vertex offsets of shape " + std::to_string(k) + " not ascending");
      p.faces.emplace_back(loops + offsets[f], loops + offsets[f + 1]);
      for (int v : p.faces.back())
        if (v < 0 || v >= p.num_vertices()) at.fail("shape " + std::to_string(k) + " has a face vertex out of range");
      p.face_normals.push_back(face_normals[face_begin[k] + f]);
      p.face_offsets.push_back(face_offsets[face_begin[k] + f]);
    }
    for (int e = edge_begin[k]; e < edge_begin[k + 1]; ++e) p.edges.push_back({edges[2 * e], edges[2 * e + 1]});
    if (c.sieve_size < 0) c.sieve_size = oredem::sieve_size(p);
  }
  return shapes;
}

template <class T>
void read_extras_of(const Place& at, hid_t extra, const char* kind, void (CheckpointExtras::*add)(const std::string&, const std::vector<T>&),
                    CheckpointExtras& out) {
  if (!exists(extra, kind)) return;
  Handle g = open_group(at, extra, kind);
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0) at.fail(std::string("cannot list /extra/") + kind);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) at.fail(std::string("cannot list /extra/") + kind);
    std::string name(len + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
    name.resize(len);
    (out.*add)(name, read_array<T>(at, g.get(), name, -1));
  }
}

void check_name(const std::string& name) {
  if (name.empty() || name == "." || name.find('/') != std::string::npos)
    throw std::invalid_argument("CheckpointExtras: invalid array name '" + name + "' (empty, '.' or with '/')");
}

template <class T>
const std::vector<T>& find(const std::map<std::string, std::vector<T>>& m, const std::string& name, const char* kind) {
  auto it = m.find(name);
  if (it == m.end()) throw std::out_of_range("CheckpointExtras: no " + std::string(kind) + " array named '" + name + "'");
  return it->second;
}

}  // namespace

// ---- CheckpointExtras ----

void CheckpointExtras::add_doubles(const std::string& name, const std::vector<double>& values) {
  check_name(name);
  doubles_[name] = values;
}
void CheckpointExtras::add_ints(const std::string& name, const std::vector<int>& values) {
  check_name(name);
  ints_[name] = values;
}
void CheckpointExtras::add_int64s(const std::string& name, const std::vector<std::int64_t>& values) {
  check_name(name);
  int64s_[name] = values;
}
void CheckpointExtras::add_bytes(const std::string& name, const std::vector<std::uint8_t>& values) {
  check_name(name);
  bytes_[name] = values;
}
void CheckpointExtras::add_bytes(const std::string& name, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  add_bytes(name, std::vector<std::uint8_t>(p, p + size));
}
const std::vector<double>& CheckpointExtras::doubles(const std::string& name) const { return find(doubles_, name, "doubles"); }
const std::vector<int>& CheckpointExtras::ints(const std::string& name) const { return find(ints_, name, "ints"); }
const std::vector<std::int64_t>& CheckpointExtras::int64s(const std::string& name) const {
  return find(int64s_, name, "int64s");
}
const std::vector<std::uint8_t>& CheckpointExtras::bytes(const std::string& name) const { return find(bytes_, name, "bytes"); }

// ---- write ----

void write_checkpoint(const std::string& path, const ParticleStore& particles, const ShapeStore& shapes,
                      const CheckpointExtras& extras) {
  Kokkos::Profiling::pushRegion("oredem::write_checkpoint");
  QuietHdf5 quiet;
  const Place at{path};
  const std::string tmp = path + ".tmp";
  {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) at.fail("cannot create " + tmp);
    write_string_attribute(at, file.get(), "format", format_name);
    write_int64_attribute(at, file.get(), "version", format_version);

    const int n = particles.num_slots();
    {
      Handle g = create_group(at, file.get(), "particles");
      write_int64_attribute(at, g.get(), "num_slots", n);
      write_int64_attribute(at, g.get(), "next_id", particles.next_id());
      write_vec3s(at, g.get(), "position", download(particles.position, n).data(), n);
      write_vec3s(at, g.get(), "velocity", download(particles.velocity, n).data(), n);
      write_vec3s(at, g.get(), "angular_velocity", download(particles.angular_velocity, n).data(), n);
      write_vec3s(at, g.get(), "force", download(particles.force, n).data(), n);
      write_vec3s(at, g.get(), "torque", download(particles.torque, n).data(), n);
      write_vec3s(at, g.get(), "inertia", download(particles.inertia, n).data(), n);
      write_quats(at, g.get(), "orientation", download(particles.orientation, n).data(), n);
      write_array(at, g.get(), "mass", download(particles.mass, n).data(), n);
      write_array(at, g.get(), "size", download(particles.size, n).data(), n);
      write_array(at, g.get(), "shape", download(particles.shape, n).data(), n);
      write_array(at, g.get(), "material", download(particles.material, n).data(), n);
      write_array(at, g.get(), "alive", download(particles.alive, n).data(), n);
      write_array(at, g.get(), "id", download(particles.id, n).data(), n);
      write_array(at, g.get(), "origin", download(particles.origin, n).data(), n);
      write_array(at, g.get(), "group", download(particles.group, n).data(), n);
      write_array(at, g.get(), "fracture_energy", download(particles.fracture_energy, n).data(), n);
      write_array(at, g.get(), "event_peak", download(particles.event_peak, n).data(), n);
      write_array(at, g.get(), "strain_energy", download(particles.strain_energy, n).data(), n);
      write_array(at, g.get(), "in_event", download(particles.in_event, n).data(), n);
      write_array(at, g.get(), "broken", download(particles.broken, n).data(), n);
      write_array(at, g.get(), "unbreakable_at_size", download(particles.unbreakable_at_size, n).data(), n);
    }
    {
      const HostShapeAccessor h = shapes.host_accessor();
      const int s = shapes.num_shapes();
      Handle g = create_group(at, file.get(), "shapes");
      write_int64_attribute(at, g.get(), "num_shapes", s);
      const int nv = h.vertex_begin(s), nf = h.face_begin(s), nfv = h.face_vertex_begin(s), ne = h.edge_begin(s);
      write_array(at, g.get(), "kind", h.kind_.data(), s);
      write_array(at, g.get(), "radius", h.radius_.data(), s);
      write_array(at, g.get(), "vertex_begin", h.vertex_begin.data(), s + 1);
      write_array(at, g.get(), "face_begin", h.face_begin.data(), s + 1);
      write_array(at, g.get(), "face_vertex_begin", h.face_vertex_begin.data(), s + 1);
      write_array(at, g.get(), "edge_begin", h.edge_begin.data(), s + 1);
      write_vec3s(at, g.get(), "vertices", h.vertices.data(), nv);
      write_vec3s(at, g.get(), "face_normals", h.face_normals.data(), nf);
      write_array(at, g.get(), "face_offsets", h.face_offsets.data(), nf);
      write_array(at, g.get(), "face_vertex_offsets", h.face_vertex_offsets.data(), nf + s);
      write_array(at, g.get(), "face_vertices", h.face_vertices.data(), nfv);
      write_array(at, g.get(), "edges", h.edges.data(), ne, 2);
      std::vector<Vec3> centroid(s), moments(s);
      std::vector<Quat> rotation(s);
      std::vector<double> volume(s);
      for (int k = 0; k < s; ++k) {
        const PrincipalFrameChange& c = shapes.frame_change(k);
        centroid[k] = c.centroid;
        rotation[k] = c.rotation;
        moments[k] = c.principal_moments;
        volume[k] = c.volume;
      }
      write_vec3s(at, g.get(), "frame_centroid", centroid.data(), s);
      write_quats(at, g.get(), "frame_rotation", rotation.data(), s);
      write_vec3s(at, g.get(), "frame_moments", moments.data(), s);
      write_array(at, g.get(), "frame_volume", volume.data(), s);
      std::vector<double> stored_volume(s), stored_sieve(s);
      std::vector<Vec3> stored_inertia(s);
      for (int k = 0; k < s; ++k) {
        stored_volume[k] = h.volume(k);
        stored_inertia[k] = h.principal_inertia(k);
        stored_sieve[k] = h.sieve_size(k);
      }
      write_array(at, g.get(), "volume", stored_volume.data(), s);
      write_vec3s(at, g.get(), "principal_inertia", stored_inertia.data(), s);
      write_array(at, g.get(), "sieve_size", stored_sieve.data(), s);
    }
    {
      Handle g = create_group(at, file.get(), "extra");
      auto write_kind = [&](const char* kind, const auto& arrays) {
        Handle k = create_group(at, g.get(), kind);
        for (const auto& [name, values] : arrays) write_array(at, k.get(), name, values.data(), values.size());
      };
      write_kind("doubles", extras.all_doubles());
      write_kind("ints", extras.all_ints());
      write_kind("int64s", extras.all_int64s());
      write_kind("bytes", extras.all_bytes());
    }
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) at.fail("cannot flush " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) at.fail("cannot rename " + tmp + ": " + ec.message());
  Kokkos::Profiling::popRegion();
}

// ---- read ----

CheckpointInfo read_checkpoint_shapes(const std::string& path, CheckpointExtras* extras) {
  QuietHdf5 quiet;
  const Place at{path};
  Handle file = open_checkpoint(at);
  CheckpointInfo info;
  Handle g = open_group(at, file.get(), "particles");
  info.num_slots = static_cast<int>(read_int64_attribute(at, g.get(), "num_slots"));
  info.next_id = read_int64_attribute(at, g.get(), "next_id");
  info.shapes = read_shapes(at, file.get());
  if (extras) {
    *extras = CheckpointExtras{};
    Handle e = open_group(at, file.get(), "extra");
    read_extras_of<double>(at, e.get(), "doubles", &CheckpointExtras::add_doubles, *extras);
    read_extras_of<int>(at, e.get(), "ints", &CheckpointExtras::add_ints, *extras);
    read_extras_of<Int64>(at, e.get(), "int64s", &CheckpointExtras::add_int64s, *extras);
    read_extras_of<std::uint8_t>(at, e.get(), "bytes", &CheckpointExtras::add_bytes, *extras);
  }
  return info;
}

namespace {

template <class V, class T>
void upload(const V& field, const std::vector<T>& host) {
  Kokkos::View<const T*, HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> h(host.data(), host.size());
  Kokkos::deep_copy(Kokkos::subview(field, Kokkos::pair<std::size_t, std::size_t>(0, host.size())), h);
}

}  // namespace

CheckpointInfo read_checkpoint(const std::string& path, ParticleStore& particles, ShapeStore& shapes,
                               CheckpointExtras* extras) {
  Kokkos::Profiling::pushRegion("oredem::read_checkpoint");
  if (shapes.num_shapes() != 0)
    throw std::invalid_argument("read_checkpoint " + path + ": the shape store must be empty");
  CheckpointInfo info = read_checkpoint_shapes(path, extras);

  QuietHdf5 quiet;
  const Place at{path};
  Handle file = open_checkpoint(at);
  Handle g = open_group(at, file.get(), "particles");
  const int n = info.num_slots;
  if (n < 0) at.fail("negative num_slots");
  const auto position = read_vec3s(at, g.get(), "position", n);
  const auto velocity = read_vec3s(at, g.get(), "velocity", n);
  const auto angular_velocity = read_vec3s(at, g.get(), "angular_velocity", n);
  const auto force = read_vec3s(at, g.get(), "force", n);
  const auto torque = read_vec3s(at, g.get(), "torque", n);
  const auto inertia = read_vec3s(at, g.get(), "inertia", n);
  const auto orientation = read_quats(at, g.get(), "orientation", n);
  const auto mass = read_array<double>(at, g.get(), "mass", n);
  const auto size = read_array<double>(at, g.get(), "size", n);
  const auto shape = read_array<int>(at, g.get(), "shape", n);
  const auto material = read_array<int>(at, g.get(), "material", n);
  const auto alive = read_array<int>(at, g.get(), "alive", n);
  const auto id = read_array<Int64>(at, g.get(), "id", n);
  const auto origin = read_array<Int64>(at, g.get(), "origin", n);
  // Breakage state: checkpoints written before it existed give particles that never break.
  auto optional_array = [&](const char* name, auto fallback) {
    using T = decltype(fallback);
    return exists(g.get(), name) ? read_array<T>(at, g.get(), name, n) : std::vector<T>(n, fallback);
  };
  const auto fracture_energy = optional_array("fracture_energy", std::numeric_limits<double>::infinity());
  const auto event_peak = optional_array("event_peak", 0.0);
  const auto strain_energy = optional_array("strain_energy", 0.0);
  const auto in_event = optional_array("in_event", 0);
  const auto broken = optional_array("broken", 0);
  const auto unbreakable_at_size = optional_array("unbreakable_at_size", 0);
  const auto group = optional_array("group", 0);
  const int num_shapes = static_cast<int>(info.shapes.size());
  for (int s = 0; s < n; ++s)
    if (alive[s] && (shape[s] < 0 || shape[s] >= num_shapes))
      at.fail("particle slot " + std::to_string(s) + " refers to shape " + std::to_string(shape[s]) + " of " +
              std::to_string(num_shapes));

  // Rebuild the shape store exactly as stored: nothing is recomputed, so a restart is bit-exact.
  for (int k = 0; k < num_shapes; ++k) {
    const CheckpointShape& c = info.shapes[k];
    if (c.kind == ShapeKind::sphere)
      shapes.add_sphere(c.radius);
    else
      shapes.add_in_body_frame(c.body, c.volume, c.principal_inertia, c.sieve_size, c.frame);
  }
  shapes.upload();

  particles.reserve(n);
  upload(particles.position, position);
  upload(particles.velocity, velocity);
  upload(particles.angular_velocity, angular_velocity);
  upload(particles.force, force);
  upload(particles.torque, torque);
  upload(particles.inertia, inertia);
  upload(particles.orientation, orientation);
  upload(particles.mass, mass);
  upload(particles.size, size);
  upload(particles.shape, shape);
  upload(particles.material, material);
  upload(particles.alive, alive);
  upload(particles.id, id);
  upload(particles.origin, origin);
  upload(particles.group, group);
  upload(particles.fracture_energy, fracture_energy);
  upload(particles.event_peak, event_peak);
  upload(particles.strain_energy, strain_energy);
  upload(particles.in_event, in_event);
  upload(particles.broken, broken);
  upload(particles.unbreakable_at_size, unbreakable_at_size);
  particles.restore_bookkeeping(n, info.next_id);
  Kokkos::Profiling::popRegion();
  return info;
}

}  // namespace oredem

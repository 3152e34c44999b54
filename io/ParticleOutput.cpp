#include "io/ParticleOutput.hpp"

#include <hdf5.h>

#include "io/Hdf5Types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace oredem {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

using Int64 = std::int64_t;
template <class T>
using DeviceArray = Kokkos::View<T*, MemorySpace>;
constexpr Int64 xdmf_polygon = 3;  // XDMF 2 Mixed topology code of a polygon (followed by its size)

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("ParticleOutput: HDF5 failed to " + what);
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("ParticleOutput: HDF5 failed to " + what);
  return id;
}

using io_detail::h5_type;

/// Writes rows x cols values of T (cols = 1: a 1-D dataset) into group g.
template <class T>
void write_dataset(hid_t g, const std::string& name, const T* data, hsize_t rows, hsize_t cols = 1) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = checked(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), "create a dataspace");
  const hid_t set = H5Dcreate2(g, name.c_str(), h5_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    throw std::runtime_error("ParticleOutput: HDF5 failed to create dataset " + name);
  }
  const herr_t status = rows * cols > 0 ? H5Dwrite(set, h5_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  H5Dclose(set);
  H5Sclose(space);
  check(status, "write dataset " + name);
}
void write_vec3s(hid_t g, const std::string& name, const Vec3* data, hsize_t rows) {
  write_dataset(g, name, reinterpret_cast<const double*>(data), rows, 3);
}

void write_time_attribute(hid_t g, double time_s) {
  const hid_t space = checked(H5Screate(H5S_SCALAR), "create a scalar dataspace");
  const hid_t attr = H5Acreate2(g, "time_s", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t status = attr >= 0 ? H5Awrite(attr, H5T_NATIVE_DOUBLE, &time_s) : -1;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  check(status, "write attribute time_s");
}

/// One frame's HDF5 file, written as PATH.tmp and renamed by commit(): a reader (ParaView) never
/// sees a half-written file, and a file it holds open is never written to again.
class FrameFile {
 public:
  explicit FrameFile(const std::string& path) : path_(path), tmp_(path + ".tmp") {
    file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) throw std::runtime_error("ParticleOutput: cannot create " + tmp_);
  }
  ~FrameFile() {
    if (file_ >= 0) {
      H5Fclose(file_);
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  FrameFile(const FrameFile&) = delete;
  FrameFile& operator=(const FrameFile&) = delete;
  hid_t id() const { return file_; }
  void commit() {
    const herr_t status = H5Fclose(file_);
    file_ = -1;
    check(status, "close " + tmp_);
    std::filesystem::rename(tmp_, path_);
  }

 private:
  std::string path_, tmp_;
  hid_t file_ = -1;
};

/// Reads an existing frame file's time_s attribute and the first extent of some of its datasets.
class FrameReader {
 public:
  explicit FrameReader(const std::string& path) : path_(path) {
    H5E_auto2_t func = nullptr;
    void* data = nullptr;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    std::error_code ec;
    file_ = std::filesystem::is_regular_file(path, ec) ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    H5Eset_auto2(H5E_DEFAULT, func, data);
    if (file_ < 0) throw std::runtime_error("ParticleOutput: cannot resume: cannot open " + path);
  }
  ~FrameReader() { H5Fclose(file_); }
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;
  double time() const {
    double t = 0;
    const hid_t attr = H5Aopen(file_, "time_s", H5P_DEFAULT);
    const herr_t status = attr >= 0 ? H5Aread(attr, H5T_NATIVE_DOUBLE, &t) : -1;
    if (attr >= 0) H5Aclose(attr);
    if (status < 0) throw std::runtime_error("ParticleOutput: cannot resume: no time_s in " + path_);
    return t;
  }
  long long rows(const char* name) const {
    const hid_t set = H5Dopen2(file_, name, H5P_DEFAULT);
    if (set < 0) throw std::runtime_error(std::string("ParticleOutput: cannot resume: no dataset ") + name + " in " + path_);
    const hid_t space = H5Dget_space(set);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    H5Dclose(set);
    if (rank < 1) throw std::runtime_error(std::string("ParticleOutput: cannot resume: bad dataset ") + name + " in " + path_);
    return static_cast<long long>(dims[0]);
  }

 private:
  std::string path_;
  hid_t file_ = -1;
};

/// "particles_000012.h5"
std::string frame_file(const char* stem, int frame) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%06d.h5", stem, frame);
  return buf;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

/// Writes \p text to \p path through a temporary file and a rename (never a half-written sidecar).
void replace_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    if (!out.flush()) throw std::runtime_error("ParticleOutput: cannot write " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

/// XDMF DataItem for dataset \p h5path of file \p h5file.
std::string data_item(const std::string& dims, const char* number_type, int precision, const std::string& h5file,
                      const std::string& h5path) {
  std::ostringstream s;
  s << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << number_type << "\" Precision=\"" << precision
    << "\" Format=\"HDF\">" << h5file << ":" << h5path << "</DataItem>";
  return s.str();
}

struct XdmfAttribute {
  const char* name;  // dataset name, also the attribute name shown in ParaView
  const char* center;  // "Cell" or "Node"
  const char* type;  // "Scalar" or "Vector"
  const char* number_type;  // "Float" or "Int"
  int precision;
};

std::string attribute(const XdmfAttribute& a, long long n, const std::string& h5file) {
  const std::string dims = std::to_string(n) + (std::string(a.type) == "Vector" ? " 3" : "");
  return std::string("        <Attribute Name=\"") + a.name + "\" AttributeType=\"" + a.type + "\" Center=\"" + a.center +
         "\">\n          " + data_item(dims, a.number_type, a.precision, h5file, std::string("/") + a.name) +
         "\n        </Attribute>\n";
}

const char* xdmf_head =
    "<?xml version=\"1.0\" ?>\n"
    "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf Version=\"2.0\">\n";

std::string collection_head(const std::string& name, const std::string& comment) {
  return std::string(xdmf_head) + "  <!-- " + comment + " -->\n  <Domain>\n    <Grid Name=\"" + name +
         "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
}
const char* collection_tail = "    </Grid>\n  </Domain>\n</Xdmf>\n";

std::string frame_head(int frame, double time) {
  return "      <Grid Name=\"frame_" + std::to_string(frame) + "\" GridType=\"Uniform\">\n        <Time Value=\"" +
         number(time) + "\"/>\n";
}
std::string geometry(long long points, const std::string& h5file, const char* dataset = "/points_m") {
  return "        <Geometry GeometryType=\"XYZ\">\n          " +
         data_item(std::to_string(points) + " 3", "Float", 8, h5file, dataset) + "\n        </Geometry>\n";
}

/// In-place exclusive scan of \p counts; returns the total.
Int64 exclusive_scan(const std::string& label, const DeviceArray<Int64>& counts) {
  Int64 total = 0;
  Kokkos::parallel_scan(
      label, Kokkos::RangePolicy<ExecutionSpace>(0, counts.extent(0)),
      KOKKOS_LAMBDA(const int i, Int64& sum, const bool final) {
        const Int64 c = counts(i);
        if (final) counts(i) = sum;
        sum += c;
      },
      total);
  return total;
}

template <class T>
DeviceArray<T> device_array(const std::string& field, Int64 n) {
  return DeviceArray<T>(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::output_" + field), n);
}
/// The explicit, named copy of one output array to the host.
template <class T>
auto to_host(const DeviceArray<T>& v) {
  return Kokkos::create_mirror_view_and_copy(HostSpace(), v);  // no copy where v is host-accessible
}

}  // namespace

void unit_icosphere(std::vector<Vec3>& vertices, std::vector<int>& triangles) {
  const double t = 0.5 * (1.0 + std::sqrt(5.0));
  vertices = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& v : vertices) v = normalized(v);
  const std::vector<int> ico = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                                11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                                3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  std::map<std::pair<int, int>, int> midpoints;
  auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    auto it = midpoints.find(key);
    if (it != midpoints.end()) return it->second;
    vertices.push_back(normalized(vertices[a] + vertices[b]));
    return midpoints[key] = static_cast<int>(vertices.size()) - 1;
  };
  triangles.clear();
  for (std::size_t f = 0; f < ico.size(); f += 3) {
    const int a = ico[f], b = ico[f + 1], c = ico[f + 2];
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    for (int v : {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca}) triangles.push_back(v);
  }
}

ParticleOutput::ParticleOutput(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (!std::filesystem::is_directory(dir_)) throw std::runtime_error("ParticleOutput: cannot create folder " + dir_);

  std::vector<Vec3> v;
  std::vector<int> t;
  unit_icosphere(v, t);
  if (static_cast<int>(v.size()) != sphere_vertices || static_cast<int>(t.size()) != 3 * sphere_faces)
    throw std::logic_error("ParticleOutput: unexpected icosphere size");
  Kokkos::View<const Vec3*, HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> hv(v.data(), v.size());
  Kokkos::View<const int*, HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> ht(t.data(), t.size());
  sphere_vertices_ = Kokkos::View<Vec3*, MemorySpace>("oredem::output_icosphere_vertices", v.size());
  sphere_triangles_ = Kokkos::View<int*, MemorySpace>("oredem::output_icosphere_triangles", t.size());
  Kokkos::deep_copy(sphere_vertices_, hv);
  Kokkos::deep_copy(sphere_triangles_, ht);
}

void ParticleOutput::write_particles(double time_s, const ParticleStore& particles, const ShapeStore& shapes) {
  Kokkos::Profiling::pushRegion("oredem::ParticleOutput::write_particles");
  const int n = particles.num_slots();
  const DeviceShapeAccessor sh = shapes.device_accessor();
  const auto alive = particles.alive;
  const auto shape = particles.shape;

  // Count: live particles, vertices, faces and Mixed-topology entries of each slot; then scan.
  auto live_begin = device_array<Int64>("live_begin", n), vertex_begin = device_array<Int64>("vertex_begin", n),
       face_begin = device_array<Int64>("face_begin", n), conn_begin = device_array<Int64>("connectivity_begin", n);
  constexpr int ico_v = sphere_vertices, ico_f = sphere_faces;
  Kokkos::parallel_for(
      "oredem::ParticleOutput::count", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int s) {
        Int64 live = 0, nv = 0, nf = 0, nc = 0;
        if (alive(s)) {
          live = 1;
          const int k = shape(s);
          if (sh.kind(k) == ShapeKind::sphere) {
            nv = ico_v;
            nf = ico_f;
            nc = 5 * ico_f;
          } else {
            const ConvexShapeView v = sh.view(k);
            nv = v.num_vertices;
            nf = v.num_faces;
            nc = 2 * nf + v.face_vertex_offsets[v.num_faces];
          }
        }
        live_begin(s) = live;
        vertex_begin(s) = nv;
        face_begin(s) = nf;
        conn_begin(s) = nc;
      });
  const Int64 num_live = exclusive_scan("oredem::ParticleOutput::scan_live", live_begin);
  const Int64 num_points = exclusive_scan("oredem::ParticleOutput::scan_vertices", vertex_begin);
  const Int64 num_faces = exclusive_scan("oredem::ParticleOutput::scan_faces", face_begin);
  const Int64 num_conn = exclusive_scan("oredem::ParticleOutput::scan_connectivity", conn_begin);

  // Fill: world vertices, connectivity, face and particle data.
  auto points = device_array<Vec3>("points_m", num_points), point_velocity = device_array<Vec3>("point_velocity", num_points);
  auto topology = device_array<Int64>("topology", num_conn);
  auto face_id = device_array<Int64>("face_particle_id", num_faces), face_origin = device_array<Int64>("face_origin_id", num_faces);
  auto face_material = device_array<int>("face_material", num_faces);
  auto face_size = device_array<double>("face_size", num_faces), face_speed = device_array<double>("face_speed", num_faces);
  auto p_position = device_array<Vec3>("particle_position", num_live), p_velocity = device_array<Vec3>("particle_velocity", num_live),
       p_omega = device_array<Vec3>("particle_angular_velocity", num_live);
  auto p_id = device_array<Int64>("particle_id", num_live), p_origin = device_array<Int64>("particle_origin_id", num_live);
  auto p_material = device_array<int>("particle_material", num_live);
  auto p_size = device_array<double>("particle_size", num_live), p_speed = device_array<double>("particle_speed", num_live);
  const auto position = particles.position, velocity = particles.velocity, omega = particles.angular_velocity;
  const auto orientation = particles.orientation;
  const auto id = particles.id, origin = particles.origin;
  const auto material = particles.material;
  const auto size = particles.size;
  const auto ico_vertices = sphere_vertices_;
  const auto ico_triangles = sphere_triangles_;
  Kokkos::parallel_for(
      "oredem::ParticleOutput::fill", Kokkos::RangePolicy<ExecutionSpace>(0, n), KOKKOS_LAMBDA(const int s) {
        if (!alive(s)) return;
        const Int64 p = live_begin(s), v0 = vertex_begin(s), f0 = face_begin(s);
        Int64 c = conn_begin(s);
        const Vec3 x = position(s), u = velocity(s), w = omega(s);
        const Quat q = orientation(s);
        const double speed = norm(u);
        const int k = shape(s);
        const bool sphere = sh.kind(k) == ShapeKind::sphere;
        const ConvexShapeView v = sh.view(k);
        const int nv = sphere ? ico_v : v.num_vertices, nf = sphere ? ico_f : v.num_faces;
        for (int i = 0; i < nv; ++i) {
          const Vec3 r = rotate(q, sphere ? v.radius * ico_vertices(i) : v.vertices[i]);
          points(v0 + i) = x + r;
          point_velocity(v0 + i) = u + cross(w, r);
        }
        for (int f = 0; f < nf; ++f) {
          const int begin = sphere ? 3 * f : v.face_vertex_offsets[f];
          const int end = sphere ? 3 * f + 3 : v.face_vertex_offsets[f + 1];
          topology(c++) = xdmf_polygon;
          topology(c++) = end - begin;
          for (int j = begin; j < end; ++j) topology(c++) = v0 + (sphere ? ico_triangles(j) : v.face_vertices[j]);
          face_id(f0 + f) = id(s);
          face_origin(f0 + f) = origin(s);
          face_material(f0 + f) = material(s);
          face_size(f0 + f) = size(s);
          face_speed(f0 + f) = speed;
        }
        p_position(p) = x;
        p_velocity(p) = u;
        p_omega(p) = w;
        p_id(p) = id(s);
        p_origin(p) = origin(s);
        p_material(p) = material(s);
        p_size(p) = size(s);
        p_speed(p) = speed;
      });

  // One named copy per array to the host, then the frame's HDF5 file.
  {
    FrameFile g(dir_ + "/" + frame_file("particles", num_particle_frames()));
    write_time_attribute(g.id(), time_s);
    write_vec3s(g.id(), "points_m", to_host(points).data(), num_points);
    write_dataset(g.id(), "topology", to_host(topology).data(), num_conn);
    write_dataset(g.id(), "face_particle_id", to_host(face_id).data(), num_faces);
    write_dataset(g.id(), "face_origin_id", to_host(face_origin).data(), num_faces);
    write_dataset(g.id(), "face_material", to_host(face_material).data(), num_faces);
    write_dataset(g.id(), "face_size_m", to_host(face_size).data(), num_faces);
    write_dataset(g.id(), "face_speed_m_per_s", to_host(face_speed).data(), num_faces);
    write_vec3s(g.id(), "point_velocity_m_per_s", to_host(point_velocity).data(), num_points);
    write_vec3s(g.id(), "particle_position_m", to_host(p_position).data(), num_live);
    write_vec3s(g.id(), "particle_velocity_m_per_s", to_host(p_velocity).data(), num_live);
    write_vec3s(g.id(), "particle_angular_velocity_rad_per_s", to_host(p_omega).data(), num_live);
    write_dataset(g.id(), "particle_id", to_host(p_id).data(), num_live);
    write_dataset(g.id(), "particle_origin_id", to_host(p_origin).data(), num_live);
    write_dataset(g.id(), "particle_material", to_host(p_material).data(), num_live);
    write_dataset(g.id(), "particle_size_m", to_host(p_size).data(), num_live);
    write_dataset(g.id(), "particle_speed_m_per_s", to_host(p_speed).data(), num_live);
    g.commit();
  }
  particle_frames_.push_back({time_s, num_points, num_faces, num_conn, num_live});
  write_particle_xdmf();
  write_centre_xdmf();
  Kokkos::Profiling::popRegion();
}

void ParticleOutput::resume(int particle_frames, int wall_frames) {
  if (!particle_frames_.empty() || !wall_frames_.empty())
    throw std::logic_error("ParticleOutput::resume: frames were already written");
  std::vector<ParticleFrame> particles;
  std::vector<WallFrame> walls;
  for (int i = 0; i < particle_frames; ++i) {
    const FrameReader f(dir_ + "/" + frame_file("particles", i));
    particles.push_back({f.time(), f.rows("points_m"), f.rows("face_particle_id"), f.rows("topology"),
                         f.rows("particle_position_m")});
  }
  for (int i = 0; i < wall_frames; ++i) {
    const FrameReader f(dir_ + "/" + frame_file("walls", i));
    walls.push_back({f.time(), f.rows("topology")});
  }
  particle_frames_ = particles;
  wall_frames_ = walls;
}

void ParticleOutput::write_walls(double time_s, const std::vector<Triangle>& triangles, const std::vector<int>& wall_ids) {
  write_walls(time_s, HostTriangles(triangles.data(), triangles.size()), wall_ids);
}

void ParticleOutput::write_walls(double time_s, const HostTriangles& triangles, const std::vector<int>& wall_ids) {
  const std::size_t n = triangles.extent(0);
  if (wall_ids.size() != n)
    throw std::invalid_argument("ParticleOutput::write_walls: " + std::to_string(n) + " triangles but " +
                                std::to_string(wall_ids.size()) + " wall ids");
  std::vector<Vec3> points(3 * n), normals(n);
  std::vector<Int64> topology(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    points[3 * t] = triangles(t).a;
    points[3 * t + 1] = triangles(t).b;
    points[3 * t + 2] = triangles(t).c;
    normals[t] = triangles(t).normal;
    for (int j = 0; j < 3; ++j) topology[3 * t + j] = static_cast<Int64>(3 * t + j);
  }
  {
    FrameFile g(dir_ + "/" + frame_file("walls", num_wall_frames()));
    write_time_attribute(g.id(), time_s);
    write_vec3s(g.id(), "points_m", points.data(), 3 * n);
    write_dataset(g.id(), "topology", topology.data(), n, 3);
    write_dataset(g.id(), "wall_id", wall_ids.data(), n);
    write_vec3s(g.id(), "normal", normals.data(), n);
    g.commit();
  }
  wall_frames_.push_back({time_s, static_cast<long long>(n)});
  write_wall_xdmf();
}

void ParticleOutput::write_particle_xdmf() const {
  static const XdmfAttribute cell[] = {{"face_particle_id", "Cell", "Scalar", "Int", 8},
                                       {"face_origin_id", "Cell", "Scalar", "Int", 8},
                                       {"face_material", "Cell", "Scalar", "Int", 4},
                                       {"face_size_m", "Cell", "Scalar", "Float", 8},
                                       {"face_speed_m_per_s", "Cell", "Scalar", "Float", 8}};
  static const XdmfAttribute node = {"point_velocity_m_per_s", "Node", "Vector", "Float", 8};
  std::string x = collection_head("particles",
                                  "oredem particles: convex polyhedra in world coordinates, one polygon cell per face. "
                                  "SI units: each attribute name ends with its unit (m, m/s); ids and material are "
                                  "numbers. Data in particles_NNNNNN.h5, one file per frame.");
  for (int i = 0; i < num_particle_frames(); ++i) {
    const ParticleFrame& f = particle_frames_[i];
    const std::string file = frame_file("particles", i);
    x += frame_head(i, f.time);
    x += "        <Topology TopologyType=\"Mixed\" NumberOfElements=\"" + std::to_string(f.faces) + "\">\n          " +
         data_item(std::to_string(f.connectivity), "Int", 8, file, "/topology") + "\n        </Topology>\n";
    x += geometry(f.points, file);
    for (const XdmfAttribute& a : cell) x += attribute(a, f.faces, file);
    x += attribute(node, f.points, file);
    x += "      </Grid>\n";
  }
  replace_file(dir_ + "/particles.xmf", x + collection_tail);
}

void ParticleOutput::write_centre_xdmf() const {
  static const XdmfAttribute node[] = {{"particle_id", "Node", "Scalar", "Int", 8},
                                       {"particle_origin_id", "Node", "Scalar", "Int", 8},
                                       {"particle_material", "Node", "Scalar", "Int", 4},
                                       {"particle_size_m", "Node", "Scalar", "Float", 8},
                                       {"particle_speed_m_per_s", "Node", "Scalar", "Float", 8},
                                       {"particle_velocity_m_per_s", "Node", "Vector", "Float", 8},
                                       {"particle_angular_velocity_rad_per_s", "Node", "Vector", "Float", 8}};
  std::string x = collection_head("centres",
                                  "oredem particle centres (one vertex per live particle). SI units: each attribute "
                                  "name ends with its unit (m, m/s, rad/s, world frame). Data in particles_NNNNNN.h5.");
  for (int i = 0; i < num_particle_frames(); ++i) {
    const ParticleFrame& f = particle_frames_[i];
    const std::string file = frame_file("particles", i);
    x += frame_head(i, f.time);
    x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(f.particles) +
         "\" NodesPerElement=\"1\"/>\n";
    x += geometry(f.particles, file, "/particle_position_m");
    for (const XdmfAttribute& a : node) x += attribute(a, f.particles, file);
    x += "      </Grid>\n";
  }
  replace_file(dir_ + "/centres.xmf", x + collection_tail);
}

void ParticleOutput::write_wall_xdmf() const {
  static const XdmfAttribute cell[] = {{"wall_id", "Cell", "Scalar", "Int", 4}, {"normal", "Cell", "Vector", "Float", 8}};
  std::string x = collection_head("walls",
                                  "oredem walls: triangles in world coordinates (m), wall_id per triangle, unit "
                                  "normals. Data in walls_NNNNNN.h5, one file per frame.");
  for (int i = 0; i < num_wall_frames(); ++i) {
    const WallFrame& f = wall_frames_[i];
    const std::string file = frame_file("walls", i);
    x += frame_head(i, f.time);
    x += "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"" + std::to_string(f.triangles) + "\">\n          " +
         data_item(std::to_string(f.triangles) + " 3", "Int", 8, file, "/topology") + "\n        </Topology>\n";
    x += geometry(3 * f.triangles, file);
    for (const XdmfAttribute& a : cell) x += attribute(a, f.triangles, file);
    x += "      </Grid>\n";
  }
  replace_file(dir_ + "/walls.xmf", x + collection_tail);
}

}  // namespace oredem

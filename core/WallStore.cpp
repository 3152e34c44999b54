#include "core/WallStore.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/DeviceCopy.hpp"

namespace oredem {

namespace {

using Policy = Kokkos::RangePolicy<ExecutionSpace>;

}  // namespace

int WallStore::add(Wall wall) {
  const std::string who = "wall '" + wall.name + "': ";
  if (wall.name.empty()) throw std::invalid_argument("WallStore::add: a wall needs a name");
  if (find(wall.name) >= 0) throw std::invalid_argument(who + "a wall of that name exists already");
  if (wall.mesh.num_triangles() == 0) throw std::invalid_argument(who + "the mesh has no triangles");
  const std::string problem = wall.mesh.check();
  if (!problem.empty()) throw std::invalid_argument(who + "invalid mesh: " + problem);
  if (!(wall.off_time > wall.on_time)) throw std::invalid_argument(who + "off_time must be after on_time");
  if (wall.material < 0) throw std::invalid_argument(who + "negative material index");
  if (uploaded_) {
    // Keep the free-spin states the device has advanced (explicit copy back).
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), motions_);
    for (int w = 0; w < num_walls(); ++w)
      if (walls_[w].motion.has_free_spin()) walls_[w].motion.set_spin_state(host(w).spin_state());
  }
  triangle_begin_.push_back(triangle_begin_.back() + wall.mesh.num_triangles());
  vertex_begin_.push_back(vertex_begin_.back() + wall.mesh.num_vertices());
  walls_.push_back(std::move(wall));
  uploaded_ = false;
  return num_walls() - 1;
}

int WallStore::find(const std::string& name) const {
  for (int w = 0; w < num_walls(); ++w)
    if (walls_[w].name == name) return w;
  return -1;
}

void WallStore::upload() {
  Kokkos::Profiling::pushRegion("oredem::walls::upload");
  const int nw = num_walls(), nt = num_triangles();
  std::vector<Vec3> vertices, normals;
  std::vector<int> tri_vertices, tri_wall, material;
  std::vector<double> on, off;
  std::vector<WallMotion> motions;
  vertices.reserve(vertex_begin_.back());
  normals.reserve(nt);
  tri_vertices.reserve(3 * std::size_t(nt));
  tri_wall.reserve(nt);
  for (int w = 0; w < nw; ++w) {
    const Wall& wall = walls_[w];
    const int vb = vertex_begin_[w];
    vertices.insert(vertices.end(), wall.mesh.vertices.begin(), wall.mesh.vertices.end());
    normals.insert(normals.end(), wall.mesh.normals.begin(), wall.mesh.normals.end());
    for (const auto& f : wall.mesh.triangles) {
      for (int k : f) tri_vertices.push_back(vb + k);
      tri_wall.push_back(w);
    }
    material.push_back(wall.material);
    on.push_back(wall.on_time);
    off.push_back(wall.off_time);
    motions.push_back(wall.motion);
  }
  body_vertices_ = to_device("oredem::wall_body_vertices", vertices);
  body_normals_ = to_device("oredem::wall_body_normals", normals);
  triangle_vertices_ = to_device("oredem::wall_triangle_vertices", tri_vertices);
  triangle_wall_ = to_device("oredem::wall_triangle_wall", tri_wall);
  vertex_begin_device_ = to_device("oredem::wall_vertex_begin", vertex_begin_);
  material_ = to_device("oredem::wall_material", material);
  on_time_ = to_device("oredem::wall_on_time", on);
  off_time_ = to_device("oredem::wall_off_time", off);
  motions_ = to_device("oredem::wall_motion", motions);
  state_ = Kokkos::View<WallState*, MemorySpace>("oredem::wall_state", nw);
  mark_ = Kokkos::View<Pose*, MemorySpace>("oredem::wall_displacement_mark", nw);
  triangles_ = TriangleView(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::wall_triangles"), nt);
  uploaded_ = true;
  mark_pending_ = true;
  Kokkos::Profiling::popRegion();
}

void WallStore::compute_states(double t) {
  const auto motions = motions_;
  const auto state = state_;
  const auto on = on_time_, off = off_time_;
  Kokkos::parallel_for(
      "oredem::walls::kinematics", Policy(0, num_walls()), KOKKOS_LAMBDA(const int w) {
        const WallMotion& m = motions(w);
        WallState s;
        s.kinematics = m.kinematics(t);
        m.spin_axis(t, s.spin_point, s.spin_direction);
        s.active = ActiveWindow{on(w), off(w)}.active(t) ? 1 : 0;
        state(w) = s;
      });
}

void WallStore::move_triangles() {
  const auto state = state_;
  const auto vertices = body_vertices_;
  const auto normals = body_normals_;
  const auto tri_vertices = triangle_vertices_;
  const auto tri_wall = triangle_wall_;
  const auto triangles = triangles_;
  Kokkos::parallel_for(
      "oredem::walls::move_triangles", Policy(0, num_triangles()), KOKKOS_LAMBDA(const int i) {
        const Pose p = state(tri_wall(i)).kinematics.pose;
        Triangle tr;
        tr.a = p.apply(vertices(tri_vertices(3 * i)));
        tr.b = p.apply(vertices(tri_vertices(3 * i + 1)));
        tr.c = p.apply(vertices(tri_vertices(3 * i + 2)));
        tr.normal = rotate(p.rotation, normals(i));
        triangles(i) = tr;
      });
}

void WallStore::update(double t) {
  Kokkos::Profiling::pushRegion("oredem::walls::update");
  if (!uploaded_) upload();
  compute_states(t);
  move_triangles();
  time_ = t;
  Kokkos::Profiling::popRegion();
  if (mark_pending_) mark_displacement_reference();
}

void WallStore::advance_free_spin(int w, double torque_about_axis, double dt) {
  if (w < 0 || w >= num_walls()) throw std::out_of_range("WallStore::advance_free_spin: no wall " + std::to_string(w));
  if (!uploaded_) upload();
  const auto motions = motions_;
  Kokkos::parallel_for(
      "oredem::walls::advance_free_spin", Policy(w, w + 1),
      KOKKOS_LAMBDA(const int i) { motions(i).advance_free_spin(torque_about_axis, dt); });
}

void WallStore::advance_free_spin(Kokkos::View<const double*, MemorySpace> torque_per_wall, double dt) {
  if (static_cast<int>(torque_per_wall.extent(0)) != num_walls())
    throw std::invalid_argument("WallStore::advance_free_spin: need one torque per wall");
  if (!uploaded_) upload();
  const auto motions = motions_;
  Kokkos::parallel_for(
      "oredem::walls::advance_free_spin_all", Policy(0, num_walls()),
      KOKKOS_LAMBDA(const int i) { motions(i).advance_free_spin(torque_per_wall(i), dt); });
}

FreeSpin WallStore::spin_state(int w) const {
  if (w < 0 || w >= num_walls()) throw std::out_of_range("WallStore::spin_state: no wall " + std::to_string(w));
  if (!uploaded_) return walls_[w].motion.spin_state();
  WallMotion m;
  Kokkos::deep_copy(Kokkos::View<WallMotion, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(&m),
                    Kokkos::subview(motions_, w));
  return m.spin_state();
}

void WallStore::set_spin_state(int w, const FreeSpin& spin) {
  if (w < 0 || w >= num_walls()) throw std::out_of_range("WallStore::set_spin_state: no wall " + std::to_string(w));
  if (!walls_[w].motion.has_free_spin())
    throw std::invalid_argument("WallStore::set_spin_state: wall '" + walls_[w].name + "' has no free spin");
  if (!uploaded_) {
    walls_[w].motion.set_spin_state(spin);
    return;
  }
  WallMotion m;
  const Kokkos::View<WallMotion, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>> host(&m);
  Kokkos::deep_copy(host, Kokkos::subview(motions_, w));
  m.set_spin_state(spin);
  Kokkos::deep_copy(Kokkos::subview(motions_, w), host);
}

void WallStore::mark_displacement_reference() {
  if (!uploaded_) return;
  const auto state = state_;
  const auto mark = mark_;
  Kokkos::parallel_for(
      "oredem::walls::mark_displacement", Policy(0, num_walls()),
      KOKKOS_LAMBDA(const int w) { mark(w) = state(w).kinematics.pose; });
  mark_pending_ = false;
}

std::vector<double> WallStore::displacement_since_mark() const {
  const int nw = num_walls();
  if (!uploaded_ || nw == 0) return std::vector<double>(nw, 0.0);
  using TeamPolicy = Kokkos::TeamPolicy<ExecutionSpace>;
  const auto state = state_;
  const auto mark = mark_;
  const auto vertices = body_vertices_;
  const auto begin = vertex_begin_device_;
  Kokkos::View<double*, MemorySpace> out(Kokkos::view_alloc(Kokkos::WithoutInitializing, "oredem::wall_displacement"), nw);
  Kokkos::parallel_for(
      "oredem::walls::displacement_since_mark", TeamPolicy(nw, Kokkos::AUTO),
      KOKKOS_LAMBDA(const TeamPolicy::member_type& team) {
        const int w = team.league_rank();
        const Pose now = state(w).kinematics.pose, then = mark(w);
        double m2 = 0;
        Kokkos::parallel_reduce(
            Kokkos::TeamThreadRange(team, begin(w), begin(w + 1)),
            [&](const int v, double& m) {
              const Vec3 b = vertices(v);
              m = math::max(m, norm2(now.apply(b) - then.apply(b)));
            },
            Kokkos::Max<double>(m2));
        Kokkos::single(Kokkos::PerTeam(team), [&]() { out(w) = math::sqrt(m2); });
      });
  auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), out);
  return std::vector<double>(host.data(), host.data() + nw);
}

double WallStore::max_displacement_since_mark() const {
  double m = 0;
  for (double d : displacement_since_mark()) m = std::max(m, d);
  return m;
}

std::vector<Triangle> WallStore::triangles_to_host() const {
  std::vector<Triangle> v(num_triangles());
  if (!uploaded_ || v.empty()) return v;
  Kokkos::deep_copy(Kokkos::View<Triangle*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(v.data(), v.size()),
                    triangles_);
  return v;
}

std::vector<WallState> WallStore::states_to_host() const {
  std::vector<WallState> v(num_walls());
  if (!uploaded_ || v.empty()) return v;
  Kokkos::deep_copy(Kokkos::View<WallState*, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>(v.data(), v.size()),
                    state_);
  return v;
}

}  // namespace oredem

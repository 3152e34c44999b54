// Feed and discharge of a run: adding inlets, outlets, sensors and the domain, the shape entries
// inlets scale their particles to, and the mass ledger. The stages that run them are
// engine/stages/Sources.cpp and engine/stages/Sinks.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/DeviceCopy.hpp"
#include "core/Units.hpp"
#include "core/ShapeGenerators.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

double MassBalance::total(const std::vector<double>& v) {
  // Long double, in material order: the balance is checked to 1e-12 of masses summed over
  // thousands of particles.
  long double s = 0;
  for (double x : v) s += x;
  return static_cast<double>(s);
}

double MassBalance::residual(int m) const {
  auto pick = [m, this](const std::vector<double>& v) -> long double {
    if (m >= 0) return m < static_cast<int>(v.size()) ? v[m] : 0.0;
    return total(v);
  };
  const long double in = pick(initial) + pick(fed);
  const long double out = pick(in_dem) + pick(fines) + pick(discharged) + pick(lost);
  return in > 0 ? static_cast<double>((in - out) / in) : static_cast<double>(out);
}

FeedUnitShape unit_shape(const FeedPrototype& prototype) {
  FeedUnitShape u;
  if (prototype.sphere) {
    u.volume = M_PI / 6;
    u.bounding_radius = 0.5;
    u.inertia = (u.volume * 0.1) * Vec3{1, 1, 1};  // (2/5) m r^2 at r = 1/2
  } else {
    u.body = prototype.polyhedron;
    scale_to_sieve_size(u.body, 1.0);
    u.frame = to_principal_frame(u.body);
    u.volume = u.frame.volume;
    u.inertia = u.frame.principal_moments;
    u.bounding_radius = u.body.bounding_radius();
  }
  return u;
}

double volume_per_size3(const FeedPrototype& prototype) { return unit_shape(prototype).volume; }

int Simulation::add_inlet(Inlet inlet) {
  if (lists_built_) throw std::logic_error("add_inlet: add inlets before prepare()");
  const std::string who = "inlet '" + inlet.name + "': ";
  const int nm = static_cast<int>(library_.materials.size());
  for (const BlendComponent& b : inlet.composition.blend())
    if (b.material < 0 || b.material >= nm)
      throw std::invalid_argument(who + "no material with index " + std::to_string(b.material));
  const InletSchedule& sch = inlet.schedule;
  if (!(sch.rate > 0) || !std::isfinite(sch.rate)) throw std::invalid_argument(who + "the rate must be positive");
  if (!(sch.stop_time > sch.start_time)) throw std::invalid_argument(who + "stop_time must be after start_time");
  if (!(sch.total > 0)) throw std::invalid_argument(who + "the total must be positive");
  if (!(sch.interval >= 0)) throw std::invalid_argument(who + "the insertion interval must not be negative");

  InletState st{inlet, FeedStream(inlet.composition, inlet.seed), std::mt19937_64(inlet.seed ^ 0xA0761D6478BD642FULL),
                 InletProgress{}, {}, 0.0, {}};
  st.progress.next_time = sch.start_time;
  for (const FeedPrototype& proto : inlet.prototypes) st.units.push_back(unit_shape(proto));
  // The composition draws materials by volume_per_size3; a value that is not the prototype's
  // would feed the blend's materials in the wrong proportions.
  for (const FeedShape& f : inlet.composition.shapes()) {
    if (f.shape < 0 || f.shape >= static_cast<int>(inlet.prototypes.size()))
      throw std::invalid_argument(who + "shape '" + f.name + "' has no prototype");
    const double k = st.units[f.shape].volume;
    if (!(std::fabs(f.volume_per_size3 - k) <= 1e-9 * k))
      throw std::invalid_argument(who + "shape '" + f.name + "': volume_per_size3 " + std::to_string(f.volume_per_size3) +
                                  " is not its prototype's " + std::to_string(k) + " (use volume_per_size3(prototype))");
  }
  const double largest = inlet.composition.sizes().max_size() * (1 + kFeedSizeStep);
  for (const FeedShape& f : inlet.composition.shapes())
    if (f.fraction > 0) st.largest_radius = std::max(st.largest_radius, st.units[f.shape].bounding_radius * largest);
  if (!inlet.geometry.fits(st.largest_radius))
    throw std::invalid_argument(who + "its largest particles (bounding diameter " +
                                format_quantity(2 * st.largest_radius, Quantity::length, 4) + ") do not fit its " +
                                (inlet.geometry.kind == InletArea::box ? "box" : "area"));
  inlets_.push_back(std::move(st));
  return static_cast<int>(inlets_.size()) - 1;
}

int Simulation::add_outlet(const std::string& name, const OutletGeometry& geometry) {
  if (lists_built_) throw std::logic_error("add_outlet: add outlets before prepare()");
  outlet_names_.push_back(name);
  outlets_host_.push_back(geometry);
  return static_cast<int>(outlets_host_.size()) - 1;
}

int Simulation::add_sensor(const std::string& name, const SensorGeometry& geometry) {
  if (lists_built_) throw std::logic_error("add_sensor: add sensors before prepare()");
  if (sensors_host_.size() >= static_cast<std::size_t>(kMaxSensors))
    throw std::invalid_argument("sensor '" + name + "': at most " + std::to_string(kMaxSensors) + " sensors");
  sensor_names_.push_back(name);
  sensors_host_.push_back(geometry);
  return static_cast<int>(sensors_host_.size()) - 1;
}

void Simulation::set_domain(const DomainBox& box) {
  has_domain_ = true;
  domain_ = box;
}

double Simulation::inlet_deficit(int k) const {
  const InletState& st = inlets_[k];
  if (st.progress.last_time < 0) return 0;
  const double target = st.spec.schedule.target(st.progress.last_time);
  return target - (st.spec.schedule.by_count ? static_cast<double>(st.progress.fed_count) : st.progress.fed_mass);
}

int Simulation::inlet_shape(int k, int prototype, long long bin) {
  InletState& st = inlets_[k];
  const auto key = std::make_pair(prototype, bin);
  const auto it = st.shapes.find(key);
  if (it != st.shapes.end()) return it->second;
  const double size = feed_bin_size(st.spec.composition.sizes().min_size(), bin);
  const FeedUnitShape& u = st.units[prototype];
  int id;
  if (st.spec.prototypes[prototype].sphere) {
    id = shapes_.add_sphere(0.5 * size);
  } else {
    ConvexPolyhedron body = u.body;
    body.scale(size);
    PrincipalFrameChange frame = u.frame;
    frame.centroid = size * frame.centroid;
    const double s3 = size * size * size;
    frame.volume = u.volume * s3;
    frame.principal_moments = (s3 * size * size) * u.inertia;
    id = shapes_.add_in_body_frame(body, frame.volume, frame.principal_moments, size, frame);
  }
  st.shapes[key] = id;
  return id;
}

double feed_bin_size(double smallest, long long bin) {
  return smallest * std::exp(static_cast<double>(bin) * std::log1p(kFeedSizeStep));
}

long long feed_size_bin(double smallest, double size) {
  return std::llround(std::log(size / smallest) / std::log1p(kFeedSizeStep));
}

void Simulation::add_inlet_lightest(std::map<std::pair<int, double>, double>& lightest, std::set<int>& materials) const {
  for (const InletState& st : inlets_) {
    const FeedComposition& c = st.spec.composition;
    const double size = feed_bin_size(c.sizes().min_size(), 0);
    for (const BlendComponent& b : c.blend()) {
      if (!(b.mass_fraction > 0)) continue;
      materials.insert(b.material);
      for (const FeedShape& f : c.shapes()) {
        if (!(f.fraction > 0)) continue;
        const double m = b.density * st.units[f.shape].volume * size * size * size;
        const auto key = std::make_pair(b.material, size);
        const auto it = lightest.find(key);
        if (it == lightest.end() || m < it->second) lightest[key] = m;
      }
    }
  }
}

double Simulation::inlet_smallest_size() const {
  double s = std::numeric_limits<double>::infinity();
  for (const InletState& st : inlets_) s = std::min(s, feed_bin_size(st.spec.composition.sizes().min_size(), 0));
  return s;
}

MassBalance Simulation::mass_balance() const {
  const int nm = static_cast<int>(library_.materials.size());
  MassBalance b;
  b.initial = initial_mass_set_ ? initial_mass_ : std::vector<double>(nm, 0.0);
  b.fed = fed_mass_;
  b.discharged = discharged_mass_;
  b.lost = lost_mass_;
  for (auto* v : {&b.initial, &b.fed, &b.discharged, &b.lost}) v->resize(nm, 0.0);
  std::vector<long double> in_dem(nm, 0), fines(nm, 0);
  const int n = particles_.num_slots();
  if (n > 0) {
    const auto r = Kokkos::pair<int, int>(0, n);
    auto mass = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(particles_.mass, r));
    auto material = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(particles_.material, r));
    auto alive = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(particles_.alive, r));
    for (int s = 0; s < n; ++s)
      if (alive(s)) in_dem[material(s)] += mass(s);
  }
  for (const FinesRecord& f : fines_) fines[f.material] += f.mass;
  b.in_dem.assign(in_dem.begin(), in_dem.end());
  b.fines.assign(fines.begin(), fines.end());
  return b;
}

void Simulation::prepare_feed() {
  outlets_ = to_device("oredem::outlets", outlets_host_);
  sensors_ = to_device("oredem::sensors", sensors_host_);
  const Vec3 g = settings_.gravity;
  for (InletState& st : inlets_) {
    if (st.spec.schedule.interval > 0) {
      st.progress.interval = st.spec.schedule.interval;
      continue;
    }
    // The time for a placed particle to clear its diameter (engine/stages/Sources.cpp).
    const double d = 2 * st.largest_radius;
    const bool area = st.spec.geometry.kind != InletArea::box;
    const Vec3 along = area ? st.spec.geometry.normal : (norm2(g) > 0 ? normalized(g) : Vec3{0, 0, -1});
    const double vn = dot(st.spec.velocity, along), gn = dot(g, along);
    double t = std::numeric_limits<double>::infinity();
    if (vn > 0) t = d / vn;
    if (gn > 0) t = std::min(t, std::sqrt(2 * d / gn));
    if (!std::isfinite(t)) t = 100 * dt_;
    st.progress.interval = std::max(t, dt_);
  }
}

void Simulation::set_initial_mass() {
  const MassBalance b = mass_balance();
  initial_mass_ = b.in_dem;
  for (std::size_t m = 0; m < initial_mass_.size(); ++m) initial_mass_[m] += b.fines[m];
  initial_mass_set_ = true;
}

}  // namespace oredem

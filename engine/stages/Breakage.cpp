// Stage `breakage`, the host side of breakage in the step (ARCHITECTURE.md): on a step where particles
// broke, their state is gathered on the device and copied to the host in one transfer, each is
// cut by breakage::cut_parent (Laguerre cells of the parent, CGAL inside oredem_fragmenter), the
// fragments become new shapes and particles inserted in one batch, cells below the minimum global
// size become tracked fines, and the fragments are patched into the lists (or the lists rebuilt).
#include <chrono>
#include <exception>
#include <cmath>
#include <stdexcept>

#include "breakage/BreakageModels.hpp"
#include "breakage/CutParent.hpp"
#include "breakage/FractureEnergy.hpp"
#include "breakage/TavaresModel.hpp"
#include "core/MassProperties.hpp"
#include "engine/Simulation.hpp"

namespace oredem {

namespace {

using Policy = Kokkos::RangePolicy<ExecutionSpace>;

/// What the host needs of a broken particle.
struct BrokenParent {
  Vec3 x, v, w;
  Quat q;
  double mass, size, strain_energy;
  double state;  ///< its model's state as it broke (fracture_energy slot; Ab-t10: E_cum', for the t10)
  int slot, shape, material, group;
  std::int64_t id, origin;
};

/// Seed of the cut of particle \p id: the run's breakage seed and the id mixed (splitmix64), so a
/// parent's fragments do not depend on what else broke on the same step.
std::uint64_t cut_seed(std::uint64_t seed, std::int64_t id) {
  std::uint64_t z = seed ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(id) + 1));
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Starts a fresh contact of \p pairs at \p lambda K_c s: its normal force and the pair's force
/// (along the contact normal) move from the history's value to it.
KOKKOS_INLINE_FUNCTION void start_loaded(const PairArrays& pairs, int pair, double lambda, double kc) {
  ContactHistory h = pairs.history(pair);
  const double fn = lambda * kc * h.overlap;
  pairs.force(pair) = pairs.force(pair) + (fn - h.normal_force) * h.normal;
  h.normal_force = fn;
  pairs.history(pair) = h;
}

template <class V, class T>
void set_value(const V& view, int slot, T value) {
  Kokkos::deep_copy(Kokkos::subview(view, slot), value);
}

}  // namespace

FinesRecord fines_leaving(double volume, const Vec3& centroid, const std::array<double, 9>& unit_inertia, double rho,
                          const Vec3& x, const Vec3& v, const Vec3& w, const Quat& q, const Vec3& gravity) {
  FinesRecord f;
  f.mass = rho * volume;
  const Vec3 r = rotate(q, centroid);
  f.velocity = v + cross(w, r);
  // Its spin about its own centroid: the cell's inertia (parent's body frame) at the parent's
  // angular velocity.
  const Vec3 wb = rotate_inverse(q, w);
  const double wv[3] = {wb.x, wb.y, wb.z};
  double quadratic = 0;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) quadratic += wv[row] * unit_inertia[3 * row + col] * wv[col];
  const double spin = 0.5 * rho * quadratic;
  f.kinetic_energy = 0.5 * f.mass * norm2(f.velocity) + spin;
  f.potential_energy = -f.mass * dot(gravity, x + r);
  return f;
}

double Simulation::fines_energy() const {
  double e = 0;
  for (const FinesRecord& f : fines_) e += f.kinetic_energy + f.potential_energy;
  return e;
}

double Simulation::fines_mass() const {
  double m = 0;
  for (const FinesRecord& f : fines_) m += f.mass;
  return m;
}

void Simulation::mark_fresh(const std::vector<int>& slots) {
  const int n = particles_.num_slots();
  if (static_cast<int>(fresh_.extent(0)) < n) {
    if (fresh_.data() == nullptr)
      fresh_ = Kokkos::View<int*, MemorySpace>("oredem::fresh_fragment", particles_.capacity());
    else
      Kokkos::resize(fresh_, particles_.capacity());
  }
  if (slots.empty()) return;
  const auto d = to_device("oredem::fresh_slots", slots);
  fresh_slots_.insert(fresh_slots_.end(), slots.begin(), slots.end());
  auto fresh = fresh_;
  Kokkos::parallel_for(
      "oredem::mark_fresh_fragments", Policy(0, static_cast<int>(slots.size())),
      KOKKOS_LAMBDA(const int k) { fresh(d(k)) = 1; });
  fresh_pending_ = true;
}

void Simulation::set_handover(const std::vector<int>& slots, const std::vector<int>& parent) {
  if (static_cast<int>(handover_parent_.extent(0)) < particles_.capacity()) {
    handover_parent_ = Kokkos::View<int*, MemorySpace>("oredem::handover_parent", particles_.capacity());
    Kokkos::deep_copy(handover_parent_, -1);
  }
  Kokkos::View<int*, HostSpace> hs("oredem::handover_slots_host", slots.size()), hp("oredem::handover_parent_host", slots.size());
  for (std::size_t k = 0; k < slots.size(); ++k) {
    hs(k) = slots[k];
    hp(k) = parent[k];
  }
  auto ds = Kokkos::create_mirror_view_and_copy(MemorySpace(), hs);
  auto dp = Kokkos::create_mirror_view_and_copy(MemorySpace(), hp);
  auto h = handover_parent_;
  Kokkos::parallel_for(
      "oredem::set_handover", Policy(0, static_cast<int>(slots.size())), KOKKOS_LAMBDA(const int k) { h(ds(k)) = dp(k); });
}

void Simulation::hand_over_stored_energy() {
  const int n = particles_.num_slots();
  auto fresh = fresh_;
  auto parent = handover_parent_;
  auto material = particles_.material;
  auto size = particles_.size;
  auto materials = materials_;
  auto pair_table = pair_table_;
  auto wall_material = wall_material_;
  auto triangle_wall = walls_.triangle_wall();
  const PairIncidenceList full = broad_.particle_full(), walls = broad_.particle_triangles();
  const PairList pp_list = broad_.particle_pairs(), pw_list = broad_.wall_pairs();
  const PairArrays pp = pp_contacts_.arrays(), pw = pw_contacts_.arrays();
  // Whether a contact of fresh fragment i with particle j takes part: j not fresh (a sibling, or a
  // fragment of another parent of this step, starts at zero like today).
  // The envelope energy of each fragment: sum over its contacts that take part of (K_c s)^2 / (2 K_c,i),
  // in the fixed order of its rows (thread-count independent).
  Kokkos::View<double*, MemorySpace> envelope("oredem::handover_envelope", n);
  Kokkos::parallel_for(
      "oredem::handover_envelope", Policy(0, n), KOKKOS_LAMBDA(const int i) {
        if (!fresh(i) || parent(i) < 0) return;
        double w = 0;
        const int mi = material(i);
        for (int e = full.begin(i); e < full.end(i); ++e) {
          const int pair = full.pairs(e);
          if (!pp.touching(pair)) continue;
          const int a = pp_list.rows(pair), b = pp_list.neighbors(pair);
          const int j = a == i ? b : a;
          if (fresh(j)) continue;
          const int mj = material(j);
          const ContactStiffness k = contact_stiffness(materials(mi).young_modulus, size(i), materials(mj).young_modulus,
                                                       size(j), pair_table(mi, mj).restitution);
          const double f = k.kc * pp.history(pair).overlap;
          w += spring_energy(f, a == i ? k.k_i : k.k_j);
        }
        for (int e = walls.begin(i); e < walls.end(i); ++e) {
          const int pair = walls.pairs(e);
          if (!pw.touching(pair)) continue;
          const int mw = wall_material(triangle_wall(walls.neighbors(e)));
          const ContactStiffness k = contact_stiffness(materials(mi).young_modulus, size(i), materials(mw).young_modulus,
                                                       size(i), pair_table(mi, mw).restitution);
          w += spring_energy(k.kc * pw.history(pair).overlap, k.k_i);
        }
        envelope(i) = w;
      });
  // Per parent: W = sum of its fragments' envelopes (ascending slots), lambda = min(1, sqrt(budget / W)).
  auto h_env = Kokkos::create_mirror_view_and_copy(HostSpace(), envelope);
  auto h_parent = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(parent, Kokkos::pair<int, int>(0, n)));
  auto h_fresh = Kokkos::create_mirror_view_and_copy(HostSpace(), Kokkos::subview(fresh, Kokkos::pair<int, int>(0, n)));
  std::vector<double> w(handover_budget_.size(), 0.0);
  for (int i = 0; i < n; ++i)
    if (h_fresh(i) && h_parent(i) >= 0) w[h_parent(i)] += h_env(i);
  Kokkos::View<double*, HostSpace> h_lambda("oredem::handover_lambda_host", n);
  handed_over_ = 0;
  handover_budget_total_ = 0;
  std::vector<double> lambda(w.size(), 0.0);
  for (std::size_t k = 0; k < w.size(); ++k) {
    handover_budget_total_ += handover_budget_[k];
    if (w[k] > 0) lambda[k] = std::min(1.0, std::sqrt(handover_budget_[k] / w[k]));
    handed_over_ += lambda[k] * lambda[k] * w[k];
  }
  for (int i = 0; i < n; ++i) h_lambda(i) = (h_fresh(i) && h_parent(i) >= 0) ? lambda[h_parent(i)] : 0.0;
  auto d_lambda = Kokkos::create_mirror_view_and_copy(MemorySpace(), h_lambda);
  // The contacts that take part start at lambda K_c s (their normal force was 0: fresh history).
  Kokkos::parallel_for(
      "oredem::handover_pp", Policy(0, pp_list.num_pairs()), KOKKOS_LAMBDA(const int pair) {
        if (!pp.touching(pair)) return;
        const int i = pp_list.rows(pair), j = pp_list.neighbors(pair);
        if (fresh(i) == fresh(j)) return;
        const int f = fresh(i) ? i : j;
        if (!(d_lambda(f) > 0)) return;
        const int mi = material(i), mj = material(j);
        const ContactStiffness k = contact_stiffness(materials(mi).young_modulus, size(i), materials(mj).young_modulus,
                                                     size(j), pair_table(mi, mj).restitution);
        start_loaded(pp, pair, d_lambda(f), k.kc);
      });
  Kokkos::parallel_for(
      "oredem::handover_pw", Policy(0, pw_list.num_pairs()), KOKKOS_LAMBDA(const int pair) {
        if (!pw.touching(pair)) return;
        const int i = pw_list.rows(pair);
        if (!fresh(i) || !(d_lambda(i) > 0)) return;
        const int mi = material(i), mw = wall_material(triangle_wall(pw_list.neighbors(pair)));
        const ContactStiffness k = contact_stiffness(materials(mi).young_modulus, size(i), materials(mw).young_modulus,
                                                     size(i), pair_table(mi, mw).restitution);
        start_loaded(pw, pair, d_lambda(i), k.kc);
      });
  // The handed-over parents are done; the slots are reused by later fragments.
  Kokkos::deep_copy(handover_parent_, -1);
  handover_budget_.clear();
}

void Simulation::break_particles() {
  if (queue_size_ > 0 && settings_.replace_broken) replace_broken();
}

void Simulation::replace_broken() {
  const auto start = std::chrono::steady_clock::now();
  Kokkos::Profiling::pushRegion("oredem::replace_broken");
  const int nq = queue_size_;

  // The broken particles' state: gathered on the device, one copy to the host.
  Kokkos::View<BrokenParent*, MemorySpace> d_parents(
      Kokkos::view_alloc(Kokkos::WithoutInitializing, std::string("oredem::broken_parents")), nq);
  {
    auto queue = queue_;
    auto x = particles_.position, v = particles_.velocity, w = particles_.angular_velocity;
    auto q = particles_.orientation;
    auto mass = particles_.mass, size = particles_.size, ecs = particles_.strain_energy;
    auto state = particles_.fracture_energy;
    auto shape = particles_.shape, material = particles_.material, group = particles_.group;
    auto id = particles_.id, origin = particles_.origin;
    Kokkos::parallel_for(
        "oredem::gather_broken_parents", Policy(0, nq), KOKKOS_LAMBDA(const int k) {
          const int i = queue(k);
          BrokenParent p;
          p.x = x(i);
          p.v = v(i);
          p.w = w(i);
          p.q = q(i);
          p.mass = mass(i);
          p.size = size(i);
          p.strain_energy = ecs(i);
          p.state = state(i);
          p.slot = i;
          p.shape = shape(i);
          p.material = material(i);
          p.group = group(i);
          p.id = id(i);
          p.origin = origin(i);
          d_parents(k) = p;
        });
  }
  auto parents = Kokkos::create_mirror_view_and_copy(HostSpace(), d_parents);

  std::vector<ParticleInit> batch;
  std::vector<int> batch_handover;  // per fragment: its parent's entry in handover_budget_, or -1
  handover_budget_.clear();
  std::vector<int> cut_slots, refused_slots;
  std::map<std::pair<int, double>, double> lightest;  // (material, size) -> smallest mass, of the fragments
  const std::int64_t first_id = particles_.next_id();
  Kokkos::Profiling::pushRegion("oredem::cut_parents");
  // The cuts are independent (each from the parent's own seed): made on the host threads, one
  // parent per thread at a time, then used in queue order, so the result does not depend on the
  // thread count.
  std::vector<breakage::CutResult> cuts(nq);
  {
    std::vector<std::exception_ptr> failed(nq);
    // The parents' polyhedra, copied out of the store first (only polyhedra are cut: a sphere has
    // no tessellation here, so a sphere that reaches its fracture energy is counted and kept,
    // unbreakable at its size).
    std::vector<ConvexPolyhedron> body(nq);
    const HostShapeAccessor host_shapes = shapes_.host_accessor();
    for (int k = 0; k < nq; ++k)
      if (host_shapes.kind(parents(k).shape) == ShapeKind::polyhedron) body[k] = shapes_.polyhedron(parents(k).shape);
    auto cut_one = [&](const int k) {
      const BrokenParent& p = parents(k);
      if (body[k].num_faces() == 0) return;
      try {
        // The progeny of its model (Tavares: the primary one, (3.44); Ab-t10: t10 (3.40) at E_cum').
        // A fragment (a Laguerre cell of an earlier cut: its origin is another particle) is cut
        // with the fragment parents' calibration (breakage/CutParent.cpp).
        breakage::CutOptions options;
        options.parent = p.origin != p.id ? breakage::CutParentKind::fragment : breakage::CutParentKind::original;
        breakage::visit_breakage_model(library_.materials.at(p.material).props, [&](const auto& model) {
          cuts[k] = breakage::cut_parent(body[k], p.size, model.progeny(p.state, p.size), model.min_breakage_ratio(),
                                         settings_.breakage_min_size, cut_seed(settings_.breakage_seed, p.id), options);
        });
      } catch (...) {
        failed[k] = std::current_exception();
      }
    };
    // One parent: on this thread (a worker thread's allocations make a lone cut slower).
    if (nq == 1)
      cut_one(0);
    else
      Kokkos::parallel_for(
          "oredem::cut_parent",
          Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace, Kokkos::Schedule<Kokkos::Dynamic>>(0, nq), cut_one);
    for (const std::exception_ptr& e : failed)
      if (e) std::rethrow_exception(e);
  }
  for (int k = 0; k < nq; ++k) {
    const BrokenParent& p = parents(k);
    const MaterialProperties& mat = library_.materials.at(p.material).props;
    BreakageRecord rec;
    rec.time = time_;
    rec.parent = p.id;
    rec.origin = p.origin;
    rec.material = p.material;
    rec.group = p.group;
    rec.size = p.size;
    rec.mass = p.mass;
    rec.strain_energy = p.strain_energy;

    const breakage::CutResult& cut = cuts[k];
    rec.cut = cut.cut;
    if (!cut.cut) {
      refused_slots.push_back(p.slot);
      breakage_log_.push_back(rec);
      continue;
    }
    cut_slots.push_back(p.slot);
    const double rho = mat.density;
    // fragment_inheritance (core/FragmentInheritance.hpp), Tavares materials only (Ab-t10 keeps
    // E_cum in the state slot, not a fracture energy).
    double surviving = 1;  // damage: the parent's E / E0, E0 its undamaged draw (recomputed)
    int handover = -1;     // stored_energy: its entry in handover_budget_
    if (mat.model == breakage::BreakageModelKind::tavares) {
      if (settings_.fragment_inheritance == FragmentInheritance::damage) {
        const double e0 = breakage::TavaresModel{mat.tavares}.initial_state(
            p.size, breakage::counter_uniform(settings_.breakage_seed, static_cast<std::uint64_t>(p.id)));
        if (e0 > 0 && std::isfinite(e0)) surviving = std::min(1.0, p.state / e0);
      } else if (settings_.fragment_inheritance == FragmentInheritance::stored_energy) {
        const double budget = (p.strain_energy - p.state) * p.mass;
        if (budget > 0) {
          handover = static_cast<int>(handover_budget_.size());
          handover_budget_.push_back(budget);
        }
      }
    }
    for (const breakage::CutPiece& piece : cut.fragments) {
      // The cell is in the parent's body frame; move it into its own principal frame.
      ConvexPolyhedron body = piece.polyhedron;
      const PrincipalFrameChange frame = to_principal_frame(body);
      const int s = shapes_.add_in_body_frame(body, frame.volume, frame.principal_moments, piece.sieve_size, frame);
      // Mass and centre of mass from the cell's exact volume and centroid (the cells partition
      // the parent, so mass and momentum are conserved to round-off); the fragment's polyhedron
      // (vertices welded) agrees with the cell to ~1e-8 of its volume, and its inertia is scaled
      // to the exact mass.
      const Vec3 r = rotate(p.q, piece.centroid);
      ParticleInit f;
      f.position = p.x + r;
      f.velocity = p.v + cross(p.w, r);
      f.angular_velocity = p.w;
      f.orientation = normalized(p.q * frame.rotation);
      f.mass = rho * piece.volume;
      f.inertia = (rho * piece.volume / frame.volume) * frame.principal_moments;
      f.size = piece.sieve_size;
      f.shape = s;
      f.material = p.material;
      f.origin = p.origin;
      f.group = p.group;
      // Its model's initial state for its own size (Tavares: its own fracture energy; Ab-t10:
      // E_cum = 0), keyed by the id insert() will give it.
      const std::uint64_t id = static_cast<std::uint64_t>(first_id) + batch.size();
      breakage::visit_breakage_model(mat, [&](const auto& model) {
        f.fracture_energy = model.initial_state(f.size, breakage::counter_uniform(settings_.breakage_seed, id));
      });
      if (surviving < 1) f.fracture_energy *= surviving;
      batch_handover.push_back(handover);
      auto key = std::make_pair(f.material, f.size);
      auto it = lightest.find(key);
      if (it == lightest.end() || f.mass < it->second) lightest[key] = f.mass;
      batch.push_back(f);
    }
    for (const breakage::CutPiece& piece : cut.fines) {
      std::array<double, 9> inertia;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) inertia[3 * r + c] = piece.unit_inertia(r, c);
      FinesRecord fr = fines_leaving(piece.volume, piece.centroid, inertia, rho, p.x, p.v, p.w, p.q, settings_.gravity);
      fr.size = piece.sieve_size;
      fr.material = p.material;
      fr.group = p.group;
      fr.origin = p.origin;
      fr.parent = p.id;
      fr.time = time_;
      fines_.push_back(fr);
    }
    rec.fragments = static_cast<int>(cut.fragments.size());
    rec.fines = static_cast<int>(cut.fines.size());
    breakage_log_.push_back(rec);
  }

  Kokkos::Profiling::popRegion();

  // A particle that cannot be cut stays intact and is never queued again (spec section 3).
  for (int slot : refused_slots) {
    set_value(particles_.broken, slot, 0);
    set_value(particles_.unbreakable_at_size, slot, 1);
  }
  if (!cut_slots.empty()) {
    Kokkos::Profiling::pushRegion("oredem::insert_fragments");
    particles_.remove(cut_slots);
    const std::vector<int> slots = particles_.insert(batch);
    shapes_.upload();
    mark_fresh(slots);
    if (!handover_budget_.empty()) set_handover(slots, batch_handover);
    Kokkos::Profiling::popRegion();
    // Smaller particles need a shorter step (spec section 7), unless the case fixed it.
    if (settings_.timestep <= 0 && !lightest.empty()) dt_ = std::min(dt_, timestep_for(lightest, particle_materials_));
    // The lists: the fragments patched into them (BroadPhase::patch) rather than a full build
    // when the broad phase allows it.
    const auto lists_start = std::chrono::steady_clock::now();
    std::vector<int> changed = cut_slots;
    changed.insert(changed.end(), slots.begin(), slots.end());
    build_lists(changed);
    list_update_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - lists_start).count();
  }
  Kokkos::Profiling::popRegion();
  breakage_host_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace oredem

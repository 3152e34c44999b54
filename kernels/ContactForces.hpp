#pragma once
/// \file
/// \brief The contact loops of a step: per particle-particle pair (half list) and per particle's
/// wall triangles, narrow phase + contact law, into per-pair arrays; then each particle sums
/// its pairs in the fixed order of its rows (no floating-point atomics: bit-reproducible for a
/// given input, whatever the thread count).
///
/// Sign convention: a pair (i, j) stores the force on j (f_j = F_n n + F_t, n from i to j) and
/// the contact point; i receives -f_j. A wall contact treats the wall as j.

#include <string>
#include <utility>

#include <Kokkos_Core.hpp>

#include "core/Material.hpp"
#include "core/ShapeStore.hpp"
#include "core/Types.hpp"
#include "kernels/ContactLaw.hpp"
#include "kernels/ContactLaws.hpp"
#include "kernels/GrowingBuffer.hpp"
#include "kernels/NarrowPhase.hpp"
#include "kernels/NeighborList.hpp"
#include "kernels/SeparationBound.hpp"
#include "kernels/StrainEnergy.hpp"

namespace oredem {

/// \brief Per-pair arrays of one contact list (particle-particle or particle-triangle).
struct PairArrays {
  Kokkos::View<Vec3*, MemorySpace> force;  ///< force on the pair's second body (j or the wall), N
  Kokkos::View<Vec3*, MemorySpace> point;  ///< contact point, m
  /// After a force pass, 1 exactly where the pair touched (its force and point set), else 0.
  /// One byte per pair: the per-particle sums read the force only of the pairs that touch (a
  /// settled bed has about three candidates per contact, and the force loads, scattered over the
  /// pairs of the lower rows, cost most of the sums' time otherwise). In the particle-particle list it is
  /// also kept equal to "the history is not the no-contact form" (history_apart) between passes,
  /// so that the force pass reads no history of a pair whose bounding spheres are apart and that
  /// had no contact.
  Kokkos::View<unsigned char*, MemorySpace> touching;
  Kokkos::View<ContactHistory*, MemorySpace> history;
  /// The history of the previous step while a kernel writes `history` (PairStorage::swap_history);
  /// empty until the first swap.
  Kokkos::View<ContactHistory*, MemorySpace> previous_history;
};

/// \brief Grow-only storage behind one PairArrays (kernels/GrowingBuffer.hpp): a list build or
/// patch points the arrays at the first n entries of buffers that are reallocated only when n
/// exceeds their capacity, so a patch after a breakage does not reallocate the per-pair arrays.
/// The history has two buffers used in turn: the remap after a list update reads the old
/// history while it writes the new, and the wall kernel reads the previous step's.
class PairStorage {
 public:
  /// \brief \p pairs gets \p n pairs. Force and point are not initialised: a pair's are read
  /// only where it touches (the sums test `touching`; the wall kernel writes every pair's).
  /// Touching and history are zero unless \p history_written: the caller writes every pair's
  /// (remap_contact_history), and zeroing first would only cost a pass. The new history is in the buffer that does not hold the current one (which
  /// stays readable for a remap).
  void resize(PairArrays& pairs, int n, bool history_written = false) {
    pairs.force = force_.view(n, "oredem::pair_force");
    pairs.point = point_.view(n, "oredem::pair_point");
    pairs.touching = touching_.view(n, "oredem::pair_touching");
    pairs.history = history_.other(pairs.history, n, "oredem::pair_history");
    pairs.previous_history = Kokkos::View<ContactHistory*, MemorySpace>();
    if (!history_written) {
      Kokkos::deep_copy(pairs.touching, static_cast<unsigned char>(0));
      Kokkos::deep_copy(pairs.history, ContactHistory{});
    }
  }
  /// \brief \p pairs grown to \p n pairs, every array keeping its entries (a patch: pairs that
  /// last keep their slots). The new entries are not initialised: the caller clears the slots
  /// it hands out (clear_pairs).
  void grow(PairArrays& pairs, int n) {
    const int used = static_cast<int>(pairs.touching.extent(0));
    pairs.force = force_.view_keeping(n, used, "oredem::pair_force");
    pairs.point = point_.view_keeping(n, used, "oredem::pair_point");
    pairs.touching = touching_.view_keeping(n, used, "oredem::pair_touching");
    pairs.history = history_.current_keeping(pairs.history, n, used, "oredem::pair_history");
    pairs.previous_history = Kokkos::View<ContactHistory*, MemorySpace>();
  }
  /// \brief `previous_history` becomes the current history, `history` the first entries of the
  /// other buffer, for a kernel that writes every pair's history from the previous step's.
  void swap_history(PairArrays& pairs) {
    const int n = static_cast<int>(pairs.history.extent(0));
    const Kokkos::View<ContactHistory*, MemorySpace> current = pairs.history;
    pairs.history = history_.other(current, n, "oredem::pair_history");
    pairs.previous_history = current;
  }
  /// \brief Allocations made so far (every array).
  int allocations() const {
    return force_.allocations() + point_.allocations() + touching_.allocations() + history_.allocations();
  }

 private:
  GrowingBuffer<Vec3> force_, point_;
  GrowingBuffer<unsigned char> touching_;
  PingPongBuffer<ContactHistory> history_;
};

/// \brief The slots \p slots (\p num of them) of \p pairs without contact: zero force and
/// point, not touching, no history (a pair freed or made by a patch).
inline void clear_pairs(const PairArrays& pairs, const Kokkos::View<const int*, MemorySpace>& slots, int num) {
  Kokkos::parallel_for(
      "oredem::clear_pairs", Kokkos::RangePolicy<ExecutionSpace>(0, num), KOKKOS_LAMBDA(const int k) {
        const int p = slots(k);
        pairs.force(p) = Vec3{};
        pairs.point(p) = Vec3{};
        pairs.touching(p) = 0;
        pairs.history(p) = ContactHistory{};
      });
}

/// \brief Read-only particle state the contact loops need.
struct ParticleState {
  Kokkos::View<const Vec3*, MemorySpace> x, v, w;
  Kokkos::View<const Quat*, MemorySpace> q;
  Kokkos::View<const double*, MemorySpace> size, mass;
  Kokkos::View<const int*, MemorySpace> shape, material, alive;
  /// 1: the particle was just created by a breakage; its contacts start from zero force at the
  /// current overlap (spec section 3). May be empty (no particle is fresh).
  Kokkos::View<const int*, MemorySpace> fresh;

  KOKKOS_INLINE_FUNCTION bool is_fresh(int i) const { return fresh.extent(0) > 0 && fresh(i) != 0; }
};

/// \brief The history a contact of a just-created fragment starts from: previous force 0,
/// previous overlap = the current one (so its force rebuilds along the reloading slope).
KOKKOS_INLINE_FUNCTION ContactHistory fresh_contact_history(const ContactGeometry& g) {
  ContactHistory h;
  h.overlap = g.spring_overlap();
  h.normal = g.normal;
  return h;
}

/// \brief One contact's force by the law of its material pair (kernels/ContactLaws.hpp), from
/// its geometry, the velocity of j's surface relative to i's at the contact point and its history
/// (updated in place). Returns the force on side j. The sides come from \p side_i() and
/// \p side_j(), called inside the law's branch, so that what a law does not use is never loaded.
template <class SideI, class SideJ>
KOKKOS_INLINE_FUNCTION Vec3 contact_force(const ContactGeometry& g, const Vec3& v_rel, const SideI& side_i,
                                          const SideJ& side_j, const MaterialPairProperties& props, double dt,
                                          ContactHistory& h) {
  return visit_contact_law(props.law, [&](auto law) { return law.force(g, v_rel, side_i(), side_j(), props, dt, h); });
}

/// \brief Particle-particle contacts, one pair slot per call (free slots are idle).
struct ParticlePairForces {
  ParticleState p;
  DeviceShapeAccessor shapes;
  Kokkos::View<const MaterialProperties*, MemorySpace> materials;
  Kokkos::View<const MaterialPairProperties**, MemorySpace> pairs;
  PairList list;  ///< pair p joins list.rows(p) = i < list.neighbors(p) = j; i = -1: a free slot
  PairArrays out;
  double dt = 0;
  /// Bounding radius of each slot's shape, -1 for a slot dead at the last list build
  /// (Simulation::radius_; every removal in Simulation builds or patches the lists). For a slot
  /// killed since by other means the radius is stale: idle() may then skip a far or kept-apart
  /// pair of it, whose operator() would only have cleared the history's axis, and the pair is gone
  /// at the next build.
  Kokkos::View<const double*, MemorySpace> bounding_radius;
  /// Per pair: the separation horizon of a polyhedron pair found apart along its trial axis, in
  /// path units (kernels/SeparationBound.hpp), 0 for none. Empty: every pair whose bounding
  /// spheres overlap goes through the narrow phase.
  Kokkos::View<std::int64_t*, MemorySpace> horizon;
  /// Per slot: the particle's path since the last list update, in path units (read only with
  /// horizon).
  Kokkos::View<const std::int64_t*, MemorySpace> path;

  /// A pair without contact: zero force and point, no history but the narrow phase's last axis
  /// (the next step's trial axis; zero for none) and the vertices its test found along it (\p
  /// hint, the next step's starts of the support searches). When it had no contact on the
  /// previous step either (\p h, as read), its force and point are zero already: only a changed
  /// axis or hint is written. Most candidate pairs are such, and these writes were a good part of
  /// a sphere bed's step.
  KOKKOS_INLINE_FUNCTION void no_contact(const int pair, const ContactHistory& h, const Vec3& axis,
                                         const SimplexCache& hint) const {
    if (history_apart(h)) {
      if (!(axis.x == h.normal.x && axis.y == h.normal.y && axis.z == h.normal.z)) out.history(pair).normal = axis;
      if (hint.n != h.simplex.n || hint.a[0] != h.simplex.a[0] || hint.b[0] != h.simplex.b[0])
        out.history(pair).simplex = hint;
      return;
    }
    out.force(pair) = Vec3{};
    out.point(pair) = Vec3{};
    out.touching(pair) = 0;
    ContactHistory none;
    none.normal = axis;
    none.simplex = hint;
    out.history(pair) = none;
  }

  /// \brief Whether the bounding spheres of slots \p i and \p j are apart (by the radii of the
  /// last list build: a dead slot's -1 brings them closer).
  KOKKOS_INLINE_FUNCTION bool bounding_spheres_apart(const int i, const int j) const {
    const double reach = bounding_radius(i) + bounding_radius(j);
    return norm2(p.x(j) - p.x(i)) >= reach * reach;
  }

  /// \brief Whether the separation bound of \p pair (of slots \p i, \p j) still holds it apart
  /// along the axis that separated it (kernels/SeparationBound.hpp); false without bounds.
  KOKKOS_INLINE_FUNCTION bool kept_apart(const int pair, const int i, const int j) const {
    return horizon.extent(0) > 0 && still_apart(horizon(pair), path(i), path(j));
  }

  /// \brief Whether \p pair has nothing to do this step: both particles live, no contact on the
  /// last step, and their bounding spheres apart or the pair kept apart by its separation bound
  /// (operator() would return at once). Most candidate pairs of a settled bed are such. Evaluates
  /// everything it reads with no data-dependent branch (the one on the bounds is the same for
  /// every pair).
  KOKKOS_INLINE_FUNCTION bool idle(const int pair) const {
    const int i = list.rows(pair), j = list.neighbors(pair);
    if (i < 0) return true;  // a free slot (they are few, and lie together)
    return (bounding_spheres_apart(i, j) | kept_apart(pair, i, j)) & (bounding_radius(i) >= 0) &
           (bounding_radius(j) >= 0) & (out.touching(pair) == 0);
  }

  /// \brief Asks for the history of \p pair, which operator() reads first, ahead of its call (a
  /// CPU hint, no effect on results). In a settled polyhedron bed the pairs that are not idle lie
  /// scattered over a history array of several MB, and the wait for those loads is otherwise a
  /// measurable share of the step (bench/RESULTS.md).
  KOKKOS_INLINE_FUNCTION void prefetch(const int pair) const { math::prefetch(&out.history(pair), sizeof(ContactHistory)); }

  KOKKOS_INLINE_FUNCTION void operator()(const int pair) const {
    const int i = list.rows(pair), j = list.neighbors(pair);
    if (!p.alive(i) || !p.alive(j)) {
      no_contact(pair, out.history(pair), Vec3{}, SimplexCache{});
      return;
    }
    if (bounding_spheres_apart(i, j)) {
      // Bounding spheres apart: most candidate pairs of a settled bed. Without a contact on the
      // last step the history is the no-contact form with this axis already: nothing to read
      // (80 bytes a pair) or to write (PairChunks does not even call this for those: idle()).
      if (out.touching(pair)) {
        const ContactHistory h = out.history(pair);
        no_contact(pair, h, h.normal, h.simplex);
      }
      return;
    }
    // Apart along the axis that separated the pair, by a gap that its bodies' motion since cannot
    // have closed: the trial-axis test would find so (kernels/SeparationBound.hpp). Nothing else
    // is read, nothing is written.
    const bool bounded = horizon.extent(0) > 0;
    if (!out.touching(pair) && kept_apart(pair, i, j)) return;
    const Vec3& xi = p.x(i);  // references: a copy to the stack was reloaded across its stores (store-forwarding stalls)
    const Vec3& xj = p.x(j);
    const int si = p.shape(i), sj = p.shape(j);
    ContactHistory h = out.history(pair);
    // Two spheres (a ball bed, grinding media) need neither orientation nor the shape views.
    const ContactGeometry g =
        shapes.kind(si) == ShapeKind::sphere && shapes.kind(sj) == ShapeKind::sphere
            ? contact_spheres(shapes.radius(si), xi, shapes.radius(sj), xj)
            : narrow_phase(shapes.view(si), xi, p.q(i), shapes.view(sj), xj, p.q(j), h.normal, h.simplex, false);
    if (!g.touching) {
      if (bounded) horizon(pair) = separation_horizon(g.separation, path(i), path(j));
      no_contact(pair, h, g.normal, g.simplex);
      return;
    }
    const int mi = p.material(i), mj = p.material(j);
    const MaterialPairProperties props = pairs(mi, mj);
    const Vec3 vi = p.v(i) + cross(p.w(i), g.point - xi);
    const Vec3 vj = p.v(j) + cross(p.w(j), g.point - xj);
    if (p.is_fresh(i) || p.is_fresh(j)) h = fresh_contact_history(g);
    out.force(pair) = contact_force(
        g, vj - vi, [&] { return particle_side(materials(mi), p.size(i), p.mass(i)); },
        [&] { return particle_side(materials(mj), p.size(j), p.mass(j)); }, props, dt, h);
    out.point(pair) = g.point;
    out.touching(pair) = 1;
    out.history(pair) = h;
  }
};

/// \brief Pairs handed out a chunk at a time: each chunk first gathers, without a branch, the
/// pairs that are not idle (ParticlePairForces::idle), then evaluates those in order. The test of
/// a pair's bounding spheres is taken about as often as not, in no predictable order; as a branch
/// per pair it was mispredicted on a good part of the candidates. The result is that of one pair
/// per thread, bit for bit (an idle pair writes nothing). On a GPU a chunk is one pair.
template <class PairFunctor>
struct PairChunks {
  static constexpr int chunk = executes_on_host ? 64 : 1;
  PairFunctor f;
  int num_pairs = 0;

  static int num_chunks(int num_pairs) { return (num_pairs + chunk - 1) / chunk; }

  KOKKOS_INLINE_FUNCTION void operator()(const int c) const {
    if constexpr (chunk == 1) {
      if (!f.idle(c)) f(c);
    } else {
      const int begin = c * chunk, end = begin + chunk < num_pairs ? begin + chunk : num_pairs;
      int work[chunk];
      int m = 0;
      for (int pair = begin; pair < end; ++pair) {
        work[m] = pair;
        m += f.idle(pair) ? 0 : 1;
      }
      // Each pair's first loads asked for two pairs ahead (PairFunctor::prefetch).
      constexpr int ahead = 2;
      for (int k = 0; k < ahead && k < m; ++k) f.prefetch(work[k]);
      for (int k = 0; k < m; ++k) {
        if (k + ahead < m) f.prefetch(work[k + ahead]);
        f(work[k]);
      }
    }
  }
};

/// \brief What the contact loops know of the walls: world triangles, their wall, the wall's
/// material and motion (velocity at a world point), and which triangle edges are sharp.
template <class WallKinematics>
struct WallContactInput {
  Kokkos::View<const Triangle*, MemorySpace> triangles;
  Kokkos::View<const int*, MemorySpace> triangle_wall;
  Kokkos::View<const int*, MemorySpace> sharp_edges;  ///< bit e: edge e of the triangle may carry edge contacts
  Kokkos::View<const int*, MemorySpace> wall_material;
  WallKinematics kinematics;  ///< velocity_at(wall, point), active(wall)
};

/// \brief Whether the previous step's history \p h of a pair with triangle \p from is a face
/// contact that a face contact with triangle \p to of the same wall continues: the two triangles
/// lie in one plane (normals within 1e-9, offsets within \p tol) and \p h acted along its normal.
KOKKOS_INLINE_FUNCTION bool continues_face_contact(const ContactHistory& h, const Triangle& from, const Triangle& to,
                                                   double tol) {
  if (!(h.overlap > 0)) return false;
  if (dot(from.normal, to.normal) < 1 - 1e-9 || math::fabs(dot(to.normal, from.a - to.a)) > tol) return false;
  return dot(h.normal, from.normal) < -(1 - 1e-6);  // a face contact: normal -from.normal (up to the wall's turn in a step)
}

/// \brief Particle-wall contacts, one pair of the particle-triangle list per thread. A flat wall
/// made of several coplanar triangles gives one contact, not one per triangle: the narrow phase
/// gives a face contact only to the triangle that owns the contact point, the vertices' soft-max
/// centroid (kernels/ConvexContact.hpp). History is keyed by (particle, triangle); when that
/// centroid crosses into a coplanar triangle of the same wall, the new pair takes over the history of the
/// pair that had the face contact on the previous step (read from `out.previous_history`, so the
/// result does not depend on the order of the threads): it is the same contact, and restarting
/// its springs at zero would let a resting particle slip each time it rocks across the line.
/// Swap the history (PairStorage::swap_history) before each launch.
template <class WallKinematics>
struct ParticleWallForces {
  ParticleState p;
  DeviceShapeAccessor shapes;
  Kokkos::View<const MaterialProperties*, MemorySpace> materials;
  Kokkos::View<const MaterialPairProperties**, MemorySpace> pairs;
  PairList list;                         ///< pair p: particle list.rows(p) (-1: a free slot), triangle list.neighbors(p)
  PairIncidenceList particle_triangles;  ///< per particle, its triangles and their pairs
  WallContactInput<WallKinematics> walls;
  PairArrays out;
  double dt = 0;

  KOKKOS_INLINE_FUNCTION void operator()(const int pair) const {
    const int i = list.rows(pair), t = list.neighbors(pair);
    // Every pair is written: a pair without contact gets zero force and point, touching 0.
    out.force(pair) = Vec3{};
    out.point(pair) = Vec3{};
    out.touching(pair) = 0;
    if (i < 0) {  // a free slot
      out.history(pair) = ContactHistory{};
      return;
    }
    const int w = walls.triangle_wall(t);
    if (!p.alive(i) || !walls.kinematics.active(w)) {
      out.history(pair) = ContactHistory{};
      return;
    }
    const Vec3 xi = p.x(i);
    const ConvexShapeView shape = shapes.view(p.shape(i));
    const Triangle tri = walls.triangles(t);
    const ContactGeometry g = narrow_phase_wall(shape, xi, p.q(i), tri, walls.sharp_edges(t));
    if (!g.touching) {
      out.history(pair) = ContactHistory{};
      return;
    }
    const int mi = p.material(i), mw = walls.wall_material(w);
    const MaterialPairProperties props = pairs(mi, mw);
    // Both sides of a particle-wall contact use the particle's size (spec section 7).
    const Vec3 vi = p.v(i) + cross(p.w(i), g.point - xi);
    const Vec3 vw = walls.kinematics.velocity_at(w, g.point);
    ContactHistory h = p.is_fresh(i) ? fresh_contact_history(g) : out.previous_history(pair);
    if (!p.is_fresh(i) && !(h.overlap > 0) && feature::type_of(g.feature_b) == feature::face) {
      // A new face contact: the continuation of one on a coplanar triangle of this wall?
      const double tol = 1e-9 * shape.bounding_radius;
      for (int n = 0; n < particle_triangles.num_neighbors(i); ++n) {
        const int q = particle_triangles.pair_index(i, n), tq = particle_triangles.neighbor(i, n);
        if (q == pair || walls.triangle_wall(tq) != w) continue;
        const ContactHistory hq = out.previous_history(q);
        if (continues_face_contact(hq, walls.triangles(tq), tri, tol)) {
          h = hq;
          break;
        }
      }
    }
    out.force(pair) = contact_force(
        g, vw - vi, [&] { return particle_side(materials(mi), p.size(i), p.mass(i)); },
        [&] { return wall_side(materials(mw), p.size(i)); }, props, dt, h);
    out.point(pair) = g.point;
    out.touching(pair) = 1;
    out.history(pair) = h;
  }
};

/// \brief Each particle sums its particle-particle pairs (full row, ascending neighbours) and
/// its wall pairs (its particle-triangle row) into force and torque, and where enabled its E_cs
/// (kernels/StrainEnergy.hpp), in a fixed order.
struct AccumulateContactForces {
  static constexpr int accumulate_chunk = 32;
  Kokkos::View<const Vec3*, MemorySpace> x;
  Kokkos::View<const int*, MemorySpace> alive;
  PairIncidenceList full;
  Kokkos::View<const Vec3*, MemorySpace> pp_force, pp_point;
  Kokkos::View<const unsigned char*, MemorySpace> pp_touching;
  PairIncidenceList walls;  ///< per particle, its triangles and their pairs
  Kokkos::View<const Vec3*, MemorySpace> pw_force, pw_point;
  Kokkos::View<const unsigned char*, MemorySpace> pw_touching;
  Kokkos::View<Vec3*, MemorySpace> force, torque;
  /// Each particle's E_cs from the same contacts, where enabled (the breakage trigger reads it).
  StrainEnergy ecs;

  /// \brief Asks for the forces and points of the pairs of row \p r that touch (a CPU hint, no
  /// effect on results). They lie scattered over pair arrays of several MB (a lower entry's pair
  /// is in another row), and their loads would be half of the sums' time; asked for a row ahead, they
  /// arrive while the row before is summed. Branchless: an entry that does not touch asks for
  /// the row's first pair again.
  KOKKOS_INLINE_FUNCTION void prefetch_row(const int r) const {
    const int begin = full.begin(r), end = full.end(r);
    if (begin == end) return;
    const int first = full.pairs(begin);
    for (int e = begin; e < end; ++e) {
      const int pair = full.pairs(e);
      const int ask = pp_touching(pair) ? pair : first;
      math::prefetch(&pp_force(ask), sizeof(Vec3));
      math::prefetch(&pp_point(ask), sizeof(Vec3));
    }
  }

  KOKKOS_INLINE_FUNCTION void operator()(const int i) const {
    if constexpr (executes_on_host)
      if (i + 1 < full.num_rows()) prefetch_row(i + 1);
    Vec3 f{}, t{};
    const bool with_ecs = ecs.enabled();
    StoredEnergySum stored;
    if (alive(i)) {
      const Vec3 xi = x(i);
      const ContactSide own = with_ecs ? ecs.own(i) : ContactSide{};
      // The entries that touch, gathered a chunk at a time without a branch (a settled bed has
      // about three candidates per contact, in no predictable order: the branch of a test per
      // entry was mispredicted about as often as it was taken), then summed in row order. A pair
      // without contact has zero force and adds exactly nothing, so leaving it out changes no bit.
      const int begin = full.begin(i), end = full.end(i);
      for (int c = begin; c < end; c += accumulate_chunk) {
        const int stop = c + accumulate_chunk < end ? c + accumulate_chunk : end;
        int touching[accumulate_chunk];
        int m = 0;
        for (int e = c; e < stop; ++e) {
          touching[m] = e;
          m += pp_touching(full.pairs(e));
        }
        for (int k = 0; k < m; ++k) {
          const int e = touching[k];
          const int j = full.neighbors(e);
          const int pair = full.pairs(e);
          // pp_force is the force on the pair's higher particle; the lower one gets its opposite.
          // Componentwise by reference: a copy of the force to the stack, chosen by the sign, was
          // reloaded across its two stores (a store-forwarding stall per entry). s * f is -f or f
          // exactly.
          const Vec3& fp = pp_force(pair);
          const double s = j > i ? -1.0 : 1.0;
          const Vec3 fi{s * fp.x, s * fp.y, s * fp.z};
          f += fi;
          t += cross(pp_point(pair) - xi, fi);
          if (with_ecs) ecs.add_pair(i, j, pair, own, stored);
        }
      }
      for (int n = 0; n < walls.num_neighbors(i); ++n) {
        const int pair = walls.pair_index(i, n);
        if (!pw_touching(pair)) continue;
        const Vec3 fi = -pw_force(pair);
        f += fi;
        t += cross(pw_point(pair) - xi, fi);
        if (with_ecs) ecs.add_wall(i, walls.neighbor(i, n), pair, own, stored);
      }
    }
    force(i) = f;
    torque(i) = t;
    if (with_ecs) ecs.store(i, alive(i) != 0, stored);
  }
};

}  // namespace oredem

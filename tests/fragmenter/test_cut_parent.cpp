// breakage::cut_parent: one broken parent cut into fragments and fines that partition it, with
// sieve sizes that follow the truncated primary progeny.
#include <catch2/catch.hpp>

#include "breakage/CutParent.hpp"
#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/ShapeStore.hpp"
#include "core/SieveSize.hpp"
#include "tests/breakage/OreParameters.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace oredem;
using breakage::CutPiece;
using breakage::CutResult;

namespace {

// Spec shape #1 scaled to sieve size d, centroid at the origin.
ConvexPolyhedron shape1(double d, std::uint64_t seed) {
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(1), seed);
  scale_to_sieve_size(p, d);
  const MassProperties m = mass_properties(p);
  p.transform(Quat{}, -m.centroid);
  return p;
}

breakage::TavaresParameters copper() { return breakage::test::ore_parameters(0); }

std::vector<const CutPiece*> all_pieces(const CutResult& r) {
  std::vector<const CutPiece*> v;
  for (const auto& c : r.fragments) v.push_back(&c);
  for (const auto& c : r.fines) v.push_back(&c);
  return v;
}

// Checks that the pieces partition the parent: volumes, first moments, convexity, no overlap.
void check_partition(const ConvexPolyhedron& parent, const CutResult& r, std::uint64_t sample_seed) {
  REQUIRE(r.cut);
  const MassProperties mp = mass_properties(parent);
  double volume = 0;
  Vec3 moment;
  for (const CutPiece* c : all_pieces(r)) {
    CHECK(c->volume > 0);
    volume += c->volume;
    moment += c->volume * c->centroid;
  }
  // Volume: the cells are exact clips of the parent by shared bisector planes, so their volumes
  // sum to the parent's up to the round-off of a few dozen fan sums (~1e-14); 1e-10 leaves room
  // and would still catch a lost sliver of 1e-10 of the parent.
  CHECK(std::abs(volume - mp.volume) <= 1e-10 * mp.volume);
  // First moment (linear momentum at replacement): same round-off argument; the scale is the
  // parent volume times its size.
  const double size = parent.bounding_box_diagonal();
  CHECK(norm(moment - mp.volume * mp.centroid) <= 1e-10 * mp.volume * size);
  // Every fragment is a valid convex polyhedron whose own volume and centroid are the cell's
  // (vertex merging moves vertices by at most 1e-10 of the cell's size).
  for (const CutPiece& c : r.fragments) {
    INFO("fragment check: " << c.polyhedron.check());
    REQUIRE(c.polyhedron.check().empty());
    const MassProperties m = mass_properties(c.polyhedron);
    CHECK(std::abs(m.volume - c.volume) <= 1e-8 * c.volume);
    CHECK(norm(m.centroid - c.centroid) <= 1e-8 * size);
    CHECK(c.sieve_size >= 0);
  }
  // No overlap, nothing missing: random points of the parent's bounding box lie in exactly one
  // fragment (or one fine, tested through its convex hull) when inside the parent by a margin,
  // and in none when outside the parent by the margin. The margin (1e-9 of the size) keeps
  // points on a shared face out of the count.
  std::vector<ConvexPolyhedron> hulls;
  for (const CutPiece* c : all_pieces(r)) {
    if (!c->polyhedron.vertices.empty()) {
      hulls.push_back(c->polyhedron);
    } else {
      hulls.push_back(ConvexPolyhedron{});
    }
  }
  Vec3 lo, hi;
  parent.bounding_box(lo, hi);
  std::mt19937_64 rng(sample_seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double margin = 1e-9 * size;
  int inside = 0, in_fines = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 x{lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y), lo.z + u(rng) * (hi.z - lo.z)};
    int owners = 0;
    for (const CutPiece& c : r.fragments) owners += c.polyhedron.contains(x, -margin) ? 1 : 0;
    if (parent.contains(x, -margin)) {
      ++inside;
      if (owners == 0) ++in_fines;  // must then be in a fine
      CHECK(owners <= 1);
    } else if (!parent.contains(x, margin)) {
      CHECK(owners == 0);
    }
  }
  // The share of sample points in no fragment estimates the fines' volume fraction (binomial
  // error of 20000 samples: sqrt(f/N) <= 0.007; 0.03 is four of them for f up to 1).
  double fines_volume = 0;
  for (const CutPiece& c : r.fines) fines_volume += c.volume;
  CHECK(std::abs(double(in_fines) / inside - fines_volume / mp.volume) <= 0.03);
}

}  // namespace

TEST_CASE("cut_parent partitions the parent into convex fragments and fines", "[cut_parent]") {
  const double d = 0.01;
  const auto p = copper();
  for (std::uint64_t s : {1u, 2u, 3u, 4u}) {
    const ConvexPolyhedron parent = shape1(d, 7 + s);
    for (double x_min : {d / 10, d / 22}) {
      const CutResult r = breakage::cut_parent(parent, d, p, x_min, 100 + s);
      INFO("seed " << s << " x_min " << x_min << ": " << r.fragments.size() << " fragments, " << r.fines.size()
                   << " fines");
      check_partition(parent, r, 1000 + s);
      CHECK(r.truncation_size == Approx(std::max(x_min, 0.05 * d)));
      for (const CutPiece& c : r.fragments) CHECK(c.sieve_size >= x_min);
      for (const CutPiece& c : r.fines) CHECK(c.sieve_size < x_min);
      // Every fragment goes into a ShapeStore as the simulation will add it.
      ShapeStore store;
      for (const CutPiece& c : r.fragments) {
        PrincipalFrameChange f;
        store.add(c.polyhedron, &f);
        CHECK(f.volume == Approx(c.volume).epsilon(1e-8));
        CHECK(norm(f.centroid - c.centroid) <= 1e-8 * d);
      }
    }
  }
}

TEST_CASE("cut_parent refuses to cut when the truncation reaches the parent size", "[cut_parent]") {
  const double d = 0.01;
  const ConvexPolyhedron parent = shape1(d, 7);
  const CutResult r = breakage::cut_parent(parent, d, copper(), d, 1);
  CHECK_FALSE(r.cut);
  CHECK(r.fragments.empty());
  CHECK(r.fines.empty());
}

TEST_CASE("cut_parent timing and fragment counts", "[cut_parent][timing]") {
  const double d = 0.01;
  const auto p = copper();
  for (double ratio : {10.0, 22.0}) {
    const double x_min = d / ratio;
    int n = 0, fragments = 0, fines = 0, seeds = 0;
    double ms = 0;
    for (std::uint64_t s = 0; s < 100; ++s) {
      const ConvexPolyhedron parent = shape1(d, 1000 + s);
      const auto t0 = std::chrono::steady_clock::now();
      const CutResult r = breakage::cut_parent(parent, d, p, x_min, s);
      ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (!r.cut) continue;
      ++n;
      fragments += static_cast<int>(r.fragments.size());
      fines += static_cast<int>(r.fines.size());
      seeds += static_cast<int>(r.requested_sizes.size());
    }
    std::printf("cut_parent x_min = d/%g: %d of 100 cut, per cut %.1f seeds, %.1f fragments, %.1f fines, %.3f ms\n",
                ratio, n, double(seeds) / std::max(n, 1), double(fragments) / std::max(n, 1),
                double(fines) / std::max(n, 1), ms / 100);
  }
}

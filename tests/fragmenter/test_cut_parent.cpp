// breakage::cut_parent: one broken parent cut into fragments and fines that partition it, with
// sieve sizes that follow the truncated primary progeny.
#include <catch2/catch.hpp>

#include "breakage/CutParent.hpp"
#include "breakage/CutProgenyCheck.hpp"
#include "breakage/fragmenter/Fragmenter.hpp"
#include "core/MassProperties.hpp"
#include "core/ShapeGenerators.hpp"
#include "core/ShapeStore.hpp"
#include "core/SieveSize.hpp"
#include "tests/breakage/OreParameters.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace oredem;
using breakage::CutPiece;
using breakage::CutResult;

namespace {

// Spec shape #number (default #1) scaled to sieve size d, centroid at the origin.
ConvexPolyhedron shape1(double d, std::uint64_t seed, int number = 1) {
  ConvexPolyhedron p = generate_particle_shape(spec_particle_shape(number), seed);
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
      CHECK(r.truncation_size == Approx(0.05 * d));
      // The minimum breakage ratio: no requested primary fragment below r_b d (those below
      // x_min become fines).
      REQUIRE_FALSE(r.requested_sizes.empty());
      for (double size : r.requested_sizes) {
        CHECK(size >= r.truncation_size * (1 - 1e-12));
        CHECK(size <= d);
      }
      for (const CutPiece& c : r.fragments) CHECK(c.sieve_size >= x_min);
      for (const CutPiece& c : r.fines) {
        CHECK(c.sieve_size < x_min);
        // Its inertia about its centroid (unit density, the spin energy it takes away): positive
        // definite; per axis at most V D^2, D < 2 d the parent's diameter (no point of the cell
        // is farther from its centroid); its trace, 2 integral |x - c|^2 dV, at least a ball's of
        // its volume, 6/5 V (3 V / (4 pi))^(2/3).
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(c.unit_inertia);
        CHECK(e.eigenvalues().minCoeff() > 0);
        CHECK(e.eigenvalues().maxCoeff() <= 4 * c.volume * d * d);
        CHECK(c.unit_inertia.trace() >= 1.2 * c.volume * std::pow(3 * c.volume / (4 * M_PI), 2.0 / 3.0) * (1 - 1e-9));
      }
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

TEST_CASE("cut_parent refuses to cut when x_min reaches the parent size", "[cut_parent]") {
  const double d = 0.01;
  const ConvexPolyhedron parent = shape1(d, 7);
  const CutResult r = breakage::cut_parent(parent, d, copper(), d, 1);
  CHECK_FALSE(r.cut);
  CHECK(r.fragments.empty());
  CHECK(r.fines.empty());
}

namespace {

breakage::CutProgenyComparison compare_psd(double d, double x_min, const breakage::CutOptions& options, int breakages,
                                           std::uint64_t seed0) {
  return breakage::compare_cut_progeny(copper(), 1, d, x_min, breakages, seed0, options);
}

}  // namespace

// The verification settings: single impact (x_min = d/10) and drop weight (x_min = d/22, r_b =
// 0.05 truncates at d/20). The samples (parent shapes and cut seeds from 20000) are not those the
// calibration was chosen on (from 1).
TEST_CASE("cut_parent: 100 primary breakages follow the truncated progeny within 10 pp", "[cut_parent][psd]") {
  const double d = 0.01;
  for (double ratio : {10.0, 22.0}) {
    const breakage::CutProgenyComparison c = compare_psd(d, d / ratio, breakage::CutOptions{}, 100, 20000);
    CHECK(c.cuts == 100);
    CHECK(c.invalid == 0);
    // 10 pp is the brief's tolerance. The sampling error of 100 breakages is largest at d/1.2,
    // where a breakage has either one cell above d/1.2 (about 70 % of the parent) or none: the
    // standard deviation of the mean is about 0.35 / sqrt(100) = 3.5 pp, so 10 pp is about three of
    // them; the calibration's worst point on its check sample of 1000 is 1.4 pp. The relative bound
    // is the next test.
    for (std::size_t k = 0; k < c.ratio.size(); ++k) {
      INFO("x_min d/" << ratio << ", passing d/" << c.ratio[k] << ": requested " << c.requested[k] << " %, got "
                      << c.measured[k] << " %");
      CHECK(std::abs(c.measured[k] - c.requested[k]) <= 10.0);
    }
  }
}

// The calibration's own figure of merit (CutParent.cpp): the error relative to the requested
// value at each sieve point, for the two kinds of parent the DEM cuts: an original (spec shape
// #1) and a fragment (the largest Laguerre cell of a first cut of shape #1, scaled to d, cut with
// the fragment calibration), on parents and cut seeds from 20000, apart from the calibration's
// (from 1). The bound at each point is the calibration's residual there on its own sample of 1000
// (rounded up) plus three standard errors of this sample's estimate (the ratio
// estimator over the cuts, CutProgenyComparison::standard_error): what sampling alone can add
// when the seeds change. At these sample sizes a standard error is 3-4 % of the value at d/1.2 to
// d/2 and 4-6 % at d/4 and d/10, so the bounds are 9-22 % (original) and 13-35 % (fragment). The
// old single calibration (radius scale 0.62, no correction) fails them at four points: original
// d/2 (-18 %) and d/10 (-25 %), fragment d/4 (+73 %) and d/10 (-29 %).
TEST_CASE("cut_parent: originals and fragments follow the requested progeny within a relative bound",
          "[cut_parent][psd]") {
  const double d = 0.01;
  struct Kind {
    bool fragment;
    int breakages;
    std::array<double, 5> residual;  // |got / requested - 1| on the calibration sample, d/1.2 .. d/10
  };
  const std::vector<double> ratios{1.2, 1.5, 2, 4, 10};
  // Residuals of the calibration on its sample (1000 parents from seed 1; CutParent.cpp), rounded
  // up: original -0.3, +2.4, -1.8, +8.3, +5.1 %; fragment +2.5, +19.1, -15.2, +16.0, -11.0 %.
  const Kind kinds[] = {{false, 1000, {0.01, 0.03, 0.02, 0.09, 0.06}}, {true, 500, {0.03, 0.20, 0.16, 0.17, 0.12}}};
  for (const Kind& kind : kinds) {
    breakage::CutProgenySample sample;
    sample.fragment_parent = kind.fragment;
    sample.ratios = ratios;
    const breakage::CutProgenyComparison c =
        breakage::compare_cut_progeny(copper(), sample, d, d / 22, kind.breakages, 20000);
    CHECK(c.cuts == kind.breakages);
    CHECK(c.invalid == 0);
    for (std::size_t k = 0; k < ratios.size(); ++k) {
      const double bound = kind.residual[k] + 3 * c.standard_error[k] / c.requested[k];
      INFO((kind.fragment ? "fragment" : "original") << " parents, passing d/" << ratios[k] << ": requested "
                                                     << c.requested[k] << " %, got " << c.measured[k] << " +- "
                                                     << c.standard_error[k] << " %, relative error "
                                                     << c.measured[k] / c.requested[k] - 1 << ", bound " << bound);
      CHECK(std::abs(c.measured[k] / c.requested[k] - 1) <= bound);
    }
  }
}

TEST_CASE("cut_parent: the progeny comparison fails for uncalibrated seed radii", "[cut_parent][psd]") {
  // The comparison above can fail: seed spheres of 0.4 x the size (too small, the small seeds'
  // cells take the gaps) make the cut far too fine.
  breakage::CutOptions o;
  o.radius_scale = 0.4;
  CHECK(compare_psd(0.01, 0.001, o, 50, 20000).worst() > 10.0);
}

TEST_CASE("cut_parent is reproducible from its seed", "[cut_parent]") {
  const double d = 0.01;
  const ConvexPolyhedron parent = shape1(d, 3);
  const auto p = copper();
  const CutResult a = breakage::cut_parent(parent, d, p, d / 22, 77);
  const CutResult b = breakage::cut_parent(parent, d, p, d / 22, 77);
  const CutResult c = breakage::cut_parent(parent, d, p, d / 22, 78);
  REQUIRE(a.cut);
  CHECK(a.requested_sizes == b.requested_sizes);
  CHECK(a.requested_sizes != c.requested_sizes);
  REQUIRE(a.fragments.size() == b.fragments.size());
  REQUIRE(a.fines.size() == b.fines.size());
  auto same = [](const CutPiece& x, const CutPiece& y) {
    if (x.volume != y.volume || x.sieve_size != y.sieve_size || x.seed != y.seed) return false;
    if (x.centroid.x != y.centroid.x || x.centroid.y != y.centroid.y || x.centroid.z != y.centroid.z) return false;
    if (x.polyhedron.faces != y.polyhedron.faces || x.polyhedron.vertices.size() != y.polyhedron.vertices.size())
      return false;
    for (std::size_t i = 0; i < x.polyhedron.vertices.size(); ++i)
      if (norm(x.polyhedron.vertices[i] - y.polyhedron.vertices[i]) != 0) return false;
    return true;
  };
  for (std::size_t i = 0; i < a.fragments.size(); ++i) CHECK(same(a.fragments[i], b.fragments[i]));
  for (std::size_t i = 0; i < a.fines.size(); ++i) CHECK(same(a.fines[i], b.fines[i]));
}

namespace {

// A unit cube as a cell: 8 vertices, 6 quads (CCW outward).
std::vector<Vec3> cube_vertices() {
  return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
}
std::vector<std::vector<int>> cube_faces() {
  return {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
}

}  // namespace

TEST_CASE("polyhedron_from_cell merges coplanar faces, edge points and near-duplicate vertices", "[cut_parent]") {
  std::vector<Vec3> v = cube_vertices();
  v.push_back({0.5, 0, 0});          // 8: inside edge 0-1
  v.push_back({1 + 1e-14, 1, 1});    // 9: a near-duplicate of 6
  std::vector<std::vector<int>> f = {{0, 3, 2, 1, 8}, {4, 5, 6}, {4, 6, 7}, {0, 8, 1, 5, 4},
                                     {2, 3, 7, 6},    {1, 2, 9, 5}, {0, 4, 7, 3}};
  ConvexPolyhedron p;
  REQUIRE(breakage::polyhedron_from_cell(v, f, p));
  CHECK(p.check().empty());
  CHECK(p.num_vertices() == 8);
  CHECK(p.num_faces() == 6);
  CHECK(p.num_edges() == 12);
  CHECK(mass_properties(p).volume == Approx(1.0).epsilon(1e-12));
  // A loop that is not closed (a face missing) is refused.
  f.pop_back();
  CHECK_FALSE(breakage::polyhedron_from_cell(v, f, p));
}

TEST_CASE("piece_from_cell: tiny faces, broken loops and flat slivers", "[cut_parent]") {
  namespace fr = oredem::fragmenter;
  const breakage::CutOptions o;
  auto from_fr = [](const fr::Polyhedron& q, std::vector<Vec3>& v, double& vol, Vec3& c) {
    v.clear();
    for (const auto& x : q.vertices) v.push_back({x[0], x[1], x[2]});
    fr::Point cc;
    fr::volume_centroid(q.vertices, q.faces, vol, cc);
    c = {cc[0], cc[1], cc[2]};
  };
  fr::Polyhedron cube;
  for (const Vec3& x : cube_vertices()) cube.vertices.push_back({x.x, x.y, x.z});
  cube.faces = cube_faces();
  std::vector<Vec3> v;
  double vol;
  Vec3 c;
  SECTION("a corner cut off 1e-9 deep: a triangle face of edges ~1e-9 stays a valid fragment") {
    const fr::Polyhedron q = fr::clip(cube, {{1, 1, 1}, 3 - 3e-9});
    REQUIRE(q.faces.size() == 7);
    from_fr(q, v, vol, c);
    CutPiece piece;
    REQUIRE(breakage::piece_from_cell(v, q.faces, vol, c, 0.1, o, piece));
    CHECK(piece.polyhedron.check().empty());
    CHECK(piece.volume == vol);
    CHECK(mass_properties(piece.polyhedron).volume == Approx(vol).epsilon(1e-8));
  }
  SECTION("faces that do not close fall back to the convex hull of the vertices") {
    from_fr(cube, v, vol, c);
    std::vector<std::vector<int>> f = cube.faces;
    f[1] = {4, 5, 6};  // the top face loses vertex 7: not closed
    CutPiece piece;
    bool used_hull = false;
    REQUIRE(breakage::piece_from_cell(v, f, vol, c, 0.1, o, piece, &used_hull));
    CHECK(used_hull);
    CHECK(piece.polyhedron.check().empty());
    CHECK(mass_properties(piece.polyhedron).volume == Approx(1.0));
  }
  SECTION("a flat sliver is a fine, its volume and size kept") {
    fr::Polyhedron t;
    t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1e-6}};
    t.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    from_fr(t, v, vol, c);
    REQUIRE(vol > 0);
    CutPiece piece;
    CHECK_FALSE(breakage::piece_from_cell(v, t.faces, vol, c, 0.1, o, piece));
    CHECK(piece.volume == vol);
    CHECK(piece.sieve_size > 0.1);
    CHECK(piece.polyhedron.vertices.empty());
  }
  SECTION("a flat cloud that no polyhedron fits is a fine") {
    v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<std::vector<int>> f = {{0, 1, 2, 3}, {3, 2, 1, 0}, {0, 1, 2}, {2, 3, 0}};
    CutPiece piece;
    breakage::CutOptions none = o;
    none.min_shape_factor = 0;
    CHECK_FALSE(breakage::piece_from_cell(v, f, 1e-3, {0.5, 0.5, 0}, 0.1, none, piece));
    CHECK(piece.volume == 1e-3);
  }
  SECTION("a cell below the minimum size is a fine") {
    from_fr(cube, v, vol, c);
    CutPiece piece;
    CHECK_FALSE(breakage::piece_from_cell(v, cube.faces, vol, c, 2.0, o, piece));
    CHECK(piece.sieve_size == Approx(1 + 1 / std::sqrt(3.0)));
  }
}

TEST_CASE("cut_parent: many parents of all four spec shapes, far from the origin too", "[cut_parent][robust]") {
  // Every cut partitions its parent (volume and first moment to round-off, see check_partition)
  // and every fragment is valid and accepted by a ShapeStore; the convex_hull fallback is counted.
  const double d = 0.02;
  const auto p = copper();
  int cuts = 0, fragments = 0, fallbacks = 0;
  ShapeStore store;
  for (int shape = 1; shape <= 4; ++shape)
    for (std::uint64_t s = 0; s < 25; ++s) {
      ConvexPolyhedron parent = generate_particle_shape(spec_particle_shape(shape), 300 + s);
      scale_to_sieve_size(parent, d);
      const Vec3 offset = s % 2 ? Vec3{5.0, 3.0, -2.0} : Vec3{};
      parent.transform(Quat{}, offset - mass_properties(parent).centroid);
      const CutResult r = breakage::cut_parent(parent, d, p, s % 3 ? d / 22 : d / 10, 40 + s);
      INFO("shape " << shape << " seed " << s);
      REQUIRE(r.cut);
      ++cuts;
      const MassProperties mp = mass_properties(parent);
      double volume = 0;
      Vec3 moment;
      for (const CutPiece* c : all_pieces(r)) {
        volume += c->volume;
        moment += c->volume * (c->centroid - offset);
      }
      CHECK(std::abs(volume - mp.volume) <= 1e-10 * mp.volume);
      CHECK(norm(moment - mp.volume * (mp.centroid - offset)) <= 1e-10 * mp.volume * d);
      for (const CutPiece& c : r.fragments) {
        CHECK(c.polyhedron.check().empty());
        PrincipalFrameChange f;
        store.add(c.polyhedron, &f);
        CHECK(f.volume == Approx(c.volume).epsilon(1e-8));
      }
      fragments += static_cast<int>(r.fragments.size());
      fallbacks += r.hull_fallbacks;
    }
  // The convex-hull fallback is a rescue for cells whose faces do not close: rare, never the rule.
  CHECK(cuts == 100);
  CHECK(fallbacks * 20 <= fragments);
}

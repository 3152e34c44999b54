// Host cut of one broken parent into fragments (BREAKAGE_MODEL.md sections 3-4). No CGAL here:
// the Laguerre cells come from oredem_fragmenter through its plain header, so this file may go
// through nvcc in a CUDA build.
#include "breakage/CutParent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

#include "breakage/Progeny.hpp"
#include "breakage/fragmenter/Fragmenter.hpp"
#include "core/SieveSize.hpp"

// Calibration (calibrated_cut below; spec section 4: "calibrate the seed radii so that the cells'
// sieve sizes follow the requested progeny").
//
// What is matched: the percent of the parent's volume in cells (fragments + fines) whose sieve
// size passes d/n, against the truncated progeny asked for (copper ore's primary progeny at r_b =
// 0.05, truncated at d/20 and renormalised: what every Tavares cut is asked for), at d/1.2, d/1.5,
// d/2, d/4 and d/10, as breakage/CutProgenyCheck measures it. The figure of merit is the error
// RELATIVE to the requested value at each point (the verification's t4 and t10 are 3.3 % and
// 0.73 % of a cut, where an error of 1 pp is 30-140 %): the mean of ln(got / requested)^2 with
// weight 2 at d/4 and d/10, 1 at d/1.2, d/1.5, d/2 and 0.3 at d/3, d/6, plus half the square of
// the worst of the five, plus a small penalty on more than 65 seeds a cut (the cost).
//
// Two kinds of parent (CutParentKind), calibrated apart: the same seeds cut a Laguerre cell
// differently from a generated shape (uncalibrated, a fragment parent gives 1.7-1.8x the
// requested passing d/4 where shape #1 gives 1.2x), and fragments are the parents of nearly all
// cuts once re-breakage starts (98 % at 3000 J/kg in the drop weight). "original": spec shape #1;
// "fragment": the largest cell of a first cut of shape #1, rescaled to sieve size d (the DEM cuts
// any particle born of a breakage as a fragment, engine/stages/Breakage.cpp).
//
// The levers, all deterministic functions of the requested sizes (the streams per parent are
// unchanged): the seed radii (radius_scale * s * (s/d)^(radius_exponent - 1)), the seed count's
// volume factor, and a pre-distortion of the request handed to draw_fragment_sizes: a weight on
// the mass of each progeny segment (ProgenyCorrection) and a tilt of the sizes within it
// (ProgenyTilt). The Laguerre cells move mass between segments (the cells of small seeds come out
// coarser than the seeds, those of mid-size seeds finer), so one radius scale cannot give d/4 and
// d/10 together (cases/verification/studies/PROGENY_HIGH_ENERGY.md, E2); the weights and tilts
// undo part of that transfer. Found by a Nelder-Mead search (common random numbers: the same parents and seeds at
// each trial; `oredem report cut-progeny --options/--correction/--tilt` evaluates one trial,
// `--calibrate N` does the plain fixed-point form of the weights' update) on parents and cut
// seeds from 1, x_min = d/22: 400 parents a trial (original), 500 (fragment). A radius multiplier
// by seed size on five knots did not improve on the power law and was dropped.
//
// Result, percent passing d/n (relative error), 1000 parents each, x_min = d/22; "old" is the
// previous single calibration (radius_scale 0.62, radius_exponent 1, volume_factor 1, no
// correction), the same for both kinds:
//   d/n                      1.2          1.5          2            4            10
//   requested                48.70        19.98        13.24        3.30         0.73
// calibration sample (parents from 1):
//   original, new            48.57 (-0%)  20.46 (+2%)  13.01 (-2%)  3.57 (+8%)   0.76 (+5%)
//   fragment, new            49.89 (+3%)  23.80 (+19%) 11.22 (-15%) 3.83 (+16%)  0.65 (-11%)
// check sample (parents from 20000, not used in the search; standard errors 1.1-1.3, 0.5,
// 0.3-0.4, 0.13, 0.03-0.04 pp):
//   original, old            47.32 (-3%)  20.18 (+1%)  10.82 (-18%) 3.89 (+18%)  0.54 (-25%)
//   original, new            47.33 (-3%)  20.43 (+2%)  12.34 (-7%)  3.35 (+2%)   0.73 (+1%)
//   fragment, old            43.42 (-11%) 22.96 (+15%) 14.57 (+10%) 5.53 (+68%)  0.48 (-33%)
//   fragment, new            48.25 (-1%)  23.39 (+17%) 10.74 (-19%) 3.83 (+16%)  0.66 (-9%)
// Reported, not matched (check sample, new / old): d/3 requested 7.42: original 6.38 / 6.17,
// fragment 6.24 / 8.57; d/6 2.16: 1.90 / 2.12, 2.04 / 2.81; d/15 0.30: 0.16 / 0.10, 0.13 / 0.07;
// d/20 (the truncation, requested 0): 0.04 / 0.03. The fine end below d/10 stays coarse (d/15
// -50 to -60 %): a segment's weight sets its mass, not where in it the cells fall.
// What is left for fragment parents: +17 % at d/1.5 with -19 % at d/2 (the second-largest cell
// of a fragment comes out too small: mass from [d/1.5, d/1.2] lands in [d/2, d/1.5]); no setting of
// these levers found did better at both without losing d/4 (the search's compromise).
// Cost: about 65 (original) and 71 (fragment) seeds a cut against 48 (x_min = d/22), the time a
// cut 1.2 -> 1.6 ms (original) and 1.55 -> 2.0 ms (fragment) in the report on the shared machine;
// at x_min = d/15 (BM_Breakage's setting) 1.45 -> 1.9 and 1.8 -> 1.9 ms.
// Shapes #2-#4 and the fragments of them (not calibrated; `oredem report cut-progeny --shape N
// [--parent fragment]`), 400 parents from 20000, relative error at d/1.2, d/1.5, d/2, d/4, d/10:
//   relative error at            d/1.2   d/1.5   d/2     d/4     d/10     (old calibration)
//   #2 original                 +20 %   +44 %   +17 %   +26 %   +12 %    (+18 +42 +9 +42 -12)
//   #2 fragment                  +8 %   +20 %   -18 %   +19 %   -11 %    (+3 +28 +20 +87 -26)
//   #3 original                  +6 %   +52 %   +57 %  +110 %   -13 %    (+3 +43 +41 +138 -54)
//   #3 fragment                  +0 %   +25 %    -0 %   +55 %    -4 %    (-9 +28 +27 +112 -39)
//   #4 original                 -12 %   +15 %   +28 %   +68 %    -1 %    (-14 +11 +13 +88 -35)
//   #4 fragment                 +15 %   +23 %    -9 %   +43 %    -5 %    (+5 +29 +24 +105 -33)
// Better than before at d/4 and d/10 for every shape, worse at d/2 for the originals of #3 and #4;
// shapes #2-#4 would need their own calibration (the DEM has no shape kind for it: a case of
// such shapes gets shape #1's).
// Volumes and mass: the cells partition the parent whatever the seeds (volumes of fragments
// plus fines sum to the parent's to round-off); the weights and tilts change which sizes are
// drawn, not the partition. Packing: 16 tries per seed sphere (kept from the previous calibration,
// which chose it over 64 for the time in pack_seed_spheres; not searched here). Some of the
// seeds, small ones, own no cell (hidden by larger overlapping spheres): part of the calibration.
// Only copper ore was calibrated (the other ores' primary progenies have t10 1.3-2.1 %, r_b 0.05).

namespace oredem::breakage {
namespace {

// splitmix64: independent streams (sizes, packing) from one seed, no global state.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double bbox_diagonal(const std::vector<Vec3>& v) {
  if (v.empty()) return 0;
  Vec3 lo = v[0], hi = v[0];
  for (const Vec3& p : v)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return norm(hi - lo);
}

Vec3 newell_normal(const std::vector<Vec3>& v, const std::vector<int>& loop) {
  Vec3 n;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec3& a = v[loop[i]];
    const Vec3& b = v[loop[(i + 1) % loop.size()]];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Volume of a ConvexPolyhedron (fan of each face against the vertex mean).
double polyhedron_volume(const ConvexPolyhedron& p) {
  Vec3 c0;
  for (const Vec3& v : p.vertices) c0 += v;
  c0 = c0 / static_cast<double>(p.vertices.size());
  double v6 = 0;
  for (const auto& f : p.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      v6 += dot(p.vertices[f[0]] - c0, cross(p.vertices[f[i]] - c0, p.vertices[f[i + 1]] - c0));
  return v6 / 6.0;
}

fragmenter::Polyhedron to_fragmenter(const ConvexPolyhedron& p) {
  fragmenter::Polyhedron out;
  out.vertices.reserve(p.vertices.size());
  for (const Vec3& v : p.vertices) out.vertices.push_back({v.x, v.y, v.z});
  out.faces = p.faces;
  return out;
}

}  // namespace

const CutCalibration& calibrated_cut(CutParentKind kind) {
  // See the calibration note at the top of this file.
  static const CutCalibration original{
      0.6287, 1.008, 0.9833, {1, 1.101, 0.4935, 1.836, 0.1735, 1.038, 1.038, 1.038}, {0, 0, 0, 0, 0, 0, 0, 0}};
  static const CutCalibration fragment{
      0.7001, 1.280, 0.7292, {1, 3.216, 1.105, 4.124, 1.550, 2.034, 2.034, 2.034}, {0, 0.920, -0.091, 0.939, -0.051, 0, 0, 0}};
  return kind == CutParentKind::fragment ? fragment : original;
}


bool polyhedron_from_cell(const std::vector<Vec3>& in_vertices, const std::vector<std::vector<int>>& in_faces,
                          ConvexPolyhedron& out) {
  const double diag = bbox_diagonal(in_vertices);
  if (!(diag > 0) || in_faces.size() < 4) return false;
  const double merge_tol = 1e-10 * diag, plane_tol = 1e-10 * diag;

  // 1. Near-duplicate vertices merged (first one kept).
  const int nv = static_cast<int>(in_vertices.size());
  std::vector<int> rep(nv);
  std::vector<Vec3> verts;
  verts.reserve(nv);
  for (int i = 0; i < nv; ++i) {
    rep[i] = -1;
    for (int j = 0; j < static_cast<int>(verts.size()); ++j)
      if (norm2(in_vertices[i] - verts[j]) <= merge_tol * merge_tol) {
        rep[i] = j;
        break;
      }
    if (rep[i] < 0) {
      rep[i] = static_cast<int>(verts.size());
      verts.push_back(in_vertices[i]);
    }
  }
  std::vector<std::vector<int>> loops;
  loops.reserve(in_faces.size());
  for (const auto& f : in_faces) {
    std::vector<int> l;
    l.reserve(f.size());
    for (int v : f) {
      if (v < 0 || v >= nv) return false;
      const int r = rep[v];
      if (l.empty() || l.back() != r) l.push_back(r);
    }
    while (l.size() > 1 && l.front() == l.back()) l.pop_back();
    if (l.size() >= 3) loops.push_back(std::move(l));
  }
  const int nf = static_cast<int>(loops.size());
  if (nf < 4) return false;

  // 2. Unit normals and offsets of the loops; directed edges (sorted keys) -> face.
  std::vector<Vec3> n(nf);
  std::vector<double> d(nf);
  for (int f = 0; f < nf; ++f) {
    const Vec3 nn = newell_normal(verts, loops[f]);
    const double len = norm(nn);
    if (!(len > 0)) return false;
    n[f] = nn / len;
    Vec3 c;
    for (int v : loops[f]) c += verts[v];
    d[f] = dot(n[f], c / static_cast<double>(loops[f].size()));
  }
  std::vector<std::pair<std::uint64_t, int>> edge_face;  // (from << 32 | to, face)
  for (int f = 0; f < nf; ++f)
    for (std::size_t i = 0; i < loops[f].size(); ++i)
      edge_face.emplace_back(edge_key(loops[f][i], loops[f][(i + 1) % loops[f].size()]), f);
  std::sort(edge_face.begin(), edge_face.end());
  for (std::size_t i = 1; i < edge_face.size(); ++i)
    if (edge_face[i].first == edge_face[i - 1].first) return false;  // an edge used twice one way
  auto twin = [&](std::uint64_t key) {
    const std::uint64_t t = (key << 32) | (key >> 32);
    const auto it = std::lower_bound(edge_face.begin(), edge_face.end(), std::make_pair(t, -1));
    return it != edge_face.end() && it->first == t ? it->second : -1;
  };

  // 3. Coplanar neighbours merged (every vertex of each within plane_tol of the other's plane).
  std::vector<int> group(nf);
  for (int f = 0; f < nf; ++f) group[f] = f;
  auto coplanar = [&](int f, int g) {
    if (dot(n[f], n[g]) < 1 - 1e-6) return false;  // quick reject: clearly not parallel
    for (int v : loops[g])
      if (std::abs(dot(n[f], verts[v]) - d[f]) > plane_tol) return false;
    for (int v : loops[f])
      if (std::abs(dot(n[g], verts[v]) - d[g]) > plane_tol) return false;
    return true;
  };
  std::vector<int> twin_face(edge_face.size());
  bool merged_any = false;
  for (std::size_t i = 0; i < edge_face.size(); ++i) {
    const int f = edge_face[i].second, g = twin(edge_face[i].first);
    if (g < 0) return false;  // not closed
    twin_face[i] = g;
    if (f < g && find(group, f) != find(group, g) && coplanar(f, g)) {
      group[find(group, f)] = find(group, g);
      merged_any = true;
    }
  }

  // 4. The boundary loop of each group of merged faces (its directed edges whose twin lies in
  // another group), chained.
  std::vector<std::vector<int>> faces;
  if (!merged_any) {
    faces = std::move(loops);
  } else {
    std::map<int, std::map<int, int>> next;  // group -> (from -> to); rare, so a map is fine
    for (std::size_t i = 0; i < edge_face.size(); ++i) {
      const int g = find(group, edge_face[i].second);
      if (find(group, twin_face[i]) == g) continue;
      const int from = static_cast<int>(edge_face[i].first >> 32), to = static_cast<int>(edge_face[i].first & 0xffffffffu);
      if (!next[g].emplace(from, to).second) return false;  // not a simple loop
    }
    for (auto& [g, succ] : next) {
      std::vector<int> loop{succ.begin()->first};
      while (true) {
        const auto it = succ.find(loop.back());
        if (it == succ.end()) return false;
        if (it->second == loop.front()) break;
        loop.push_back(it->second);
        if (loop.size() > succ.size()) return false;
      }
      if (loop.size() != succ.size()) return false;  // a face with a hole
      faces.push_back(std::move(loop));
    }
  }

  // 5. Vertices in fewer than three faces (inside an edge or a face) dropped from the loops.
  std::vector<int> count(verts.size(), 0);
  for (const auto& f : faces)
    for (int v : f) ++count[v];
  for (auto& f : faces) {
    f.erase(std::remove_if(f.begin(), f.end(), [&](int v) { return count[v] < 3; }), f.end());
    if (f.size() < 3) return false;
  }

  // 6. Compact vertices, normals, offsets (max over the face's vertices), edges.
  std::vector<int> id(verts.size(), -1);
  out = ConvexPolyhedron{};
  out.vertices.reserve(verts.size());
  for (auto& f : faces)
    for (int& v : f) {
      if (id[v] < 0) {
        id[v] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(verts[v]);
      }
      v = id[v];
    }
  out.faces = std::move(faces);
  const int F = out.num_faces(), V = out.num_vertices();
  out.face_normals.reserve(F);
  out.face_offsets.reserve(F);
  std::vector<std::uint64_t> directed;
  for (const auto& f : out.faces) {
    const Vec3 nn = newell_normal(out.vertices, f);
    const double len = norm(nn);
    if (!(len > 0)) return false;
    const Vec3 u = nn / len;
    double off = -std::numeric_limits<double>::infinity();
    for (int v : f) off = std::max(off, dot(u, out.vertices[v]));
    out.face_normals.push_back(u);
    out.face_offsets.push_back(off);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const int a = f[i], b = f[(i + 1) % f.size()];
      directed.push_back(edge_key(a, b));
      if (a < b) out.edges.push_back({a, b});
    }
  }

  // 7. What ConvexPolyhedron::check() tests, on flat arrays (check() itself builds maps, a cost
  // that shows in a cut's profile): Euler, every directed edge once with its twin, every vertex in three
  // faces or more, faces planar and every vertex inside every face plane within 1e-9 of the
  // bounding-box diagonal; and a positive volume.
  if (V - out.num_edges() + F != 2) return false;
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size(); ++i) {
    if (i > 0 && directed[i] == directed[i - 1]) return false;
    const std::uint64_t t = (directed[i] << 32) | (directed[i] >> 32);
    if (!std::binary_search(directed.begin(), directed.end(), t)) return false;
  }
  if (directed.size() != 2 * out.edges.size()) return false;
  std::vector<int> faces_of(V, 0);
  for (const auto& f : out.faces)
    for (int v : f) ++faces_of[v];
  for (int c : faces_of)
    if (c < 3) return false;
  const double tol = 1e-9 * out.bounding_box_diagonal();
  for (int f = 0; f < F; ++f) {
    for (int v : out.faces[f])
      if (std::abs(dot(out.face_normals[f], out.vertices[v]) - out.face_offsets[f]) > tol) return false;
    for (int v = 0; v < V; ++v)
      if (dot(out.face_normals[f], out.vertices[v]) > out.face_offsets[f] + tol) return false;
  }
  return polyhedron_volume(out) > 0;
}

std::vector<double> draw_fragment_sizes(const TruncatedProgenyDistribution& progeny, double parent_size,
                                        double parent_volume, double volume_factor, std::uint64_t seed,
                                        const ProgenyCorrection* correction, const ProgenyTilt* tilt) {
  std::vector<double> sizes;
  // A zero truncation (r_b = 0 and no x_min) would make the finest class reach size 0: its
  // lower edge is floored at 1e-3 d (the finest class takes all the volume left, so no mass is
  // dropped, it is only drawn a little coarser).
  const double x_min = std::max(progeny.min_size, 1e-3 * parent_size);
  if (!(x_min < parent_size) || !(parent_volume > 0) || !(volume_factor > 0)) return sizes;
  // Size classes: the distribution's points inside (x_min, d), coarse to fine.
  // segment[c]: the progeny segment (between points k and k + 1) class c lies in.
  std::vector<double> edges{parent_size};
  std::vector<int> segment{0};
  for (int k = 1; k < ProgenyDistribution::kNumPoints; ++k)
    if (progeny.full.size[k] > x_min && progeny.full.size[k] < parent_size) {
      edges.push_back(progeny.full.size[k]);
      segment.push_back(k);
    }
  edges.push_back(x_min);
  const int nc = static_cast<int>(edges.size()) - 1;
  std::vector<double> fraction(nc);
  for (int c = 0; c < nc; ++c) {
    fraction[c] = std::max(0.0, progeny.cumulative_passing(edges[c]) - progeny.cumulative_passing(edges[c + 1])) / 100.0;
    if (correction) fraction[c] *= (*correction)[std::min<int>(segment[c], static_cast<int>(correction->size()) - 1)];
  }
  // Within class [a, b] the mass is uniform in ln s, so the number density is ~ s^-3 per ln s:
  // s = (a^-3 - u (a^-3 - b^-3))^(-1/3), and E[s^3] = ln(b/a) / ((a^-3 - b^-3) / 3).
  std::mt19937_64 rng(mix(seed));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double rest_volume = parent_volume, rest_fraction = 0;
  for (double f : fraction) rest_fraction += f;
  for (int c = 0; c < nc; ++c) {
    const double b = edges[c], a = edges[c + 1];
    const double ia3 = 1.0 / (a * a * a), ib3 = 1.0 / (b * b * b);
    // A tilt tau (ProgenyTilt) makes the mass density in ln s ~ s^tau within the class: number
    // density ~ s^(q - 1), q = tau - 3, s = (a^q + u (b^q - a^q))^(1/q),
    // E[s^3] = ((b^tau - a^tau) / tau) / ((b^q - a^q) / q). tau = 0 is the plain case above;
    // tau = 3 (q = 0) is the limit s = a (b / a)^u, E[s^3] = ((b^3 - a^3) / 3) / ln(b / a).
    const double tau = tilt ? (*tilt)[std::min<int>(segment[c], static_cast<int>(tilt->size()) - 1)] : 0.0;
    const double q = tau - 3.0;
    const bool log_uniform = std::abs(q) < 1e-9, tilted = tau != 0.0 && !log_uniform;
    const double aq = tilted ? std::pow(a, q) : 0.0, bq = tilted ? std::pow(b, q) : 0.0;
    const double mean_s3 = log_uniform ? ((b * b * b - a * a * a) / 3.0) / std::log(b / a)
                           : tilted    ? ((std::pow(b, tau) - std::pow(a, tau)) / tau) / ((bq - aq) / q)
                                       : std::log(b / a) / ((ia3 - ib3) / 3.0);
    const double share = rest_fraction > 0 ? std::min(1.0, fraction[c] / rest_fraction) : 1.0;
    rest_fraction -= fraction[c];
    const double target = std::max(0.0, rest_volume) * (c + 1 == nc ? 1.0 : share);
    const double expected = target / (volume_factor * mean_s3);
    double whole = std::floor(expected);
    if (u01(rng) < expected - whole) whole += 1;
    for (int i = 0; i < static_cast<int>(whole); ++i) {
      const double u = u01(rng);
      const double s = log_uniform ? a * std::pow(b / a, u)
                       : tilted    ? std::pow(aq + u * (bq - aq), 1.0 / q)
                                   : std::pow(ia3 - u * (ia3 - ib3), -1.0 / 3.0);
      sizes.push_back(s);
      rest_volume -= volume_factor * s * s * s;
    }
  }
  return sizes;
}

bool piece_from_cell(const std::vector<Vec3>& vertices, const std::vector<std::vector<int>>& faces, double volume,
                     const Vec3& centroid, double min_size, const CutOptions& options, CutPiece& piece,
                     bool* used_hull) {
  if (used_hull) *used_hull = false;
  piece.volume = volume;
  piece.centroid = centroid;
  piece.sieve_size = vertices.size() >= 2 ? sieve_size(vertices) : 0.0;
  piece.polyhedron = ConvexPolyhedron{};
  const double s3 = piece.sieve_size * piece.sieve_size * piece.sieve_size;
  if (!(piece.sieve_size >= min_size) || !(volume >= options.min_shape_factor * s3) || !(volume > 0)) {
    // Tracked fines: no polyhedron, but the inertia of the cell's faces (outward loops).
    try {
      ConvexPolyhedron loops;
      loops.vertices = vertices;
      loops.faces = faces;
      piece.unit_inertia = mass_properties(loops).inertia;
    } catch (const std::exception&) {
      piece.unit_inertia = Eigen::Matrix3d::Zero();
    }
    return false;
  }
  if (polyhedron_from_cell(vertices, faces, piece.polyhedron)) return true;
  try {
    piece.polyhedron = convex_hull(vertices);
    if (piece.polyhedron.check().empty() && polyhedron_volume(piece.polyhedron) > 0) {
      if (used_hull) *used_hull = true;
      return true;
    }
  } catch (const std::exception&) {
  }
  piece.polyhedron = ConvexPolyhedron{};
  return false;
}

CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const TavaresParameters& p, double min_size,
                     std::uint64_t seed) {
  return cut_parent(parent, parent_size, p, min_size, seed, CutOptions{});
}

CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const TavaresParameters& p, double min_size,
                     std::uint64_t seed, const CutOptions& options) {
  return cut_parent(parent, parent_size, make_progeny_distribution(p, parent_size, primary_t10(p)),
                    p.min_breakage_ratio, min_size, seed, options);
}

CutResult cut_parent(const ConvexPolyhedron& parent, double parent_size, const ProgenyDistribution& full_progeny,
                     double min_breakage_ratio, double min_size, std::uint64_t seed, const CutOptions& options) {
  CutResult result;
  // Truncated at r_b d alone: a truncation at x_min as well would take the progeny between r_b d
  // and x_min away and renormalise, making every breakage coarser as x_min grows (a 22% lower
  // primary t4 at x_min = d/10 than at d/22), where those cells belong in the tracked fines.
  result.truncation_size = min_breakage_ratio * parent_size;
  if (!(result.truncation_size < parent_size) || !(min_size < parent_size) || parent.num_faces() < 4) return result;
  const TruncatedProgenyDistribution progeny = truncate_progeny(full_progeny, result.truncation_size);
  const double parent_volume = polyhedron_volume(parent);
  if (!(parent_volume > 0)) return result;

  const CutCalibration& calibration = calibrated_cut(options.parent);
  const double volume_factor = options.volume_factor.value_or(calibration.volume_factor) * parent_volume /
                               (parent_size * parent_size * parent_size);
  // Fragment sizes; a draw of fewer than two seeds (possible for a coarse progeny) is redrawn
  // from the next stream, a few times at most.
  const ProgenyCorrection& correction =
      options.correction ? *options.correction : calibration.correction;
  const ProgenyTilt& tilt = options.tilt ? *options.tilt : calibration.tilt;
  for (std::uint64_t attempt = 0; attempt < 16 && result.requested_sizes.size() < 2; ++attempt)
    result.requested_sizes =
        draw_fragment_sizes(progeny, parent_size, parent_volume, volume_factor, mix(seed) + attempt, &correction, &tilt);
  if (result.requested_sizes.size() < 2) {
    result.requested_sizes.clear();
    return result;
  }

  // Seed spheres packed and tessellated. With the calibrated, overlapping radii about a fifth of
  // the seeds, small ones, are hidden (own no cell); rarely (about 1 parent in 100) only one seed
  // is left, and the packing is then redone with radii shrunk by 0.8 (at most three times).
  const fragmenter::Polyhedron fparent = to_fragmenter(parent);
  std::vector<fragmenter::Cell> cells;
  std::vector<double> radii(result.requested_sizes.size());
  double scale = options.radius_scale.value_or(calibration.radius_scale);
  const double radius_exponent = options.radius_exponent.value_or(calibration.radius_exponent);
  for (int attempt = 0; attempt < 4 && cells.size() < 2; ++attempt, scale *= 0.8) {
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const double s = result.requested_sizes[i];
      radii[i] = scale * s * std::pow(s / parent_size, radius_exponent - 1.0);
    }
    const std::vector<fragmenter::Point> centres =
        fragmenter::pack_seed_spheres(fparent, radii, mix(seed ^ 0x5bd1e995ULL) + attempt, options.max_tries);
    cells = fragmenter::laguerre_cells(fparent, centres, radii);
  }
  if (cells.size() < 2) {
    result.requested_sizes.clear();
    return result;
  }

  std::vector<Vec3> verts;
  for (const fragmenter::Cell& c : cells) {
    verts.clear();
    for (const auto& v : c.vertices) verts.push_back({v[0], v[1], v[2]});
    CutPiece piece;
    bool used_hull = false;
    const bool fragment = piece_from_cell(verts, c.faces, c.volume, {c.centroid[0], c.centroid[1], c.centroid[2]},
                                          min_size, options, piece, &used_hull);
    piece.seed = c.seed;
    result.hull_fallbacks += used_hull ? 1 : 0;
    (fragment ? result.fragments : result.fines).push_back(std::move(piece));
  }
  result.cut = true;
  return result;
}

}  // namespace oredem::breakage

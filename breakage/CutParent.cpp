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

// Calibration (CutOptions defaults: radius_scale 0.62, radius_exponent 1, volume_factor 1,
// max_tries 16). Found by a scan (today `oredem report cut-progeny --options RS,GAMMA,VF`): 200
// primary breakages of spec shape #1 (copper ore, t10 = 1.9 %) per setting, when the progeny was
// still truncated at max(x_min, r_b d), at x_min = d/10 and at x_min = d/22 (truncation d/20); the
// mass-weighted cumulative sieve-size distribution of all cells (fragments + fines) compared with
// the requested truncated progeny at the t-series points above the truncation; the figure of
// merit was the worst deviation in percentage points over both settings.
//  - volume_factor: the cells' volume / sieve size^3 is 0.32-0.47 (per requested size), close to the
//    parent's own (shape #1: 0.40), so seeds are counted with the parent's V / d^3 (factor 1;
//    0.75 and 1.25 were worse). Fixed first.
//  - radius_scale: the result is steep in it. Small seed spheres leave gaps that the Laguerre
//    cells of the small seeds take (radius_scale 0.4: the fine end is 30-40 pp too fine); large
//    ones overlap until small seeds are hidden and their volume goes to the coarse cells (0.7: the
//    top point 20 pp too coarse). With 64 packing tries the best was 0.55 (worst 4-5.6 pp); with
//    16 tries (less time in pack_seed_spheres, which was 18 % of a cut) 0.62 gives worst 1.9, 2.8
//    and 2.4 pp on three independent samples of 200 breakages (0.60: 3.9, 2.4, 5.9 pp).
//  - radius_exponent (radius ~ s^gamma): 1.3 and 1.6 were worse at every radius_scale tried.
// Check on a sample not used for the choice (the [psd] test, 100 breakages from seed 20000),
// percent passing d/1.2, d/1.5, d/2, d/4, d/10 requested -> got (the same at every x_min up to
// d/10 now that the truncation is r_b d = d/20):
//   48.7 -> 47.5, 20.0 -> 21.2, 13.2 -> 10.4, 3.3 -> 3.9, 0.73 -> 0.51
// Shapes #2-#4 (not calibrated; `oredem report cut-progeny` prints them, measured then):
// within 10 pp but barely: the flat #2 worst (+9.4 pp at d/1.5, +9.4 at d/1.2: too fine),
// #3 +8.6 pp at d/1.5, #4 -6.0 pp at d/1.2 (too coarse).
// About 20 % of the seeds are hidden at these settings (17 seeds give about 14 cells at d/10,
// 51 give 36 at d/22); that is part of the calibration, not a loss: the cells still partition
// the parent. Only shape #1 and copper ore were calibrated; the other materials' progenies (all
// with t10 of 1.3-2.1 %) were not checked.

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
                                        double parent_volume, double volume_factor, std::uint64_t seed) {
  std::vector<double> sizes;
  // A zero truncation (r_b = 0 and no x_min) would make the finest class reach size 0: its
  // lower edge is floored at 1e-3 d (the finest class takes all the volume left, so no mass is
  // dropped, it is only drawn a little coarser).
  const double x_min = std::max(progeny.min_size, 1e-3 * parent_size);
  if (!(x_min < parent_size) || !(parent_volume > 0) || !(volume_factor > 0)) return sizes;
  // Size classes: the distribution's points inside (x_min, d), coarse to fine.
  std::vector<double> edges{parent_size};
  for (int k = 1; k < ProgenyDistribution::kNumPoints; ++k)
    if (progeny.full.size[k] > x_min && progeny.full.size[k] < parent_size) edges.push_back(progeny.full.size[k]);
  edges.push_back(x_min);
  const int nc = static_cast<int>(edges.size()) - 1;
  std::vector<double> fraction(nc);
  for (int c = 0; c < nc; ++c)
    fraction[c] = std::max(0.0, progeny.cumulative_passing(edges[c]) - progeny.cumulative_passing(edges[c + 1])) / 100.0;
  // Within class [a, b] the mass is uniform in ln s, so the number density is ~ s^-3 per ln s:
  // s = (a^-3 - u (a^-3 - b^-3))^(-1/3), and E[s^3] = ln(b/a) / ((a^-3 - b^-3) / 3).
  std::mt19937_64 rng(mix(seed));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double rest_volume = parent_volume, rest_fraction = 0;
  for (double f : fraction) rest_fraction += f;
  for (int c = 0; c < nc; ++c) {
    const double b = edges[c], a = edges[c + 1];
    const double ia3 = 1.0 / (a * a * a), ib3 = 1.0 / (b * b * b);
    const double mean_s3 = std::log(b / a) / ((ia3 - ib3) / 3.0);
    const double share = rest_fraction > 0 ? std::min(1.0, fraction[c] / rest_fraction) : 1.0;
    rest_fraction -= fraction[c];
    const double target = std::max(0.0, rest_volume) * (c + 1 == nc ? 1.0 : share);
    const double expected = target / (volume_factor * mean_s3);
    double whole = std::floor(expected);
    if (u01(rng) < expected - whole) whole += 1;
    for (int i = 0; i < static_cast<int>(whole); ++i) {
      const double s = std::pow(ia3 - u01(rng) * (ia3 - ib3), -1.0 / 3.0);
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

  const double volume_factor = options.volume_factor * parent_volume / (parent_size * parent_size * parent_size);
  // Fragment sizes; a draw of fewer than two seeds (possible for a coarse progeny) is redrawn
  // from the next stream, a few times at most.
  for (std::uint64_t attempt = 0; attempt < 16 && result.requested_sizes.size() < 2; ++attempt)
    result.requested_sizes =
        draw_fragment_sizes(progeny, parent_size, parent_volume, volume_factor, mix(seed) + attempt);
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
  double scale = options.radius_scale;
  for (int attempt = 0; attempt < 4 && cells.size() < 2; ++attempt, scale *= 0.8) {
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const double s = result.requested_sizes[i];
      radii[i] = scale * s * std::pow(s / parent_size, options.radius_exponent - 1.0);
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

// Brute-force exact reference (tests/reference/reference.h): CGAL Epeck on every box-overlapping
// triangle pair, plus exact ray-parity containment of surface sample points, per closed shell
// (connected components found here by welding exact positions, not by geometry/mesh_topology).
#include "tests/reference/reference.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "geometry/error.h"

namespace ofs {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using T3 = K::Triangle_3;

// The triangles of a solid's closed shells, for containment.
struct Closed {
  std::vector<T3> tris;
  std::vector<CGAL::Bbox_3> boxes;
  CGAL::Bbox_3 box;
};

struct Solid {
  std::vector<P3> verts;
  std::vector<T3> tris;
  std::vector<CGAL::Bbox_3> boxes;
  std::vector<P3> samples;  // of its closed shells' triangles: vertices, edge midpoints, centroids
  CGAL::Bbox_3 box;
  bool closed = false;                 // the whole part (as the caller states it): rule (b)
  Closed solid;                        // its closed shells' triangles (the whole part's when it is closed)
  std::vector<unsigned> tri_shell;     // per triangle: its shell (connected component) id
  std::vector<unsigned> sample_shell;  // per sample: the shell it lies on
};

// Closed-shell flag per kept triangle (tri: index triples of the non-degenerate triangles,
// positions pos): vertices at equal exact positions are one, triangles sharing an edge are one
// shell, and a shell is closed when each of its edges has exactly two triangles.
std::vector<bool> closed_shell_flags(const std::vector<std::array<unsigned, 3>>& tri,
                                     const std::vector<glm::dvec3>& pos, std::vector<unsigned>* shell = nullptr) {
  std::map<std::tuple<double, double, double>, unsigned> ids;
  std::vector<unsigned> id(pos.size());
  for (std::size_t i = 0; i < pos.size(); ++i)
    id[i] = ids.emplace(std::make_tuple(pos[i].x, pos[i].y, pos[i].z), unsigned(ids.size())).first->second;
  std::vector<unsigned> root(tri.size());
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](unsigned x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  std::map<std::pair<unsigned, unsigned>, std::vector<unsigned>> edge_tris;
  for (unsigned f = 0; f < tri.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      unsigned a = id[tri[f][k]], b = id[tri[f][(k + 1) % 3]];
      if (a > b) std::swap(a, b);
      edge_tris[{a, b}].push_back(f);
    }
  for (const auto& e : edge_tris)
    for (unsigned f : e.second) root[find(f)] = find(e.second.front());
  std::vector<bool> open_root(tri.size(), false);
  for (const auto& e : edge_tris)
    if (e.second.size() != 2) open_root[find(e.second.front())] = true;
  std::vector<bool> closed(tri.size());
  for (unsigned f = 0; f < tri.size(); ++f) closed[f] = !open_root[find(f)];
  if (shell) {
    shell->resize(tri.size());
    for (unsigned f = 0; f < tri.size(); ++f) (*shell)[f] = find(f);
  }
  return closed;
}

Solid make_solid(const Part& part, const glm::dvec3& t) {
  Solid s;
  s.closed = part.info.closed;
  const V3 off(t.x, t.y, t.z);
  const std::vector<glm::dvec3> world = part.world_vertices_at_rest();
  for (const auto& v : world) s.verts.push_back(P3(v.x, v.y, v.z) + off);
  std::vector<std::array<unsigned, 3>> kept;
  for (const auto& tr : part.mesh.triangles) {
    const P3 &a = s.verts[tr.x], &b = s.verts[tr.y], &c = s.verts[tr.z];
    if (CGAL::collinear(a, b, c)) continue;
    kept.push_back({tr.x, tr.y, tr.z});
    s.tris.emplace_back(a, b, c);
    s.boxes.push_back(s.tris.back().bbox());
    s.box += s.boxes.back();
  }
  std::vector<bool> in_closed = closed_shell_flags(kept, world, &s.tri_shell);
  if (s.closed) in_closed.assign(kept.size(), true);
  std::set<std::pair<unsigned, unsigned>> edges;
  std::map<unsigned, unsigned> verts;  // vertex -> its shell
  for (std::size_t f = 0; f < kept.size(); ++f) {
    if (!in_closed[f]) continue;
    const T3& tr = s.tris[f];
    s.solid.tris.push_back(tr);
    s.solid.boxes.push_back(s.boxes[f]);
    s.solid.box += s.boxes[f];
    s.samples.push_back(CGAL::centroid(tr[0], tr[1], tr[2]));
    s.sample_shell.push_back(s.tri_shell[f]);
    for (int k = 0; k < 3; ++k) {
      unsigned i = kept[f][k], j = kept[f][(k + 1) % 3];
      verts.emplace(i, s.tri_shell[f]);
      if (i > j) std::swap(i, j);
      if (edges.insert({i, j}).second) {
        s.samples.push_back(CGAL::midpoint(s.verts[i], s.verts[j]));
        s.sample_shell.push_back(s.tri_shell[f]);
      }
    }
  }
  for (const auto& [i, sh] : verts) {
    s.samples.push_back(s.verts[i]);
    s.sample_shell.push_back(sh);
  }
  return s;
}

bool boxes_overlap(const CGAL::Bbox_3& a, const CGAL::Bbox_3& b) { return CGAL::do_overlap(a, b); }

bool in_relative_interior(const T3& t, const P3& p) {
  return !CGAL::collinear(t[0], t[1], p) && !CGAL::collinear(t[1], t[2], p) && !CGAL::collinear(t[2], t[0], p);
}

// (a) and (b) for one pair known to touch. Returns true if the pair shows penetration.
bool pair_penetrates(const T3& a, const T3& b, bool both_closed) {
  const bool coplanar = CGAL::coplanar(a[0], a[1], a[2], b[0]) && CGAL::coplanar(a[0], a[1], a[2], b[1]) &&
                        CGAL::coplanar(a[0], a[1], a[2], b[2]);
  const auto res = CGAL::intersection(a, b);
  if (!res) return false;
  if (!coplanar) {
    const K::Segment_3* s = boost::get<K::Segment_3>(&*res);
    if (!s || s->is_degenerate()) return false;
    const P3 m = CGAL::midpoint(s->source(), s->target());
    return in_relative_interior(a, m) && in_relative_interior(b, m);
  }
  if (!both_closed) return false;
  const V3 na = CGAL::cross_product(a[1] - a[0], a[2] - a[0]);
  const V3 nb = CGAL::cross_product(b[1] - b[0], b[2] - b[0]);
  if (!(na * nb > 0)) return false;  // opposite orientation: resting contact
  if (const T3* t = boost::get<T3>(&*res)) return !t->is_degenerate();
  if (const auto* poly = boost::get<std::vector<P3>>(&*res)) return poly->size() >= 3;
  return false;  // a point or a segment: no area
}

// Conservative slab test of a ray (origin o, direction d, doubles) against a box.
bool ray_may_hit(const double o[3], const double d[3], const CGAL::Bbox_3& b) {
  double lo = 0.0, hi = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double pad = 1e-9 * (std::abs(b.min(k)) + std::abs(b.max(k)) + std::abs(o[k])) + 1e-300;
    const double t0 = (b.min(k) - pad - o[k]) / d[k], t1 = (b.max(k) + pad - o[k]) / d[k];
    lo = std::max(lo, std::min(t0, t1));
    hi = std::min(hi, std::max(t0, t1));
  }
  return lo <= hi * (1 + 1e-9) + 1e-12;
}

// Strictly inside the closed solid s (exact). On the surface -> false.
bool strictly_inside(const Closed& s, const P3& p) {
  const CGAL::Bbox_3 pb = p.bbox();
  if (!boxes_overlap(pb, s.box)) return false;
  for (std::size_t i = 0; i < s.tris.size(); ++i)
    if (boxes_overlap(pb, s.boxes[i]) && s.tris[i].has_on(p)) return false;
  static const double dirs[][3] = {{1.0, 0.3141592653589793, 0.2718281828459045},
                                   {-0.577215664901533, 1.0, 0.1414213562373095},
                                   {0.1732050807568877, -0.2236067977499790, 1.0},
                                   {-1.0, -0.6180339887498949, 0.4142135623730950},
                                   {0.7071067811865476, 0.3183098861837907, -1.0}};
  const double o[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  // The fixed directions, then (2k + 1, -(k^2 + 3), 1), k = 0, 1, ...: no plane through the
  // origin holds three of these, so some ray is clean after finitely many.
  for (int k = -5; k < 100000; ++k) {
    double d[3];
    if (k < 0) {
      std::copy(dirs[k + 5], dirs[k + 5] + 3, d);
    } else {
      d[0] = 2.0 * k + 1.0, d[1] = -(double(k) * k + 3.0), d[2] = 1.0;
    }
    const K::Ray_3 ray(p, V3(d[0], d[1], d[2]));
    int crossings = 0;
    bool degenerate = false;
    for (std::size_t i = 0; i < s.tris.size() && !degenerate; ++i) {
      if (!ray_may_hit(o, d, s.boxes[i])) continue;
      const T3& t = s.tris[i];
      if (!CGAL::do_intersect(ray, t)) continue;
      const auto res = CGAL::intersection(ray, t);
      const P3* x = res ? boost::get<P3>(&*res) : nullptr;
      if (!x || !in_relative_interior(t, *x))
        degenerate = true;  // in-plane or through an edge
      else
        ++crossings;
    }
    if (!degenerate) return crossings % 2 == 1;
  }
  throw Error("exact reference: every ray from a sample point is degenerate");
}

}  // namespace

namespace {

// The 8 corners of the cube [-r, r]^3 (one point, 0, when r == 0).
std::vector<V3> cube_corners(double r) {
  if (r == 0.0) return {V3(0, 0, 0)};
  std::vector<V3> c;
  for (int k = 0; k < 8; ++k) c.emplace_back(k & 1 ? r : -r, k & 2 ? r : -r, k & 4 ? r : -r);
  return c;
}

T3 moved(const T3& t, const V3& v) { return T3(t[0] + v, t[1] + v, t[2] + v); }

// (a) at allowance r: a non-coplanar pair crosses at every corner offset of the mover.
bool crosses_deeper(const T3& a, const T3& b, const std::vector<V3>& corners) {
  for (const V3& y : corners) {
    const T3 ay = moved(a, y);
    if (!CGAL::do_intersect(ay, b) || !pair_penetrates(ay, b, false)) return false;
  }
  return true;
}

}  // namespace

Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts) {
  return reference_classify(scene, moving_part, t, static_parts, std::vector<double>(static_parts.size(), 0.0));
}

Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts, double tolerance) {
  return reference_classify(scene, moving_part, t, static_parts, std::vector<double>(static_parts.size(), tolerance));
}

Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts, const std::vector<double>& allowance,
                            const std::vector<bool>& skip_volume) {
  if (moving_part >= scene.parts.size())
    throw Error("exact reference: moving part index " + std::to_string(moving_part) + " is out of range");
  if (allowance.size() != static_parts.size()) throw Error("exact reference: one allowance per static part is needed");
  const Solid m = make_solid(scene.parts[moving_part], t);
  bool touch = false;
  for (std::size_t k = 0; k < static_parts.size(); ++k) {
    const std::size_t si = static_parts[k];
    if (si >= scene.parts.size())
      throw Error("exact reference: static part index " + std::to_string(si) + " is out of range");
    if (si == moving_part) continue;
    const double r = allowance[k];
    if (!(r >= 0.0)) throw Error("exact reference: an allowance must be >= 0");
    const bool volume = !(k < skip_volume.size() && skip_volume[k]);
    const std::vector<V3> corners = cube_corners(r);
    const Part& part = scene.parts[si];
    const Solid s = make_solid(part, part.translation);
    if (m.tris.empty() || s.tris.empty() || !boxes_overlap(m.box, s.box)) continue;
    // (b) counts at r == 0 only: a coplanar overlap is undone by any offset along the normal.
    const bool both_closed = m.closed && s.closed && volume && r == 0.0;
    std::set<unsigned> m_touched, s_touched;  // shells with a triangle touching the other side
    for (std::size_t i = 0; i < m.tris.size(); ++i) {
      if (!boxes_overlap(m.boxes[i], s.box)) continue;
      for (std::size_t j = 0; j < s.tris.size(); ++j) {
        if (!boxes_overlap(m.boxes[i], s.boxes[j])) continue;
        if (!CGAL::do_intersect(m.tris[i], s.tris[j])) continue;
        touch = true;
        m_touched.insert(m.tri_shell[i]);
        s_touched.insert(s.tri_shell[j]);
        if (!pair_penetrates(m.tris[i], s.tris[j], both_closed)) continue;
        if (r == 0.0 || crosses_deeper(m.tris[i], s.tris[j], corners)) return Relation::Penetrating;
      }
    }
    // (c), per closed shell: the samples of either side's closed shells inside the solid of
    // the other side's closed shells (whole parts when closed, else their closed shells). At
    // r > 0 only for shells that touch nothing of the other side (containment): where the
    // surfaces touch, the pair rule (a) with its margin decides.
    // (A shell that touches nothing of the other surface lies wholly inside or outside it: at
    // r > 0 one sample per such shell decides.)
    if (!volume || m.solid.tris.empty() || s.solid.tris.empty()) continue;
    auto contained = [&](const Solid& a, const std::set<unsigned>& touched, const Closed& other) {
      std::set<unsigned> tried;
      for (std::size_t k2 = 0; k2 < a.samples.size(); ++k2) {
        if (r > 0.0 && (touched.count(a.sample_shell[k2]) || !tried.insert(a.sample_shell[k2]).second)) continue;
        if (strictly_inside(other, a.samples[k2])) return true;
      }
      return false;
    };
    if (contained(m, m_touched, s.solid) || contained(s, s_touched, m.solid)) return Relation::Penetrating;
  }
  return touch ? Relation::Contact : Relation::Separate;
}

double reference_depth(const Scene& scene, std::size_t moving_part, const glm::dvec3& t, std::size_t other) {
  if (moving_part >= scene.parts.size() || other >= scene.parts.size())
    throw Error("exact reference: part index out of range");
  const Solid m = make_solid(scene.parts[moving_part], t);
  const Part& part = scene.parts[other];
  const Solid s = make_solid(part, part.translation);
  double depth = 0.0;
  if (m.tris.empty() || s.tris.empty() || !boxes_overlap(m.box, s.box)) return depth;
  for (std::size_t i = 0; i < m.tris.size(); ++i) {
    if (!boxes_overlap(m.boxes[i], s.box)) continue;
    for (std::size_t j = 0; j < s.tris.size(); ++j) {
      if (!boxes_overlap(m.boxes[i], s.boxes[j])) continue;
      if (!CGAL::do_intersect(m.tris[i], s.tris[j]) || !pair_penetrates(m.tris[i], s.tris[j], false)) continue;
      // Only a pair still crossing at the depth found so far can raise it: bisect its depth.
      if (depth > 0.0 && !crosses_deeper(m.tris[i], s.tris[j], cube_corners(depth))) continue;
      const CGAL::Bbox_3 bi = m.boxes[i], bj = s.boxes[j];
      double lo = depth, hi = 0.0;
      for (int k = 0; k < 3; ++k) hi = std::max({hi, bi.max(k) - bi.min(k), bj.max(k) - bj.min(k)});
      for (int it = 0; it < 80 && hi - lo > 1e-13 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (crosses_deeper(m.tris[i], s.tris[j], cube_corners(mid)) ? lo : hi) = mid;
      }
      depth = std::max(depth, lo);
    }
  }
  return depth;
}

}  // namespace ofs

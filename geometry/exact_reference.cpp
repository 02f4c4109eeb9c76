// Brute-force exact reference (geometry/exact_reference.h): CGAL Epeck on every box-overlapping
// triangle pair, plus exact ray-parity containment of surface sample points.
#include "geometry/exact_reference.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>

#include "geometry/error.h"

namespace ofs {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;
using V3 = K::Vector_3;
using T3 = K::Triangle_3;

struct Solid {
  std::vector<P3> verts;
  std::vector<T3> tris;
  std::vector<CGAL::Bbox_3> boxes;
  std::vector<P3> samples;  // vertices, edge midpoints, centroids
  CGAL::Bbox_3 box;
  bool closed = false;
};

Solid make_solid(const Part& part, const glm::dvec3& t) {
  Solid s;
  s.closed = part.info.closed;
  const V3 off(t.x, t.y, t.z);
  for (const auto& v : part.world_vertices_at_rest()) s.verts.push_back(P3(v.x, v.y, v.z) + off);
  std::set<std::pair<unsigned, unsigned>> edges;
  for (const auto& tr : part.mesh.triangles) {
    const P3 &a = s.verts[tr.x], &b = s.verts[tr.y], &c = s.verts[tr.z];
    if (CGAL::collinear(a, b, c)) continue;
    s.tris.emplace_back(a, b, c);
    s.boxes.push_back(s.tris.back().bbox());
    s.box += s.boxes.back();
    s.samples.push_back(CGAL::centroid(a, b, c));
    const unsigned idx[3] = {tr.x, tr.y, tr.z};
    for (int k = 0; k < 3; ++k) {
      unsigned i = idx[k], j = idx[(k + 1) % 3];
      if (i > j) std::swap(i, j);
      if (edges.insert({i, j}).second) s.samples.push_back(CGAL::midpoint(s.verts[i], s.verts[j]));
    }
  }
  s.samples.insert(s.samples.end(), s.verts.begin(), s.verts.end());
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
bool strictly_inside(const Solid& s, const P3& p) {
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
  for (const auto& d : dirs) {
    const K::Ray_3 ray(p, V3(d[0], d[1], d[2]));
    int crossings = 0;
    bool degenerate = false;
    for (std::size_t i = 0; i < s.tris.size() && !degenerate; ++i) {
      if (!ray_may_hit(o, d, s.boxes[i])) continue;
      const T3& t = s.tris[i];
      if (!CGAL::do_intersect(ray, t)) continue;
      const auto res = CGAL::intersection(ray, t);
      const P3* x = res ? boost::get<P3>(&*res) : nullptr;
      if (!x || !in_relative_interior(t, *x)) degenerate = true;  // in-plane or through an edge
      else ++crossings;
    }
    if (!degenerate) return crossings % 2 == 1;
  }
  throw Error("exact reference: every ray from a sample point is degenerate");
}

}  // namespace

Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts) {
  if (moving_part >= scene.parts.size())
    throw Error("exact reference: moving part index " + std::to_string(moving_part) + " is out of range");
  const Solid m = make_solid(scene.parts[moving_part], t);
  bool touch = false;
  for (std::size_t si : static_parts) {
    if (si >= scene.parts.size())
      throw Error("exact reference: static part index " + std::to_string(si) + " is out of range");
    if (si == moving_part) continue;
    const Part& part = scene.parts[si];
    const Solid s = make_solid(part, part.translation);
    if (m.tris.empty() || s.tris.empty() || !boxes_overlap(m.box, s.box)) continue;
    const bool both_closed = m.closed && s.closed;
    for (std::size_t i = 0; i < m.tris.size(); ++i) {
      if (!boxes_overlap(m.boxes[i], s.box)) continue;
      for (std::size_t j = 0; j < s.tris.size(); ++j) {
        if (!boxes_overlap(m.boxes[i], s.boxes[j])) continue;
        if (!CGAL::do_intersect(m.tris[i], s.tris[j])) continue;
        touch = true;
        if (pair_penetrates(m.tris[i], s.tris[j], both_closed)) return Relation::Penetrating;
      }
    }
    if (!both_closed) continue;
    for (const P3& p : m.samples)
      if (strictly_inside(s, p)) return Relation::Penetrating;
    for (const P3& p : s.samples)
      if (strictly_inside(m, p)) return Relation::Penetrating;
  }
  return touch ? Relation::Contact : Relation::Separate;
}

}  // namespace ofs

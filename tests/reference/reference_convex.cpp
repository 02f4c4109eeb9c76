// Exact references for convex closed meshes (tests/reference/reference.h), for the exact core's
// property tests. No code shared with geometry/exact/: classification by CGAL Epeck
// constructions (the intersection polytope's points), time of impact by separating-axis
// support functions of the Minkowski difference in Gmpq.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Gmpq.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <set>
#include <utility>

#include "tests/reference/reference.h"

namespace ofs {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;
using Q = CGAL::Gmpq;

struct Convex {
  std::vector<P3> verts;
  std::vector<K::Triangle_3> tris;
  std::vector<K::Plane_3> planes;
  std::vector<K::Segment_3> edges;
};

Convex to_convex(const Mesh& m, const glm::dvec3& t) {
  Convex c;
  const K::Vector_3 off(t.x, t.y, t.z);
  for (const auto& v : m.vertices) c.verts.push_back(P3(v.x, v.y, v.z) + off);
  std::set<std::pair<unsigned, unsigned>> seen;
  for (const auto& tr : m.triangles) {
    c.tris.emplace_back(c.verts[tr.x], c.verts[tr.y], c.verts[tr.z]);
    c.planes.emplace_back(c.verts[tr.x], c.verts[tr.y], c.verts[tr.z]);
    const unsigned idx[3] = {tr.x, tr.y, tr.z};
    for (int k = 0; k < 3; ++k) {
      unsigned a = idx[k], b = idx[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      if (seen.insert({a, b}).second) c.edges.emplace_back(c.verts[a], c.verts[b]);
    }
  }
  return c;
}

bool inside_closed(const Convex& c, const P3& p) {
  for (const auto& pl : c.planes)
    if (pl.oriented_side(p) == CGAL::ON_POSITIVE_SIDE) return false;
  return true;
}
bool inside_open(const Convex& c, const P3& p) {
  for (const auto& pl : c.planes)
    if (pl.oriented_side(p) != CGAL::ON_NEGATIVE_SIDE) return false;
  return true;
}

void edge_face_points(const Convex& a, const Convex& b, std::vector<P3>& out) {
  for (const auto& e : a.edges)
    for (const auto& f : b.tris) {
      if (!CGAL::do_intersect(e, f)) continue;
      const auto res = CGAL::intersection(e, f);
      if (!res) continue;
      if (const P3* p = boost::get<P3>(&*res))
        out.push_back(*p);
      else if (const K::Segment_3* s = boost::get<K::Segment_3>(&*res)) {
        out.push_back(s->source());
        out.push_back(s->target());
      }
    }
}

// Exact 3-vectors in Gmpq for the support functions.
struct QV {
  Q x, y, z;
};
QV qv(const glm::dvec3& v) { return {Q(v.x), Q(v.y), Q(v.z)}; }
QV sub(const QV& a, const QV& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
QV crs(const QV& a, const QV& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Q dt(const QV& a, const QV& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
bool zero(const QV& a) {
  return CGAL::sign(a.x) == CGAL::ZERO && CGAL::sign(a.y) == CGAL::ZERO && CGAL::sign(a.z) == CGAL::ZERO;
}

struct QMesh {
  std::vector<QV> verts, normals, edges;
};
QMesh to_qmesh(const Mesh& m) {
  QMesh q;
  for (const auto& v : m.vertices) q.verts.push_back(qv(v));
  std::set<std::pair<unsigned, unsigned>> seen;
  for (const auto& tr : m.triangles) {
    const QV n = crs(sub(q.verts[tr.y], q.verts[tr.x]), sub(q.verts[tr.z], q.verts[tr.x]));
    if (!zero(n)) q.normals.push_back(n);
    const unsigned idx[3] = {tr.x, tr.y, tr.z};
    for (int k = 0; k < 3; ++k) {
      unsigned a = idx[k], b = idx[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      if (seen.insert({a, b}).second) q.edges.push_back(sub(q.verts[b], q.verts[a]));
    }
  }
  return q;
}

// The nearest double to x (a tie: the larger of the two, as Impact::s).
double nearest(const Q& x) {
  const std::pair<double, double> iv = CGAL::to_interval(x);
  if (iv.first == iv.second) return iv.first;
  const Q mid = (Q(iv.first) + Q(iv.second)) / Q(2);
  return x < mid ? iv.first : iv.second;
}

}  // namespace

struct ReferenceConvexScene::Impl {
  Mesh mover;
  std::vector<Mesh> statics;
  // Per static: the Minkowski difference D = P (+) (-M) as half-spaces n.x <= h (all face
  // normals of both and every edge x edge cross product: they include D's facet normals).
  struct Half {
    QV n;
    Q h;
  };
  std::vector<std::vector<Half>> diff;
};

ReferenceConvexScene::ReferenceConvexScene(const Mesh& mover, const std::vector<Mesh>& statics)
    : impl_(std::make_unique<Impl>()) {
  impl_->mover = mover;
  impl_->statics = statics;
  const QMesh qm = to_qmesh(mover);
  for (const Mesh& sm : statics) {
    const QMesh qs = to_qmesh(sm);
    std::vector<QV> dirs = qs.normals;
    for (const QV& n : qm.normals) dirs.push_back({-n.x, -n.y, -n.z});
    for (const QV& e : qs.edges)
      for (const QV& f : qm.edges) {
        const QV c = crs(e, f);
        if (zero(c)) continue;
        dirs.push_back(c);
        dirs.push_back({-c.x, -c.y, -c.z});
      }
    std::vector<Impl::Half> hs;
    for (const QV& n : dirs) {
      Q hp = dt(n, qs.verts[0]), lm = dt(n, qm.verts[0]);
      for (const QV& p : qs.verts) hp = std::max(hp, dt(n, p));
      for (const QV& m : qm.verts) lm = std::min(lm, dt(n, m));
      hs.push_back({n, hp - lm});
    }
    impl_->diff.push_back(std::move(hs));
  }
}
ReferenceConvexScene::~ReferenceConvexScene() = default;

Relation ReferenceConvexScene::classify(const glm::dvec3& t) const {
  const Convex m = to_convex(impl_->mover, t);
  bool touch = false;
  for (const Mesh& sm : impl_->statics) {
    const Convex p = to_convex(sm, {0, 0, 0});
    std::vector<P3> pts;
    for (const auto& v : m.verts)
      if (inside_closed(p, v)) pts.push_back(v);
    for (const auto& v : p.verts)
      if (inside_closed(m, v)) pts.push_back(v);
    edge_face_points(m, p, pts);
    edge_face_points(p, m, pts);
    if (pts.empty()) continue;
    touch = true;
    K::FT x = 0, y = 0, z = 0;
    for (const auto& q : pts) x += q.x(), y += q.y(), z += q.z();
    const K::FT n = static_cast<int>(pts.size());
    const P3 centroid(x / n, y / n, z / n);
    if (inside_open(m, centroid) && inside_open(p, centroid)) return Relation::Penetrating;
  }
  return touch ? Relation::Contact : Relation::Separate;
}

ReferenceImpact ReferenceConvexScene::time_of_impact(const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                                                     double s_max, ImpactUntil until) const {
  // M + x touches P iff x in D, their interiors overlap iff x in int D (both solids), and
  // x = t0 + s d: per half-space, n.t0 + s n.d <= h (< h for the interior).
  const QV T0 = qv(t0), Dq = qv(d);
  const Q smin(s_min), smax(s_max);
  bool have = false;
  Q best;
  for (const auto& hs : impl_->diff) {
    bool has_lo = false, has_hi = false, closed_ok = true, open_ok = true;
    Q lo, hi;
    for (const auto& h : hs) {
      const Q k = dt(h.n, Dq), c = h.h - dt(h.n, T0);
      const CGAL::Sign ks = CGAL::sign(k);
      if (ks == CGAL::ZERO) {
        if (CGAL::sign(c) == CGAL::NEGATIVE) closed_ok = false;
        if (CGAL::sign(c) != CGAL::POSITIVE) open_ok = false;
        continue;
      }
      const Q b = c / k;
      if (ks == CGAL::POSITIVE) {
        if (!has_hi || b < hi) hi = b;
        has_hi = true;
      } else {
        if (!has_lo || lo < b) lo = b;
        has_lo = true;
      }
    }
    if (!closed_ok || !has_lo || !has_hi) continue;  // (d moves every facet: both ends exist)
    Q entry = lo < smin ? smin : lo;
    const Q stop = hi < smax ? hi : smax;
    if (until == ImpactUntil::FirstTouch) {
      if (stop < entry) continue;
    } else {
      // The open set (lo, hi) must meet [s_min, s_max]: it then starts at max(lo, s_min).
      if (!open_ok || !(lo < hi) || !(lo < smax) || !(smin < hi)) continue;
    }
    if (!have || entry < best) best = entry, have = true;
  }
  ReferenceImpact r;
  if (!have) return r;
  r.hit = true;
  r.s = nearest(best);
  return r;
}

}  // namespace ofs

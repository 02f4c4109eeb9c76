// Time of impact support shared by the search (geometry/exact/toi.cpp) and back-out / pop
// (geometry/exact/backout.cpp): swept-box intervals, rounding an exact parameter to doubles, the
// stored pose for an exact contact (rounded and verified with classify), and the feature
// report of the winning pair.
#include <algorithm>
#include <cmath>

#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {

Q nearest_double_q(const Q& x, double& out) {
  const std::pair<double, double> iv = CGAL::to_interval(x);
  if (iv.first == iv.second) {
    out = iv.first;
  } else {
    const Q mid = (Q(iv.first) + Q(iv.second)) / Q(2);
    out = x < mid ? iv.first : iv.second;
  }
  return Q(out);
}

FeatureKind kind_of(int axis) {
  switch (axis) {
    case 0: return FeatureKind::StaticVertexMoverFace;
    case 1: return FeatureKind::MoverVertexStaticFace;
    case 2: return FeatureKind::EdgeEdge;
    case 3: return FeatureKind::FaceFace;
    case 4: return FeatureKind::EdgeEdge;
    default: return FeatureKind::None;
  }
}

double query_pad(const ToiCtx& c, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1) {
  const double sd = std::max(std::abs(s0), std::abs(s1)) * max_abs(d);
  return pad_for(std::max(c.m.scale + max_abs(t0) + sd, c.s.scale));
}

// The stored pose for the exact parameter s on t0 + s*d. Policy: round each component of the
// exact t0 + s*d to nearest; keep it if it classifies Contact; else try the other neighbouring
// doubles (floor/ceil per component) for a Contact; else step from the nearest pose along
// `away` by 1, 2, 4, ... ulps per component until it does not penetrate. rel: its class.
glm::dvec3 round_pose(const ExactMover::Impl& m, const ExactStatic::Impl& s, const glm::dvec3& t0, const glm::dvec3& d,
                      const Q& sx, const glm::dvec3& away, Relation& rel, const glm::dvec3* fallback, double max_back) {
  glm::dvec3 r(0.0), lo(0.0), hi(0.0);
  for (int i = 0; i < 3; ++i) {
    const Q x = Q(t0[i]) + sx * Q(d[i]);
    const std::pair<double, double> iv = CGAL::to_interval(x);
    lo[i] = iv.first;
    hi[i] = iv.second;
    nearest_double_q(x, r[i]);
  }
  rel = classify_memo(m, r, s);
  if (rel == Relation::Contact) return r;
  for (int mask = 0; mask < 8; ++mask) {
    glm::dvec3 c;
    bool differs = false;
    for (int i = 0; i < 3; ++i) {
      c[i] = (mask >> i & 1) ? hi[i] : lo[i];
      if (c[i] != r[i]) differs = true;
    }
    if (!differs) continue;
    if (classify_memo(m, c, s) == Relation::Contact) {
      rel = Relation::Contact;
      return c;
    }
  }
  if (rel != Relation::Penetrating) return r;
  // Step back along `away` (a line, not per component) by 1, 2, 4, ... of the largest
  // component's ulp, never further than max_back (the distance back to the query's start):
  // past that, the start pose itself (`fallback`, valid by the caller's contract) is kept.
  const double away_len = glm::length(away);
  double unit = 4.9e-324;
  for (int i = 0; i < 3; ++i) unit = std::max(unit, std::abs(std::nextafter(r[i], HUGE_VAL) - r[i]));
  for (int k = 0; k < 64 && away_len > 0.0; ++k) {
    const double step = std::ldexp(unit, k);
    if (step > max_back) break;
    const glm::dvec3 c = r + (step / away_len) * away;
    const Relation cr = classify_memo(m, c, s);
    if (cr != Relation::Penetrating) {
      rel = cr;
      return c;
    }
  }
  if (fallback) {
    rel = classify_memo(m, *fallback, s);
    return *fallback;
  }
  return r;  // could not leave penetration (the start pose itself penetrates)
}

// Fills the feature, contact point and faces of an impact from the winning pair.
void fill_feature(const ToiCtx& c, std::uint32_t mt, std::uint32_t ut, int axis, Impact& imp) {
  imp.kind = kind_of(axis);
  imp.static_face = c.s.face_id[ut];
  imp.mover_face = c.m.tri_index[mt];
  glm::dvec3 a[3], b[3];
  c.tri(mt, ut, a, b);
  for (int k = 0; k < 3; ++k) {
    a[k] += imp.translation;
    b[k] += c.q(ut);
  }
  glm::dvec3 pa, pb;
  tri_tri_distance(a, b, pa, pb);
  imp.point = (pa + pb) * 0.5;
}

}  // namespace exact
}  // namespace ofs

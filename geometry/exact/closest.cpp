// Closest points between the mover and the static scene, in doubles (diagnostics and contact
// display, not a decision): branch-and-bound over the two BVHs with a triangle-triangle
// distance (vertex-face and edge-edge candidates). The distance is set to 0 exactly when
// classify says the mover touches or penetrates.
#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/error.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {
namespace {

using V = glm::dvec3;

// Ericson, Real-Time Collision Detection 5.1.5.
V closest_on_triangle(const V& p, const V& a, const V& b, const V& c) {
  const V ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const V cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return a;
  return a + ab * (vb / den) + ac * (vc / den);
}

// Ericson 5.1.9: closest points of segments p1q1 and p2q2.
void closest_segments(const V& p1, const V& q1, const V& p2, const V& q2, V& c1, V& c2) {
  const V d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  double s, t;
  if (a <= 1e-300 && e <= 1e-300) {
    c1 = p1;
    c2 = p2;
    return;
  }
  if (a <= 1e-300) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= 1e-300) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), den = a * e - b * b;
      s = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + d1 * s;
  c2 = p2 + d2 * t;
}

double box_distance2(const Box& a, const Box& b) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double g = std::max({0.0, a.lo[i] - b.hi[i], b.lo[i] - a.hi[i]});
    d2 += g * g;
  }
  return d2;
}

// Where p (on triangle t) lies: within eps of a vertex, of an edge, or inside.
ClosestFeature feature_of(const V& p, const V t[3], double eps) {
  for (int k = 0; k < 3; ++k)
    if (glm::length(p - t[k]) <= eps) return ClosestFeature::Vertex;
  for (int k = 0; k < 3; ++k) {
    const V a = t[k], e = t[(k + 1) % 3] - a;
    const double ee = glm::dot(e, e);
    if (!(ee > 0)) continue;
    const double u = std::clamp(glm::dot(p - a, e) / ee, 0.0, 1.0);
    if (glm::length(p - (a + u * e)) <= eps) return ClosestFeature::Edge;
  }
  return ClosestFeature::Face;
}

// The edges of triangle t (index k: t[k] to t[k+1]) that point p lies on, within eps.
std::vector<int> edges_at(const V& p, const V t[3], double eps) {
  std::vector<int> out;
  for (int k = 0; k < 3; ++k) {
    const V a = t[k], e = t[(k + 1) % 3] - a;
    const double ee = glm::dot(e, e);
    if (!(ee > 0)) continue;
    const double u = std::clamp(glm::dot(p - a, e) / ee, 0.0, 1.0);
    if (glm::length(p - (a + u * e)) <= eps) out.push_back(k);
  }
  return out;
}

// Parallel for reporting (1e-6 rad: a polygon's walls snapped to a grid or rounded to float32
// stay "parallel faces" to the user).
bool parallel(const V& u, const V& v) {
  return glm::length(glm::cross(u, v)) <= 1e-6 * glm::length(u) * glm::length(v);
}

// The features realising the distance d between triangles a and b at closest points pa, pb:
// where the distance is realised over an area or a segment (parallel faces facing each other,
// parallel edges side by side) the faces or edges, else where the points lie.
void features_of(const V a[3], const V b[3], const V& pa, const V& pb, double d, double eps, ClosestFeature& fa,
                 ClosestFeature& fb) {
  fa = feature_of(pa, a, eps), fb = feature_of(pb, b, eps);
  if (!(d > eps)) return;
  const V na = glm::cross(a[1] - a[0], a[2] - a[0]), nb = glm::cross(b[1] - b[0], b[2] - b[0]);
  const V w = pb - pa;
  if (parallel(na, nb) && parallel(w, na)) {
    fa = fb = ClosestFeature::Face;  // parallel planes, the points straight across
    return;
  }
  for (int i : edges_at(pa, a, eps))
    for (int j : edges_at(pb, b, eps)) {
      const V ea = a[(i + 1) % 3] - a[i], eb = b[(j + 1) % 3] - b[j];
      if (parallel(ea, eb) && std::abs(glm::dot(w, ea)) <= 1e-6 * glm::length(w) * glm::length(ea)) {
        fa = fb = ClosestFeature::Edge;  // parallel edges, the points straight across
        return;
      }
    }
}

// Higher for features that realise a distance over more (face-face, then edge-edge): of pairs
// at the same distance (a box resting flat over another: its bottom face and the vertices of
// its side faces), the report names the larger.
int rank(ClosestFeature a, ClosestFeature b) { return int(a) + int(b); }

}  // namespace

double tri_tri_distance(const glm::dvec3 a[3], const glm::dvec3 b[3], glm::dvec3& pa, glm::dvec3& pb) {
  double best = HUGE_VAL;
  auto consider = [&](const V& x, const V& y) {
    const double d = glm::dot(x - y, x - y);
    if (d < best) best = d, pa = x, pb = y;
  };
  for (int k = 0; k < 3; ++k) {
    consider(a[k], closest_on_triangle(a[k], b[0], b[1], b[2]));
    consider(closest_on_triangle(b[k], a[0], a[1], a[2]), b[k]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      V c1, c2;
      closest_segments(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3], c1, c2);
      consider(c1, c2);
    }
  return std::sqrt(best);
}

}  // namespace exact

using namespace exact;

const char* to_string(ClosestFeature f) {
  switch (f) {
    case ClosestFeature::Vertex: return "vertex";
    case ClosestFeature::Edge: return "edge";
    case ClosestFeature::Face: return "face";
  }
  return "?";
}

namespace {
ClosestPoints closest_impl(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene,
                           std::optional<std::uint32_t> only_static_face, std::optional<Relation> known,
                           double stop_within);
}  // namespace

ClosestPoints closest_points(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene,
                             std::optional<std::uint32_t> only_static_face) {
  return closest_impl(mover, t, scene, only_static_face, std::nullopt, 0.0);
}

ClosestPoints closest_points(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene, Relation known,
                             double stop_within) {
  const ExactMover::Impl& m = exact::Access::of(mover);
  const ExactStatic::Impl& s = exact::Access::of(scene);
  if (known == Relation::Contact && s.witness.is(m.id, s.generation, t)) {
    // The touching pair the classify of this pose met: distance 0 there, its points and features.
    V a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = m.set.a(s.witness.mt, k) + t;
      b[k] = s.set.a(s.witness.ut, k) + s.parts[s.part_of[s.witness.ut]].offset;
    }
    ClosestPoints out;
    tri_tri_distance(a, b, out.on_mover, out.on_static);
    out.distance = 0.0;
    out.mover_face = m.tri_index[s.witness.mt];
    out.static_face = s.face_id[s.witness.ut];
    const double eps = 1e-9 * (1.0 + m.scale + s.scale + glm::length(t));
    out.mover_feature = feature_of(out.on_mover, a, eps), out.static_feature = feature_of(out.on_static, b, eps);
    return out;
  }
  return closest_impl(mover, t, scene, std::nullopt, known, stop_within);
}

namespace {
ClosestPoints closest_impl(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene,
                           std::optional<std::uint32_t> only_static_face, std::optional<Relation> known,
                           double stop_within) {
  const ExactMover::Impl& m = exact::Access::of(mover);
  const ExactStatic::Impl& s = exact::Access::of(scene);
  ClosestPoints out;
  out.distance = HUGE_VAL;
  std::int64_t only = -1;
  if (only_static_face) {
    auto it = std::find(s.face_id.begin(), s.face_id.end(), *only_static_face);
    if (it == s.face_id.end())
      throw Error("closest_points: face " + std::to_string(*only_static_face) +
                  " is not a (non-degenerate) face of the static scene");
    only = it - s.face_id.begin();
  }
  if (m.set.tris.empty() || s.set.tris.empty()) return out;
  double best2 = HUGE_VAL;
  const double feature_eps = 1e-9 * (1.0 + m.scale + s.scale + glm::length(t));
  auto leaf = [&](std::uint32_t mt, std::uint32_t ut) {
    V a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = m.set.a(mt, k) + t;
      b[k] = s.set.a(ut, k) + s.parts[s.part_of[ut]].offset;
    }
    V pa, pb;
    const double d = tri_tri_distance(a, b, pa, pb);
    const bool tie = best2 < HUGE_VAL && std::abs(d - out.distance) <= 1e-12 * (1.0 + d);
    if (!(d * d < best2) && !tie) return;
    ClosestFeature fa, fb;
    features_of(a, b, pa, pb, d, feature_eps, fa, fb);
    // Within the tie band the larger features win (then the smaller distance): the same gap
    // found through a neighbouring triangle's shared edge names the faces, not that edge.
    // The distance stays the least found.
    const double least = std::min(d, out.distance);
    if (tie) {
      const int r0 = rank(out.mover_feature, out.static_feature), r1 = rank(fa, fb);
      if (r1 < r0 || (r1 == r0 && !(d < out.distance))) {
        out.distance = least, best2 = least * least;
        return;
      }
    }
    best2 = std::min(best2, d * d);
    out.distance = std::min(d, least);
    out.on_mover = pa;
    out.on_static = pb;
    out.mover_face = m.tri_index[mt];
    out.static_face = s.face_id[ut];
    out.mover_feature = fa, out.static_feature = fb;
  };
  // Best-first would be tighter; a depth-first branch-and-bound with box distances is enough.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0u, 0u}};
  const Bvh& A = m.set.bvh;
  const Bvh& B = s.set.bvh;
  if (only >= 0) {
    const Box ub = s.set.boxes[only];
    std::vector<std::uint32_t> st{0u};
    while (!st.empty()) {
      const Bvh::Node& na = A.nodes[st.back()];
      st.pop_back();
      if (box_distance2(shifted(na.box, t, 0.0), ub) > best2) continue;
      if (na.count) {
        for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
          leaf(A.prim[x], static_cast<std::uint32_t>(only));
      } else {
        st.push_back(na.first);
        st.push_back(na.first + 1);
      }
    }
  } else {
    const double stop2 = stop_within * stop_within;
    while (!stack.empty() && !(best2 <= stop2)) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      const Bvh::Node& na = A.nodes[i];
      const Bvh::Node& nb = B.nodes[j];
      if (box_distance2(shifted(na.box, t, 0.0), nb.box) > best2) continue;
      if (na.count && nb.count) {
        for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
          for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) leaf(A.prim[x], B.prim[y]);
        continue;
      }
      const glm::dvec3 ea = na.box.hi - na.box.lo, eb = nb.box.hi - nb.box.lo;
      const bool split_a = !na.count && (nb.count || ea.x + ea.y + ea.z >= eb.x + eb.y + eb.z);
      // Push the farther child first so the nearer is explored first.
      std::uint32_t c0i = split_a ? na.first : i, c0j = split_a ? j : nb.first;
      std::uint32_t c1i = split_a ? na.first + 1 : i, c1j = split_a ? j : nb.first + 1;
      const double d0 = box_distance2(shifted(A.nodes[c0i].box, t, 0.0), B.nodes[c0j].box);
      const double d1 = box_distance2(shifted(A.nodes[c1i].box, t, 0.0), B.nodes[c1j].box);
      if (d0 < d1) {
        stack.emplace_back(c1i, c1j);
        stack.emplace_back(c0i, c0j);
      } else {
        stack.emplace_back(c0i, c0j);
        stack.emplace_back(c1i, c1j);
      }
    }
  }
  // Exact decision for zero: touching or penetrating (for one face: that pair touches).
  if (only >= 0) {
    V a[3];
    V b[3] = {s.set.a(static_cast<std::uint32_t>(only), 0), s.set.a(static_cast<std::uint32_t>(only), 1),
              s.set.a(static_cast<std::uint32_t>(only), 2)};
    const V& q = s.parts[s.part_of[only]].offset;
    for (std::uint32_t mt = 0; mt < m.set.tris.size() && out.distance > 0; ++mt) {
      for (int k = 0; k < 3; ++k) a[k] = m.set.a(mt, k);
      if (out.distance < 1e-6 * (1.0 + m.scale + s.scale) && pair_state(a, t, b, q).touch) out.distance = 0;
    }
  } else if ((known ? *known : classify_memo(m, t, s)) != Relation::Separate) {
    out.distance = 0;
  }
  return out;
}
}  // namespace

}  // namespace ofs

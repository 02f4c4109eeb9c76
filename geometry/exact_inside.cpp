// Point in a closed triangle set by exact ray parity: a ray from the point counts transversal
// hits through open triangles; a hit on an edge or vertex, or a ray in a triangle's plane,
// re-shoots along another direction; a point on a triangle is Boundary (never "inside").
#include "geometry/exact_kernel.h"

namespace ofs {
namespace exact {
namespace {

// Fixed, non-axis-aligned ray directions (components well away from zero).
const glm::dvec3 kDirs[] = {
    {0.5773, 0.6124, 0.5401},  {-0.4871, 0.5312, 0.6934}, {0.6601, -0.4333, 0.6131},
    {0.5137, 0.6789, -0.5249}, {-0.6263, -0.5477, 0.5548}, {0.4409, -0.6997, -0.5622},
    {-0.5918, 0.4522, -0.6675}, {-0.5501, -0.6015, -0.5790},
};

enum Outcome { kOut = 0, kIn = 1, kBoundary = 2, kDegenerate = 3 };

// One candidate triangle against the ray P + s R (s > 0): 0 no crossing, 1 a transversal
// crossing through the open triangle, kBoundary / kDegenerate as for ray_parity.
template <class NT>
int ray_one(const P3<NT>& P, const NT& sc, const P3<NT>& R, const TriSet& set, std::uint32_t t,
            const P3<NT>& OFF) {
  P3<NT> w[3];
  for (int k = 0; k < 3; ++k) w[k] = sc * (P3<NT>(set.a(t, k)) + OFF);
  const P3<NT> n = cross(w[1] - w[0], w[2] - w[0]);
  const NT op = dot(n, P - w[0]);
  const NT orr = dot(n, R);
  const int sp = CGAL::sign(op) == CGAL::ZERO ? 0 : (bool(op > 0) ? 1 : -1);
  const int sr = CGAL::sign(orr) == CGAL::ZERO ? 0 : (bool(orr > 0) ? 1 : -1);
  if (sp == 0) {
    bool on = true;
    for (int i = 0; i < 3 && on; ++i)
      if (bool(dot(n, cross(w[(i + 1) % 3] - w[i], P - w[i])) < 0)) on = false;
    if (on) return kBoundary;
    if (sr == 0) return kDegenerate;  // ray in the plane: may graze the triangle
    return 0;
  }
  if (sr == 0 || sp == sr) return 0;  // parallel, or the plane is behind the ray
  int pos = 0, neg = 0, zero = 0;
  for (int i = 0; i < 3; ++i) {
    const NT s = dot(R, cross(w[i] - P, w[(i + 1) % 3] - P));
    const CGAL::Sign sg = CGAL::sign(s);
    if (sg == CGAL::ZERO) ++zero;
    else if (sg == CGAL::POSITIVE) ++pos;
    else ++neg;
  }
  if (pos == 3 || neg == 3) return 1;
  if (zero > 0 && (pos == 0 || neg == 0)) return kDegenerate;  // through an edge or vertex
  return 0;
}

// Parity of the ray's crossings: each candidate in intervals, and only the candidates the
// intervals cannot decide again exactly (Mpzf).
int ray_parity(const glm::dvec3* p, int np, const glm::dvec3& poff, const glm::dvec3& r,
               const TriSet& set, const std::vector<std::uint32_t>& cand, const glm::dvec3& off) {
  int count = 0;
  bool have_ex = false;
  P3<EX> PE, RE, OE;
  EX SE;
  Protect protect;
  P3<IA> P = IA(double(np)) * P3<IA>(poff);
  for (int i = 0; i < np; ++i) P = P + P3<IA>(p[i]);
  const IA sc{static_cast<double>(np)};
  const P3<IA> R(r), O(off);
  for (std::uint32_t t : cand) {
    int res;
    try {
      res = ray_one<IA>(P, sc, R, set, t, O);
    } catch (const Uncertain&) {
      if (!have_ex) {
        have_ex = true;
        PE = EX(double(np)) * P3<EX>(poff);
        for (int i = 0; i < np; ++i) PE = PE + P3<EX>(p[i]);
        SE = EX(double(np));
        RE = P3<EX>(r);
        OE = P3<EX>(off);
      }
      res = ray_one<EX>(PE, SE, RE, set, t, OE);
    }
    if (res == kBoundary || res == kDegenerate) return res;
    count += res;
  }
  return (count & 1) ? kIn : kOut;
}

// Does the segment p + [0, len] * r meet box b? (doubles; b is padded by the caller)
bool seg_box(const glm::dvec3& p, const glm::dvec3& r, double len, const Box& b) {
  double t0 = 0.0, t1 = len;
  for (int i = 0; i < 3; ++i) {
    const double inv = 1.0 / r[i];
    double ta = (b.lo[i] - p[i]) * inv, tb = (b.hi[i] - p[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

Inside point_in_solid(const glm::dvec3* p, int np, const glm::dvec3& poff, const TriSet& set,
                      std::uint32_t first_tri, std::uint32_t tri_count, const glm::dvec3& off,
                      const Box& set_box, const glm::dvec3& box_shift) {
  if (set.bvh.empty() || tri_count == 0) return Inside::Out;
  glm::dvec3 pd(0.0);
  for (int i = 0; i < np; ++i) pd += p[i];
  pd = pd / double(np) + poff;
  const double mag = std::max({max_abs(pd), max_abs(set_box.lo), max_abs(set_box.hi), max_abs(off)});
  const double pad = 1e-9 * mag + 1e-300;
  const double len = glm::length(set_box.hi - set_box.lo) + glm::length(pd - (set_box.lo + set_box.hi) * 0.5) + 1.0;
  std::vector<std::uint32_t> cand;
  std::vector<std::uint32_t> stack;
  for (const glm::dvec3& r : kDirs) {
    cand.clear();
    stack.assign(1, 0u);
    while (!stack.empty()) {
      const Bvh::Node& nd = set.bvh.nodes[stack.back()];
      stack.pop_back();
      const Box b = shifted(nd.box, box_shift, pad);
      if (!seg_box(pd, r, len, b)) continue;
      if (nd.count) {
        for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
          const std::uint32_t t = set.bvh.prim[i];
          if (t >= first_tri && t < first_tri + tri_count) cand.push_back(t);
        }
      } else {
        stack.push_back(nd.first);
        stack.push_back(nd.first + 1);
      }
    }
    const int res = ray_parity(p, np, poff, r, set, cand, off);
    if (res == kIn) return Inside::In;
    if (res == kOut) return Inside::Out;
    if (res == kBoundary) return Inside::Boundary;
  }
  return Inside::Boundary;  // every direction degenerate: undecided, never reported inside
}

}  // namespace exact
}  // namespace ofs

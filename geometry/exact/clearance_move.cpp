// Keep-clearance motion (geometry/exact/exact.h's clearance_impact): the first fraction of a
// translation at which a triangle pair of the mover and the static scene comes within the
// clearance. Per pair the distance along the translation is convex, so a bracket search with
// convex lower bounds decides whether it dips below the level, and a bisection finds where it
// first reaches it; the pairs come from the two trees, the mover's boxes swept over the move.
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {
namespace {

using V = glm::dvec3;

// One triangle pair's distance as the mover's triangle goes along the move: f(s), convex in s,
// 1-Lipschitz in s * |m|.
struct PairPath {
  V a[3], b[3];
  V m;
  double at(double s, V* pa = nullptr, V* pb = nullptr) const {
    const V x[3] = {a[0] + s * m, a[1] + s * m, a[2] + s * m};
    V qa, qb;
    const double d = tri_tri_distance(x, b, qa, qb);
    if (pa) *pa = qa, *pb = qb;
    return d;
  }
};

// Some s in [0, S] where f < floor, if there is one, else nothing (f convex; f(0) = f0). The
// bracket [a, b] always holds f's least value on [0, S]; an interior c with f(c) <= f(a), f(b)
// bounds f from below by the secants through c extended (convexity), and by the Lipschitz bound.
std::optional<double> some_below(const PairPath& f, double S, double f0, double floor) {
  const double L = glm::length(f.m);
  double a = 0.0, fa = f0, b = S, fb = f.at(S);
  if (fb < floor) return b;
  if ((fa + fb - (b - a) * L) / 2.0 >= floor) return std::nullopt;
  double c = 0.5 * (a + b), fc = f.at(c);
  for (int it = 0; it < 200; ++it) {
    if (fc < floor) return c;
    if (fc > fa || fc > fb) {
      // c is not below both ends: the least value is on the lower end's side of c.
      if (fa <= fb)
        b = c, fb = fc;
      else
        a = c, fa = fc;
      if ((fa + fb - (b - a) * L) / 2.0 >= floor) return std::nullopt;
      c = 0.5 * (a + b), fc = f.at(c);
      continue;
    }
    const double slope_ac = c > a ? (fc - fa) / (c - a) : 0.0, slope_cb = b > c ? (fb - fc) / (b - c) : 0.0;
    const double left = std::max(fc - (c - a) * slope_cb, (fa + fc - (c - a) * L) / 2.0);
    const double right = std::max(fc + (b - c) * slope_ac, (fc + fb - (b - c) * L) / 2.0);
    if (std::min(left, right) >= floor) return std::nullopt;
    if (!(b - a > 1e-15 * S)) return std::nullopt;  // f is within rounding of fc >= floor there
    // Probe the wider side's middle and keep a bracket around the least value.
    const bool go_right = b - c >= c - a;
    const double x = go_right ? 0.5 * (c + b) : 0.5 * (a + c), fx = f.at(x);
    if (fx < floor) return x;
    if (go_right) {
      if (fx <= fc)
        a = c, fa = fc, c = x, fc = fx;
      else
        b = x, fb = fx;
    } else {
      if (fx <= fc)
        b = c, fb = fc, c = x, fc = fx;
      else
        a = x, fa = fx;
    }
  }
  return std::nullopt;
}

// The first s in [0, below] where f <= level, given f(below) < level (f convex: {f <= level} is
// an interval holding `below`); the largest s found with f(s) > level, to within `precision`.
double first_at(const PairPath& f, double below, double f0, double level, double precision) {
  if (f0 <= level) return 0.0;
  double lo = 0.0, hi = below;
  const double L = glm::length(f.m);
  for (int it = 0; it < 80 && (hi - lo) * L > precision; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f.at(mid) > level ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace
}  // namespace exact

using namespace exact;

ClearanceImpact clearance_impact(const ExactMover& mover, const glm::dvec3& from, const glm::dvec3& move,
                                 const ExactStatic& scene, double clearance, double slack) {
  const ExactMover::Impl& m = exact::Access::of(mover);
  const ExactStatic::Impl& st = exact::Access::of(scene);
  ClearanceImpact out;
  if (m.set.tris.empty() || st.set.tris.empty() || !(clearance > 0.0) || move == V(0.0)) return out;
  const double precision = 1e-3 * slack;
  double best = 1.0;
  PairPath hit_path;
  const Bvh& A = m.set.bvh;
  const Bvh& B = st.set.bvh;
  const double pad = clearance + slack;
  auto path_of = [&](std::uint32_t mt, std::uint32_t ut) {
    PairPath f;
    for (int k = 0; k < 3; ++k) {
      f.a[k] = m.set.a(mt, k) + from;
      f.b[k] = st.set.a(ut, k) + st.parts[st.part_of[ut]].offset;
    }
    f.m = move;
    return f;
  };
  // The pairs whose boxes come within the clearance anywhere on the move, with their distance
  // at the start.
  struct Candidate {
    std::uint32_t mt, ut;
    double f0;
  };
  std::vector<Candidate> cands;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0u, 0u}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const Bvh::Node& na = A.nodes[i];
    const Bvh::Node& nb = B.nodes[j];
    if (!overlap(swept(na.box, from, move, 0.0, 1.0, pad), nb.box)) continue;
    if (na.count && nb.count) {
      for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
        for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y)
          cands.push_back({A.prim[x], B.prim[y], path_of(A.prim[x], B.prim[y]).at(0.0)});
      continue;
    }
    const glm::dvec3 ea = na.box.hi - na.box.lo, eb = nb.box.hi - nb.box.lo;
    const bool split_a = !na.count && (nb.count || ea.x + ea.y + ea.z >= eb.x + eb.y + eb.z);
    if (split_a) {
      stack.emplace_back(na.first + 1, j);
      stack.emplace_back(na.first, j);
    } else {
      stack.emplace_back(i, nb.first + 1);
      stack.emplace_back(i, nb.first);
    }
  }
  // Each static part's level: the clearance, or the part's distance at the start where that is
  // less (its pairs closer than C are all candidates). Per part, not per pair: a part resting
  // on a tessellated floor is at 0 from it, however far its triangles are from the neighbouring
  // floor triangles it moves over.
  std::vector<double> level(st.parts.size(), clearance);
  for (const Candidate& c : cands) level[st.part_of[c.ut]] = std::min(level[st.part_of[c.ut]], c.f0);
  for (const Candidate& c : cands) {
    const double lv = level[st.part_of[c.ut]];
    // A part touching at the start (within the slack) is the exact check's (time_of_impact):
    // a distance cannot show it going deeper.
    if (!(lv > slack)) continue;
    const PairPath f = path_of(c.mt, c.ut);
    auto below = some_below(f, best, c.f0, lv - slack);
    if (!below) continue;
    const double s = first_at(f, *below, c.f0, lv, precision);
    if (!out.hit || s < best) {
      best = s;
      out.hit = true;
      out.s = s;
      out.static_face = st.face_id[c.ut];
      hit_path = f;
    }
  }
  if (out.hit) {
    V pa, pb;
    const double d = hit_path.at(out.s, &pa, &pb);
    if (d > 0.5 * slack) {
      out.normal = (pa - pb) / glm::length(pa - pb);
    } else {
      V n = glm::cross(hit_path.b[1] - hit_path.b[0], hit_path.b[2] - hit_path.b[0]);
      n /= glm::length(n);
      out.normal = glm::dot(n, move) > 0.0 ? -n : n;
    }
  }
  return out;
}

}  // namespace ofs

// Point in a closed triangle set by exact ray parity: a ray from the point counts transversal
// hits through open triangles; a hit on an edge or vertex, or a ray in a triangle's plane,
// re-shoots along another direction (eight fixed ones, then an endless deterministic sequence
// of rational directions: the answer is always decided); a point on a triangle is Boundary
// (never "inside"), decided exactly on the first ray. Also classify's rule (5) on top of it,
// containment per closed shell (shell_containment), and the box test that tells a time of
// impact whether rule (5) could apply at all (shells_may_nest).
#include <algorithm>
#include <utility>

#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {
namespace {

// Fixed, non-axis-aligned ray directions (components well away from zero).
const glm::dvec3 kDirs[] = {
    {0.5773, 0.6124, 0.5401},   {-0.4871, 0.5312, 0.6934},  {0.6601, -0.4333, 0.6131},  {0.5137, 0.6789, -0.5249},
    {-0.6263, -0.5477, 0.5548}, {0.4409, -0.6997, -0.5622}, {-0.5918, 0.4522, -0.6675}, {-0.5501, -0.6015, -0.5790},
};

enum Outcome { kOut = 0, kIn = 1, kBoundary = 2, kDegenerate = 3 };

// One candidate triangle against the ray P + s R (s > 0): 0 no crossing, 1 a transversal
// crossing through the open triangle, kBoundary / kDegenerate as for ray_parity.
template <class NT>
int ray_one(const P3<NT>& P, const NT& sc, const P3<NT>& R, const TriSet& set, std::uint32_t t, const P3<NT>& OFF) {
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
    if (sg == CGAL::ZERO)
      ++zero;
    else if (sg == CGAL::POSITIVE)
      ++pos;
    else
      ++neg;
  }
  if (pos == 3 || neg == 3) return 1;
  if (zero > 0 && (pos == 0 || neg == 0)) return kDegenerate;  // through an edge or vertex
  return 0;
}

// Parity of the ray's crossings: each candidate in intervals, and only the candidates the
// intervals cannot decide again exactly (Mpzf). kBoundary as soon as a candidate holds the
// point; kDegenerate (re-shoot) when some candidate meets the ray at an edge, a vertex or in
// its plane and none holds the point (every candidate is looked at, so that a point on the
// surface is Boundary whatever the direction).
int ray_parity(const glm::dvec3* p, int np, const glm::dvec3& poff, const glm::dvec3& r, const TriSet& set,
               const std::vector<std::uint32_t>& cand, const glm::dvec3& off) {
  int count = 0;
  bool have_ex = false, degenerate = false;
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
    if (res == kBoundary) return res;
    if (res == kDegenerate)
      degenerate = true;
    else
      count += res;
  }
  if (degenerate) return kDegenerate;
  return (count & 1) ? kIn : kOut;
}

// Ray direction number k: the fixed ones, then (+-1, +-m, +-m^2) for m = 2, 3, ... with the
// eight sign patterns in turn (exact doubles while m < 2^26). For one sign pattern these lie
// on a moment curve: a plane through the origin holds at most two of them (a quadratic in m),
// so at most 16 directions lie in any one plane, and the degenerate directions for a point
// off the surface (rays through an edge, a vertex or along a triangle's plane) lie in finitely
// many planes through it: the sequence reaches a clean ray.
glm::dvec3 direction(std::size_t k) {
  constexpr std::size_t nfixed = sizeof(kDirs) / sizeof(kDirs[0]);
  if (k < nfixed) return kDirs[k];
  k -= nfixed;
  const double m = double(2 + k / 8);
  const unsigned sg = static_cast<unsigned>(k % 8);
  return {(sg & 1) ? -1.0 : 1.0, (sg & 2) ? -m : m, (sg & 4) ? -m * m : m * m};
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

Inside point_in_solid(const glm::dvec3* p, int np, const glm::dvec3& poff, const TriSet& set, std::uint32_t first_tri,
                      std::uint32_t tri_count, const glm::dvec3& off, const Box& set_box, const glm::dvec3& box_shift) {
  if (set.bvh.empty() || tri_count == 0) return Inside::Out;
  glm::dvec3 pd(0.0);
  for (int i = 0; i < np; ++i) pd += p[i];
  pd = pd / double(np) + poff;
  const double mag = std::max({max_abs(pd), max_abs(set_box.lo), max_abs(set_box.hi), max_abs(off)});
  const double pad = 1e-9 * mag + 1e-300;
  const double len = glm::length(set_box.hi - set_box.lo) + glm::length(pd - (set_box.lo + set_box.hi) * 0.5) + 1.0;
  std::vector<std::uint32_t> cand;
  std::vector<std::uint32_t> stack;
  // (m stays below 2^26, where m^2 is exact, for any mesh this could be given: the clean ray
  // comes within 16 directions per plane of degeneracy.)
  for (std::size_t k = 0; k < 8 + 8 * (std::size_t(1) << 26); ++k) {
    const glm::dvec3 r = direction(k);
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
  return Inside::Boundary;  // (unreachable: see direction())
}

namespace {

// Is a vertex of shell sh of `vs` strictly inside the solid that `in` tests a vertex against?
// The first vertex not on that solid's surface decides; at most 8 are tried.
template <class In>
bool vertex_inside(const TriSet& vs, const ShellRec& sh, In&& in) {
  int tries = 0;
  const glm::dvec3* last = nullptr;
  for (std::uint32_t tt = sh.first_tri; tt < sh.first_tri + sh.tri_count; ++tt)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& v = vs.verts[vs.tris[tt][k]];
      if (last && v == *last) continue;
      last = &v;
      const Inside r = in(v);
      if (r != Inside::Boundary) return r == Inside::In;
      if (++tries == 8) return false;
    }
  return false;
}

// The closed shells: the mover's [0, n), a part's [first_shell, end) (closed ones come first).
std::uint32_t closed_shells(const std::vector<ShellRec>& shells, std::uint32_t first, std::uint32_t count) {
  std::uint32_t e = first;
  while (e < first + count && shells[e].closed) ++e;
  return e;
}

}  // namespace

bool shell_containment(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s,
                       const std::vector<char>& skip_part, const std::vector<char>& touched,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>& touched_shells, const Box& mworld,
                       double pad) {
  const std::uint32_t n_mclosed = closed_shells(m.shells, 0, static_cast<std::uint32_t>(m.shells.size()));
  if (n_mclosed == 0) return false;
  bool sorted = false;
  auto untouched = [&](std::size_t pi, std::uint32_t ms, std::uint32_t ss) {
    if (m.shells.size() <= 1 && s.parts[pi].shell_count <= 1) return !touched[pi];
    if (!sorted) {
      std::sort(touched_shells.begin(), touched_shells.end());
      touched_shells.erase(std::unique(touched_shells.begin(), touched_shells.end()), touched_shells.end());
      sorted = true;
    }
    return !std::binary_search(touched_shells.begin(), touched_shells.end(), std::make_pair(ms, ss));
  };
  auto mshell = [&](std::uint32_t k) { return shifted(m.shells[k].rest, t, pad); };
  const Box mbig = shifted(mworld, glm::dvec3(0.0), 2 * pad);
  for (std::size_t pi = 0; pi < s.parts.size(); ++pi) {
    const ExactStatic::Impl::PartRec& part = s.parts[pi];
    if (skip_part[pi] || !part.volume_rules || part.closed_tris == 0 || !overlap(mworld, part.box)) continue;
    const std::uint32_t s0 = part.first_shell, s1 = closed_shells(s.shells, s0, part.shell_count);
    // A mover shell that an untouched closed shell's box holds: a vertex inside the part's solid?
    const Box pbig = shifted(part.box, glm::dvec3(0.0), 2 * pad);
    for (std::uint32_t ms = 0; ms < n_mclosed; ++ms) {
      const Box sb = mshell(ms);
      if (!contains(pbig, sb)) continue;
      bool held = false;
      for (std::uint32_t ss = s0; ss < s1 && !held; ++ss)
        held = contains(shifted(s.shells[ss].box, glm::dvec3(0.0), 2 * pad), sb) && untouched(pi, ms, ss);
      if (held && vertex_inside(m.set, m.shells[ms], [&](const glm::dvec3& v) {
            return point_in_solid(&v, 1, t, s.set, part.first_tri, part.closed_tris, part.offset, part.box,
                                  glm::dvec3(0.0));
          }))
        return true;
    }
    // A shell of the part that an untouched closed mover shell's box holds: inside the mover?
    for (std::uint32_t ss = s0; ss < s1; ++ss) {
      const Box& rb = s.shells[ss].box;
      if (!contains(mbig, rb)) continue;
      bool held = false;
      for (std::uint32_t ms = 0; ms < n_mclosed && !held; ++ms)
        held = contains(shifted(mshell(ms), glm::dvec3(0.0), 2 * pad), rb) && untouched(pi, ms, ss);
      if (held && vertex_inside(s.set, s.shells[ss], [&](const glm::dvec3& v) {
            return point_in_solid(&v, 1, part.offset, m.set, 0, m.closed_tris, t, mworld, t);
          }))
        return true;
    }
  }
  return false;
}

bool shells_may_nest(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s, double pad) {
  const std::uint32_t n_mclosed = closed_shells(m.shells, 0, static_cast<std::uint32_t>(m.shells.size()));
  if (n_mclosed == 0) return false;
  const Box mworld = shifted(m.box, t, pad);
  const Box mbig = shifted(mworld, glm::dvec3(0.0), 2 * pad);
  for (const ExactStatic::Impl::PartRec& part : s.parts) {
    if (part.ignored || !part.volume_rules || part.closed_tris == 0 || !overlap(mworld, part.box)) continue;
    const std::uint32_t s0 = part.first_shell, s1 = closed_shells(s.shells, s0, part.shell_count);
    const Box pbig = shifted(part.box, glm::dvec3(0.0), 2 * pad);
    for (std::uint32_t ms = 0; ms < n_mclosed; ++ms) {
      const Box sb = shifted(m.shells[ms].rest, t, pad);
      const Box sbig = shifted(sb, glm::dvec3(0.0), 2 * pad);
      const bool in_part = contains(pbig, sb);
      for (std::uint32_t ss = s0; ss < s1; ++ss) {
        const Box& rb = s.shells[ss].box;
        if ((in_part && contains(shifted(rb, glm::dvec3(0.0), 2 * pad), sb)) ||
            (contains(mbig, rb) && contains(sbig, rb)))
          return true;
      }
    }
  }
  return false;
}

}  // namespace exact
}  // namespace ofs

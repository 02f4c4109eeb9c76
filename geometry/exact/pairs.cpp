// The exact per-triangle-pair primitive: separating-axis tests on the Minkowski difference
// P = U (+) (-T) of a static triangle U and a mover triangle T. T + x touches U iff x is in P,
// and their relative interiors cross iff x is in int(P) (planes not parallel). P's facet
// normals are among n_T, n_U and the nine e_T x e_U (coplanar pairs: n and the six in-plane
// edge normals), so the tests are rational in the inputs. This file: the pair's state at one
// translation (pair_state), in intervals first, with only the uncertain signs redone in Mpzf.
// Along a line: geometry/exact/pair_line.cpp; start-of-line certificates: geometry/exact/pair_start.cpp.
#include <algorithm>
#include <cmath>

#include "geometry/exact/internal/pair_axes.h"

namespace ofs {
namespace exact {
namespace {

// Does the feature F (1 or 2 points, in the plane of W) meet the OPEN triangle W (normal n)?
template <class NT>
bool feature_in_open_triangle(const P3<NT>* f, int nf, const P3<NT> w[3], const P3<NT>& n) {
  if (nf == 1) {
    for (int i = 0; i < 3; ++i) {
      const P3<NT>& u = w[i];
      const P3<NT>& v = w[(i + 1) % 3];
      if (!bool(dot(n, cross(v - u, f[0] - u)) > 0)) return false;
    }
    return true;
  }
  // Segment vs open triangle: 2D separating axes = the triangle's edge normals and the segment's.
  P3<NT> axes[4] = {cross(n, w[1] - w[0]), cross(n, w[2] - w[1]), cross(n, w[0] - w[2]), cross(n, f[1] - f[0])};
  for (const auto& m : axes) {
    NT s0 = dot(m, f[0]), s1 = dot(m, f[1]);
    NT w0 = dot(m, w[0]), w1 = dot(m, w[1]), w2 = dot(m, w[2]);
    NT smin = nmin(s0, s1), smax = nmax(s0, s1);
    NT wmin = nmin(w0, nmin(w1, w2)), wmax = nmax(w0, nmax(w1, w2));
    if (!(bool(smax > wmin) && bool(smin < wmax))) return false;
  }
  return true;
}

template <class NT>
PairState pair_state_nt(const glm::dvec3 ad[3], const glm::dvec3& t, const glm::dvec3 bd[3], const glm::dvec3& q,
                        double r = 0.0) {
  PairState st;
  const P3<NT> a[3] = {P3<NT>(ad[0]), P3<NT>(ad[1]), P3<NT>(ad[2])};
  const P3<NT> b[3] = {P3<NT>(bd[0]), P3<NT>(bd[1]), P3<NT>(bd[2])};
  const P3<NT> T(t), Qv(q);
  // Cheap certain separation on the two face normals first (most box-overlapping pairs).
  {
    const P3<NT> na = cross(a[1] - a[0], a[2] - a[0]);
    const P3<NT> nb = cross(b[1] - b[0], b[2] - b[0]);
    for (const P3<NT>* n : {&na, &nb}) {
      NT a0 = dot(*n, a[0]), a1 = dot(*n, a[1]), a2 = dot(*n, a[2]);
      NT b0 = dot(*n, b[0]), b1 = dot(*n, b[1]), b2 = dot(*n, b[2]);
      NT ot = dot(*n, T), oq = dot(*n, Qv);
      NT g1 = nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq;
      NT g2 = nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot;
      if (surely_negative(g1) || surely_negative(g2)) return st;
    }
  }
  Axes<NT> ax;
  build_axes(a, b, ax, const_axis_d(ad), const_axis_d(bd));
  NT g1[11], g2[11];
  for (int i = 0; i < ax.count; ++i) {
    NT ot = dot(ax.n[i], T), oq = dot(ax.n[i], Qv);
    g1[i] = ax.amax[i] + ot - ax.bmin[i] - oq;
    g2[i] = ax.bmax[i] + oq - ax.amin[i] - ot;
    if (surely_negative(g1[i]) || surely_negative(g2[i])) return st;
  }
  for (int i = 0; i < ax.count; ++i)
    if (bool(g1[i] < 0) || bool(g2[i] < 0)) return st;
  st.touch = true;
  // The erosion of each axis's gaps (0 for exact contact).
  auto w = [&](int i) { return r > 0 ? erosion_on(ax.n[i], r) : NT(0.0); };
  if (!ax.parallel) {
    bool all_pos = true;
    for (int i = 0; i < ax.count && all_pos; ++i)
      if (!(bool(g1[i] > w(i)) && bool(g2[i] > w(i)))) all_pos = false;
    if (all_pos) {
      st.cross = true;
      return st;
    }
    bool all_pos0 = true;  // crossing, but not deeper than r: no inner-side rule applies
    for (int i = 0; i < ax.count && all_pos0; ++i)
      if (!(bool(g1[i] > 0) && bool(g2[i] > 0))) all_pos0 = false;
    if (all_pos0) return st;
    const P3<NT> at[3] = {a[0] + T, a[1] + T, a[2] + T};
    const P3<NT> bq[3] = {b[0] + Qv, b[1] + Qv, b[2] + Qv};
    // Axis 1 is n_U: g1 == 0 means T lies on the closed inner side of U's plane.
    if (bool(g1[1] == 0) && bool(g2[1] > w(1))) {  // ... and reaches deeper than r behind it
      st.mover_behind = true;
      P3<NT> f[2];
      int nf = 0;
      for (int k = 0; k < 3 && nf < 2; ++k)
        if (bool(dot(ax.nb, a[k]) == ax.amax[1])) f[nf++] = at[k];
      st.mover_behind_in_face = feature_in_open_triangle(f, nf, bq, ax.nb);
    }
    // Axis 0 is n_T: g2 == 0 means U lies on the closed inner side of T's plane.
    if (bool(g2[0] == 0) && bool(g1[0] > w(0))) {
      st.static_behind = true;
      P3<NT> f[2];
      int nf = 0;
      for (int k = 0; k < 3 && nf < 2; ++k)
        if (bool(dot(ax.na, b[k]) == ax.bmax[0])) f[nf++] = bq[k];
      st.static_behind_in_face = feature_in_open_triangle(f, nf, at, ax.na);
    }
  } else {
    st.same_orientation = ax.same_orientation;
    if (bool(g1[0] == 0) && bool(g2[0] == 0)) {
      bool all_pos = true;
      for (int i = 1; i < ax.count && all_pos; ++i)
        if (!(bool(g1[i] > w(i)) && bool(g2[i] > w(i)))) all_pos = false;
      st.coplanar_overlap = all_pos;
    }
  }
  return st;
}

// Is the vector exactly zero? ia first, exact recomputation by `ex` when undecided.
template <class F>
bool zero_hybrid(const P3<IA>& v, F&& ex) {
  const int sx = sign_or_2(v.x), sy = sign_or_2(v.y), sz = sign_or_2(v.z);
  if ((sx != 0 && sx != 2) || (sy != 0 && sy != 2) || (sz != 0 && sz != 2)) return false;
  if (sx == 0 && sy == 0 && sz == 0) return true;
  return is_zero(ex());
}

PairState pair_state_hybrid(const glm::dvec3 ad[3], const glm::dvec3& t, const glm::dvec3 bd[3], const glm::dvec3& q,
                            int skip_coplanar, double r) {
  PairState st;
  Hybrid H(ad, t, bd, q);
  struct Ax {
    int kind, i, j;
    IA g1, g2;
  };
  Ax axes[11];
  int count = 0;
  auto gaps_ia = [&](const P3<IA>& n, IA& g1, IA& g2) {
    IA a0 = dot(n, H.a[0]), a1 = dot(n, H.a[1]), a2 = dot(n, H.a[2]);
    IA b0 = dot(n, H.b[0]), b1 = dot(n, H.b[1]), b2 = dot(n, H.b[2]);
    IA ot = dot(n, H.T), oq = dot(n, H.Qv);
    g1 = nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq;
    g2 = nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot;
    return !(surely_negative(g1) || surely_negative(g2));
  };
  auto add = [&](int kind, int i, int j, const P3<IA>& n) {
    Ax& x = axes[count++];
    x.kind = kind;
    x.i = i;
    x.j = j;
    return gaps_ia(n, x.g1, x.g2);
  };
  if (!add(0, 0, 0, H.na) || !add(1, 0, 0, H.nb)) return st;
  const bool parallel = zero_hybrid(cross(H.na, H.nb), [&] {
    H.need_ex();
    return cross(H.NA, H.NB);
  });
  if (!parallel) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const P3<IA> c = cross(H.ea[i], H.eb[j]);
        if (zero_hybrid(c, [&] { return H.axis_ex(2, i, j); })) continue;
        if (!add(2, i, j, c)) return st;
      }
  } else {
    count = 0;
    add(3, 0, 0, H.nb);
    if (skip_coplanar >= 0) {
      // The caller needs nothing from a coplanar pair but Penetrating evidence: with
      // skip_coplanar == 1 (both parts closed) only a same-orientation overlap gives that.
      const bool opp = sign_or_2(dot(H.na, H.nb)) < 0;
      if (skip_coplanar == 0 || opp) {
        int e1 = sign_or_2(axes[0].g1), e2 = sign_or_2(axes[0].g2);
        if (e1 == 2 || e2 == 2) H.gaps_ex(3, 0, 0, e1, e2);
        if (e1 <= 0 || e2 <= 0) return st;  // coplanar (or separated): nothing to report
      }
    }
    for (int i = 0; i < 3; ++i)
      if (!add(4, i, 0, H.axis_ia(4, i, 0))) return st;
    for (int j = 0; j < 3; ++j)
      if (!add(5, 0, j, H.axis_ia(5, 0, j))) return st;
    if (surely_negative(axes[0].g1) || surely_negative(axes[0].g2)) return st;
  }
  int s1[11], s2[11];
  for (int k = 0; k < count; ++k) {
    s1[k] = sign_or_2(axes[k].g1);
    s2[k] = sign_or_2(axes[k].g2);
    if (s1[k] == 2 || s2[k] == 2) {
      int e1, e2;
      H.gaps_ex(axes[k].kind, axes[k].i, axes[k].j, e1, e2);
      s1[k] = e1;
      s2[k] = e2;
    }
    if (s1[k] < 0 || s2[k] < 0) return st;
  }
  st.touch = true;
  // Are the gaps of axes [from, count) all deeper than the erosion r * |n|_1? (Called only
  // when they are all positive, r > 0.)
  auto eroded_pos = [&](int from) {
    for (int k = from; k < count; ++k) {
      const IA w = erosion_on(H.axis_ia(axes[k].kind, axes[k].i, axes[k].j), r);
      int e1 = sign_or_2(axes[k].g1 - w), e2 = sign_or_2(axes[k].g2 - w);
      if (e1 == 2 || e2 == 2) H.gaps_ex(axes[k].kind, axes[k].i, axes[k].j, e1, e2, r);
      if (e1 <= 0 || e2 <= 0) return false;
    }
    return true;
  };
  if (!parallel) {
    bool all_pos = true;
    for (int k = 0; k < count && all_pos; ++k) all_pos = s1[k] > 0 && s2[k] > 0;
    if (all_pos) {
      st.cross = r <= 0 || eroded_pos(0);
      return st;
    }
    if (s1[1] == 0 || s2[0] == 0) return pair_state_nt<EX>(ad, t, bd, q, r);  // inner-side touch
    return st;
  }
  const bool opp = sign_or_2(dot(H.na, H.nb)) < 0;
  st.same_orientation = !opp;
  if (s1[0] == 0 && s2[0] == 0) {
    bool all_pos = true;
    for (int k = 1; k < count && all_pos; ++k) all_pos = s1[k] > 0 && s2[k] > 0;
    st.coplanar_overlap = all_pos && (r <= 0 || eroded_pos(1));
  }
  return st;
}

// pair_depth's measures over one number type (IA: an enclosure; Q: exact), given which
// penetration evidence the pair shows at r = 0. Throws Uncertain (IA) where undecided.
template <class NT>
NT pair_depth_nt(const glm::dvec3 ad[3], const glm::dvec3& t, const glm::dvec3 bd[3], const glm::dvec3& q,
                 const PairState& st) {
  const P3<NT> a[3] = {P3<NT>(ad[0]), P3<NT>(ad[1]), P3<NT>(ad[2])};
  const P3<NT> b[3] = {P3<NT>(bd[0]), P3<NT>(bd[1]), P3<NT>(bd[2])};
  const P3<NT> T(t), Qv(q);
  Axes<NT> ax;
  build_axes(a, b, ax, const_axis_d(ad), const_axis_d(bd));
  auto gap = [&](int i, int which) {
    const NT ot = dot(ax.n[i], T), oq = dot(ax.n[i], Qv);
    return which == 1 ? ax.amax[i] + ot - ax.bmin[i] - oq : ax.bmax[i] + oq - ax.amin[i] - ot;
  };
  auto l1 = [&](int i) { return nabs(ax.n[i].x) + nabs(ax.n[i].y) + nabs(ax.n[i].z); };
  // The largest r with every gap of axes [from, count) > r |n|_1: min over them of gap / |n|_1.
  auto min_over = [&](int from) {
    NT m = nmin(gap(from, 1), gap(from, 2)) / l1(from);
    for (int i = from + 1; i < ax.count; ++i) m = nmin(m, nmin(gap(i, 1), gap(i, 2)) / l1(i));
    return m;
  };
  NT depth(0.0);
  if (!ax.parallel) {
    if (st.cross) depth = nmax(depth, min_over(0));
    if (st.mover_behind_in_face) depth = nmax(depth, gap(1, 2) / l1(1));
    if (st.static_behind_in_face) depth = nmax(depth, gap(0, 1) / l1(0));
  } else if (st.coplanar_overlap && st.same_orientation && ax.count > 1) {
    depth = nmax(depth, min_over(1));
  }
  return depth;
}

}  // namespace

double pair_depth(const glm::dvec3 a[3], const glm::dvec3& t, const glm::dvec3 b[3], const glm::dvec3& q,
                  bool closed_both) {
  const PairState st = pair_state(a, t, b, q);
  const bool any = st.cross || (closed_both && ((st.coplanar_overlap && st.same_orientation) ||
                                                st.mover_behind_in_face || st.static_behind_in_face));
  if (!any) return 0.0;
  PairState use = st;
  if (!closed_both) use.coplanar_overlap = use.mover_behind_in_face = use.static_behind_in_face = false;
  {
    Protect protect;
    try {
      const IA d = pair_depth_nt<IA>(a, t, b, q, use);
      if (std::isfinite(d.sup())) return std::max(0.0, d.sup());
    } catch (const Uncertain&) {
    }
  }
  const Q d = pair_depth_nt<Q>(a, t, b, q, use);
  return std::max(0.0, CGAL::to_interval(d).second);
}

PairState pair_state(const glm::dvec3 a[3], const glm::dvec3& t, const glm::dvec3 b[3], const glm::dvec3& q,
                     int skip_coplanar, double r) {
  ++exact_stats().slow_pairs;
  Protect protect;  // the exact parts (Mpzf) are integer arithmetic: rounding mode is harmless
  return pair_state_hybrid(a, t, b, q, skip_coplanar, r);
}

}  // namespace exact
}  // namespace ofs

// The exact per-triangle-pair primitive: separating-axis tests on the Minkowski difference
// P = U (+) (-T) of a static triangle U and a mover triangle T. T + x touches U iff x is in P,
// and their relative interiors cross iff x is in int(P) (planes not parallel). P's facet
// normals are among n_T, n_U and the nine e_T x e_U (coplanar pairs: n and the six in-plane
// edge normals), so both tests, and the interval of s along a line x = t0 + s*d, are rational
// in the inputs. Evaluated in intervals first; uncertain signs are redone in Mpzf (exact).
#include <cmath>

#include "geometry/exact_kernel.h"

namespace ofs {
namespace exact {
namespace {

// A face normal of a triangle whose three vertices share a coordinate k exactly is a positive
// multiple of +-e_k: replace it by that unit vector (exact, and every test here is invariant
// under positive scaling of an axis), so that projections on it are plain coordinates and
// in-plane axes are signed permutations of edge vectors. Leaves n as is when the sign of n_k
// cannot be certified (intervals).
inline int const_axis_d(const glm::dvec3* v) {
  for (int k = 0; k < 3; ++k)
    if (v[0][k] == v[1][k] && v[1][k] == v[2][k]) return k;
  return -1;
}
template <class NT>
NT& comp(P3<NT>& n, int k) { return k == 0 ? n.x : (k == 1 ? n.y : n.z); }
template <class NT>
void unitize(P3<NT>& n, int k) {
  if (k < 0) return;
  NT& c = comp(n, k);
  int sg;
  if (surely_nonzero(c)) sg = surely_negative(c) ? -1 : 1;
  else return;  // interval that cannot decide (or a degenerate triangle): keep n
  n = P3<NT>(NT(0), NT(0), NT(0));
  comp(n, k) = NT(double(sg));
}

template <class NT>
struct Axes {
  P3<NT> n[11];
  int kind[11];
  NT amin[11], amax[11], bmin[11], bmax[11];
  int count = 0;
  bool parallel = false;
  bool same_orientation = false;
  P3<NT> na, nb;

  void add(const P3<NT>& v, int k, const P3<NT> a[3], const P3<NT> b[3]) {
    const int i = count++;
    n[i] = v;
    kind[i] = k;
    NT a0 = dot(v, a[0]), a1 = dot(v, a[1]), a2 = dot(v, a[2]);
    NT b0 = dot(v, b[0]), b1 = dot(v, b[1]), b2 = dot(v, b[2]);
    amin[i] = nmin(a0, nmin(a1, a2));
    amax[i] = nmax(a0, nmax(a1, a2));
    bmin[i] = nmin(b0, nmin(b1, b2));
    bmax[i] = nmax(b0, nmax(b1, b2));
  }
};

// Builds the candidate separating axes. Throws Uncertain (IA) when parallelism or a zero
// edge-cross cannot be decided.
template <class NT>
void build_axes(const P3<NT> a[3], const P3<NT> b[3], Axes<NT>& ax, int ka, int kb) {
  const P3<NT> ea[3] = {a[1] - a[0], a[2] - a[1], a[0] - a[2]};
  const P3<NT> eb[3] = {b[1] - b[0], b[2] - b[1], b[0] - b[2]};
  ax.na = cross(ea[0], a[2] - a[0]);
  ax.nb = cross(eb[0], b[2] - b[0]);
  unitize(ax.na, ka);
  unitize(ax.nb, kb);
  ax.parallel = is_zero(cross(ax.na, ax.nb));
  if (!ax.parallel) {
    ax.add(ax.na, 0, a, b);
    ax.add(ax.nb, 1, a, b);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        P3<NT> c = cross(ea[i], eb[j]);
        if (!is_zero(c)) ax.add(c, 2, a, b);
      }
  } else {
    ax.same_orientation = bool(dot(ax.na, ax.nb) > 0);
    ax.add(ax.nb, 3, a, b);
    for (int i = 0; i < 3; ++i) ax.add(cross(ax.nb, ea[i]), 4, a, b);
    for (int j = 0; j < 3; ++j) ax.add(cross(ax.nb, eb[j]), 4, a, b);
  }
}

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
  P3<NT> axes[4] = {cross(n, w[1] - w[0]), cross(n, w[2] - w[1]), cross(n, w[0] - w[2]),
                    cross(n, f[1] - f[0])};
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
PairState pair_state_nt(const glm::dvec3 ad[3], const glm::dvec3& t, const glm::dvec3 bd[3],
                        const glm::dvec3& q) {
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
  if (!ax.parallel) {
    bool all_pos = true;
    for (int i = 0; i < ax.count && all_pos; ++i)
      if (!(bool(g1[i] > 0) && bool(g2[i] > 0))) all_pos = false;
    if (all_pos) {
      st.cross = true;
      return st;
    }
    const P3<NT> at[3] = {a[0] + T, a[1] + T, a[2] + T};
    const P3<NT> bq[3] = {b[0] + Qv, b[1] + Qv, b[2] + Qv};
    // Axis 1 is n_U: g1 == 0 means T lies on the closed inner side of U's plane.
    if (bool(g1[1] == 0)) {
      st.mover_behind = true;
      P3<NT> f[2];
      int nf = 0;
      for (int k = 0; k < 3 && nf < 2; ++k)
        if (bool(dot(ax.nb, a[k]) == ax.amax[1])) f[nf++] = at[k];
      st.mover_behind_in_face = feature_in_open_triangle(f, nf, bq, ax.nb);
    }
    // Axis 0 is n_T: g2 == 0 means U lies on the closed inner side of T's plane.
    if (bool(g2[0] == 0)) {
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
        if (!(bool(g1[i] > 0) && bool(g2[i] > 0))) all_pos = false;
      st.coplanar_overlap = all_pos;
    }
  }
  return st;
}

// ---- hybrid classification: intervals, with only the undecided quantities redone exactly ----
// Same decisions as pair_state_nt<EX>, but each sign that the interval cannot decide (a cross
// product component, a gap on one axis) is recomputed alone in Mpzf; most touching pairs need
// only a few such signs instead of the whole pair.
struct Hybrid {
  const glm::dvec3* ad;
  const glm::dvec3* bd;
  glm::dvec3 t, q;
  P3<IA> a[3], b[3], ea[3], eb[3], na, nb, T, Qv;
  bool ex = false;
  P3<EX> A[3], B[3], EA[3], EB[3], NA, NB, TE, QE;

  Hybrid(const glm::dvec3* a_, const glm::dvec3& t_, const glm::dvec3* b_, const glm::dvec3& q_)
      : ad(a_), bd(b_), t(t_), q(q_) {
    for (int k = 0; k < 3; ++k) {
      a[k] = P3<IA>(ad[k]);
      b[k] = P3<IA>(bd[k]);
    }
    for (int k = 0; k < 3; ++k) {
      ea[k] = a[(k + 1) % 3] - a[k];
      eb[k] = b[(k + 1) % 3] - b[k];
    }
    na = cross(ea[0], a[2] - a[0]);
    nb = cross(eb[0], b[2] - b[0]);
    unitize(na, const_axis_d(ad));
    unitize(nb, const_axis_d(bd));
    T = P3<IA>(t);
    Qv = P3<IA>(q);
  }
  void need_ex() {
    if (ex) return;
    ex = true;
    for (int k = 0; k < 3; ++k) {
      A[k] = P3<EX>(ad[k]);
      B[k] = P3<EX>(bd[k]);
    }
    for (int k = 0; k < 3; ++k) {
      EA[k] = A[(k + 1) % 3] - A[k];
      EB[k] = B[(k + 1) % 3] - B[k];
    }
    NA = cross(EA[0], A[2] - A[0]);
    NB = cross(EB[0], B[2] - B[0]);
    unitize(NA, const_axis_d(ad));
    unitize(NB, const_axis_d(bd));
    TE = P3<EX>(t);
    QE = P3<EX>(q);
  }
  // Axis descriptors: 0 na, 1 nb, 2 ea[i] x eb[j], 3 nb (parallel), 4 nb x ea[i], 5 nb x eb[j].
  P3<IA> axis_ia(int kind, int i, int j) const {
    switch (kind) {
      case 0: return na;
      case 1: case 3: return nb;
      case 2: return cross(ea[i], eb[j]);
      case 4: return cross(nb, ea[i]);
      default: return cross(nb, eb[j]);
    }
  }
  P3<EX> axis_ex(int kind, int i, int j) {
    need_ex();
    switch (kind) {
      case 0: return NA;
      case 1: case 3: return NB;
      case 2: return cross(EA[i], EB[j]);
      case 4: return cross(NB, EA[i]);
      default: return cross(NB, EB[j]);
    }
  }
  void gaps_ex(int kind, int i, int j, int& s1, int& s2) {
    const P3<EX> n = axis_ex(kind, i, j);
    EX a0 = dot(n, A[0]), a1 = dot(n, A[1]), a2 = dot(n, A[2]);
    EX b0 = dot(n, B[0]), b1 = dot(n, B[1]), b2 = dot(n, B[2]);
    EX ot = dot(n, TE), oq = dot(n, QE);
    s1 = CGAL::sign(nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq);
    s2 = CGAL::sign(nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot);
  }
};

inline int sign_or_2(const IA& v) {
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return 2;
}

// Is the vector exactly zero? ia first, exact recomputation by `ex` when undecided.
template <class F>
bool zero_hybrid(const P3<IA>& v, F&& ex) {
  const int sx = sign_or_2(v.x), sy = sign_or_2(v.y), sz = sign_or_2(v.z);
  if ((sx != 0 && sx != 2) || (sy != 0 && sy != 2) || (sz != 0 && sz != 2)) return false;
  if (sx == 0 && sy == 0 && sz == 0) return true;
  return is_zero(ex());
}

PairState pair_state_hybrid(const glm::dvec3 ad[3], const glm::dvec3& t, const glm::dvec3 bd[3],
                            const glm::dvec3& q, int skip_coplanar) {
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
  if (!parallel) {
    bool all_pos = true;
    for (int k = 0; k < count && all_pos; ++k) all_pos = s1[k] > 0 && s2[k] > 0;
    if (all_pos) {
      st.cross = true;
      return st;
    }
    if (s1[1] == 0 || s2[0] == 0) return pair_state_nt<EX>(ad, t, bd, q);  // inner-side touch
    return st;
  }
  const bool opp = sign_or_2(dot(H.na, H.nb)) < 0;
  st.same_orientation = !opp;
  if (s1[0] == 0 && s2[0] == 0) {
    bool all_pos = true;
    for (int k = 1; k < count && all_pos; ++k) all_pos = s1[k] > 0 && s2[k] > 0;
    st.coplanar_overlap = all_pos;
  }
  return st;
}

// ---- along a line: interval pass (values as intervals, no axis bookkeeping) ----
PairLine pair_line_ia(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd,
                      double s_min, double s_max, const glm::dvec3 bd[3], const glm::dvec3& q,
                      bool closed_both) {
  PairLine out;
  const P3<IA> a[3] = {P3<IA>(ad[0]), P3<IA>(ad[1]), P3<IA>(ad[2])};
  const P3<IA> b[3] = {P3<IA>(bd[0]), P3<IA>(bd[1]), P3<IA>(bd[2])};
  const P3<IA> T0(t0), D(dd), Qv(q);
  Axes<IA> ax;
  build_axes(a, b, ax, const_axis_d(ad), const_axis_d(bd));
  out.parallel = ax.parallel;
  out.same_orientation = ax.same_orientation;
  IA lo(s_min), hi(s_max);
  bool has_olo = false, has_ohi = false, strict = true;
  IA olo(0.0), ohi(0.0);
  bool normal_moves = false;
  IA s_plane(0.0);
  for (int i = 0; i < ax.count; ++i) {
    const P3<IA>& n = ax.n[i];
    IA ot = dot(n, T0), oq = dot(n, Qv), k = dot(n, D);
    IA G1 = ax.amax[i] + ot - ax.bmin[i] - oq, G2 = ax.bmax[i] + oq - ax.amin[i] - ot;
    const bool in_open = !(ax.parallel && i == 0);
    if (!surely_nonzero(k)) {
      if (!bool(k == 0)) throw Uncertain("uncertain zero");
      if (bool(G1 < 0) || bool(G2 < 0)) return out;
      if (in_open && !(bool(G1 > 0) && bool(G2 > 0))) strict = false;
      continue;
    }
    IA L, H;
    if (k.inf() > 0) {
      L = -G1 / k;
      H = G2 / k;
    } else {
      L = -G2 / -k;
      H = G1 / -k;
    }
    lo = nmax(lo, L);
    hi = nmin(hi, H);
    if (in_open) {
      olo = has_olo ? nmax(olo, L) : L;
      ohi = has_ohi ? nmin(ohi, H) : H;
      has_olo = has_ohi = true;
    } else {
      normal_moves = true;
      s_plane = L;
    }
  }
  if (!bool(lo <= hi)) return out;
  out.touch = true;
  out.lo.iv = lo;
  out.hi.iv = hi;
  if (!ax.parallel) {
    if (strict && has_olo && bool(olo < ohi)) {
      out.has_exit = true;
      out.exit_s.iv = ohi;
      IA entry = nmax(olo, IA(s_min));
      if (bool(entry < nmin(ohi, IA(s_max)))) {
        out.pen = true;
        out.pen_s.iv = entry;
      }
    }
  } else if (closed_both && ax.same_orientation && strict) {
    if (normal_moves) {
      // Coplanar only at s_plane (inside [lo, hi] since touching there).
      if ((!has_olo || bool(olo < s_plane)) && (!has_ohi || bool(s_plane < ohi))) {
        out.pen = true;
        out.pen_s.iv = s_plane;
      }
    } else if (has_olo && bool(olo < ohi)) {
      IA entry = nmax(olo, IA(s_min));
      if (bool(entry < nmin(ohi, IA(s_max)))) {
        out.pen = true;
        out.pen_s.iv = entry;
      }
    }
  }
  return out;
}

// ---- along a line: exact pass (fractions, axis bookkeeping, exact values on request) ----
struct Fr {
  EX n, d;  // d > 0
};
inline bool less(const Fr& a, const Fr& b) { return a.n * b.d < b.n * a.d; }
inline Fr fr(double v) { return Fr{EX(v), EX(1.0)}; }
// -sign(k) * n, normalized in doubles.
inline glm::dvec3 constraint_normal(const P3<EX>& n, int ks) {
  glm::dvec3 v(CGAL::to_double(n.x), CGAL::to_double(n.y), CGAL::to_double(n.z));
  const double len = glm::length(v);
  if (!(len > 0) || !std::isfinite(len)) return glm::dvec3(0.0);
  return (ks > 0 ? -1.0 : 1.0) * v / len;
}
inline SValue to_svalue(const Fr& f, bool want_exact) {
  SValue s;
  Q qv = Q(f.n) / Q(f.d);
  s.iv = IA(CGAL::to_interval(qv));
  if (want_exact) {
    s.has_exact = true;
    s.exact = qv;
  }
  return s;
}

PairLine pair_line_ex(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd,
                      double s_min, double s_max, const glm::dvec3 bd[3], const glm::dvec3& q,
                      bool closed_both, bool want_exact) {
  PairLine out;
  const P3<EX> a[3] = {P3<EX>(ad[0]), P3<EX>(ad[1]), P3<EX>(ad[2])};
  const P3<EX> b[3] = {P3<EX>(bd[0]), P3<EX>(bd[1]), P3<EX>(bd[2])};
  const P3<EX> T0(t0), D(dd), Qv(q);
  Axes<EX> ax;
  build_axes(a, b, ax, const_axis_d(ad), const_axis_d(bd));
  out.parallel = ax.parallel;
  out.same_orientation = ax.same_orientation;
  Fr lo = fr(s_min), hi = fr(s_max), raw{}, olo{}, ohi{}, s_plane{};
  bool has_raw = false, has_olo = false, has_ohi = false, strict = true, normal_moves = false;
  int olo_axis = -1;
  glm::dvec3 olo_n(0.0), plane_n(0.0);
  for (int i = 0; i < ax.count; ++i) {
    const P3<EX>& n = ax.n[i];
    EX ot = dot(n, T0), oq = dot(n, Qv), k = dot(n, D);
    EX G1 = ax.amax[i] + ot - ax.bmin[i] - oq, G2 = ax.bmax[i] + oq - ax.amin[i] - ot;
    const bool in_open = !(ax.parallel && i == 0);
    const int ks = CGAL::sign(k);
    if (ks == 0) {
      if (G1 < 0 || G2 < 0) return out;
      if (in_open && !(G1 > 0 && G2 > 0)) strict = false;
      continue;
    }
    Fr L = ks > 0 ? Fr{-G1, k} : Fr{-G2, -k};
    Fr H = ks > 0 ? Fr{G2, k} : Fr{G1, -k};
    // Ties keep the earlier axis: face normals (vertex-face) come before edge x edge.
    if (!has_raw || less(raw, L)) {
      raw = L;
      out.raw_axis = ax.kind[i];
      out.raw_n = constraint_normal(n, ks);
      has_raw = true;
    }
    if (less(lo, L)) {
      lo = L;
      out.lo_axis = ax.kind[i];
      out.lo_n = constraint_normal(n, ks);
    }
    if (less(H, hi)) hi = H;
    if (in_open) {
      if (!has_olo || less(olo, L)) {
        olo = L;
        olo_axis = ax.kind[i];
        olo_n = constraint_normal(n, ks);
      }
      if (!has_ohi || less(H, ohi)) ohi = H;
      has_olo = has_ohi = true;
    } else {
      normal_moves = true;
      s_plane = L;
      plane_n = constraint_normal(n, ks);
    }
  }
  if (less(hi, lo)) return out;
  if (out.lo_axis < 0) out.lo_n = out.raw_n;
  out.touch = true;
  out.lo = to_svalue(lo, want_exact);
  out.hi = to_svalue(hi, want_exact);
  if (out.raw_axis < 0) out.raw_axis = ax.parallel ? 3 : 1;
  const Fr fmin = fr(s_min), fmax = fr(s_max);
  if (!ax.parallel) {
    if (strict && has_olo && less(olo, ohi)) {
      out.has_exit = true;
      out.exit_s = to_svalue(ohi, want_exact);
      Fr entry = less(olo, fmin) ? fmin : olo;
      Fr stop = less(ohi, fmax) ? ohi : fmax;
      if (less(entry, stop)) {
        out.pen = true;
        out.pen_s = to_svalue(entry, want_exact);
        out.pen_axis = less(olo, fmin) ? -1 : olo_axis;
        out.pen_n = olo_n;
      }
    }
  } else if (closed_both && ax.same_orientation && strict) {
    if (normal_moves) {
      if ((!has_olo || less(olo, s_plane)) && (!has_ohi || less(s_plane, ohi))) {
        out.pen = true;
        out.pen_s = to_svalue(s_plane, want_exact);
        out.pen_axis = 3;
        out.pen_n = plane_n;
      }
    } else if (has_olo && less(olo, ohi)) {
      Fr entry = less(olo, fmin) ? fmin : olo;
      Fr stop = less(ohi, fmax) ? ohi : fmax;
      if (less(entry, stop)) {
        out.pen = true;
        out.pen_s = to_svalue(entry, want_exact);
        out.pen_axis = less(olo, fmin) ? -1 : 4;
        out.pen_n = olo_n;
      }
    }
  }
  return out;
}

// See pair_cannot_penetrate_after (exact_kernel.h).
bool cannot_penetrate_after(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd,
                            double s_min, const glm::dvec3 bd[3], const glm::dvec3& q) {
  Hybrid H(ad, t0, bd, q);
  const P3<IA> nn = cross(H.na, H.nb);
  if (!(surely_nonzero(nn.x) || surely_nonzero(nn.y) || surely_nonzero(nn.z))) return false;
  const P3<IA> D(dd);
  const IA smin(s_min);
  // Leaving gap at s_min on axis n (IA): the gap that shrinks as s grows; k = n.d.
  struct Ax {
    int kind, i, j;
  };
  Ax todo[11];
  int nt = 0;
  auto test_ia = [&](int kind, int i, int j, const P3<IA>& n) {
    if (!(surely_nonzero(n.x) || surely_nonzero(n.y) || surely_nonzero(n.z))) return false;  // maybe 0
    const IA a0 = dot(n, H.a[0]), a1 = dot(n, H.a[1]), a2 = dot(n, H.a[2]);
    const IA b0 = dot(n, H.b[0]), b1 = dot(n, H.b[1]), b2 = dot(n, H.b[2]);
    const IA ot = dot(n, H.T), oq = dot(n, H.Qv), k = dot(n, D);
    const IA G1 = nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq;
    const IA G2 = nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot;
    if (!surely_nonzero(k)) {
      todo[nt++] = {kind, i, j};  // (k may be 0: a constant axis, decided exactly below)
      return false;
    }
    const IA gl = k.inf() > 0 ? G2 - smin * k : G1 + smin * k;
    if (gl.sup() <= 0) return true;
    if (gl.inf() <= 0) todo[nt++] = {kind, i, j};
    return false;
  };
  if (test_ia(0, 0, 0, H.na) || test_ia(1, 0, 0, H.nb)) return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (test_ia(2, i, j, cross(H.ea[i], H.eb[j]))) return true;
  if (nt == 0) return false;
  const P3<EX> DE(dd);
  const EX SE(s_min);
  for (int x = 0; x < nt; ++x) {
    const P3<EX> n = H.axis_ex(todo[x].kind, todo[x].i, todo[x].j);
    if (is_zero(n)) continue;  // no direction
    const EX a0 = dot(n, H.A[0]), a1 = dot(n, H.A[1]), a2 = dot(n, H.A[2]);
    const EX b0 = dot(n, H.B[0]), b1 = dot(n, H.B[1]), b2 = dot(n, H.B[2]);
    const EX ot = dot(n, H.TE), oq = dot(n, H.QE), k = dot(n, DE);
    const EX G1 = nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq;
    const EX G2 = nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot;
    const int ks = CGAL::sign(k);
    if (ks == 0) {
      if (CGAL::sign(G1) <= 0 || CGAL::sign(G2) <= 0) return true;  // never strictly inside
      continue;
    }
    const EX gl = ks > 0 ? G2 - SE * k : G1 + SE * k;
    if (CGAL::sign(gl) <= 0) return true;
  }
  return false;
}

// See pair_lo_is_start (exact_kernel.h).
bool lo_is_start(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd, double s_min,
                 const glm::dvec3 bd[3], const glm::dvec3& q) {
  Hybrid H(ad, t0, bd, q);
  const P3<IA> nn = cross(H.na, H.nb);
  if (!(surely_nonzero(nn.x) || surely_nonzero(nn.y) || surely_nonzero(nn.z))) return false;
  const P3<IA> D(dd);
  const IA smin(s_min);
  P3<EX> DE;
  EX SE;
  bool have_ex = false;
  // Entering gap at s_min on axis n (the one that grows with s) must be >= 0; constant axes
  // do not bound lo.
  auto ok = [&](int kind, int i, int j, const P3<IA>& n) {
    const IA a0 = dot(n, H.a[0]), a1 = dot(n, H.a[1]), a2 = dot(n, H.a[2]);
    const IA b0 = dot(n, H.b[0]), b1 = dot(n, H.b[1]), b2 = dot(n, H.b[2]);
    const IA ot = dot(n, H.T), oq = dot(n, H.Qv), k = dot(n, D);
    const IA G1 = nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq;
    const IA G2 = nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot;
    if (surely_nonzero(k)) {
      const IA ge = k.inf() > 0 ? G1 + smin * k : G2 - smin * k;
      if (ge.inf() >= 0) return true;
      if (ge.sup() < 0) return false;
    }
    // Undecided: exactly (a zero vector is no axis; k == 0 is a constant axis).
    const P3<EX> m = H.axis_ex(kind, i, j);
    if (is_zero(m)) return true;
    if (!have_ex) DE = P3<EX>(dd), SE = EX(s_min), have_ex = true;
    const EX ka = dot(m, DE);
    const int ks = CGAL::sign(ka);
    if (ks == 0) return true;
    const EX e0 = dot(m, H.A[0]), e1 = dot(m, H.A[1]), e2 = dot(m, H.A[2]);
    const EX f0 = dot(m, H.B[0]), f1 = dot(m, H.B[1]), f2 = dot(m, H.B[2]);
    const EX et = dot(m, H.TE), eq = dot(m, H.QE);
    const EX ge = ks > 0 ? nmax(e0, nmax(e1, e2)) + et - nmin(f0, nmin(f1, f2)) - eq + SE * ka
                         : nmax(f0, nmax(f1, f2)) + eq - nmin(e0, nmin(e1, e2)) - et - SE * ka;
    return CGAL::sign(ge) >= 0;
  };
  if (!ok(0, 0, 0, H.na) || !ok(1, 0, 0, H.nb)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!ok(2, i, j, cross(H.ea[i], H.eb[j]))) return false;
  return true;
}

}  // namespace

bool pair_lo_is_start(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d,
                      double s_min, const glm::dvec3 b[3], const glm::dvec3& q) {
  if (!std::isfinite(s_min)) return false;
  Protect protect;
  return lo_is_start(a, t0, d, s_min, b, q);
}

bool pair_cannot_penetrate_after(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d,
                                 double s_min, const glm::dvec3 b[3], const glm::dvec3& q) {
  if (!std::isfinite(s_min)) return false;
  Protect protect;
  return cannot_penetrate_after(a, t0, d, s_min, b, q);
}

PairState pair_state(const glm::dvec3 a[3], const glm::dvec3& t, const glm::dvec3 b[3],
                     const glm::dvec3& q, int skip_coplanar) {
  Protect protect;  // the exact parts (Mpzf) are integer arithmetic: rounding mode is harmless
  return pair_state_hybrid(a, t, b, q, skip_coplanar);
}

PairLine pair_line(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                   double s_max, const glm::dvec3 b[3], const glm::dvec3& q, bool closed_both,
                   bool want_exact) {
  if (!want_exact) {
    Protect protect;
    try {
      return pair_line_ia(a, t0, d, s_min, s_max, b, q, closed_both);
    } catch (const Uncertain&) {
    }
  }
  return pair_line_ex(a, t0, d, s_min, s_max, b, q, closed_both, want_exact);
}

}  // namespace exact
}  // namespace ofs

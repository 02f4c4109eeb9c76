// Private to geometry/exact/pair*.cpp: the per-pair primitive's shared building blocks. The
// candidate separating axes of a triangle pair (the facet normals of its Minkowski difference:
// n_T, n_U and the nine e_T x e_U, or for parallel planes n and the six in-plane edge
// normals) with the projections of both triangles, over any of the core's number types; and
// Hybrid, the pair in intervals with an exact (Mpzf) copy built only when a sign is uncertain.
#pragma once
#include "geometry/exact/internal/kernel.h"
#include "geometry/exact/internal/room.h"

namespace ofs {
namespace exact {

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
NT& comp(P3<NT>& n, int k) {
  return k == 0 ? n.x : (k == 1 ? n.y : n.z);
}
template <class NT>
void unitize(P3<NT>& n, int k) {
  if (k < 0) return;
  NT& c = comp(n, k);
  int sg;
  if (surely_nonzero(c))
    sg = surely_negative(c) ? -1 : 1;
  else
    return;  // interval that cannot decide (or a degenerate triangle): keep n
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
      case 1:
      case 3: return nb;
      case 2: return cross(ea[i], eb[j]);
      case 4: return cross(nb, ea[i]);
      default: return cross(nb, eb[j]);
    }
  }
  P3<EX> axis_ex(int kind, int i, int j) {
    need_ex();
    switch (kind) {
      case 0: return NA;
      case 1:
      case 3: return NB;
      case 2: return cross(EA[i], EB[j]);
      case 4: return cross(NB, EA[i]);
      default: return cross(NB, EB[j]);
    }
  }
  // Exact signs of the two gaps on an axis, less the erosion r * |n|_1 (r = 0: the gaps).
  void gaps_ex(int kind, int i, int j, int& s1, int& s2, double r = 0.0) {
    const P3<EX> n = axis_ex(kind, i, j);
    EX a0 = dot(n, A[0]), a1 = dot(n, A[1]), a2 = dot(n, A[2]);
    EX b0 = dot(n, B[0]), b1 = dot(n, B[1]), b2 = dot(n, B[2]);
    EX ot = dot(n, TE), oq = dot(n, QE);
    const EX w = r > 0 ? erosion_on(n, r) : EX(0.0);
    s1 = CGAL::sign(nmax(a0, nmax(a1, a2)) + ot - nmin(b0, nmin(b1, b2)) - oq - w);
    s2 = CGAL::sign(nmax(b0, nmax(b1, b2)) + oq - nmin(a0, nmin(a1, a2)) - ot - w);
  }
};

inline int sign_or_2(const IA& v) {
  if (v.inf() > 0) return 1;
  if (v.sup() < 0) return -1;
  if (v.inf() == 0 && v.sup() == 0) return 0;
  return 2;
}

}  // namespace exact
}  // namespace ofs

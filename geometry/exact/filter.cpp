// The exact core's fast path: a semi-static floating-point filter for the per-pair test, run in
// plain doubles (round to nearest) before any interval or exact arithmetic. Every sign it
// reports is certified: either |value| exceeds a rigorous forward error bound, or the sign is
// computed exactly (planes of axis-aligned faces, where a face-normal test is the exact sign of
// (a + t) - (b + q), done with Knuth's error-free two-sum). Anything it cannot certify is left
// undecided and the caller runs the interval/Mpzf path (geometry/exact/pairs.cpp), so the filter only
// ever changes speed, never an answer. Arithmetic and error model: geometry/exact/internal/filter_ops.h.
// This file: per-triangle filter data and the pair's state at one translation; along a line:
// geometry/exact/filter_line.cpp.
#include <cmath>

#include "geometry/exact/internal/filter_ops.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {
using namespace fops;

namespace {

// n x e for W's filter normal n (fw) and a double vector e, with a componentwise bound em on its
// error against the exact normal's direction times e: exact for an axis-aligned plane (a signed
// permutation of e), else the rounded product's error plus n's own.
V normal_cross(const TriFilter& fw, const V& e, V& em) {
  if (fw.axis >= 0) {
    const V m = glm::cross(fw.n, e);
    em = kU * vabs(m);
    return m;
  }
  bool z;
  const V m = cross_ebv(fw.n, e, em, z);
  em += fw.en * V(std::abs(e.y) + std::abs(e.z), std::abs(e.x) + std::abs(e.z), std::abs(e.x) + std::abs(e.y)) *
        (1.0 + 4 * kU);
  return m;
}

// Does the feature {p_k + op : on[k] == 0} (1 or 2 points on W's plane) meet the OPEN triangle
// W + ow? 1 yes, 0 no, 2 undecided. Orientation of a point f against W's edge i:
// n . (e_i x (f - w_i)) = (n x e_i) . (f - w_i), > 0 strictly inside that edge's line.
int feature_in_open(const glm::dvec3 w[3], const TriFilter& fw, const glm::dvec3& ow, const glm::dvec3 p[3],
                    const int on[3], const glm::dvec3& op, bool qexact) {
  int fk[2], nf = 0;
  for (int k = 0; k < 3 && nf < 2; ++k)
    if (on[k] == 0) fk[nf++] = k;
  if (nf == 0) return 2;
  const V D = op - ow;
  bool all_inside = true, any_undecided = false;
  for (int i = 0; i < 3; ++i) {
    const V e = w[(i + 1) % 3] - w[i];
    V em;
    const V m = normal_cross(fw, e, em);
    // Exact edge normal when the edge is axis-parallel (and exact) and n is exact.
    const bool mx_ok = qexact && fw.nx_ok && fw.epar[i] >= 0 && (fw.eexact >> i & 1);
    V mx(0.0);
    if (mx_ok) mx = (e[fw.epar[i]] > 0 ? 1.0 : -1.0) * glm::cross(fw.nx, unit(fw.epar[i]));
    bool all_out = true;  // every feature point on the closed outer side of this edge
    for (int f = 0; f < nf; ++f) {
      V x, ex;
      diff_plus(p[fk[f]], w[i], D, x, ex);
      double v, b;
      dot_vbv(m, em, x, ex, v, b);
      int sg = sgn(v, b);
      if (sg == 2 && mx_ok) sg = exact_dot_sign(mx, p[fk[f]], w[i], op, ow);
      // An exact edge and an exact normal (grid data): the orientation by expansions.
      if (sg == 2 && qexact && fw.nx_ok && (fw.eexact >> i & 1))
        sg = exact_cross_dot_sign(fw.nx, e, p[fk[f]], w[i], op, ow);
      if (sg == 2) {
        all_out = false;
        all_inside = false;
        any_undecided = true;
        continue;
      }
      if (sg > 0)
        all_out = false;
      else
        all_inside = false;
    }
    if (all_out) return 0;
  }
  if (all_inside) return 1;
  if (nf < 2 || any_undecided) return 2;
  // A segment f0 f1 in W's plane that no edge line of W separates: it meets the open triangle
  // iff its own line splits W's vertices strictly (some on each open side; all on one closed
  // side would leave the open interior strictly on that side). Orientation of w_j against the
  // line: n . ((f1 - f0) x (w_j - f0)) = (n x u) . (w_j - f0), u = f1 - f0.
  const glm::dvec3& f0 = p[fk[0]];
  const V u = p[fk[1]] - f0;
  const bool u_exact = exact_difference(p[fk[1]], f0, u);
  V em;
  const V m = normal_cross(fw, u, em);
  bool pos = false, neg = false;
  for (int j = 0; j < 3; ++j) {
    V x, ex;
    diff_plus(w[j], f0, -D, x, ex);
    double v, b;
    dot_vbv(m, em, x, ex, v, b);
    int sg = sgn(v, b);
    if (sg == 2 && qexact && fw.nx_ok && u_exact) sg = exact_cross_dot_sign(fw.nx, u, w[j], f0, ow, op);
    if (sg == 2) return 2;
    pos = pos || sg > 0;
    neg = neg || sg < 0;
  }
  return pos && neg ? 1 : 0;
}

}  // namespace

TriFilter make_tri_filter(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  TriFilter f;
  const V e[3] = {b - a, c - b, a - c};
  f.ok = in_range(a) && in_range(b) && in_range(c);
  for (const V& x : e)
    for (int i = 0; i < 3; ++i)
      if (x[i] != 0.0 && std::abs(x[i]) < kSmall) f.ok = false;
  for (int k = 0; k < 3; ++k)
    if (a[k] == b[k] && b[k] == c[k]) f.axis = static_cast<std::int8_t>(k);
  bool zero = false;
  f.n = cross_eb(e[0], c - a, f.en, zero);
  if (f.axis >= 0) {
    // The exact normal is (0, .., n_k, .., 0); its sign is the exact 2D orientation.
    const int k = f.axis;
    double s = 0.0;
    if (std::abs(f.n[k]) > f.en * kInflate) {
      s = f.n[k] > 0 ? 1.0 : -1.0;
    } else {
      const P3<EX> A(a), B(b), C(c);
      const P3<EX> n = cross(B - A, C - A);
      const EX& nk = k == 0 ? n.x : (k == 1 ? n.y : n.z);
      s = CGAL::sign(nk) == CGAL::POSITIVE ? 1.0 : (CGAL::sign(nk) == CGAL::NEGATIVE ? -1.0 : 0.0);
    }
    f.n = V(0.0);
    f.n[k] = s;
    f.en = 0.0;
    if (s == 0.0) f.ok = false;  // degenerate (callers skip those anyway)
  }
  const V v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const V& p = v[i];
    const V& r = v[(i + 1) % 3];
    if (exact_difference(r, p, e[i])) f.eexact |= static_cast<std::uint8_t>(1u << i);
    int zeros = 0, nz = -1;
    for (int k = 0; k < 3; ++k) {
      if (e[i][k] == 0.0)
        ++zeros;
      else
        nz = k;
    }
    if (zeros == 2) f.epar[i] = static_cast<std::int8_t>(nz);
  }
  if (f.axis >= 0) {
    f.nx_ok = true;
    f.nx = f.n;
  } else {
    // n = e_i x e_j with e_i = w u_k: n ∝ sign(w) u_k x e_j, exact when e_j is.
    for (int i = 0; i < 3 && !f.nx_ok; ++i) {
      if (f.epar[i] < 0) continue;
      for (int j = 0; j < 3 && !f.nx_ok; ++j) {
        if (j == i || !(f.eexact >> j & 1) || !(f.eexact >> i & 1)) continue;
        const V cand = glm::cross(unit(f.epar[i]), e[j]);  // exact: a signed permutation
        const int sg = dot_sign(f.n, f.en, cand, V(0.0));
        if (sg == 2) continue;
        f.nx = double(sg) * cand;
        f.nx_ok = true;
      }
    }
    // Else the rounded cross product of two exact edges, where no product or difference of
    // products rounded (coordinates of few significant bits: grid data, a 45-degree chamfer's
    // facets, which no edge of lies along an axis): the normal itself.
    if (!f.nx_ok && (f.eexact & 1u) && (f.eexact >> 2 & 1u)) {
      const V u = e[0], w = a - c;  // c - a = -(a - c), exact when e[2] is
      V n;
      bool exact = true;
      for (int k = 0; k < 3 && exact; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        double p1, r1, p2, r2;
        two_prod(u[i], -w[j], p1, r1);
        two_prod(u[j], -w[i], p2, r2);
        n[k] = p1 - p2;
        exact =
            r1 == 0.0 && r2 == 0.0 && two_sum_err(p1, -p2, n[k]) == 0.0 && (n[k] == 0.0 || std::abs(n[k]) >= kSmall);
      }
      if (exact && n != V(0.0)) {
        f.nx = n;
        f.nx_ok = true;
      }
    }
  }
  for (const V& p : v)
    if (!tiny_ok(p)) f.nx_ok = false, f.eexact = 0;
  return f;
}

bool pair_state_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                     const TriFilter& fb, const glm::dvec3& q, bool need_behind, PairState& st, int skip_coplanar,
                     bool samples_ok) {
  st = PairState();
  if (!fa.ok || !fb.ok || !in_range(t) || !in_range(q)) return false;
  const bool qexact = tiny_ok(t) && tiny_ok(q);  // exact sign routines allowed
  const V D = t - q;
  // Face axis n_U (static normal): signs of n_U . (a_k + t - b0 - q).
  int su[3];
  for (int k = 0; k < 3; ++k) {
    if (fb.axis >= 0) {
      const int ax = fb.axis;
      const int c = exact_sum_cmp(a[k][ax], t[ax], b[0][ax], q[ax]);
      su[k] = c == 2 ? 2 : (fb.n[ax] > 0 ? c : -c);
    } else {
      V x, ex;
      diff_plus(a[k], b[0], D, x, ex);
      su[k] = dot_sign(fb.n, fb.en, x, ex);
      if (su[k] == 2 && fb.nx_ok && qexact) su[k] = exact_dot_sign(fb.nx, a[k], b[0], t, q);
    }
  }
  const int g1u = smax3(su[0], su[1], su[2]), g2u = sneg(smin3(su[0], su[1], su[2]));
  if (g1u == -1 || g2u == -1) return true;  // separated
  // Face axis n_T (mover normal): signs of n_T . (b_j + q - a0 - t).
  int sv[3];
  for (int j = 0; j < 3; ++j) {
    if (fa.axis >= 0) {
      const int ax = fa.axis;
      const int c = exact_sum_cmp(b[j][ax], q[ax], a[0][ax], t[ax]);
      sv[j] = c == 2 ? 2 : (fa.n[ax] > 0 ? c : -c);
    } else {
      V x, ex;
      diff_plus(b[j], a[0], -D, x, ex);
      sv[j] = dot_sign(fa.n, fa.en, x, ex);
      if (sv[j] == 2 && fa.nx_ok && qexact) sv[j] = exact_dot_sign(fa.nx, b[j], a[0], q, t);
    }
  }
  const int g1t = sneg(smin3(sv[0], sv[1], sv[2])), g2t = smax3(sv[0], sv[1], sv[2]);
  if (g1t == -1 || g2t == -1) return true;
  // Only penetration evidence wanted (skip_coplanar >= 0: the parts are known to touch), and
  // each triangle weakly on the outer side of the other's plane, touching it, not in it (a
  // convex shaft's facets against its zero-clearance hole's): no crossing (that needs a strict
  // straddle), no inner-side touch, no coplanar overlap (neither lies in the other's plane).
  // Nothing to report; whether they touch is not decided (the caller knows its parts touch).
  if (skip_coplanar >= 0 && smin3(su[0], su[1], su[2]) == 0 && smax3(su[0], su[1], su[2]) == 1 &&
      smin3(sv[0], sv[1], sv[2]) == 0 && smax3(sv[0], sv[1], sv[2]) == 1)
    return true;

  // Parallel planes?
  bool parallel;
  if (mixed(su) || mixed(sv)) {
    parallel = false;
  } else if (fa.axis >= 0 && fb.axis >= 0) {
    parallel = fa.axis == fb.axis;
  } else if (fa.axis >= 0 || fb.axis >= 0) {
    parallel = false;
  } else {
    if (normals_certainly_cross(fa.n, fa.en, fb.n, fb.en)) {
      parallel = false;
    } else if (fa.nx_ok && fb.nx_ok) {
      const V& m = fa.nx;
      const V& n = fb.nx;
      parallel = exact_2x2_sign(m.y, n.z, m.z, n.y) == 0 && exact_2x2_sign(m.z, n.x, m.x, n.z) == 0 &&
                 exact_2x2_sign(m.x, n.y, m.y, n.x) == 0;
    } else {
      return false;  // possibly parallel: exact path
    }
  }

  // The inner-side touches (a touching pair that does not cross): the mover triangle weakly
  // behind the static plane (g1u == 0), the static one behind the mover's (g2t == 0), and
  // whether the feature on the plane meets the other's open face (exact feature tests). False
  // when a test is undecided. (Without need_behind the flags are left false: the caller does
  // not use them.)
  auto inner_side = [&] {
    if (!need_behind) return true;
    if (g1u == 0) {
      st.mover_behind = true;
      const int r = feature_in_open(b, fb, q, a, su, t, qexact);
      if (r == 2) return false;
      st.mover_behind_in_face = r == 1;
    }
    if (g2t == 0) {
      st.static_behind = true;
      const int r = feature_in_open(a, fa, t, b, sv, q, qexact);
      if (r == 2) return false;
      st.static_behind_in_face = r == 1;
    }
    return true;
  };
  // Only penetration evidence wanted, the planes not parallel, and a face gap exactly zero: the
  // pair can neither cross (every gap would be positive) nor overlap in a plane, so what it can
  // hold is an inner-side touch, which the feature tests decide on their own (a feature that
  // meets the other's open face is a common point). The edge axes would only tell whether the
  // pair touches: with no inner side that reports nothing; with one, samples_ok lets the pair
  // be reported touching without asking (its triangles then serve only as rule (4)'s samples,
  // which a triangle of a pair that does not touch serves soundly too).
  if (!parallel && skip_coplanar >= 0 && g1u != 2 && g2u != 2 && g1t != 2 && g2t != 2 &&
      (g1u == 0 || g2u == 0 || g1t == 0 || g2t == 0)) {
    if (!need_behind || (g1u != 0 && g2t != 0)) return true;  // nothing to report
    if (samples_ok) {
      st.touch = true;
      if (inner_side()) return true;
      st = PairState();
      return false;
    }
  }

  const V da[3] = {V(0.0), a[1] - a[0], a[2] - a[0]};
  const V db[3] = {V(0.0), b[1] - b[0], b[2] - b[0]};
  V x0, ex0;
  diff_plus(a[0], b[0], D, x0, ex0);

  if (parallel) {
    // Exactly parallel (both nx exact), not separated along the normal: coplanar (all su == 0).
    if (su[0] != 0 || su[1] != 0 || su[2] != 0) return false;
    int ic = 0;
    while (ic < 2 && fb.nx[ic] == 0.0) ++ic;
    const bool same = (fa.nx[ic] > 0) == (fb.nx[ic] > 0);                  // parallel: same zero pattern
    if (skip_coplanar == 0 || (skip_coplanar == 1 && !same)) return true;  // nothing to report
    const V ea[3] = {da[1], a[2] - a[1], -da[2]};
    const V eb[3] = {db[1], b[2] - b[1], -db[2]};
    const V& n = fb.nx;  // exact
    bool any_zero = false, undecided = false;
    for (int k = 0; k < 6; ++k) {
      const V& e = k < 3 ? ea[k] : eb[k - 3];
      V m, em;
      if (fb.axis >= 0) {
        m = glm::cross(n, e);  // exact: a signed permutation of e's components
        em = kU * vabs(m);
      } else {
        bool z;
        m = cross_ebv(n, e, em, z);
      }
      int s1, s2;
      axis_gaps(m, em, da, db, x0, ex0, s1, s2);
      if (s1 == -1 || s2 == -1) return true;  // separated in the plane
      if (s1 == 2 || s2 == 2) undecided = true;
      if (s1 == 0 || s2 == 0) any_zero = true;
    }
    if (undecided) return false;
    st.touch = true;
    st.coplanar_overlap = !any_zero;
    st.same_orientation = same;
    return true;
  }

  // Not parallel: the nine edge-edge axes.
  const V ea[3] = {da[1], a[2] - a[1], -da[2]};
  const V eb[3] = {db[1], b[2] - b[1], -db[2]};
  bool undecided = g1u == 2 || g2u == 2 || g1t == 2 || g2t == 2;
  bool all_pos = g1u == 1 && g2u == 1 && g1t == 1 && g2t == 1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      bool z;
      V ec;
      V c;
      // An axis-parallel edge times an exact edge: an exact positive multiple of e_i x e_j.
      bool cx = false;
      // Both edges exact (grid data): the gap signs can be had exactly below.
      const bool ex_edges = qexact && (fa.eexact >> i & 1) && (fb.eexact >> j & 1);
      if (ex_edges) {
        if (fa.epar[i] >= 0) {
          const int k = fa.epar[i];
          c = (ea[i][k] > 0 ? 1.0 : -1.0) * glm::cross(unit(k), eb[j]);
          cx = true;
        } else if (fb.epar[j] >= 0) {
          const int k = fb.epar[j];
          c = (eb[j][k] > 0 ? 1.0 : -1.0) * glm::cross(ea[i], unit(k));
          cx = true;
        }
      }
      if (cx) {
        if (c == V(0.0)) continue;  // exactly parallel edges: no axis
        ec = V(0.0);
      } else {
        c = cross_ebv(ea[i], eb[j], ec, z);
        if (z) continue;  // exactly parallel edges: no axis
        if (sgn(c.x, ec.x) == 2 && sgn(c.y, ec.y) == 2 && sgn(c.z, ec.z) == 2) {
          // Possibly a zero axis: exact edges tell (each component an exact 2x2 sign).
          if (!ex_edges) {
            undecided = true;
            continue;
          }
          if (exact_2x2_sign(ea[i].y, eb[j].z, ea[i].z, eb[j].y) == 0 &&
              exact_2x2_sign(ea[i].z, eb[j].x, ea[i].x, eb[j].z) == 0 &&
              exact_2x2_sign(ea[i].x, eb[j].y, ea[i].y, eb[j].x) == 0)
            continue;  // exactly parallel edges: no axis
        }
      }
      int s1, s2;
      axis_gaps(c, ec, da, db, x0, ex0, s1, s2);
      if ((cx || ex_edges) && (s1 == 2 || s2 == 2)) {
        // Exact: g1 = max over (k, l) of sign c.(a_k - b_l + t - q), g2 = -min of the same.
        // c is orthogonal to both edges, so an edge's two ends give the same value: the start
        // of each edge and the vertex off it suffice. c is exact (cx), else the rounded
        // ea x eb within ec, whose undecided signs the exact product gives (exact edges).
        const int ks[2] = {i, (i + 2) % 3}, ls[2] = {j, (j + 2) % 3};
        int mx = -2, mn = 2;
        for (int k : ks)
          for (int l : ls) {
            V x, ex;
            diff_plus(a[k], b[l], D, x, ex);
            double v, bnd;
            dot_vbv(c, ec, x, ex, v, bnd);
            int sg = sgn(v, bnd);
            if (sg == 2)
              sg = cx ? exact_dot_sign(c, a[k], b[l], t, q) : exact_cross_dot_sign(ea[i], eb[j], a[k], b[l], t, q);
            mx = std::max(mx, sg);
            mn = std::min(mn, sg);
          }
        if (mx != 2) s1 = mx, s2 = -mn;  // (a 2 left: undecided, as before)
      }
      if (s1 == -1 || s2 == -1) {
        st = PairState();
        return true;
      }
      if (s1 == 2 || s2 == 2) undecided = true;
      if (s1 != 1 || s2 != 1) all_pos = false;
    }
  if (undecided) return false;
  st.touch = true;
  if (all_pos) {
    st.cross = true;
    return true;
  }
  // Touching without crossing. Inner-side touches need the exact feature tests.
  return inner_side();
}

int eroded_cross_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                      const TriFilter& fb, const glm::dvec3& q, double r) {
  if (!fa.ok || !fb.ok || !in_range(t) || !in_range(q) || !(r >= 0.0) || !(r <= kBig)) return 2;
  const V D = t - q;
  const V da[3] = {V(0.0), a[1] - a[0], a[2] - a[0]};
  const V db[3] = {V(0.0), b[1] - b[0], b[2] - b[0]};
  V x0, ex0;
  diff_plus(a[0], b[0], D, x0, ex0);
  // One axis c (componentwise error ec against the exact axis): 0 when a gap is certainly not
  // deeper than the erosion r |c|_1 (of the exact axis), 1 when both certainly are, 2 unsure.
  auto axis = [&](const V& c, const V& ec) {
    double g1, e1, g2, e2;
    axis_gap_values(c, ec, da, db, x0, ex0, g1, e1, g2, e2);
    const double w = r * (std::abs(c.x) + std::abs(c.y) + std::abs(c.z));
    const double ew = (r * (ec.x + ec.y + ec.z) + 4.01 * kU * w) * kInflate + kEta;
    if (!std::isfinite(g1 + g2 + e1 + e2 + w + ew)) return 2;
    if (g1 + e1 <= w - ew || g2 + e2 <= w - ew) return 0;
    return g1 - e1 > w + ew && g2 - e2 > w + ew ? 1 : 2;
  };
  bool unsure = false;
  for (const TriFilter* f : {&fa, &fb}) {
    const int k = axis(f->n, V(f->en));
    if (k == 0) return 0;
    unsure = unsure || k == 2;
  }
  const V ea[3] = {da[1], a[2] - a[1], -da[2]};
  const V eb[3] = {db[1], b[2] - b[1], -db[2]};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      bool z;
      V ec;
      const V c = cross_ebv(ea[i], eb[j], ec, z);
      if (z) continue;  // exactly parallel edges: no axis
      // (An axis whose exact value is zero has gaps of zero: never 0 or 1 above.)
      const int k = axis(c, ec);
      if (k == 0) return 0;
      unsure = unsure || k == 2;
    }
  return unsure ? 2 : 1;
}

}  // namespace exact
}  // namespace ofs

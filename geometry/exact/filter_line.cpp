// The double-precision filter along a line t0 + s*d (see geometry/exact/filter.cpp): the certified
// lower end of a triangle pair's touch interval, or of its penetration (crossing) interval,
// for the time of impact's best-first search; and exact comparison of the fractions it
// returns for ends set by axis-aligned face normals.
#include <cmath>

#include "geometry/exact/internal/filter_ops.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {
using namespace fops;

bool pair_line_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                    double s_max, const glm::dvec3 b[3], const TriFilter& fb, const glm::dvec3& q, bool& touch,
                    double& lo_inf, double& lo_sup, double cut_above, double cut_at_or_above, LineMode mode,
                    bool closed_both, Frac* exact_lo, double erosion) {
  touch = false;
  if (erosion > 0.0) exact_lo = nullptr;  // (its exact fractions carry no erosion term)
  if (!(erosion >= 0.0 && erosion <= kBig)) return false;
  if (exact_lo) exact_lo->nn = 0;
  const bool pen_mode = mode == LineMode::Penetration;
  if (!fa.ok || !fb.ok || !in_range(t0) || !in_range(q) || !in_range(d)) return false;
  if (!(std::abs(s_min) <= kBig && std::abs(s_max) <= kBig)) return false;
  for (int i = 0; i < 3; ++i)
    if (d[i] != 0.0 && std::abs(d[i]) < kSmall) return false;
  // Parallel planes?
  bool parallel;
  if (fa.axis >= 0 && fb.axis >= 0) {
    parallel = fa.axis == fb.axis;
  } else if (fa.axis >= 0 || fb.axis >= 0) {
    parallel = false;
  } else {
    if (!normals_certainly_cross(fa.n, fa.en, fb.n, fb.en)) return false;  // possibly parallel: exact path
    parallel = false;
  }
  const V D = t0 - q;
  const V da[3] = {V(0.0), a[1] - a[0], a[2] - a[0]};
  const V db[3] = {V(0.0), b[1] - b[0], b[2] - b[0]};
  const V ea[3] = {da[1], a[2] - a[1], -da[2]};
  const V eb[3] = {db[1], b[2] - b[1], -db[2]};
  V x0, ex0;
  diff_plus(a[0], b[0], D, x0, ex0);
  double lo_i = s_min, lo_s = s_min, hi_i = s_max, hi_s = s_max;
  bool undecided = false;
  // Penetration mode: a constant axis of the open crossing set whose gap is certainly not
  // strictly positive (the open crossing interval is then empty).
  bool never_open = false;
  bool moved = false;  // some axis moves along d (always, for non-degenerate triangles)
  // The exact-axis L with the largest certain lower bound (its exact value as a Frac), and the
  // largest upper bound of every other axis's L: when best_inf >= other_sup, lo is that L.
  double best_inf = -HUGE_VAL, best_sup = -HUGE_VAL, other_sup = -HUGE_VAL;
  Frac best_frac;
  // One axis: the s-interval where the projections overlap. False: never touches (certain).
  // open_axis: the axis bounds the open crossing set (every axis but a parallel pair's normal).
  auto axis = [&](const V& c, const V& ec, int exact_axis, double sign, bool open_axis = true) -> bool {
    double g1, e1, g2, e2;
    double t1[4], t2[4];  // exact axis: g1, g2 as exact sums of these doubles
    if (exact_axis >= 0) {
      // c = sign * e_k exactly: g1 = sign * ((a_k + t0) - (b_k + q)) at the extreme vertices.
      const int k = exact_axis;
      const double amax = std::max({a[0][k], a[1][k], a[2][k]}), amin = std::min({a[0][k], a[1][k], a[2][k]});
      const double bmax = std::max({b[0][k], b[1][k], b[2][k]}), bmin = std::min({b[0][k], b[1][k], b[2][k]});
      auto exact_diff = [&](double p, double tp, double r, double tr, double& v, double& e) {
        // v ~ (p + tp) - (r + tr), |error| <= e; e == 0 when v is exact.
        const double s1 = p + tp, s2 = r + tr;
        if (!(std::abs(s1) <= 1e300 && std::abs(s2) <= 1e300)) {
          v = 0;
          e = HUGE_VAL;
          return;
        }
        const double f1 = two_sum_err(p, tp, s1), f2 = two_sum_err(r, tr, s2);
        v = s1 - s2;
        const double f3 = two_sum_err(s1, -s2, v);
        e = (std::abs(f1) + std::abs(f2) + std::abs(f3)) * (1.0 + 4 * kU);
      };
      double p1, q1, p2, q2;
      if (sign > 0) {
        exact_diff(amax, t0[k], bmin, q[k], p1, q1);  // g1
        exact_diff(bmax, q[k], amin, t0[k], p2, q2);  // g2
        t1[0] = amax, t1[1] = t0[k], t1[2] = -bmin, t1[3] = -q[k];
        t2[0] = bmax, t2[1] = q[k], t2[2] = -amin, t2[3] = -t0[k];
      } else {
        exact_diff(bmax, q[k], amin, t0[k], p1, q1);
        exact_diff(amax, t0[k], bmin, q[k], p2, q2);
        t1[0] = bmax, t1[1] = q[k], t1[2] = -amin, t1[3] = -t0[k];
        t2[0] = amax, t2[1] = t0[k], t2[2] = -bmin, t2[3] = -q[k];
      }
      g1 = p1, e1 = q1, g2 = p2, e2 = q2;
    } else {
      axis_gap_values(c, ec, da, db, x0, ex0, g1, e1, g2, e2);
    }
    // Penetration mode with an erosion radius: the open set's gaps less r |c|_1 (the exact
    // axis's; c = sign e_k for an exact axis).
    if (pen_mode && open_axis && erosion > 0.0) {
      const double l1 = exact_axis >= 0 ? 1.0 : std::abs(c.x) + std::abs(c.y) + std::abs(c.z);
      const double w = erosion * l1;
      const double ew = exact_axis >= 0 ? 0.0 : erosion * (ec.x + ec.y + ec.z) + 4.01 * kU * w;
      g1 -= w, g2 -= w;
      e1 = (e1 + ew + 2.01 * kU * std::abs(g1)) * kInflate + kEta;
      e2 = (e2 + ew + 2.01 * kU * std::abs(g2)) * kInflate + kEta;
    }
    // k = c.d
    const double kv = glm::dot(c, d);
    // No kEta here: nonzero components of c and d are large enough that no product underflows.
    const double kb =
        exact_axis >= 0 ? 0.0 : ((3.01 * kU) * glm::dot(vabs(c), vabs(d)) + glm::dot(ec, vabs(d))) * kInflate;
    if (kv == 0.0 && kb == 0.0) {
      // Exactly zero (every product has an exact zero factor): the gaps are constant.
      if (g1 < -e1 || g2 < -e2) return false;
      if (pen_mode && open_axis) {
        // The open set needs both gaps > 0: certain when g > e, certainly not when g <= -e
        // (the exact gap is then <= g + e <= 0).
        if (g1 <= -e1 || g2 <= -e2)
          never_open = true;
        else if (!(g1 > e1 && g2 > e2))
          undecided = true;
        return true;
      }
      if (!(g1 >= e1 && g2 >= e2)) undecided = true;  // (>= 0 certain needs g >= e)
      return true;
    }
    if (!(std::abs(kv) > kb)) {
      undecided = true;
      return true;
    }
    moved = true;
    // L = -G1 / k, H = G2 / k for k > 0 (swapped for k < 0).
    const double kk = std::abs(kv);
    const double gl = kv > 0 ? -g1 : -g2, el = kv > 0 ? e1 : e2;
    const double gh = kv > 0 ? g2 : g1, eh = kv > 0 ? e2 : e1;
    const double L = gl / kk, H = gh / kk;
    auto err = [&](double r, double gv, double ev) {
      if (ev == 0.0 && kb == 0.0 && product_is(r, kk, gv)) return 0.0;
      return ((ev + std::abs(r) * kb) / (kk - kb) + 2 * kU * std::abs(r)) * kInflate + kEta;
    };
    const double eL = err(L, gl, el), eH = err(H, gh, eh);
    if (!std::isfinite(eL) || !std::isfinite(eH)) {
      undecided = true;
      return true;
    }
    if (exact_lo && exact_axis >= 0 && frac_terms_ok(kv > 0 ? t1 : t2, kk) && L - eL > best_inf) {
      other_sup = std::max(other_sup, best_sup);
      best_inf = L - eL;
      best_sup = L + eL;
      const double* g = kv > 0 ? t1 : t2;  // L = -g / kk
      for (int x = 0; x < 4; ++x) best_frac.num[x] = -g[x];
      best_frac.nn = 4;
      best_frac.den = kk;
    } else {
      other_sup = std::max(other_sup, L + eL);
    }
    lo_i = std::max(lo_i, L - eL);
    lo_s = std::max(lo_s, L + eL);
    hi_i = std::min(hi_i, H - eH);
    hi_s = std::min(hi_s, H + eH);
    return true;
  };
  const V zero(0.0);
  // lo_i is a certain lower bound of the pair's lo at every step. In penetration mode, lo_i
  // >= hi_s means lo >= hi: the open crossing interval is certainly empty.
  auto cut = [&] { return lo_i > cut_above || lo_i >= cut_at_or_above || never_open || (pen_mode && lo_i >= hi_s); };
  if (!parallel) {
    if (!axis(fa.n, V(fa.en), fa.axis, fa.axis >= 0 ? fa.n[fa.axis] : 0.0)) return true;
    if (!axis(fb.n, V(fb.en), fb.axis, fb.axis >= 0 ? fb.n[fb.axis] : 0.0)) return true;
    if (cut()) return true;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        bool z;
        V ec;
        const V c = cross_ebv(ea[i], eb[j], ec, z);
        if (z) continue;
        if (sgn(c.x, ec.x) == 2 && sgn(c.y, ec.y) == 2 && sgn(c.z, ec.z) == 2) return false;
        if (!axis(c, ec, -1, 0.0)) return true;
        if (lo_i > hi_s || cut()) return true;  // certainly empty, or cut
      }
  } else {
    if (pen_mode) {
      // Parallel planes penetrate only as a coplanar same-orientation overlap of closed parts.
      if (!closed_both || fa.n[fa.axis] != fb.n[fb.axis]) return true;
      // Coplanar at a single s (the normal moves): left to the exact path.
      if (d[fb.axis] != 0.0) return false;
    }
    if (!axis(fb.n, zero, fb.axis, fb.n[fb.axis], false)) return true;
    if (cut()) return true;
    for (int k = 0; k < 6; ++k) {
      const V& e = k < 3 ? ea[k] : eb[k - 3];
      const V m = glm::cross(fb.n, e);  // exact signed permutation of e
      if (!axis(m, kU * vabs(m), -1, 0.0)) return true;
      if (lo_i > hi_s || cut()) return true;
    }
  }
  if (lo_i > hi_s || cut()) return true;  // certainly no touch in [s_min, s_max], or cut
  if (undecided || (pen_mode && !moved)) return false;
  // Touch needs lo <= hi; penetration (the open crossing interval, clipped, non-empty) lo < hi,
  // and then starts at lo (the entry max(olo, s_min) is lo: every axis is open, or the normal
  // axis of a parallel pair is constant).
  if (pen_mode ? !(lo_s < hi_i) : !(lo_s <= hi_i)) return false;
  touch = true;
  lo_inf = lo_i;
  lo_sup = lo_s;
  if (exact_lo && best_frac.nn && best_inf >= other_sup && best_inf >= s_min) *exact_lo = best_frac;
  return true;
}

int frac_cmp(const Frac& a, const Frac& b) {
  double x[16];
  int n = 0;
  for (int i = 0; i < a.nn; ++i) {
    two_prod(a.num[i], b.den, x[n], x[n + 1]);
    n += 2;
  }
  for (int i = 0; i < b.nn; ++i) {
    two_prod(-b.num[i], a.den, x[n], x[n + 1]);
    n += 2;
  }
  return exact_sum_sign(x, n);
}

}  // namespace exact
}  // namespace ofs

// The per-triangle-pair primitive along a line x = t0 + s*d (see geometry/exact/pairs.cpp for the
// axes): the s-interval where the pair touches, where its interiors cross (penetration) and
// where that ends, as rationals in the inputs. An interval pass first (values as intervals);
// when a sign is uncertain, or exact values are asked for, the exact pass (Mpzf fractions,
// Gmpq values, and the axis that set each end).
#include <cmath>

#include "geometry/exact/internal/pair_axes.h"

namespace ofs {
namespace exact {
namespace {

// ---- along a line: interval pass (values as intervals, no axis bookkeeping) ----
PairLine pair_line_ia(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd, double s_min, double s_max,
                      const glm::dvec3 bd[3], const glm::dvec3& q, bool closed_both, double r) {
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
    // The open (penetration) set's gaps: eroded by r |n|_1.
    const IA w = in_open && r > 0 ? erosion_on(n, r) : IA(0.0);
    const IA G1o = G1 - w, G2o = G2 - w;
    if (!surely_nonzero(k)) {
      if (!bool(k == 0)) throw Uncertain("uncertain zero");
      if (bool(G1 < 0) || bool(G2 < 0)) return out;
      if (in_open && !(bool(G1o > 0) && bool(G2o > 0))) strict = false;
      continue;
    }
    IA L, H, Lo, Ho;
    if (k.inf() > 0) {
      L = -G1 / k;
      H = G2 / k;
      Lo = -G1o / k;
      Ho = G2o / k;
    } else {
      L = -G2 / -k;
      H = G1 / -k;
      Lo = -G2o / -k;
      Ho = G1o / -k;
    }
    lo = nmax(lo, L);
    hi = nmin(hi, H);
    if (in_open) {
      olo = has_olo ? nmax(olo, Lo) : Lo;
      ohi = has_ohi ? nmin(ohi, Ho) : Ho;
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
inline SValue to_svalue(const Fr& f, bool want_exact, bool tight = true) {
  SValue s;
  if (!want_exact && !tight) {
    // An enclosure only (no Gmpq): the caller does not use this value.
    Protect protect;
    s.iv = IA(CGAL::to_interval(f.n)) / IA(CGAL::to_interval(f.d));
    return s;
  }
  Q qv = Q(f.n) / Q(f.d);
  s.iv = IA(CGAL::to_interval(qv));
  if (want_exact) {
    s.has_exact = true;
    s.exact = qv;
  }
  return s;
}

PairLine pair_line_ex(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd, double s_min, double s_max,
                      const glm::dvec3 bd[3], const glm::dvec3& q, bool closed_both, bool want_exact, unsigned values,
                      double r) {
  // Exact values asked for: only those in `values`; the others get a plain enclosure.
  auto want = [&](unsigned bit) { return want_exact && (values & bit); };
  auto tight = [&](unsigned bit) { return !want_exact || (values & bit); };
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
    const EX w = in_open && r > 0 ? erosion_on(n, r) : EX(0.0);
    const EX G1o = G1 - w, G2o = G2 - w;  // the open set's gaps, eroded by r |n|_1
    const int ks = CGAL::sign(k);
    if (ks == 0) {
      if (G1 < 0 || G2 < 0) return out;
      if (in_open && !(G1o > 0 && G2o > 0)) strict = false;
      continue;
    }
    Fr L = ks > 0 ? Fr{-G1, k} : Fr{-G2, -k};
    Fr H = ks > 0 ? Fr{G2, k} : Fr{G1, -k};
    const Fr Lo = r > 0 ? (ks > 0 ? Fr{-G1o, k} : Fr{-G2o, -k}) : L;
    const Fr Ho = r > 0 ? (ks > 0 ? Fr{G2o, k} : Fr{G1o, -k}) : H;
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
      if (!has_olo || less(olo, Lo)) {
        olo = Lo;
        olo_axis = ax.kind[i];
        olo_n = constraint_normal(n, ks);
      }
      if (!has_ohi || less(Ho, ohi)) ohi = Ho;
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
  out.lo = to_svalue(lo, want(kLineLo), tight(kLineLo));
  out.hi = to_svalue(hi, want(kLineHi), tight(kLineHi));
  if (out.raw_axis < 0) out.raw_axis = ax.parallel ? 3 : 1;
  const Fr fmin = fr(s_min), fmax = fr(s_max);
  if (!ax.parallel) {
    if (strict && has_olo && less(olo, ohi)) {
      out.has_exit = true;
      out.exit_s = to_svalue(ohi, want(kLineExit), tight(kLineExit));
      Fr entry = less(olo, fmin) ? fmin : olo;
      Fr stop = less(ohi, fmax) ? ohi : fmax;
      if (less(entry, stop)) {
        out.pen = true;
        out.pen_s = to_svalue(entry, want(kLinePen), tight(kLinePen));
        out.pen_axis = less(olo, fmin) ? -1 : olo_axis;
        out.pen_n = olo_n;
      }
    }
  } else if (closed_both && ax.same_orientation && strict) {
    if (normal_moves) {
      if ((!has_olo || less(olo, s_plane)) && (!has_ohi || less(s_plane, ohi))) {
        out.pen = true;
        out.pen_s = to_svalue(s_plane, want(kLinePen), tight(kLinePen));
        out.pen_axis = 3;
        out.pen_n = plane_n;
      }
    } else if (has_olo && less(olo, ohi)) {
      Fr entry = less(olo, fmin) ? fmin : olo;
      Fr stop = less(ohi, fmax) ? ohi : fmax;
      if (less(entry, stop)) {
        out.pen = true;
        out.pen_s = to_svalue(entry, want(kLinePen), tight(kLinePen));
        out.pen_axis = less(olo, fmin) ? -1 : 4;
        out.pen_n = olo_n;
      }
    }
  }
  return out;
}

}  // namespace

PairLine pair_line(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                   const glm::dvec3 b[3], const glm::dvec3& q, bool closed_both, bool want_exact, unsigned values,
                   double r) {
  ++exact_stats().slow_pairs;
  if (!want_exact) {
    Protect protect;
    try {
      return pair_line_ia(a, t0, d, s_min, s_max, b, q, closed_both, r);
    } catch (const Uncertain&) {
    }
  }
  return pair_line_ex(a, t0, d, s_min, s_max, b, q, closed_both, want_exact, values, r);
}

}  // namespace exact
}  // namespace ofs

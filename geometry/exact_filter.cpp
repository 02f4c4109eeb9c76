// The exact core's fast path: a semi-static floating-point filter for the per-pair test, run in
// plain doubles (round to nearest) before any interval or exact arithmetic. Every sign it
// reports is certified: either |value| exceeds a rigorous forward error bound, or the sign is
// computed exactly (planes of axis-aligned faces, where a face-normal test is the exact sign of
// (a + t) - (b + q), done with Knuth's error-free two-sum). Anything it cannot certify is left
// undecided and the caller runs the interval/Mpzf path (exact_pairs.cpp), so the filter only
// ever changes speed, never an answer.
//
// Error model: u = 2^-53; for a rounded operation r = fl(x op y), |r - (x op y)| <= u |r| (no
// underflow: coordinates are restricted to a safe range, checked at build and per query, and a
// tiny absolute term covers underflow of products). Bounds are inflated by (1 + 1e-10) for the
// rounding of their own evaluation.
#include <cmath>

#include "geometry/exact_kernel.h"

namespace ofs {
namespace exact {
namespace {

constexpr double kU = 0x1p-53;
constexpr double kEta = 1e-300;      // covers underflow of products (each < 2^-1074)
constexpr double kInflate = 1.0 + 1e-10;
constexpr double kBig = 1e90;        // coordinates up to this magnitude: no overflow anywhere
constexpr double kSmall = 1e-90;     // nonzero edge components at least this: no underflow

using V = glm::dvec3;

inline V vabs(const V& v) { return V(std::abs(v.x), std::abs(v.y), std::abs(v.z)); }
inline double sum(const V& v) { return v.x + v.y + v.z; }
inline double vmax(const V& v) { return std::max({v.x, v.y, v.z}); }

// Certified sign of value v with error bound b: -1, 1, or 2 (undecided; never 0).
inline int sgn(double v, double b) {
  b *= kInflate;
  return v > b ? 1 : (v < -b ? -1 : 2);
}

// Sign of n.x where n has componentwise error <= en and x has componentwise error <= ex.
inline int dot_sign(const V& n, double en, const V& x, const V& ex) {
  const double v = glm::dot(n, x);
  const V an = vabs(n), ax = vabs(x);
  const double b = (3.01 * kU) * glm::dot(an, ax) + en * sum(ax) + glm::dot(an + en, ex) + kEta;
  return sgn(v, b);
}

// Value and error bound of n.x (same model as dot_sign).
inline void dot_vb(const V& n, double en, const V& x, const V& ex, double& v, double& b) {
  v = glm::dot(n, x);
  const V an = vabs(n), ax = vabs(x);
  b = (3.01 * kU) * glm::dot(an, ax) + en * sum(ax) + glm::dot(an + en, ex) + kEta;
}

// x = (a - b) + D with componentwise error bound ex (D itself rounded: its error u|D| included).
inline void diff_plus(const V& a, const V& b, const V& D, V& x, V& ex) {
  const V d = a - b;
  x = d + D;
  ex = kU * (vabs(d) + vabs(D) + vabs(x));
}

// Exact sign of (a + b) - (c + d) for finite doubles (2 when a sum overflows).
inline double two_sum_err(double a, double b, double s) {
  const double bb = s - a;
  return (a - (s - bb)) + (b - bb);
}
// Tri-state max / min over signs in {-1, 0, 1} plus 2 = undecided.
inline int smax3(int a, int b, int c) {
  if (a == 1 || b == 1 || c == 1) return 1;
  if (a == 2 || b == 2 || c == 2) return 2;
  return std::max({a, b, c});
}
inline int smin3(int a, int b, int c) {
  if (a == -1 || b == -1 || c == -1) return -1;
  if (a == 2 || b == 2 || c == 2) return 2;
  return std::min({a, b, c});
}
inline int sneg(int s) { return s == 2 ? 2 : -s; }
// Do the decided signs among s[0..2] differ (then the triangle is not parallel to the plane)?
inline bool mixed(const int s[3]) {
  int seen = 2;
  for (int k = 0; k < 3; ++k) {
    if (s[k] == 2) continue;
    if (seen == 2) seen = s[k];
    else if (seen != s[k]) return true;
  }
  return false;
}

// Cross product of rounded vectors a, b whose components carry errors <= u|a_i|, u|b_i|.
// Returns the rounded product and a bound on each component's error (zero where both products
// are exact zeros); zero_exact when the exact product is certainly the zero vector.
inline V cross_ebv(const V& a, const V& b, V& ec, bool& zero_exact) {
  const double p[6] = {a.y * b.z, a.z * b.y, a.z * b.x, a.x * b.z, a.x * b.y, a.y * b.x};
  const V c(p[0] - p[1], p[2] - p[3], p[4] - p[5]);
  const V m(std::abs(p[0]) + std::abs(p[1]), std::abs(p[2]) + std::abs(p[3]),
            std::abs(p[4]) + std::abs(p[5]));
  // Products of components that are each 0 or >= kSmall never underflow, so m_i == 0 means both
  // products are exact zeros (a factor is an exactly zero difference).
  zero_exact = m.x == 0.0 && m.y == 0.0 && m.z == 0.0;
  ec = (5.0 * kU) * m;
  return c;
}
inline V cross_eb(const V& a, const V& b, double& ec, bool& zero_exact) {
  V e;
  const V c = cross_ebv(a, b, e, zero_exact);
  ec = vmax(e) + kEta;
  return c;
}

// Gap signs along an axis c (error ec): g1 = max_k c.(a_k - b_l + D) over k, l, and
// g2 = max c.(b_l - a_k - D). da[k] = a_k - a0, db[l] = b_l - b0 (rounded, errors u|.|), x0 =
// a0 - b0 + D with errors ex0.
inline void dot_vbv(const V& n, const V& en, const V& x, const V& ex, double& v, double& b);
inline void axis_gap_raw(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0,
                         double& g1, double& e1, double& g2, double& e2);
inline void axis_gaps(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0,
                      int& s1, int& s2) {
  double g1, e1, g2, e2;
  axis_gap_raw(c, ec, da, db, x0, ex0, g1, e1, g2, e2);
  s1 = sgn(g1, e1);
  s2 = sgn(g2, e2);
}

// Value and bound of n.x for an axis with a componentwise error vector en.
inline void dot_vbv(const V& n, const V& en, const V& x, const V& ex, double& v, double& b) {
  v = glm::dot(n, x);
  const V an = vabs(n), ax = vabs(x);
  b = (3.01 * kU) * glm::dot(an, ax) + glm::dot(en, ax) + glm::dot(an + en, ex) + kEta;
}

// Values and bounds of the gaps g1 = max c.(a_k - b_l + D), g2 = max c.(b_l - a_k - D) (see
// axis_gaps), for an axis with componentwise error vector ec; the bounds as derived, before any
// inflation.
inline void axis_gap_raw(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0,
                         double& g1, double& e1, double& g2, double& e2) {
  double av[3] = {0, 0, 0}, ab[3] = {0, 0, 0}, bv[3] = {0, 0, 0}, bb[3] = {0, 0, 0};
  for (int k = 1; k < 3; ++k) {
    dot_vbv(c, ec, da[k], kU * vabs(da[k]), av[k], ab[k]);
    dot_vbv(c, ec, db[k], kU * vabs(db[k]), bv[k], bb[k]);
  }
  double xv, xb;
  dot_vbv(c, ec, x0, ex0, xv, xb);
  const double amax = std::max({av[0], av[1], av[2]}), amin = std::min({av[0], av[1], av[2]});
  const double bmax = std::max({bv[0], bv[1], bv[2]}), bmin = std::min({bv[0], bv[1], bv[2]});
  const double ae = std::max(ab[1], ab[2]), be = std::max(bb[1], bb[2]);
  g1 = amax + xv - bmin;
  g2 = bmax - xv - amin;
  e1 = ae + xb + be + 2.01 * kU * (std::abs(amax) + std::abs(xv) + std::abs(bmin));
  e2 = ae + xb + be + 2.01 * kU * (std::abs(bmax) + std::abs(xv) + std::abs(amin));
}

inline void axis_gap_values(const V& c, const V& ec, const V da[3], const V db[3], const V& x0,
                            const V& ex0, double& g1, double& e1, double& g2, double& e2) {
  axis_gap_raw(c, ec, da, db, x0, ex0, g1, e1, g2, e2);
  e1 *= kInflate;
  e2 *= kInflate;
}

// Dekker's exact product test: is r * k == v exactly? (finite, no underflow)
inline bool product_is(double r, double k, double v) {
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  if (r != 0.0 && std::abs(r) < 1e-250) return false;  // near underflow: do not certify
  const double p = r * k;
  if (p != v) return false;
#if defined(__FMA__)
  return std::fma(r, k, -p) == 0.0;
#endif
  auto split = [](double x, double& hi, double& lo) {
    const double c = kSplit * x;
    hi = c - (c - x);
    lo = x - hi;
  };
  double rh, rl, kh, kl;
  split(r, rh, rl);
  split(k, kh, kl);
  const double err = ((rh * kh - p) + rh * kl + rl * kh) + rl * kl;
  return err == 0.0;
}

// ---- exact signs by error-free transformations (no allocation) ----
// Valid for doubles that are 0 or of magnitude in [kTiny, kBig] (TriFilter::ok, query_ok):
// products and their error terms then neither overflow nor underflow.
constexpr double kTiny = 1e-140;
inline void two_prod(double a, double b, double& p, double& e) {
  p = a * b;
#if defined(__FMA__)
  e = std::fma(a, b, -p);
#else
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double ca = kSplit * a, cb = kSplit * b;
  const double ah = ca - (ca - a), al = a - ah, bh = cb - (cb - b), bl = b - bh;
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
#endif
}
// The exact sum of x[0..n) as a nonoverlapping expansion h (increasing magnitude, no zeros;
// Shewchuk's grow-expansion with zero elimination). h needs room for n doubles; returns its
// length (0 for an exact zero).
inline int exact_sum(const double* x, int n, double* h) {
  double tmp[64];
  int len = 0;
  for (int i = 0; i < n; ++i) {
    if (x[i] == 0.0) continue;
    double Q = x[i];
    int hn = 0;
    for (int k = 0; k < len; ++k) {
      const double s = Q + h[k], bb = s - Q;
      const double err = (Q - (s - bb)) + (h[k] - bb);
      Q = s;
      if (err != 0.0) tmp[hn++] = err;
    }
    if (Q != 0.0) tmp[hn++] = Q;
    for (int k = 0; k < hn; ++k) h[k] = tmp[k];
    len = hn;
  }
  return len;
}
// Sign of the exact sum of x[0..n) (n <= 64).
inline int exact_sum_sign(const double* x, int n) {
  double h[64];
  const int len = exact_sum(x, n, h);
  if (len == 0) return 0;
  return (h[len - 1] > 0) - (h[len - 1] < 0);
}
// Exact sign of c . ((p - r) + (t - q)) for exact double vectors: each component's sum first
// (usually a single double), then its products with c_i.
inline int exact_dot_sign(const V& c, const V& p, const V& r, const V& t, const V& q) {
  double x[24];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (c[i] == 0.0) continue;
    const double v[4] = {p[i], -r[i], t[i], -q[i]};
    double h[4];
    const int len = exact_sum(v, 4, h);
    for (int k = 0; k < len; ++k) {
      two_prod(c[i], h[k], x[n], x[n + 1]);
      n += 2;
    }
  }
  return exact_sum_sign(x, n);
}
// Exact sign of a * b - c * d.
inline int exact_2x2_sign(double a, double b, double c, double d) {
  double x[4];
  two_prod(a, b, x[0], x[1]);
  two_prod(-c, d, x[2], x[3]);
  return exact_sum_sign(x, 4);
}
inline bool tiny_ok(const V& v) {
  for (int i = 0; i < 3; ++i)
    if (v[i] != 0.0 && std::abs(v[i]) < kTiny) return false;
  return true;
}
inline V unit(int k) {
  V u(0.0);
  u[k] = 1.0;
  return u;
}

// Products of these with a Frac denominator neither overflow nor underflow (frac_cmp exact).
inline bool frac_terms_ok(const double t[4], double den) {
  auto ok = [](double v) { return v == 0.0 || (std::abs(v) >= kTiny && std::abs(v) <= kBig); };
  return den > 0.0 && ok(den) && ok(t[0]) && ok(t[1]) && ok(t[2]) && ok(t[3]);
}

inline bool in_range(const V& v) { return std::abs(v.x) <= kBig && std::abs(v.y) <= kBig && std::abs(v.z) <= kBig; }

}  // namespace

namespace {

// Does the feature {p_k + op : on[k] == 0} (1 or 2 points on W's plane) meet the OPEN triangle
// W + ow? 1 yes, 0 no, 2 undecided. Orientation of a point f against W's edge i:
// n . (e_i x (f - w_i)) = (n x e_i) . (f - w_i), > 0 strictly inside that edge's line.
int feature_in_open(const glm::dvec3 w[3], const TriFilter& fw, const glm::dvec3& ow,
                    const glm::dvec3 p[3], const int on[3], const glm::dvec3& op, bool qexact) {
  int fk[2], nf = 0;
  for (int k = 0; k < 3 && nf < 2; ++k)
    if (on[k] == 0) fk[nf++] = k;
  if (nf == 0) return 2;
  const V D = op - ow;
  bool all_inside = true;
  for (int i = 0; i < 3; ++i) {
    const V e = w[(i + 1) % 3] - w[i];
    V m, em;
    if (fw.axis >= 0) {
      m = glm::cross(fw.n, e);  // exact signed permutation of e
      em = kU * vabs(m);
    } else {
      bool z;
      m = cross_ebv(fw.n, e, em, z);
      em += fw.en * V(std::abs(e.y) + std::abs(e.z), std::abs(e.x) + std::abs(e.z), std::abs(e.x) + std::abs(e.y)) * (1.0 + 4 * kU);
    }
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
      if (sg == 2) {
        all_out = false;
        all_inside = false;
        continue;
      }
      if (sg > 0) all_out = false;
      else all_inside = false;
    }
    if (all_out) return 0;
  }
  return all_inside ? 1 : 2;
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
    bool exact = true;
    for (int k = 0; k < 3; ++k)
      if (two_sum_err(r[k], -p[k], e[i][k]) != 0.0) exact = false;
    if (exact) f.eexact |= static_cast<std::uint8_t>(1u << i);
    int zeros = 0, nz = -1;
    for (int k = 0; k < 3; ++k) {
      if (e[i][k] == 0.0) ++zeros;
      else nz = k;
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
  }
  for (const V& p : v)
    if (!tiny_ok(p)) f.nx_ok = false, f.eexact = 0;
  return f;
}

bool pair_state_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t,
                     const glm::dvec3 b[3], const TriFilter& fb, const glm::dvec3& q,
                     bool need_behind, PairState& st, int skip_coplanar) {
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

  // Parallel planes?
  bool parallel;
  if (mixed(su) || mixed(sv)) {
    parallel = false;
  } else if (fa.axis >= 0 && fb.axis >= 0) {
    parallel = fa.axis == fb.axis;
  } else if (fa.axis >= 0 || fb.axis >= 0) {
    parallel = false;
  } else {
    bool z;
    double ec;
    const V c = cross_eb(fa.n, fb.n, ec, z);
    // cross_eb's bound assumes inputs with relative errors u; add the normals' own errors.
    const V an = vabs(fa.n), bn = vabs(fb.n);
    const double e = ec + fa.en * 2 * vmax(bn) + fb.en * 2 * vmax(an) + 2 * fa.en * fb.en;
    if (sgn(c.x, e) != 2 || sgn(c.y, e) != 2 || sgn(c.z, e) != 2) {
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

  const V da[3] = {V(0.0), a[1] - a[0], a[2] - a[0]};
  const V db[3] = {V(0.0), b[1] - b[0], b[2] - b[0]};
  V x0, ex0;
  diff_plus(a[0], b[0], D, x0, ex0);

  if (parallel) {
    // Exactly parallel (both nx exact), not separated along the normal: coplanar (all su == 0).
    if (su[0] != 0 || su[1] != 0 || su[2] != 0) return false;
    int ic = 0;
    while (ic < 2 && fb.nx[ic] == 0.0) ++ic;
    const bool same = (fa.nx[ic] > 0) == (fb.nx[ic] > 0);  // parallel: same zero pattern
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
      if (qexact && (fa.eexact >> i & 1) && (fb.eexact >> j & 1)) {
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
          undecided = true;  // possibly zero axis
          continue;
        }
      }
      int s1, s2;
      axis_gaps(c, ec, da, db, x0, ex0, s1, s2);
      if (cx && (s1 == 2 || s2 == 2)) {
        // Exact: g1 = max over (k, l) of sign c.(a_k - b_l + t - q), g2 = -min of the same.
        // c is orthogonal to both edges, so an edge's two ends give the same value: the start
        // of each edge and the vertex off it suffice.
        const int ks[2] = {i, (i + 2) % 3}, ls[2] = {j, (j + 2) % 3};
        int mx = -2, mn = 2;
        for (int k : ks)
          for (int l : ls) {
            V x, ex;
            diff_plus(a[k], b[l], D, x, ex);
            int sg = dot_sign(c, 0.0, x, ex);
            if (sg == 2) sg = exact_dot_sign(c, a[k], b[l], t, q);
            mx = std::max(mx, sg);
            mn = std::min(mn, sg);
          }
        s1 = mx;
        s2 = -mn;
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
  // (Without need_behind the behind flags are left false: the caller does not use them.)
  if ((g1u == 0 || g2t == 0) && need_behind) {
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
  }
  return true;
}

bool pair_line_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t0,
                    const glm::dvec3& d, double s_min, double s_max, const glm::dvec3 b[3],
                    const TriFilter& fb, const glm::dvec3& q, bool& touch, double& lo_inf,
                    double& lo_sup, double cut_above, double cut_at_or_above, LineMode mode,
                    bool closed_both, Frac* exact_lo) {
  touch = false;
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
    bool z;
    double ec;
    const V c = cross_eb(fa.n, fb.n, ec, z);
    const V an = vabs(fa.n), bn = vabs(fb.n);
    const double e = ec + fa.en * 2 * vmax(bn) + fb.en * 2 * vmax(an) + 2 * fa.en * fb.en;
    if (sgn(c.x, e) == 2 && sgn(c.y, e) == 2 && sgn(c.z, e) == 2) return false;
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
    // k = c.d
    const double kv = glm::dot(c, d);
    // No kEta here: nonzero components of c and d are large enough that no product underflows.
    const double kb = exact_axis >= 0 ? 0.0 : ((3.01 * kU) * glm::dot(vabs(c), vabs(d)) + glm::dot(ec, vabs(d))) * kInflate;
    if (kv == 0.0 && kb == 0.0) {
      // Exactly zero (every product has an exact zero factor): the gaps are constant.
      if (g1 < -e1 || g2 < -e2) return false;
      if (pen_mode && open_axis) {
        // The open set needs both gaps > 0: certain when g > e, certainly not when g <= -e
        // (the exact gap is then <= g + e <= 0).
        if (g1 <= -e1 || g2 <= -e2) never_open = true;
        else if (!(g1 > e1 && g2 > e2)) undecided = true;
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
  auto cut = [&] {
    return lo_i > cut_above || lo_i >= cut_at_or_above || never_open || (pen_mode && lo_i >= hi_s);
  };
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

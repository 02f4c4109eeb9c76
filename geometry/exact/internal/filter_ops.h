// Private to geometry/exact/filter*.cpp: the double-precision filter's arithmetic. Rounded
// dot and cross products with rigorous forward error bounds, certified signs, gap values on a
// separating axis, and exact signs by error-free transformations (two-sum, two-product,
// Shewchuk expansions), all without allocation.
//
// Error model: u = 2^-53; for a rounded operation r = fl(x op y), |r - (x op y)| <= u |r| (no
// underflow: coordinates are restricted to a safe range, checked at build and per query, and a
// tiny absolute term covers underflow of products). Bounds are inflated by (1 + 1e-10) for the
// rounding of their own evaluation.
#pragma once
#include <algorithm>
#include <cmath>
#include "geometry/exact/internal/room.h"

#include <glm/glm.hpp>

namespace ofs {
namespace exact {
namespace fops {

constexpr double kU = 0x1p-53;
constexpr double kEta = 1e-300;  // covers underflow of products (each < 2^-1074)
constexpr double kInflate = 1.0 + 1e-10;
constexpr double kBig = 1e90;     // coordinates up to this magnitude: no overflow anywhere
constexpr double kSmall = 1e-90;  // nonzero edge components at least this: no underflow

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
// Whether e, the rounded difference r - p of double vectors, is exact (every component).
inline bool exact_difference(const glm::dvec3& r, const glm::dvec3& p, const glm::dvec3& e) {
  for (int k = 0; k < 3; ++k)
    if (two_sum_err(r[k], -p[k], e[k]) != 0.0) return false;
  return true;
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
    if (seen == 2)
      seen = s[k];
    else if (seen != s[k])
      return true;
  }
  return false;
}

// Cross product of rounded vectors a, b whose components carry errors <= u|a_i|, u|b_i|.
// Returns the rounded product and a bound on each component's error (zero where both products
// are exact zeros); zero_exact when the exact product is certainly the zero vector.
inline V cross_ebv(const V& a, const V& b, V& ec, bool& zero_exact) {
  const double p[6] = {a.y * b.z, a.z * b.y, a.z * b.x, a.x * b.z, a.x * b.y, a.y * b.x};
  const V c(p[0] - p[1], p[2] - p[3], p[4] - p[5]);
  const V m(std::abs(p[0]) + std::abs(p[1]), std::abs(p[2]) + std::abs(p[3]), std::abs(p[4]) + std::abs(p[5]));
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

// True when the rounded plane normals na, nb (componentwise errors <= ena, enb) are certainly
// not parallel: some component of na x nb is certainly non-zero. False: possibly parallel.
inline bool normals_certainly_cross(const V& na, double ena, const V& nb, double enb) {
  bool z;
  double ec;
  const V c = cross_eb(na, nb, ec, z);
  // cross_eb's bound assumes inputs with relative errors u; add the normals' own errors.
  const V an = vabs(na), bn = vabs(nb);
  const double e = ec + ena * 2 * vmax(bn) + enb * 2 * vmax(an) + 2 * ena * enb;
  return sgn(c.x, e) != 2 || sgn(c.y, e) != 2 || sgn(c.z, e) != 2;
}

// Gap signs along an axis c (error ec): g1 = max_k c.(a_k - b_l + D) over k, l, and
// g2 = max c.(b_l - a_k - D). da[k] = a_k - a0, db[l] = b_l - b0 (rounded, errors u|.|), x0 =
// a0 - b0 + D with errors ex0.
inline void dot_vbv(const V& n, const V& en, const V& x, const V& ex, double& v, double& b);
inline void axis_gap_raw(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0, double& g1,
                         double& e1, double& g2, double& e2);
inline void axis_gaps(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0, int& s1,
                      int& s2) {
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
inline void axis_gap_raw(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0, double& g1,
                         double& e1, double& g2, double& e2) {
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

inline void axis_gap_values(const V& c, const V& ec, const V da[3], const V db[3], const V& x0, const V& ex0,
                            double& g1, double& e1, double& g2, double& e2) {
  axis_gap_raw(c, ec, da, db, x0, ex0, g1, e1, g2, e2);
  e1 *= kInflate;
  e2 *= kInflate;
}

// Dekker's exact product test: is r * k == v exactly? (finite, no underflow)
inline bool product_is(double r, double k, double v) {
  constexpr double kSplit = 134217729.0;               // 2^27 + 1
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
// Exact sign of (ea x eb) . ((p - r) + (t - q)) for exact double vectors: the cross product's
// components as expansions (two products each), each sum's as well, then their products. 2
// when it cannot be done exactly here: more than 64 terms, or a term outside [1e-80, 1e60] in
// magnitude (a product could then underflow or overflow).
inline int exact_cross_dot_sign(const V& ea, const V& eb, const V& p, const V& r, const V& t, const V& q) {
  auto in_range = [](const double* h, int n) {
    for (int k = 0; k < n; ++k)
      if (!(std::abs(h[k]) >= 1e-80 && std::abs(h[k]) <= 1e60)) return false;
    return true;
  };
  double x[64];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    double pr[4], c[4];
    two_prod(ea[j], eb[k], pr[0], pr[1]);
    two_prod(-ea[k], eb[j], pr[2], pr[3]);
    const int cl = exact_sum(pr, 4, c);
    if (cl == 0) continue;
    const double v[4] = {p[i], -r[i], t[i], -q[i]};
    double h[4];
    const int hl = exact_sum(v, 4, h);
    if (hl == 0) continue;
    if (!in_range(c, cl) || !in_range(h, hl) || n + 2 * cl * hl > 64) return 2;
    for (int a = 0; a < cl; ++a)
      for (int b = 0; b < hl; ++b) {
        two_prod(c[a], h[b], x[n], x[n + 1]);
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

}  // namespace fops
}  // namespace exact
}  // namespace ofs

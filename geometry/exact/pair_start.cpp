// Exact certificates about a triangle pair at the start s_min of a line t0 + s*d, for the
// time of impact's resting pairs (exact contacts the double filter's error bounds cannot tell
// apart): "cannot penetrate after s_min" and "the touch interval starts exactly at s_min".
// Intervals first; Mpzf only for the axes the intervals leave undecided.
#include <cmath>

#include "geometry/exact/internal/pair_axes.h"

namespace ofs {
namespace exact {
namespace {

// See pair_cannot_penetrate_after (geometry/exact/internal/kernel.h).
bool cannot_penetrate_after(const glm::dvec3 ad[3], const glm::dvec3& t0, const glm::dvec3& dd, double s_min,
                            const glm::dvec3 bd[3], const glm::dvec3& q, double r) {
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
    // With erosion r the eroded set needs every gap > r |n|_1: a shrinking gap already <= that
    // stays so.
    const IA w = r > 0 ? erosion_on(n, r) : IA(0.0);
    const IA gl = (k.inf() > 0 ? G2 - smin * k : G1 + smin * k) - w;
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
    const EX w = r > 0 ? erosion_on(n, r) : EX(0.0);
    if (ks == 0) {
      if (CGAL::sign(G1 - w) <= 0 || CGAL::sign(G2 - w) <= 0) return true;  // never strictly inside
      continue;
    }
    const EX gl = (ks > 0 ? G2 - SE * k : G1 + SE * k) - w;
    if (CGAL::sign(gl) <= 0) return true;
  }
  return false;
}

// See pair_lo_is_start (geometry/exact/internal/kernel.h).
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

bool pair_lo_is_start(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                      const glm::dvec3 b[3], const glm::dvec3& q) {
  if (!std::isfinite(s_min)) return false;
  Protect protect;
  return lo_is_start(a, t0, d, s_min, b, q);
}

bool pair_cannot_penetrate_after(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                                 const glm::dvec3 b[3], const glm::dvec3& q, double r) {
  if (!std::isfinite(s_min)) return false;
  Protect protect;
  return cannot_penetrate_after(a, t0, d, s_min, b, q, r);
}

}  // namespace exact
}  // namespace ofs

// Pair certificates (geometry/exact/internal/certificates.h): flat-node slabs and the certificates of
// time of impact.
#include "geometry/exact/internal/certificates.h"

#include <algorithm>
#include <cmath>

#include "geometry/parallel.h"

namespace ofs::exact {

void build_slabs(TriSet& set, const BigVector<std::uint32_t>* part_of, const std::vector<glm::dvec3>* offsets) {
  auto offset = [&](std::uint32_t t) { return part_of ? (*offsets)[(*part_of)[t]] : glm::dvec3(0.0); };
  const BigVector<Bvh::Node>& nodes = set.bvh.nodes;
  set.slabs.assign(nodes.size(), NodeSlab());
  // Per flat node, the length of the sum of its triangles' cross products (its slab's n is
  // their direction; a parent's n is that of its children's n times these: any unit n is sound,
  // the slab's bounds are computed against it).
  BigVector<double> area_of(nodes.size(), 0.0);
  // Rounding margins, generous: 1e-13 of the magnitudes involved (a double's error is ~1e-16).
  auto box_scale = [](const Box& b) { return std::max(max_abs(b.lo), max_abs(b.hi)) + 1e-300; };
  // The leaves (most of the work) in parallel chunks, then the inner nodes from the back
  // (children after parents), each from its two children.
  auto leaf = [&](std::size_t ni) {
    const Bvh::Node& nd = nodes[ni];
    NodeSlab& sl = set.slabs[ni];
    sl.dev = NodeSlab::kNotFlat;
    glm::dvec3 area(0.0);
    bool ok = true;
    for (std::uint32_t x = nd.first; x < nd.first + nd.count && ok; ++x) {
      const std::uint32_t t = set.bvh.prim[x];
      const glm::dvec3 e1 = set.a(t, 1) - set.a(t, 0), e2 = set.a(t, 2) - set.a(t, 0);
      const glm::dvec3 c = glm::cross(e1, e2);
      ok = std::isfinite(glm::length(c)) && glm::length(c) > 0.0;
      area += c;
    }
    const double al = glm::length(area);
    if (!ok || !(al > 0.0) || !std::isfinite(al)) return;
    const glm::dvec3 n = area / al;
    double dev = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL, sc = 1e-300;
    for (std::uint32_t x = nd.first; x < nd.first + nd.count; ++x) {
      const std::uint32_t t = set.bvh.prim[x];
      const glm::dvec3 e1 = set.a(t, 1) - set.a(t, 0), e2 = set.a(t, 2) - set.a(t, 0);
      const glm::dvec3 c = glm::cross(e1, e2);
      const double len = glm::length(c);
      // The computed unit normal is within ~1e-15 |e1| |e2| / |c| of the exact one.
      dev = std::max(dev, glm::length(c / len - n) + 1e-14 * glm::length(e1) * glm::length(e2) / len);
      const glm::dvec3 off = offset(t);
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 v = set.a(t, k) + off;
        lo = std::min(lo, glm::dot(n, v)), hi = std::max(hi, glm::dot(n, v));
        sc = std::max(sc, max_abs(set.a(t, k)) + max_abs(off));
      }
    }
    if (!(dev < NodeSlab::kNotFlat)) return;
    sl.n = n, area_of[ni] = al, sl.dev = dev + 1e-15;
    sl.lo = lo - 1e-13 * sc, sl.hi = hi + 1e-13 * sc;
  };
  parallel_for(nodes.size(), 1u << 14, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t ni = b; ni < e; ++ni)
      if (nodes[ni].count) leaf(ni);
  });
  for (std::size_t ni = nodes.size(); ni-- > 0;) {
    const Bvh::Node& nd = nodes[ni];
    if (nd.count) continue;
    NodeSlab& sl = set.slabs[ni];
    sl.dev = NodeSlab::kNotFlat;
    const NodeSlab& a = set.slabs[nd.first];
    const NodeSlab& b = set.slabs[nd.first + 1];
    if (!(a.dev < NodeSlab::kNotFlat) || !(b.dev < NodeSlab::kNotFlat)) continue;
    const glm::dvec3 area = a.n * area_of[nd.first] + b.n * area_of[nd.first + 1];
    const double al = glm::length(area);
    if (!(al > 0.0) || !std::isfinite(al)) continue;
    const glm::dvec3 n = area / al;
    double dev = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL, sc = 1e-300;
    for (int k = 0; k < 2; ++k) {
      const NodeSlab& c = k ? b : a;
      const Box& cb = nodes[nd.first + k].box;
      const glm::dvec3 dn = n - c.n;  // n . x = c.n . x + dn . x over the child's box
      dev = std::max(dev, c.dev + glm::length(dn));
      lo = std::min(lo, c.lo + box_support_min(dn, cb));
      hi = std::max(hi, c.hi + box_support_max(dn, cb));
      sc = std::max(sc, box_scale(cb));
    }
    if (!(dev < NodeSlab::kNotFlat)) continue;
    sl.n = n, area_of[ni] = al, sl.dev = dev + 1e-15;
    sl.lo = lo - 1e-13 * sc, sl.hi = hi + 1e-13 * sc;
  }
}

ToiCertificates::ToiCertificates(const ToiCtx& c, const glm::dvec3& t0, const glm::dvec3& d, double lo_s, double hi_s,
                                 double pad, ImpactUntil until, const std::vector<char>& apart)
    : c_(c), t0_(t0), d_(d), lo_s_(lo_s), hi_s_(hi_s), pad_(pad), until_(until) {
  for (std::size_t pi = 0; pi < c.s.parts.size(); ++pi)
    if (!apart[pi] && c.s.parts[pi].tri_count > 0) min_r_ = std::min(min_r_, c.s.parts[pi].allowance);
  cull_ = c.s.certificates && until == ImpactUntil::FirstPenetration && min_r_ > 0.0 && min_r_ < HUGE_VAL;
  err_ = 1e-13 * (c.m.scale + max_abs(t0) + c.s.scale);
}

bool ToiCertificates::nodes_clear(std::uint32_t i, std::uint32_t j, double s1) const {
  if (!cull_) return false;
  const NodeSlab& sb = c_.s.set.slabs[j];
  const std::uint32_t p = c_.s.node_part[j];
  const double r = p != ExactStatic::Impl::kMixed ? c_.s.parts[p].allowance : min_r_;
  const double nd = glm::dot(sb.n, d_);
  return flat_nodes_clear(c_.m.set.slabs[i], c_.m.set.bvh.nodes[i].box, sb,
                          glm::dot(sb.n, t0_) + std::min(lo_s_ * nd, s1 * nd), r, err_at(s1));
}

bool ToiCertificates::nodes_apart(std::uint32_t i, std::uint32_t j, double s1) const {
  if (!on()) return false;
  return exact::nodes_apart(c_.m.set.slabs[i], c_.m.set.bvh.nodes[i].box, c_.s.set.slabs[j], c_.s.set.bvh.nodes[j].box,
                            t0_, d_, lo_s_, s1, err_at(s1));
}

bool ToiCertificates::leaves_apart(std::uint32_t i, std::uint32_t j, double s1) const {
  const Bvh& A = c_.m.set.bvh;
  const Bvh& B = c_.s.set.bvh;
  const Bvh::Node& na = A.nodes[i];
  const Bvh::Node& nb = B.nodes[j];
  const double err = err_at(s1);
  // Static slab vs the mover's vertices at t0 + s d.
  if (const NodeSlab& sb = c_.s.set.slabs[j]; sb.dev < NodeSlab::kNotFlat) {
    const double nd = glm::dot(sb.n, d_);
    const double base = glm::dot(sb.n, t0_);
    const double sweep_lo = std::min(lo_s_ * nd, s1 * nd), sweep_hi = std::max(lo_s_ * nd, s1 * nd);
    double mn = HUGE_VAL, mx = -HUGE_VAL;
    for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
      for (int k = 0; k < 3; ++k) {
        const double v = glm::dot(sb.n, c_.m.set.a(A.prim[x], k));
        mn = std::min(mn, v), mx = std::max(mx, v);
      }
    if (mn + base + sweep_lo - err > sb.hi || mx + base + sweep_hi + err < sb.lo) return true;
  }
  // Mover slab (rest frame, at t0 + s d) vs the static vertices.
  if (const NodeSlab& sa = c_.m.set.slabs[i]; sa.dev < NodeSlab::kNotFlat) {
    const double nd = glm::dot(sa.n, d_);
    const double base = glm::dot(sa.n, t0_);
    const double lo = sa.lo + base + std::min(lo_s_ * nd, s1 * nd) - err;
    const double hi = sa.hi + base + std::max(lo_s_ * nd, s1 * nd) + err;
    double mn = HUGE_VAL, mx = -HUGE_VAL;
    for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
      const std::uint32_t ut = B.prim[y];
      const glm::dvec3& off = c_.q(ut);
      for (int k = 0; k < 3; ++k) {
        const double v = glm::dot(sa.n, c_.s.set.a(ut, k) + off);
        mn = std::min(mn, v), mx = std::max(mx, v);
      }
    }
    if (mn > hi || mx < lo) return true;
  }
  return false;
}

void ToiCertificates::plane_masks(std::uint32_t i, std::uint32_t j, double s1, unsigned& mmask, unsigned& umask) const {
  const Bvh& A = c_.m.set.bvh;
  const Bvh& B = c_.s.set.bvh;
  const Bvh::Node& na = A.nodes[i];
  const Bvh::Node& nb = B.nodes[j];
  const bool pen = until_ == ImpactUntil::FirstPenetration;
  const double ds = std::max(std::abs(lo_s_), std::abs(s1)) * max_abs(d_);
  mmask = 0;
  glm::dvec3 mv[12], uv[12];  // the mover leaf's rest vertices; the static leaf's world vertices
  glm::dvec3 mn_unit[4], un_unit[4];
  double mn_err[4], un_err[4];
  int nm = 0, nu = 0;
  double sm = 0.0, su = 0.0, r_leaf = HUGE_VAL;
  auto unit_of = [](const TriFilter& f, glm::dvec3& u, double& e) {
    const double len = glm::length(f.n);
    u = f.n / len;
    e = 8.0 * f.en / len + 1e-12;  // the exact unit normal is within e of u
  };
  for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
    for (int k = 0; k < 3; ++k) mv[nm] = c_.m.set.a(A.prim[x], k), sm = std::max(sm, max_abs(mv[nm++]));
  for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
    const std::uint32_t ut = B.prim[y];
    const glm::dvec3& off = c_.q(ut);
    for (int k = 0; k < 3; ++k) uv[nu] = c_.s.set.a(ut, k) + off, su = std::max(su, max_abs(uv[nu++]) + max_abs(off));
    r_leaf = std::min(r_leaf, pen ? c_.r(ut) : 0.0);
  }
  // The unit normals, only where an allowance is asked for (penetration with r > 0).
  bool units = false;
  auto need_units = [&] {
    if (units) return;
    units = true;
    for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
      unit_of(c_.m.set.flt[A.prim[x]], mn_unit[x - na.first], mn_err[x - na.first]);
    for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y)
      unit_of(c_.s.set.flt[B.prim[y]], un_unit[y - nb.first], un_err[y - nb.first]);
  };
  const double scale = sm + su + max_abs(t0_) + ds;
  // Values n . (p - origin) + sign_s * s (n . d) for s in [lo_s, s1]; allow: r |n|_1, or 0.
  auto plane_apart = [&](const glm::dvec3& n, double en, const glm::dvec3& origin, const glm::dvec3* pts, int np,
                         double sign_s, double allow) {
    const double nd = sign_s * glm::dot(n, d_);
    const double sw_lo = std::min(lo_s_ * nd, s1 * nd), sw_hi = std::max(lo_s_ * nd, s1 * nd);
    const double err = plane_error(scale, n, en);
    double mn = HUGE_VAL, mx = -HUGE_VAL;
    for (int k = 0; k < np; ++k) {
      const double v = glm::dot(n, pts[k] - origin);
      mn = std::min(mn, v), mx = std::max(mx, v);
    }
    return mn + sw_lo > err - allow || mx + sw_hi < allow - err;
  };
  // Can a triangle of the other leaf face the same way as this one (exact normals equal)?
  // (u and e refer to the unit arrays, filled here on first use.)
  auto same_way = [&](const glm::dvec3& u, const double& e, const glm::dvec3* us, const double* es, int n) {
    need_units();
    for (int k = 0; k < n; ++k) {
      const glm::dvec3 w = u - us[k];
      if (glm::dot(w, w) <= (e + es[k]) * (e + es[k])) return true;
    }
    return false;
  };
  for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
    const std::uint32_t ut = B.prim[y];
    const TriFilter& f = c_.s.set.flt[ut];
    const int ky = static_cast<int>(y - nb.first);
    if (!f.ok || (umask >> ky & 1u)) continue;
    const double r =
        pen && c_.r(ut) > 0.0 && !same_way(un_unit[ky], un_err[ky], mn_unit, mn_err, static_cast<int>(na.count))
            ? c_.r(ut)
            : 0.0;
    // Mover vertices at t0 + s d against the static plane through its world vertex.
    if (plane_apart(f.n, f.en, uv[3 * ky] - t0_, mv, nm, 1.0, allowance_along(r, f.n))) umask |= 1u << ky;
  }
  for (std::uint32_t x = na.first; x < na.first + na.count; ++x) {
    const TriFilter& f = c_.m.set.flt[A.prim[x]];
    if (!f.ok) continue;
    const int kx = static_cast<int>(x - na.first);
    const double r = r_leaf < HUGE_VAL && r_leaf > 0.0 &&
                             !same_way(mn_unit[kx], mn_err[kx], un_unit, un_err, static_cast<int>(nb.count))
                         ? r_leaf
                         : 0.0;
    if (plane_apart(f.n, f.en, mv[3 * kx] + t0_, uv, nu, -1.0, allowance_along(r, f.n))) mmask |= 1u << kx;
  }
}

unsigned leaf_planes_apart(const Box& box, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1, double pad,
                           const ExactStatic::Impl& s, std::uint32_t j, unsigned dead, double* entry) {
  const Bvh& B = s.set.bvh;
  const Bvh::Node& nb = B.nodes[j];
  const double ds = std::max(std::abs(s0), std::abs(s1)) * max_abs(d);
  const double sm = std::max(max_abs(box.lo), max_abs(box.hi));
  double first = HUGE_VAL;  // the least s at which a live triangle can be touched
  for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
    const int ky = static_cast<int>(y - nb.first);
    const std::uint32_t ut = B.prim[y];
    const TriFilter& f = s.set.flt[ut];
    if (dead >> ky & 1u) continue;
    double e0, e1;
    if (!sweep_interval(box, t0, d, s0, s1, s.set.boxes[ut], pad, e0, e1)) {  // the triangle's own box
      dead |= 1u << ky;
      continue;
    }
    if (!f.ok) {
      first = std::min(first, e0);
      continue;
    }
    const glm::dvec3& off = s.parts[s.part_of[ut]].offset;
    double su = 0.0;
    for (int k = 0; k < 3; ++k) su = std::max(su, max_abs(s.set.a(ut, k) + off) + max_abs(off));
    // As plane_masks' plane_apart with no allowance, over the box's corners (its support): at s
    // the box is strictly on the plane's outer side where lo + s nd > err, strictly on its inner
    // side where hi + s nd < -err; the s where neither holds form an interval, widened for the
    // rounding of its ends. None of them in [e0, e1]: the triangle is touched by no pair.
    const double nd = glm::dot(f.n, d);
    const double err = plane_error(sm + su + max_abs(t0) + ds, f.n, f.en);
    const double no = glm::dot(f.n, s.set.a(ut, 0) + off - t0);
    const double lo = box_support_min(f.n, box) - no, hi = box_support_max(f.n, box) - no;
    double a = -HUGE_VAL, b = HUGE_VAL;
    if (nd > 0.0) {
      a = (-err - hi) / nd, b = (err - lo) / nd;
    } else if (nd < 0.0) {
      a = (err - lo) / nd, b = (-err - hi) / nd;
    } else if (lo > err || hi < -err) {
      a = HUGE_VAL, b = -HUGE_VAL;
    }
    const double wa = 1e-12 * std::abs(a) + 1e-300, wb = 1e-12 * std::abs(b) + 1e-300;
    a -= wa, b += wb;
    if (!(a <= e1 && b >= e0)) {
      dead |= 1u << ky;
      continue;
    }
    first = std::min(first, std::max(a, e0));
  }
  if (entry) *entry = first;
  return dead;
}

unsigned ToiCertificates::static_planes_apart(std::uint32_t i, std::uint32_t j, double s1, unsigned dead,
                                              double* entry) const {
  return leaf_planes_apart(c_.m.set.bvh.nodes[i].box, t0_, d_, lo_s_, s1, pad_, c_.s, j, dead, entry);
}

}  // namespace ofs::exact

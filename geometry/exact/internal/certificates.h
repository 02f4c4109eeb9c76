// Cheap certificates that let the exact queries skip triangle pairs which cannot matter (doubles
// with generous error margins: they change speed, never an answer; DESIGN.md "Pair
// certificates", tests/test_exact_certificates.cpp): flat-node slabs (node pairs with no common
// point, flat nodes facing each other within the allowance), triangle planes with the other
// side's vertices beyond them or within the allowance of them, and classify's clear pairs.
// Internal to the exact core (geometry/exact/).
#pragma once
#include <cstdint>
#include <vector>
#include "geometry/exact/internal/room.h"

#include "geometry/exact/internal/kernel.h"

namespace ofs::exact {

// The smallest and largest of w . x over the box (its support).
inline double box_support_min(const glm::dvec3& w, const Box& b) {
  return std::min(w.x * b.lo.x, w.x * b.hi.x) + std::min(w.y * b.lo.y, w.y * b.hi.y) +
         std::min(w.z * b.lo.z, w.z * b.hi.z);
}
inline double box_support_max(const glm::dvec3& w, const Box& b) { return -box_support_min(-w, b); }

// The rounding margin of n . (p - origin) for a triangle filter's normal n (each component
// within en of the exact one's direction) and points of magnitude up to `scale`.
inline double plane_error(double scale, const glm::dvec3& n, double en) {
  return 4.0 * scale * (en + 1e-14 * max_abs(n));
}
// The allowance r along a normal n: r |n|_1 (short of it by 1e-9 for rounding), or 0 for r <= 0.
inline double allowance_along(double r, const glm::dvec3& n) {
  return r > 0.0 ? r * (1.0 - 1e-9) * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z)) : 0.0;
}

// A cheap certificate that pair_state(..., r) reports no penetration evidence (no crossing
// deeper than r, no same-orientation coplanar overlap, no inner-side touch deeper than r): each
// triangle lies on the outer side (its CCW normal's) of the other's plane, or within r |n|_1
// behind it (moved by y = r sign(n), max-norm r, it is weakly outside: the pair cannot cross
// deeper than r, and neither reaches deeper than r behind the other), and their exact normals
// cannot point the same way. Doubles with error margins (the filter's normal bounds); false
// when unsure or either filter is not ok. Says nothing about touching.
inline bool pair_clear_at(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                          const TriFilter& fb, const glm::dvec3& q, double r) {
  if (!fa.ok || !fb.ok) return false;
  double scale = max_abs(t) + max_abs(q);
  for (int k = 0; k < 3; ++k) scale += std::max(max_abs(a[k]), max_abs(b[k]));
  auto outside = [&](const glm::dvec3& n, double en, const glm::dvec3& origin, const glm::dvec3* p,
                     const glm::dvec3& shift) {
    const double allow = allowance_along(r, n);
    const double err = plane_error(scale, n, en);
    for (int k = 0; k < 3; ++k)
      if (!(glm::dot(n, p[k] + shift - origin) > err - allow)) return false;
    return true;
  };
  // The mover triangle (at t) against the static plane (at q), and the static against the mover's
  // (first: they fail first on the pairs that are not clear); then the normals.
  if (!outside(fb.n, fb.en, b[0] + q, a, t) || !outside(fa.n, fa.en, a[0] + t, b, q)) return false;
  const double la = glm::length(fa.n), lb = glm::length(fb.n);
  return glm::length(fa.n / la - fb.n / lb) > 8.0 * (fa.en / la + fb.en / lb) + 1e-12;  // else may face the same way
}

// Mover node (slab sa, rest box ma) translated by t + s d for s in [s0, s1] (classify: d = 0)
// and static node (slab sb, world box sb_box) with no common point at any of those poses: the
// mover node's box lies strictly beyond the static node's slab (above its top or below its
// bottom, by more than `err` of rounding margin), or the static node's box strictly beyond the
// mover node's slab. No pair of the two touches, so none matters to any rule (not even
// Contact). A slab that is not flat skips its side's test.
inline bool nodes_apart(const NodeSlab& sa, const Box& ma, const NodeSlab& sb, const Box& sb_box, const glm::dvec3& t,
                        const glm::dvec3& d, double s0, double s1, double err) {
  // Box b shifted along the slab's normal by every amount in [lo, hi]: strictly above its top
  // or below its bottom.
  auto beyond = [err](const NodeSlab& slab, const Box& b, double lo, double hi) {
    return box_support_min(slab.n, b) + lo - err > slab.hi || box_support_max(slab.n, b) + hi + err < slab.lo;
  };
  // The range of n . (t + s d) over [s0, s1].
  auto shift = [&](const glm::dvec3& n, double& lo, double& hi) {
    const double nt = glm::dot(n, t), nd = glm::dot(n, d);
    lo = nt + std::min(s0 * nd, s1 * nd), hi = nt + std::max(s0 * nd, s1 * nd);
  };
  double lo, hi;
  if (sb.dev < NodeSlab::kNotFlat) {
    shift(sb.n, lo, hi);
    if (beyond(sb, ma, lo, hi)) return true;  // the mover node moves
  }
  if (sa.dev < NodeSlab::kNotFlat) {
    shift(sa.n, lo, hi);
    if (beyond(sa, sb_box, -hi, -lo)) return true;  // relative to the mover node, the static one moves back
  }
  return false;
}

// The flat-node cull at one pose (classify, and time of impact's swept form): mover node i
// (slab sa, rest box `box`) translated by t against static node j (slab sb, world
// coordinates), with the static part's allowance r > 0. True when their unit normals are
// within 0.1 of opposite and every point of the mover node lies on the outer side of the
// static slab, short of its top by at most r (1 - 1e-9), with `err` of rounding margin:
// moved by y = r sign(n) (max-norm r) the mover node is weakly separated from the static node
// by the plane n . x = hi, so no pair of the two crosses deeper than r, none reaches deeper
// than r behind the other, and none is coplanar with the same orientation: none is
// penetration evidence. `shift_lo` is the least of n . (translation) over the poses covered.
inline bool flat_nodes_clear(const NodeSlab& sa, const Box& box, const NodeSlab& sb, double shift_lo, double r,
                             double err) {
  if (!(sa.dev < NodeSlab::kNotFlat) || !(sb.dev < NodeSlab::kNotFlat) || !(r > 0.0)) return false;
  const glm::dvec3 w = sb.n + sa.n;
  if (!(glm::length(w) < NodeSlab::kNotFlat)) return false;
  // The mover node's least n . x: n . x = w . x - sa.n . x >= min over its box of w . x - sa.hi.
  const double mmin = box_support_min(w, box) - sa.hi + shift_lo;
  return mmin + r * (1.0 - 1e-9) - err >= sb.hi;
}

// Whether leaf_planes_apart is worth asking (a speed choice only): the mover node is at most
// half the static leaf's size (the sum of its box's extents). Against a leaf of small triangles
// a larger node straddles their planes: on a 4.5k-triangle ball over a 100k-triangle terrain
// asking always cost 4%.
inline bool leaf_planes_worth(const Box& mover_node, const Box& static_leaf) {
  const glm::dvec3 ea = mover_node.hi - mover_node.lo, eb = static_leaf.hi - static_leaf.lo;
  return ea.x + ea.y + ea.z <= 0.5 * (eb.x + eb.y + eb.z);
}
// A static leaf j against a mover node (rest box `box`) translated by t0 + s d for s in
// [s0, s1] (classify: d = 0, s0 = s1 = 0; pad: the query's box padding): `dead` with the bit of
// each triangle of the leaf added that the node cannot touch at any such pose: the triangle's
// own box missed by the node's swept box, or its plane with the whole box strictly on one side
// at every pose (doubles with error margins, as plane_masks'). No pair of the node's triangles
// with it matters to any rule, Contact included, and the bit stays true for the node's children
// (their boxes lie inside). entry (when given): the least s at which a triangle left live can be
// touched (a lower bound: where its box is entered and the node's box stops lying strictly on
// one side of its plane); HUGE_VAL when every one is dead.
unsigned leaf_planes_apart(const Box& box, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1, double pad,
                           const ExactStatic::Impl& s, std::uint32_t j, unsigned dead, double* entry = nullptr);

// Time of impact's certificates for one query (t0 + s d, s in [lo_s, hi_s]); s1 is the end of
// the interval still open (the best bound so far). All false when the static set's
// certificates are off.
class ToiCertificates {
 public:
  // apart: the static parts the query already dropped (by part index).
  // pad: the query's box padding (query_pad).
  ToiCertificates(const ToiCtx& c, const glm::dvec3& t0, const glm::dvec3& d, double lo_s, double hi_s, double pad,
                  ImpactUntil until, const std::vector<char>& apart);
  bool on() const { return c_.s.certificates; }
  // FirstPenetration with an allowance r > 0: a flat mover node facing a flat static node
  // (unit normals within 0.1 of opposite) whose points stay on the outer side of the static
  // node's slab, short of its top by at most r (1 - 1e-9), over [lo_s, s1]. Moved by
  // y = r sign(n) (max-norm r, n . y = r |n|_1 >= r), the mover node is weakly separated from the
  // static node by the plane n . x = hi: no pair of the two crosses deeper than r, and none is
  // coplanar with the same orientation (their normals point apart): none is a candidate.
  bool nodes_clear(std::uint32_t mover_node, std::uint32_t static_node, double s1) const;
  // Any two nodes with no common point over [lo_s, s1] (nodes_apart above): no pair touches.
  bool nodes_apart(std::uint32_t mover_node, std::uint32_t static_node, double s1) const;
  // Leaf nodes: a flat leaf's slab with the other leaf's vertices strictly outside it over
  // [lo_s, s1] (either side's slab): no pair of the two touches.
  bool leaves_apart(std::uint32_t mover_leaf, std::uint32_t static_leaf, double s1) const;
  // Per triangle of two leaves (bit k: the leaf's k-th triangle): one whose plane has every
  // vertex of the other leaf strictly on one side over [lo_s, s1] meets none of its triangles;
  // with an allowance r (FirstPenetration), within r |n|_1 of one side is enough when no
  // triangle of the other leaf can face the same way (moved by a max-norm r it is weakly on
  // that side: no pair crosses deeper than r, none is a same-orientation coplanar overlap).
  // (static_mask's bits set on entry are taken as already shown and not tested again.)
  void plane_masks(std::uint32_t mover_leaf, std::uint32_t static_leaf, double s1, unsigned& mover_mask,
                   unsigned& static_mask) const;
  // leaf_planes_apart for mover node i (inner or leaf) and static leaf j over [lo_s, s1].
  unsigned static_planes_apart(std::uint32_t mover_node, std::uint32_t static_leaf, double s1, unsigned dead,
                               double* entry = nullptr) const;

 private:
  const ToiCtx& c_;
  glm::dvec3 t0_, d_;
  double lo_s_, hi_s_, pad_;
  ImpactUntil until_;
  double min_r_ = HUGE_VAL;  // the least allowance of the parts in the query
  bool cull_ = false;        // nodes_clear applies
  double err_ = 0.0;         // rounding margin of the query's magnitudes
  // The rounding margin of n . x along the line up to s1 (unit n).
  double err_at(double s1) const { return err_ + 1e-13 * std::max(std::abs(lo_s_), std::abs(s1)) * max_abs(d_); }
};

}  // namespace ofs::exact

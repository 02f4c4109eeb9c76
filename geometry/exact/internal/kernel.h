// Private to the exact core (geometry/exact/, internal/room.h): the exact core's one choice of
// number types and its internal structures. Per triangle pair, predicates are evaluated first
// by a certified double-precision filter (geometry/exact/filter.cpp: forward error bounds, and exact
// signs by error-free transformations where the geometry allows), then, for what it leaves
// undecided, with interval arithmetic (CGAL::Interval_nt_advanced under
// CGAL::Protect_FPU_rounding) and, when an interval sign is uncertain, again in an exact ring
// (CGAL::Mpzf: exact +,-,* of doubles) or field (CGAL::Gmpq, for the rational time of impact). Every point is a pair
// (stored double vertex, double offset) and v + offset is never rounded: the offset enters each predicate separately.
#pragma once
#include <CGAL/Gmpq.h>
#include <CGAL/Interval_nt.h>
#include <CGAL/Mpzf.h>
#include "geometry/exact/internal/room.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"
#include "geometry/huge_pages.h"

namespace ofs {
namespace exact {

using IA = CGAL::Interval_nt_advanced;  // needs a Protect scope around every use
using Protect = CGAL::Protect_FPU_rounding<true>;
using Uncertain = CGAL::Uncertain_conversion_exception;
using EX = CGAL::Mpzf;  // exact ring
using Q = CGAL::Gmpq;   // exact field

// A 3-vector over a number type (IA, EX or Q).
template <class NT>
struct P3 {
  NT x, y, z;
  P3() : x(0), y(0), z(0) {}
  P3(const NT& a, const NT& b, const NT& c) : x(a), y(b), z(c) {}
  explicit P3(const glm::dvec3& v) : x(v.x), y(v.y), z(v.z) {}
};
template <class NT>
inline P3<NT> operator+(const P3<NT>& a, const P3<NT>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class NT>
inline P3<NT> operator-(const P3<NT>& a, const P3<NT>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class NT>
inline P3<NT> operator*(const NT& s, const P3<NT>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class NT>
inline NT dot(const P3<NT>& a, const P3<NT>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class NT>
inline P3<NT> cross(const P3<NT>& a, const P3<NT>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Sign helpers that never throw: "surely" means certain for intervals, exact for EX/Q.
inline bool surely_nonzero(const IA& x) { return x.inf() > 0 || x.sup() < 0; }
inline bool surely_negative(const IA& x) { return x.sup() < 0; }
inline bool surely_nonzero(const EX& x) { return CGAL::sign(x) != CGAL::ZERO; }
inline bool surely_negative(const EX& x) { return CGAL::sign(x) == CGAL::NEGATIVE; }
inline bool surely_nonzero(const Q& x) { return CGAL::sign(x) != CGAL::ZERO; }
inline bool surely_negative(const Q& x) { return CGAL::sign(x) == CGAL::NEGATIVE; }
inline IA nmin(const IA& a, const IA& b) { return CGAL::min(a, b); }
inline IA nmax(const IA& a, const IA& b) { return CGAL::max(a, b); }
inline EX nmin(const EX& a, const EX& b) { return a < b ? a : b; }
inline EX nmax(const EX& a, const EX& b) { return a < b ? b : a; }
inline Q nmin(const Q& a, const Q& b) { return a < b ? a : b; }
inline Q nmax(const Q& a, const Q& b) { return a < b ? b : a; }
inline IA nabs(const IA& x) { return CGAL::abs(x); }
inline EX nabs(const EX& x) { return CGAL::sign(x) == CGAL::NEGATIVE ? -x : x; }
inline Q nabs(const Q& x) { return CGAL::sign(x) == CGAL::NEGATIVE ? -x : x; }
// r * |n|_1: by how much an erosion by the cube [-r, r]^3 shifts the gap on axis n.
template <class NT>
inline NT erosion_on(const P3<NT>& n, double r) {
  return NT(r) * (nabs(n.x) + nabs(n.y) + nabs(n.z));
}
// Exact zero test of a vector (throws Uncertain for an interval that cannot decide).
template <class NT>
inline bool is_zero(const P3<NT>& a) {
  if (surely_nonzero(a.x) || surely_nonzero(a.y) || surely_nonzero(a.z)) return false;
  return bool(a.x == 0) && bool(a.y == 0) && bool(a.z == 0);
}

// Axis-aligned box in doubles (a filter only: boxes are padded outward, never shrunk).
struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  bool valid() const { return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z; }
};
inline bool overlap(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y && a.lo.z <= b.hi.z &&
         b.lo.z <= a.hi.z;
}
// Does a contain b (closed)?
inline bool contains(const Box& a, const Box& b) {
  return a.lo.x <= b.lo.x && a.lo.y <= b.lo.y && a.lo.z <= b.lo.z && b.hi.x <= a.hi.x && b.hi.y <= a.hi.y &&
         b.hi.z <= a.hi.z;
}
// Box a shifted by offset, padded outward by pad (pad covers the rounding of the shift).
inline Box shifted(const Box& a, const glm::dvec3& off, double pad) {
  Box r;
  r.lo = a.lo + off - glm::dvec3(pad);
  r.hi = a.hi + off + glm::dvec3(pad);
  return r;
}
// Box a swept by off0 + s*d for s in [s0, s1], padded.
inline Box swept(const Box& a, const glm::dvec3& off0, const glm::dvec3& d, double s0, double s1, double pad) {
  Box r = shifted(a, off0 + s0 * d, pad);
  r.add(shifted(a, off0 + s1 * d, pad));
  return r;
}

// Bounding volume hierarchy over triangle boxes (median split, leaves of <= 4).
struct Bvh {
  struct Node {
    Box box;
    std::uint32_t first = 0;  // leaf: first index into prim; inner: left child (right = first+1)
    std::uint32_t count = 0;  // leaf: number of primitives; inner: 0
  };
  BigVector<Node> nodes;
  BigVector<std::uint32_t> prim;  // triangle indices
  void build(const BigVector<Box>& boxes);
  bool empty() const { return nodes.empty(); }
};

// Triangles with their vertices (rest pose, doubles) and an offset per triangle group.
// Per-triangle data for the floating-point filter (geometry/exact/filter.cpp), computed once at build.
// (The doubles first, then the bytes: 64 bytes, not 72; at 1M triangles the array's first
// touch is a measurable part of the drag start.)
struct TriFilter {
  glm::dvec3 n{0.0};  // axis >= 0: the exact unit normal direction; else the rounded normal
  // An exact positive multiple of the normal in doubles when nx_ok (a triangle with an
  // axis-parallel edge and an exactly represented other edge: a vertical wall facet of a lathe
  // or an extrusion).
  glm::dvec3 nx{0.0};
  double en = 0.0;        // bound on each component's error of n (0 when axis >= 0)
  std::int8_t axis = -1;  // coordinate shared exactly by the three vertices (plane axis-aligned)
  bool ok = false;        // coordinates in the filter's safe range (else: never decided)
  bool nx_ok = false;
  std::int8_t epar[3] = {-1, -1, -1};  // edge i (v[i+1] - v[i]) parallel to this axis, or -1
  std::uint8_t eexact = 0;             // bit i: edge i's rounded difference is exact
};
static_assert(sizeof(TriFilter) == 64, "TriFilter: keep the doubles first (no padding holes)");
TriFilter make_tri_filter(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

// A tree node's flatness, for the allowance cull of time of impact (geometry/exact/toi.cpp): the exact
// unit normals of its triangles lie within `dev` of the unit vector n, and its vertices (world
// coordinates for a static set: part offsets added) within [lo, hi] along n; every bound is
// conservative (rounding included). dev >= kNotFlat: not flat (no cull).
struct NodeSlab {
  static constexpr double kNotFlat = 0.1;
  glm::dvec3 n{0.0};
  double lo = 0.0, hi = 0.0;
  double dev = kNotFlat;
};

struct TriSet {
  BigVector<glm::dvec3> verts;
  BigVector<glm::uvec3> tris;  // non-degenerate only
  BigVector<Box> boxes;        // per triangle, exact box of the rest vertices
  BigVector<TriFilter> flt;    // per triangle
  Bvh bvh;
  BigVector<NodeSlab> slabs;  // per node of bvh (build_slabs)
  glm::dvec3 a(std::uint32_t t, int k) const { return verts[tris[t][k]]; }
};
// Fills set.slabs for set.bvh (built). part_of/offsets (a static set): triangle t's translation is
// offsets[part_of[t]]; null (a mover): zero. Cost: O(triangles + nodes). (geometry/exact/certificates.cpp)
void build_slabs(TriSet& set, const BigVector<std::uint32_t>* part_of, const std::vector<glm::dvec3>* offsets);

// A shell of a part: a connected component of its welded mesh (MeshInfo::shell), stored as a
// contiguous range of its set's triangles; each part's closed shells come first, then the open
// ones (and last, as one open shell, triangles the mesh info calls degenerate).
struct ShellRec {
  std::uint32_t first_tri = 0, tri_count = 0;
  bool closed = false;  // every edge of the shell has exactly two triangles
  Box rest;             // exact box of its rest vertices (no translation, no padding)
  Box box;              // static shells: world box at the part's translation (padded)
};

}  // namespace exact

struct ExactStatic::Impl {
  struct PartRec {
    std::size_t scene_part = 0;
    glm::dvec3 offset{0.0};  // the part's translation, applied exactly
    bool closed = false;
    std::uint32_t first_tri = 0, tri_count = 0;
    exact::Box box;                                // world box at its translation (padded)
    exact::Box rest;                               // exact box of its rest vertices (no translation, no padding)
    std::uint32_t first_face = 0, face_count = 0;  // the part's global face ids
    std::uint32_t face_base = 0;                   // offset of its entries in tri_of_face
    // Its shells: shells[first_shell, first_shell + shell_count), the closed ones first; the
    // triangles of its closed shells are [first_tri, first_tri + closed_tris).
    std::uint32_t first_shell = 0, shell_count = 0, closed_tris = 0;
    // Contact tolerance (geometry/tolerance.h): the mover's pairs with this part penetrate
    // only deeper than `allowance` (the scene's eps, or a stored interference's depth + eps).
    double allowance = 0.0;
    bool volume_rules = true;  // false: rules (2)-(5) skipped (a stored containment)
    bool ignored = false;      // not part of the query at all (ExactStatic::ignore_part)
  };
  exact::TriSet set;                 // rest vertices of all parts (transform applied)
  BigVector<std::uint32_t> face_id;  // global face id per triangle of set
  BigVector<std::uint32_t> part_of;  // index into parts per triangle
  std::vector<PartRec> parts;
  std::vector<exact::ShellRec> shells;  // every part's shells, in part order
  BigVector<std::uint32_t> shell_of;    // index into shells per triangle of set
  // Per global face id of each part (at face_base + id - first_face): the set triangle, or
  // kNoTri for a degenerate face.
  BigVector<std::uint32_t> tri_of_face;
  static constexpr std::uint32_t kNoTri = 0xffffffffu;
  // Sorted, unique set triangles of the listed global face ids (ids not in this set ignored).
  std::vector<std::uint32_t> tris_of_faces(const std::vector<std::uint32_t>& face_ids) const;
  // Per node of set.bvh: the one part (index into parts) all its triangles belong to, or
  // kMixed. Lets a traversal drop whole subtrees of a part it is done with.
  BigVector<std::uint32_t> node_part;
  static constexpr std::uint32_t kMixed = 0xffffffffu;
  exact::Box bounds;   // world box of everything (padded)
  double scale = 1.0;  // max |coordinate| seen, for filter padding
  // classify's memo of its last answers (the drag asks the same pose again within a step):
  // keyed by the mover's id and the exact translation, valid while `generation` (bumped by
  // every change of allowances, volume rules or ignored parts) is unchanged. Queries on one
  // ExactStatic are not to run concurrently.
  // A touching triangle pair (set indices) that a whole-set classify answering Contact met,
  // for the pose it was asked about: the clearance of a part in contact is then that pair's
  // (closest_points with a known relation), no search. Kept with the memo's answers too.
  struct Witness {
    std::uint64_t mover = 0, generation = 0;
    glm::dvec3 t{0.0};
    std::uint32_t mt = 0, ut = 0;
    bool set = false;
    bool is(std::uint64_t m, std::uint64_t g, const glm::dvec3& at) const {
      return set && mover == m && generation == g && t == at;
    }
  };
  mutable Witness witness;
  struct Memo {
    std::uint64_t mover = 0, generation = 0;
    glm::dvec3 t{0.0};
    Relation relation = Relation::Separate;
    Witness witness;
  };
  mutable Memo memo[8];
  // time_of_impact's memo (geometry/exact/toi.cpp), the same keys plus the line: a query along the same
  // line from the same start (t0, d, s_min, mode) has the same first impact while that impact
  // lies in its range, and none while its range ends within one that found none (the drag's
  // slides and fits ask the same line again with another reach).
  struct ToiMemo {
    std::uint64_t mover = 0, generation = 0;
    glm::dvec3 t0{0.0}, d{0.0};
    double s_min = 0.0, s_max = 0.0;  // the range it was asked over
    ImpactUntil until = ImpactUntil::FirstTouch;
    Impact impact;  // (mover ids start at 1: mover 0 is an empty slot)
  };
  mutable ToiMemo toi_memo[8];
  mutable unsigned toi_memo_next = 0;
  bool certificates = true;  // ExactStatic::set_pair_certificates
  mutable unsigned memo_next = 0;
  std::uint64_t generation = 1;
};

struct ExactMover::Impl {
  std::uint64_t id = 0;                  // unique per mover made in this process (classify's memo)
  exact::TriSet set;                     // rest vertices (transform applied, translation not)
  std::vector<std::uint32_t> tri_index;  // triangle index within the part per set triangle
  bool closed = false;
  std::vector<exact::ShellRec> shells;  // its shells, the closed ones first
  BigVector<std::uint32_t> shell_of;    // index into shells per triangle of set
  std::uint32_t closed_tris = 0;        // triangles [0, closed_tris): its closed shells
  exact::Box box;                       // rest box
  double scale = 1.0;
};

namespace exact {
// The core's way to the structures behind the public classes (their friend): no accessor in
// geometry/exact/exact.h.
struct Access {
  static const ExactStatic::Impl& of(const ExactStatic& s) { return *s.impl_; }
  static const ExactMover::Impl& of(const ExactMover& m) { return *m.impl_; }
};
}  // namespace exact

namespace exact {

// Filter padding for boxes involving coordinates up to magnitude c.
inline double pad_for(double c) { return 1e-12 * c + 1e-300; }
inline double max_abs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Exact sign of (a + b) - (c + d) for finite doubles, by Knuth's two-sum; 2 when a sum
// overflows (undecided).
inline int exact_sum_cmp(double a, double b, double c, double d) {
  const double s1 = a + b, s2 = c + d;
  if (!(std::abs(s1) <= 1e300 && std::abs(s2) <= 1e300)) return 2;
  if (s1 > s2) return 1;
  if (s1 < s2) return -1;
  auto err = [](double x, double y, double s) {
    const double yy = s - x;
    return (x - (s - yy)) + (y - yy);
  };
  const double e1 = err(a, b, s1), e2 = err(c, d, s2);
  return (e1 > e2) - (e1 < e2);
}

// Are the exact boxes a + ta and b + tb (rest boxes, translations added exactly) weakly
// separated by a plane orthogonal to a coordinate axis (they may touch on it, no more)?
// axis, side (optional): the first such axis k, and side = +1 when a is on the + side of the
// plane (a.lo_k + ta_k >= b.hi_k + tb_k), -1 when on the - side.
inline bool boxes_weakly_separated(const Box& a, const glm::dvec3& ta, const Box& b, const glm::dvec3& tb,
                                   int* axis = nullptr, int* side = nullptr) {
  for (int k = 0; k < 3; ++k) {
    const int c1 = exact_sum_cmp(a.lo[k], ta[k], b.hi[k], tb[k]);
    const int c2 = c1 == 0 || c1 == 1 ? 2 : exact_sum_cmp(b.lo[k], tb[k], a.hi[k], ta[k]);
    if (c1 == 0 || c1 == 1 || c2 == 0 || c2 == 1) {
      if (axis) *axis = k;
      if (side) *side = c1 == 0 || c1 == 1 ? 1 : -1;
      return true;
    }
  }
  return false;
}

// ---- the per-pair primitive (geometry/exact/pairs.cpp) ----

// Relation of one mover triangle (offset t) and one static triangle (offset q).
struct PairState {
  bool touch = false;             // closed triangles intersect
  bool cross = false;             // relative interiors intersect, planes not parallel
  bool coplanar_overlap = false;  // coplanar with positive-area overlap
  bool same_orientation = false;  // (coplanar only) normals point the same way
  // Non-crossing, non-parallel touches, where one triangle lies on the closed inner side of the
  // other's plane: mover triangle behind the static plane / static triangle behind the mover's.
  bool mover_behind = false, mover_behind_in_face = false;    // ...touching the open static face
  bool static_behind = false, static_behind_in_face = false;  // ...touching the open mover face
};
// skip_coplanar >= 0: the caller already knows that this pair's parts touch and wants only
// Penetrating evidence; a coplanar pair then reports nothing (touch = false) unless
// skip_coplanar == 1 (both parts closed) and the faces have the same orientation (which can
// overlap with positive area); pair_state_fast also reports nothing (touch = false) for a pair
// each of whose triangles lies weakly outside the other's plane (touching it, not in it),
// which can touch but holds no evidence. -1: the full state.
// r >= 0: the erosion radius (the pair's allowance): `cross` then means the interiors cross
// deeper than r (x in the interior of P shrunk by the cube [-r, r]^3: every facet gap
// > r * |n|_1); coplanar_overlap means an in-plane overlap deeper than r (the same on the
// in-plane axes); the inner-side flags need the triangle to reach deeper than r * |n|_1 behind
// the plane. `touch` does not depend on r. r = 0: exact contact.
PairState pair_state(const glm::dvec3 a[3], const glm::dvec3& t, const glm::dvec3 b[3], const glm::dvec3& q,
                     int skip_coplanar = -1, double r = 0.0);

// The same decision as pair_state, by the floating-point filter only (no intervals, no exact
// arithmetic; call in round-to-nearest mode). Returns false when undecided (the caller then runs
// pair_state). need_behind: the caller uses the inner-side flags (both parts closed); without
// it, those flags are left false.
// skip_coplanar: as for pair_state; pair_state_fast then also reports nothing for a pair whose
// planes are not parallel, one of whose face gaps is exactly zero (it cannot cross) and that
// has no inner side (neither triangle behind the other's plane).
// samples_ok (with skip_coplanar >= 0; the caller has one shell each): such a pair with an
// inner side may be reported touching without its touch being decided; its behind flags then
// serve only as rule (4)'s samples (a triangle of a pair that does not touch is a sound sample
// too) and its in-face flags are exact.
bool pair_state_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                     const TriFilter& fb, const glm::dvec3& q, bool need_behind, PairState& st, int skip_coplanar = -1,
                     bool samples_ok = false);

// For a pair whose interiors cross (non-parallel planes, as pair_state_fast certified), whether
// they cross deeper than r > 0 (every one of pair_state's axes has both gaps > r |n|_1): 1 yes,
// 0 no, 2 undecided, by the double filter alone (geometry/exact/filter.cpp). Resting contacts of float32
// data cross by their rounding, well within the tolerance: most are decided here.
int eroded_cross_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                      const TriFilter& fb, const glm::dvec3& q, double r);

// The pair's state at erosion radius r: the double filter first (it decides r = 0; a pair it
// finds not penetrating at r = 0 is not penetrating at any r >= 0), then pair_state with r for
// undecided pairs and for penetration evidence that r may remove.
inline PairState pair_state_at(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t, const glm::dvec3 b[3],
                               const TriFilter& fb, const glm::dvec3& q, bool need_behind, int skip_coplanar, double r,
                               bool samples_ok = false) {
  PairState st;
  if (!pair_state_fast(a, fa, t, b, fb, q, need_behind, st, skip_coplanar, samples_ok))
    return pair_state(a, t, b, q, skip_coplanar, r);
  if (r > 0 && st.cross) {
    // Crossing at r = 0 (every gap positive): the state at r is the touch and whether every gap
    // exceeds the erosion.
    const int deeper = eroded_cross_fast(a, fa, t, b, fb, q, r);
    if (deeper == 2) return pair_state(a, t, b, q, skip_coplanar, r);
    st.cross = deeper == 1;
    return st;
  }
  if (r > 0 && (st.coplanar_overlap || st.mover_behind || st.static_behind))
    return pair_state(a, t, b, q, skip_coplanar, r);
  return st;
}

// How deep the pair penetrates: the largest r at which pair_state(..., r) still reports
// penetration evidence (a crossing, a same-orientation coplanar overlap when closed_both, an
// inner-side touch of the open face when closed_both), as an upper bound in doubles; 0 when
// there is none at r = 0. Used to record stored interference (the pair's allowance).
double pair_depth(const glm::dvec3 a[3], const glm::dvec3& t, const glm::dvec3 b[3], const glm::dvec3& q,
                  bool closed_both);

// An exact rational value (num[0] + ... + num[nn-1]) / den with den > 0, all doubles (sums
// and products exact: the filter only builds one where no product can overflow or underflow).
// nn == 0: none.
struct Frac {
  double num[4] = {0, 0, 0, 0};
  int nn = 0;
  double den = 1.0;
};
// Exact sign of a - b (both valid).
int frac_cmp(const Frac& a, const Frac& b);

// What pair_line_fast decides: the touch interval's lower end (PairLine::touch, lo) or the
// start of penetration (PairLine::pen, pen_s).
enum class LineMode { Touch, Penetration };

// The touch part of pair_line(..., want_exact = false) by the floating-point filter only:
// touch (certain), and when touching an enclosure [lo_inf, lo_sup] of the exact lower end (a
// point when that end is computed exactly). Returns false when undecided (run pair_line).
// Cuts (for a best-first search): when the exact lo is certainly > cut_above, or certainly
// >= cut_at_or_above, it returns true with touch = false (not a candidate).
// mode == Penetration: the same for pair_line's pen and pen_s instead (closed_both as for
// pair_line): `touch` then reports pen (certain) and [lo_inf, lo_sup] encloses pen_s. Pairs
// that can only touch (coplanar opposite faces, grazing contacts, open parts' parallel faces)
// are decided here as not penetrating.
// erosion > 0 (Penetration mode): pair_line's pen and pen_s at that erosion radius (no exact_lo).
// exact_lo (optional): when the result is a candidate and its lower end is certainly set by
// one axis-aligned face normal, that end exactly (((a_k + t0_k) - (b_k + q_k)) / |d_k| up to
// sign); else nn = 0. Lets the caller compare exact ties without exact arithmetic.
bool pair_line_fast(const glm::dvec3 a[3], const TriFilter& fa, const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                    double s_max, const glm::dvec3 b[3], const TriFilter& fb, const glm::dvec3& q, bool& touch,
                    double& lo_inf, double& lo_sup, double cut_above = HUGE_VAL, double cut_at_or_above = HUGE_VAL,
                    LineMode mode = LineMode::Touch, bool closed_both = false, Frac* exact_lo = nullptr,
                    double erosion = 0.0);

// A rational s = num / den (den > 0) as an interval, with the exact value when known.
struct SValue {
  IA iv{0.0};
  bool has_exact = false;
  Q exact;
};

// Along the line t0 + s*d, s in [s_min, s_max]: where the pair touches and where it crosses.
struct PairLine {
  bool touch = false;  // the closed touch set [lo, hi] meets [s_min, s_max]
  SValue lo, hi;       // clipped to [s_min, s_max]
  int lo_axis = -1;    // axis family that gave lo: 0 mover face normal, 1 static face normal,
                       // 2 edge x edge, 3 coplanar normal, 4 coplanar in-plane; -1: s_min
  int raw_axis = -1;   // the same, ignoring the s_min clip
  bool parallel = false;
  bool same_orientation = false;
  // Where the pair starts to penetrate inside [s_min, s_max]: the entry of the open crossing
  // interval (non-parallel), or, when closed_both and same_orientation, of a coplanar
  // positive-area overlap (parallel; a single s when the line leaves the plane).
  bool pen = false;
  SValue pen_s;
  int pen_axis = -1;
  // Exact pass only: unit constraint normals (rounded) of the axes that gave lo, raw, pen:
  // moving by delta with dot(normal, delta) < 0 goes deeper into the pair's contact.
  glm::dvec3 lo_n{0.0}, raw_n{0.0}, pen_n{0.0};
  // Exit of the open crossing interval (non-parallel, when one exists; unclipped).
  bool has_exit = false;
  SValue exit_s;
};
// want_exact: the exact pass, with SValue::exact filled for the values listed in `values`
// (bits below; the others then hold enclosures only). Without it: intervals (the exact pass
// only when an interval sign is uncertain), every iv tight (a point when exactly a double).
enum : unsigned { kLineLo = 1, kLineHi = 2, kLinePen = 4, kLineExit = 8, kLineAll = 15 };
// r >= 0: the erosion radius (as for pair_state): pen, pen_s and the exit then refer to the
// crossing (or coplanar overlap) deeper than r; touch, lo and hi do not depend on r.
PairLine pair_line(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                   const glm::dvec3 b[3], const glm::dvec3& q, bool closed_both, bool want_exact,
                   unsigned values = kLineAll, double r = 0.0);

// A cheap exact certificate that pair_line(...).pen is false for a pair whose planes are
// certainly not parallel: some direction n (a face normal or an edge cross product) on which,
// at s_min, the gap that shrinks as s grows is already <= 0 (the pair at most touches at
// s_min and then leaves), or n.d = 0 and a gap is <= 0 (never strictly overlapping). Any
// non-zero n is valid: a point of the open crossing set (the interior of the pair's Minkowski
// difference) has every support gap > 0. Intervals first, Mpzf only for the undecided axes.
// False when it finds no certificate (the caller runs pair_line) or the planes may be parallel.
// r >= 0: the same for the crossing deeper than r (a shrinking gap already <= r |n|_1).
bool pair_cannot_penetrate_after(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                                 const glm::dvec3 b[3], const glm::dvec3& q, double r = 0.0);

// Is the lower end of the pair's touch interval (pair_line's lo, and pen_s when pen) exactly
// s_min? For a pair whose planes are certainly not parallel: every axis's entering gap (the
// one that grows with s) is >= 0 at s_min, so no axis bounds lo above s_min. Used when the
// filter's enclosure of lo is [s_min, s_min + tiny] (a pair already touching at the start).
// Intervals first, Mpzf for the undecided axes. False when not so or not decided.
bool pair_lo_is_start(const glm::dvec3 a[3], const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                      const glm::dvec3 b[3], const glm::dvec3& q);

// ---- point in closed solid (geometry/exact/inside.cpp) ----
enum class Inside { Out, In, Boundary };
// Is the point X inside the closed solid made of triangles [first_tri, first_tri + tri_count)
// of `set`, each placed at rest + off? X = (p[0] + p[1] + p[2]) / 3 + poff when np == 3 (a
// centroid, kept exact), X = p[0] + poff when np == 1. set_box: the solid's world box;
// box_shift: what to add to the set's BVH boxes to make them world (the mover's offset, or 0
// for the static set whose boxes are already world). The range may be any union of closed
// shells (one shell, or a part's closed shells: a shell inside a cavity shell is then outside).
// Boundary exactly when X lies on one of the triangles; otherwise the ray is re-shot (a fixed
// list of directions, then the rational directions (+-1, +-m, +-m^2), m = 2, 3, ...: a plane
// through X holds at most 16 of them, so a direction that meets no edge, vertex or plane
// through X is reached) until the parity is decided.
Inside point_in_solid(const glm::dvec3* p, int np, const glm::dvec3& poff, const TriSet& set, std::uint32_t first_tri,
                      std::uint32_t tri_count, const glm::dvec3& off, const Box& set_box, const glm::dvec3& box_shift);

// Rule (5) of classify (geometry/exact/classify.cpp's header), containment per closed shell, both ways:
// for each closed mover shell S and closed shell R of a static part (not skip_part, with
// volume_rules) with no touching pair (touched_shells: the (mover shell, static shell) pairs
// seen touching, sorted here; for a mover and a part of one shell each, touched[part] says it),
// where R's box holds S's box: true when a vertex of S is strictly inside the solid of the
// part's closed shells; and the same with the roles swapped. mworld: the mover's world box at
// t, padded by pad. Cost: one box comparison per shell when no boxes nest, then a ray cast
// (point_in_solid) per nested shell, trying at most 8 vertices that lie on the other surface.
bool shell_containment(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s,
                       const std::vector<char>& skip_part, const std::vector<char>& touched,
                       std::vector<std::pair<std::uint32_t, std::uint32_t>>& touched_shells, const Box& mworld,
                       double pad);
// Could the mover at t hold a closed static shell in its closed shells' boxes, or the reverse
// (parts with volume_rules; ignored parts skipped)? False proves that rule (5) cannot apply at
// t however the surfaces touch (a time of impact may then skip its verifying classify).
bool shells_may_nest(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s, double pad);

// ---- tree-vs-tree traversal ----
// How deeply two boxes interpenetrate, scale-free: the product over the axes of (overlap
// extent) / (the smaller box's extent) (an axis where that extent is 0 counts 1), in [0, 1],
// -1 when they do not overlap; returned as num / den (den > 0) to spare the divisions. A
// heuristic for the traversal order only (rounding does not matter).
inline void overlap_ratio(const Box& a, const Box& b, double& num, double& den) {
  num = den = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::min(a.hi[k], b.hi[k]) - std::max(a.lo[k], b.lo[k]);
    if (!(e >= 0)) {
      num = -1.0;
      return;
    }
    const double m = std::min(a.hi[k] - a.lo[k], b.hi[k] - b.lo[k]);
    if (m > 0) num *= e, den *= m;
  }
}
// Does box pair (a1, b1) interpenetrate more deeply than (a2, b2) (overlap_ratio)?
inline bool deeper(const Box& a1, const Box& b1, const Box& a2, const Box& b2) {
  double n1, d1, n2, d2;
  overlap_ratio(a1, b1, n1, d1);
  overlap_ratio(a2, b2, n2, d2);
  return n1 * d2 > n2 * d1;
}
// Calls leaf(mover_tri, static_tri) for every pair whose boxes overlap, where the mover's node
// boxes are mapped to world by mover_box(rest_box); leaf returns true to stop.
// skip(i, j): drop every pair below mover node i and static node j (checked when popped).
// deep_first: at each split, descend first into the child pair whose boxes overlap more
// deeply (overlap_ratio, `deeper`): a search that stops at its first witness (a crossing) reaches one
// sooner, since a pair of boxes that barely overlap (a sliver of a fan-triangulated face
// next to a small triangle) rarely holds touching triangles. Only the order changes: every
// overlapping pair is still visited unless leaf stops.
// planes(i, j, dead), for static leaf j and inner mover node i: `dead` with the bits added of
// the leaf's triangles that no triangle below node i can matter to (leaf_planes_apart); the
// bits are inherited down node i's subtree, and a leaf all dead is dropped.
template <class MB, class F, class S, class P>
bool traverse_pairs(const TriSet& ms, const TriSet& ss, MB&& mover_box, F&& leaf, S&& skip, bool deep_first,
                    P&& planes) {
  const Bvh& mover = ms.bvh;
  const Bvh& stat = ss.bvh;
  if (mover.empty() || stat.empty()) return false;
  struct Entry {
    std::uint32_t i, j;
    unsigned dead;
  };
  std::vector<Entry> stack;
  stack.reserve(128);
  stack.push_back({0u, 0u, 0u});
  std::uint64_t visited = 0;  // (ExactStats::nodes, added once)
  struct Count {
    std::uint64_t& n;
    ~Count() { exact_stats().nodes += n; }
  } count{visited};
  while (!stack.empty()) {
    const auto [i, j, dead_in] = stack.back();
    stack.pop_back();
    ++visited;
    const Bvh::Node& a = mover.nodes[i];
    const Bvh::Node& b = stat.nodes[j];
    if (skip(i, j) || !overlap(mover_box(a.box), b.box)) continue;
    unsigned dead = dead_in;
    if (b.count && !a.count) {
      dead = planes(i, j, dead);
      if (dead == (1u << b.count) - 1u) continue;
    }
    if (a.count && b.count) {
      for (std::uint32_t x = a.first; x < a.first + a.count; ++x) {
        const std::uint32_t mt = mover.prim[x];
        const Box ab = mover_box(ms.boxes[mt]);
        for (std::uint32_t y = b.first; y < b.first + b.count; ++y) {
          if (dead >> (y - b.first) & 1u) continue;
          const std::uint32_t st = stat.prim[y];
          if (overlap(ab, ss.boxes[st]) && leaf(mt, st)) return true;
        }
      }
      continue;
    }
    const glm::dvec3 ea = a.box.hi - a.box.lo, eb = b.box.hi - b.box.lo;
    const bool split_a = !a.count && (b.count || ea.x + ea.y + ea.z >= eb.x + eb.y + eb.z);
    Entry c1{a.first, j, dead}, c2{a.first + 1, j, dead};
    if (!split_a) c1 = {i, b.first, 0u}, c2 = {i, b.first + 1, 0u};
    if (deep_first && deeper(mover_box(mover.nodes[c1.i].box), stat.nodes[c1.j].box, mover_box(mover.nodes[c2.i].box),
                             stat.nodes[c2.j].box))
      std::swap(c1, c2);
    stack.push_back(c1);
    stack.push_back(c2);  // popped first
  }
  return false;
}
template <class MB, class F, class S>
bool traverse_pairs(const TriSet& ms, const TriSet& ss, MB&& mover_box, F&& leaf, S&& skip, bool deep_first = false) {
  return traverse_pairs(ms, ss, mover_box, leaf, skip, deep_first,
                        [](std::uint32_t, std::uint32_t, unsigned dead) { return dead; });
}
template <class MB, class F>
bool traverse_pairs(const TriSet& ms, const TriSet& ss, MB&& mover_box, F&& leaf) {
  return traverse_pairs(ms, ss, mover_box, leaf, [](std::uint32_t, std::uint32_t) { return false; });
}

// classify on the implementation structures (geometry/exact/classify.cpp).
// only: when set, the query sees that static part alone (as if the others were ignored).
Relation classify_impl(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s,
                       std::size_t only = static_cast<std::size_t>(-1));
// Whether this thread's queries use the static sets' memos and witness (no ExactSideQueries
// alive on it), and the side scope's abandon flag, looked at per triangle pair (every 32nd):
// throws ExactAbandoned once it is set. (geometry/exact/stats.cpp)
bool memo_on();
extern thread_local const std::atomic<bool>* side_abandon;
extern thread_local unsigned side_tick;
inline void pair_checkpoint() {
  if (side_abandon && (++side_tick & 31u) == 0 && side_abandon->load(std::memory_order_relaxed)) throw ExactAbandoned();
}
// classify_impl of the whole set through the static set's memo of its last answers (the drag
// asks the same pose again within a step: a slide's leg end, then a time of impact from it).
Relation classify_memo(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s);

// ---- time of impact support (geometry/exact/toi_pose.cpp) ----
// The two sides of a query, with per-pair accessors.
struct ToiCtx {
  const ExactMover::Impl& m;
  const ExactStatic::Impl& s;
  void tri(std::uint32_t mt, std::uint32_t ut, glm::dvec3 a[3], glm::dvec3 b[3]) const {
    for (int k = 0; k < 3; ++k) {
      a[k] = m.set.a(mt, k);
      b[k] = s.set.a(ut, k);
    }
  }
  const glm::dvec3& q(std::uint32_t ut) const { return s.parts[s.part_of[ut]].offset; }
  // Both closed, with the volume rules on for the pair (off for a stored containment).
  bool closed_both(std::uint32_t ut) const {
    const ExactStatic::Impl::PartRec& p = s.parts[s.part_of[ut]];
    return m.closed && p.closed && p.volume_rules;
  }
  double r(std::uint32_t ut) const { return s.parts[s.part_of[ut]].allowance; }  // erosion
  bool ignored(std::uint32_t ut) const { return s.parts[s.part_of[ut]].ignored; }
};
// Interval [e0, e1] of s in [s0, s1] where box a (rest) + t0 + s*d can overlap box b, widened
// for rounding (pad). False when empty. (Inline: the searches call it per node and pair.)
inline bool sweep_interval(const Box& a, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1, const Box& b,
                           double pad, double& e0, double& e1) {
  e0 = s0;
  e1 = s1;
  for (int i = 0; i < 3; ++i) {
    const double c1 = b.hi[i] + pad - a.lo[i] - t0[i];  // s*d_i <= c1
    const double c2 = b.lo[i] - pad - a.hi[i] - t0[i];  // s*d_i >= c2
    if (d[i] == 0.0) {
      if (c2 > 0.0 || c1 < 0.0) return false;
      continue;
    }
    double x = c2 / d[i], y = c1 / d[i];
    if (d[i] < 0.0) std::swap(x, y);
    const double w = 1e-12 * (std::abs(x) + std::abs(y)) + 1e-300;
    e0 = std::max(e0, x - w);
    e1 = std::min(e1, y + w);
    if (!(e0 <= e1)) return false;
  }
  return true;
}

// out = the double nearest x (a tie: the larger of the two); returns Q(out).
Q nearest_double_q(const Q& x, double& out);
// The reported feature kind for pair_line's axis family (lo_axis, pen_axis, raw_axis).
FeatureKind kind_of(int axis);
// Box padding for a query over s in [s0, s1].
double query_pad(const ToiCtx& c, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1);
// The stored pose for the exact parameter sx on t0 + s*d: the nearest double pose if it is
// Contact, else a neighbouring double pose that is, else a step back along `away` (at most
// max_back) until not Penetrating, else *fallback (when given). rel: its classification.
glm::dvec3 round_pose(const ExactMover::Impl& m, const ExactStatic::Impl& s, const glm::dvec3& t0, const glm::dvec3& d,
                      const Q& sx, const glm::dvec3& away, Relation& rel, const glm::dvec3* fallback = nullptr,
                      double max_back = HUGE_VAL);
// Fills the feature kind, contact point and faces of an impact from the winning pair (mover
// triangle mt, static triangle ut) at imp.translation.
void fill_feature(const ToiCtx& c, std::uint32_t mt, std::uint32_t ut, int axis, Impact& imp);

// ---- double-precision triangle distance (geometry/exact/closest.cpp) ----
double tri_tri_distance(const glm::dvec3 a[3], const glm::dvec3 b[3], glm::dvec3& pa, glm::dvec3& pb);

}  // namespace exact
}  // namespace ofs

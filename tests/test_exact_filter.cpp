// The double filter of the exact core agrees with the exact path wherever it decides:
// - with an erosion radius (the contact tolerance's per-pair definition: a pair penetrates only
//   when no translation of max-norm r separates it): eroded_cross_fast with
//   pair_state(..., r).cross, and pair_line_fast(..., erosion r) in penetration mode with
//   pair_line(..., r).pen, its enclosure holding the exact start pen_s. The pairs are float32
//   triangles in general orientations crossing each other by depths around r (resting contacts
//   of CAD data cross by their rounding).
// - on exact (grid) data in exact contact: pair_state_fast's exact gap signs for edge-edge axes
//   of exactly represented edges (exact_cross_dot_sign) give pair_state's state (with
//   skip_coplanar, its evidence); the sign itself agrees with CGAL's exact arithmetic, zeros
//   included.
#include <gtest/gtest.h>

#include <random>

#include "geometry/exact/internal/filter_ops.h"
#include "geometry/exact/internal/kernel.h"  // white box: the filter and the exact pair tests (CGAL headers)
#include "geometry/sanitizer.h"

using namespace ofs;
using namespace ofs::exact;

namespace {

glm::dvec3 f32(const glm::dvec3& v) { return glm::dvec3(glm::vec3(v)); }

// A random float32 triangle near the origin (size ~0.05) and a second, smaller one tilted by up
// to `tilt` radians off the first's plane, its lowest vertex `depth` through that plane (a
// crossing of about that depth), both at a random float32 offset (a part's position in a scene).
struct Pair {
  glm::dvec3 a[3], b[3];
  glm::dvec3 t{0.0}, q{0.0};
};
Pair random_pair(std::mt19937& rng, double depth, double tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rv = [&] { return glm::dvec3(u(rng), u(rng), u(rng)); };
  Pair p;
  const glm::dvec3 off = 0.3 * rv();
  for (int k = 0; k < 3; ++k) p.a[k] = f32(off + 0.05 * rv());
  const glm::dvec3 n = glm::normalize(glm::cross(p.a[1] - p.a[0], p.a[2] - p.a[0]));
  const glm::dvec3 c = (p.a[0] + p.a[1] + p.a[2]) / 3.0;
  // B: a triangle roughly perpendicular-ish or tilted against A, through A's centroid region.
  glm::dvec3 e1 = glm::normalize(glm::cross(n, rv())), e2 = glm::normalize(glm::cross(n, e1));
  const double ang = tilt * u(rng);
  const glm::dvec3 m = std::cos(ang) * e2 + std::sin(ang) * n;  // B's in-plane direction off A's plane
  glm::dvec3 b[3];
  for (int k = 0; k < 3; ++k) {
    const double phi = 2.0 * M_PI * k / 3.0 + 0.3 * u(rng);
    b[k] = c + 0.02 * (std::cos(phi) * e1 + std::sin(phi) * m);
  }
  // Its lowest vertex `depth` below A's plane (an edge or corner poking through a face).
  double h = HUGE_VAL;
  for (const glm::dvec3& v : b) h = std::min(h, glm::dot(n, v - c));
  p.t = f32(glm::dvec3(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)));
  p.q = f32(glm::dvec3(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)));
  // (Placed against A at its translation t: B's rest vertices are relative to its own q.)
  for (int k = 0; k < 3; ++k) p.b[k] = f32(b[k] - (depth + h) * n + p.t - p.q);
  return p;
}

const int kPairs = kAddressSanitizer ? 4000 : 20000;

}  // namespace

TEST(ErodedFilter, CrossDeeperThanRAgreesWithTheExactState) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int decided = 0, deeper = 0, shallower = 0, crossing = 0;
  for (int i = 0; i < kPairs; ++i) {
    const double r = std::pow(10.0, -7.0 + 4.0 * u(rng));
    const Pair p = random_pair(rng, r * 4.0 * u(rng), 1.5);
    const TriFilter fa = make_tri_filter(p.a[0], p.a[1], p.a[2]);
    const TriFilter fb = make_tri_filter(p.b[0], p.b[1], p.b[2]);
    PairState st;
    if (!pair_state_fast(p.a, fa, p.t, p.b, fb, p.q, false, st) || !st.cross) continue;
    ++crossing;
    const int k = eroded_cross_fast(p.a, fa, p.t, p.b, fb, p.q, r);
    if (k == 2) continue;
    ++decided;
    const PairState ex = pair_state(p.a, p.t, p.b, p.q, -1, r);
    ASSERT_TRUE(ex.touch) << "pair " << i;
    ASSERT_EQ(k == 1, ex.cross) << "pair " << i << " r " << r;
    (k == 1 ? deeper : shallower) += 1;
    // pair_state_at gives the same state.
    const PairState at = pair_state_at(p.a, fa, p.t, p.b, fb, p.q, false, -1, r);
    ASSERT_EQ(at.cross, ex.cross) << "pair " << i;
  }
  std::printf("crossing %d, decided %d (deeper %d, shallower %d)\n", crossing, decided, deeper, shallower);
  EXPECT_GT(crossing, kPairs / 4);
  EXPECT_GT(decided, crossing * 3 / 4) << "the filter decides most crossings";
  EXPECT_GT(deeper, decided / 10);
  EXPECT_GT(shallower, decided / 10);
}

TEST(ErodedFilter, PenetrationStartAlongALineAgreesWithTheExactLine) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int decided = 0, pen = 0, nopen = 0;
  for (int i = 0; i < kPairs; ++i) {
    const double r = std::pow(10.0, -7.0 + 4.0 * (0.5 + 0.5 * u(rng)));
    const Pair p = random_pair(rng, r * 4.0 * (0.5 + 0.5 * u(rng)), 1.5);
    const TriFilter fa = make_tri_filter(p.a[0], p.a[1], p.a[2]);
    const TriFilter fb = make_tri_filter(p.b[0], p.b[1], p.b[2]);
    // A move of the mover of a few r, in a random direction (a snap, a slide's leg).
    const glm::dvec3 d = f32(glm::dvec3(u(rng), u(rng), u(rng)) * (r * 8.0));
    const double s_min = i % 3 == 0 ? -1.0 : 0.0, s_max = 1.0;
    bool touch = false;
    double li = 0.0, ls = 0.0;
    if (!pair_line_fast(p.a, fa, p.t, d, s_min, s_max, p.b, fb, p.q, touch, li, ls, HUGE_VAL, HUGE_VAL,
                        LineMode::Penetration, i % 2 == 0, nullptr, r))
      continue;
    ++decided;
    const PairLine ex = pair_line(p.a, p.t, d, s_min, s_max, p.b, p.q, i % 2 == 0, true, kLinePen, r);
    ASSERT_EQ(touch, ex.pen) << "pair " << i << " r " << r;
    if (!touch) {
      ++nopen;
      continue;
    }
    ++pen;
    ASSERT_TRUE(ex.pen_s.has_exact);
    EXPECT_LE(Q(li), ex.pen_s.exact) << "pair " << i;
    EXPECT_GE(Q(ls), ex.pen_s.exact) << "pair " << i;
  }
  std::printf("decided %d (penetrating %d, not %d)\n", decided, pen, nopen);
  EXPECT_GT(decided, kPairs / 2);
  EXPECT_GT(pen, decided / 20);
  EXPECT_GT(nopen, decided / 20);
}

// Degenerate first: a corner poking exactly r through an axis-aligned face (and through a
// general one, by a representable depth) crosses at r = 0 but not deeper than r; a hair less
// than r, it does. Whatever the filter leaves undecided, pair_state_at answers exactly.
TEST(ErodedFilter, CornerPokingExactlyRIsNotDeeperThanR) {
  const double r = std::ldexp(1.0, -20);
  const glm::dvec3 a[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};  // z = 0, normal +z
  const glm::dvec3 b[3] = {{0.25, 0.25, -r}, {0.5, 0.25, 0.5}, {0.25, 0.5, 0.5}};
  const glm::dvec3 zero(0.0);
  const TriFilter fa = make_tri_filter(a[0], a[1], a[2]), fb = make_tri_filter(b[0], b[1], b[2]);
  ASSERT_TRUE(pair_state(a, zero, b, zero).cross);  // at r = 0
  EXPECT_NE(eroded_cross_fast(a, fa, zero, b, fb, zero, r), 1);
  EXPECT_FALSE(pair_state_at(a, fa, zero, b, fb, zero, false, -1, r).cross);
  EXPECT_FALSE(pair_state(a, zero, b, zero, -1, r).cross);
  const double less = r * (1.0 - std::ldexp(1.0, -10));
  EXPECT_TRUE(pair_state_at(a, fa, zero, b, fb, zero, false, -1, less).cross);
  EXPECT_TRUE(pair_state(a, zero, b, zero, -1, less).cross);
  // Along a line: moving B's corner down by s (d = -z, as the mover A going up), the crossing
  // deeper than r starts where the corner is r below A's plane: at s = 0 exactly.
  bool pen = false;
  double li = 0.0, ls = 0.0;
  const glm::dvec3 up(0, 0, r);  // A moving up by s r
  if (pair_line_fast(a, fa, zero, up, -1.0, 1.0, b, fb, zero, pen, li, ls, HUGE_VAL, HUGE_VAL, LineMode::Penetration,
                     false, nullptr, r)) {
    ASSERT_TRUE(pen);
    EXPECT_LE(li, 0.0);
    EXPECT_GE(ls, 0.0);
  }
  const PairLine ex = pair_line(a, zero, up, -1.0, 1.0, b, zero, false, true, kLinePen, r);
  ASSERT_TRUE(ex.pen);
  EXPECT_EQ(ex.pen_s.exact, Q(0));
}

// The exact sign of (ea x eb) . (p - r + t - q) on grid values (exact zeros common) and on
// general doubles, against CGAL's exact rationals.
TEST(ExactFilter, CrossDotSignAgreesWithExactArithmetic) {
  std::mt19937 rng(31);
  std::uniform_int_distribution<int> grid(-2, 2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int zeros = 0, decided = 0;
  for (int i = 0; i < 20000; ++i) {
    auto gv = [&] { return glm::dvec3(grid(rng), grid(rng), grid(rng)) * (1.0 / 64.0); };
    auto fv = [&] { return glm::dvec3(u(rng), u(rng), u(rng)); };
    const bool on_grid = i % 2 == 0;
    const glm::dvec3 ea = on_grid ? gv() : fv(), eb = on_grid ? gv() : fv();
    const glm::dvec3 p = on_grid ? gv() : fv(), r = on_grid ? gv() : fv();
    const glm::dvec3 t = on_grid ? gv() : 1e-3 * fv(), q = on_grid ? gv() : 1e-3 * fv();
    const int s = fops::exact_cross_dot_sign(ea, eb, p, r, t, q);
    if (s == 2) continue;
    ++decided;
    Q c[3] = {Q(ea.y) * Q(eb.z) - Q(ea.z) * Q(eb.y), Q(ea.z) * Q(eb.x) - Q(ea.x) * Q(eb.z),
              Q(ea.x) * Q(eb.y) - Q(ea.y) * Q(eb.x)};
    Q dot(0);
    for (int k = 0; k < 3; ++k) dot += c[k] * (Q(p[k]) - Q(r[k]) + Q(t[k]) - Q(q[k]));
    const int exact = CGAL::sign(dot);
    ASSERT_EQ(s, exact) << "case " << i;
    zeros += exact == 0;
  }
  EXPECT_GT(decided, 19000);
  EXPECT_GT(zeros, 500) << "grid values give exact zeros";
}

// Grid-snapped triangles in exact contact (edges meeting edges on a shared line, corners on
// faces, a prism's facets against a hole's): wherever the filter decides, it gives the exact
// state; with the exact edge gaps it decides most of them.
TEST(ExactFilter, GridContactsAgreeWithTheExactState) {
  std::mt19937 rng(37);
  std::uniform_int_distribution<int> grid(-4, 4);
  auto gv = [&] { return glm::dvec3(grid(rng), grid(rng), grid(rng)) * (1.0 / 128.0); };
  int decided = 0, touching = 0, n = 0;
  for (int i = 0; i < kPairs; ++i) {
    glm::dvec3 a[3] = {gv(), gv(), gv()}, b[3] = {gv(), gv(), gv()};
    // Share a vertex or an edge line half of the time (exact contacts).
    if (i % 2 == 0) b[0] = a[0];
    if (i % 4 == 0) b[1] = a[0] + 2.0 * (a[1] - a[0]);
    const glm::dvec3 t = gv(), q = t + (i % 3 == 0 ? glm::dvec3(0.0) : gv() * 0.25);
    if (glm::length(glm::cross(a[1] - a[0], a[2] - a[0])) == 0.0 ||
        glm::length(glm::cross(b[1] - b[0], b[2] - b[0])) == 0.0)
      continue;
    ++n;
    const TriFilter fa = make_tri_filter(a[0], a[1], a[2]), fb = make_tri_filter(b[0], b[1], b[2]);
    for (int skip : {-1, 1}) {
      PairState st;
      if (!pair_state_fast(a, fa, t, b, fb, q, true, st, skip)) continue;
      ++decided;
      const PairState ex = pair_state(a, t, b, q, skip);
      // (With skip >= 0 the filter may leave out the touch of a pair without evidence.)
      if (skip < 0)
        ASSERT_EQ(st.touch, ex.touch) << "pair " << i;
      else
        ASSERT_TRUE(!st.touch || ex.touch) << "pair " << i;
      touching += st.touch;
      ASSERT_EQ(st.cross, ex.cross) << "pair " << i;
      ASSERT_EQ(st.coplanar_overlap, ex.coplanar_overlap) << "pair " << i;
      ASSERT_EQ(st.mover_behind, ex.mover_behind) << "pair " << i;
      ASSERT_EQ(st.static_behind, ex.static_behind) << "pair " << i;
      ASSERT_EQ(st.mover_behind_in_face, ex.mover_behind_in_face) << "pair " << i;
      ASSERT_EQ(st.static_behind_in_face, ex.static_behind_in_face) << "pair " << i;
    }
  }
  std::printf("grid pairs %d, decided %d of %d, touching %d\n", n, decided, 2 * n, touching);
  EXPECT_GT(decided, n);  // more than half of the 2n queries
  EXPECT_GT(touching, decided / 10);
}

// samples_ok (a touched part, one shell each): a pair that cannot cross (a face gap exactly
// zero, planes not parallel) may be reported touching without its touch decided. Its evidence
// stays exact (crossing, coplanar overlap, inner-side touches of the open faces: the exact
// state's); its behind flags include every one of the exact state's (rule (4)'s samples: more
// is sound, fewer would not be), and a pair so reported holds no evidence. The zero-clearance
// facets of a grid prism in its hole (pairs of neighbouring facets meeting on a shared edge
// line, one behind the other's plane) are such pairs: the filter decides them without its
// nine edge axes.
TEST(ExactFilter, SamplesOkKeepsTheExactEvidence) {
  std::mt19937 rng(41);
  std::uniform_int_distribution<int> grid(-4, 4);
  auto gv = [&] { return glm::dvec3(grid(rng), grid(rng), grid(rng)) * (1.0 / 128.0); };
  int decided = 0, unasked = 0;
  for (int i = 0; i < kPairs; ++i) {
    glm::dvec3 a[3] = {gv(), gv(), gv()}, b[3] = {gv(), gv(), gv()};
    if (i % 2 == 0) b[0] = a[0];
    if (i % 4 == 0) b[1] = a[0] + 2.0 * (a[1] - a[0]);
    if (i % 8 == 1) b[1] = a[1], b[0] = a[0] + 3.0 * (a[1] - a[0]);  // edges on a shared line
    const glm::dvec3 t = gv(), q = t + (i % 3 == 0 ? glm::dvec3(0.0) : gv() * 0.25);
    if (glm::length(glm::cross(a[1] - a[0], a[2] - a[0])) == 0.0 ||
        glm::length(glm::cross(b[1] - b[0], b[2] - b[0])) == 0.0)
      continue;
    const TriFilter fa = make_tri_filter(a[0], a[1], a[2]), fb = make_tri_filter(b[0], b[1], b[2]);
    for (int skip : {0, 1}) {
      PairState st;
      if (!pair_state_fast(a, fa, t, b, fb, q, true, st, skip, true)) continue;
      ++decided;
      const PairState ex = pair_state(a, t, b, q, skip);
      ASSERT_EQ(st.cross, ex.cross) << "pair " << i;
      ASSERT_EQ(st.coplanar_overlap && st.same_orientation, ex.coplanar_overlap && ex.same_orientation) << "pair " << i;
      ASSERT_EQ(st.mover_behind_in_face, ex.mover_behind_in_face) << "pair " << i;
      ASSERT_EQ(st.static_behind_in_face, ex.static_behind_in_face) << "pair " << i;
      ASSERT_TRUE(st.mover_behind || !ex.mover_behind) << "pair " << i;
      ASSERT_TRUE(st.static_behind || !ex.static_behind) << "pair " << i;
      if (st.touch && !ex.touch) {
        ++unasked;
        ASSERT_FALSE(st.cross || st.coplanar_overlap || st.mover_behind_in_face || st.static_behind_in_face)
            << "pair " << i;
      }
    }
  }
  std::printf("decided %d, reported touching unasked %d\n", decided, unasked);
  EXPECT_GT(decided, 0);
}

// The prism-in-hole case itself: a square shaft's facet against the neighbouring facet of its
// zero-clearance hole (they meet on the shared corner line; the hole's facet lies behind the
// shaft facet's plane). With samples_ok the filter answers with the exact evidence (none) and
// the static triangle as a sample; without it, it decides the touch through the edge axes.
TEST(ExactFilter, NeighbourFacetsOfAZeroClearanceHoleAreSamples) {
  // Shaft facet in the plane x = 1 (outward +x), the hole's facet in z = 1 (its outward normal
  // -z, into the hole), meeting on the line x = 1, z = 1; both span y in [0, 1].
  const glm::dvec3 a[3] = {{1, 0, -1}, {1, 1, 1}, {1, 0, 1}};  // normal +x
  const glm::dvec3 b[3] = {{-1, 0, 1}, {1, 1, 1}, {1, 0, 1}};  // normal -z
  const TriFilter fa = make_tri_filter(a[0], a[1], a[2]), fb = make_tri_filter(b[0], b[1], b[2]);
  ASSERT_GT(fa.n.x, 0.0);
  ASSERT_LT(fb.n.z, 0.0);
  const glm::dvec3 t(0.0), q(0.0);
  const PairState ex = pair_state(a, t, b, q, 1);
  ASSERT_TRUE(ex.touch);
  ASSERT_FALSE(ex.cross);
  PairState with, without;
  ASSERT_TRUE(pair_state_fast(a, fa, t, b, fb, q, true, with, 1, true));
  ASSERT_TRUE(pair_state_fast(a, fa, t, b, fb, q, true, without, 1, false));
  for (const PairState* st : {&with, &without}) {
    EXPECT_TRUE(st->touch);
    EXPECT_FALSE(st->cross);
    EXPECT_EQ(st->static_behind, ex.static_behind);
    EXPECT_EQ(st->mover_behind, ex.mover_behind);
    EXPECT_FALSE(st->static_behind_in_face);
    EXPECT_FALSE(st->mover_behind_in_face);
  }
  EXPECT_TRUE(with.static_behind);
}

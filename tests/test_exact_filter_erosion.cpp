// The double filter with an erosion radius (the contact tolerance's per-pair definition: a
// pair penetrates only when no translation of max-norm r separates it) agrees with the exact
// path wherever it decides: eroded_cross_fast with pair_state(..., r).cross, and
// pair_line_fast(..., erosion r) in penetration mode with pair_line(..., r).pen, its enclosure
// holding the exact start pen_s. The pairs are float32 triangles in general orientations,
// crossing each other by depths around r (resting contacts of CAD data cross by their
// rounding): many cases on each side of r, and near it, where the filter must leave the
// decision to the exact path.
#include <gtest/gtest.h>

#include <random>

#include "geometry/exact_kernel.h"  // white box: the filter and the exact pair tests (CGAL headers)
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
  if (pair_line_fast(a, fa, zero, up, -1.0, 1.0, b, fb, zero, pen, li, ls, HUGE_VAL, HUGE_VAL,
                     LineMode::Penetration, false, nullptr, r)) {
    ASSERT_TRUE(pen);
    EXPECT_LE(li, 0.0);
    EXPECT_GE(ls, 0.0);
  }
  const PairLine ex = pair_line(a, zero, up, -1.0, 1.0, b, zero, false, true, kLinePen, r);
  ASSERT_TRUE(ex.pen);
  EXPECT_EQ(ex.pen_s.exact, Q(0));
}

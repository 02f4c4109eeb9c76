// Property tests: classify and time_of_impact agree with independent exact references on
// seeded random translations of random small convex meshes (boxes, tetrahedra, octahedra on a
// dyadic grid, so that coplanar faces, touching edges and vertex contacts are frequent).
//
// The references (tests/reference/reference.h, ReferenceConvexScene; no code shared with
// geometry/exact/): classify by CGAL Epeck constructions of the intersection polytope (they
// touch iff it is non-empty, the interiors overlap iff its points' centroid is strictly inside
// both); time of impact by the Minkowski difference's half-spaces in Gmpq.
// Seed: OFS_PROPERTY_SEED in the environment, printed on failure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>

#include "geometry/exact/exact.h"
#include "test_exact_meshes.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::test;

namespace {

double grid(std::mt19937& rng, int lo, int hi, double step) {
  return std::uniform_int_distribution<int>(lo, hi)(rng) * step;
}

Mesh random_shape(std::mt19937& rng) {
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  if (kind == 0) {
    glm::dvec3 lo(grid(rng, -4, 2, 0.25), grid(rng, -4, 2, 0.25), grid(rng, -4, 2, 0.25));
    glm::dvec3 sz(grid(rng, 1, 6, 0.25), grid(rng, 1, 6, 0.25), grid(rng, 1, 6, 0.25));
    return box_mesh(lo, lo + sz);
  }
  if (kind == 1) {
    for (;;) {
      glm::dvec3 p[4];
      for (auto& v : p) v = {grid(rng, -4, 4, 0.25), grid(rng, -4, 4, 0.25), grid(rng, -4, 4, 0.25)};
      const double vol = glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]);
      if (std::abs(vol) > 0.05) return tetra_mesh(p[0], p[1], p[2], p[3]);
    }
  }
  return octahedron_mesh({grid(rng, -3, 3, 0.25), grid(rng, -3, 3, 0.25), grid(rng, -3, 3, 0.25)},
                         grid(rng, 1, 4, 0.25));
}

// One or two random static shapes and a random mover, with the core's structures and the
// independent reference built on them (the rng is drawn in that order).
struct RandomScene {
  std::vector<Mesh> statics;
  Mesh mover;
  Scene s;
  std::unique_ptr<ExactStatic> st;
  std::unique_ptr<ExactMover> mv;
  std::unique_ptr<ReferenceConvexScene> ref;
  explicit RandomScene(std::mt19937& rng) {
    const int nstat = std::uniform_int_distribution<int>(1, 2)(rng);
    for (int i = 0; i < nstat; ++i) statics.push_back(random_shape(rng));
    mover = random_shape(rng);
    std::vector<Part> parts;
    for (int i = 0; i < nstat; ++i) parts.push_back(make_part("s" + std::to_string(i), statics[i]));
    parts.push_back(make_part("m", mover));
    s = make_scene(parts);
    st = std::make_unique<ExactStatic>(s, all_but(s, s.parts.size() - 1));
    mv = std::make_unique<ExactMover>(s.parts.back());
    ref = std::make_unique<ReferenceConvexScene>(mover, statics);
  }
  RandomScene(const RandomScene&) = delete;
  RandomScene& operator=(const RandomScene&) = delete;
};

// The seed: OFS_PROPERTY_SEED from the environment, else `fallback`.
unsigned property_seed(unsigned fallback) {
  if (const char* env = std::getenv("OFS_PROPERTY_SEED")) return static_cast<unsigned>(std::strtoul(env, nullptr, 10));
  return fallback;
}

}  // namespace

TEST(ExactProperty, RandomConvexMeshesAgreeWithEpeckReference) {
  const unsigned seed = property_seed(20240601u);
  std::mt19937 rng(seed);
  std::map<Relation, int> counts;
  int trials = 0;
  for (int scene_i = 0; scene_i < 1000 && !HasFailure(); ++scene_i) {
    const RandomScene rs(rng);
    const Scene& s = rs.s;
    const ExactStatic& st = *rs.st;
    const ExactMover& mv = *rs.mv;
    const ReferenceConvexScene& ref = *rs.ref;
    for (int k = 0; k < 9; ++k) {
      // Near contact: t on the 1/8 grid within the range where the bounding boxes overlap.
      const Bounds sb = s.bounds();
      const Bounds mb = s.part_bounds(s.parts.size() - 1);
      glm::dvec3 t;
      for (int c = 0; c < 3; ++c) {
        const int lo = static_cast<int>(std::floor((sb.min[c] - mb.max[c]) * 8));
        const int hi = static_cast<int>(std::ceil((sb.max[c] - mb.min[c]) * 8));
        t[c] = grid(rng, lo, hi, 0.125);
        if (k % 2) t[c] = std::round(t[c] * 4) / 4;  // the shapes' own grid: more exact contacts
      }
      const int jitter = std::uniform_int_distribution<int>(0, 7)(rng);
      if (jitter == 0) t.x += std::ldexp(1.0, -40);
      if (jitter == 1) t.y -= std::ldexp(1.0, -40);
      if (jitter == 2) t.z += 1e-12;
      const Relation want = ref.classify(t);
      const Relation got = classify(mv, t, st);
      ++trials;
      ++counts[want];
      ASSERT_EQ(got, want) << "seed " << seed << " scene " << scene_i << " trial " << k << " t=(" << t.x << ", " << t.y
                           << ", " << t.z << ") want " << to_string(want) << " got " << to_string(got);
    }
  }
  EXPECT_GE(trials, 2000);
  std::printf("property: %d trials, separate %d, contact %d, penetrating %d (seed %u)\n", trials,
              counts[Relation::Separate], counts[Relation::Contact], counts[Relation::Penetrating], seed);
  EXPECT_GE(counts[Relation::Contact], 300) << "seed " << seed;
  EXPECT_GE(counts[Relation::Penetrating], 500) << "seed " << seed;
}

// time_of_impact, both modes, against the Minkowski-difference reference: from a start that
// does not penetrate, the hit flag and s (rounded to nearest, as reported) agree exactly, and
// the stored pose never penetrates. Directions on the grid, sometimes non-dyadic (0.1 steps).
TEST(ExactProperty, TimeOfImpactAgreesWithMinkowskiReference) {
  const unsigned seed = property_seed(20240602u);
  std::mt19937 rng(seed);
  std::map<int, int> counts;  // 0 miss, 1 hit (FirstTouch); 2 miss, 3 hit (FirstPenetration)
  int queries = 0, touch_ties = 0, from_contact = 0;
  for (int scene_i = 0; scene_i < 400 && !HasFailure(); ++scene_i) {
    const RandomScene rs(rng);
    const Scene& s = rs.s;
    const ExactStatic& st = *rs.st;
    const ExactMover& mv = *rs.mv;
    const ReferenceConvexScene& ref = *rs.ref;
    const Bounds sb = s.bounds();
    const Bounds mb = s.part_bounds(s.parts.size() - 1);
    for (int k = 0; k < 4; ++k) {
      glm::dvec3 t, d;
      for (int c = 0; c < 3; ++c) {
        const int lo = static_cast<int>(std::floor((sb.min[c] - mb.max[c]) * 8));
        const int hi = static_cast<int>(std::ceil((sb.max[c] - mb.min[c]) * 8));
        t[c] = grid(rng, lo, hi, 0.125);
        if (k % 2) t[c] = std::round(t[c] * 4) / 4;
        // Toward the statics' centre (so that most queries meet something), perturbed.
        const double toward = 0.5 * (sb.min[c] + sb.max[c]) - (0.5 * (mb.min[c] + mb.max[c]) + t[c]);
        d[c] = std::round(toward * 2) / 4 + grid(rng, -2, 2, 0.25);
      }
      if (k == 3) d.x += 0.1, d.z -= 0.3;  // not dyadic: contacts at inexact s
      if (k == 2) d = {0, -1, 0};          // straight down: resting contacts, coplanar arrivals
      if (d == glm::dvec3(0.0)) d = {0.25, -0.5, 0};
      const glm::dvec3 t0 = t - 0.75 * d;  // t, often near contact, halfway along [0, 1.5]
      if (ref.classify(t0) == Relation::Penetrating) continue;
      for (ImpactUntil until : {ImpactUntil::FirstTouch, ImpactUntil::FirstPenetration}) {
        const bool pen = until == ImpactUntil::FirstPenetration;
        const ReferenceImpact want = ref.time_of_impact(t0, d, 0.0, 1.5, until);
        const Impact got = time_of_impact(mv, t0, d, 0.0, 1.5, st, until);
        ++queries;
        ++counts[2 * pen + want.hit];
        const std::string where = "seed " + std::to_string(seed) + " scene " + std::to_string(scene_i) + " trial " +
                                  std::to_string(k) + (pen ? " FirstPenetration" : " FirstTouch");
        ASSERT_EQ(got.hit, want.hit) << where;
        if (!want.hit) continue;
        ASSERT_EQ(got.s, want.s) << where;
        ASSERT_NE(got.relation, Relation::Penetrating) << where;
        ASSERT_NE(classify(mv, got.translation, st), Relation::Penetrating) << where;
        if (!pen && got.s == 0.0) ++touch_ties;
        // The drag's pattern: from the exact contact pose just found, slide on along another
        // direction (often along the contact: the resting pairs must be told from crossings).
        if (pen || got.relation != Relation::Contact) continue;
        glm::dvec3 d2(grid(rng, -4, 4, 0.25), grid(rng, -1, 1, 0.25), grid(rng, -4, 4, 0.25));
        if (d2 == glm::dvec3(0.0)) d2 = {0.25, 0, 0};
        for (ImpactUntil until2 : {ImpactUntil::FirstTouch, ImpactUntil::FirstPenetration}) {
          const ReferenceImpact want2 = ref.time_of_impact(got.translation, d2, 0.0, 1.5, until2);
          const Impact got2 = time_of_impact(mv, got.translation, d2, 0.0, 1.5, st, until2);
          ++queries;
          ++from_contact;
          ASSERT_EQ(got2.hit, want2.hit) << where << " then along d2, mode " << int(until2);
          if (!want2.hit) continue;
          ASSERT_EQ(got2.s, want2.s) << where << " then along d2, mode " << int(until2);
          ASSERT_NE(got2.relation, Relation::Penetrating) << where << " then along d2";
        }
      }
    }
  }
  std::printf(
      "toi property: %d queries; FirstTouch %d hit %d miss, FirstPenetration %d hit %d miss; "
      "%d start in contact; %d from a contact pose (seed %u)\n",
      queries, counts[1], counts[0], counts[3], counts[2], touch_ties, from_contact, seed);
  EXPECT_GE(queries, 2000) << "seed " << seed;
  EXPECT_GE(counts[3], 500) << "seed " << seed;
  EXPECT_GE(counts[1], 500) << "seed " << seed;
}

// The cheap pair certificates of time of impact and classify (ExactStatic::set_pair_certificates:
// a triangle's plane with the other leaf beyond it or within the allowance of it, flat-node
// slabs, classify's clear pairs) never change an answer: on float32 data in general
// orientations (turned fits resting on a tilted face, a ball on a bumpy terrain, a stored press
// fit) and on exact grid data, every classify and time of impact agrees bit for bit with the
// same query without them. Also the near-face query and the work counters the drag reports.
#include <gtest/gtest.h>

#include <random>

#include "geometry/builtin/curved.h"
#include "geometry/builtin/scenes.h"
#include "geometry/builtin/turned.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"
#include "geometry/sanitizer.h"
#include "geometry/tolerance.h"

using namespace ofs;

namespace {

struct Queries {
  Scene scene;
  std::size_t part = 0;
  std::unique_ptr<ExactMover> mover;
  std::unique_ptr<ExactStatic> with, without;  // certificates on / off
};

Queries setup(Scene s, const std::string& part, std::optional<double> eps = std::nullopt) {
  Queries u;
  u.scene = std::move(s);
  u.part = u.scene.part_index(part);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < u.scene.parts.size(); ++i)
    if (i != u.part) others.push_back(i);
  u.mover = std::make_unique<ExactMover>(u.scene.parts[u.part]);
  u.with = std::make_unique<ExactStatic>(u.scene, others);
  u.without = std::make_unique<ExactStatic>(u.scene, others);
  u.without->set_pair_certificates(false);
  const double e = eps ? *eps : default_tolerance(u.scene);
  for (ExactStatic* st : {u.with.get(), u.without.get()}) {
    st->set_tolerance(e);
    allow_stored_interference(*u.mover, u.scene.parts[u.part].translation, *st, e);
  }
  return u;
}

void expect_same(const Impact& a, const Impact& b, const std::string& what) {
  ASSERT_EQ(a.hit, b.hit) << what;
  if (!a.hit) return;
  EXPECT_EQ(a.s, b.s) << what;
  EXPECT_EQ(a.translation, b.translation) << what;
  EXPECT_EQ(a.relation, b.relation) << what;
  EXPECT_EQ(a.static_face, b.static_face) << what;
  EXPECT_EQ(a.mover_face, b.mover_face) << what;
  EXPECT_EQ(a.normal, b.normal) << what;
}

// Random poses around the part's rest (and around where it first touches going down `down`),
// random directions and lengths: classify and both time-of-impact modes agree.
void compare(Queries& u, const glm::dvec3& down, double size, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const glm::dvec3 rest = u.scene.parts[u.part].translation;
  std::vector<glm::dvec3> bases{rest};
  const Impact land = time_of_impact(*u.mover, rest, down, 0.0, 10.0 * size, *u.without, ImpactUntil::FirstPenetration);
  if (land.hit) bases.push_back(land.translation);
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    const glm::dvec3 base = bases[k % bases.size()];
    // Offsets from ulps to a tenth of the part: resting, grazing and crossing poses.
    const double mag = size * std::pow(10.0, -1.0 - 7.0 * (0.5 + 0.5 * uni(rng)));
    const glm::dvec3 t = base + mag * glm::dvec3(uni(rng), uni(rng), uni(rng));
    const std::string what = "pose " + std::to_string(k);
    ASSERT_EQ(classify(*u.mover, t, *u.with), classify(*u.mover, t, *u.without)) << what;
    glm::dvec3 d(uni(rng), uni(rng), uni(rng));
    if (k % 4 == 0) d = down + 0.1 * d;                                    // into the support
    if (k % 4 == 1) d -= glm::dot(d, down) * down / glm::dot(down, down);  // along it
    d *= size * (k % 3 == 0 ? 1e-6 : 0.3);                                 // a nudge, or a long sweep
    if (classify(*u.mover, t, *u.without) == Relation::Penetrating) continue;
    for (ImpactUntil until : {ImpactUntil::FirstTouch, ImpactUntil::FirstPenetration}) {
      const Impact a = time_of_impact(*u.mover, t, d, 0.0, 1.0, *u.with, until);
      const Impact b = time_of_impact(*u.mover, t, d, 0.0, 1.0, *u.without, until);
      expect_same(a, b, what + (until == ImpactUntil::FirstTouch ? " touch" : " penetration"));
      hits += a.hit;
    }
  }
  EXPECT_GT(hits, n / 4) << "the poses should meet the scene often";
}

const int kPoses = kAddressSanitizer ? 40 : 160;

}  // namespace

TEST(PairCertificates, TurnedPinOnATiltedFloat32FaceAgreesWithoutThem) {
  TurnedFitInfo info;
  for (double turn : {20.0, 37.0}) {
    TurnedFitParams p;
    p.turn_deg = turn;
    Queries u = setup(make_turned_fit(p, &info), "pin");
    compare(u, -info.axis, 0.03, kPoses, 7u + static_cast<unsigned>(turn));
  }
}

TEST(PairCertificates, StoredPressFitAgreesWithoutThem) {
  // turned-pin-stored: the pin seated 0.4% oversize (the allowance is its depth + eps).
  Queries u = setup(make_builtin_scene("turned-pin-stored"), "pin");
  compare(u, glm::dvec3(0, -1, 0), 0.03, kPoses, 11u);
}

TEST(PairCertificates, BallOnABumpyTerrainAgreesWithoutThem) {
  Queries u = setup(make_terrain_scene(32, "ball", 800), "mover");
  compare(u, glm::dvec3(0, -1, 0), 0.2, kPoses, 13u);
}

// A fine ball (20k triangles) over a coarse terrain (facets of 12 cm, the ball's of ~5 mm): the
// static leaves' planes against whole mover nodes (leaf_planes_apart) drop most node pairs.
TEST(PairCertificates, FineBallOverLargeFacetsAgreesWithoutThem) {
  Queries u = setup(make_terrain_scene(16, "ball", 20000), "mover");
  compare(u, glm::dvec3(0, -1, 0), 0.2, kPoses / 2, 29u);
}

namespace {

// The 20k-triangle ball landed on the coarse terrain (straight down from where it hovers).
glm::dvec3 landed_fine_ball(Queries& u) {
  const glm::dvec3 rest = u.scene.parts[u.part].translation;
  const Impact land = time_of_impact(*u.mover, rest, {0, -1, 0}, 0.0, 0.1, *u.without, ImpactUntil::FirstPenetration);
  EXPECT_TRUE(land.hit);
  return land.translation;
}

// One time of impact (FirstPenetration, s in [0, 1]) with and without the certificates, each
// with the work it counted.
struct Both {
  Impact with, without;
  ExactStats w, wo;
};
Both both_ways(Queries& u, const glm::dvec3& t, const glm::dvec3& d) {
  Both r;
  ExactStats a = exact_stats();
  r.with = time_of_impact(*u.mover, t, d, 0.0, 1.0, *u.with, ImpactUntil::FirstPenetration);
  r.w = exact_stats() - a;
  a = exact_stats();
  r.without = time_of_impact(*u.mover, t, d, 0.0, 1.0, *u.without, ImpactUntil::FirstPenetration);
  r.wo = exact_stats() - a;
  return r;
}

}  // namespace

// The same ball landed on the terrain and slid 10 cm along it (the approach leg of a drag):
// the same impact, with under half the node pairs and a quarter of the triangle pairs (without
// the leaf planes: all the node pairs and 60% of the triangle pairs).
TEST(PairCertificates, LeafPlanesDropMostNodePairsOfAFineBallSlidingOnLargeFacets) {
  Queries u = setup(make_terrain_scene(16, "ball", 20000), "mover");
  const glm::dvec3 landed = landed_fine_ball(u);
  ASSERT_EQ(classify(*u.mover, landed, *u.without), Relation::Contact);
  const Both r = both_ways(u, landed, {0.1, 0.0, 0.0});
  expect_same(r.with, r.without, "slide");
  EXPECT_TRUE(r.with.hit) << "the terrain rises within 10 cm";
  EXPECT_LT(r.w.nodes, r.wo.nodes / 2) << r.w.nodes << " of " << r.wo.nodes;
  EXPECT_LT(r.w.pairs, r.wo.pairs / 4) << r.w.pairs << " of " << r.wo.pairs;
}

// The same ball pressed on along a long oblique line into the terrain (1.9 m: a deepening along
// the mouse ray): the node pairs are queued at the first s where they can touch a facet, so the
// search reaches the first contact first: the same impact, with under a tenth of the node
// pairs of the search without certificates (856 of 9,759; queued at their boxes' entry, 1,030).
TEST(PairCertificates, NodePairsQueuedAtTheirFirstTouchReachTheFirstContactFirst) {
  Queries u = setup(make_terrain_scene(16, "ball", 20000), "mover");
  const Both r = both_ways(u, landed_fine_ball(u), {1.0, -1.5, 0.5});
  expect_same(r.with, r.without, "press");
  EXPECT_TRUE(r.with.hit);
  EXPECT_LT(r.with.s, 1e-3) << "it rests on the terrain";
  EXPECT_LT(r.w.nodes, r.wo.nodes / 10) << r.w.nodes << " of " << r.wo.nodes;
}

TEST(PairCertificates, ExactGridDataAtZeroToleranceAgreesWithoutThem) {
  Queries u = setup(make_builtin_scene("bolt-plate"), "bolt", 0.0);
  compare(u, glm::dvec3(0, -1, 0), 0.02, kPoses, 17u);
}

TEST(PairCertificates, TurnedAssemblyPinAmongItsNeighboursAgreesWithoutThem) {
  // Several parts (blocks, pins, the floor): the node culls of parts touched and not.
  TurnedFitInfo info;
  make_turned_assembly(7, {0.3, 0.2, 0.9}, 20.0, &info);
  Queries u = setup(make_builtin_scene("turned-assembly"), "pin-2");
  compare(u, info.rotation * glm::dvec3(0, -1, 0), 0.03, kPoses, 19u);
}

// A pin resting on a tilted float32 face: a classify of that pose visits far fewer triangle
// pairs with the certificates (the node pairs that cannot touch, by a flat node's slab, and
// the flat node pairs facing each other within the allowance once the part is touched) than
// without, and gives the same answer.
TEST(PairCertificates, NodeCullsDropMostPairsOfAPinRestingOnATiltedFace) {
  TurnedFitInfo info;
  make_turned_assembly(7, {0.3, 0.2, 0.9}, 20.0, &info);
  Queries u = setup(make_builtin_scene("turned-assembly"), "pin-2");
  const glm::dvec3 down = info.rotation * glm::dvec3(0, -1, 0);
  const glm::dvec3 rest = u.scene.parts[u.part].translation;
  // Lifted off, then down onto block 2's top (it stands on it as built).
  const Impact land =
      time_of_impact(*u.mover, rest - 0.002 * down, down, 0.0, 0.01, *u.without, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(land.hit);
  u = setup(make_builtin_scene("turned-assembly"), "pin-2");  // fresh memos
  ExactStats a = exact_stats();
  const Relation with = classify(*u.mover, land.translation, *u.with);
  const std::uint64_t pairs_with = (exact_stats() - a).pairs;
  a = exact_stats();
  const Relation without = classify(*u.mover, land.translation, *u.without);
  const std::uint64_t pairs_without = (exact_stats() - a).pairs;
  EXPECT_EQ(with, Relation::Contact);
  EXPECT_EQ(without, Relation::Contact);
  EXPECT_LT(pairs_with, pairs_without / 2) << pairs_with << " of " << pairs_without;
}

TEST(FacesNear, ReturnsEveryFaceWhoseBoxMeetsTheQuery) {
  const Scene s = make_builtin_scene("turned-assembly");
  std::vector<std::size_t> all;
  for (std::size_t i = 1; i < s.parts.size(); ++i) all.push_back(i);  // all but the floor
  const ExactStatic st(s, all);
  const glm::dvec3 lo(0.08, 0.05, -0.02), hi(0.12, 0.07, 0.01);
  std::vector<std::uint32_t> got = st.faces_near(lo, hi);
  std::sort(got.begin(), got.end());
  ASSERT_FALSE(got.empty());
  std::size_t expected = 0;
  for (std::size_t pi : all) {
    const Part& p = s.parts[pi];
    for (std::size_t k = 0; k < p.triangle_count(); ++k) {
      Bounds b;
      for (int c = 0; c < 3; ++c) b.add(p.world_vertex(p.mesh.triangles[k][c]));
      const bool meets = b.min.x <= hi.x && lo.x <= b.max.x && b.min.y <= hi.y && lo.y <= b.max.y && b.min.z <= hi.z &&
                         lo.z <= b.max.z;
      const std::uint32_t f = p.first_face + static_cast<std::uint32_t>(k);
      if (meets) {
        ++expected;
        EXPECT_TRUE(std::binary_search(got.begin(), got.end(), f)) << "face " << f << " missing";
      }
    }
  }
  // Only boxes padded by rounding are added: nothing far away.
  EXPECT_LE(got.size(), expected + expected / 10 + 4);
  for (std::uint32_t f : got) EXPECT_NE(s.face(f).part, 0u) << "the floor is not in the set";
}

TEST(ExactStats, CountQueriesAndPairs) {
  Queries u = setup(make_builtin_scene("bolt-plate"), "bolt", 0.0);
  const ExactStats a = exact_stats();
  classify(*u.mover, glm::dvec3(0.0), *u.without);
  EXPECT_EQ((exact_stats() - a).classify, 1u);
  classify(*u.mover, glm::dvec3(0.0), *u.without);  // the same pose again: the memo answers
  EXPECT_EQ((exact_stats() - a).classify, 1u);
  time_of_impact(*u.mover, glm::dvec3(0.0), {0, -1, 0}, 0.0, 0.01, *u.without);
  const ExactStats d = exact_stats() - a;
  EXPECT_EQ(d.toi, 1u);
  EXPECT_GT(d.pairs, 0u);
  EXPECT_LE(d.slow_pairs, d.pairs);
}

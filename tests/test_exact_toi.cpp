// Directional time of impact, pop, back-out and closest points: exact gaps along -y and
// oblique directions, the paper's Figure 5 step, an edge-edge first contact, the pose after a
// snap classifies Contact, and bad arguments throw.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"
#include "geometry/mesh_builders.h"
#include "test_exact_meshes.h"

using namespace ofs;
using namespace ofs::test;

namespace {

struct World {
  Scene scene;
  std::unique_ptr<ExactStatic> st;
  std::unique_ptr<ExactMover> mv;
};

// Last mesh moves, the others are static.
World world(std::vector<Mesh> statics, Mesh mover) {
  std::vector<Part> parts;
  for (std::size_t i = 0; i < statics.size(); ++i) parts.push_back(make_part("s" + std::to_string(i), statics[i]));
  parts.push_back(make_part("m", mover));
  World w;
  w.scene = make_scene(parts);
  w.st = std::make_unique<ExactStatic>(w.scene, all_but(w.scene, w.scene.parts.size() - 1));
  w.mv = std::make_unique<ExactMover>(w.scene.parts.back());
  return w;
}

const Mesh kFloor = box_mesh({-3, -1, -3}, {3, 0, 3});

}  // namespace

TEST(ExactToi, DropAlongMinusYGivesTheGap) {
  World w = world({kFloor}, box_mesh({0, 0.25, 0}, {1, 1.25, 1}));
  const Impact imp = time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 10.0, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.s, 0.25);
  EXPECT_EQ(imp.translation, glm::dvec3(0, -0.25, 0));
  EXPECT_EQ(imp.relation, Relation::Contact);
  EXPECT_EQ(classify(*w.mv, imp.translation, *w.st), Relation::Contact);
  EXPECT_EQ(imp.kind, FeatureKind::FaceFace);
  EXPECT_EQ(imp.normal, glm::dvec3(0, 1, 0));
  // Face 6/7 of the floor box is its top.
  EXPECT_TRUE(imp.static_face == 6 || imp.static_face == 7) << imp.static_face;
  EXPECT_NEAR(imp.point.y, 0.0, 1e-15);
  // Non-dyadic: the cube's bottom at 0.3 over a floor top at 0.1.
  World w2 = world({box_mesh({-3, -1, -3}, {3, 0.1, 3})}, box_mesh({0.1, 0.3, 0.7}, {1.1, 1.3, 1.7}));
  const Impact i2 = time_of_impact(*w2.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 10.0, *w2.st);
  ASSERT_TRUE(i2.hit);
  EXPECT_NEAR(i2.s, 0.2, 1e-16);
  EXPECT_NE(i2.relation, Relation::Penetrating);
  EXPECT_EQ(classify(*w2.mv, i2.translation, *w2.st), i2.relation);
  // The exact gap 0.3 - 0.1 is representable here, so the stored pose is exactly in contact.
  EXPECT_EQ(i2.relation, Relation::Contact);
  // Nothing below within range: no hit.
  EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 0.2, *w.st).hit);
  EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {0, 1, 0}, 0.0, 10.0, *w.st).hit);
}

TEST(ExactToi, ObliqueDirectionGivesGapOverDy) {
  World w = world({kFloor}, box_mesh({0, 0.25, 0}, {1, 1.25, 1}));
  const glm::dvec3 d(0.3, -0.7, 0.2);
  const Impact imp = time_of_impact(*w.mv, {0, 0, 0}, d, 0.0, 10.0, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_NEAR(imp.s, 0.25 / 0.7, 1e-16);
  EXPECT_EQ(imp.translation.y, -0.25);
  EXPECT_EQ(imp.relation, Relation::Contact);
  EXPECT_EQ(classify(*w.mv, imp.translation, *w.st), Relation::Contact);
  // Unnormalised d: same pose, s scales.
  const Impact i2 = time_of_impact(*w.mv, {0, 0, 0}, 4.0 * d, 0.0, 10.0, *w.st);
  EXPECT_NEAR(i2.s, 0.25 / 2.8, 1e-16);
  EXPECT_EQ(i2.translation.y, -0.25);
}

TEST(ExactToi, Figure5StepReportsTheVerticalFace) {
  const Mesh step = box_mesh({2, 0, -3}, {4, 0.5, 3});  // sits on the floor
  World w = world({kFloor, step}, box_mesh({0, 0, 0}, {1, 1, 1}));
  const std::uint32_t step_first = w.scene.parts[1].first_face;
  // -x face of a box is triangles 8, 9.
  auto is_step_vertical = [&](std::uint32_t f) { return f == step_first + 8 || f == step_first + 9; };
  // Resting on the floor, sliding +x: first penetration where the cube meets the step's face.
  const Impact pen = time_of_impact(*w.mv, {0, 0, 0}, {1, 0, 0}, 0.0, 5.0, *w.st, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(pen.hit);
  EXPECT_EQ(pen.s, 1.0);
  EXPECT_EQ(pen.translation, glm::dvec3(1, 0, 0));
  EXPECT_TRUE(is_step_vertical(pen.static_face)) << pen.static_face;
  EXPECT_EQ(pen.relation, Relation::Contact);
  // First touch while resting is the floor itself, at s = 0.
  const Impact touch0 = time_of_impact(*w.mv, {0, 0, 0}, {1, 0, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(touch0.hit);
  EXPECT_EQ(touch0.s, 0.0);
  // Lifted a little: the first touch is the step's vertical face, face to face.
  const Impact touch = time_of_impact(*w.mv, {0, 0.125, 0}, {1, 0, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(touch.hit);
  EXPECT_EQ(touch.s, 1.0);
  EXPECT_TRUE(is_step_vertical(touch.static_face)) << touch.static_face;
  EXPECT_EQ(touch.kind, FeatureKind::FaceFace);
  EXPECT_EQ(touch.normal, glm::dvec3(-1, 0, 0));
  EXPECT_EQ(classify(*w.mv, touch.translation, *w.st), Relation::Contact);
}

TEST(ExactToi, EdgeEdgeFirstContact) {
  // Static tetrahedron with its top edge along x at y = 0; the mover's bottom edge along z.
  const Mesh lower = tetra_mesh({-1, 0, 0}, {1, 0, 0}, {0, -1, -1}, {0, -1, 1});
  const Mesh upper = tetra_mesh({0, 1, -1}, {0, 1, 1}, {-1, 2, 0}, {1, 2, 0});
  World w = world({lower}, upper);
  const Impact imp = time_of_impact(*w.mv, {0.25, 0, 0.125}, {0, -1, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.s, 1.0);
  EXPECT_EQ(imp.kind, FeatureKind::EdgeEdge);
  EXPECT_NEAR(imp.point.x, 0.25, 1e-12);
  EXPECT_NEAR(imp.point.y, 0.0, 1e-12);
  EXPECT_NEAR(imp.point.z, 0.0, 1e-12);
  EXPECT_EQ(imp.relation, Relation::Contact);
  EXPECT_EQ(classify(*w.mv, imp.translation, *w.st), Relation::Contact);
  // Along an oblique, non-dyadic direction the stored pose never penetrates.
  const glm::dvec3 d(0.1, -0.9, 0.3);
  const Impact i2 = time_of_impact(*w.mv, {0.25, 0, 0.125}, d, 0.0, 5.0, *w.st);
  ASSERT_TRUE(i2.hit);
  EXPECT_NE(classify(*w.mv, i2.translation, *w.st), Relation::Penetrating);
  EXPECT_EQ(classify(*w.mv, i2.translation, *w.st), i2.relation);
  EXPECT_NEAR(i2.s, 1.0 / 0.9, 1e-12);
}

TEST(ExactToi, VertexFaceFeatures) {
  World w = world({kFloor}, octahedron_mesh({0, 2, 0}, 1));
  const Impact imp = time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.s, 1.0);
  EXPECT_EQ(imp.kind, FeatureKind::MoverVertexStaticFace);
  EXPECT_NEAR(glm::length(imp.point - glm::dvec3(0, 0, 0)), 0.0, 1e-12);
  // The reverse: a static tip under a falling box's face.
  World w2 = world({octahedron_mesh({0, 0, 0}, 1)}, box_mesh({-2, 2, -2}, {2, 3, 2}));
  const Impact i2 = time_of_impact(*w2.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 5.0, *w2.st);
  ASSERT_TRUE(i2.hit);
  EXPECT_EQ(i2.s, 1.0);
  EXPECT_EQ(i2.kind, FeatureKind::StaticVertexMoverFace);
}

TEST(ExactToi, PopLandsOnTheForemostSurface) {
  const Mesh shelf = box_mesh({-1, 2, -1}, {2, 2.125, 2});
  World w = world({kFloor, shelf}, box_mesh({0, 0, 0}, {1, 1, 1}));
  // Sunk into the floor; popping toward a viewer above lands on the shelf's top.
  const auto pop = pop_toward(*w.mv, {0, -0.5, 0}, {0, 1, 0}, *w.st);
  ASSERT_TRUE(pop.has_value());
  EXPECT_EQ(pop->translation, glm::dvec3(0, 2.125, 0));
  EXPECT_EQ(pop->relation, Relation::Contact);
  EXPECT_EQ(pop->s, 2.625);
  // Backing out: the smallest move up that stops penetrating the floor.
  const auto back = back_out(*w.mv, {0, -0.5, 0}, {0, 1, 0}, *w.st);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->translation, glm::dvec3(0, 0, 0));
  EXPECT_EQ(back->relation, Relation::Contact);
  EXPECT_EQ(back->s, 0.5);
  // Not penetrating: back_out does not move.
  const auto still = back_out(*w.mv, {0, 0.5, 0}, {0, 1, 0}, *w.st);
  ASSERT_TRUE(still.has_value());
  EXPECT_EQ(still->s, 0.0);
  // A small box inside a big closed box backs out through the far wall.
  World w3 = world({box_mesh({-5, -5, -5}, {5, 5, 5})}, box_mesh({-1, -1, -1}, {1, 1, 1}));
  const auto out3 = back_out(*w3.mv, {0, 0, 0}, {1, 0, 0}, *w3.st);
  ASSERT_TRUE(out3.has_value());
  EXPECT_EQ(out3->translation, glm::dvec3(6, 0, 0));
  EXPECT_EQ(out3->relation, Relation::Contact);
}

TEST(ExactToi, ClosestPoints) {
  World w = world({kFloor}, box_mesh({0, 0.25, 0}, {1, 1.25, 1}));
  const ClosestPoints cp = closest_points(*w.mv, {0, 0, 0}, *w.st);
  EXPECT_NEAR(cp.distance, 0.25, 1e-15);
  EXPECT_NEAR(cp.on_mover.y, 0.25, 1e-15);
  EXPECT_NEAR(cp.on_static.y, 0.0, 1e-15);
  EXPECT_EQ(closest_points(*w.mv, {0, -0.25, 0}, *w.st).distance, 0.0);
  EXPECT_EQ(closest_points(*w.mv, {0, -0.5, 0}, *w.st).distance, 0.0);
  const ClosestPoints one = closest_points(*w.mv, {0, 0, 0}, *w.st, 6u);
  EXPECT_NEAR(one.distance, 0.25, 1e-15);
  EXPECT_EQ(one.static_face, 6u);
  EXPECT_THROW(closest_points(*w.mv, {0, 0, 0}, *w.st, 999u), Error);
}

TEST(ExactToi, BadArgumentsThrow) {
  World w = world({kFloor}, box_mesh({0, 0.25, 0}, {1, 1.25, 1}));
  EXPECT_THROW(time_of_impact(*w.mv, {0, 0, 0}, {0, 0, 0}, 0.0, 1.0, *w.st), Error);
  EXPECT_THROW(time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 2.0, 1.0, *w.st), Error);
  EXPECT_THROW(time_of_impact(*w.mv, {0, NAN, 0}, {0, -1, 0}, 0.0, 1.0, *w.st), Error);
  EXPECT_THROW(pop_toward(*w.mv, {0, 0, 0}, {0, 0, 0}, *w.st), Error);
  EXPECT_THROW(back_out(*w.mv, {0, 0, 0}, {0, 0, 0}, *w.st), Error);
  // Infinite interval is fine: clamped to the scene.
  const Impact imp = time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, -INFINITY, INFINITY, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.s, 0.25);
}

TEST(ExactToi, SnapThenClassifyIsNeverPenetrating) {
  // Many oblique non-dyadic drops of an octahedron and a box onto a floor and a wedge.
  // Floor top and the octahedron's tip are dyadic, so a landing on the floor can be stored
  // exactly (Contact); landings on the wedge's sloped faces may only be storable as Separate.
  World w = world({box_mesh({-3, -1, -3}, {3, 0.125, 3}),
                   tetra_mesh({0.5, 0.125, 0.5}, {1.7, 0.125, 0.3}, {0.9, 0.125, 1.9}, {1.0, 0.9, 1.0})},
                  octahedron_mesh({0.7, 2.25, 0.9}, 0.5));
  int contacts = 0, on_floor = 0;
  for (int k = 0; k < 60; ++k) {
    const glm::dvec3 t0(0.013 * k - 0.4, 0.0, 0.007 * k - 0.2);
    const glm::dvec3 d(0.01 * (k % 7) - 0.03, -1.0, 0.011 * (k % 5) - 0.02);
    const Impact imp = time_of_impact(*w.mv, t0, d, 0.0, 10.0, *w.st);
    ASSERT_TRUE(imp.hit) << k;
    const Relation r = classify(*w.mv, imp.translation, *w.st);
    ASSERT_NE(r, Relation::Penetrating) << k;
    EXPECT_EQ(r, imp.relation) << k;
    contacts += r == Relation::Contact;
    if (imp.static_face < 12) {  // landed on the floor (its top is dyadic): exactly in contact
      EXPECT_EQ(r, Relation::Contact) << k;
      ++on_floor;
    }
  }
  EXPECT_GT(on_floor, 0);
  EXPECT_GE(contacts, on_floor);
}

TEST(ExactToi, ALiftedSlideMeetsAStepsFaceAndADropItsTop) {
  const Mesh step = box_mesh({2, 0, -3}, {4, 0.5, 3});
  World w = world({kFloor, step}, box_mesh({0, 0, 0}, {1, 1, 1}));
  const std::uint32_t sf = w.scene.parts[1].first_face;
  // The lifted slide into the step: its vertical face x = 2 at s = 1.
  const Impact imp = time_of_impact(*w.mv, {0, 0.125, 0}, {1, 0, 0}, 0.0, 5.0, *w.st);
  EXPECT_EQ(imp.s, 1.0);
  EXPECT_TRUE(imp.static_face == sf + 8 || imp.static_face == sf + 9) << imp.static_face;
  // Dropped onto the step's top from above: s = 2 - 0.5.
  EXPECT_EQ(time_of_impact(*w.mv, {2.5, 2, 0.5}, {0, -1, 0}, 0.0, 5.0, *w.st).s, 1.5);
}

TEST(ExactToi, FirstTouchFromInsideAClosedPartIsNotCalledContact) {
  // A small cube inside a big closed box (containment: Penetrating) moving up meets the big
  // box's top from inside at s = 1 exactly; that pose still penetrates, and the reported
  // relation must be what classify says of the stored pose.
  World w = world({box_mesh({-2, -2, -2}, {2, 2, 2})}, box_mesh({0, 0, 0}, {1, 1, 1}));
  ASSERT_EQ(classify(*w.mv, {0, 0, 0}, *w.st), Relation::Penetrating);
  const Impact imp = time_of_impact(*w.mv, {0, 0, 0}, {0, 1, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.s, 1.0);
  EXPECT_EQ(imp.relation, classify(*w.mv, imp.translation, *w.st));
  EXPECT_EQ(imp.relation, Relation::Penetrating);
  // From outside, the same exact pose on the big box's top is Contact (no classify needed).
  const Impact top = time_of_impact(*w.mv, {0, 3, 0}, {0, -1, 0}, 0.0, 5.0, *w.st);
  ASSERT_TRUE(top.hit);
  EXPECT_EQ(top.translation, glm::dvec3(0, 2, 0));
  EXPECT_EQ(top.relation, Relation::Contact);
  EXPECT_EQ(classify(*w.mv, top.translation, *w.st), Relation::Contact);
}

// FirstPenetration from resting contacts: parts weakly separated from the mover along an axis
// that the direction does not close are skipped (geometry/exact/toi.cpp); the cases around that rule.
TEST(ExactToi, FirstPenetrationFromRestingContacts) {
  const Mesh cube = box_mesh({0, 0, 0}, {1, 1, 1});
  {
    // Resting on the floor, sliding along it: never penetrates (runs off the far edge).
    World w = world({kFloor}, cube);
    EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {1, 0, 0}, 0.0, 10.0, *w.st, ImpactUntil::FirstPenetration).hit);
    // Pressed down into it: penetrates at once (s = 0, the start pose itself is Contact).
    const Impact down = time_of_impact(*w.mv, {0, 0, 0}, {1, -0.5, 0}, 0.0, 1.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(down.hit);
    EXPECT_EQ(down.s, 0.0);
    EXPECT_EQ(down.relation, Relation::Contact);
    // Lifting away: never.
    EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {1, 0.5, 0}, 0.0, 1.0, *w.st, ImpactUntil::FirstPenetration).hit);
    // A negative start (s_min < 0) along a rising line starts below the floor: not skipped;
    // the crossing starts before s_min, so penetration is reported at s_min.
    const Impact back = time_of_impact(*w.mv, {0, 0, 0}, {0, 1, 0}, -0.5, 1.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(back.hit);
    EXPECT_EQ(back.s, -0.5);
  }
  {
    // Resting on the floor, touching a wall with its +x face, sliding along the wall (+z):
    // nothing; into the wall (+x): at once.
    const Mesh wall = box_mesh({1, 0, -3}, {2, 3, 3});
    World w = world({kFloor, wall}, cube);
    EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {0, 0, 1}, 0.0, 1.5, *w.st, ImpactUntil::FirstPenetration).hit);
    const Impact in = time_of_impact(*w.mv, {0, 0, 0}, {1, 0, 0.25}, 0.0, 1.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(in.hit);
    EXPECT_EQ(in.s, 0.0);
  }
  {
    // Inside a closed hollow box, resting on its bottom (boxes not separated: no skipping):
    // sliding along the bottom meets the far inner wall at x = 2 - 1 = 1 from x = 0.
    const Mesh hollow_floor = box_mesh({-2, -1, -2}, {2, 0, 2});
    const Mesh far_wall = box_mesh({2, 0, -2}, {3, 3, 2});
    World w = world({hollow_floor, far_wall}, cube);
    const Impact hit = time_of_impact(*w.mv, {-1, 0, 0}, {1, 0, 0}, 0.0, 5.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(hit.hit);
    EXPECT_EQ(hit.s, 2.0);
    EXPECT_EQ(hit.translation, glm::dvec3(1, 0, 0));
    EXPECT_EQ(hit.relation, Relation::Contact);
  }
  {
    // Beside a closed box, touching its -x face, top faces coplanar and of the same orientation
    // (adjacent, no overlap): Contact. Sliding up or down along the face never penetrates (the
    // boxes stay separated by x = 0); moving in (+x) does at once; from 0.5 away, at s = 0.5.
    const Mesh big = box_mesh({0, 0, 0}, {4, 4, 4});
    World w = world({big}, box_mesh({-1, 3, 0}, {0, 4, 1}));
    EXPECT_EQ(classify(*w.mv, {0, 0, 0}, *w.st), Relation::Contact);
    EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {0, 1, 0}, 0.0, 2.0, *w.st, ImpactUntil::FirstPenetration).hit);
    EXPECT_FALSE(time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0.5}, 0.0, 2.0, *w.st, ImpactUntil::FirstPenetration).hit);
    const Impact in = time_of_impact(*w.mv, {0, 0, 0}, {1, 0, 0}, 0.0, 2.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(in.hit);
    EXPECT_EQ(in.s, 0.0);
    const Impact from = time_of_impact(*w.mv, {-0.5, 0, 0}, {1, 0, 0}, 0.0, 2.0, *w.st, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(from.hit);
    EXPECT_EQ(from.s, 0.5);
    EXPECT_EQ(from.translation, glm::dvec3(0, 0, 0));
    EXPECT_EQ(from.relation, Relation::Contact);
  }
}

// time_of_impact's memo (ExactStatic::Impl::ToiMemo): a query along a line already asked is
// answered from it only where the answer cannot differ (a hit, for a range containing the one
// it was found in; none, for a range within one that found none), and a change of allowance
// forgets it. Every answer equals a fresh structure's, field by field.
TEST(ExactToi, TheMemoAnswersAsAFreshQueryDoes) {
  const Mesh cube = box_mesh({0, 0.25, 0}, {1, 1.25, 1});
  World w = world({kFloor}, cube);
  auto fresh = [&](double s_max, ImpactUntil until, double allowance) {
    World f = world({kFloor}, cube);
    if (allowance > 0) f.st->set_allowance(0, allowance);
    return time_of_impact(*f.mv, {0, 0, 0}, {0, -1, 0}, 0.0, s_max, *f.st, until);
  };
  auto same = [](const Impact& a, const Impact& b) {
    return a.hit == b.hit && a.s == b.s && a.translation == b.translation && a.kind == b.kind &&
           a.static_face == b.static_face && a.mover_face == b.mover_face && a.point == b.point &&
           a.normal == b.normal && a.relation == b.relation;
  };
  struct Ask {
    double s_max;
    ImpactUntil until;
    bool memo;  // answered by the memo
  };
  const ImpactUntil touch = ImpactUntil::FirstTouch, pen = ImpactUntil::FirstPenetration;
  const Ask asks[] = {{0.2, touch, false}, {10.0, touch, false}, {10.0, touch, true}, {20.0, touch, true},
                      {0.1, touch, true},  {5.0, touch, false},  {0.2, pen, false},   {10.0, pen, false}};
  for (const Ask& a : asks) {
    const auto before = exact_stats().toi_memo;
    const Impact got = time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 0.0, a.s_max, *w.st, a.until);
    EXPECT_EQ(exact_stats().toi_memo - before, a.memo ? 1u : 0u) << a.s_max;
    EXPECT_TRUE(same(got, fresh(a.s_max, a.until, 0.0))) << a.s_max;
  }
  // An allowance changes the answer of FirstPenetration: asked again, it is computed afresh.
  w.st->set_allowance(0, 0.05);
  const auto before = exact_stats().toi_memo;
  const Impact got = time_of_impact(*w.mv, {0, 0, 0}, {0, -1, 0}, 0.0, 10.0, *w.st, pen);
  EXPECT_EQ(exact_stats().toi_memo, before);
  EXPECT_TRUE(same(got, fresh(10.0, pen, 0.05)));
  EXPECT_NE(got.s, fresh(10.0, pen, 0.0).s);  // the allowance lets it go 0.05 deeper
}

// Queries beside another thread's (ExactSideQueries): inside the scope a query neither reads nor
// writes the memos (asked twice, it is evaluated twice), gives the same answers, and stops with
// ExactAbandoned once its flag is set; two threads querying one set at once, one of them in
// the scope, get the answers one thread gets.
TEST(ExactSideQueries, NoMemosTheSameAnswersAndAbandonment) {
  World w = world({kFloor, box_mesh({1.2, 0.0, -0.5}, {1.6, 2.0, 0.5})}, box_mesh({0, 0.25, 0}, {1, 1.25, 1}));
  const glm::dvec3 t(0.05, -0.25, 0.0);
  const Relation r = classify(*w.mv, t, *w.st);
  const Impact side_hit = time_of_impact(*w.mv, t, {1, 0, 0}, 0.0, 1.0, *w.st);
  {
    const ExactSideQueries side;
    const auto before = exact_stats().classify;
    EXPECT_EQ(classify(*w.mv, t, *w.st), r);
    EXPECT_EQ(classify(*w.mv, t, *w.st), r);
    EXPECT_EQ(exact_stats().classify - before, 2u);  // no memo: both evaluated
    const auto memo_before = exact_stats().toi_memo;
    EXPECT_EQ(time_of_impact(*w.mv, t, {1, 0, 0}, 0.0, 1.0, *w.st).s, side_hit.s);
    EXPECT_EQ(exact_stats().toi_memo, memo_before);
  }
  const auto before = exact_stats().classify;
  classify(*w.mv, t, *w.st);
  EXPECT_EQ(exact_stats().classify, before);  // outside the scope the memo answers again
  // Abandoned: a query of more than 32 triangle pairs throws once the flag is set.
  World big = world({make_lathe({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, unit_circle(256))},
                    make_lathe({{0, 1}, {0.5, 1}, {0.5, 2}, {0, 2}}, unit_circle(256)));
  const auto pairs_before = exact_stats().pairs;
  const Impact drop = time_of_impact(*big.mv, {0.01, 0.5, 0.0}, {0, -1, 0}, 0.0, 10.0, *big.st);
  ASSERT_TRUE(drop.hit);
  ASSERT_GT(exact_stats().pairs - pairs_before, 64u);
  std::atomic<bool> abandon{true};
  {
    const ExactSideQueries side(&abandon);
    EXPECT_THROW(time_of_impact(*big.mv, {0.01, 0.5, 0.0}, {0, -1, 0}, 0.0, 10.0, *big.st), ExactAbandoned);
    abandon = false;
    EXPECT_EQ(time_of_impact(*big.mv, {0.01, 0.5, 0.0}, {0, -1, 0}, 0.0, 10.0, *big.st).s, drop.s);
  }
  // Two threads at once on one set.
  std::vector<Relation> main_answers, side_answers, want;
  for (int k = 0; k < 40; ++k)
    want.push_back(classify(*w.mv, glm::dvec3(0.05 * k - 1.0, -0.25 - 0.01 * (k % 3), 0.0), *w.st));
  std::thread other([&] {
    const ExactSideQueries side;
    for (int k = 0; k < 40; ++k)
      side_answers.push_back(classify(*w.mv, glm::dvec3(0.05 * k - 1.0, -0.25 - 0.01 * (k % 3), 0.0), *w.st));
  });
  for (int k = 0; k < 40; ++k)
    main_answers.push_back(classify(*w.mv, glm::dvec3(0.05 * k - 1.0, -0.25 - 0.01 * (k % 3), 0.0), *w.st));
  other.join();
  EXPECT_EQ(main_answers, want);
  EXPECT_EQ(side_answers, want);
}

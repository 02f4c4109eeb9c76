// Framebuffer collision (render/framebuffer_collision.h) on clear cases, where it must agree
// with the exact check: well separated, deep penetration, containment either way, from
// several view directions and resolutions; the broad phase; bad arguments; the checkers.
// The "image decides" tests put the mover inside the other part's box (so the CPU box pre-check
// cannot answer) at a gap of several pixels or a cut of many pixels, and assert both the answer
// and Stats::decided_by == Image: an image path that always said "collision", or always
// "free", fails them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"
#include "render/framebuffer_collision.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "src/core/collision_check.h"

using namespace ofs;

namespace {

const glm::dvec3 kViews[] = {{0, -1, 0}, {-1, -1, -1}, {0, 0, -1}, {1, -0.3, 0.2}};

Relation exact_relation(const Scene& s, std::size_t part, const glm::dvec3& t) {
  const std::vector<std::size_t> others = s.other_parts(part);
  ExactStatic st(s, others);
  ExactMover mv(s.parts[part]);
  return classify(mv, t, st);
}

std::vector<std::size_t> others_of(const Scene& s, std::size_t part) { return s.other_parts(part); }

// Two boxes: "big" (closed) and "small" placed by the caller.
Scene two_boxes(glm::dvec3 small_min, glm::dvec3 small_max) {
  Scene s;
  Part big;
  big.name = "big";
  big.mesh = make_box({-1, -1, -1}, {1, 1, 1});
  Part small;
  small.name = "small";
  small.mesh = make_box(small_min, small_max);
  s.parts = {big, small};
  for (auto& p : s.parts) p.info = compute_mesh_info(p.mesh);
  s.finalize();
  return s;
}

using Decision = FramebufferCollision::Decision;

Scene make_scene(std::vector<Part> parts) {
  Scene s;
  for (auto& p : parts) p.info = compute_mesh_info(p.mesh);
  s.parts = std::move(parts);
  s.finalize();
  return s;
}

Part named(const char* name, Mesh mesh) {
  Part p;
  p.name = name;
  p.mesh = std::move(mesh);
  return p;
}

// An upper bound on the check's pixel for a mover whose box has half-diagonal R, computed
// from the construction in framebuffer_collision.cpp independently of Stats::pixel_size: the
// image half-width is max(er, eu) * res / (res - 4), and er, eu <= R, so the pixel (2 * half /
// res) is at most 2 R / (res - 4), whatever the view direction (reached, up to rounding, when a
// view runs along a diagonal of the box: hence the 1e-9 relative slack).
double pixel_bound(double half_diagonal, int res) { return 2.0 * half_diagonal / (res - 4.0) * (1 + 1e-9); }

// The concave static part: an L, one closed mesh, arm A = [0,3]x[0,1]x[0,1] along x and
// arm B = [0,1]x[0,3]x[0,1] along y; its notch (the box [1,3]x[1,3]x[0,1]) is inside its box
// but empty. The mover: the cube [1,2]x[1,2]x[0.25,0.75], at rest flush against both arms.
Scene l_and_cube() {
  return make_scene({named("L", make_box_union({{{0, 0, 0}, {3, 1, 1}}, {{0, 0, 0}, {1, 3, 1}}})),
                     named("cube", make_box({1, 1, 0.25}, {2, 2, 0.75}))});
}

// The tilted static part: a square turned 45 degrees about y (|x| + |z| <= 1, y in [0,1]); its
// box [-1,1]x[0,1]x[-1,1] has four empty corners. The mover: the block
// [0.5,0.75]x[0.25,0.75]x[0.5,0.75] in the +x+z corner, at rest touching the slanted face
// x + z = 1 along its edge x = z = 0.5.
Scene diamond_and_block() {
  return make_scene({named("diamond", make_prism({{1, 0}, {0, 1}, {-1, 0}, {0, -1}}, 0, 1)),
                     named("block", make_box({0.5, 0.25, 0.5}, {0.75, 0.75, 0.75}))});
}

std::string view_name(const glm::dvec3& v) {
  return "view " + std::to_string(v.x) + "," + std::to_string(v.y) + "," + std::to_string(v.z);
}

}  // namespace

TEST(FramebufferCollision, WellSeparatedAndDeepPenetrationAgreeWithExact) {
  GlContext::shared_headless();
  Scene s = make_builtin_scene("blocks");
  Renderer renderer(s);
  const std::size_t p = s.part_index("P");
  const std::vector<std::size_t> others = others_of(s, p);
  const glm::dvec3 lifted{0, 0.1, 0}, sunk{0, -0.1, 0}, pushed_into_step{-0.25, -0.3, 0};
  ASSERT_EQ(exact_relation(s, p, lifted), Relation::Separate);
  ASSERT_EQ(exact_relation(s, p, sunk), Relation::Penetrating);
  ASSERT_EQ(exact_relation(s, p, pushed_into_step), Relation::Penetrating);
  for (int res : {64, 256, 1024}) {
    FramebufferCollision fb(renderer, s, res);
    for (const glm::dvec3& v : kViews) {
      fb.set_view_direction(v);
      EXPECT_FALSE(fb.penetrating(p, lifted, others)) << res << " view " << v.x << "," << v.y << "," << v.z;
      EXPECT_TRUE(fb.penetrating(p, sunk, others)) << res << " view " << v.x << "," << v.y << "," << v.z;
      EXPECT_GT(fb.last().pixel_size, 0.0);
      EXPECT_TRUE(fb.penetrating(p, pushed_into_step, others)) << res;
    }
  }
}

TEST(FramebufferCollision, ContainmentEitherWayIsPenetration) {
  GlContext::shared_headless();
  // Small box strictly inside the big one: no surfaces cross, the interiors overlap.
  Scene s = two_boxes({-0.2, -0.2, -0.2}, {0.2, 0.2, 0.2});
  Renderer renderer(s);
  ASSERT_EQ(exact_relation(s, 1, glm::dvec3(0.0)), Relation::Penetrating);
  FramebufferCollision fb(renderer, s, 256);
  for (const glm::dvec3& v : kViews) {
    fb.set_view_direction(v);
    // The small box moving inside the big one: its edges are inside (direction 1).
    EXPECT_TRUE(fb.penetrating(1, glm::dvec3(0.0), {0}));
    EXPECT_GT(fb.last().samples_mover_edges, 0u);
    // The big box moving around the small one: the small one's edges are inside it (direction 2).
    EXPECT_TRUE(fb.penetrating(0, glm::dvec3(0.0), {1}));
    EXPECT_GT(fb.last().samples_static_edges, 0u);
    // Moved well outside: nothing.
    EXPECT_FALSE(fb.penetrating(1, glm::dvec3(1.5, 0, 0), {0}));
  }
}

TEST(FramebufferCollision, BroadPhaseSkipsTheGpuForFarParts) {
  GlContext::shared_headless();
  Scene s = two_boxes({3, 3, 3}, {3.5, 3.5, 3.5});
  Renderer renderer(s);
  FramebufferCollision fb(renderer, s, 128);
  EXPECT_FALSE(fb.penetrating(1, glm::dvec3(0.0), {0}));
  EXPECT_EQ(fb.last().static_parts_drawn, 0);
  EXPECT_EQ(fb.last().pixel_size, 0.0);
  EXPECT_EQ(fb.last().decided_by, Decision::BoxPreCheck);
  // Listing the mover itself among the static parts is ignored.
  EXPECT_FALSE(fb.penetrating(1, glm::dvec3(0.0), {0, 1}));
  EXPECT_EQ(fb.last().static_parts_drawn, 0);
}

TEST(FramebufferCollision, ChairPushedIntoTheTableLegsIsSeen) {
  GlContext::shared_headless();
  Scene s = make_builtin_scene("chair-table");
  Renderer renderer(s);
  const std::size_t chair = s.part_index("chair");
  // Chair raised 0.2 above the floor and moved so that its seat cuts through the table top.
  const glm::dvec3 into_top{0.0, 0.3, -0.95};
  ASSERT_EQ(exact_relation(s, chair, into_top), Relation::Penetrating);
  FramebufferCollision fb(renderer, s, 512);
  for (const glm::dvec3& v : kViews) {
    fb.set_view_direction(v);
    EXPECT_TRUE(fb.penetrating(chair, into_top, others_of(s, chair)));
    EXPECT_FALSE(fb.penetrating(chair, glm::dvec3(0, 0.2, 0), others_of(s, chair)));  // floating in front
  }
}

TEST(FramebufferCollision, BadArgumentsThrowOneLine) {
  GlContext::shared_headless();
  Scene s = make_builtin_scene("blocks");
  Renderer renderer(s);
  try {
    FramebufferCollision bad(renderer, s, 8);
    FAIL() << "resolution 8 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("resolution 8"), std::string::npos) << e.what();
  }
  FramebufferCollision fb(renderer, s, 64);
  EXPECT_THROW(fb.set_view_direction(glm::dvec3(0.0)), Error);
  EXPECT_THROW(fb.penetrating(7, glm::dvec3(0.0), {0}), Error);
  EXPECT_THROW(fb.penetrating(1, glm::dvec3(0.0), {9}), Error);
}

TEST(CollisionChecker, ExactAndFramebufferBehindOneInterface) {
  GlContext::shared_headless();
  Scene s = make_builtin_scene("blocks");
  Renderer renderer(s);
  const std::size_t p = s.part_index("P");
  ExactStatic st(s, others_of(s, p));
  ExactMover mv(s.parts[p]);
  auto exact = make_collision_checker(CollisionCheck::Exact, mv, st, renderer, s, p, {-1, -1, -1}, 256);
  auto fb = make_collision_checker(CollisionCheck::Framebuffer, mv, st, renderer, s, p, {-1, -1, -1}, 256);
  EXPECT_EQ(exact->kind(), CollisionCheck::Exact);
  EXPECT_EQ(fb->kind(), CollisionCheck::Framebuffer);
  EXPECT_EQ(exact->relation(glm::dvec3(0.0)), Relation::Contact);  // resting on s
  EXPECT_EQ(exact->relation({0, 0.1, 0}), Relation::Separate);
  EXPECT_EQ(exact->relation({0, -0.1, 0}), Relation::Penetrating);
  EXPECT_EQ(fb->relation({0, 0.1, 0}), Relation::Separate);
  EXPECT_EQ(fb->relation({0, -0.1, 0}), Relation::Penetrating);
}

// The mover in the L's notch: inside the L's box (the box pre-check must pass it to the image)
// but apart from the L, then pushed into an arm, from every test view at two resolutions.
TEST(FramebufferCollision, ImageSeesTheGapInAConcavePartsNotch) {
  GlContext::shared_headless();
  Scene s = l_and_cube();
  ASSERT_TRUE(s.parts[0].info.closed && s.parts[0].info.manifold);
  Renderer renderer(s);
  // Exact gaps, from the construction: the cube moved by (g, g, 0) is g from arm A (they are
  // apart only along y, by g) and g from arm B (apart only along x, by g): gap = g = 1/16.
  const double g = 1.0 / 16;
  const glm::dvec3 in_notch{g, g, 0};
  // Real cuts: y in [0.75,1.75] against arm A's y <= 1 (0.25 deep), x in [0.75,1.75] against
  // arm B's x <= 1 (0.25 deep), and both at once (into the inner corner).
  const glm::dvec3 into_a{g, -0.25, 0}, into_b{-0.25, g, 0}, into_corner{-0.25, -0.25, 0};
  ASSERT_EQ(exact_relation(s, 1, in_notch), Relation::Separate);
  for (const glm::dvec3& t : {into_a, into_b, into_corner}) ASSERT_EQ(exact_relation(s, 1, t), Relation::Penetrating);
  // The cube's box (1 x 1 x 0.5) has half-diagonal 0.75.
  const double half_diagonal = 0.75;
  for (int res : {128, 512}) {
    // At least 5.2 pixels at 128^2, 21 at 512^2: the image must see the gap.
    ASSERT_GT(g, 2.0 * pixel_bound(half_diagonal, res)) << res;
    FramebufferCollision fb(renderer, s, res);
    for (const glm::dvec3& v : kViews) {
      fb.set_view_direction(v);
      const std::string at = std::to_string(res) + " " + view_name(v);
      EXPECT_FALSE(fb.penetrating(1, in_notch, {0})) << at;
      EXPECT_EQ(fb.last().decided_by, Decision::Image) << at;
      EXPECT_EQ(fb.last().static_parts_drawn, 1) << at;
      EXPECT_GT(fb.last().pixel_size, 0.0) << at;
      EXPECT_LE(fb.last().pixel_size, pixel_bound(half_diagonal, res)) << at;
      EXPECT_EQ(fb.last().samples_mover_edges + fb.last().samples_static_edges, 0u) << at;
      for (const glm::dvec3& t : {into_a, into_b, into_corner}) {
        EXPECT_TRUE(fb.penetrating(1, t, {0})) << at << " t " << t.x << "," << t.y;
        EXPECT_EQ(fb.last().decided_by, Decision::Image) << at;
      }
    }
  }
}

// The same relative poses with the roles swapped: the L moves (by minus the cube's
// translation), the cube stands at rest. The gap and the cuts are the same as above.
TEST(FramebufferCollision, ImageSeesTheGapWhenTheConcavePartMoves) {
  GlContext::shared_headless();
  Scene s = l_and_cube();
  Renderer renderer(s);
  const double g = 1.0 / 16;
  const glm::dvec3 apart{-g, -g, 0}, cut{-g, 0.25, 0};  // gap g = 1/16; cut 0.25 deep into arm A
  ASSERT_EQ(exact_relation(s, 0, apart), Relation::Separate);
  ASSERT_EQ(exact_relation(s, 0, cut), Relation::Penetrating);
  // The L's box (3 x 3 x 1) has half-diagonal sqrt(1.5^2 + 1.5^2 + 0.5^2) = 2.18; at 512^2
  // the pixel is at most 0.0086, so the gap is at least 7 pixels.
  const double half_diagonal = std::sqrt(1.5 * 1.5 * 2 + 0.5 * 0.5);
  const int res = 512;
  ASSERT_GT(g, 2.0 * pixel_bound(half_diagonal, res));
  FramebufferCollision fb(renderer, s, res);
  for (const glm::dvec3& v : kViews) {
    fb.set_view_direction(v);
    EXPECT_FALSE(fb.penetrating(0, apart, {1})) << view_name(v);
    EXPECT_EQ(fb.last().decided_by, Decision::Image) << view_name(v);
    EXPECT_EQ(fb.last().static_parts_drawn, 1) << view_name(v);
    EXPECT_TRUE(fb.penetrating(0, cut, {1})) << view_name(v);
    EXPECT_EQ(fb.last().decided_by, Decision::Image) << view_name(v);
  }
}

// A block in an empty corner of the tilted part's box: apart from the slanted face, then cut
// into it by its corner.
TEST(FramebufferCollision, ImageSeesTheGapToATiltedFace) {
  GlContext::shared_headless();
  Scene s = diamond_and_block();
  ASSERT_TRUE(s.parts[0].info.closed && s.parts[0].info.manifold);
  Renderer renderer(s);
  // Exact gap, from the construction: moved by (d, 0, d) the block's nearest point to the
  // diamond is its edge x = z = 0.5 + d (y in [0.25,0.75], within the diamond's y range), whose
  // projection onto the plane x + z = 1 is (0.5, y, 0.5), on that face: gap = 2d / sqrt(2) =
  // sqrt(2) d = 0.0442 for d = 1/32. Moved by (-e, 0, -e), e = 1/8, that edge is inside,
  // sqrt(2) e = 0.177 deep.
  const double d = 1.0 / 32, e = 1.0 / 8;
  const double gap = std::sqrt(2.0) * d;
  const glm::dvec3 apart{d, 0, d}, cut{-e, 0, -e};
  ASSERT_EQ(exact_relation(s, 1, apart), Relation::Separate);
  ASSERT_EQ(exact_relation(s, 1, cut), Relation::Penetrating);
  // The block's box (0.25 x 0.5 x 0.25) has half-diagonal sqrt(0.125^2 * 2 + 0.25^2) = 0.306.
  const double half_diagonal = std::sqrt(0.125 * 0.125 * 2 + 0.25 * 0.25);
  for (int res : {128, 512}) {
    // At least 8.9 pixels at 128^2.
    ASSERT_GT(gap, 2.0 * pixel_bound(half_diagonal, res)) << res;
    FramebufferCollision fb(renderer, s, res);
    for (const glm::dvec3& v : kViews) {
      fb.set_view_direction(v);
      const std::string at = std::to_string(res) + " " + view_name(v);
      EXPECT_FALSE(fb.penetrating(1, apart, {0})) << at;
      EXPECT_EQ(fb.last().decided_by, Decision::Image) << at;
      EXPECT_EQ(fb.last().static_parts_drawn, 1) << at;
      EXPECT_LE(fb.last().pixel_size, pixel_bound(half_diagonal, res)) << at;
      EXPECT_TRUE(fb.penetrating(1, cut, {0})) << at;
      EXPECT_EQ(fb.last().decided_by, Decision::Image) << at;
    }
  }
}

// Open parts only: boxes overlap, but no direction can run (Decision::NoSolid, no image).
TEST(FramebufferCollision, OpenPartsAreNotDecidedByTheImage) {
  GlContext::shared_headless();
  Mesh a = make_box({-1, -1, -1}, {1, 1, 1}), b = make_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 1.5});
  a.triangles.pop_back();  // one triangle less: open
  b.triangles.pop_back();
  Scene s = make_scene({named("a", a), named("b", b)});
  ASSERT_FALSE(s.parts[0].info.closed);
  ASSERT_FALSE(s.parts[1].info.closed);
  Renderer renderer(s);
  FramebufferCollision fb(renderer, s, 64);
  EXPECT_FALSE(fb.penetrating(1, glm::dvec3(0.0), {0}));
  EXPECT_EQ(fb.last().static_parts_drawn, 1);
  EXPECT_EQ(fb.last().decided_by, Decision::NoSolid);
}

// framebuffer_check_tally: every FramebufferCollisionChecker::relation call counts, those the
// image decided count as by_image; the exact checker does not count.
TEST(CollisionChecker, TallyCountsTheAnswersTheImageDecided) {
  GlContext::shared_headless();
  Scene s = l_and_cube();
  Renderer renderer(s);
  ExactStatic st(s, {0});
  ExactMover mv(s.parts[1]);
  auto exact = make_collision_checker(CollisionCheck::Exact, mv, st, renderer, s, 1, {-1, -1, -1}, 256);
  auto fb = make_collision_checker(CollisionCheck::Framebuffer, mv, st, renderer, s, 1, {-1, -1, -1}, 256);
  const double g = 1.0 / 16;
  const FramebufferCheckTally t0 = framebuffer_check_tally();
  EXPECT_EQ(exact->relation({g, g, 0}), Relation::Separate);
  EXPECT_EQ(exact->relation({g, -0.25, 0}), Relation::Penetrating);
  const FramebufferCheckTally t1 = framebuffer_check_tally();
  EXPECT_EQ(t1.queries, t0.queries);
  EXPECT_EQ(t1.by_image, t0.by_image);
  EXPECT_EQ(fb->relation({5, 5, 0}), Relation::Separate);  // far: the box pre-check answers
  const FramebufferCheckTally t2 = framebuffer_check_tally();
  EXPECT_EQ(t2.queries, t1.queries + 1);
  EXPECT_EQ(t2.by_image, t1.by_image);
  EXPECT_EQ(fb->relation({g, g, 0}), Relation::Separate);         // in the notch, 1/16 apart
  EXPECT_EQ(fb->relation({g, -0.25, 0}), Relation::Penetrating);  // 0.25 into arm A
  const FramebufferCheckTally t3 = framebuffer_check_tally();
  EXPECT_EQ(t3.queries, t2.queries + 2);
  EXPECT_EQ(t3.by_image, t2.by_image + 2);
}

// Framebuffer collision (render/framebuffer_collision.h) on clear cases, where it must agree
// with the exact check: well separated, deep penetration, containment either way, from
// several view directions and resolutions; the broad phase; bad arguments; the checkers.
#include <gtest/gtest.h>

#include "geometry/builtin_scenes.h"
#include "geometry/error.h"
#include "geometry/exact.h"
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
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != part) others.push_back(i);
  ExactStatic st(s, others);
  ExactMover mv(s.parts[part]);
  return classify(mv, t, st);
}

std::vector<std::size_t> others_of(const Scene& s, std::size_t part) {
  std::vector<std::size_t> o;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != part) o.push_back(i);
  return o;
}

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

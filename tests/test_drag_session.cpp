// The drag session as the viewer drives it: a technique switched mid-drag (the Shift lift) and a
// pose put from outside (Depth-Pop) change the session without a new press; a handle's grab
// point is given instead of found under the press; the step's trace is a list of moves.
#include <gtest/gtest.h>

#include "drag_harness.h"
#include "geometry/builtin/params.h"
#include "geometry/error.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

const Viewport kVp{800, 600};

// Figure 2's scene and view: P stands on the high step s (y = 0.8), t is the low one (y = 0.4).
struct Blocks {
  Scene scene = make_builtin_scene("blocks");
  Camera cam = look_at({0, 3, 3}, {0, 0.6, 0});
  std::size_t p = scene.part_index("P");
  glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.2, 0.0});  // P's top
};

// The reference's relation of P at world translation t (no code shared with the exact core).
Relation reference_at(const Scene& s, std::size_t part, const glm::dvec3& t) {
  return reference_classify(s, part, t, s.other_parts(part));
}

}  // namespace

TEST(DragSession, TheLiftSwitchesTheTechniqueKeepingThePoseAndTheStructures) {
  GlContext::shared_headless();
  Blocks b;
  Renderer renderer(b.scene);
  DragSession d(b.scene, renderer, b.p, b.cam, kVp, b.press, DragOptions{});
  const DragStep on_s = d.update(b.press + glm::dvec2(-20, 0));
  ASSERT_EQ(on_s.mode, StepMode::Surface);
  ASSERT_EQ(on_s.translation.y, 0.0);
  const auto mover = d.exact_mover();
  const double begin = d.begin_ms();
  // The free-space plane of this view: the axis plane most orthogonal to it (looking down -z
  // and -y, more along z): XY.
  const Technique lift = free_plane_technique(b.cam.forward());
  ASSERT_EQ(lift.name(), "axis:XY");
  d.set_technique(lift);
  EXPECT_EQ(d.technique().name(), "axis:XY");
  const glm::dvec3 before = d.part_translation();
  const DragStep lifted = d.update(b.press + glm::dvec2(-20, -60));
  EXPECT_EQ(lifted.mode, StepMode::Free);
  EXPECT_TRUE(lifted.moves.empty());
  EXPECT_EQ(d.part_translation().z, before.z) << "on the XY plane: z kept bit for bit";
  EXPECT_GT(d.part_translation().y, before.y) << "the cursor went up: the part rose off s";
  EXPECT_EQ(d.exact_mover(), mover) << "the same structures: no new press";
  EXPECT_EQ(d.begin_ms(), begin);
  // Back on the surfaces: the next step slides on s again, resting on it.
  d.set_technique(parse_technique("ofs"));
  const DragStep back = d.update(b.press + glm::dvec2(-30, 0));
  EXPECT_EQ(back.mode, StepMode::Surface);
  EXPECT_EQ(back.relation, Relation::Contact);
  EXPECT_EQ(back.translation.y, 0.0);
  EXPECT_EQ(reference_at(b.scene, b.p, d.part_translation()), Relation::Contact);
}

TEST(DragSession, ASwitchedTechniqueStartsFromThePoseAloneNotOnTheOldSurface) {
  GlContext::shared_headless();
  Blocks b;
  Renderer renderer(b.scene);
  DragSession d(b.scene, renderer, b.p, b.cam, kVp, b.press, DragOptions{});
  const glm::dvec2 at = b.press + glm::dvec2(-20, 0);
  ASSERT_EQ(d.update(at).mode, StepMode::Surface);
  const auto on_s = d.mate();
  ASSERT_TRUE(on_s);
  EXPECT_EQ(on_s->kind, MateKind::Planar) << "resting face on face on s";
  // Lifted (Shift) where it rests: it has left its surface, so it is mated to nothing there.
  d.set_technique(free_plane_technique(b.cam.forward()));
  EXPECT_FALSE(d.mate());
  // The technique in use already: nothing changes.
  const glm::dvec3 pose = d.part_translation();
  d.set_technique(free_plane_technique(b.cam.forward()));
  EXPECT_EQ(d.part_translation(), pose);
  EXPECT_EQ(d.technique().name(), "axis:XY");
}

TEST(DragSession, KeepClearanceRefusesATechniqueOtherThanOfs) {
  GlContext::shared_headless();
  Blocks b;
  Renderer renderer(b.scene);
  DragOptions o;
  o.keep_clearance = 0.01;
  DragSession d(b.scene, renderer, b.p, b.cam, kVp, b.press, o);
  try {
    d.set_technique(parse_technique("axis:XZ"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "keep-clearance needs the ofs technique with the exact check");
  }
  EXPECT_EQ(d.technique().name(), "ofs");
}

TEST(DragSession, DepthPopStepsThroughContactPosesAlongTheRayAndNeverPenetrates) {
  GlContext::shared_headless();
  // Seen from the side and above, P on s has the low step t behind it along the ray: P resting on
  // s, and (past s's side) on t, are two contact poses.
  Scene s = make_builtin_scene("blocks");
  const Camera cam = look_at({2.6, 2.2, 0.0}, {-0.5, 0.4, 0.0});
  const std::size_t p = s.part_index("P");
  Renderer renderer(s);
  const glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.0, 0.0});
  DragSession d(s, renderer, p, cam, kVp, press, DragOptions{});
  const glm::dvec3 start = d.part_translation();
  const glm::dvec3 dir = cam.ray(kVp, press + glm::dvec2(0.5)).direction;
  const DragSession::DepthPop far = d.depth_pop(+1);
  ASSERT_GE(far.count, 2) << "s and t along the ray";
  ASSERT_TRUE(far.stop);
  const glm::dvec3 at = d.part_translation();
  EXPECT_NE(at, start);
  // Along the mouse ray (the grab point stays under the cursor), farther from the viewer.
  EXPECT_LT(glm::length(glm::cross(at - start, dir)), 1e-9 * glm::length(at - start));
  EXPECT_GT(glm::dot(at - start, dir), 0.0);
  EXPECT_NE(reference_at(s, p, at), Relation::Penetrating);
  EXPECT_EQ(d.relation(), reference_at(s, p, at));
  // Nearer again: back to the stop it came from, the press's pose on s (P rests on it).
  const DragSession::DepthPop near = d.depth_pop(-1);
  ASSERT_TRUE(near.stop);
  EXPECT_EQ(*near.stop, *far.stop - 1);
  EXPECT_LT(glm::length(d.part_translation() - start), 1e-9);
  // From the nearest stop, nearer still: none; the part stays.
  for (int i = 0; i < far.count; ++i)
    if (!d.depth_pop(-1).stop) break;
  const glm::dvec3 nearest = d.part_translation();
  const DragSession::DepthPop none = d.depth_pop(-1);
  EXPECT_FALSE(none.stop);
  EXPECT_EQ(none.count, far.count);
  EXPECT_EQ(d.part_translation(), nearest);
  EXPECT_NE(reference_at(s, p, nearest), Relation::Penetrating);
}

TEST(DragSession, AGivenGrabPointIsTheHandlesAndTheAxisTechniqueMovesAlongItExactly) {
  GlContext::shared_headless();
  Blocks b;
  Renderer renderer(b.scene);
  const glm::dvec2 off_part{5, 5};  // in the view, not on P
  DragOptions o;
  o.technique = parse_technique("axis:X");
  try {
    DragSession miss(b.scene, renderer, b.p, b.cam, kVp, off_part, o);
    FAIL() << "a press off the part with no grab point given";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "the press at pixel (5,5) misses part 'P'");
  }
  // The X handle's point, where the press meets the handle's axis line through P's centre.
  const glm::dvec3 centre = b.scene.part_bounds(b.p).center();
  o.grab = centre + glm::dvec3(0.1, 0.0, 0.0);
  DragSession d(b.scene, renderer, b.p, b.cam, kVp, pixel_of(b.cam, kVp, *o.grab), o);
  EXPECT_EQ(d.grab_point_at_press(), *o.grab);
  const DragStep st = d.update(pixel_of(b.cam, kVp, *o.grab + glm::dvec3(-0.3, 0.0, 0.0)));
  EXPECT_EQ(st.translation.y, 0.0);
  EXPECT_EQ(st.translation.z, 0.0);
  EXPECT_NEAR(st.translation.x, -0.3, 0.01) << "the handle's point follows the cursor along X";
}

TEST(DragStepTrace, TheMovesAreEnumValuesSpelledAsTheTracesPrintThem) {
  DragStep st;
  st.moves = {Move::Plane, Move::FitChannel, Move::Kept, Move::Cut};
  EXPECT_EQ(moves_text(st.moves), "plane fit channel kept cut");
  EXPECT_TRUE(st.has(Move::FitChannel));
  EXPECT_FALSE(st.has(Move::Channel)) << "a fit's channel is its own move";
  EXPECT_EQ(std::string(to_string(Move::MateHeld)), "mate held");
  EXPECT_EQ(moves_text({}), "");
}

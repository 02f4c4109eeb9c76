// The drag step's work budget (DragOptions::step_work_budget, issue 12: a user must never feel
// a step): a step whose guidance has spent the budget stops short at a valid pose (never
// penetrating, by the independent reference, tests/reference/reference.h), does less work than
// the same step without a budget, and the updates after it at the same pixel catch up with the
// cursor; the cut is deterministic; the default budget changes nothing on a light scene; a
// blocked move whose rules all fail slowly is cut too and goes on at the next steps.
#include <gtest/gtest.h>

#include "drag_harness.h"
#include "geometry/builtin/curved.h"
#include "geometry/io/scene_io.h"
#include "geometry/tolerance.h"
#include "src/core/drag_tuning.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

// A blocked move whose rules the budget stopped: the part kept where it was, the step cut.
bool ends_kept_cut(const std::vector<Move>& m) {
  return m.size() >= 2 && m[m.size() - 2] == Move::Kept && m.back() == Move::Cut;
}

struct BallDrag {
  Scene scene = make_terrain_scene(24, "ball", 1200);
  Camera cam = scene.cameras.front();
  Viewport vp{800, 600};
  std::size_t ball = scene.part_index("mover");
  std::vector<glm::dvec2> pixels;  // the press, then one event per pixel step along 1.2 m of +x
  BallDrag() {
    const Bounds b = scene.part_bounds(ball);
    const glm::dvec3 top(0.5 * (b.min.x + b.max.x), b.max.y, 0.5 * (b.min.z + b.max.z));
    const glm::dvec2 p0 = pixel_of(cam, vp, top), p1 = pixel_of(cam, vp, top + glm::dvec3(1.2, 0, 0));
    // 24 events of ~13 px, under ASan too: after jumps of ~57 px an approach may end as far from
    // the cursor as the jump (its lateral cap is the larger of the allowance and the offset it
    // starts from), with or without a budget, which the catch-up check below does not allow.
    const int n = 24;
    for (int k = 0; k <= n; ++k) pixels.push_back(glm::round(p0 + (p1 - p0) * (double(k) / n)));
  }
};

struct Steps {
  std::vector<DragStep> steps;
  std::vector<DragStep> after;  // the updates at the last pixel until one is not cut
  glm::dvec3 grab{0.0};         // the grab point at the press
  glm::dvec3 start{0.0};
};

Steps run(BallDrag& d, std::uint64_t budget, int catch_up = 0) {
  GlContext::shared_headless();
  Renderer renderer(d.scene);
  DragOptions o;
  o.technique = parse_technique("ofs");
  o.step_work_budget = budget;
  DragSession s(d.scene, renderer, d.ball, d.cam, d.vp, d.pixels[0], o);
  Steps r;
  r.grab = s.grab_point_at_press();
  r.start = s.part_translation();
  for (std::size_t i = 1; i < d.pixels.size(); ++i) r.steps.push_back(s.update(d.pixels[i]));
  for (int k = 0; k < catch_up && (r.after.empty() ? r.steps.back().cut : r.after.back().cut); ++k)
    r.after.push_back(s.update(d.pixels.back()));
  return r;
}

}  // namespace

// Budgets of 2000 units and of one (every step's guidance cut after its first leg or before
// its settling, the catch-up a chain of resumed pieces): the same guarantees, and it ends.
class StepBudgetOf : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(StepBudgetOf, ACutStepStopsShortAtAValidPoseAndTheNextUpdatesCatchUp) {
  BallDrag d;
  const double eps = default_tolerance(d.scene);
  const std::size_t terrain = d.scene.part_index("terrain");
  const Steps free_run = run(d, 0);
  const Steps cut_run = run(d, GetParam(), 200);
  int cuts = 0;
  std::optional<std::size_t> first_cut;
  for (std::size_t i = 0; i < cut_run.steps.size(); ++i) {
    const DragStep& st = cut_run.steps[i];
    const glm::dvec3 t = cut_run.start + st.translation;
    ASSERT_NE(reference_classify(d.scene, d.ball, t, {terrain}, eps), Relation::Penetrating) << "step " << i;
    if (!st.cut) continue;
    ++cuts;
    if (!first_cut) first_cut = i;
    EXPECT_EQ(st.moves.back(), Move::Cut) << moves_text(st.moves);
  }
  ASSERT_GE(cuts, 3) << "a budget of " << GetParam() << " work units cuts the guidance over the bumps";
  for (const DragStep& st : free_run.steps) EXPECT_FALSE(st.cut) << "no budget, no cut";
  // Up to the first cut the runs are the same; that step did less work than without a budget.
  for (std::size_t i = 0; i < *first_cut; ++i)
    ASSERT_EQ(cut_run.steps[i].translation, free_run.steps[i].translation) << "step " << i;
  EXPECT_LT(cut_run.steps[*first_cut].queries.work(), free_run.steps[*first_cut].queries.work());
  // Every pose of the catch-up is valid too, and it ends: a step at the last pixel that is not cut.
  ASSERT_LT(cut_run.after.size(), 200u);
  if (cut_run.steps.back().cut) {
    ASSERT_FALSE(cut_run.after.empty());
  }
  for (const DragStep& st : cut_run.after)
    ASSERT_NE(reference_classify(d.scene, d.ball, cut_run.start + st.translation, {terrain}, eps),
              Relation::Penetrating);
  if (!cut_run.after.empty()) {
    EXPECT_FALSE(cut_run.after.back().cut);
  }
  // Then the ball is under the cursor, across the terrain as the drag without a budget.
  const DragStep& last = cut_run.after.empty() ? cut_run.steps.back() : cut_run.after.back();
  const glm::dvec2 grab_px = pixel_of(d.cam, d.vp, cut_run.grab + last.translation);
  EXPECT_LE(glm::length(grab_px - d.pixels.back()), tuning::kSlideAllowancePx + 1.0);
  EXPECT_GT(last.translation.x, 0.8);
  EXPECT_GT(free_run.steps.back().translation.x, 0.8);
}

INSTANTIATE_TEST_SUITE_P(Budgets, StepBudgetOf, ::testing::Values(2000u, 1u));

TEST(StepBudget, TheCutIsDeterministic) {
  BallDrag d;
  const Steps a = run(d, 2000), b = run(d, 2000);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].translation, b.steps[i].translation) << "step " << i;
    EXPECT_EQ(a.steps[i].cut, b.steps[i].cut) << "step " << i;
    EXPECT_EQ(a.steps[i].queries.work(), b.steps[i].queries.work()) << "step " << i;
  }
}

TEST(StepBudget, TheDefaultBudgetChangesNothingOnALightScene) {
  BallDrag d;
  const Steps none = run(d, 0), dflt = run(d, tuning::kStepWorkBudget);
  ASSERT_EQ(none.steps.size(), dflt.steps.size());
  for (std::size_t i = 0; i < none.steps.size(); ++i) {
    EXPECT_FALSE(dflt.steps[i].cut) << "step " << i;
    EXPECT_EQ(none.steps[i].translation, dflt.steps[i].translation) << "step " << i;
  }
}

// A blocked move whose rules all fail slowly (the real ToyCar's glass, stored interfering with
// the body at its frame, pushed into it: its approach, pull and deepening slide ~100k work units
// a leg along the frame before each fails, 4.8M units, ~0.4 s, in one step without a budget):
// with the budget, each step stops the rules at it and keeps the glass where it was; once the
// mouse rests, the steps at that pixel go on from where the rules got to
// (DragSession::ChainMemo) until they give the answer the unbudgeted step gives: pinned, at
// the same pose.
TEST(StepBudget, ABlockedMoveWhoseRulesOutrunTheBudgetKeepsThePoseAndGoesOnAtRest) {
  GlContext::shared_headless();
  const Scene car = load_scene(std::string(OFS_SHARED_DIR) + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
  const std::size_t glass = car.part_index("Glass");
  const Camera cam = car.cameras.front();
  const Viewport vp{800, 600};
  // The press: where a user can press the glass (as the benchmark row does).
  const std::optional<glm::dvec3> press = seen_point(car, glass, cam, vp, 7);
  ASSERT_TRUE(press);
  // Then pushed toward the bonnet 0.25 mm an event (as the benchmark row begins), each at a
  // pixel of its own.
  std::vector<glm::dvec2> px;
  for (int k = 0; k <= 6; ++k)
    px.push_back(glm::round(pixel_of(cam, vp, *press + glm::dvec3(0.0, 0.0, 0.015 * k / 60.0))));
  for (std::size_t k = 2; k < px.size(); ++k) ASSERT_NE(px[k], px[k - 1]);
  Renderer renderer(car);
  DragOptions o;
  o.technique = parse_technique("ofs");
  o.step_work_budget = 0;
  std::vector<DragStep> free_run;
  {
    DragSession s(car, renderer, glass, cam, vp, px[0], o);
    for (std::size_t i = 1; i < px.size(); ++i) free_run.push_back(s.update(px[i]));
  }
  ASSERT_TRUE(free_run[0].has(Move::Pinned)) << moves_text(free_run[0].moves);
  ASSERT_GT(free_run[0].queries.work(), 20 * tuning::kStepWorkBudget) << "the rules fail slowly here";
  o.step_work_budget = tuning::kStepWorkBudget;
  DragSession s(car, renderer, glass, cam, vp, px[0], o);
  std::vector<DragStep> kept;
  for (std::size_t i = 1; i < px.size(); ++i) kept.push_back(s.update(px[i]));
  const std::vector<DragStep> rest = s.catch_up();
  // Every step: the budget, one leg, and at most one snap onto the dyadic grid or one escape
  // past a contact (the glass's slowest: ~0.8M units).
  std::vector<DragStep> all = kept;
  all.insert(all.end(), rest.begin(), rest.end());
  for (std::size_t i = 0; i < all.size(); ++i)
    EXPECT_LE(all[i].queries.work(), 6 * tuning::kStepWorkBudget) << "step " << i << ": " << moves_text(all[i].moves);
  // While the mouse moves: the glass where it was, every step cut.
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_TRUE(ends_kept_cut(kept[i].moves)) << "step " << i << ": " << moves_text(kept[i].moves);
    EXPECT_EQ(kept[i].translation, free_run[i].translation) << "step " << i;
  }
  // At rest: the rules go on and end as without the budget, in a few steps.
  ASSERT_FALSE(rest.empty());
  EXPECT_LT(rest.size(), 40u);
  EXPECT_FALSE(rest.back().cut);
  EXPECT_TRUE(rest.back().has(Move::Pinned)) << moves_text(rest.back().moves);
  for (const DragStep& st : rest) EXPECT_EQ(st.translation, free_run.back().translation) << moves_text(st.moves);
}

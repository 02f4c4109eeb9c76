// Float-authored loose fits in general orientations (geometry/builtin/turned.h): a pin brought
// over its hole, from straight down the hole's axis and from 35 and 60 degrees off it, seats on
// the axis within the clearance with its head on the block, and no step penetrates deeper than
// the contact tolerance, by the independent Epeck reference (tests/reference/reference.h).
#include <gtest/gtest.h>

#include <cmath>

#include "drag_harness.h"
#include "geometry/builtin/scenes.h"
#include "geometry/builtin/turned.h"
#include "geometry/sanitizer.h"
#include "geometry/tolerance.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

const Viewport kVp{800, 600};
constexpr double kHeadH = 0.006;

// A camera `tilt_deg` off the hole's axis (in the turned frame), looking at the hole's mouth.
Camera turned_camera(const TurnedFitInfo& info, double tilt_deg) {
  const double t = tilt_deg * M_PI / 180.0, dist = 0.16;
  const glm::dvec3 eye = info.hole_top + info.rotation * glm::dvec3(0.0, dist * std::cos(t), dist * std::sin(t));
  Camera c = look_at(eye, info.hole_top, 30.0);
  c.up = info.rotation * (tilt_deg == 0.0 ? glm::dvec3(0, 0, -1) : glm::dvec3(0, 1, 0));
  return c;
}

struct Case {
  double tilt, clearance;
  bool chamfer;
  double turn_deg;
  glm::dvec3 turn_axis;
};

std::string name_of(const ::testing::TestParamInfo<Case>& i) {
  const Case& c = i.param;
  return "tilt" + std::to_string(int(c.tilt)) + "_clear" + std::to_string(int(std::round(c.clearance * 1000))) +
         "permil_" + (c.chamfer ? "chamfered" : "plain") + "_turn" + std::to_string(int(c.turn_deg));
}

}  // namespace

class TurnedFitDrag : public ::testing::TestWithParam<Case> {};

TEST_P(TurnedFitDrag, SeatsOnTheAxisWithinTheClearanceNeverPenetrating) {
  const Case c = GetParam();
  TurnedFitParams p;
  p.clearance = c.clearance;
  // Tessellated as a CAD export would for such a fit: the hole's chord sag below a third of the
  // clearance (else its polygon's flats would close the clearance), the pin separately.
  p.hole_segments = std::max(48, int(std::ceil(M_PI / std::acos(1.0 - c.clearance / 3.0))));
  p.pin_segments = p.hole_segments - 7;
  p.chamfer = c.chamfer;
  p.turn_deg = c.turn_deg;
  p.turn_axis = c.turn_axis;
  TurnedFitInfo info;
  Scene s = make_turned_fit(p, &info);
  const double eps = default_tolerance(s);
  const Camera cam = turned_camera(info, c.tilt);
  const glm::dvec3 head_top = info.pin_tip + (info.shaft_length + kHeadH) * info.axis;
  const glm::dvec2 press = pixel_of(cam, kVp, head_top);
  const glm::dvec2 over = pixel_of(cam, kVp, info.hole_top + (info.shaft_length + kHeadH) * info.axis);
  std::vector<glm::dvec2> path{press, over};
  if (c.tilt != 0.0) path.push_back({over.x, pixel_of(cam, kVp, info.hole_top + kHeadH * info.axis).y});
  const DragRun run = drag(s, "pin", cam, kVp, path, "ofs", 20);
  // Every step (the catch-up's after a step the work budget cut too): no penetration deeper
  // than the tolerance, by the independent reference.
  const std::size_t pin = s.part_index("pin"), block = s.part_index("block");
  const std::vector<DragStep> steps = all_steps(run);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const glm::dvec3 t = s.parts[pin].translation + steps[i].translation;
    ASSERT_NE(reference_classify(s, pin, t, {block}, eps), Relation::Penetrating) << "step " << i;
    ASSERT_NE(steps[i].relation, Relation::Penetrating) << "step " << i;
  }
  // Seated: the head on the block's top (within the tolerance) and the tip on the axis within
  // the radial clearance.
  const glm::dvec3 tip = info.pin_tip + run.final_translation;
  const double along = glm::dot(tip - info.hole_top, info.axis);
  const double off_axis = glm::length((tip - info.hole_top) - along * info.axis);
  EXPECT_NEAR(along, -info.shaft_length, 4 * eps + 1e-9) << "head not on the block";
  EXPECT_LE(off_axis, info.hole_radius - info.pin_radius * std::cos(M_PI / p.pin_segments) + 4 * eps) << "off the axis";
  EXPECT_EQ(steps.back().relation, Relation::Contact);
}

// Every third case under ASan (make test-asan): ~5x slower.
constexpr bool kSanitized = kAddressSanitizer;

std::vector<Case> turned_cases() {
  std::vector<Case> v;
  const glm::dvec3 axes[] = {{0.3, 0.2, 0.9}, {-0.7, 0.1, 0.4}, {0.5, -0.3, -0.6}};
  int k = 0;
  for (double tilt : {0.0, 35.0, 60.0})
    for (double clearance : {0.001, 0.003, 0.005})
      for (bool chamfer : {true, false}) {
        if (!chamfer && clearance == 0.003) continue;
        if (!kSanitized || k % 3 == 0) v.push_back({tilt, clearance, chamfer, 17.0 + 7.0 * (k % 3), axes[k % 3]});
        ++k;
      }
  return v;
}
INSTANTIATE_TEST_SUITE_P(Fits, TurnedFitDrag, ::testing::ValuesIn(turned_cases()), name_of);

namespace {

// builtin:turned-assembly's default camera, pin 2 dragged from its head's top, beside its block,
// across block 3 to over block 3's hole (the latency benchmark's drag): the scene, the turn and
// the run.
struct Pin2Drag {
  Scene s = make_builtin_scene("turned-assembly");
  glm::dmat3 R{1.0};
  Camera cam;
  DragRun run;
};

Pin2Drag drag_pin2_across_block3() {
  Pin2Drag d;
  TurnedFitInfo info;
  make_turned_assembly(7, {0.3, 0.2, 0.9}, 20.0, &info);
  d.R = info.rotation;
  d.cam = d.s.cameras.front();
  const glm::dvec2 press = pixel_of(d.cam, kVp, d.R * glm::dvec3(0.125, 0.056, 0.0));  // pin 2's head top
  const glm::dvec2 goal = pixel_of(d.cam, kVp, d.R * glm::dvec3(0.2, 0.056, 0.0));     // over block 3's hole
  d.run = drag(d.s, "pin-2", d.cam, kVp, {press, goal}, "ofs", kAddressSanitizer ? 10 : 40);
  return d;
}

}  // namespace

// A part slid across a float-authored tilted face seen at a grazing angle (builtin:turned-
// assembly's default camera: pin 2 from its block across block 3, the latency benchmark's drag)
// stays where the plane move puts it, under the cursor: a deepening slide held by the movement
// surface alone would skate it along that face, away from the viewer (it used to, ~14 px a
// step, with the grab point up to the slide allowance off the cursor).
TEST(TurnedAssemblyDrag, PinOnAGrazingTiltedFaceStaysUnderTheCursor) {
  const Pin2Drag d = drag_pin2_across_block3();
  const Scene& s = d.s;
  const glm::dmat3& R = d.R;
  const Camera& cam = d.cam;
  const DragRun& run = d.run;
  const std::size_t pin = s.part_index("pin-2");
  // The parts it can reach on this path (the reference's cost grows with their size).
  std::vector<std::size_t> others;
  for (const char* n : {"floor", "block-2", "block-3", "pin-3"}) others.push_back(s.part_index(n));
  const double eps = default_tolerance(s);
  const glm::dvec3 up = R * glm::dvec3(0, 1, 0);  // the blocks' tops face this way
  int on_top = 0, snapped = 0, deepened = 0;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const DragStep& st = run.steps[i];
    ASSERT_NE(reference_classify(s, pin, s.parts[pin].translation + st.translation, others, eps), Relation::Penetrating)
        << "step " << i;
    const auto plane = st.surface_face ? face_plane(s, *st.surface_face) : std::nullopt;
    if (st.mode != StepMode::Surface || !plane || glm::dot(plane->normal, up) < 0.99) continue;
    // On a block's top: no deepening along it (one may drop the pin off the top's far edge into
    // the gap between the blocks: that slide ends held by more than the top); after the paper's plane move and snap,
    // the grab point on the cursor (the cursor's pixel centre, within rounding). (A plane move
    // that crosses a neighbouring facet by its float32 rounding is an approach slide instead.)
    ++on_top;
    deepened += st.has(Move::Deepen);
    if (st.moves != std::vector<Move>{Move::Plane, Move::Snap}) continue;
    ++snapped;
    const glm::dvec2 at = pixel_of(cam, kVp, run.grab + st.translation);
    EXPECT_LE(glm::length(at - (st.pixel + glm::dvec2(0.5))), 1.0) << "step " << i;
  }
  // The tops' facets miss each other's planes by their float32 rounding (a few tolerances):
  // a plane move across them is lifted off and set down (TightFitGuide::lift_off_facets), not
  // blocked into the guidance or a pop (it was, in 30 of 120 steps: ~20 ms each).
  EXPECT_GE(snapped, on_top * 9 / 10);
  EXPECT_LE(deepened, 1 + on_top / 20) << "deepening slides on the tops (each a skate of ~14 px)";
  EXPECT_GE(on_top, int(run.steps.size()) / 2) << "most steps slide on the blocks' tops";
}

// On the same path, a step that rests the pin on a block's top with nothing but that top's
// facets within the slide's reach is the paper's move and snap: the snap's time of impact and
// no deepening slide (it could only skate along the top: TightFitGuide::skate_only). It used to
// try one in every such step, two more times of impact each.
TEST(TurnedAssemblyDrag, OnABareTopAStepIsTheMoveAndTheSnap) {
  const DragRun run = drag_pin2_across_block3().run;
  int snapped = 0, snap_only = 0;
  for (const DragStep& st : run.steps) {
    if (st.moves != std::vector<Move>{Move::Plane, Move::Snap}) continue;
    ++snapped;
    snap_only += st.queries.toi + st.queries.toi_memo == 1;  // one time of impact asked
  }
  EXPECT_GE(snapped, int(run.steps.size()) / 2);
  // On the old code none. On this path most top steps have something within the slide's reach
  // (pin 3 standing in block 3, a top's edge with the next block's side, a hole: the deepening
  // is tried there), or cross a facet (lifted off and set down: one time of impact more); about
  // a fifth are on the bare middle of a top.
  EXPECT_GE(snap_only, snapped / 5);
}

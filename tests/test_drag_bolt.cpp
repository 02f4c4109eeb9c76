// The tight fit: a bolt brought over its hole is guided in by the exact core (a chamfer's
// work) and ends seated on the hole's axis, from a straight-down and from oblique views.
#include <gtest/gtest.h>

#include <cmath>

#include "drag_harness.h"
#include "geometry/builtin/params.h"

using namespace ofs;
using namespace ofs::testing;
using namespace ofs::builtin;

namespace {

const Viewport kVp{800, 600};

// A camera `tilt_deg` off the hole's (vertical) axis, looking at the plate's top at the hole.
Camera bolt_camera(double tilt_deg) {
  const double t = tilt_deg * M_PI / 180.0, dist = 0.16;
  Camera c =
      look_at({0.0, kPlateThickness + dist * std::cos(t), dist * std::sin(t)}, {0.0, kPlateThickness, 0.0}, 30.0);
  if (tilt_deg == 0.0) c.up = {0, 0, -1};
  return c;
}

struct BoltRun {
  DragRun run;
  bool ever_penetrating = false;
};

// Press on the head's top, bring the head's centre to within `offset_px` of the hole's centre
// on screen; for oblique views, then down on screen to where the seated head shows.
BoltRun drag_bolt(Scene& s, const Camera& cam, glm::dvec2 offset_px, bool then_down) {
  const glm::dvec3 head_top{kBoltStartX, kBoltStartY + kShaftLength + kHeadHeight, kBoltStartZ};
  const glm::dvec2 press = pixel_of(cam, kVp, head_top);
  const glm::dvec2 target = pixel_of(cam, kVp, {kHoleX, head_top.y, kHoleZ}) + offset_px;
  std::vector<glm::dvec2> path{press, target};
  if (then_down) {
    const glm::dvec2 seated = pixel_of(cam, kVp, {kHoleX, head_top.y - kShaftLength, kHoleZ});
    path.push_back({target.x, seated.y + offset_px.y});
  }
  BoltRun r;
  r.run = drag(s, "bolt", cam, kVp, path, "ofs", 20);
  for (const DragStep& st : r.run.steps)
    r.ever_penetrating = r.ever_penetrating || st.relation == Relation::Penetrating;
  return r;
}

void expect_seated(const BoltRun& r, bool tight) {
  const glm::dvec3 t = r.run.final_translation;
  EXPECT_FALSE(r.ever_penetrating);
  EXPECT_EQ(r.run.steps.back().relation, Relation::Contact);
  EXPECT_EQ(t.y, -kShaftLength) << "head not on the plate";
  const double off_axis = std::hypot(kBoltStartX + t.x - kHoleX, kBoltStartZ + t.z - kHoleZ);
  if (tight) {
    EXPECT_LE(off_axis, 1e-9);
  } else {
    EXPECT_LE(off_axis, kLooseHoleRadius - kBoltRadius + 1e-9);  // vertices sit on the 2^-32 m grid
  }
}

}  // namespace

class BoltTightFit : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(BoltTightFit, SeatsOnTheAxis) {
  auto [tilt, dx, dy] = GetParam();
  Scene s = make_builtin_scene("bolt-plate");
  BoltRun r = drag_bolt(s, bolt_camera(tilt), {dx, dy}, tilt != 0.0);
  expect_seated(r, true);
}

TEST_P(BoltTightFit, LooseSeatsWithinTheClearance) {
  auto [tilt, dx, dy] = GetParam();
  Scene s = make_builtin_scene("bolt-plate-loose");
  BoltRun r = drag_bolt(s, bolt_camera(tilt), {dx, dy}, tilt != 0.0);
  expect_seated(r, false);
}

// Straight down the hole's axis, 35 and 60 degrees off it; on the axis and 3 px off it in
// eight directions on screen (the cursor then ends 3 px off the seated head as well).
std::vector<std::tuple<double, double, double>> views_and_offsets() {
  std::vector<std::tuple<double, double, double>> v;
  for (double tilt : {0.0, 35.0, 60.0}) {
    v.emplace_back(tilt, 0.0, 0.0);
    for (int k = 0; k < 8; ++k)
      v.emplace_back(tilt, std::round(30.0 * std::cos(k * M_PI / 4.0)) / 10.0,
                     std::round(30.0 * std::sin(k * M_PI / 4.0)) / 10.0);
  }
  return v;
}
INSTANTIATE_TEST_SUITE_P(Views, BoltTightFit, ::testing::ValuesIn(views_and_offsets()));

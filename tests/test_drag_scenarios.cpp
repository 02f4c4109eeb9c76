// Every step of every paper scenario (src/core/scenarios: Figures 1-3 and 5, the bolt from
// three views, the chair assembly), replayed as the task benchmark does it (30 events between
// the scenario's points): never Penetrating under `ofs` and `visible`.
#include <gtest/gtest.h>

#include "drag_harness.h"

using namespace ofs;
using namespace ofs::testing;

class EveryScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenario, OfsAndVisibleNeverPenetrate) {
  const Viewport vp{800, 600};
  for (const Scenario& sc : paper_scenarios()) {
    if (sc.name != GetParam()) continue;
    for (const char* technique : {"ofs", "visible"}) {
      Scene s = sc.scene();
      const Camera cam = sc.camera(s);
      const DragRun r = drag(s, sc.part, cam, vp, scenario_pixels(sc, s, cam, vp), technique, 30);
      ASSERT_FALSE(r.steps.empty());
      for (const DragStep& st : r.steps)
        EXPECT_NE(st.relation, Relation::Penetrating)
            << sc.name << " " << technique << " at pixel (" << st.pixel.x << "," << st.pixel.y << ")";
    }
  }
}

std::vector<std::string> scenario_names() {
  std::vector<std::string> v;
  for (const Scenario& sc : paper_scenarios()) v.push_back(sc.name);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Paper, EveryScenario, ::testing::ValuesIn(scenario_names()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

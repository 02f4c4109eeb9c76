// The paper's scenarios replayed step by step must stay what they are, bit for bit: every
// step's translation (hex doubles), mode, surface, exact relation, moves and cut of each
// scenario under the OFS, visible and mouse-ray techniques (the events `ofs demo` and the
// replay give the session), compared with tests/data/golden/paper_replays.txt. A change that
// means to move a part differently regenerates it: OFS_WRITE_GOLDEN=1 ./test_replay_golden.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "drag_harness.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

const std::filesystem::path kGolden =
    std::filesystem::path(OFS_SOURCE_DIR) / "tests" / "data" / "golden" / "paper_replays.txt";

std::string hex(const glm::dvec3& v) {
  char b[128];
  std::snprintf(b, sizeof b, "%a,%a,%a", v.x, v.y, v.z);
  return b;
}

std::string step_line(const DragStep& st) {
  std::ostringstream o;
  o << st.pixel.x << "," << st.pixel.y << " t " << hex(st.translation) << " " << to_string(st.mode) << " face "
    << (st.surface_face ? long(*st.surface_face) : -1L) << " " << to_string(st.relation) << " [" << moves_text(st.moves)
    << "]" << (st.cut ? " cut" : "");
  return o.str();
}

// Every scenario with every surface technique: 30 events between the scenario's points, as
// `ofs demo` and the task benchmark give them, then the catch-up of a cut last step.
std::vector<std::string> replay_all() {
  const Viewport vp{800, 600};
  std::vector<std::string> lines;
  for (const Scenario& sc : paper_scenarios())
    for (const char* technique : {"ofs", "visible", "mouse-ray"}) {
      Scene scene = sc.scene();
      const Camera cam = sc.camera(scene);
      const std::vector<glm::dvec2> keys = scenario_pixels(sc, scene, cam, vp);
      DragOptions o;
      o.technique = parse_technique(technique);
      lines.push_back("scenario " + sc.name + " " + technique);
      const DragRun run = drag_with(scene, sc.part, cam, vp, keys, o, 30);
      for (const DragStep& st : all_steps(run)) lines.push_back(step_line(st));
    }
  return lines;
}

}  // namespace

TEST(ReplayGolden, ThePapersScenariosReplayBitForBitAsRecorded) {
  const std::vector<std::string> now = replay_all();
  if (std::getenv("OFS_WRITE_GOLDEN")) {
    std::filesystem::create_directories(kGolden.parent_path());
    std::ofstream out(kGolden);
    for (const std::string& l : now) out << l << "\n";
    GTEST_SKIP() << "wrote " << kGolden;
  }
  std::ifstream in(kGolden);
  ASSERT_TRUE(in) << "missing " << kGolden;
  std::vector<std::string> recorded;
  for (std::string l; std::getline(in, l);) recorded.push_back(l);
  ASSERT_GT(recorded.size(), 100u);
  std::string scenario;
  for (std::size_t i = 0; i < std::min(now.size(), recorded.size()); ++i) {
    if (recorded[i].rfind("scenario ", 0) == 0) scenario = recorded[i];
    ASSERT_EQ(now[i], recorded[i]) << "line " << i + 1 << " of " << kGolden << " (" << scenario << ")";
  }
  EXPECT_EQ(now.size(), recorded.size());
}

// ofs-viewer's drag under the step work budget (DragOptions::step_work_budget), driven for real
// under xvfb-run (tests/test_viewer_harness.h): with --step-budget 1 every step's guidance is
// cut; while the mouse rests the viewer goes on at the same pixel (each such step is in the
// moved line's path as a repeated pixel), the release waits for the part to catch up, and
// `ofs replay` with that path and budget reproduces the drag exactly. The final pose never
// penetrates, by the independent reference (tests/reference/reference.h).
// Skipped (with a message) where xvfb-run or xdotool is missing.
#include "tests/test_viewer_harness.h"

#include "geometry/builtin/curved.h"
#include "geometry/tolerance.h"
#include "tests/reference/reference.h"

namespace {

using namespace ofs_viewer_test;

std::string camera_arg(const ofs::Camera& c) {
  char s[512];
  std::snprintf(s, sizeof s, "eye=%.17g,%.17g,%.17g target=%.17g,%.17g,%.17g up=%.17g,%.17g,%.17g fov=%.17g", c.eye.x,
                c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, c.fov_deg);
  return s;
}

// Tokens "X,Y" of a moved line's path.
std::vector<std::string> path_points(const std::string& path) {
  std::istringstream in(path);
  std::vector<std::string> v;
  for (std::string t; in >> t;) v.push_back(t);
  return v;
}

}  // namespace

TEST(ViewerBudget, ACutDragGoesOnWhileTheMouseRestsAndReplaysExactly) {
  REQUIRE_X_TOOLS();
  TempDir dir("step-budget");
  const fs::path doc = dir.path / "terrain.gltf";
  const ofs::Scene generated = ofs::make_terrain_scene(24, "ball", 1200);
  ofs::save_scene(generated, doc.string());
  const ofs::Scene scene = ofs::load_scene(doc.string());
  const ofs::Viewport vp{960, 640};
  // Looking at the ball from above and in front (the panel covers the window's left side).
  const ofs::Bounds bb = scene.part_bounds(scene.part_index("mover"));
  ofs::Camera cam;
  cam.target = bb.center();
  cam.eye = bb.center() + glm::dvec3(0.0, 0.8, 0.9);
  cam.up = {0, 1, 0};
  cam.fov_deg = 45;
  const std::string camera = camera_arg(cam);
  const glm::dvec2 press = part_pixel(scene, "mover", cam, vp);
  // Pressed on the ball's top, moved 8 px at a time, then held still for a second, released.
  std::ostringstream body;
  body << "xdotool mousemove " << press.x << " " << press.y << "; sleep 0.3\n"
       << "xdotool mousedown 1; sleep 0.3\n";
  for (int i = 1; i <= 8; ++i) body << "xdotool mousemove " << press.x + 8 * i << " " << press.y << "; sleep 0.05\n";
  body << "sleep 1; xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
       << "xdotool key ctrl+q; sleep 0.5; xdotool key d\n";
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --step-budget 1 --camera '" + camera + "'", body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const auto m = parse_moved(s.out);
  ASSERT_TRUE(m) << s.out;
  EXPECT_NE(s.out.find(" step-budget 1"), std::string::npos) << s.out;
  // The steps while the mouse rested: the same pixel again in the path.
  const std::vector<std::string> pts = path_points(m->path);
  int repeats = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) repeats += pts[i] == pts[i - 1];
  EXPECT_GE(repeats, 1) << m->path;
  EXPECT_GT(m->translation.x, 0.02);  // it went right
  // Never penetrating at the end, by the reference.
  const std::size_t ball = scene.part_index("mover"), terrain = scene.part_index("terrain");
  EXPECT_NE(ofs::reference_classify(scene, ball, scene.parts[ball].translation + m->translation, {terrain},
                                    ofs::default_tolerance(scene)),
            ofs::Relation::Penetrating);
  // The replay of that path with the same budget ends where the viewer's drag did, exactly.
  const std::string cmd = replay_command(doc, "mover", *m, "--step-budget 1");
  const auto [out, status] = capture(cmd);
  ASSERT_EQ(status, 0) << out;
  const json j = json::parse(out);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j["final"]["translation"][k].get<double>(), m->translation[k]) << k;
  int cuts = 0;
  for (const auto& st : j["steps"]) cuts += st["cut"].get<bool>();
  EXPECT_GE(cuts, 1);
}

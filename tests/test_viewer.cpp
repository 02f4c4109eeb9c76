// ofs-viewer driven for real: under xvfb-run, xdotool presses on a part, drags, releases and
// saves; the saved pose must be bit for bit what `ofs replay` gives for the same path, camera
// and viewport size; undo / redo restore and reapply it exactly; saved files pass the Khronos
// glTF-Validator; bad files are reported and the viewer keeps running.
// Skipped (with a message) where xvfb-run or xdotool is missing; they are installed by
// scripts/install-deps.sh, so CI runs these tests.
#include "tests/test_viewer_harness.h"

namespace {

using namespace ofs_viewer_test;

const char* kCamera = "eye=1.5,1.9,2.5 target=0,0.15,-0.1 up=0,1,0 fov=45";

TEST(Viewer, DragSaveUndoRedoMatchReplay) {
  REQUIRE_X_TOOLS();
  TempDir dir("drag");
  const fs::path orig = dir.path / "orig.gltf", doc = dir.path / "chair.gltf";
  const ofs::Scene scene = export_builtin("chair-assembly", orig, doc);
  ASSERT_FALSE(scene.parts.empty());
  const ofs::Viewport vp{960, 640};
  const glm::dvec2 press = part_pixel(scene, "seat", ofs::parse_camera(kCamera), vp);

  std::string body = drag_lines(press, {-7, 4}, 14, true);
  body += "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1\n";
  body += "xdotool key ctrl+z; wait_for 'ofs-viewer: undo'\n" + save_as_lines(dir.path / "undone.gltf", 2);
  body += "xdotool key ctrl+y; wait_for 'ofs-viewer: redo'\n" + save_as_lines(dir.path / "redone.gltf", 3);
  body += "xdotool key ctrl+q\n";
  const Session s = run_viewer(dir.path,
                               "'" + doc.string() + "' --size 960x640 --camera '" + kCamera + "' --screenshot '" +
                                   (dir.path / "drag.png").string() + "'",
                               body);
  ASSERT_EQ(s.status, 0) << s.out << s.err;

  // The drag, as the viewer reports it: the seat moved, along the path xdotool drove.
  const auto moved = parse_moved(s.out);
  ASSERT_TRUE(moved) << s.out;
  EXPECT_EQ(moved->part, "seat");
  EXPECT_EQ(moved->size, "960x640");
  EXPECT_EQ(moved->replayable, "yes");
  EXPECT_EQ(moved->path.substr(0, moved->path.find(' ')),
            std::to_string(int(press.x)) + "," + std::to_string(int(press.y)));
  EXPECT_GT(std::count(moved->path.begin(), moved->path.end(), ' '), 8) << moved->path;
  EXPECT_GT(glm::length(moved->translation), 0.01);
  EXPECT_EQ(ofs::parse_camera(moved->camera).eye, ofs::parse_camera(kCamera).eye);

  // ofs replay of the same path, camera and size gives the same translation, bit for bit, and
  // the same saved node.
  const json r = replay(dir.path, orig, *moved, dir.path / "replay.gltf");
  ASSERT_TRUE(r.contains("final")) << r.dump();
  EXPECT_EQ(r["final"]["translation"][0].get<double>(), moved->translation.x);
  EXPECT_EQ(r["final"]["translation"][1].get<double>(), moved->translation.y);
  EXPECT_EQ(r["final"]["translation"][2].get<double>(), moved->translation.z);
  EXPECT_FALSE(r["final"]["penetrating"].get<bool>());
  const json saved = node_named(doc, "seat");
  ASSERT_FALSE(saved.is_null());
  EXPECT_EQ(saved, node_named(dir.path / "replay.gltf", "seat"));
  EXPECT_NE(saved, node_named(orig, "seat"));

  // Undo restores the start pose exactly; redo reapplies the move exactly.
  EXPECT_EQ(node_named(dir.path / "undone.gltf", "seat"), node_named(orig, "seat"));
  EXPECT_EQ(node_named(dir.path / "redone.gltf", "seat"), saved);
  EXPECT_NE(s.out.find("ofs-viewer: undo move 'seat' translation 0,0,0"), std::string::npos) << s.out;
  // Every other node is untouched.
  for (const char* other : {"floor", "base", "post", "backrest"})
    EXPECT_EQ(node_named(doc, other), node_named(orig, other)) << other;
  // Saves edit the document held in memory: no hidden copy of the original beside it.
  for (const auto& e : fs::directory_iterator(dir.path))
    EXPECT_EQ(e.path().filename().string().find(".ofs-viewer-"), std::string::npos) << e.path();

  expect_not_blank(dir.path / "drag.png");
  if (!validator_installed()) {
    std::cout << "[ NOTE ] glTF-Validator not installed (npm install --prefix tools); files not validated\n";
  } else {
    for (const char* f : {"chair.gltf", "undone.gltf", "redone.gltf"})
      EXPECT_EQ(validator_problem(dir.path / f), "") << f;
  }
}

TEST(Viewer, FourViewDragInTopViewRotateAndQuitAsks) {
  REQUIRE_X_TOOLS();
  TempDir dir("four");
  const fs::path orig = dir.path / "orig.gltf", doc = dir.path / "chair.gltf";
  const ofs::Scene scene = export_builtin("chair-assembly", orig, doc);
  ASSERT_FALSE(scene.parts.empty());
  // The top view's camera depends only on the scene and the window size: a first run reads it
  // from the viewer's output, and the press on the seat is computed from it.
  Session probe = run_viewer(dir.path, "'" + doc.string() + "' --size 960x640 --four-view", "xdotool key ctrl+q\n");
  ASSERT_EQ(probe.status, 0) << probe.out << probe.err;
  const std::string top = view_camera(probe.out, "top");
  ASSERT_FALSE(top.empty()) << probe.out;
  const glm::dvec2 press = part_pixel(scene, "seat", ofs::parse_camera(top), {480, 320});

  std::string body = drag_lines(press, {-5, -3}, 10, false);
  body += "xdotool key r; sleep 0.5\n";  // a quarter turn about Y (or a refusal), undone next
  body += "xdotool key ctrl+z; wait_count 'ofs-viewer: undo' 1\n";
  body += "xdotool key Tab; sleep 0.3; xdotool key Tab; sleep 0.3\n";
  body += "xdotool key ctrl+q; sleep 0.6; xdotool key d\n";  // unsaved changes: asks; D quits without saving
  const Session s = run_viewer(dir.path, "'" + doc.string() + "' --size 960x640 --four-view", body);
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const auto moved = parse_moved(s.out);
  ASSERT_TRUE(moved) << s.out << s.err;
  EXPECT_EQ(moved->view, "top");
  EXPECT_EQ(moved->size, "480x320");
  EXPECT_EQ(moved->camera, top);
  const json r = replay(dir.path, orig, *moved, dir.path / "replay.gltf");
  ASSERT_TRUE(r.contains("final")) << r.dump();
  EXPECT_EQ(r["final"]["translation"][0].get<double>(), moved->translation.x);
  EXPECT_EQ(r["final"]["translation"][1].get<double>(), moved->translation.y);
  EXPECT_EQ(r["final"]["translation"][2].get<double>(), moved->translation.z);
  // The turn was either made (and then undone) or refused with a message.
  const bool turned = s.out.find("ofs-viewer: rotated 'seat'") != std::string::npos;
  const bool refused = s.err.find("would penetrate") != std::string::npos;
  EXPECT_TRUE(turned || refused) << s.out << s.err;
  if (turned) {
    EXPECT_NE(s.out.find("ofs-viewer: undo rotate 'seat'"), std::string::npos) << s.out;
  }
  // Quit without saving left the file as it was.
  EXPECT_EQ(read_text(doc), read_text(orig));
}

TEST(Viewer, BadFilesAreReportedAndTheViewerKeepsRunning) {
  REQUIRE_X_TOOLS();
  TempDir dir("bad");
  const fs::path bad = dir.path / "bad.gltf", good = dir.path / "good.gltf";
  std::ofstream(bad) << "{ \"asset\": { \"version\": \"2.0\" }, \"nodes\": [ { \"mesh\": 7 } ]";  // truncated JSON
  ASSERT_EQ(capture("'" + std::string(OFS_CLI) + "' export builtin:blocks '" + good.string() + "'").second, 0);
  std::string body;
  body += "sleep 0.3; xdotool key ctrl+o; sleep 0.4; xdotool type --delay 10 '" + good.string() +
          "'; xdotool key Return; wait_for 'ofs-viewer: opened'\n";
  body += "xdotool key ctrl+o; sleep 0.4; xdotool key ctrl+a; xdotool type --delay 10 '" + bad.string() +
          "'; xdotool key Return; wait_for 'keeping'\n";
  body += "xdotool key F12; wait_for 'ofs-viewer: screenshot'\n";
  body += "xdotool key ctrl+q\n";
  const Session s = run_viewer(
      dir.path, "'" + bad.string() + "' --size 800x600 --screenshot '" + (dir.path / "bad.png").string() + "'", body);
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  // Two errors, each one line naming the file: at start (no scene yet), and when opened over
  // the good scene, which is kept.
  std::istringstream lines(s.err);
  std::vector<std::string> errs;
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("ofs-viewer: ", 0) == 0) errs.push_back(l);  // (libraries may add their own lines)
  ASSERT_EQ(errs.size(), 2u) << s.err << s.out;
  for (const auto& l : errs) EXPECT_EQ(l.rfind("ofs-viewer: " + bad.string() + ": ", 0), 0u) << l;
  EXPECT_NE(errs[1].find("(keeping " + good.string() + ")"), std::string::npos) << errs[1];
  EXPECT_NE(s.out.find("ofs-viewer: ready (no scene"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("ofs-viewer: opened " + good.string()), std::string::npos) << s.out;
  expect_not_blank(dir.path / "bad.png");
}

TEST(Viewer, BadOptionsAndNoDisplayExitTwoWithOneLine) {
  ASSERT_TRUE(fs::exists(kViewer)) << kViewer << " is not built";
  auto one_line = [](const std::string& args, const std::string& word) {
    const auto [err, status] =
        capture("env -u DISPLAY -u WAYLAND_DISPLAY '" + kViewer.string() + "' " + args + " 2>&1");
    EXPECT_EQ(status, 2) << args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    EXPECT_EQ(err.rfind("ofs-viewer: ", 0), 0u) << err;
    EXPECT_NE(err.find(word), std::string::npos) << args << ": " << err;
  };
  one_line("--size 0x600", "--size");
  one_line("--camera 'eye=0,0,0 target=0,0,0 up=0,1,0 fov=45'", "--camera");
  one_line("--technique sideways", "--technique");
  one_line("--bogus", "--bogus");
  one_line("--mates maybe", "--mates: 'maybe' is not on or off");
  one_line("--keep-clearance -1", "--keep-clearance: '-1' must be a finite length >= 0");
  one_line("a.gltf b.gltf", "b.gltf");
  one_line("", "cannot open a window");
}

}  // namespace

// ofs-viewer driven for real: under xvfb-run, xdotool presses on a part, drags, releases and
// saves; the saved pose must be bit for bit what `ofs replay` gives for the same path, camera
// and viewport size; undo / redo restore and reapply it exactly; saved files pass the Khronos
// glTF-Validator; bad files are reported and the viewer keeps running.
// Skipped (with a message) where xvfb-run or xdotool is missing; they are installed by
// scripts/install-deps.sh, so CI runs these tests.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "geometry/camera.h"
#include "geometry/scene_io.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kViewer = fs::path(OFS_CLI).parent_path() / "ofs-viewer";
const char* kCamera = "eye=1.5,1.9,2.5 target=0,0.15,-0.1 up=0,1,0 fov=45";

bool have(const std::string& tool) { return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0; }

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int exit_status(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : -1; }

// stdout of a shell command, and its exit status.
std::pair<std::string, int> capture(const std::string& cmd) {
  std::string out;
  FILE* f = ::popen(cmd.c_str(), "r");
  if (!f) return {out, -1};
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  return {out, exit_status(::pclose(f))};
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name) {
    path = fs::temp_directory_path() / ("ofs_viewer_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct Session {
  int status = -1;  // the viewer's exit status
  std::string out, err;
};

// Runs the viewer with `args` under xvfb-run (1280x800 screen) in `dir`, waits for its
// "ready" line, runs `body` (shell lines using xdotool and the helpers wait_for PATTERN and
// wait_count PATTERN N, which follow the viewer's stdout and stderr) and waits for it to exit.
Session run_viewer(const fs::path& dir, const std::string& args, const std::string& body) {
  std::ofstream(dir / "session.sh") << "cd '" << dir.string() << "'\n"
      << "'" << kViewer.string() << "' " << args << " > out.txt 2> err.txt &\n"
      << "P=$!\n"
      << "wait_count() { for i in $(seq 400); do [ $(cat out.txt err.txt | grep -c -- \"$1\") -ge $2 ] && return 0;"
         " sleep 0.05; done; echo \"session: timed out waiting for '$1' x$2\" >> err.txt; return 1; }\n"
      << "wait_for() { wait_count \"$1\" 1; }\n"
      << "wait_for 'ofs-viewer: ready' || { kill $P; wait $P; echo 99 > status.txt; exit 0; }\n"
      << body << "\n"
      << "for i in $(seq 200); do kill -0 $P 2>/dev/null || break; sleep 0.05; done\n"
      << "kill $P 2>/dev/null\n"
      << "wait $P; echo $? > status.txt\n";
  const std::string cmd = "timeout 150 xvfb-run -a -s '-screen 0 1280x800x24' bash '" + (dir / "session.sh").string() +
                          "' > '" + (dir / "xvfb.txt").string() + "' 2>&1";
  std::system(cmd.c_str());
  Session s;
  s.out = read_text(dir / "out.txt");
  s.err = read_text(dir / "err.txt");
  std::istringstream(read_text(dir / "status.txt")) >> s.status;
  return s;
}

// The pixel of the top centre of part `name` of `scene` seen by `camera` in `vp`.
glm::dvec2 part_pixel(const ofs::Scene& scene, const std::string& name, const ofs::Camera& camera,
                      const ofs::Viewport& vp) {
  const ofs::Bounds b = scene.part_bounds(scene.part_index(name));
  const glm::dvec3 p = camera.project(vp, {b.center().x, b.max.y, b.center().z});
  return glm::floor(glm::dvec2(p));
}

// Press at p, move by `step` `n` times, (screenshot while held), release.
std::string drag_lines(glm::dvec2 p, glm::dvec2 step, int n, bool screenshot) {
  std::ostringstream s;
  s << "xdotool mousemove " << p.x << " " << p.y << "; sleep 0.3\n"
    << "xdotool mousedown 1; sleep 0.3\n";
  for (int i = 1; i <= n; ++i)
    s << "xdotool mousemove " << p.x + i * step.x << " " << p.y + i * step.y << "; sleep 0.04\n";
  if (screenshot) s << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n";
  s << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n";
  return s.str();
}

std::string save_as_lines(const fs::path& file, int nth_save) {
  return "xdotool key ctrl+shift+s; sleep 0.5; xdotool key ctrl+a; xdotool type --delay 10 '" + file.string() +
         "'; xdotool key Return; wait_count 'ofs-viewer: saved' " + std::to_string(nth_save) + "\n";
}

// The viewer's line for a finished drag.
struct Moved {
  std::string part, technique, view, size, camera, path, replayable;
  glm::dvec3 translation{0.0};
};

std::optional<Moved> parse_moved(const std::string& out) {
  static const std::regex re(
      "ofs-viewer: moved part \"([^\"]+)\" technique (\\S+) collision \\S+ view (\\S+) size (\\S+) camera \"([^\"]+)\""
      " path \"([^\"]+)\" replayable (\\S+) translation (\\S+),(\\S+),(\\S+)");
  std::smatch m;
  if (!std::regex_search(out, m, re)) return std::nullopt;
  Moved r{m[1], m[2], m[3], m[4], m[5], m[6], m[7]};
  r.translation = {std::strtod(m[8].str().c_str(), nullptr), std::strtod(m[9].str().c_str(), nullptr),
                   std::strtod(m[10].str().c_str(), nullptr)};
  return r;
}

std::string view_camera(const std::string& out, const std::string& view) {
  std::smatch m;
  const std::regex re("ofs-viewer: view " + view + " camera \"([^\"]+)\"");
  return std::regex_search(out, m, re) ? m[1].str() : "";
}

// `ofs replay` of the same drag: its JSON, and the scene it saves.
json replay(const fs::path& dir, const fs::path& scene, const Moved& m, const fs::path& save) {
  const std::string cmd = "'" + std::string(OFS_CLI) + "' replay '" + scene.string() + "' --part '" + m.part +
                          "' --technique " + m.technique + " --size " + m.size + " --camera '" + m.camera +
                          "' --path '" + m.path + "' --save '" + save.string() + "' --json '" +
                          (dir / "replay.json").string() + "'";
  const auto [out, status] = capture(cmd + " 2>&1");
  EXPECT_EQ(status, 0) << cmd << "\n" << out;
  return json::parse(read_text(dir / "replay.json"), nullptr, false);
}

json node_named(const fs::path& gltf, const std::string& name) {
  const json doc = json::parse(read_text(gltf), nullptr, false);
  if (doc.is_discarded() || !doc.contains("nodes")) return nullptr;
  for (const auto& n : doc["nodes"])
    if (n.value("name", "") == name) {
      json t = n;
      t.erase("mesh");
      return t;
    }
  return nullptr;
}

// The Khronos validator through tools/validate-gltf.js: "" when the file has 0 errors, else why.
std::string validator_problem(const fs::path& file) {
  const auto [out, status] =
      capture("node '" + std::string(OFS_SOURCE_DIR) + "/tools/validate-gltf.js' '" + file.string() + "' 2>&1");
  if (status == 0 && out.rfind("errors 0 ", 0) == 0) return "";
  return out.empty() ? "validator exit " + std::to_string(status) : out;
}

bool validator_installed() {
  return have("node") && fs::exists(fs::path(OFS_SOURCE_DIR) / "tools/node_modules/gltf-validator/package.json");
}

// Not blank: many colours, and much of the window differs from its most common colour.
void expect_not_blank(const fs::path& png) {
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(png.string().c_str(), &w, &h, &n, 4);
  ASSERT_NE(px, nullptr) << png;
  std::map<std::uint32_t, std::size_t> count;
  for (int i = 0; i < w * h; ++i) {
    std::uint32_t c = px[4 * i] | px[4 * i + 1] << 8 | px[4 * i + 2] << 16;
    ++count[c];
  }
  stbi_image_free(px);
  std::size_t most = 0;
  for (auto& [c, k] : count) most = std::max(most, k);
  EXPECT_GT(count.size(), 50u) << png;
  EXPECT_LT(double(most), 0.8 * w * h) << png;
}

#define REQUIRE_X_TOOLS()                                                                       \
  do {                                                                                          \
    if (!have("xvfb-run") || !have("xdotool")) GTEST_SKIP() << "xvfb-run / xdotool not installed"; \
    ASSERT_TRUE(fs::exists(kViewer)) << kViewer << " is not built";                              \
  } while (0)

TEST(Viewer, DragSaveUndoRedoMatchReplay) {
  REQUIRE_X_TOOLS();
  TempDir dir("drag");
  const fs::path orig = dir.path / "orig.gltf", doc = dir.path / "chair.gltf";
  ASSERT_EQ(capture("'" + std::string(OFS_CLI) + "' export builtin:chair-assembly '" + orig.string() + "'").second, 0);
  fs::copy_file(orig, doc);
  const ofs::Scene scene = ofs::load_scene(orig.string());
  const ofs::Viewport vp{960, 640};
  const glm::dvec2 press = part_pixel(scene, "seat", ofs::parse_camera(kCamera), vp);

  std::string body = drag_lines(press, {-7, 4}, 14, true);
  body += "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1\n";
  body += "xdotool key ctrl+z; wait_for 'ofs-viewer: undo'\n" + save_as_lines(dir.path / "undone.gltf", 2);
  body += "xdotool key ctrl+y; wait_for 'ofs-viewer: redo'\n" + save_as_lines(dir.path / "redone.gltf", 3);
  body += "xdotool key ctrl+q\n";
  const Session s = run_viewer(dir.path, "'" + doc.string() + "' --size 960x640 --camera '" + kCamera +
                                             "' --screenshot '" + (dir.path / "drag.png").string() + "'",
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
  // The copy of the original that saves over it edit is gone after quitting.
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
  ASSERT_EQ(capture("'" + std::string(OFS_CLI) + "' export builtin:chair-assembly '" + orig.string() + "'").second, 0);
  fs::copy_file(orig, doc);
  const ofs::Scene scene = ofs::load_scene(orig.string());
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
  const Session s = run_viewer(dir.path, "'" + bad.string() + "' --size 800x600 --screenshot '" +
                                             (dir.path / "bad.png").string() + "'",
                               body);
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
    const auto [err, status] = capture("env -u DISPLAY -u WAYLAND_DISPLAY '" + kViewer.string() + "' " + args + " 2>&1");
    EXPECT_EQ(status, 2) << args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    EXPECT_EQ(err.rfind("ofs-viewer: ", 0), 0u) << err;
    EXPECT_NE(err.find(word), std::string::npos) << args << ": " << err;
  };
  one_line("--size 0x600", "--size");
  one_line("--camera 'eye=0,0,0 target=0,0,0 up=0,1,0 fov=45'", "--camera");
  one_line("--technique sideways", "--technique");
  one_line("--bogus", "--bogus");
  one_line("a.gltf b.gltf", "b.gltf");
  one_line("", "cannot open a window");
}

}  // namespace

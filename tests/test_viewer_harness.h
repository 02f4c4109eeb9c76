// The harness of the viewer tests (tests/test_viewer*.cpp): runs the real ofs-viewer under
// xvfb-run with a shell script that drives it with xdotool and follows its stdout / stderr
// lines, parses its "moved part" line, replays drags with `ofs replay`, reads saved nodes,
// runs the Khronos glTF-Validator and checks screenshots. Include once per test program (it
// holds stb_image's implementation).
#pragma once
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "geometry/camera.h"
#include "geometry/io/scene_io.h"
#include "gltf_validator.h"
#include "shell.h"
#include "src/core/scenarios.h"

namespace ofs_viewer_test {

namespace fs = std::filesystem;
using nlohmann::json;

inline const fs::path kViewer = fs::path(OFS_CLI).parent_path() / "ofs-viewer";

inline bool have(const std::string& tool) {
  return std::system(("command -v " + tool + " >/dev/null 2>&1").c_str()) == 0;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A vector with every digit, as the viewer and `ofs replay` print and read them.
inline std::string vec(const glm::dvec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x << "," << v.y << "," << v.z;
  return s.str();
}

// A camera as --camera takes it.
inline std::string camera_text(const ofs::Camera& c) {
  return "eye=" + vec(c.eye) + " target=" + vec(c.target) + " up=" + vec(c.up) + " fov=" + std::to_string(c.fov_deg);
}

using ofs::testing::capture;
using ofs::testing::exit_status;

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
inline Session run_viewer(const fs::path& dir, const std::string& args, const std::string& body) {
  std::ofstream(dir / "session.sh")
      << "cd '" << dir.string() << "'\n"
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

// builtin:NAME exported as glTF to `orig`, and a copy at `doc` (the file a viewer session
// edits, orig staying as written); the scene as loaded from orig. Fails the test (and returns
// an empty scene) if the export does.
inline ofs::Scene export_builtin(const std::string& name, const fs::path& orig, const fs::path& doc) {
  const auto [out, status] =
      capture("'" + std::string(OFS_CLI) + "' export builtin:" + name + " '" + orig.string() + "'");
  EXPECT_EQ(status, 0) << out;
  if (status != 0) return ofs::Scene{};
  fs::copy_file(orig, doc);
  return ofs::load_scene(orig.string());
}

// The pixel of the top centre of part `name` of `scene` seen by `camera` in `vp`.
inline glm::dvec2 part_pixel(const ofs::Scene& scene, const std::string& name, const ofs::Camera& camera,
                             const ofs::Viewport& vp) {
  const ofs::Bounds b = scene.part_bounds(scene.part_index(name));
  const glm::dvec3 p = camera.project(vp, {b.center().x, b.max.y, b.center().z});
  return glm::floor(glm::dvec2(p));
}

// Press at p, move by `step` `n` times, (screenshot while held), release.
inline std::string drag_lines(glm::dvec2 p, glm::dvec2 step, int n, bool screenshot) {
  std::ostringstream s;
  s << "xdotool mousemove " << p.x << " " << p.y << "; sleep 0.3\n"
    << "xdotool mousedown 1; sleep 0.3\n";
  for (int i = 1; i <= n; ++i)
    s << "xdotool mousemove " << p.x + i * step.x << " " << p.y + i * step.y << "; sleep 0.04\n";
  if (screenshot) s << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n";
  s << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n";
  return s.str();
}

// One of the paper's scenarios by name (src/core/scenarios.h), or null.
inline const ofs::Scenario* paper_scenario(const std::string& name) {
  for (const ofs::Scenario& s : ofs::paper_scenarios())
    if (s.name == name) return &s;
  return nullptr;
}

// builtin:bolt-plate-loose exported to `dir` (orig.gltf, and bolt.gltf the session edits) and the
// paper's bolt-35deg scenario on it: its camera and its three pixels (press over the bolt's head,
// over the hole, down to the seated head), for a viewport of size vp.
struct BoltScenario {
  fs::path doc;
  ofs::Scene orig;
  ofs::Camera cam;
  std::vector<glm::dvec2> px;
};
inline BoltScenario bolt_35deg(const fs::path& dir, const ofs::Viewport& vp) {
  BoltScenario b;
  b.doc = dir / "bolt.gltf";
  b.orig = export_builtin("bolt-plate-loose", dir / "orig.gltf", b.doc);
  const ofs::Scenario* sc = paper_scenario("bolt-35deg");
  if (b.orig.parts.empty() || !sc) return b;
  b.cam = sc->camera(b.orig);
  b.px = ofs::scenario_pixels(*sc, b.orig, b.cam, vp);
  return b;
}

// Press at px[0] and move along each leg px[k-1] -> px[k] in `per_leg` rounded steps (the
// button stays down: the caller releases).
inline std::string press_path_lines(const std::vector<glm::dvec2>& px, int per_leg) {
  std::ostringstream s;
  s << "xdotool mousemove " << px[0].x << " " << px[0].y << "; sleep 0.3; xdotool mousedown 1; sleep 0.3\n";
  for (std::size_t k = 1; k < px.size(); ++k)
    for (int i = 1; i <= per_leg; ++i) {
      const glm::dvec2 p = glm::round(px[k - 1] + (px[k] - px[k - 1]) * (double(i) / per_leg));
      s << "xdotool mousemove " << p.x << " " << p.y << "; sleep 0.04\n";
    }
  return s.str();
}

inline std::string save_as_lines(const fs::path& file, int nth_save) {
  return "xdotool key ctrl+shift+s; sleep 0.5; xdotool key ctrl+a; xdotool type --delay 10 '" + file.string() +
         "'; xdotool key Return; wait_count 'ofs-viewer: saved' " + std::to_string(nth_save) + "\n";
}

// The viewer's line for a finished drag.
struct Moved {
  std::string part, technique, view, size, camera, path, replayable;
  glm::dvec3 translation{0.0};
  std::string relation, mode;  // "contact" / "separate" / ..., and the drag's last mode
};

inline const std::regex& moved_regex() {
  static const std::regex re(
      "ofs-viewer: moved part \"([^\"]+)\" technique (\\S+) collision \\S+ view (\\S+) size (\\S+) camera \"([^\"]+)\""
      " path \"([^\"]+)\" replayable (\\S+) translation ([^, ]+),([^, ]+),([^, ]+)(?: (\\w+))? mode (\\S+)");
  return re;
}

inline Moved moved_from(const std::smatch& m) {
  Moved r{m[1], m[2], m[3], m[4], m[5], m[6], m[7], {}, m[11], m[12]};
  r.translation = {std::strtod(m[8].str().c_str(), nullptr), std::strtod(m[9].str().c_str(), nullptr),
                   std::strtod(m[10].str().c_str(), nullptr)};
  return r;
}

// The first drag the viewer reports, and all of them in order.
inline std::optional<Moved> parse_moved(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, moved_regex())) return std::nullopt;
  return moved_from(m);
}

// The `ofs replay` command line that redoes a viewer drag (its moved line `m`) of part `part`
// in `doc`, with `extra` options (the viewer's --keep-clearance, --hide, ...).
inline std::string replay_command(const fs::path& doc, const std::string& part, const Moved& m,
                                  const std::string& extra = "") {
  return "'" + std::string(OFS_CLI) + "' replay '" + doc.string() + "' --part " + part + " --technique " + m.technique +
         " --size " + m.size + " --camera '" + m.camera + "' --path '" + m.path + "' " + extra;
}

inline std::vector<Moved> parse_all_moved(const std::string& out) {
  std::vector<Moved> all;
  for (auto it = std::sregex_iterator(out.begin(), out.end(), moved_regex()); it != std::sregex_iterator(); ++it)
    all.push_back(moved_from(*it));
  return all;
}

inline std::string view_camera(const std::string& out, const std::string& view) {
  std::smatch m;
  const std::regex re("ofs-viewer: view " + view + " camera \"([^\"]+)\"");
  return std::regex_search(out, m, re) ? m[1].str() : "";
}

// `ofs replay` of the same drag: its JSON, and the scene it saves.
inline json replay(const fs::path& dir, const fs::path& scene, const Moved& m, const fs::path& save) {
  const std::string cmd = "'" + std::string(OFS_CLI) + "' replay '" + scene.string() + "' --part '" + m.part +
                          "' --technique " + m.technique + " --size " + m.size + " --camera '" + m.camera +
                          "' --path '" + m.path + "' --save '" + save.string() + "' --json '" +
                          (dir / "replay.json").string() + "'";
  const auto [out, status] = capture(cmd + " 2>&1");
  EXPECT_EQ(status, 0) << cmd << "\n" << out;
  return json::parse(read_text(dir / "replay.json"), nullptr, false);
}

inline json node_named(const fs::path& gltf, const std::string& name) {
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

using ofs::testing::validator_installed;  // tests/gltf_validator.h
using ofs::testing::validator_problem;

// With OFS_VIEWER_TEST_SHOTS=DIR set, copies a screenshot there (to look at, or for the README).
inline void keep_screenshot(const fs::path& png) {
  const char* dir = std::getenv("OFS_VIEWER_TEST_SHOTS");
  if (!dir || !*dir) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::copy_file(png, fs::path(dir) / png.filename(), fs::copy_options::overwrite_existing, ec);
}

// Not blank: many colours, and much of the window differs from its most common colour.
inline void expect_not_blank(const fs::path& png) {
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
  keep_screenshot(png);
  EXPECT_GT(count.size(), 50u) << png;
  EXPECT_LT(double(most), 0.8 * w * h) << png;
}

#define REQUIRE_X_TOOLS()                                                                          \
  do {                                                                                             \
    if (!have("xvfb-run") || !have("xdotool")) GTEST_SKIP() << "xvfb-run / xdotool not installed"; \
    ASSERT_TRUE(fs::exists(kViewer)) << kViewer << " is not built";                                \
  } while (0)

}  // namespace ofs_viewer_test

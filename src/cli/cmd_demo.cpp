// ofs demo [--out DIR]: the headless demo. Renders every built-in scene with its default
// camera at 800x600 to DIR/<name>.png, then replays the paper's scenarios (src/core/scenarios.h)
// and writes one image strip per scenario and technique, like the rows of the paper's
// Figure 3 (DIR/drag-<scenario>-<technique>.png, five moments of the drag, the movement surface
// highlighted), and prints a one-line summary of each.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <system_error>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/renderer.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"
#include "src/core/drag_session.h"
#include "src/core/scenarios.h"

namespace ofs::cli {
namespace {

const Viewport kVp{800, 600};

// Replays one scenario with one technique; returns its summary line.
std::string replay_scenario(const Scenario& sc, const std::string& technique, const std::string& dir) {
  Scene scene = sc.scene();
  Renderer renderer(scene);
  const Camera cam = sc.camera(scene);
  const std::vector<glm::dvec2> keys = scenario_pixels(sc, scene, cam, kVp);
  const std::size_t part = scene.part_index(sc.part);
  DragOptions o;
  o.technique = parse_technique(technique);
  DragSession session(scene, renderer, part, cam, kVp, keys.at(0), o);
  std::vector<glm::dvec2> path;
  const int between = 30;  // events between the scenario's points, as in the task benchmark
  for (std::size_t i = 1; i < keys.size(); ++i)
    for (int k = 1; k <= between + 1; ++k)
      path.push_back(glm::round(keys[i - 1] + (keys[i] - keys[i - 1]) * (double(k) / (between + 1))));
  // Five moments: the start and four evenly spaced steps, the last one included.
  std::vector<std::size_t> shots;
  for (int k = 1; k <= 4; ++k) shots.push_back((path.size() * k) / 4 - 1);
  std::vector<ImageRGBA> frames;
  frames.push_back(half_size(renderer.color(scene, cam, kVp)));
  int penetrating = 0;
  double total_ms = 0;
  Relation last = Relation::Separate;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const DragStep st = session.update(path[i]);
    penetrating += st.relation == Relation::Penetrating;
    total_ms += st.timings.total_ms;
    last = st.relation;
    if (std::find(shots.begin(), shots.end(), i) == shots.end()) continue;
    Scene shown = scene;
    shown.parts[part].translation = session.part_translation();
    ColorOptions co;
    co.highlight_face = st.surface_face;
    frames.push_back(half_size(renderer.color(shown, cam, kVp, co)));
  }
  std::string name = technique;
  std::replace(name.begin(), name.end(), ':', '-');
  const std::string file = (std::filesystem::path(dir) / ("drag-" + sc.name + "-" + name + ".png")).string();
  write_png(file, side_by_side(frames));
  const bool done = sc.done(scene, part, session.part_translation(), last);
  char line[512];
  std::snprintf(line, sizeof line, "  %-26s %-10s %-13s %3d of %3zu steps penetrating, %.1f ms/step -> %s",
                sc.name.c_str(), technique.c_str(), done ? "completed" : "not completed", penetrating, path.size(),
                total_ms / double(path.size()), file.c_str());
  return line;
}

int run_demo(const std::vector<std::string>& argv) {
  Args args(argv, {"--out"}, {});
  args.expect_positional(0, "demo [--out DIR]");
  std::string dir = args.get("--out").value_or("out");
  if (dir.empty()) throw Error("--out: empty folder name");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error("--out " + dir + ": cannot create folder (" + (ec ? ec.message() : "not a folder") + ")");

  GlContext& gl = GlContext::shared_headless();
  std::cout << "ofs demo: rendering with " << gl.description() << "\n";
  for (const std::string& name : builtin_scene_names()) {
    Scene scene = make_builtin_scene(name);
    Camera camera = camera_for(scene, std::nullopt, kVp);
    Renderer renderer(scene);
    std::string path = (std::filesystem::path(dir) / (name + ".png")).string();
    write_png(path, renderer.color(scene, camera, kVp));
    std::cout << "  builtin:" << name << " -> " << path << "\n";
  }
  std::cout << "ofs demo: the paper's scenarios, replayed (five moments of each drag, surface highlighted)\n";
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs{
      {"fig2-blocks-slide", {"ofs"}}, {"fig3-chair-under-table", {"mouse-ray", "visible", "ofs"}},
      {"fig5-step", {"ofs"}},         {"bolt-0deg", {"ofs"}},
      {"bolt-60deg", {"ofs"}},        {"assembly-post-onto-base", {"ofs"}}};
  for (const auto& [scenario, techniques] : runs)
    for (const Scenario& sc : paper_scenarios())
      if (sc.name == scenario)
        for (const std::string& t : techniques) std::cout << replay_scenario(sc, t, dir) << "\n";
  return 0;
}

}  // namespace

OFS_COMMAND("demo", "demo [--out DIR]", run_demo);

}  // namespace ofs::cli

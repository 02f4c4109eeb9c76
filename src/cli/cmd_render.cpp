// ofs render SCENE --out FILE.png [--camera ...] [--size WxH] [--buffers PREFIX]
// [--deflection LENGTH]: a lit colour image of the scene and, with --buffers, false-colour PNGs
// of the front-pass item and depth buffers of all parts (PREFIX-item.png, PREFIX-depth.png).
#include <iostream>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/renderer.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"

namespace ofs::cli {
namespace {

constexpr const char* kUsage =
    "render SCENE --out FILE.png [--camera \"eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG\"] "
    "[--size WxH] [--buffers PREFIX] [--deflection LENGTH]";

int run_render(const std::vector<std::string>& argv) {
  Args args(argv, {"--out", "--camera", "--size", "--buffers", "--deflection"}, {});
  args.expect_positional(1, kUsage);
  auto out = args.get("--out");
  if (!out || out->empty()) throw Error("--out FILE.png is required (usage: ofs " + std::string(kUsage) + ")");
  Viewport vp = viewport_for(args.get("--size"));
  std::optional<Camera> camera_opt = parse_camera_option(args.get("--camera"));
  const LoadOptions load = load_options_for(args.get("--deflection"));
  Scene scene = load_scene(args.positional()[0], load);
  Camera camera = camera_for_parsed(scene, camera_opt, vp);

  GlContext::shared_headless();
  Renderer renderer(scene);
  write_png(*out, renderer.color(scene, camera, vp));
  std::cout << "wrote " << *out << " (" << vp.width << "x" << vp.height << ")\n";
  if (auto prefix = args.get("--buffers")) {
    ItemDepth buffers = renderer.front(scene, camera, vp, std::vector<bool>(scene.parts.size(), true));
    std::string item_path = *prefix + "-item.png", depth_path = *prefix + "-depth.png";
    write_png(item_path, item_false_color(buffers));
    write_png(depth_path, depth_false_color(buffers));
    std::cout << "wrote " << item_path << "\nwrote " << depth_path << "\n";
  }
  return 0;
}

}  // namespace

OFS_COMMAND("render", kUsage, run_render);

}  // namespace ofs::cli

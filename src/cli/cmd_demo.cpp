// ofs demo [--out DIR]: the headless demo. Renders every built-in scene with its default
// camera at 800x600 to DIR/<name>.png (DIR defaults to out/) and prints one line per file.
#include <filesystem>
#include <iostream>
#include <system_error>

#include "geometry/builtin_scenes.h"
#include "geometry/error.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/renderer.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"

namespace ofs::cli {
namespace {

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
  const Viewport vp{800, 600};
  for (const std::string& name : builtin_scene_names()) {
    Scene scene = make_builtin_scene(name);
    Camera camera = camera_for(scene, std::nullopt, vp);
    Renderer renderer(scene);
    std::string path = (std::filesystem::path(dir) / (name + ".png")).string();
    write_png(path, renderer.color(scene, camera, vp));
    std::cout << "  builtin:" << name << " -> " << path << "\n";
  }
  return 0;
}

}  // namespace

OFS_COMMAND("demo", "demo [--out DIR]", run_demo);

}  // namespace ofs::cli

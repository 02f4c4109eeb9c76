// ofs export SCENE OUT.gltf|OUT.glb [--deflection LENGTH]: writes any loadable scene
// (builtin:NAME, glTF, STL, OBJ, OFF, PLY, STEP, IGES, BREP: its tessellation) as glTF through
// save_scene (atomic; see geometry/io/gltf_save.h for what is kept).
#include <iostream>

#include "geometry/io/scene_io.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"

namespace ofs::cli {
namespace {

constexpr const char* kUsage = "export SCENE OUT.gltf|OUT.glb [--deflection LENGTH]";

int run_export(const std::vector<std::string>& argv) {
  Args args(argv, {"--deflection"}, {});
  args.expect_positional(2, kUsage);
  const LoadOptions load = load_options_for(args.get("--deflection"));
  const Scene scene = load_scene(args.positional()[0], load);
  save_scene(scene, args.positional()[1]);
  std::cout << "wrote " << args.positional()[1] << " (" << scene.parts.size() << " parts, " << scene.face_count()
            << " triangles)\n";
  return 0;
}

}  // namespace

OFS_COMMAND("export", kUsage, run_export);

}  // namespace ofs::cli

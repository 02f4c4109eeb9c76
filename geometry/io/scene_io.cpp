// load_scene / save_scene: dispatch by "builtin:" prefix or file extension, then the facts
// every loader shares (MeshInfo, degenerate-triangle notes, unique names, face ids).
#include "geometry/io/scene_io.h"

#include <filesystem>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/io/cad_load.h"
#include "geometry/io/gltf_load.h"
#include "geometry/io/gltf_save.h"
#include "geometry/io/mesh_io.h"
#include "geometry/mesh_topology.h"

namespace ofs {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

Scene load_scene(const std::string& path) { return load_scene(path, LoadOptions{}); }

Scene load_scene(const std::string& path, const LoadOptions& options) {
  Scene scene;
  const std::string prefix = "builtin:";
  if (path.rfind(prefix, 0) == 0) {
    scene = make_builtin_scene(path.substr(prefix.size()));
  } else {
    if (path.empty()) throw Error("scene path is empty");
    const std::string ext = lower_extension(path);
    if (ext == ".gltf" || ext == ".glb") {
      scene = load_gltf(path);
    } else if (ext == ".stl" || ext == ".obj" || ext == ".off" || ext == ".ply") {
      scene.parts.push_back(load_mesh_file(path));
      scene.float32_data = true;  // STL is float32; OBJ/OFF/PLY text is usually printed from floats
    } else if (ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep") {
      CadOptions cad;
      cad.deflection = options.deflection;
      scene = load_cad(path, cad);
    } else {
      std::error_code ec;
      if (!std::filesystem::exists(path, ec)) throw Error(path + ": no such file");
      throw Error(path + ": unknown scene file type '" + ext +
                  "' (expected .gltf, .glb, .stl, .obj, .off, .ply, .step, .stp, .iges, .igs, .brep or builtin:NAME)");
    }
    scene.source = path;
  }
  for (Part& p : scene.parts) {
    p.info = compute_mesh_info(p.mesh);
  }
  scene.make_names_unique();
  // A mate naming a part the file does not have (renamed, removed by hand) is dropped, said so.
  std::vector<Mate> kept;
  for (const Mate& m : scene.mates) {
    if (scene.find_part(m.part) && scene.find_part(m.other) && m.part != m.other)
      kept.push_back(m);
    else
      scene.notes.push_back("mate of '" + m.part + "' with '" + m.other + "' dropped: no such pair of parts");
  }
  scene.mates = std::move(kept);
  for (const Part& p : scene.parts)
    if (p.info.degenerate_triangles > 0)
      scene.notes.push_back("part '" + p.name + "': " + std::to_string(p.info.degenerate_triangles) +
                            " degenerate (zero-area) triangles, never used as surfaces");
  scene.finalize();
  return scene;
}

Scene load_scene(const std::string& path, SourceDocument& document) {
  return load_scene(path, document, LoadOptions{});
}

Scene load_scene(const std::string& path, SourceDocument& document, const LoadOptions& options) {
  document = SourceDocument{};
  const std::string ext = lower_extension(path);
  std::shared_ptr<const GltfContainer> c;
  if (path.rfind("builtin:", 0) != 0 && (ext == ".gltf" || ext == ".glb"))
    c = std::make_shared<const GltfContainer>(read_gltf_container(path));
  Scene scene = load_scene(path, options);
  if (c) document = SourceDocument{path, std::move(c)};
  return scene;
}

void save_scene(const Scene& scene, const std::string& out_path) { save_gltf(scene, out_path); }

void save_scene(const Scene& scene, const std::string& out_path, const SourceDocument& document) {
  const bool usable = !document.empty() && document.path == scene.source;
  save_gltf(scene, out_path, usable ? document.container.get() : nullptr);
}

}  // namespace ofs

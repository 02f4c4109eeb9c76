// Loading and saving scenes: one entry point for every format and for builtin:NAME.
#pragma once
#include <string>

#include "geometry/scene.h"

namespace ofs {

// Loads "builtin:NAME", a glTF 2.0 file (.gltf with external or data-URI buffers, .glb), or a
// single-part STL / OBJ / OFF / PLY file. The scene is finalized, names are unique, every
// part's MeshInfo is computed, and notes record what was ignored (material-only required
// extensions, degenerate triangles, renamed nodes).
// Throws ofs::Error with one line naming the file and the problem for any malformed input
// (missing file, not glTF, truncated, out-of-range indices or accessors, NaN coordinates,
// no triangles, geometry-changing required extensions, ...). Safe on untrusted input.
Scene load_scene(const std::string& path);

// Writes the scene as glTF (.gltf or .glb, by the extension of `out_path`). If the scene came
// from a glTF file, the original document is kept member for member and only the moved parts'
// node transforms change (translation added in the parent's frame); otherwise (builtin, STL,
// ...) a new document is written. Where buffers and images go (kept, or embedded as data
// URIs when saving to another folder) is documented in geometry/gltf_save.h.
// Atomic: writes a temporary file in the same folder and renames it over `out_path`, so a
// failure never damages an existing file. Throws ofs::Error naming the path on failure.
void save_scene(const Scene& scene, const std::string& out_path);

}  // namespace ofs

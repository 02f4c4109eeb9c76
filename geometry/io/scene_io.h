// Loading and saving scenes: one entry point for every format and for builtin:NAME.
#pragma once
#include <memory>
#include <string>

#include "geometry/scene.h"

namespace ofs {

// Loads "builtin:NAME", a glTF 2.0 file (.gltf with external or data-URI buffers, .glb), a
// single-part STL / OBJ / OFF / PLY file, or a STEP / IGES / BREP file (.step .stp .iges .igs
// .brep, any letter case; tessellated through OpenCASCADE, see geometry/io/cad_load.h: metres,
// turned from Z-up to +Y up, scene.deflection set). The scene is finalized, names are unique,
// every part's MeshInfo is computed, and notes record what was ignored (material-only required
// extensions, degenerate triangles, renamed nodes).
// Throws ofs::Error with one line naming the file and the problem for any malformed input
// (missing file, not glTF, truncated, out-of-range indices or accessors, NaN coordinates,
// no triangles, geometry-changing required extensions, ...). Safe on untrusted input.
Scene load_scene(const std::string& path);

// What a load may be told (the CLI's and the viewer's --deflection).
struct LoadOptions {
  // CAD files only: the tessellation's absolute chordal deflection in metres; 0 = the default,
  // 0.001 x the model's bounding-box diagonal (geometry/io/cad_load.h). Other formats ignore it.
  double deflection = 0.0;
};

// load_scene with options. Throws as load_scene.
Scene load_scene(const std::string& path, const LoadOptions& options);

struct GltfContainer;  // geometry/io/gltf_load.h

// The glTF document a scene was loaded from, as bytes in memory (JSON text and BIN chunk),
// so that saves edit the document as opened rather than the file as it is now: saving over
// the opened file, twice or more, stays correct. Empty for scenes not from glTF. Cheap to
// copy (shared, immutable); holds the whole file (a .glb's BIN chunk included) in memory.
struct SourceDocument {
  std::string path;                                // the file it was read from
  std::shared_ptr<const GltfContainer> container;  // null when empty
  bool empty() const { return !container; }
};

// load_scene, and for a glTF file also its document in `document` (read from the same path
// just before it is parsed; empty for other sources). Throws as load_scene.
Scene load_scene(const std::string& path, SourceDocument& document);
Scene load_scene(const std::string& path, SourceDocument& document, const LoadOptions& options);

// Writes the scene as glTF (.gltf or .glb, by the extension of `out_path`). If the scene came
// from a glTF file, the original document is kept member for member and only the moved parts'
// node transforms change (translation added in the parent's frame); otherwise (builtin, STL,
// ...) a new document is written. Where buffers and images go (kept, or embedded as data
// URIs when saving to another folder) is documented in geometry/io/gltf_save.h.
// Atomic: writes a temporary file in the same folder and renames it over `out_path`, so a
// failure never damages an existing file. Throws ofs::Error naming the path on failure.
void save_scene(const Scene& scene, const std::string& out_path);

// save_scene editing `document` (from load_scene above, for the same scene.source) instead of
// re-reading scene.source; an empty document (or one of another path) behaves as save_scene.
// Parts moved or turned since loading are written as their full node transforms
// (geometry/io/gltf_save.h), so any number of saves over the opened file are each correct.
void save_scene(const Scene& scene, const std::string& out_path, const SourceDocument& document);

}  // namespace ofs

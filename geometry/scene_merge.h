// Merging scenes: parts of several loaded files (a screw, its nut and its rod from separate CAD
// files) as one scene, in their files' own coordinates.
#pragma once
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace ofs {

// Inputs: loaded scenes (load_scene). Output: one finalized scene with every part of each, in
// order (names made unique with notes, as load_scene does), the first scene's cameras, every
// note, float32_data if any input has it, the largest deflection, and `source` as given.
// Parts keep their transforms and poses; nothing is moved apart. Saving the result writes a
// fresh glTF document (it has no single source document). Cost: a copy of the meshes.
Scene merge_scenes(std::vector<Scene> scenes, const std::string& source);

}  // namespace ofs

// Private to geometry/: turning a parsed tinygltf::Model into scene parts and cameras, with every
// index, offset, stride and count range-checked first (tinygltf checks none of them).
#pragma once
#include <string>

#include <tiny_gltf.h>

#include "geometry/scene.h"

namespace ofs {

// Appends the parts (one per node with a triangle mesh in the default scene, or scene 0) and
// cameras of `model` to `scene`; adds notes for what it skips (points, lines, skins, morph
// targets, orthographic cameras). Throws ofs::Error("<path>: <problem>") for any range
// violation, non-finite position, node cycle, or a scene without triangles. Cost: O(data).
void gltf_model_to_scene(const std::string& path, const tinygltf::Model& model, Scene& scene);

}  // namespace ofs

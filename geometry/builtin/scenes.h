// Built-in scenes, generated in code (no files): `builtin:NAME` anywhere a scene path goes.
// Dimensions in metres, +Y up, every part a closed manifold mesh. The scenes and their
// parts are documented in geometry/builtin/scenes.cpp, in one place.
#pragma once
#include <string>
#include <vector>

#include "geometry/scene.h"

namespace ofs {

// Names of all built-in scenes, in documentation order.
std::vector<std::string> builtin_scene_names();
// Builds the built-in scene NAME (without the "builtin:" prefix); the scene is finalized and
// its source is "builtin:NAME". Throws ofs::Error("unknown built-in scene 'X' (known: ...)").
Scene make_builtin_scene(const std::string& name);

}  // namespace ofs

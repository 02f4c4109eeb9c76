// The common steps of the float-authored generated scenes (builtin_turned, builtin_curved):
// coordinates rounded to float32 as a glTF export stores them, and the scene finished as a
// loader finishes one.
#pragma once
#include <optional>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "geometry/scene.h"

namespace ofs {

// The nearest float32 of each coordinate, as a double (never folded away by the optimiser).
double to_float32(double v);
glm::dvec3 to_float32(const glm::dvec3& v);

// Float32 data as loaded: sets scene.float32_data, computes every part's mesh facts, assigns
// face ids, and adds `camera` as "default" (none: the automatic view of everything at 800x600).
void finish_float32_scene(Scene& s, std::optional<Camera> camera = std::nullopt);

}  // namespace ofs

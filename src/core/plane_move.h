// The paper's steps 2 to 4, shared by the OFS step and its keep-clearance variant: render the
// moving part's back faces, choose the movement surface from them and the static front image,
// and move the part on that surface's plane (or on the free-space plane) so that the grab point
// follows the cursor.
#pragma once
#include <cstdint>
#include <optional>

#include "src/core/drag_context.h"
#include "src/core/drag_pop.h"
#include "src/core/surface_choice.h"

namespace ofs {

struct PlaneMove {
  glm::dvec3 translation{0.0};  // on the plane (the last pose, where the ray is parallel to every plane)
  StepMode mode = StepMode::Free;
  std::optional<std::uint32_t> face;  // the movement surface (global face id); none: free space
  ItemDepth back;                     // the back-face image the surface was chosen from (the pop reads it)
  SurfaceChoiceOptions so;            // and the choice's options
};

// From the pose c.translation toward the ray of `pixel`; c.current_face follows the surface.
// tm: back_render_ms and surface_ms.
PlaneMove plane_move(DragContext& c, const PopRules& pop, const Ray& ray, glm::dvec2 pixel, StepTimings& tm);

}  // namespace ofs

// Axis handles for the `axis` technique (the paper's Figure 7b/c): three arrows (X red, Y green,
// Z blue) and three plane squares (XY, YZ, XZ) drawn at the selected part's bounds centre, the
// pick of the handle under the cursor and the constrained motion a held handle gives.
#pragma once
#include <optional>

#include <glm/glm.hpp>

#include "geometry/camera.h"
#include "src/core/technique.h"

struct ImDrawList;

namespace ofs::viewer {

enum class Handle { None, X, Y, Z, XY, YZ, XZ };
const char* to_string(Handle h);

struct HandleFrame {
  glm::dvec3 origin{0.0};  // world
  double length = 1.0;     // arrow length, world units (about 90 pixels on screen)
};

// The handles of a part whose bounds centre is `origin`, sized for this view.
HandleFrame handle_frame(const glm::dvec3& origin, const Camera& camera, const Viewport& vp);
// The handle under view pixel p (within 7 pixels of an arrow, inside a square), or None.
Handle pick_handle(const HandleFrame& h, const Camera& camera, const Viewport& vp, glm::dvec2 p);
// Draws the handles into `list`; `view_origin` is the view's top-left in window pixels. With
// `held` != None only that handle is drawn (the others hide while one is held).
void draw_handles(ImDrawList* list, const HandleFrame& h, const Camera& camera, const Viewport& vp,
                  glm::dvec2 view_origin, Handle held, Handle hovered);
// The point of the held handle's axis line or plane (through h.origin) that the ray points
// at: for an axis, the point of the line nearest the ray; for a plane, the ray's hit.
// Nothing when the ray is (nearly) parallel to the plane or the axis.
std::optional<glm::dvec3> handle_point(Handle held, const HandleFrame& h, const Ray& ray);
// The technique a handle stands for (axis:X ... axis:XZ).
Technique handle_technique(Handle h);

}  // namespace ofs::viewer

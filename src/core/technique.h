// The drag techniques and collision checks a session can run, and their names on the command
// line ("ofs", "visible", "mouse-ray", "view-plane", "axis:XZ"; "exact", "framebuffer").
#pragma once
#include <string>

#include <glm/glm.hpp>

namespace ofs {

enum class TechniqueKind {
  Ofs,        // foremost surface behind the part (the paper's second alternative); default
  Visible,    // foremost surface overlapping the part's image (the paper's first alternative)
  MouseRay,   // surface under the cursor (the conventional technique)
  ViewPlane,  // plane parallel to the view plane through the grab point
  Axis,       // constrained to axes (the handles condition)
};

struct Technique {
  TechniqueKind kind = TechniqueKind::Ofs;
  bool axis_x = false, axis_y = false, axis_z = false;  // for Axis: one axis or a plane of two
  std::string name() const;                             // the command-line spelling
};

enum class CollisionCheck { Exact, Framebuffer };

// The free-space plane (the paper's axis plane in free space) for a view direction: its normal
// is the world axis most parallel to the view (ties: x before y before z), so the plane is the
// axis plane most orthogonal to it.
glm::dvec3 free_plane_normal(const glm::dvec3& view_direction);
// That plane as an axis technique (the viewer's Shift lift): "axis:YZ", "axis:XZ" or "axis:XY".
Technique free_plane_technique(const glm::dvec3& view_direction);

// Parses "ofs", "visible", "mouse-ray", "view-plane", "axis:X" .. "axis:XZ" (also "axis X").
// Throws ofs::Error naming the text.
Technique parse_technique(const std::string& text);
// Parses "exact" or "framebuffer". Throws ofs::Error naming the text.
CollisionCheck parse_collision(const std::string& text);
const char* to_string(CollisionCheck c);

}  // namespace ofs

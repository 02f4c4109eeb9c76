// Technique and collision-check names, and the free-space plane.
#include "src/core/technique.h"

#include "geometry/error.h"

namespace ofs {

std::string Technique::name() const {
  switch (kind) {
    case TechniqueKind::Ofs: return "ofs";
    case TechniqueKind::Visible: return "visible";
    case TechniqueKind::MouseRay: return "mouse-ray";
    case TechniqueKind::ViewPlane: return "view-plane";
    case TechniqueKind::Axis: {
      std::string s = "axis:";
      if (axis_x) s += 'X';
      if (axis_y) s += 'Y';
      if (axis_z) s += 'Z';
      return s;
    }
  }
  return "?";
}

glm::dvec3 free_plane_normal(const glm::dvec3& view_direction) {
  const glm::dvec3 f = glm::abs(view_direction);
  if (f.x >= f.y && f.x >= f.z) return {1, 0, 0};
  if (f.y >= f.z) return {0, 1, 0};
  return {0, 0, 1};
}

Technique free_plane_technique(const glm::dvec3& view_direction) {
  const glm::dvec3 n = free_plane_normal(view_direction);
  Technique t;
  t.kind = TechniqueKind::Axis;
  t.axis_x = n.x == 0.0;
  t.axis_y = n.y == 0.0;
  t.axis_z = n.z == 0.0;
  return t;
}

Technique parse_technique(const std::string& text) {
  Technique t;
  if (text == "ofs") return t;
  if (text == "visible") return t.kind = TechniqueKind::Visible, t;
  if (text == "mouse-ray") return t.kind = TechniqueKind::MouseRay, t;
  if (text == "view-plane") return t.kind = TechniqueKind::ViewPlane, t;
  if (text.rfind("axis", 0) == 0 && text.size() > 5 && (text[4] == ':' || text[4] == ' ')) {
    t.kind = TechniqueKind::Axis;
    std::string axes = text.substr(5);
    for (char c : axes) {
      bool* flag = (c == 'X' || c == 'x')   ? &t.axis_x
                   : (c == 'Y' || c == 'y') ? &t.axis_y
                   : (c == 'Z' || c == 'z') ? &t.axis_z
                                            : nullptr;
      if (!flag || *flag) throw Error("--technique: '" + text + "' is not axis:X|Y|Z|XY|YZ|XZ");
      *flag = true;
    }
    int n = t.axis_x + t.axis_y + t.axis_z;
    if (n < 1 || n > 2) throw Error("--technique: '" + text + "' is not axis:X|Y|Z|XY|YZ|XZ");
    return t;
  }
  throw Error("--technique: unknown technique '" + text +
              "' (expected ofs, visible, mouse-ray, view-plane, axis:X|Y|Z|XY|YZ|XZ)");
}

CollisionCheck parse_collision(const std::string& text) {
  if (text == "exact") return CollisionCheck::Exact;
  if (text == "framebuffer") return CollisionCheck::Framebuffer;
  throw Error("--collision: unknown check '" + text + "' (expected exact or framebuffer)");
}

const char* to_string(CollisionCheck c) { return c == CollisionCheck::Exact ? "exact" : "framebuffer"; }

}  // namespace ofs

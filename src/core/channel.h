// Channels: a part whose contacts confine it to one line (a shaft in its hole) follows the
// cursor along that line, as the axis technique does, instead of sliding on a surface plane.
// This is what lets a zero-clearance bolt be pushed home from a steep oblique view, where
// going deeper moves the grab point sideways on screen more than along the mouse ray.
#pragma once
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"

namespace ofs {

// The line most contact normals are orthogonal to (within 1e-6): the cross product of the
// pair of normals that the most others agree with (a hole's walls outvote its chamfer's
// facets). Unit length, components below 1e-9 dropped (a hole along a world axis gives
// exactly that axis). Nothing for fewer than two independent normals.
std::optional<glm::dvec3> channel_axis(const std::vector<glm::dvec3>& normals);

// True when the part at `t` cannot move sideways (orthogonally to `axis`) by `reach` in any of
// eight evenly spread directions without penetrating: exact times of impact (FirstPenetration)
// along each. A part against a wall or in a corner is free in some of them; a shaft in a hole
// whose clearance is under `reach` is not. Cost: up to eight time-of-impact queries; the first
// free one ends the test, so they are tried in order of how far each points along `contacts`
// (contact normals met near t, pointing away from what they touch: a ball on a terrain is free
// where its contacts point), then opposite directions first. The answer does not depend on it.
bool laterally_confined(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t, const glm::dvec3& axis,
                        double reach, const std::vector<glm::dvec3>& contacts = {});

// The parameter s of the point g + s*axis nearest the ray, and the squared sine of the angle
// between the ray and the axis (1 - cos^2). Nothing when they are parallel within 1e-12.
struct LineToRay {
  double s = 0.0;
  double sin2 = 0.0;
  double distance = 0.0;  // from the ray to that nearest point
};
std::optional<LineToRay> nearest_on_line(const glm::dvec3& g, const glm::dvec3& axis, const Ray& ray);

}  // namespace ofs

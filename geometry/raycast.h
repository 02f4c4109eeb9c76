// Ray casting against one part's triangles in plain doubles: where a mouse ray meets a part
// (the grab point), and which triangle it hits. Not exact (a grab point is a user's pick, not
// a geometric decision); robust to degenerate triangles, which it skips.
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>

#include "geometry/camera.h"
#include "geometry/scene.h"

namespace ofs {

struct RayHit {
  double distance = 0.0;       // along the (unit) ray direction
  glm::dvec3 point{0.0};       // world
  std::uint32_t triangle = 0;  // index within the part
};

// The stretch of a ray that counts: distances in (min, max].
struct RaySpan {
  double min = 0.0;
  double max = INFINITY;
  bool empty() const { return !(max > min); }
};

// Nearest hit (distance in `span`, by default > 0) of the ray with part `part` of `scene` at
// translation part.translation + extra_translation; both faces of a triangle count. Nothing on
// a miss. Cost: O(#F) (Moller-Trumbore per triangle, the ray taken into the mesh's frame);
// meant for once-per-drag picks.
std::optional<RayHit> raycast_part(const Scene& scene, std::size_t part, const Ray& ray,
                                   const glm::dvec3& extra_translation = glm::dvec3(0.0),
                                   const RaySpan& span = RaySpan{});

// A section plane in world coordinates: the half dot(normal, x) > offset is cut away (neither
// drawn nor in the item buffer, nor picked); normal is a unit vector.
struct SectionPlane {
  glm::dvec3 normal{1.0, 0.0, 0.0};
  double offset = 0.0;
};

// The span of the ray inside the half the section keeps (all of it without a section): all of
// it, part of it or none (an empty span).
RaySpan ray_span_kept(const Ray& ray, const std::optional<SectionPlane>& section);

// Intersection of a ray with the plane {x : dot(normal, x - point) = 0}, as the ray
// parameter (may be negative: behind the eye). Nothing when the ray is parallel to the plane.
std::optional<double> ray_plane(const Ray& ray, const glm::dvec3& normal, const glm::dvec3& point);

}  // namespace ofs

// The paper's scenarios as data: scene, part, camera and a path for the grab point, plus the
// test of whether a drag completed the task. Shared by `ofs demo`, the task benchmark and the
// tests, so that all three replay the same drags.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"
#include "geometry/scene.h"

namespace ofs {

// A camera looking from eye at target, +Y up, with a depth range of 1/100..10x the distance.
Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, double fov_deg = 45.0);
// The top-left-origin pixel (rounded down) where a world point shows.
glm::dvec2 pixel_of(const Camera& camera, const Viewport& vp, const glm::dvec3& world);
// Where a user can press a part (a drag of real data whose parts no script placed): the first
// hit on it of the view's ray through the pixel of one of its triangles' centroids (every
// stride-th, in order); nothing if none is seen.
std::optional<glm::dvec3> seen_point(const Scene& scene, std::size_t part, const Camera& camera, const Viewport& vp,
                                     std::size_t stride);

struct Scenario {
  std::string name;         // "fig3-chair-under-table"
  std::string description;  // one line for summaries
  std::function<Scene()> scene;
  std::string part;
  std::function<Camera(const Scene&)> camera;
  // World points for the grab point: the press, then where it should go (a drag through them).
  std::function<std::vector<glm::dvec3>(const Scene&)> path_world;
  // Did the drag complete the task (the part's world translation t, the last exact relation)?
  std::function<bool(const Scene&, std::size_t part, const glm::dvec3& t, Relation last)> done;
};

// Figures 1, 2, 3 and 5, the bolt from three views, and the chair assembly's first two moves.
const std::vector<Scenario>& paper_scenarios();
// The path in pixels at viewport vp.
std::vector<glm::dvec2> scenario_pixels(const Scenario& s, const Scene& scene, const Camera& camera,
                                        const Viewport& vp);

}  // namespace ofs

// Depth-Pop (after Sun, Stuerzlinger & Shuralyov 2016): the poses along the mouse ray at which
// a dragged part rests on a surface without penetrating, so the wheel can step the part through
// them, nearer or farther.
#pragma once
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"

namespace ofs {

// Translations t + s * dir (dir: the unit mouse-ray direction, pointing away from the eye), for
// s in [-extent, extent], at which the mover lands on a surface facing the viewer: coming from
// the viewer side, as far as it can go without penetrating (time_of_impact FirstPenetration),
// then past that obstacle (back_out beyond it) to the next one, and so on. Ordered nearest to
// the viewer first; each pose classifies as Contact or Separate, never Penetrating (the exact
// core's guarantee). At most `max_stops`. Empty when nothing is met along the line.
// Cost: two or three exact queries per stop, each O(candidate pairs).
std::vector<glm::dvec3> depth_stops(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t,
                                    const glm::dvec3& dir, double extent, int max_stops = 12);

// Index of the stop nearest to translation t measured along dir (for stepping from the current
// pose); -1 if `stops` is empty.
int nearest_stop(const std::vector<glm::dvec3>& stops, const glm::dvec3& t, const glm::dvec3& dir);

}  // namespace ofs

// Quarter turns of a part (R / Shift+R / E in the viewer): a new part transform rotated 90
// degrees about a world axis through the part's bounds centre, and the exact check that the
// turned part does not penetrate the rest of the scene.
#pragma once
#include <cstddef>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs::viewer {

// The transform of scene.parts[part] after a quarter turn (sign +1: counter-clockwise seen
// from the +axis side; -1: clockwise) about world axis `axis` (0 = X, 1 = Y, 2 = Z) through
// the centre of the part's world bounds at its current pose; the translation is unchanged.
// The rotation's entries are exactly 0 and +-1, so the linear part of the result is exact;
// only the centre offset is rounded. Degenerate input: an empty part turns about its origin.
// Cost O(vertices) (the bounds).
glm::dmat4 quarter_turn(const Scene& scene, std::size_t part, int axis, int sign);

// Whether scene.parts[part] with `transform` (translation unchanged) penetrates any other
// part, decided by the exact core (classify; contact is allowed). Cost: builds the exact
// structures of the scene, O(F log F).
bool penetrates_with(const Scene& scene, std::size_t part, const glm::dmat4& transform);

// The world axis (0, 1, 2) most parallel to direction d (E rotates about the view axis
// rounded to the nearest world axis, so that the turn stays exact).
int nearest_axis(const glm::dvec3& d);

}  // namespace ofs::viewer

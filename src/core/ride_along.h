// Ride-along groups (issue 15): the parts that move with a dragged part because they rest on it
// (a tray's cups, a base's post and the seat on the post) or are held in a fit of it (a bolt in
// its hole), found once at the press from exact contact, and the group as one moving part.
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"
#include "geometry/scene.h"

namespace ofs {

// The riders of scene.parts[part], in the order found (parts resting on the part first, then on
// those). A part P rides when it touches the group so far and either rests on it (moved by any
// amount against `up` it would penetrate the group: exact time of impact from its pose, blocked
// within `reach`, and not in a fit with it) or is held in a fit of it: blocked within `reach`
// in all four directions across `up` too, and smaller than the group (its box's diagonal
// shorter), since in a fit each part blocks the other (a plate carries its bolt; a dragged
// bolt leaves its plate; a pin turned 20 degrees leaves its block, which its tilt also blocks
// downward). Only the group counts: a part also standing on the floor still rides its tray; a
// part the group rests on (the floor, the tray under a dragged cup) does not ride. A part that
// already penetrates the group (stored interfering: a press fit, a pin inside a closed housing)
// is blocked in every direction, so it rides when smaller (held), whatever a time of impact from
// its penetrating pose would say.
// reach = tolerance + 1e-9 x the part's size when 0. Throws ofs::Error for a part out of range.
// Cost: box tests, then per candidate one exact structure and up to six exact queries (one
// when it penetrates).
// Parts with hidden[k] true (the viewer's hidden parts) are left out of the result: they
// never ride. `alone`: the exact structure of the part by itself at its pose
// (ExactStatic(scene, {part}), as the first round builds it), if the caller keeps one (the
// viewer, from its load); its tolerance is set here. The answer is the same with or without.
std::vector<std::size_t> find_riders(const Scene& scene, std::size_t part, const glm::dvec3& up, double tolerance,
                                     const std::vector<bool>& hidden = {}, ExactStatic* alone = nullptr);

// The group as one part: the meshes of `part` and `riders`, each at its world rest pose moved by
// its translation less the part's, so that the group's translation is the part's. (Exact when
// those differences and sums are exact in doubles, as on the built-in scenes' grid; on float
// data within the contact tolerance.)
Part group_part(const Scene& scene, std::size_t part, const std::vector<std::size_t>& riders);

}  // namespace ofs

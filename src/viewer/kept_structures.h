// The exact structures the viewer keeps between presses, so that a press builds less: each
// part's own structure at its pose (App::part_alone: the ride-along search's first round) and
// the moving structures of recent presses (App::kept_movers: DragOptions::mover).
#pragma once
#include <memory>
#include <vector>

#include "src/core/drag_session.h"
#include "src/viewer/app.h"

namespace ofs::viewer {

// Keeps App::part_alone current (not during a drag): each part's structure by itself, made for
// the parts without one at their present pose, at most `budget` of them (all when 0; none for
// scenes over App::kKeptPartTriangles). A press's ride-along search then skips building the
// pressed part's own (the ToyCar body: 15 ms).
void keep_part_structures(App& app, std::size_t budget = 0);
// Part `part`'s own structure if it is kept at its present pose, else null.
ExactStatic* kept_part_alone(App& app, std::size_t part);
// A kept moving structure made from the same part, riders, transforms and riders' offsets, or null.
std::shared_ptr<const ExactMover> kept_mover(const App& app, std::size_t part, const std::vector<std::size_t>& riders);
// Keeps a session's moving structure for later presses of the same part and riders (at most
// App::kKeptMovers, and App::kKeptPartTriangles in all: the oldest go first).
void keep_mover(App& app, std::size_t part, const std::vector<std::size_t>& riders, const DragSession& session);

}  // namespace ofs::viewer

// The drag's collision checkers (src/core/collision_check.h).
#include "src/core/collision_check.h"

#include <utility>

namespace ofs {

FramebufferCollisionChecker::FramebufferCollisionChecker(Renderer& renderer, const Scene& scene,
                                                         std::size_t moving_part, std::vector<std::size_t> static_parts,
                                                         const glm::dvec3& view_direction, int resolution)
    : fb_(renderer, scene, resolution), part_(moving_part), statics_(std::move(static_parts)) {
  fb_.set_view_direction(view_direction);
}

namespace {
thread_local FramebufferCheckTally tally;
}  // namespace

FramebufferCheckTally framebuffer_check_tally() { return tally; }

Relation FramebufferCollisionChecker::relation(const glm::dvec3& t) {
  const bool pen = fb_.penetrating(part_, t, statics_);
  ++tally.queries;
  if (fb_.last().decided_by == FramebufferCollision::Decision::Image) ++tally.by_image;
  return pen ? Relation::Penetrating : Relation::Separate;
}

std::unique_ptr<CollisionChecker> make_collision_checker(CollisionCheck check, const ExactMover& mover,
                                                         const ExactStatic& statics, Renderer& renderer,
                                                         const Scene& scene, std::size_t part,
                                                         const glm::dvec3& view_direction, int resolution) {
  if (check == CollisionCheck::Exact) return std::make_unique<ExactCollisionChecker>(mover, statics);
  return std::make_unique<FramebufferCollisionChecker>(renderer, scene, part, scene.other_parts(part), view_direction,
                                                       resolution);
}

}  // namespace ofs

// CollisionChecker: the drag's interpenetration check behind one interface, so that a
// DragSession (and the benchmarks) can run the exact check (CGAL, geometry/exact/exact.h) or the
// framebuffer check of the paper's reference [11] (render/framebuffer_collision.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"
#include "geometry/scene.h"
#include "render/framebuffer_collision.h"
#include "render/renderer.h"
#include "src/core/technique.h"

namespace ofs {

class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  // The relation of the moving part at world translation t (the pose, as Part::translation)
  // to the static parts the checker was made for. Exact: Separate, Contact or Penetrating.
  // Framebuffer: Penetrating or Separate only (an image cannot tell contact from a gap).
  virtual Relation relation(const glm::dvec3& t) = 0;
  virtual CollisionCheck kind() const = 0;
};

// classify() on structures built elsewhere (the drag builds them once at grab time); both must
// outlive the checker. Cost: that of classify (see geometry/exact/exact.h).
class ExactCollisionChecker final : public CollisionChecker {
 public:
  ExactCollisionChecker(const ExactMover& mover, const ExactStatic& statics) : mover_(mover), statics_(statics) {}
  Relation relation(const glm::dvec3& t) override { return classify(mover_, t, statics_); }
  CollisionCheck kind() const override { return CollisionCheck::Exact; }

 private:
  const ExactMover& mover_;
  const ExactStatic& statics_;
};

// FramebufferCollision::penetrating for one moving part against fixed static parts, along a
// fixed view direction (the drag passes the camera's forward). renderer and scene must outlive
// it; the renderer's GL context must be current at every call. Throws ofs::Error for a bad
// resolution or direction (see FramebufferCollision).
class FramebufferCollisionChecker final : public CollisionChecker {
 public:
  FramebufferCollisionChecker(Renderer& renderer, const Scene& scene, std::size_t moving_part,
                              std::vector<std::size_t> static_parts, const glm::dvec3& view_direction, int resolution);
  Relation relation(const glm::dvec3& t) override;
  CollisionCheck kind() const override { return CollisionCheck::Framebuffer; }
  FramebufferCollision& test() { return fb_; }

 private:
  FramebufferCollision fb_;
  std::size_t part_;
  std::vector<std::size_t> statics_;
};

// A tally of FramebufferCollisionChecker::relation calls made on this thread (by every such
// checker, since the thread started), by the path that decided each one
// (FramebufferCollision::Stats::decided_by). For callers that cannot reach a checker, such as a
// DragSession's private one: benchmarks/bench_task.cpp takes the difference over one drag (its
// fb_decided_steps). Never reset; take differences. The exact checker does not count here.
struct FramebufferCheckTally {
  std::uint64_t queries = 0;   // relation() calls
  std::uint64_t by_image = 0;  // of which an image pass gave the answer (Decision::Image)
};
FramebufferCheckTally framebuffer_check_tally();

// The checker for `check`: Exact wraps (mover, statics); Framebuffer makes a
// FramebufferCollisionChecker for (renderer, scene, part, all other parts, view direction,
// resolution). The exact structures must outlive the result in both cases (the framebuffer
// checker does not use them, but callers keep one lifetime rule).
std::unique_ptr<CollisionChecker> make_collision_checker(CollisionCheck check, const ExactMover& mover,
                                                         const ExactStatic& statics, Renderer& renderer,
                                                         const Scene& scene, std::size_t part,
                                                         const glm::dvec3& view_direction, int resolution);

}  // namespace ofs

// The drag techniques behind one interface: each moves the part one step toward the cursor
// through the drag's shared context (src/core/drag_context.h). OFS (the paper's; with its
// tight-fit guide and keep-clearance variant: src/core/ofs_technique.h), visible (the foremost
// surface overlapping the part), mouse-ray (the surface under the cursor), and the plane
// techniques (view plane, axis: the handles and the free-space lift).
#pragma once
#include <memory>
#include <optional>

#include "src/core/drag_context.h"
#include "src/core/drag_types.h"
#include "src/core/technique.h"

namespace ofs {

class DragMates;

class DragTechnique {
 public:
  virtual ~DragTechnique() = default;
  // One step toward the ray of `pixel`, from the pose c.translation: the new pose in
  // DragStep::translation (world), its mode, surface and moves; the technique's timings in tm.
  // The session writes the pose back, classifies it and fills the rest of the step. Throws what
  // the exact core throws (ofs::Error).
  virtual DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) = 0;
  // The part was put at a pose from outside (Depth-Pop): what earlier steps left is dropped.
  virtual void placed() {}
  // What holds the part in a fit now, for the mate it ends in: the channel's line, pinned.
  virtual std::optional<glm::dvec3> channel() const { return std::nullopt; }
  virtual bool pinned() const { return false; }
};

// The technique `t` over context `c` (which must outlive it); OFS also reads and releases the
// drag's mates.
std::unique_ptr<DragTechnique> make_technique(const Technique& t, DragContext& c, DragMates& mates);

}  // namespace ofs

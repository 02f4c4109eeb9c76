// The OFS technique (Oh & Stuerzlinger 2005, with the exact core deciding every pose): the
// step in the paper's order, stage by stage (DESIGN.md, "The drag step"): what the last step
// left, the fits that hold the part before any plane move, the back-face image and the surface
// chosen from it, the move on its plane, the check, the tight-fit guide's settling or blocked
// move rules, and the pop.
#pragma once
#include <memory>
#include <optional>

#include "src/core/drag_context.h"
#include "src/core/drag_mates.h"
#include "src/core/drag_pop.h"
#include "src/core/drag_technique.h"
#include "src/core/keep_clearance.h"
#include "src/core/side_thread.h"
#include "src/core/tight_fit_guide.h"

namespace ofs {

class OfsTechnique final : public DragTechnique {
 public:
  // Starts in the channel of an axial mate at the press (mates.axial_channel()).
  OfsTechnique(DragContext& c, DragMates& mates);
  ~OfsTechnique() override;
  DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) override;
  void placed() override { guide_.forget(); }
  std::optional<glm::dvec3> channel() const override { return guide_.channel(); }
  bool pinned() const override { return guide_.pinned(); }

 private:
  // The step constrained by what the part is in before any plane move (a planar mate's plane,
  // a channel, a fit at the mouth it hovers over), or nothing.
  std::optional<DragStep> constrained_step(const Ray& ray, bool resuming, StepTimings& tm);
  // The pop's outcome into the step (its moves, mode and surface).
  glm::dvec3 take_pop(const PopOutcome& out, DragStep& step);

  DragContext& c_;
  DragMates& mates_;
  PopRules pop_;
  TightFitGuide guide_;
  KeepClearance keep_clearance_;
  std::unique_ptr<SideThread> side_;  // the pop's thread, made at the first blocked step
};

}  // namespace ofs

// A drag's mates (issue 16; geometry/mate.h): the constraint the scene's recorded mate of the
// part puts on the drag until the user pulls it out (tuning::kBreakawayPx), and the mate the
// drag ends in, read from its exact contact.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>

#include "geometry/mate.h"
#include "src/core/drag_context.h"
#include "src/core/drag_pop.h"

namespace ofs {

class DragMates {
 public:
  // At the press: the scene's mate of the part (the last recorded), if DragOptions::mates.
  // Axial: the fit's line is the channel the drag starts in (axial_channel); pocket: held
  // (hold); planar: kept to the plane while it rests on the other part (planar_step).
  explicit DragMates(DragContext& c);

  // The axis of an axial mate at the press, until released: the OFS technique starts in that
  // channel.
  std::optional<glm::dvec3> axial_channel() const;
  // Whether a pocket mate holds the part at this step (the cursor within kBreakawayPx of its
  // grab point); an axial one is released once the part is out of its channel (in_channel false).
  bool hold(const Ray& ray, bool in_channel);
  // A planar mate's step: on the mate's plane, stopped at an obstacle (moves: MatePlane, Stopped);
  // nothing once it is released (pulled off, or slid off the other part) or seen edge-on.
  std::optional<DragStep> planar_step(const Ray& ray, const PopRules& pop);
  // The mate the part is in at its pose now: axial when `channel` (the fit's line) holds it,
  // pocket when `pinned` by one other part's contacts alone, planar when it rests face on face
  // on its movement surface; nothing otherwise.
  std::optional<Mate> mate_now(const std::optional<glm::dvec3>& channel, bool pinned) const;

  // The drag leaves the mate's constraint (a technique switched mid-drag: the Shift lift).
  void release() { released_ = released_ || at_press_.has_value(); }

  const std::optional<Mate>& at_press() const { return at_press_; }
  bool released() const { return released_; }

 private:
  DragContext& c_;
  std::optional<Mate> at_press_;
  bool released_ = false;
  std::size_t other_k_ = 0;  // a planar mate's other part, in exact_static
  std::uint32_t face_ = 0;   // and its face (global id)
};

}  // namespace ofs

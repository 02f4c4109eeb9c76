// DragSession: one drag of one part, from press to release, with a selectable technique.
// begin (the constructor) renders the static scene's item/depth buffers once, builds the
// exact structures and records the grab point (the drag's context, src/core/drag_context.h);
// update(pixel) moves the part for one mouse event through the technique
// (src/core/drag_technique.h) and reports the step; the technique can change mid-drag
// (set_technique: the viewer's Shift lift) and the part can be put at a pose (place: Depth-Pop)
// without a new press; the scene itself changes only on commit().
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"
#include "geometry/scene.h"
#include "render/renderer.h"
#include "src/core/drag_context.h"
#include "src/core/drag_mates.h"
#include "src/core/drag_technique.h"
#include "src/core/drag_types.h"

namespace ofs {

class DragSession {
 public:
  // Begins a drag of scene.parts[part] pressed at `press` (top-left-origin pixel). Throws
  // ofs::Error if the press is outside the viewport or misses the part (unless
  // DragOptions::grab gives the grab point). `scene` and `renderer` must outlive the session.
  DragSession(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera, const Viewport& viewport,
              glm::dvec2 press, const DragOptions& options);
  ~DragSession();

  // One mouse event at `pixel`. Throws ofs::Error if the pixel is outside the viewport.
  DragStep update(glm::dvec2 pixel);
  // Where the last step was cut by the work budget (DragStep::cut), the steps at its pixel
  // until one is not, at most `max_steps`: the part catches up, as when the mouse rests before
  // the release (the viewer, `ofs replay`). Empty where it was not cut.
  std::vector<DragStep> catch_up(int max_steps = 200);
  // The technique from the next step on (the viewer's Shift lift onto the free-space plane, and
  // back), keeping the press, the structures, the riders and the pose; the new technique starts
  // from the pose alone (no movement surface, no memos of the old one's) and the mate the drag
  // began in is released (mate_released). The technique in use already: nothing changes.
  // Throws ofs::Error for keep-clearance with a technique other than OFS
  // (DragOptions::keep_clearance).
  void set_technique(const Technique& t);
  const Technique& technique() const { return c_.options.technique; }
  // Puts the part at translation t (world; Depth-Pop's contact poses along the ray) and
  // classifies it; the technique's memos of earlier poses and the movement surface are dropped,
  // and the press's mate is released. The caller chooses t (no check is made that it is free).
  void place(const glm::dvec3& t);
  // Depth-Pop (after Sun, Stuerzlinger & Shuralyov 2016): the wheel steps the part through the
  // contact poses along the last step's mouse ray (src/core/depth_stops.h), `steps` of them
  // (+ farther, - nearer): from a stop to its neighbour, from between stops to the nearest on
  // that side; the part is placed there (place). `count`: the stops along the ray (0: none, the
  // part stays); `stop`: the index of the one it is at now, nearest the viewer 0; none where it
  // was at the last stop that way (it stays).
  struct DepthPop {
    int count = 0;
    std::optional<int> stop;
  };
  DepthPop depth_pop(int steps);

  glm::dvec3 delta() const { return c_.translation - c_.start_translation; }  // since the press
  const glm::dvec3& part_translation() const { return c_.translation; }       // the pose, exactly
  const glm::dvec3& grab_point_at_press() const { return c_.grab_press; }
  std::size_t part() const { return c_.part; }
  // The ride-along group's other parts (scene indices; empty without DragOptions::group) and
  // a rider's pose now: its translation at the press moved as the part moved.
  const std::vector<std::size_t>& riders() const { return c_.riders; }
  glm::dvec3 rider_translation(std::size_t rider) const { return c_.rider_at(rider, c_.translation); }
  double begin_ms() const { return c_.begin_ms; }
  // The moving part's (or group's) exact structure, to keep for a later press of the same part
  // and riders (DragOptions::mover).
  const std::shared_ptr<const ExactMover>& exact_mover() const { return c_.exact_mover; }
  double tolerance() const { return c_.tolerance; }
  const std::vector<StoredPair>& stored_pairs() const { return c_.stored; }
  // The exact classification of the pose now (the last step's, or place's).
  Relation relation() const { return c_.last_relation; }
  // Writes the session's pose into the scene (the release), the riders' too, and the part's
  // mate: its old mates are dropped (it moved), the one it ends in (mate()) is recorded. A
  // session that is never committed leaves the scene as it was (a cancelled drag).
  void commit(Scene& scene) const;
  // The mate the part is in at its pose now, from the drag's exact contact: axial when a fit's
  // channel holds it (the line, the part it is in, the gap), pocket when it is pinned by one
  // other part's contacts alone, planar when it rests face on face on its movement surface;
  // nothing otherwise.
  std::optional<Mate> mate() const { return mates_.mate_now(technique_->channel(), technique_->pinned()); }
  // The scene's mate this drag began constrained by (DragOptions::mates: axial, pocket, or
  // planar while the part still rests on the other part), and whether the cursor pulled the part
  // out of it (or, planar, it slid off the other part).
  const std::optional<Mate>& mate_at_press() const { return mates_.at_press(); }
  bool mate_released() const { return mates_.released(); }

 private:
  DragContext c_;
  DragMates mates_;
  std::unique_ptr<DragTechnique> technique_;
  bool last_cut_ = false;  // the last step's DragStep::cut
};

}  // namespace ofs

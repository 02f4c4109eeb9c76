// The tight-fit guide: what the OFS step does where the paper's plane move alone cannot seat a
// part in a fit. It owns the channel a fit confines the part to (src/core/channel.h), the pin
// memo, the memos of guidance the work budget cut, and the guided slides (god-object motion
// along exact contacts, src/core/guided_slide.h) with their acceptance rules; it uses the
// context's fit snap (src/core/fit_snap.h). The OFS technique (src/core/ofs_technique.h) asks it
// at four stages of its step: before the plane move (carry_over, follow_fit), in the check
// (lifted_off_facet), and after the paper's snap (guide: the settling of a free move, or the
// rules of a blocked one, which end in the pop when none applies).
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "src/core/drag_context.h"
#include "src/core/drag_types.h"

namespace ofs {

// A round fit seen down its axis: a ring centring from the part's pose (FitSnap::ring_centrings)
// that keeps the grab point near the cursor, and the bore's axis pointed away from the viewer.
struct CentredFit {
  glm::dvec3 centred, down;
};
// Seen within tuning::kAlongAxisSin2 of a round fit's axis: its ring centrings from `from`
// that keep the grab point within the slide allowance of the cursor (also keep-clearance's).
std::vector<CentredFit> centrings_down_ray(const DragContext& c, const glm::dvec3& from, const Ray& ray);

class TightFitGuide {
 public:
  explicit TightFitGuide(DragContext& c) : c_(c) {}

  // The line the contacts confine the part to, if any (the mate the drag ends in reads it).
  const std::optional<glm::dvec3>& channel() const { return channel_; }
  // Starts in a channel (an axial mate at the press).
  void start_in_channel(const glm::dvec3& axis) { channel_ = axis; }
  // Whether the last step left the part pinned (a pocket).
  bool pinned() const { return pinned_last_; }
  // The part was placed from outside (Depth-Pop): what the last steps left is dropped.
  void forget();

  // Stage 0, at every step's start: the guidance the last step's work budget cut where it left
  // the part, kept only for a step from that pose at the same pixel (the mouse rests). Returns
  // whether a cut slide, settling or channel recognition goes on (then the step makes no plane
  // move: `guide` takes it up).
  bool carry_over(const glm::dvec3& pose, glm::dvec2 pixel);
  // Stage 1, before the plane move: in a channel, the pose along it nearest the ray; else, for
  // a part left hovering on its surface (separate, on a face), centred into a fit at its mouth
  // and taken in (fitted). Nothing: the plane move goes on.
  struct Held {
    glm::dvec3 translation;
    bool fitted = false;
  };
  std::optional<Held> follow_fit(const glm::dvec3& from, const Ray& ray, bool hovering);

  // Stage 5, the check's part: a move blocked on its float32 surface `surface_face`, lifted off
  // the facet it crossed and set down on the one under it (`to` becomes that; true), unless a
  // fit at `from` or the memos of a pinned or budget-stopped part say otherwise.
  bool lifted_off_facet(const glm::dvec3& from, glm::dvec3& to, const Ray& ray, std::uint32_t surface_face);

  // Stage 6, after the plane move, its check and the paper's snap.
  struct StepIn {
    Ray ray;
    glm::dvec2 pixel{0.0};
    glm::dvec3 from{0.0};                       // the last (valid) pose
    glm::dvec3 to{0.0};                         // the plane move's pose (`from` when resuming)
    bool blocked = false;                       // the check found the move penetrating
    std::optional<Impact> snap;                 // the snap that brought an unblocked move on a surface to `to`
    bool on_surface = false;                    // the move was on a surface's plane (StepMode::Surface)
    std::optional<std::uint32_t> prev_face;     // the surface the part was on
    std::optional<std::uint32_t> surface_face;  // the one this step moved on
    // Starts the pop (the last rule) on the second core while the rules before it run; called
    // at most when the rules may end in it.
    std::function<void()> start_pop;
  };
  struct Outcome {
    glm::dvec3 translation{0.0};
    std::vector<Move> moves;  // what the guidance did, to append to the step's
    bool cut = false;         // the work budget stopped it (DragStep::cut)
    bool pop = false;         // a blocked move no rule resolved: the pop decides
  };
  // The resumed guidance (carry_over), or: an unblocked move on a surface settled (a deepening,
  // else the fit snap); a blocked move's rules (the pin memo, the fit at the last pose, approach,
  // pull, deepen, pinned, else the pop). Then a channel recognised from what the slides met.
  Outcome guide(const StepIn& in);

 private:
  enum class SlideKind { Approach, Pull, Deepen };
  // A blocked move's slide that the rules' work budget stopped before the drag could take it:
  // how far it had got (a valid pose the part is not moved to), the contacts holding it there,
  // its goal and the legs it has run.
  struct SlideProgress {
    glm::dvec3 at{0.0}, goal{0.0};
    std::vector<glm::dvec3> held;
    int legs = 0;  // 0: none (nothing to go on with)
  };
  // One guided slide (src/core/tight_fit_slides.cpp) and its acceptance rule.
  struct SlideRequest {
    glm::dvec3 from{0.0}, goal{0.0};
    SlideKind kind = SlideKind::Approach;
    std::vector<glm::dvec3> supports;        // the surfaces it may slide on (their normals)
    std::vector<glm::dvec3> known_contacts;  // contacts holding it at `from` (not met again)
    // The rest of a slide the step budget cut (Resume::Slide), from where it stopped: taken
    // when it moves the part a quarter pixel (a deepening: not into free space).
    bool continuation = false;
    // A blocked move's rule (ChainMemo): the slide stops at `stop_until` (this thread's work
    // count; 0: never) even where the drag could not take it yet, and `going_on` (legs > 0) is
    // where such a stop left it: it goes on from there toward its goal.
    bool chain = false;
    std::uint64_t stop_until = 0;
    SlideProgress going_on;
  };
  struct SlideOutcome {
    std::optional<glm::dvec3> to;  // accepted: where the part goes
    bool pinned = false;           // it converged against three or more contacts (a pocket)
    bool cut = false;              // the step's budget stopped it, accepted so far
    std::vector<glm::dvec3> met;   // the contact normals it met (when accepted)
    SlideProgress unfinished;      // a chain's slide stopped short (legs > 0)
  };
  static SlideRequest request(const glm::dvec3& from, const glm::dvec3& goal, SlideKind kind,
                              const std::vector<glm::dvec3>& supports = {});
  SlideOutcome slide(const SlideRequest& rq, const Ray& ray) const;
  // Whether a deepening from t, resting on its movement surface (plane `surface`; `up`: the
  // snap's contact normal), could only skate along it: nothing within the slide allowance
  // rises above the plane.
  bool skate_only(const glm::dvec3& t, const Ray& ray, const FacePlane& surface, const glm::dvec3& up) const;
  // After a step that slid: enter a channel when one of the candidate lines is free at `t` and
  // the part cannot move sideways off it (there and one allowance further along; only further
  // along when `held_further_in`: a fit's walls gave the line, at its chamfered mouth).
  void maybe_enter_channel(const std::vector<glm::dvec3>& lines, const glm::dvec3& t, const Ray& ray,
                           bool held_further_in = false, const std::vector<glm::dvec3>& contacts = {});
  std::optional<glm::dvec3> follow_channel(const glm::dvec3& from, const Ray& ray);
  // The fit snap from `from`, then on along the fit's channel (entered); nothing if it does not go in.
  std::optional<glm::dvec3> fit_into(const glm::dvec3& from, const Ray& ray);
  // Seen down a round fit's axis: centred on it, then down it, when that goes kDeepenGainPx deeper.
  std::optional<glm::dvec3> drop_into(const glm::dvec3& from, const Ray& ray);
  // A move on a float32 surface that crosses a neighbouring facet by its rounding: lifted off
  // along n (toward the part) by kLiftTolerances contact tolerances and set down on a facet
  // parallel to the surface. Nothing when that fails, or with a zero tolerance (exact data).
  std::optional<glm::dvec3> lift_off_facets(const glm::dvec3& from, const glm::dvec3& t, const glm::dvec3& n) const;

  struct Step;  // one step's guidance in progress (tight_fit_guide.cpp)
  void settle(Step& s, glm::dvec3& t, const std::optional<Impact>& snap = std::nullopt);
  void recognise_channel(Step& s, const glm::dvec3& t2);
  SlideOutcome run_slide(Step& s, const SlideRequest& rq);
  // The fit at the step's last pose (fit_into), looked for once a step at most.
  const std::optional<glm::dvec3>& fit_here(const glm::dvec3& from, const Ray& ray);
  void resolve_blocked(Step& s, glm::dvec3& t2);
  void resume_cut(Step& s, glm::dvec3& t2);

  DragContext& c_;
  std::optional<glm::dvec3> channel_;  // the line the contacts confine the part to, if any
  // Pinned last step at `pose`, pushed along unit `push`: pushed the same way again from there,
  // the same contacts hold it (the slides are not redone).
  struct PinMemo {
    glm::dvec3 pose;
    glm::dvec3 push;
  };
  std::optional<PinMemo> pin_memo_;
  // A blocked move whose rules the rules' work budget stopped before one applied (moves "kept
  // cut"): the part stayed at `pose`. The next step from there at the same pixel (the mouse
  // rests: the viewer's go_on, catch_up) goes on with rule `rule` (1 approach, 2 pull, 3
  // deepen) from where its slide got to; the rules before it are not run again. A step at
  // another pixel starts them again (a slide suspended toward the last pixel's goal and taken up
  // under the new cursor goes elsewhere than either: a turned pin then missed its bore). So a
  // blocked step costs the budget and one leg (the ToyCar's glass in its frame: 4.8M work units
  // in one step before), and the rules' answer comes once the mouse rests.
  struct ChainMemo {
    glm::dvec3 pose{0.0};
    glm::dvec2 pixel{0.0};
    int rule = 1;
    SlideProgress slide;
    bool pinned = false;  // the approach's (it converged against three contacts)
  };
  std::optional<ChainMemo> chain_memo_, chain_now_;  // kept for the next step; taken up by this one
  // Where the step's work budget cut its guidance (DragStep::cut), what the next step at the same
  // pixel from the pose it left (`at`) goes on with: the slide it stopped (toward `goal`, with
  // the contacts it holds there: deepen, pull), the settling (a deepening, else the fit snap) it
  // did not start after a snap or a slide, or the channel recognition from `lines`.
  struct Resume {
    enum What { Slide, Settle, Channel } what = Slide;
    glm::dvec3 at{0.0};
    glm::dvec2 pixel{0.0};
    SlideKind kind = SlideKind::Approach;  // Slide
    glm::dvec3 goal{0.0};
    std::vector<glm::dvec3> held;
    std::optional<Impact> snap;     // Settle: the snap that brought the part to `at`, if one did
    std::vector<glm::dvec3> lines;  // Channel: maybe_enter_channel's candidates
  };
  std::optional<Resume> resume_, resume_now_;  // kept for the next step; taken up by this one
  std::optional<glm::dvec3> fitted_;           // fit_here's answer this step, once tried
  bool fit_tried_ = false;
  bool pinned_last_ = false;  // the last step left the part pinned (a pocket)
  bool guided_last_ = false;  // the last blocked step was guided by the fit or the approach (the pop's start)
};

}  // namespace ofs

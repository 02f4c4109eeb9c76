// The drag's pop (the paper's negative mindiff: a move that would interpenetrate brings the part
// to the front) and where a popped part lands: on a surface that supports it (issue 13), else
// stopped at the obstacle, else (from free space) in front of whatever the mouse ray meets.
// Also the surface rule the plane move shares with it: a part on a surface moves only onto
// surfaces that support it.
#pragma once
#include <atomic>
#include <cstdint>
#include <future>
#include <optional>
#include <utility>
#include <vector>

#include "src/core/drag_context.h"
#include "src/core/surface_choice.h"

namespace ofs {

class SideThread;

// What supports a part: the scene's up, or the wall it slides on. on_surface: it was on a
// surface, so with no support it stops at the obstacle.
struct PopSupport {
  glm::dvec3 up;
  bool on_surface;
  std::optional<FacePlane> wall;  // the steep face a wall-slider is on: it lands only in that plane
};

struct PopOutcome {
  enum Kind { Landed, Stopped, Popped, Kept } kind;
  glm::dvec3 translation;
  std::optional<std::uint32_t> face;  // the surface it is on afterwards (none: in front of what was hit)
};

struct Landing {
  glm::dvec3 translation;
  std::uint32_t face;
};

// The pop's rules over one drag's context (only read).
class PopRules {
 public:
  explicit PopRules(const DragContext& c) : c_(c) {}
  // The pop onto a surface: the first candidate (in order) on whose plane the part, placed
  // along the ray from t, rests in contact; at most `tries` placements. rise_only: only planes
  // above the part's lowest point (the pop; the visible technique lands on any).
  std::optional<Landing> land_on_surfaces(const glm::dvec3& t, const std::vector<SurfaceCandidate>& cands,
                                          const Ray& ray, int tries, bool rise_only) const;
  // The movement surfaces a part on c_.current_face may take (issue 13), best first.
  std::vector<SurfaceCandidate> supported_surfaces(const std::vector<SurfaceCandidate>& cands, const Ray& ray) const;
  // From `from` toward `to` as far as it goes, then along the obstacle within the plane of
  // normal `on` (a few exact legs).
  glm::dvec3 stop_at_obstacle(const glm::dvec3& from, const glm::dvec3& to, const glm::dvec3& on) const;
  // Where a part whose move from t_prev to t2 would penetrate goes when no fit guides it.
  PopOutcome pop_or_stop(const glm::dvec3& t_prev, const glm::dvec3& t2, const ItemDepth& back, SurfaceChoiceOptions so,
                         const Ray& ray, std::optional<std::uint32_t> was_on) const;

 private:
  // The drag's up where the part was on face `was_on` (none: free space).
  PopSupport pop_support(std::optional<std::uint32_t> was_on, const Ray& ray) const;
  // Whether scene face `face` (its normal on the viewer's side) is within kSupportDeg of
  // support.up and, for a part on a wall, lies in the wall's plane (within the contact tolerance).
  bool supports(std::uint32_t face, const PopSupport& support, const Ray& ray) const;
  std::vector<SurfaceCandidate> supporting_first(const std::vector<SurfaceCandidate>& cands, const PopSupport& support,
                                                 const Ray& ray) const;
  bool in_plane(std::uint32_t face, const FacePlane& wall) const;
  const DragContext& c_;
};

// pop_or_stop worked out ahead on a second thread while the tight-fit rules before it are
// tried: the same arguments, read when it starts; take() gives what pop_or_stop gives (waits,
// rethrows its error, adds its exact work to this thread's counters); dropped untaken, its
// queries are abandoned (ExactSideQueries: within 32 triangle pairs) and it is waited for, its
// work and any error discarded. Its queries run without the static set's memos, the context is
// only read meanwhile, and `rules`, `thread` and `back` must outlive it.
class PopAhead {
 public:
  PopAhead(const PopRules& rules, SideThread& thread, const glm::dvec3& t_prev, const glm::dvec3& t2,
           const ItemDepth& back, const SurfaceChoiceOptions& so, const Ray& ray, std::optional<std::uint32_t> was_on);
  ~PopAhead();
  PopAhead(const PopAhead&) = delete;
  PopAhead& operator=(const PopAhead&) = delete;
  PopOutcome take();

 private:
  std::atomic<bool> dropped_{false};
  std::future<std::pair<PopOutcome, ExactStats>> result_;
};

}  // namespace ofs

// The OFS step under "stop at clearance C" (issue 15, DragOptions::keep_clearance): the paper's
// surface choice and plane move, with the part held at C above its movement surface instead of
// on it, every move checked continuously against the clearance (geometry/exact/exact.h's
// clearance_impact) and the exact check, and a blocked move sliding on along what it met at C
// (collide and slide), then stopping: no pop, no fit guidance.
#pragma once
#include <cstdint>
#include <optional>

#include "src/core/drag_context.h"
#include "src/core/drag_pop.h"

namespace ofs {

class KeepClearance {
 public:
  KeepClearance(DragContext& c, const PopRules& pop) : c_(c), pop_(pop) {}
  // One step (moves: Plane or Free, then Held, Landed, Out, Stopped, Fit, Deepen).
  DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm);

 private:
  // From `from` toward `to` keeping the clearance (and never penetrating), sliding on along what
  // it meets for up to `legs` legs (within the plane of normal `on`, when given).
  struct ClearMove {
    glm::dvec3 translation;
    bool blocked;  // it did not reach `to`
  };
  ClearMove keep_clear(const glm::dvec3& from, const glm::dvec3& to, const std::optional<glm::dvec3>& on,
                       int legs) const;
  double clearance_slack() const;
  // The move along the mouse ray (along n where the ray grazes the plane, |n.d| < kGrazing)
  // that raises the part by `rise` along n.
  glm::dvec3 rise_along_ray(const glm::dvec3& n, double rise, const Ray& ray) const;
  std::optional<glm::dvec3> at_clearance_over(std::uint32_t face, const Ray& ray) const;
  bool clear_at(const glm::dvec3& t) const;
  bool below_plane(const glm::dvec3& t, std::uint32_t face) const;
  std::optional<glm::dvec3> centred_in(const glm::dvec3& from, const Ray& ray) const;
  std::optional<glm::dvec3> deeper_along(const glm::dvec3& from, const Ray& ray) const;
  std::optional<glm::dvec3> land_at_clearance(const glm::dvec3& t, std::uint32_t face, const Ray& ray) const;

  DragContext& c_;
  const PopRules& pop_;
};

}  // namespace ofs

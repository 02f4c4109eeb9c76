// Channels: the line of a rank-two contact set, lateral confinement, the nearest point to a ray.
#include "src/core/channel.h"

#include <algorithm>
#include <cmath>

#include "src/core/drag_tuning.h"

namespace ofs {

std::optional<glm::dvec3> channel_axis(const std::vector<glm::dvec3>& normals) {
  // Each pair of independent normals proposes its cross product; the proposal orthogonal to
  // the most normals wins (the walls of a hole, not the facets of its chamfer). Ties: the
  // pair furthest from parallel.
  std::optional<glm::dvec3> best;
  int best_support = 0;
  double best_len = 0.0;
  std::vector<glm::dvec3> unit;
  for (const auto& n : normals)
    if (glm::length(n) > 0) unit.push_back(glm::normalize(n));
  for (std::size_t i = 0; i < unit.size(); ++i)
    for (std::size_t j = i + 1; j < unit.size(); ++j) {
      const glm::dvec3 c = glm::cross(unit[i], unit[j]);
      const double len = glm::length(c);
      if (len < tuning::kOrthogonal) continue;
      const glm::dvec3 u = c / len;
      int support = 0;
      for (const auto& n : unit) support += std::abs(glm::dot(n, u)) <= tuning::kOrthogonal;
      if (support > best_support || (support == best_support && len > best_len))
        best = u, best_support = support, best_len = len;
    }
  if (!best) return std::nullopt;
  glm::dvec3 u = *best;
  for (int i = 0; i < 3; ++i)
    if (std::abs(u[i]) < 1e-9) u[i] = 0.0;
  return glm::normalize(u);
}

bool laterally_confined(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t, const glm::dvec3& axis,
                        double reach, const std::vector<glm::dvec3>& contacts) {
  // An orthonormal pair spanning the plane orthogonal to the axis.
  const glm::dvec3 helper = std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 p = glm::normalize(glm::cross(axis, helper));
  const glm::dvec3 q = glm::cross(axis, p);
  // Where the contacts point (the sum of their unit normals).
  glm::dvec3 away(0.0);
  for (const glm::dvec3& n : contacts)
    if (glm::length(n) > 0.0) away += glm::normalize(n);
  // Opposite directions first (0, 180, 90, 270, 45, 225, 135, 315 degrees): a part resting on
  // one side (a ball on a floor) is free on the other, and the first free leg ends the test;
  // those the contacts point along before the others (a stable sort: no contacts, that order).
  struct Way {
    glm::dvec3 w;
    double along;
  };
  std::vector<Way> ways;
  for (int k : {0, 4, 2, 6, 1, 5, 3, 7}) {
    const double a = k * M_PI / 4.0;
    const glm::dvec3 w = std::cos(a) * p + std::sin(a) * q;
    ways.push_back({w, glm::dot(w, away)});
  }
  std::stable_sort(ways.begin(), ways.end(), [](const Way& a, const Way& b) { return a.along > b.along; });
  for (const Way& way : ways) {
    const Impact imp = time_of_impact(mover, t, way.w, 0.0, reach, scene, ImpactUntil::FirstPenetration);
    if (!imp.hit) return false;
  }
  return true;
}

std::optional<LineToRay> nearest_on_line(const glm::dvec3& g, const glm::dvec3& axis, const Ray& ray) {
  const glm::dvec3 w = g - ray.origin;
  const double b = glm::dot(axis, ray.direction), d = glm::dot(axis, w), e = glm::dot(ray.direction, w);
  const double sin2 = 1.0 - b * b;
  if (sin2 <= 1e-12) return std::nullopt;
  LineToRay r;
  r.s = (b * e - d) / sin2;
  r.sin2 = sin2;
  const glm::dvec3 x = w + r.s * axis;
  r.distance = glm::length(x - glm::dot(x, ray.direction) * ray.direction);
  return r;
}

}  // namespace ofs

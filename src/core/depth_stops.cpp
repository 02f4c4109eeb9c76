// Depth-Pop: contact poses along the mouse ray.
#include "src/core/depth_stops.h"

#include <cmath>

namespace ofs {

std::vector<glm::dvec3> depth_stops(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t,
                                    const glm::dvec3& dir, double extent, int max_stops) {
  std::vector<glm::dvec3> stops;
  if (!(extent > 0.0)) return stops;
  glm::dvec3 cur = t - extent * dir;  // in front of everything (toward the viewer)
  if (classify(mover, cur, scene) == Relation::Penetrating) return stops;
  for (int guard = 0; guard < 4 * max_stops && int(stops.size()) < max_stops; ++guard) {
    const double reach = glm::dot(t - cur, dir) + extent;
    if (!(reach > 0.0)) break;
    Impact land = time_of_impact(mover, cur, dir, 0.0, reach, scene, ImpactUntil::FirstPenetration);
    if (!land.hit) break;
    const glm::dvec3 p = land.translation;
    if (classify(mover, p, scene) != Relation::Penetrating && (stops.empty() || stops.back() != p)) stops.push_back(p);
    // Past this obstacle: a little deeper (penetrating), then out on its far side.
    double eps = 1e-7 * extent;
    glm::dvec3 q = p + eps * dir;
    while (classify(mover, q, scene) != Relation::Penetrating && eps < extent) {
      eps *= 10.0;
      q = p + eps * dir;
    }
    if (eps >= extent) break;
    auto out = back_out(mover, q, dir, scene);
    if (!out || !(glm::dot(out->translation - p, dir) > 0.0)) break;
    cur = out->translation;
  }
  return stops;
}

int nearest_stop(const std::vector<glm::dvec3>& stops, const glm::dvec3& t, const glm::dvec3& dir) {
  int best = -1;
  double bd = INFINITY;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const double d = std::abs(glm::dot(stops[i] - t, dir));
    if (d < bd) bd = d, best = int(i);
  }
  return best;
}

}  // namespace ofs

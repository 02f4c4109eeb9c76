// Live clearance (src/core/clearance.h).
#include "src/core/clearance.h"

#include <algorithm>
#include <optional>

namespace ofs {

std::optional<Clearance> clearance_at(const Scene& scene, const ExactMover& mover, const glm::dvec3& t,
                                      const ExactStatic& statics, double tolerance, bool stored,
                                      std::optional<Relation> relation) {
  if (statics.triangle_count() == 0) return std::nullopt;
  if (stored) {
    // A stored fit still interfering: the deepest such pair, its depth negated.
    std::optional<Clearance> deepest;
    for (const PartContact& c : part_contacts(mover, t, statics))
      if (c.depth > tolerance && (!deepest || -c.depth < deepest->distance))
        deepest = Clearance{-c.depth, c.scene_part, c.point, c.point, ClosestFeature::Face, ClosestFeature::Face};
    if (deepest) return deepest;
  }
  // In contact a touching pair is within rounding (and the tolerance) of distance 0; apart, a
  // gap within the contact tolerance (float data resting a few ulps off its surface) need not
  // be searched further: the readout is then within the tolerance of the least (0 on exact data).
  const double stop =
      relation && *relation != Relation::Separate ? tolerance + 1e-9 * (glm::length(t) + 1.0) : tolerance;
  const ClosestPoints cp =
      relation ? closest_points(mover, t, statics, *relation, stop) : closest_points(mover, t, statics);
  if (!(cp.distance < HUGE_VAL)) return std::nullopt;
  return Clearance{cp.distance,      scene.face(cp.static_face).part, cp.on_mover, cp.on_static, cp.mover_feature,
                   cp.static_feature};
}

}  // namespace ofs

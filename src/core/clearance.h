// Live clearance (issue 15): how far the moved part (or its ride-along group) is from the
// nearest other part, which part that is, and the two closest points and their features; a
// stored interference (a press fit as exported) still engaged reads as its depth, negated.
#pragma once
#include <cstddef>
#include <optional>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"
#include "geometry/scene.h"

namespace ofs {

struct Clearance {
  // > 0: the gap (Euclidean, exact to the rounding of a triangle-triangle distance); 0: touching
  // (decided exactly); < 0: a pair interfering deeper than the tolerance (a stored fit), its
  // max-norm depth negated.
  double distance = 0.0;
  std::size_t part = 0;                     // scene index of the part that realises it
  glm::dvec3 on_moved{0.0}, on_other{0.0};  // the closest points (world); an interference: its witness twice
  ClosestFeature moved_feature = ClosestFeature::Face, other_feature = ClosestFeature::Face;
};

// The clearance of `mover` at world translation t from the parts of `statics` (at their
// allowances: the tolerance, or a stored pair's), built from `scene`. stored: when some pairs may
// be stored interfering (the drag's stored pairs), those deeper than `tolerance` are measured
// first (one part_contacts traversal). relation: classify(mover, t, statics) when known (the
// drag has it each step): in contact the touching pair that classify met, else the first found,
// settles it; apart, a gap found within `tolerance` is reported as it is (within the tolerance
// of the least; geometry/exact/exact.h's closest_points with a known relation). Nothing when the
// static side is empty. Cost: closest_points (geometry/exact/exact.h), plus that traversal.
std::optional<Clearance> clearance_at(const Scene& scene, const ExactMover& mover, const glm::dvec3& t,
                                      const ExactStatic& statics, double tolerance, bool stored,
                                      std::optional<Relation> relation = std::nullopt);

}  // namespace ofs

// A brute-force exact reference for the benchmarks: the relation (Separate / Contact /
// Penetrating) of a translated part to static parts, decided with CGAL's Epeck (exact rational
// constructions) on every triangle pair whose boxes overlap, with no code shared with the
// accelerated core (geometry/exact_*.cpp). Slow by design: O(F_m * F_s) box tests per query.
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact.h"
#include "geometry/scene.h"

namespace ofs {

// Inputs: scene; moving part index; t = its world translation (as Part::translation; vertices
// are the rest-pose world vertices as doubles, v + t formed exactly); static part indices (each
// at its own Part::translation; the moving part is skipped if listed).
// Output: Penetrating when
//   (a) two non-coplanar triangles share a point interior to both (a transversal crossing;
//       counts for open meshes too), or, when both meshes are closed,
//   (b) coplanar triangles of the same orientation overlap with positive area, or
//   (c) a sample point of one surface (every vertex, edge midpoint and triangle centroid) lies
//       strictly inside the other solid (exact ray parity, the ray re-cast on degeneracies);
// else Contact when some pair of triangles touches; else Separate.
// Completeness: (a)-(c) are exact and together find every interpenetration of closed
// polyhedra except one whose every overlap is bounded by face boundaries (no crossing) with no
// sample point strictly inside; the benchmark poses (translations of welded closed meshes near
// contact) do not produce that case in practice, and such disagreements would show as
// mismatches in the report, not be hidden. Degenerate (zero-area) triangles are skipped.
// Throws ofs::Error for an index out of range. Cost: seconds for 10^3 x 10^3 triangles in contact.
Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts);

}  // namespace ofs

// A brute-force exact reference for the benchmarks: the relation (Separate / Contact /
// Penetrating) of a translated part to static parts, decided with CGAL's Epeck (exact rational
// constructions) on every triangle pair whose boxes overlap, with no code shared with the
// accelerated core (geometry/exact/*.cpp). Slow by design: O(F_m * F_s) box tests per query.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/exact/exact.h"
#include "geometry/scene.h"

namespace ofs {

// Inputs: scene; moving part index; t = its world translation (as Part::translation; vertices
// are the rest-pose world vertices as doubles, v + t formed exactly); static part indices (each
// at its own Part::translation; the moving part is skipped if listed).
// Output: Penetrating when
//   (a) two non-coplanar triangles share a point interior to both (a transversal crossing;
//       counts for open meshes too), or, when both meshes are closed,
//   (b) coplanar triangles of the same orientation overlap with positive area, or, per closed
//       shell (a part's connected components by shared edges after welding equal positions,
//       found here, whose every edge has two triangles; all of a part stated closed), whether
//       or not the parts are closed as a whole,
//   (c) a sample point of one side's closed shells (every vertex, edge midpoint and triangle
//       centroid) lies strictly inside the solid bounded by the other side's closed shells
//       (exact ray parity over all of them, the ray re-cast on degeneracies);
// else Contact when some pair of triangles touches; else Separate.
// Completeness: (a)-(c) are exact and together find every interpenetration of closed
// polyhedra except one whose every overlap is bounded by face boundaries (no crossing) with no
// sample point strictly inside; the benchmark poses (translations of welded closed meshes near
// contact) do not produce that case in practice, and such disagreements would show as
// mismatches in the report, not be hidden. Degenerate (zero-area) triangles are skipped.
// Throws ofs::Error for an index out of range. Cost: seconds for 10^3 x 10^3 triangles in contact.
Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts);

// The same with a contact tolerance (geometry/tolerance.h): static part k may interfere with
// the mover down to allowance[k] >= 0 (the tolerance, or a stored pair's depth + tolerance).
// (a) counts only when the pair's interiors cross at each of the 8 corners y of the cube
// [-r, r]^3 added to the mover (the open crossing set is convex: a cube lies in it iff its
// corners do, so this is "no translation of max-norm <= r separates them": the core's
// definition, per triangle pair); (b) only at r = 0; (c) at r > 0 only for closed shells that
// touch nothing of the other side (containment, as the core's rule 5).
// skip_volume[k] (optional): no (b) or (c) for part k (a stored containment). The single
// `tolerance` overload gives every part that allowance. Throws as above, and for a negative
// allowance or a size mismatch. Cost: up to 8 times the above on crossing pairs.
Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts, double tolerance);
Relation reference_classify(const Scene& scene, std::size_t moving_part, const glm::dvec3& t,
                            const std::vector<std::size_t>& static_parts, const std::vector<double>& allowance,
                            const std::vector<bool>& skip_volume = {});
// How deep the mover at t interferes with part `other`: the largest r at which some pair still
// crosses by (a) at allowance r, by bisection (a lower bound, to 1e-13 of the pair's size); 0 when no pair
// crosses. Cost: a bisection of 8-corner tests per crossing pair that can raise the maximum.
double reference_depth(const Scene& scene, std::size_t moving_part, const glm::dvec3& t, std::size_t other);

}  // namespace ofs

namespace ofs {

// Exact answer of a time-of-impact query: hit, and s rounded to the nearest double (a tie to
// the larger, as Impact::s).
struct ReferenceImpact {
  bool hit = false;
  double s = 0.0;
};

// Exact references for CONVEX closed meshes (each mesh the boundary of the convex hull of its
// vertices, faces outward), for the exact core's property tests; no code shared with the core.
// The mover's vertices are placed at mesh vertex + t (exactly), the statics at their vertices.
// Inputs are not checked (a non-convex mesh gives meaningless answers): tests only.
class ReferenceConvexScene {
 public:
  // Cost: O(E_m * E_s) exact support values per static (precomputed once).
  ReferenceConvexScene(const Mesh& mover, const std::vector<Mesh>& statics);
  ~ReferenceConvexScene();
  // Penetrating when for some static the intersection polytope (vertices of each inside the
  // other and edge-face intersection points, CGAL Epeck) has its centroid strictly inside
  // both; Contact when some intersection is non-empty; else Separate.
  Relation classify(const glm::dvec3& t) const;
  // The exact first s in [s_min, s_max] at which the mover at t0 + s d touches a static
  // (FirstTouch) or, for FirstPenetration, where the open set of s at which some interiors
  // overlap starts (the infimum of that set within [s_min, s_max]); from the Minkowski
  // difference's half-spaces in Gmpq. d must not be the zero vector.
  ReferenceImpact time_of_impact(const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                                 ImpactUntil until) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofs

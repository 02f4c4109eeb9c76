// The contact tolerance: how deep two parts may overlap and still count as touching.
//
// Definition (decided exactly, see geometry/exact/exact.h): a pair of triangles penetrates at
// tolerance eps when no translation y with max(|y.x|, |y.y|, |y.z|) <= eps of one of them
// separates them (makes their relative interiors disjoint); two parts penetrate when some
// pair of their triangles does, or (closed parts) when one of the volume rules holds with the
// same eps margin. eps = 0 is exact contact: touching is Contact, any crossing Penetrating.
#pragma once
#include <cmath>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// How far along unit normal n a translation within the max-norm tolerance can move a point:
// tolerance |n|_1 (a part settles up to that far into what it rests on, along n).
inline double tolerance_along(double tolerance, const glm::dvec3& n) {
  return tolerance * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
}

// The default tolerance for a scene, from what its data can be trusted to:
// - built-in scenes and files with OFS's lossless double positions: 0 (exact data);
// - float32 positions (glTF, STL, OBJ/OFF/PLY text): 4 float32 ulps of the largest world
//   coordinate (a float32-rounded vertex of a turned part misses its plane by up to ~1 ulp);
// - tessellated CAD imports: at least the tessellation's chordal deflection (two separately
//   tessellated fitting surfaces interfere by up to about that much).
// Cost: one pass over the vertices. Never negative; 0 for an empty scene.
double default_tolerance(const Scene& scene);

// 1 ulp of a float32 at magnitude |x| (the spacing of floats around x; 2^-149 at 0).
double float32_ulp(double x);

}  // namespace ofs

// The interference report (what CAD users know as Interference Detection): every pair of parts
// of a scene that interferes deeper than the contact tolerance, with its depth and a witness,
// and every pair in contact, decided by the exact core (geometry/exact/exact.h) at the scene's poses.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

struct PairReport {
  std::size_t a = 0, b = 0;  // part indices, a < b
  bool interferes = false;   // false: in contact (touching, or within the tolerance)
  // Max-norm depth of the deepest triangle pair (geometry/exact/exact.h); 0 for a contact, and for an
  // interference that is a containment without crossing surfaces.
  double depth = 0.0;
  glm::dvec3 point{0.0};                 // witness: where that pair meets (world, rounded)
  std::uint32_t face_a = 0, face_b = 0;  // global face ids of the witness pair
};

struct InterferenceReport {
  double tolerance = 0.0;
  std::vector<PairReport> interferences;  // by part a, then b
  std::vector<PairReport> contacts;       // by part a, then b
};

// Inputs: a finalized scene; tolerance eps >= 0 (geometry/tolerance.h; default_tolerance gives
// the data's). Output: the report. Cost: one exact structure build for the whole scene and one
// per part, and one full pair traversal per part (parts whose boxes meet nothing are skipped
// cheaply): about that of a drag start per part. Throws ofs::Error for a negative eps.
InterferenceReport check_interference(const Scene& scene, double tolerance);

}  // namespace ofs

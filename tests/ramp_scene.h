// Test scene for face-flush turning (src/core/flush_turn.h): a slab tilted 20 degrees about z
// and a 0.2 cube turned 30 degrees off it, resting on its lowest edge on the slab's top.
#pragma once
#include <cmath>
#include <string>

#include "geometry/exact/exact.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"
#include "geometry/scene.h"
#include "src/core/flush_turn.h"
#include "tests/test_exact_meshes.h"

namespace ofs::testing {

inline glm::dvec3 turn_z(const glm::dvec3& v, double deg) {
  const double a = glm::radians(deg), c = std::cos(a), s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

// The ramp: a slab tilted 20 degrees about z, its top through the origin (normal up the slope's
// side). The box: a 0.2 cube turned 50 degrees about z (30 degrees off the ramp), resting on its
// lowest edge on the ramp's top near the origin.
struct Ramp {
  Scene scene;
  std::size_t ramp = 0, box = 0;
  glm::dvec3 up{0.0};  // the ramp top's unit normal
};

inline Ramp ramp_scene() {
  Ramp r;
  const double tilt = 20.0;
  Mesh slab = make_box({-1.0, -0.1, -0.5}, {1.0, 0.0, 0.5});
  for (glm::dvec3& v : slab.vertices) v = turn_z(v, tilt);
  Mesh cube = make_box({-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1});
  for (glm::dvec3& v : cube.vertices) v = turn_z(v, tilt + 30.0);
  r.up = turn_z({0, 1, 0}, tilt);
  double lowest = INFINITY;
  for (const glm::dvec3& v : cube.vertices) lowest = std::min(lowest, glm::dot(r.up, v));
  for (glm::dvec3& v : cube.vertices) v -= lowest * r.up;  // the lowest edge on the top's plane
  r.scene.parts.push_back(ofs::test::make_part("ramp", slab));
  r.scene.parts.push_back(ofs::test::make_part("box", cube));
  r.scene.finalize();
  r.ramp = 0;
  r.box = 1;
  return r;
}

// The triangle of part k most nearly facing -n (the one to turn onto a face of normal n).
inline std::uint32_t facing(const Scene& s, std::size_t k, const glm::dvec3& n) {
  std::uint32_t best = 0;
  double most = -2.0;
  for (std::uint32_t t = 0; t < s.parts[k].mesh.triangles.size(); ++t) {
    const auto plane = face_plane(s, s.parts[k].first_face + t);
    if (plane && -glm::dot(plane->normal, n) > most) most = -glm::dot(plane->normal, n), best = t;
  }
  return best;
}

// The ramp's top triangle (its normal is the top's).
inline std::uint32_t top_face(const Ramp& r) {
  for (std::uint32_t t = 0; t < r.scene.parts[r.ramp].mesh.triangles.size(); ++t) {
    const std::uint32_t id = r.scene.parts[r.ramp].first_face + t;
    if (glm::dot(face_plane(r.scene, id)->normal, r.up) > 1.0 - 1e-12) return id;
  }
  return 0;
}

// Where the box turned flush will lie (under its raised side now: a 30-degree wedge of air), a
// small block on the ramp, clear of the box as it stands: the part "block".
inline void add_block_under_turn(Ramp& r, std::uint32_t face, std::uint32_t onto, double tolerance) {
  const FlushTurn free = flush_turn(r.scene, r.box, face, onto, tolerance);
  Part flat = r.scene.parts[r.box];
  flat.transform = free.transform;
  Bounds b;
  for (const glm::dvec3& v : flat.world_vertices_at_rest()) b.add(v + free.translation);
  const glm::dvec3 d = b.center() - free.pivot;
  const glm::dvec3 toward = glm::normalize(d - glm::dot(d, r.up) * r.up);
  const glm::dvec3 at = free.pivot + 0.15 * toward;  // on the ramp, under the far half of the flat box
  Mesh block = make_box({-0.01, 0.0, -0.01}, {0.01, 0.02, 0.01});
  for (glm::dvec3& v : block.vertices) v = turn_z(v, 20.0) + at;
  r.scene.parts.push_back(ofs::test::make_part("block", block));
  r.scene.finalize();
}

}  // namespace ofs::testing

// Exact face-flush turning (issue 16, part 2): turn a part so that one of its planar faces lies
// flush (antiparallel, coplanar) on a face of another part, about the contact point, then settle
// it onto that face by an exact time of impact; refused when the turned part would
// interpenetrate anything.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "geometry/scene.h"

namespace ofs {

struct FlushTurn {
  glm::dmat4 transform{1.0};        // the part's new transform (the turn composed in)
  glm::dvec3 translation{0.0};      // its new translation (the settle along the target's normal added)
  glm::dquat rotation{1, 0, 0, 0};  // the turn, world frame, unit (w, x, y, z)
  glm::dvec3 pivot{0.0};            // the world point turned about: the part's point closest to the target face
  double angle_deg = 0.0;           // the turn's angle
  double flatness = 0.0;            // the largest distance of the face's corners from the target's plane
};

// Turns scene.parts[part] so that its face `face` (a triangle index in that part's mesh) becomes
// antiparallel to scene face `onto` (a global face id of another part: Scene::face) and
// coplanar with it. The rotation is the shortest arc between the two world normals (a half turn
// about an axis perpendicular to them when they are parallel), in doubles: the turned normal is
// antiparallel to the target's within the rounding (~1e-15 rad), not exactly. It is about the
// pivot, the part's point closest to the target face (its contact, when it rests there); the
// part is then placed flush along the target's normal, lifted by 1e-6 of its size and settled
// back by an exact time of impact, which decides the contact exactly on the rotated doubles.
// The result is checked like every pose, at `tolerance` (geometry/tolerance.h): never penetration,
// stopped by the target (touching it exactly, or a rounding short of it where float data makes
// the exact contact unrepresentable on the line); then every corner of the face is within tolerance |n|_1 (how far the
// max-norm tolerance lets a part settle into what it rests on) + 1e-9 of the part's size of the target's plane
// (`flatness`). Throws ofs::Error, one line naming the parts and faces, when an index is out of range, a face is
// degenerate, the target is the part's own, the turned part would interpenetrate a part (named), or the settle meets
// another part first (named) or does not end flush on the target. Cost: the exact structures of the scene (O(F log F)),
// one closest-points query, one time of impact and one classification.
FlushTurn flush_turn(const Scene& scene, std::size_t part, std::uint32_t face, std::uint32_t onto, double tolerance);

// The face of part `part` to turn onto scene face `onto`: its triangle whose normal is most nearly
// antiparallel to onto's (of those within 1e-9, the one nearest to onto's plane). Cost O(F).
std::uint32_t face_to_turn(const Scene& scene, std::size_t part, std::uint32_t onto);

// The scene face (of another part) that part `part` rests on: the other side of its closest
// points to the rest of the scene; nothing when the nearest part is farther than 1e-6 of the
// part's size (it rests on nothing). Cost: the exact structures and one closest-points query.
std::optional<std::uint32_t> resting_face(const Scene& scene, std::size_t part, double tolerance);

// The shortest-arc rotation taking unit vector a to unit vector b (a half turn about an axis
// perpendicular to a when b = -a).
glm::dquat rotation_between(const glm::dvec3& a, const glm::dvec3& b);

}  // namespace ofs

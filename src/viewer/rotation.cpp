// Quarter turns with an exact penetration check.
#include "src/viewer/rotation.h"

#include <cmath>
#include <vector>

#include "geometry/exact/exact.h"

namespace ofs::viewer {

glm::dmat4 quarter_turn(const Scene& scene, std::size_t part, int axis, int sign) {
  const Part& p = scene.parts[part];
  const Bounds b = scene.part_bounds(part);
  const glm::dvec3 c = b.empty ? p.translation : b.center();
  // Column-major: r[col][row]. A quarter turn about `axis`, entries 0 / +-1.
  glm::dmat4 r(0.0);
  r[3][3] = 1.0;
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the plane of rotation, right-handed
  r[axis][axis] = 1.0;
  const double s = sign >= 0 ? 1.0 : -1.0;
  r[i][j] = s;   // e_i -> s * e_j
  r[j][i] = -s;  // e_j -> -s * e_i
  // world' = R (world - c) + c with world = translation + T v:
  // T' = translate(R translation - R c + c - translation) * R * T.
  const glm::dmat3 r3(r);
  const glm::dvec3 offset = r3 * p.translation - r3 * c + c - p.translation;
  glm::dmat4 out = r * p.transform;
  out[3] += glm::dvec4(offset, 0.0);
  return out;
}

bool penetrates_with(const Scene& scene, std::size_t part, const glm::dmat4& transform) {
  if (scene.parts.size() < 2) return false;
  Part turned = scene.parts[part];
  turned.transform = transform;
  const std::vector<std::size_t> others = scene.other_parts(part);
  const ExactStatic st(scene, others);
  const ExactMover mover(turned);
  return classify(mover, turned.translation, st) == Relation::Penetrating;
}

int nearest_axis(const glm::dvec3& d) {
  const glm::dvec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return 0;
  return a.y >= a.z ? 1 : 2;
}

}  // namespace ofs::viewer

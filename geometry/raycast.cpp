// Ray casting in plain doubles (Moller-Trumbore).
#include "geometry/raycast.h"

#include <cmath>

#include <glm/glm.hpp>

namespace ofs {

std::optional<RayHit> raycast_part(const Scene& scene, std::size_t part_index, const Ray& ray,
                                   const glm::dvec3& extra_translation, const RaySpan& span) {
  if (span.empty()) return std::nullopt;
  const Part& part = scene.parts[part_index];
  // The ray taken into the mesh's own frame (the part's transform is affine, so a point at
  // distance t along the world ray is the point at parameter t along the mapped one): the
  // vertices are read as stored, not transformed and copied.
  const glm::dmat4 inv = glm::inverse(part.transform);
  const glm::dvec3 o(inv * glm::dvec4(ray.origin - part.translation - extra_translation, 1.0));
  const glm::dvec3 dir(inv * glm::dvec4(ray.direction, 0.0));
  const double dir_len2 = glm::dot(dir, dir);
  if (!std::isfinite(o.x + o.y + o.z) || !(dir_len2 > 0.0) || !std::isfinite(dir_len2)) return std::nullopt;
  const std::vector<glm::dvec3>& w = part.mesh.vertices;
  std::optional<RayHit> best;
  for (std::size_t f = 0; f < part.mesh.triangles.size(); ++f) {
    const glm::uvec3& tri = part.mesh.triangles[f];
    const glm::dvec3 a = w[tri.x], b = w[tri.y], c = w[tri.z];
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(dir, e2);
    const double det = glm::dot(e1, p);
    // Parallel or degenerate: |det| <= 1e-14 |e1| |e2| |dir| (squared: no roots).
    if (!(det * det > 1e-28 * glm::dot(e1, e1) * glm::dot(e2, e2) * dir_len2)) continue;
    const double inv_det = 1.0 / det;
    const glm::dvec3 s = o - a;
    const double u = glm::dot(s, p) * inv_det;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(dir, q) * inv_det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double dist = glm::dot(e2, q) * inv_det;
    if (dist <= 0.0 || dist <= span.min || dist > span.max) continue;
    if (!best || dist < best->distance)
      best = RayHit{dist, ray.origin + dist * ray.direction, static_cast<std::uint32_t>(f)};
  }
  return best;
}

RaySpan ray_span_kept(const Ray& ray, const std::optional<SectionPlane>& section) {
  if (!section) return RaySpan{};
  const double start = glm::dot(section->normal, ray.origin) - section->offset;  // <= 0: the origin is kept
  const double rate = glm::dot(section->normal, ray.direction);
  if (rate == 0.0) return start <= 0.0 ? RaySpan{} : RaySpan{0.0, 0.0};
  const double cross = -start / rate;  // where the ray meets the plane
  if (rate > 0.0) return RaySpan{0.0, start <= 0.0 ? cross : 0.0};
  return RaySpan{std::max(cross, 0.0), INFINITY};
}

std::optional<double> ray_plane(const Ray& ray, const glm::dvec3& normal, const glm::dvec3& point) {
  const double denom = glm::dot(normal, ray.direction);
  if (std::abs(denom) < 1e-12 * glm::length(normal)) return std::nullopt;
  return glm::dot(normal, point - ray.origin) / denom;
}

}  // namespace ofs

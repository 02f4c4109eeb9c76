// Ray casting in plain doubles (Moller-Trumbore).
#include "geometry/raycast.h"

#include <cmath>

namespace ofs {

std::optional<RayHit> raycast_part(const Scene& scene, std::size_t part_index, const Ray& ray,
                                   const glm::dvec3& extra_translation, const RaySpan& span) {
  if (span.empty()) return std::nullopt;
  const Part& part = scene.parts[part_index];
  std::vector<glm::dvec3> w = part.world_vertices_at_rest();
  const glm::dvec3 shift = part.translation + extra_translation;
  std::optional<RayHit> best;
  for (std::size_t f = 0; f < part.mesh.triangles.size(); ++f) {
    const glm::uvec3& tri = part.mesh.triangles[f];
    const glm::dvec3 a = w[tri.x] + shift, b = w[tri.y] + shift, c = w[tri.z] + shift;
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 p = glm::cross(ray.direction, e2);
    const double det = glm::dot(e1, p);
    const double scale = glm::length(e1) * glm::length(e2);
    if (!(std::abs(det) > 1e-14 * scale)) continue;  // parallel or degenerate
    const double inv = 1.0 / det;
    const glm::dvec3 s = ray.origin - a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(ray.direction, q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double dist = glm::dot(e2, q) * inv;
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

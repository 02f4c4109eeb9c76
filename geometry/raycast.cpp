// Ray casting in plain doubles (Moller-Trumbore).
#include "geometry/raycast.h"

#include <cmath>

#include <glm/glm.hpp>

namespace ofs {

namespace {

// Moller-Trumbore of the ray (o, dir: any length, the hit's parameter is its distance along
// the world ray) against each triangle of vertices `w` (a part's, in the ray's frame).
std::optional<RayHit> nearest_hit(const std::vector<glm::dvec3>& w, const std::vector<glm::uvec3>& triangles,
                                  const glm::dvec3& o, const glm::dvec3& dir, const Ray& ray, const RaySpan& span) {
  const double dir_len2 = glm::dot(dir, dir);
  if (!std::isfinite(o.x + o.y + o.z) || !(dir_len2 > 0.0) || !std::isfinite(dir_len2)) return std::nullopt;
  std::optional<RayHit> best;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const glm::uvec3& tri = triangles[f];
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

}  // namespace

std::optional<RayHit> raycast_part(const Scene& scene, std::size_t part_index, const Ray& ray,
                                   const glm::dvec3& extra_translation, const RaySpan& span) {
  if (span.empty()) return std::nullopt;
  const Part& part = scene.parts[part_index];
  const glm::dvec3 shift = part.translation + extra_translation;
  // A world vertex is A v + b (Part::rest_vertex: the transform's top three rows) + shift. Where
  // A is well conditioned the ray is taken into the mesh's own frame, A^-1 (x - b - shift) (the
  // hit's parameter along it is its distance along the world ray), and the vertices are read as
  // stored; else (a flattened or degenerate transform) the vertices are transformed.
  const glm::dmat3 a(part.transform);
  const glm::dvec3 b(part.transform[3]);
  const double det = glm::determinant(a);
  const double scale = glm::length(a[0]) * glm::length(a[1]) * glm::length(a[2]);
  if (std::isfinite(det) && std::abs(det) > 1e-9 * scale) {
    const glm::dmat3 inv = glm::inverse(a);
    return nearest_hit(part.mesh.vertices, part.mesh.triangles, inv * (ray.origin - b - shift), inv * ray.direction,
                       ray, span);
  }
  std::vector<glm::dvec3> w = part.world_vertices_at_rest();
  for (glm::dvec3& v : w) v += shift;
  return nearest_hit(w, part.mesh.triangles, ray.origin, ray.direction, ray, span);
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

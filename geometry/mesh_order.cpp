// Z-order (Morton) permutations of points, triangles' centroids.
#include "geometry/mesh_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ofs {

namespace {

std::uint64_t spread3(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::uint64_t morton_code(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& scale) {
  std::uint64_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double v = (p[k] - lo[k]) * scale[k];
    q[k] = v >= 0 && v <= 2097151.0 ? static_cast<std::uint64_t>(v) : 0;  // NaN -> 0
  }
  return spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
}

glm::dvec3 morton_scale(const glm::dvec3& extent) {
  glm::dvec3 scale(0.0);
  for (int k = 0; k < 3; ++k)
    if (extent[k] > 0 && std::isfinite(extent[k])) scale[k] = 2097151.0 / extent[k];
  return scale;
}

std::vector<std::uint32_t> spatial_order(const std::vector<glm::dvec3>& points) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  auto finite = [](const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  for (const glm::dvec3& p : points)
    if (finite(p)) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec3 scale = morton_scale(hi - lo);
  std::vector<std::uint64_t> code(points.size(), ~std::uint64_t(0));  // non-finite: last
  for (std::size_t i = 0; i < points.size(); ++i)
    if (finite(points[i])) code[i] = morton_code(points[i], lo, scale);
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

std::vector<std::uint32_t> triangle_spatial_order(const std::vector<glm::dvec3>& vertices,
                                                  const std::vector<glm::uvec3>& triangles) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<glm::dvec3> centres(triangles.size(), glm::dvec3(nan));
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const glm::uvec3& f = triangles[t];
    if (f.x < vertices.size() && f.y < vertices.size() && f.z < vertices.size())
      centres[t] = (vertices[f.x] + vertices[f.y] + vertices[f.z]) / 3.0;
  }
  return spatial_order(centres);
}

std::vector<std::uint32_t> vertices_by_first_use(const std::vector<glm::uvec3>& triangles,
                                                 const std::vector<std::uint32_t>& order, std::uint32_t vertex_count) {
  constexpr std::uint32_t kNone = ~std::uint32_t(0);
  std::vector<std::uint32_t> renumber(vertex_count, kNone);
  std::uint32_t next = 0;
  for (const std::uint32_t t : order) {
    if (t >= triangles.size()) continue;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = triangles[t][c];
      if (v < vertex_count && renumber[v] == kNone) renumber[v] = next++;
    }
  }
  for (std::uint32_t& r : renumber)
    if (r == kNone) r = next++;
  return renumber;
}

}  // namespace ofs

// Z-order (Morton) permutations of points, triangles' centroids.
#include "geometry/mesh_order.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ofs {

namespace {

// The 10 low bits of v spread to every third bit.
std::uint32_t spread3(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

std::vector<std::uint32_t> spatial_order(const std::vector<glm::dvec3>& points) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  auto finite = [](const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  for (const glm::dvec3& p : points)
    if (finite(p)) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec3 extent = hi - lo;
  std::vector<std::uint64_t> code(points.size(), ~std::uint64_t(0));
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!finite(points[i])) continue;
    std::uint32_t q[3];
    for (int a = 0; a < 3; ++a) {
      const double t = extent[a] > 0.0 ? (points[i][a] - lo[a]) / extent[a] : 0.0;
      q[a] = std::uint32_t(std::clamp(t, 0.0, 1.0) * 1023.0);
    }
    code[i] = spread3(q[0]) | (spread3(q[1]) << 1) | (spread3(q[2]) << 2);
  }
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

}  // namespace ofs

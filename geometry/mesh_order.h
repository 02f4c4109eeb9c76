// Spatial orders for drawing: a permutation that puts nearby primitives next to each other (the
// Z-order, or Morton order, of their centres). A software rasterizer (llvmpipe) bins each
// triangle into the screen tiles it covers and rasterizes tile by tile: triangles drawn in file
// order (a CAD export's order jumps across the part) scatter every tile's work through memory,
// while in Z-order consecutive triangles fall in the same tiles (the ToyCar's 109k triangles at
// 1200x760: 42 -> 30 ms a frame). Drawing only: the order changes no depth-tested image except
// where two faces of one part lie at exactly equal depth.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace ofs {

// The 63-bit Z-order (Morton) code of p: each axis quantized to 21 bits as (p - lo) * scale, a
// value outside [0, 2097151] (or NaN) counting as 0, x in the highest of each three bits. The
// exact core's BVH build sorts by it too (geometry/exact/structures.cpp).
std::uint64_t morton_code(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& scale);
// morton_code's scale for a box of this extent: 2097151 / extent per axis, 0 for an axis of no
// (or no finite) extent.
glm::dvec3 morton_scale(const glm::dvec3& extent);

// The indices 0..n-1 of `points` sorted by the Z-order of their positions in the points' own
// bounding box (morton_code); equal codes keep their order (the result is deterministic).
// O(n log n). Non-finite points sort last, in their order.
std::vector<std::uint32_t> spatial_order(const std::vector<glm::dvec3>& points);

// spatial_order of the triangles' centroids (indices into `vertices`; a triangle with an index
// out of range sorts last).
std::vector<std::uint32_t> triangle_spatial_order(const std::vector<glm::dvec3>& vertices,
                                                  const std::vector<glm::uvec3>& triangles);

// A renumbering of vertices 0..vertex_count-1 (entry v: v's new number) in the order the
// triangles, taken in `order`, first use them (corners in order); vertices no triangle uses
// follow, in their order. Uploaded so, each run of a spatial draw reads a compact range of the
// vertex buffer, which a software rasterizer shades once per draw instead of missing its small
// vertex cache (ToyCar, whole model in view: 23.7 -> 20.9 ms a frame; a 100k-triangle part's
// coverage pass 7.3 -> 6.6 ms). Indices out of range are ignored. O(n).
std::vector<std::uint32_t> vertices_by_first_use(const std::vector<glm::uvec3>& triangles,
                                                 const std::vector<std::uint32_t>& order, std::uint32_t vertex_count);

}  // namespace ofs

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

// The indices 0..n-1 of `points` sorted by the Z-order of their positions in the points' own
// bounding box (10 bits an axis); equal codes keep their order (the result is deterministic).
// O(n log n). Non-finite points sort last, in their order.
std::vector<std::uint32_t> spatial_order(const std::vector<glm::dvec3>& points);

// spatial_order of the triangles' centroids (indices into `vertices`; a triangle with an index
// out of range sorts last).
std::vector<std::uint32_t> triangle_spatial_order(const std::vector<glm::dvec3>& vertices,
                                                  const std::vector<glm::uvec3>& triangles);

}  // namespace ofs

// DrawChunks: a part's triangles in spatial order (geometry/mesh_order.h) cut into runs of a few
// hundred, each with its bounding box and the cone its face normals lie in, so that a draw
// skips whole runs no pixel can come from: outside the view frustum, wholly in the half the
// section plane cuts away, or, where GL culls one side's faces, wholly facing that side. A
// software rasterizer (llvmpipe) pays for every triangle it is given (vertex shading, clipping,
// setup, culling) whether it draws it or not; a cut-away half or a ball's front half given to
// it costs as much as drawn. Every test is conservative (a run is kept unless each of its
// triangles is certainly dropped, with a margin for float rounding), so the image is the one
// drawing everything gives.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace ofs {

struct DrawChunk {
  std::uint32_t first = 0, count = 0;  // triangles [first, first + count) of the draw order
  glm::dvec3 lo{0.0}, hi{0.0};         // box of their corners
  // Every non-degenerate triangle's unit normal (CCW) is within half_angle (radians) of axis;
  // half_angle < 0: no such cone below 90 degrees (no facing test).
  glm::dvec3 axis{0.0};
  double half_angle = -1.0;
};

// Chunks of `per_chunk` consecutive triangles (indices into `positions`, in draw order).
std::vector<DrawChunk> make_draw_chunks(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                                        std::uint32_t per_chunk = 256);

// The faces GL culls in the draw (glCullFace): none, the back or the front faces (CCW front).
enum class FaceCull { None, Back, Front };

// The chunks to draw, consecutive ones merged: counts (indices) and byte offsets into an index
// buffer of 3 x 32-bit indices per triangle, as glMultiDrawElements takes them.
struct ChunkDraws {
  std::vector<int> counts;
  std::vector<const void*> offsets;
  std::size_t triangles = 0;  // drawn
};

// modelview: the part's positions to eye space; projection: eye to clip space (either depth
// convention); eye_clip: the section's plane in eye space (kept where dot(eye_clip, eye) >= 0,
// as gl_ClipDistance[0]; (0,0,0,1) keeps everything). The facing test is made for a perspective
// projection and a modelview that keeps orientation only (else `cull` counts as None). Replaces
// `out`. O(chunks).
void visible_chunks(const std::vector<DrawChunk>& chunks, const glm::dmat4& modelview, const glm::dmat4& projection,
                    const glm::dvec4& eye_clip, FaceCull cull, ChunkDraws& out);

// glMultiDrawElements of GL_TRIANGLES with 32-bit indices over the bound vertex array.
void draw_chunks(const ChunkDraws& draws);

}  // namespace ofs

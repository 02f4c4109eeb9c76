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

// The faces GL culls in the draw (glCullFace): none, the back or the front faces (CCW front).
enum class FaceCull { None, Back, Front };

// A closed shell that bounds a solid (geometry/mesh_topology.h shell_solid_sides), as a draw
// sees it: its box in the draw's coordinates and its faces on the `hidden` side, which its
// other faces hide from every eye outside it.
struct DrawSolid {
  glm::dvec3 lo{0.0}, hi{0.0};
  FaceCull hidden = FaceCull::None;
};

struct DrawChunk {
  std::uint32_t first = 0, count = 0;  // triangles [first, first + count) of the draw order
  glm::dvec3 lo{0.0}, hi{0.0};         // box of their corners
  // Every non-degenerate triangle's unit normal (CCW) is within half_angle (radians) of axis;
  // half_angle < 0: no such cone below 90 degrees (no facing test).
  glm::dvec3 axis{0.0};
  double half_angle = -1.0;
  // Every triangle of the run lies on a solid whose faces on this side are hidden from an eye
  // outside it (None: not so); solid_lo, solid_hi: the box of those solids.
  FaceCull hidden = FaceCull::None;
  glm::dvec3 solid_lo{0.0}, solid_hi{0.0};
};

// Chunks of up to `per_chunk` consecutive triangles (indices into `positions`, in draw order).
// With `solid_of` (per triangle: an index into `solids`, or kNoSolid) a run is also cut where
// the hidden side of its triangles' solids changes, and takes that side (a caller that wants
// few runs orders the triangles by it).
inline constexpr std::uint32_t kNoSolid = 0xffffffffu;
std::vector<DrawChunk> make_draw_chunks(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::uvec3>& triangles, std::uint32_t per_chunk = 256,
                                        const std::vector<std::uint32_t>& solid_of = {},
                                        const std::vector<DrawSolid>& solids = {});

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

// A draw of both faces split by the faces each run can leave out: a run whose solids
// (DrawChunk::hidden) lie wholly in front of the near plane (so the eye is outside them and
// none of them is clipped open) and, with a section, wholly on its kept side, is drawn with
// their hidden faces culled; the rest with none. The same pixels as drawing every face (up to
// pixels where two faces round to one depth): from outside a solid, a ray meets its near side
// before its far side. Made for a perspective
// projection whose near plane is at `near` (eye distance), else everything is in `both`.
struct SidedDraws {
  ChunkDraws both, cull_back, cull_front;
};
void visible_sided_chunks(const std::vector<DrawChunk>& chunks, const glm::dmat4& modelview,
                          const glm::dmat4& projection, double near, const glm::dvec4& eye_clip, SidedDraws& out);
// Draws the three with their face culling (GL_CULL_FACE left disabled).
void draw_sided_chunks(const SidedDraws& draws);

}  // namespace ofs

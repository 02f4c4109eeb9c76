// FramebufferCollision: the image-space interpenetration test of the paper's reference [11]
// (CInDeR, Knott & Pai, GI 2003), on the GL context and the uploaded meshes of a Renderer.
// Ray-casting parity through the stencil buffer: a point of one object's edge is inside the
// other (closed) object iff the surface crossings in front of it, counted front-facing +1 and
// back-facing -1, do not sum to zero. The GPU does the counting; one occlusion-query result
// (a sample count) per direction is all that is read back.
//
// The method, per query (moving part M at translation t against static parts S):
//  0. Broad phase (CPU, exact for closed parts): only static parts whose world box overlaps M's
//     box, grown by one pixel, take part; none left -> not penetrating, no GL work at all.
//  1. An orthographic view along `view_direction` fitted to M's box (square pixels, a two-pixel
//     margin), `resolution` x `resolution` pixels, DEPTH32F_STENCIL8, no colour buffer.
//  2. Direction "M's edges in S": draw M's triangle edges as lines (glPolygonMode GL_LINE) into
//     the depth buffer; draw the closed candidate parts of S as triangles with depth test LESS
//     and no depth write, stencil INCR_WRAP on front faces and DECR_WRAP on back faces, with
//     GL_DEPTH_CLAMP so that faces in front of the near plane still count; then draw M's edges
//     again (depth LEQUAL, stencil NOTEQUAL 0) inside a GL_SAMPLES_PASSED query.
//  3. Direction "S's edges in M": the same with the roles swapped (when M is closed), run only
//     when direction 1 counted nothing (its query result is read first).
//  A non-zero sample count in either direction = penetrating. Both directions together find
//  crossing surfaces (the part of an edge past the other surface is inside it) and containment.
//
// Known limits (shown, not hidden, in benchmarks/REPORT.md):
//  - Pixel size: the pixel is (extent of M's box across the view) / resolution. A penetration
//    shallower than about a pixel (or than depth rounding along the view) is missed whenever no
//    edge pixel centre falls inside the overlap: sub-pixel penetration -> false negative.
//  - Contact reads as collision: a part resting on a surface or a zero-clearance fit (the bolt
//    in its hole) has edges lying exactly on the other surface; rasterization puts some of those
//    edge pixels one pixel into the other object, or the depth test ties. This is the paper's
//    "one-pixel overlap" of tight fits: contact -> false positive, and a tight fit cannot be
//    entered while this check is the one that decides.
//  - Large moving object: the pixel grows with M, so accuracy falls as M grows relative to the
//    features it touches (a 2048^2 image of a 2 m sofa has 1 mm pixels).
//  - One edge fragment per pixel: where edges of the same object overlap on screen only the
//    nearest is tested (the others are hidden behind it in the depth buffer).
//  - Closed meshes only: open parts of S have no inside; they are left out of the surface
//    passes (their edges still count inside a closed M). An open M is tested only one way.
//    So a penetration into an open mesh by an open mesh is never seen.
// Not safe against a lost GL context; throws ofs::Error on GL failure or bad arguments.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene.h"
#include "render/renderer.h"

namespace ofs {

class FramebufferCollision {
 public:
  // renderer: the uploaded meshes (the renderer's context must be current for every call and
  // must outlive this object). scene: the same scene the renderer was built for; its parts'
  // translations are read at each query (static parts stand at scene.parts[i].translation).
  // resolution: image side in pixels, 16 .. GL_MAX_RENDERBUFFER_SIZE; throws ofs::Error
  // naming the value otherwise. Cost: O(vertices) to compute rest bounds; the FBO is made lazily.
  FramebufferCollision(Renderer& renderer, const Scene& scene, int resolution);
  ~FramebufferCollision();
  FramebufferCollision(const FramebufferCollision&) = delete;
  FramebufferCollision& operator=(const FramebufferCollision&) = delete;

  // The direction the image is taken along (world, need not be unit; the drag passes the
  // camera's forward). Default: (-1, -1, -1) (looking down and in, like the default views).
  // Throws ofs::Error for a zero or non-finite vector.
  void set_view_direction(const glm::dvec3& direction);
  const glm::dvec3& view_direction() const { return view_dir_; }
  int resolution() const { return resolution_; }

  // Whether part `moving_part` at world translation `translation` (the pose, as Part::translation)
  // interpenetrates the union of `static_parts` (indices into the scene; `moving_part` itself
  // is skipped if listed). Inputs: indices must be < scene part count (else ofs::Error).
  // Output: true = the image test saw an edge inside the other object (see the limits above:
  // contact may read as true, sub-pixel penetration as false). Cost: 0 GL work when no static
  // box overlaps; else per direction about 3 draw calls per overlapping part, one clear of
  // resolution^2 and one occlusion-query readback (a GPU sync). On llvmpipe the fill of
  // resolution^2 pixels dominates (about 6 ms at 256^2 to 40 ms at 2048^2 on 2 cores).
  bool penetrating(std::size_t moving_part, const glm::dvec3& translation,
                   const std::vector<std::size_t>& static_parts);

  // Which path gave the answer of a penetrating() call (Stats::decided_by):
  //  BoxPreCheck: the CPU broad phase (step 0): no static part's box overlaps M's box grown by
  //               a pixel (or M has no vertices); answered false, no GL work.
  //  NoSolid:     boxes overlap but neither direction can run (no closed part among them and
  //               M open); answered false, no image pass.
  //  Image:       at least one image direction ran; the answer is its sample counts' (true or
  //               false). Only these answers depend on the GPU image.
  enum class Decision { BoxPreCheck, NoSolid, Image };

  // Diagnostics of the last query.
  struct Stats {
    std::uint64_t samples_mover_edges = 0;   // edge pixels of M found inside S
    std::uint64_t samples_static_edges = 0;  // edge pixels of S found inside M (0 if not run)
    int static_parts_drawn = 0;              // after the broad phase
    double pixel_size = 0.0;                 // world size of one pixel (0: the broad phase decided)
    Decision decided_by = Decision::BoxPreCheck;
  };
  const Stats& last() const { return last_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  glm::dvec3 view_dir_{-1.0, -1.0, -1.0};
  int resolution_ = 0;
  Stats last_;
};

}  // namespace ofs

// ViewRenderer: the viewer's shaded views, drawn into GL textures that stay on the GPU (no
// readback per frame): hidden parts left out, a section plane with the cut faces capped, one
// part in X-ray (drawn through the rest, which is semi-transparent, order-independent),
// feature edges and silhouette outlines (the selection, a drag's riders). It draws the meshes a Renderer
// uploaded, on the same context, for a scene with the same parts (the same meshes and
// transforms: only translations may differ, as for the Renderer).
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/scene.h"
#include "render/image.h"
#include "render/renderer.h"

namespace ofs {

struct ViewStyle {
  ColorOptions colors;                  // highlights, tints and hidden parts (as Renderer::color)
  std::optional<SectionPlane> section;  // cut away one half; closed parts show their cut faces
  std::optional<std::size_t> xray;      // this part opaque through the others, which are translucent
  bool edges = false;                   // feature edges (boundary, non-manifold, creases)
  std::vector<std::size_t> outline;     // silhouette outlines of these parts (the selection; a drag's riders)
  // A drag's moving parts (the part and its riders), drawn after the rest. With a non-zero
  // static_key (the viewer: one per press) the rest is drawn once into a cached image (colour
  // and depth) and reused while the key, the camera, the viewport, the hidden parts and the
  // section stay the same: a drag frame draws only the moving parts, then the edges, the
  // highlighted face and the outlines as every frame does. The image is the same as drawing
  // everything, touching parts included. Not with X-ray.
  std::vector<std::size_t> moving;
  std::uint64_t static_key = 0;
  // With a static_key whose image is not drawn yet: draw this frame in one pass (every part,
  // the same image) and leave that image to prepare_static, at a moment nothing else is drawn
  // (the viewer: a press's first frame, then its first idle frame).
  bool defer_static = false;
};

struct ViewRendererOptions {
  double crease_deg = 30.0;  // an edge whose faces' normals differ by more is a feature edge
  // Multisampling of the opaque views: -1 picks 4 on a hardware GPU and none on a software
  // rasterizer (llvmpipe), where it costs more than the rest of the frame; X-ray is drawn
  // without it.
  int samples = -1;
  // Leave out the faces a solid's other faces hide from the eye (render/draw_chunks.h
  // SidedDraws): a closed part's back faces, and in an open part those of its shells that bound
  // solids (the ToyCar's body: 35k of its 89k triangles). The same pixels, up to those where two
  // faces round to one depth; off: only a closed part's back faces, and those from wherever the
  // eye is (for comparison).
  bool solid_culling = true;
};

class ViewRenderer {
 public:
  // Finds every part's feature edges and uploads them (index buffers over the renderer's
  // vertex buffers). Needs the renderer's context current for its whole life. O(#F log #F).
  ViewRenderer(const Renderer& renderer, const Scene& scene, const ViewRendererOptions& options = {});
  ~ViewRenderer();
  ViewRenderer(const ViewRenderer&) = delete;
  ViewRenderer& operator=(const ViewRenderer&) = delete;

  // Draws the scene into target `slot`'s texture (a GL texture, RGBA8, vp-sized, row 0 at the
  // bottom as GL stores it; created or resized on need) and returns that texture. Leaves
  // framebuffer 0 bound. Throws ofs::Error on a GL error or a scene of other parts.
  unsigned draw(int slot, const Scene& scene, const Camera& camera, const Viewport& vp, const ViewStyle& style);
  // Readies `slot` for drag frames at this viewport: the first drag frame (ViewStyle::moving,
  // static_key) of a slot allocates the static image and fills memory a software rasterizer
  // keeps for later frames (some 60 ms of a ~110k-triangle grab on llvmpipe). This draws one
  // such frame with `style`'s look (part `moving` moving, outlined, one of its faces
  // highlighted); the slot's next draw replaces its image. Does nothing if the slot was readied
  // at this viewport or the part has no triangles. Throws as draw (and for a part out of range).
  void prepare_drag_frames(int slot, const Scene& scene, const Camera& camera, const Viewport& vp, ViewStyle style,
                           std::size_t moving);
  // Draws `slot`'s cached image of the parts that stay (ViewStyle::static_key) for this camera,
  // viewport and style if it is not current; whether it drew. Leaves framebuffer 0 bound.
  // Throws as draw.
  bool prepare_static(int slot, const Scene& scene, const Camera& camera, const Viewport& vp, const ViewStyle& style);
  // Copies the last image drawn into `slot` into framebuffer 0 (a window) with its top-left
  // corner at window pixel (x0, y0), rows counted from the top of a window `window_height`
  // pixels tall: a blit, no shading (a textured quad costs a software rasterizer some 4 ms at
  // 1200x760). Leaves framebuffer 0 bound. Throws ofs::Error for a slot never drawn into.
  void present(int slot, int x0, int y0, int window_height) const;
  // The last image drawn into `slot`, read back, row 0 at the top (tests; not per frame).
  ImageRGBA read(int slot) const;

  std::size_t feature_edge_count(std::size_t part) const;
  // How many times a drag's static image (ViewStyle::static_key) has been drawn, in all slots:
  // once per press and slot while the camera, the viewport, the hidden parts and the section stay.
  std::size_t static_images_drawn() const;
  int samples() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofs

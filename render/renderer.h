// Renderer: draws a Scene with OpenGL into offscreen framebuffers: the item/depth passes the
// drag technique reads back (face id + 1 per pixel, linear eye depth) and a lit colour image.
// Requires a current GL 4.5 (or 3.3+) core context (render/gl_context.h). Pixel (0,0) of
// every buffer returned is the top-left; only this room's GL code flips.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/scene.h"
#include "render/image.h"

namespace ofs {

// Item and linear-depth buffers read back to the CPU. item = global face id + 1 (0 = empty);
// depth = linear eye-space depth (distance along the view direction) of the surface kept by
// the pass; at empty pixels depth is 0 for the front pass and camera.znear for the back pass.
struct ItemDepth {
  int width = 0, height = 0;
  std::vector<std::uint32_t> item;  // width * height, row 0 = top
  std::vector<float> depth;         // width * height, row 0 = top
  std::uint32_t item_at(int x, int y) const { return item[std::size_t(y) * width + x]; }
  float depth_at(int x, int y) const { return depth[std::size_t(y) * width + x]; }
};

struct ColorOptions {
  std::optional<std::uint32_t> highlight_face;   // global face id drawn in a highlight colour
  std::optional<std::uint32_t> highlight_part;   // part drawn with an outline-like tint
  std::vector<bool> hidden;                      // per part; hidden parts are not drawn
};

class Renderer {
 public:
  // Uploads every part's mesh (world vertices at rest; translations are applied per draw).
  explicit Renderer(const Scene& scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // (a) front faces of the parts with include[i] true, at their current scene translations,
  // normal depth test (LESS), back-face culling.
  ItemDepth front(const Scene& scene, const Camera& camera, const Viewport& vp,
                  const std::vector<bool>& include);
  // (b) back faces of one part at `translation`: front-face culling, depth test GREATER,
  // depth cleared to the near plane, so each pixel keeps the farthest back face.
  ItemDepth back(const Scene& scene, std::size_t part, const glm::dvec3& translation,
                 const Camera& camera, const Viewport& vp);
  // Simple lit shading with per-part colours, on a light background.
  ImageRGBA color(const Scene& scene, const Camera& camera, const Viewport& vp,
                  const ColorOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// False-colour views of the buffers, for --buffers and debugging.
ImageRGBA item_false_color(const ItemDepth& buffers);
ImageRGBA depth_false_color(const ItemDepth& buffers);

}  // namespace ofs

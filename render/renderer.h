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
#include "geometry/raycast.h"
#include "geometry/scene.h"
#include "render/draw_chunks.h"
#include "render/image.h"

namespace ofs {

// Item and linear-depth buffers read back to the CPU. item = global face id + 1 (0 = empty);
// depth = linear eye-space depth (distance along the view direction) of the surface kept by
// the pass; at empty pixels depth is 0 for the front pass and camera.znear for the back pass.
// A buffer may cover only a rectangle of the viewport (the PixelRect overloads): (x0, y0) is
// its top-left pixel in viewport pixels, item_at/depth_at take buffer-local coordinates and
// the *_vp accessors take viewport coordinates (which must lie inside the rectangle).
struct ItemDepth {
  int width = 0, height = 0;
  int x0 = 0, y0 = 0;               // position of buffer pixel (0,0) in the viewport
  std::vector<std::uint32_t> item;  // width * height, row 0 = top
  std::vector<float> depth;         // width * height, row 0 = top
  std::uint32_t item_at(int x, int y) const { return item[std::size_t(y) * width + x]; }
  float depth_at(int x, int y) const { return depth[std::size_t(y) * width + x]; }
  bool contains_vp(int x, int y) const { return x >= x0 && y >= y0 && x < x0 + width && y < y0 + height; }
  std::uint32_t item_vp(int x, int y) const { return item_at(x - x0, y - y0); }
  float depth_vp(int x, int y) const { return depth_at(x - x0, y - y0); }
};

// A rectangle of viewport pixels, top-left origin: x in [x0, x0 + width), y in [y0, y0 + height).
struct PixelRect {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
};
// The smallest rectangle holding both (an empty one adds nothing).
PixelRect bounding_union(const PixelRect& a, const PixelRect& b);

// The section plane (geometry/raycast.h: SectionPlane) as the shaders' u_clip: (a, b, c, d) with dot((a, b, c, d), eye)
// >= 0 on the kept side, for a camera's view matrix; (0, 0, 0, 1) keeps everything.
glm::vec4 eye_clip_plane(const std::optional<SectionPlane>& section, const Camera& camera);

struct ColorOptions {
  std::optional<std::uint32_t> highlight_face;  // global face id drawn in a highlight colour
  std::optional<std::uint32_t> highlight_part;  // part drawn paler (mixed 45% toward a warm white)
  std::vector<std::uint32_t> also_highlight;    // more parts drawn paler the same way (a pair)
  std::vector<bool> hidden;                     // per part; hidden parts are not drawn
};

// Depth precision: where the context has GL 4.5 / ARB_clip_control the hardware depth test
// runs reversed-Z (near = 1, far = 0) on a float depth buffer, so ordering keeps about float
// relative precision in eye depth at any distance; otherwise the classic [-1,1] mapping is
// used (keep znear/zfar tight then; src/cli/cli_common.h's camera_for does). The depth values
// read back are always linear eye depth, whatever the mapping.
// Vertex precision: each part is uploaded as float offsets from its rest bounds' centre, and
// the model-view matrix (view * translate(centre + translation)) is formed in double, so
// float rounding is relative to the part's size and the eye distance, not to world coordinates.
// GL state: every pass binds its own FBO, program and VAO and sets viewport, depth, cull,
// scissor and clip-control state it needs; on return framebuffer 0 is bound, clip control is
// back to (LOWER_LEFT, NEGATIVE_ONE_TO_ONE) and scissor/cull/depth tests are disabled.
// Cost per pass: one draw call per drawn part plus one glReadPixels per buffer (a GPU sync);
// the PixelRect overloads clear, rasterize and read back only the rectangle.
struct RendererOptions {
  // Use reversed-Z (glClipControl) where the context has it. false forces the classic
  // mapping, as on a 3.3 context without ARB_clip_control (tests cover both paths).
  bool allow_reversed_z = true;
};

// What a back-face image's items hold: the face ids, or only the part's coverage.
enum class BackItems { Faces, Coverage };

class Renderer {
 public:
  // Uploads every part's mesh (world vertices at rest; translations are applied per draw) and
  // draws once the passes a drag draws (the whole scene's front pass, framed into 256x256, and
  // the back-face coverage pass), so that a drag's first pass pays neither the driver's shader
  // variants nor its memory for that many triangles (~0.2 us a triangle on llvmpipe). Needs a
  // current GL context (e.g. GlContext::shared_headless()) for its whole life; the renderer
  // must be destroyed while that context is still current. The scene passed to
  // every pass must have the same parts and meshes as this one (only translations may
  // differ); throws ofs::Error if the part count differs.
  explicit Renderer(const Scene& scene);
  Renderer(const Scene& scene, const RendererOptions& options);
  // Whether the hardware depth test runs reversed-Z (see above).
  bool reversed_z() const;
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // (a) front faces of the parts with include[i] true (parts past include.size() are left
  // out), at their current scene translations, normal depth test (LESS), back-face culling.
  // With `section`, the half it cuts away is left out (what the user cannot see is no surface).
  ItemDepth front(const Scene& scene, const Camera& camera, const Viewport& vp, const std::vector<bool>& include,
                  const std::optional<SectionPlane>& section = std::nullopt);
  // (b) back faces of one part at `translation`: front-face culling, depth test GREATER,
  // depth cleared to the near plane, so each pixel keeps the farthest back face.
  ItemDepth back(const Scene& scene, std::size_t part, const glm::dvec3& translation, const Camera& camera,
                 const Viewport& vp);
  // The same passes restricted to `rect` (clipped to the viewport): only those pixels are
  // cleared, rasterized and read back; the result has x0/y0 = the clipped rectangle's corner.
  // Identical pixel values to the full-viewport pass inside the rectangle. An empty (or fully
  // off-screen) rectangle gives an empty buffer without touching GL. The per-drag-step call.
  ItemDepth front(const Scene& scene, const Camera& camera, const Viewport& vp, const std::vector<bool>& include,
                  const PixelRect& rect, const std::optional<SectionPlane>& section = std::nullopt);
  // items: the face ids (BackItems::Faces), or only which pixels the part covers (Coverage:
  // item 1 there, 0 elsewhere; the depths are the same), what the drag's surface choice reads
  // and a software rasterizer draws faster.
  ItemDepth back(const Scene& scene, std::size_t part, const glm::dvec3& translation, const Camera& camera,
                 const Viewport& vp, const PixelRect& rect, BackItems items = BackItems::Faces);
  // (b) for several parts moving together (a ride-along group), parts[k] at translations[k],
  // in one pass: each pixel keeps the farthest back face of any of them. Throws ofs::Error for
  // a part out of range or sizes that differ.
  ItemDepth back(const Scene& scene, const std::vector<std::size_t>& parts, const std::vector<glm::dvec3>& translations,
                 const Camera& camera, const Viewport& vp, const PixelRect& rect, BackItems items = BackItems::Faces);
  // Conservative screen rectangle of part `part` at `translation`: the projected corners of
  // its rest bounds (cached at upload) shifted by `translation`, rounded outward, grown by
  // `margin` pixels and clipped to the viewport. If any corner is not in front of the near
  // plane the whole viewport is returned. May be empty (part off-screen). O(1).
  PixelRect screen_rect(std::size_t part, const glm::dvec3& translation, const Camera& camera, const Viewport& vp,
                        int margin = 1) const;
  // For other GL code on the same context (framebuffer collision, the viewer): the uploaded
  // mesh of part i, to draw with glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, 0)
  // after binding `vao` (attribute 0 = vec3 position relative to `centre`, in world axes).
  struct PartMesh {
    unsigned vao = 0;        // GLuint
    int index_count = 0;     // 3 * triangle count
    glm::dvec3 centre{0.0};  // world rest-pose position that vertex (0,0,0) stands for
    std::uint32_t first_face = 0;
    unsigned vbo = 0;  // GLuint: the positions (for another VAO over them)
    // GLuint: the same triangles in spatial order (geometry/mesh_order.h), each with its corners
    // in the file's order, for draws that read no face id (gl_PrimitiveID is not the file's
    // triangle index there): a software rasterizer bins and rasterizes them faster.
    unsigned spatial_vao = 0;
    // The spatial order in runs, with their boxes and normal cones (render/draw_chunks.h), in
    // the uploaded coordinates: for draws of spatial_vao that skip runs no pixel comes from.
    const std::vector<DrawChunk>* chunks = nullptr;
  };
  PartMesh part_mesh(std::size_t part) const;
  // Equal positions are uploaded once: entry i is the uploaded vertex (in `vbo`) that mesh
  // vertex i became, for index buffers of one's own over the same vertices.
  const std::vector<std::uint32_t>& uploaded_vertices(std::size_t part) const;
  // Float model-view matrix for part i at `translation` (view * translate(centre + t), formed
  // in double), and the projection this renderer uses (reversed-Z [0,1] clip depth when
  // reversed_z(), so callers must set glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE) then).
  glm::mat4 modelview(const Camera& camera, std::size_t part, const glm::dvec3& translation) const;
  glm::mat4 projection(const Camera& camera, const Viewport& vp) const;

  // Simple lit shading with per-part colours (part_color), on a light-grey background,
  // 4x multisampled where available, both faces drawn (open meshes stay visible).
  ImageRGBA color(const Scene& scene, const Camera& camera, const Viewport& vp, const ColorOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The colour of part i in colour renders (a fixed palette of 10 distinct hues, repeating).
glm::vec3 part_color(std::size_t part_index);

// False-colour views of the buffers, for --buffers and debugging. Item: empty pixels black,
// each face id a hashed bright colour (neighbouring ids differ visibly). Depth: empty
// (item 0) pixels black, others a grey ramp from white (nearest) to dark grey (farthest),
// normalized over the non-empty pixels. O(pixels).
ImageRGBA item_false_color(const ItemDepth& buffers);
ImageRGBA depth_false_color(const ItemDepth& buffers);

}  // namespace ofs

// Renderer: per-part VAOs, the item/linear-depth FBO (R32UI + R32F + DEPTH32F), the
// multisampled colour FBO, and the readbacks (flipped so that row 0 is the top).
#include "render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "geometry/error.h"
#include "geometry/mesh_order.h"
#include "geometry/mesh_topology.h"
#include "render/gl_buffers.h"
#include "render/gl_program.h"
#include "render/shaders.h"

namespace ofs {

namespace {

GLuint link(const char* vs, const char* fs) { return link_program(vs, fs, "renderer"); }

void check_fbo(const char* what) {
  GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (st != GL_FRAMEBUFFER_COMPLETE)
    throw Error(std::string("renderer: ") + what + " framebuffer incomplete (status " + std::to_string(st) + ")");
}

// Flips rows in place so that row 0 is the top.
template <class T>
void flip_rows(std::vector<T>& data, int width, int height, int channels) {
  std::size_t row = std::size_t(width) * channels;
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(data.begin() + y * row, data.begin() + (y + 1) * row, data.begin() + (height - 1 - y) * row);
}

// Clips `r` to the viewport.
PixelRect clip(const PixelRect& r, const Viewport& vp) {
  int x0 = std::max(r.x0, 0), y0 = std::max(r.y0, 0);
  int x1 = std::min(r.x0 + r.width, vp.width), y1 = std::min(r.y0 + r.height, vp.height);
  return PixelRect{x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0)};
}

const std::array<glm::vec3, 10> kPalette = {{
    {0.27f, 0.48f, 0.78f},  // blue
    {0.94f, 0.55f, 0.20f},  // orange
    {0.33f, 0.66f, 0.36f},  // green
    {0.85f, 0.29f, 0.29f},  // red
    {0.60f, 0.45f, 0.75f},  // purple
    {0.62f, 0.43f, 0.33f},  // brown
    {0.90f, 0.52f, 0.74f},  // pink
    {0.22f, 0.62f, 0.66f},  // teal
    {0.55f, 0.60f, 0.25f},  // olive
    {0.45f, 0.47f, 0.55f},  // slate
}};

}  // namespace

glm::vec3 part_color(std::size_t part_index) { return kPalette[part_index % kPalette.size()]; }

struct Renderer::Impl {
  struct PartGpu {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLuint spatial_vao = 0, spatial_ibo = 0;  // the triangles in spatial order (PartMesh::spatial_vao)
    GLsizei index_count = 0;
    glm::dvec3 centre{0.0};  // of the rest-pose world bounds; vertices are stored relative to it
    Bounds rest_bounds;      // world bounds at rest (translation not applied)
    std::uint32_t first_face = 0;
    std::vector<std::uint32_t> uploaded;  // mesh vertex -> uploaded (welded) vertex
    std::vector<DrawChunk> chunks;        // of the spatial order (PartMesh::chunks)
  };
  std::vector<PartGpu> parts;
  ChunkDraws chunk_draws;  // scratch of the coverage pass
  GLuint item_program = 0, color_program = 0, coverage_program = 0;
  GLint item_mv = -1, item_proj = -1, item_first = -1, item_clip = -1, color_clip = -1;
  GLint coverage_mv = -1, coverage_proj = -1, coverage_clip = -1;
  GLint color_mv = -1, color_proj = -1, color_first = -1, color_highlight = -1, color_rgb = -1, color_tint = -1,
        color_key = -1;
  bool reversed_z = false;  // glClipControl available: near -> 1, far -> 0

  // Item/depth FBO.
  GLuint item_fbo = 0, item_tex = 0, depth_tex = 0, item_zbuf = 0;
  int item_w = 0, item_h = 0;
  // Colour: multisampled FBO + resolve FBO.
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0, resolve_fbo = 0, resolve_color = 0;
  int color_w = 0, color_h = 0, samples = 0;

  void ensure_item_fbo(int w, int h);
  void ensure_color_fbo(int w, int h);
  glm::mat4 projection(const Camera& cam, const Viewport& vp) const;
  glm::mat4 modelview(const Camera& cam, std::size_t part, const glm::dvec3& translation) const;
  void begin_depth_state();
  void end_state();
  ItemDepth read_item_depth(const PixelRect& r, const Viewport& vp);
  void warm_up(const Scene& scene);
  ItemDepth item_pass(const Scene& scene, const Camera& camera, const Viewport& vp, const PixelRect& rect,
                      bool back_faces, std::size_t back_part, const glm::dvec3& back_translation,
                      const std::vector<bool>* include,
                      const std::vector<std::pair<std::size_t, glm::dvec3>>* back_group = nullptr,
                      const std::optional<SectionPlane>& section = std::nullopt, BackItems items = BackItems::Faces);
};

static void validate_viewport(const Viewport& vp) {
  static const GLint max_size = [] {
    GLint r = 0, t = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &r);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &t);
    return std::min(r, t);
  }();
  if (vp.width < 1 || vp.height < 1 || vp.width > max_size || vp.height > max_size)
    throw Error("renderer: viewport " + std::to_string(vp.width) + "x" + std::to_string(vp.height) + " is outside 1.." +
                std::to_string(max_size) + " pixels");
}

Renderer::Renderer(const Scene& scene) : Renderer(scene, RendererOptions{}) {}

bool Renderer::reversed_z() const { return impl_->reversed_z; }

Renderer::Renderer(const Scene& scene, const RendererOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.reversed_z =
      options.allow_reversed_z && (epoxy_gl_version() >= 45 || epoxy_has_gl_extension("GL_ARB_clip_control"));
  m.item_program = link(shaders::kVertex, shaders::kItemFragment);
  m.item_mv = glGetUniformLocation(m.item_program, "u_modelview");
  m.item_proj = glGetUniformLocation(m.item_program, "u_projection");
  m.item_first = glGetUniformLocation(m.item_program, "u_first_face");
  m.item_clip = glGetUniformLocation(m.item_program, "u_clip");
  m.coverage_program = link(shaders::kVertex, shaders::kCoverageFragment);
  m.coverage_mv = glGetUniformLocation(m.coverage_program, "u_modelview");
  m.coverage_proj = glGetUniformLocation(m.coverage_program, "u_projection");
  m.coverage_clip = glGetUniformLocation(m.coverage_program, "u_clip");
  m.color_program = link(shaders::kVertex, shaders::kColorFragment);
  m.color_mv = glGetUniformLocation(m.color_program, "u_modelview");
  m.color_proj = glGetUniformLocation(m.color_program, "u_projection");
  m.color_first = glGetUniformLocation(m.color_program, "u_first_face");
  m.color_clip = glGetUniformLocation(m.color_program, "u_clip");
  m.color_highlight = glGetUniformLocation(m.color_program, "u_highlight_face");
  m.color_rgb = glGetUniformLocation(m.color_program, "u_color");
  m.color_tint = glGetUniformLocation(m.color_program, "u_tint");
  m.color_key = glGetUniformLocation(m.color_program, "u_key");

  m.parts.resize(scene.parts.size());
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const Part& p = scene.parts[i];
    Impl::PartGpu& g = m.parts[i];
    g.first_face = p.first_face;
    std::vector<glm::dvec3> world = p.world_vertices_at_rest();
    for (const auto& v : world) g.rest_bounds.add(v);
    g.centre = g.rest_bounds.empty ? glm::dvec3(0.0) : g.rest_bounds.center();
    for (const auto& t : p.mesh.triangles)
      if (t.x >= world.size() || t.y >= world.size() || t.z >= world.size())
        throw Error("renderer: part '" + p.name + "' has a triangle index out of range");
    // Vertices of equal position are uploaded once (exporters split them per normal; the
    // shaders need positions only), so the GPU shades each corner once: the draw's cost on a
    // software rasterizer is mostly per vertex. Triangle order, hence gl_PrimitiveID, is kept.
    g.uploaded = weld_positions(world);
    const std::uint32_t distinct = world.empty() ? 0 : *std::max_element(g.uploaded.begin(), g.uploaded.end()) + 1;
    std::vector<glm::uvec3> tris(p.mesh.triangles.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const glm::uvec3& o = p.mesh.triangles[t];
      tris[t] = {g.uploaded[o.x], g.uploaded[o.y], g.uploaded[o.z]};
    }
    // The shells that bound solids (geometry/mesh_topology.h): a view may leave out the faces
    // their other faces hide (render/draw_chunks.h DrawSolid). Oriented as drawn (world).
    MeshInfo info_scratch;
    const MeshInfo& info = mesh_info_of(p, info_scratch);
    const std::vector<int> sides = shell_solid_sides(Mesh{world, p.mesh.triangles}, info);
    auto side_of = [&](std::uint32_t t) {
      const std::uint32_t sh = t < info.shell.size() ? info.shell[t] : MeshInfo::kNoShell;
      return sh < sides.size() ? sides[sh] : 0;
    };
    // Numbered in the order the spatial draw (below) first uses them (geometry/mesh_order.h),
    // which takes the solids' faces first, those of solids turned inside out last (so that few
    // runs mix them), each in spatial order.
    std::vector<std::uint32_t> order;
    {
      std::vector<std::uint32_t> by_side[3];  // +1, 0, -1
      for (std::uint32_t t : triangle_spatial_order(world, p.mesh.triangles)) by_side[1 - side_of(t)].push_back(t);
      order.reserve(p.mesh.triangles.size());
      for (const auto& b : by_side) order.insert(order.end(), b.begin(), b.end());
    }
    const std::vector<std::uint32_t> renumber = vertices_by_first_use(tris, order, distinct);
    for (std::uint32_t& u : g.uploaded) u = renumber[u];
    for (glm::uvec3& t : tris) t = {renumber[t.x], renumber[t.y], renumber[t.z]};
    std::vector<glm::vec3> positions(distinct);
    for (std::size_t k = 0; k < world.size(); ++k) positions[g.uploaded[k]] = glm::vec3(world[k] - g.centre);
    g.index_count = GLsizei(p.mesh.triangles.size() * 3);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "vec3 must be tightly packed");
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(positions.size() * sizeof(glm::vec3)), positions.data(), GL_STATIC_DRAW);
    static_assert(sizeof(glm::uvec3) == 3 * sizeof(GLuint), "uvec3 must be tightly packed");
    g.vao = indexed_vertex_array(g.vbo, g.ibo, tris.data(), tris.size() * sizeof(glm::uvec3));
    // The same triangles in spatial order, for the passes that read no face id.
    std::vector<glm::uvec3> spatial(tris.size());
    for (std::size_t t = 0; t < spatial.size(); ++t) spatial[t] = tris[order[t]];
    g.spatial_vao = indexed_vertex_array(g.vbo, g.spatial_ibo, spatial.data(), spatial.size() * sizeof(glm::uvec3));
    // Each solid's box in the uploaded coordinates, and the solid of each triangle drawn.
    std::vector<DrawSolid> solids(sides.size(), DrawSolid{glm::dvec3(HUGE_VAL), glm::dvec3(-HUGE_VAL), FaceCull::None});
    for (std::size_t sh = 0; sh < sides.size(); ++sh)
      solids[sh].hidden = sides[sh] > 0 ? FaceCull::Back : sides[sh] < 0 ? FaceCull::Front : FaceCull::None;
    std::vector<std::uint32_t> solid_of(spatial.size(), kNoSolid);
    for (std::size_t t = 0; t < spatial.size(); ++t) {
      if (side_of(order[t]) == 0) continue;
      const std::uint32_t sh = info.shell[order[t]];
      solid_of[t] = sh;
      for (int k = 0; k < 3; ++k) {
        solids[sh].lo = glm::min(solids[sh].lo, glm::dvec3(positions[spatial[t][k]]));
        solids[sh].hi = glm::max(solids[sh].hi, glm::dvec3(positions[spatial[t][k]]));
      }
    }
    g.chunks = make_draw_chunks(positions, spatial, 256, solid_of, solids);
  }
  if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error while uploading the scene");
  m.warm_up(scene);
}

// A software rasterizer (llvmpipe) compiles a draw's shaders for its state on first use, some
// 30 ms, and its first draw of many triangles pays for the memory it bins them in (the vertex
// and setup data of every triangle in view, kept for later draws). So that the scene's load pays
// both and not the first press, the passes a drag draws are drawn once here: the whole scene's
// front pass, framed into 256x256 (1M triangles: 210 ms here, and the press's front pass then
// takes 125 ms instead of 225), and the back-face coverage pass in a sub-rectangle, with the
// smallest part into a 2x2 image. A GPU driver's first use of a large buffer is primed so too.
void Renderer::Impl::warm_up(const Scene& scene) {
  std::size_t smallest = parts.size();
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[i].index_count > 0 && (smallest == parts.size() || parts[i].index_count < parts[smallest].index_count))
      smallest = i;
  if (smallest == parts.size()) return;
  const Bounds all = scene.bounds();
  const Viewport whole{256, 256};
  const Camera framed = auto_camera(all.center(), std::max(all.radius(), 1e-6), whole);
  const std::vector<bool> every(parts.size(), true);
  item_pass(scene, framed, whole, PixelRect{0, 0, whole.width, whole.height}, false, 0, glm::dvec3(0.0), &every);
  const Viewport vp{2, 2};
  const Bounds& b = parts[smallest].rest_bounds;
  const Camera cam = auto_camera(b.center() + scene.parts[smallest].translation, std::max(b.radius(), 1e-6), vp);
  item_pass(scene, cam, vp, PixelRect{0, 0, 1, 1}, true, smallest, scene.parts[smallest].translation, nullptr, nullptr,
            std::nullopt, BackItems::Coverage);
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  for (auto& g : m.parts) {
    const GLuint vaos[2] = {g.vao, g.spatial_vao}, bufs[3] = {g.vbo, g.ibo, g.spatial_ibo};
    glDeleteVertexArrays(2, vaos);
    glDeleteBuffers(3, bufs);
  }
  glDeleteProgram(m.item_program);
  glDeleteProgram(m.coverage_program);
  glDeleteProgram(m.color_program);
  glDeleteFramebuffers(1, &m.item_fbo);
  glDeleteTextures(1, &m.item_tex);
  glDeleteTextures(1, &m.depth_tex);
  glDeleteRenderbuffers(1, &m.item_zbuf);
  glDeleteFramebuffers(1, &m.ms_fbo);
  glDeleteRenderbuffers(1, &m.ms_color);
  glDeleteRenderbuffers(1, &m.ms_depth);
  glDeleteFramebuffers(1, &m.resolve_fbo);
  glDeleteRenderbuffers(1, &m.resolve_color);
}

void Renderer::Impl::ensure_item_fbo(int w, int h) {
  if (item_fbo && item_w == w && item_h == h) return;
  if (!item_fbo) {
    glGenFramebuffers(1, &item_fbo);
    glGenTextures(1, &item_tex);
    glGenTextures(1, &depth_tex);
    glGenRenderbuffers(1, &item_zbuf);
  }
  item_w = w, item_h = h;
  glBindTexture(GL_TEXTURE_2D, item_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32UI, w, h, 0, GL_RED_INTEGER, GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, depth_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, w, h, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  glBindRenderbuffer(GL_RENDERBUFFER, item_zbuf);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, item_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, item_tex, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, depth_tex, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, item_zbuf);
  const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, bufs);
  check_fbo("item/depth");
}

void Renderer::Impl::ensure_color_fbo(int w, int h) {
  if (ms_fbo && color_w == w && color_h == h) return;
  if (!ms_fbo) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::min(4, int(max_samples));
    glGenFramebuffers(1, &ms_fbo);
    glGenRenderbuffers(1, &ms_color);
    glGenRenderbuffers(1, &ms_depth);
    glGenFramebuffers(1, &resolve_fbo);
    glGenRenderbuffers(1, &resolve_color);
  }
  color_w = w, color_h = h;
  glBindRenderbuffer(GL_RENDERBUFFER, ms_color);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, ms_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms_depth);
  check_fbo("colour (multisampled)");
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
  check_fbo("colour (resolve)");
}

glm::mat4 Renderer::Impl::projection(const Camera& cam, const Viewport& vp) const {
  double fovy = glm::radians(cam.fov_deg), aspect = double(vp.width) / double(vp.height);
  if (!(cam.znear > 0.0) || !(cam.zfar > cam.znear))
    throw Error("renderer: camera needs 0 < znear < zfar (got " + std::to_string(cam.znear) + ", " +
                std::to_string(cam.zfar) + ")");
  // Reversed-Z: glm's [0,1] perspective with near and far swapped maps eye depth znear to 1
  // and zfar to 0; x, y and w are those of the usual projection.
  glm::dmat4 p = reversed_z ? glm::perspectiveRH_ZO(fovy, aspect, cam.zfar, cam.znear)
                            : glm::perspectiveRH_NO(fovy, aspect, cam.znear, cam.zfar);
  return glm::mat4(p);
}

glm::mat4 Renderer::Impl::modelview(const Camera& cam, std::size_t part, const glm::dvec3& translation) const {
  glm::dmat4 mv = glm::translate(cam.view(), parts[part].centre + translation);
  return glm::mat4(mv);
}

// Depth "closer" test and clear values for the current depth mapping.
static GLenum closer_func(bool reversed) { return reversed ? GL_GREATER : GL_LESS; }
static GLenum farther_func(bool reversed) { return reversed ? GL_LESS : GL_GREATER; }
static float far_value(bool reversed) { return reversed ? 0.0f : 1.0f; }
static float near_value(bool reversed) { return reversed ? 1.0f : 0.0f; }

void Renderer::Impl::begin_depth_state() {
  if (reversed_z) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glFrontFace(GL_CCW);
  glDisable(GL_BLEND);
}

void Renderer::Impl::end_state() {
  if (reversed_z) glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glDisable(GL_CLIP_DISTANCE0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

ItemDepth Renderer::Impl::read_item_depth(const PixelRect& r, const Viewport& vp) {
  ItemDepth out;
  out.width = r.width, out.height = r.height, out.x0 = r.x0, out.y0 = r.y0;
  out.item.resize(std::size_t(r.width) * r.height);
  out.depth.resize(out.item.size());
  int gl_y = vp.height - (r.y0 + r.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(r.x0, gl_y, r.width, r.height, GL_RED_INTEGER, GL_UNSIGNED_INT, out.item.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(r.x0, gl_y, r.width, r.height, GL_RED, GL_FLOAT, out.depth.data());
  flip_rows(out.item, r.width, r.height, 1);
  flip_rows(out.depth, r.width, r.height, 1);
  return out;
}

ItemDepth Renderer::Impl::item_pass(const Scene& scene, const Camera& camera, const Viewport& vp,
                                    const PixelRect& rect_in, bool back_faces, std::size_t back_part,
                                    const glm::dvec3& back_translation, const std::vector<bool>* include,
                                    const std::vector<std::pair<std::size_t, glm::dvec3>>* back_group,
                                    const std::optional<SectionPlane>& section, BackItems items) {
  if (scene.parts.size() != parts.size())
    throw Error("renderer: the scene has " + std::to_string(scene.parts.size()) +
                " parts but the renderer was built for " + std::to_string(parts.size()));
  validate_viewport(vp);
  PixelRect r = clip(rect_in, vp);
  if (r.empty()) {
    ItemDepth e;
    e.x0 = r.x0, e.y0 = r.y0;
    return e;
  }
  glm::mat4 proj = projection(camera, vp);
  ensure_item_fbo(vp.width, vp.height);
  glBindFramebuffer(GL_FRAMEBUFFER, item_fbo);
  glViewport(0, 0, vp.width, vp.height);
  bool full = r.x0 == 0 && r.y0 == 0 && r.width == vp.width && r.height == vp.height;
  if (full) {
    glDisable(GL_SCISSOR_TEST);
  } else {
    glEnable(GL_SCISSOR_TEST);
    glScissor(r.x0, vp.height - (r.y0 + r.height), r.width, r.height);
  }
  begin_depth_state();
  const GLuint zero_item[4] = {0, 0, 0, 0};
  const GLfloat empty_depth[4] = {back_faces ? float(camera.znear) : 0.0f, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, zero_item);
  glClearBufferfv(GL_COLOR, 1, empty_depth);
  const GLfloat clear_z = back_faces ? near_value(reversed_z) : far_value(reversed_z);
  glClearBufferfv(GL_DEPTH, 0, &clear_z);
  glDepthFunc(back_faces ? farther_func(reversed_z) : closer_func(reversed_z));
  glEnable(GL_CULL_FACE);
  glCullFace(back_faces ? GL_FRONT : GL_BACK);
  const bool coverage = back_faces && items == BackItems::Coverage;
  const GLint u_mv = coverage ? coverage_mv : item_mv;
  glUseProgram(coverage ? coverage_program : item_program);
  glUniformMatrix4fv(coverage ? coverage_proj : item_proj, 1, GL_FALSE, glm::value_ptr(proj));
  glUniform4fv(coverage ? coverage_clip : item_clip, 1, glm::value_ptr(eye_clip_plane(section, camera)));
  if (section) glEnable(GL_CLIP_DISTANCE0);
  auto draw = [&](std::size_t i, const glm::dvec3& t) {
    const PartGpu& g = parts[i];
    if (g.index_count == 0) return;
    glm::mat4 mv = modelview(camera, i, t);
    glUniformMatrix4fv(u_mv, 1, GL_FALSE, glm::value_ptr(mv));
    if (!coverage) glUniform1ui(item_first, g.first_face);
    // Coverage reads no face id: the spatial order (the farthest depth and the coverage do not
    // depend on the order), without the runs of it that are culled front faces only, off-screen
    // or cut away (render/draw_chunks.h: the same pixels).
    if (coverage) {
      glBindVertexArray(g.spatial_vao);
      visible_chunks(g.chunks, glm::dmat4(mv), glm::dmat4(proj), glm::dvec4(eye_clip_plane(section, camera)),
                     FaceCull::Front, chunk_draws);
      draw_chunks(chunk_draws);
      return;
    }
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  };
  if (back_faces && back_group) {
    for (const auto& [i, t] : *back_group) draw(i, t);
  } else if (back_faces) {
    draw(back_part, back_translation);
  } else {
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (i < include->size() && (*include)[i]) draw(i, scene.parts[i].translation);
  }
  ItemDepth out = read_item_depth(r, vp);
  end_state();
  return out;
}

ItemDepth Renderer::front(const Scene& scene, const Camera& camera, const Viewport& vp,
                          const std::vector<bool>& include, const std::optional<SectionPlane>& section) {
  return front(scene, camera, vp, include, PixelRect{0, 0, vp.width, vp.height}, section);
}

ItemDepth Renderer::front(const Scene& scene, const Camera& camera, const Viewport& vp,
                          const std::vector<bool>& include, const PixelRect& rect,
                          const std::optional<SectionPlane>& section) {
  return impl_->item_pass(scene, camera, vp, rect, false, 0, glm::dvec3(0.0), &include, nullptr, section);
}

glm::vec4 eye_clip_plane(const std::optional<SectionPlane>& section, const Camera& camera) {
  if (!section) return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  // Kept where offset - dot(n, x) >= 0, x = inverse(view) * eye.
  const glm::dvec4 world(-section->normal, section->offset);
  return glm::vec4(glm::transpose(glm::inverse(camera.view())) * world);
}

ItemDepth Renderer::back(const Scene& scene, std::size_t part, const glm::dvec3& translation, const Camera& camera,
                         const Viewport& vp) {
  return back(scene, part, translation, camera, vp, PixelRect{0, 0, vp.width, vp.height});
}

ItemDepth Renderer::back(const Scene& scene, std::size_t part, const glm::dvec3& translation, const Camera& camera,
                         const Viewport& vp, const PixelRect& rect, BackItems items) {
  if (part >= impl_->parts.size())
    throw Error("renderer: part index " + std::to_string(part) + " is out of range (scene has " +
                std::to_string(impl_->parts.size()) + " parts)");
  return impl_->item_pass(scene, camera, vp, rect, true, part, translation, nullptr, nullptr, std::nullopt, items);
}

ItemDepth Renderer::back(const Scene& scene, const std::vector<std::size_t>& parts,
                         const std::vector<glm::dvec3>& translations, const Camera& camera, const Viewport& vp,
                         const PixelRect& rect, BackItems items) {
  if (parts.size() != translations.size())
    throw Error("renderer: " + std::to_string(parts.size()) + " parts but " + std::to_string(translations.size()) +
                " translations");
  std::vector<std::pair<std::size_t, glm::dvec3>> group;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (parts[k] >= impl_->parts.size())
      throw Error("renderer: part index " + std::to_string(parts[k]) + " is out of range (scene has " +
                  std::to_string(impl_->parts.size()) + " parts)");
    group.emplace_back(parts[k], translations[k]);
  }
  return impl_->item_pass(scene, camera, vp, rect, true, 0, glm::dvec3(0.0), nullptr, &group, std::nullopt, items);
}

PixelRect bounding_union(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x0, b.x0), y0 = std::min(a.y0, b.y0);
  const int x1 = std::max(a.x0 + a.width, b.x0 + b.width), y1 = std::max(a.y0 + a.height, b.y0 + b.height);
  return PixelRect{x0, y0, x1 - x0, y1 - y0};
}

const std::vector<std::uint32_t>& Renderer::uploaded_vertices(std::size_t part) const {
  if (part >= impl_->parts.size()) throw Error("renderer: part index " + std::to_string(part) + " is out of range");
  return impl_->parts[part].uploaded;
}

Renderer::PartMesh Renderer::part_mesh(std::size_t part) const {
  if (part >= impl_->parts.size()) throw Error("renderer: part index " + std::to_string(part) + " is out of range");
  const Impl::PartGpu& g = impl_->parts[part];
  return PartMesh{g.vao, int(g.index_count), g.centre, g.first_face, g.vbo, g.spatial_vao, &g.chunks};
}

glm::mat4 Renderer::modelview(const Camera& camera, std::size_t part, const glm::dvec3& translation) const {
  if (part >= impl_->parts.size()) throw Error("renderer: part index " + std::to_string(part) + " is out of range");
  return impl_->modelview(camera, part, translation);
}

glm::mat4 Renderer::projection(const Camera& camera, const Viewport& vp) const { return impl_->projection(camera, vp); }

PixelRect Renderer::screen_rect(std::size_t part, const glm::dvec3& translation, const Camera& camera,
                                const Viewport& vp, int margin) const {
  PixelRect all{0, 0, vp.width, vp.height};
  if (part >= impl_->parts.size()) throw Error("renderer: part index " + std::to_string(part) + " is out of range");
  const Bounds& b = impl_->parts[part].rest_bounds;
  if (b.empty) return PixelRect{0, 0, 0, 0};
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 p{c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y, c & 4 ? b.max.z : b.min.z};
    p += translation;
    if (!(camera.eye_depth(p) > camera.znear)) return all;
    glm::dvec3 s = camera.project(vp, p);
    x0 = std::min(x0, s.x), y0 = std::min(y0, s.y), x1 = std::max(x1, s.x), y1 = std::max(y1, s.y);
  }
  // Clamp before converting to int (a corner just in front of the near plane projects far out).
  auto clampd = [](double v) { return std::min(std::max(v, -1e8), 1e8); };
  int ix0 = int(std::floor(clampd(x0))) - margin, iy0 = int(std::floor(clampd(y0))) - margin;
  int ix1 = int(std::ceil(clampd(x1))) + margin, iy1 = int(std::ceil(clampd(y1))) + margin;
  return clip(PixelRect{ix0, iy0, ix1 - ix0, iy1 - iy0}, vp);
}

ImageRGBA Renderer::color(const Scene& scene, const Camera& camera, const Viewport& vp, const ColorOptions& options) {
  Impl& m = *impl_;
  if (scene.parts.size() != m.parts.size())
    throw Error("renderer: the scene has " + std::to_string(scene.parts.size()) +
                " parts but the renderer was built for " + std::to_string(m.parts.size()));
  validate_viewport(vp);
  glm::mat4 proj = m.projection(camera, vp);
  m.ensure_color_fbo(vp.width, vp.height);
  glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
  glViewport(0, 0, vp.width, vp.height);
  glDisable(GL_SCISSOR_TEST);
  m.begin_depth_state();
  const GLfloat bg[4] = {0.92f, 0.92f, 0.93f, 1.0f};
  glClearBufferfv(GL_COLOR, 0, bg);
  const GLfloat clear_z = far_value(m.reversed_z);
  glClearBufferfv(GL_DEPTH, 0, &clear_z);
  glDepthFunc(closer_func(m.reversed_z));
  glDisable(GL_CULL_FACE);
  glUseProgram(m.color_program);
  glUniformMatrix4fv(m.color_proj, 1, GL_FALSE, glm::value_ptr(proj));
  glUniform4fv(m.color_clip, 1, glm::value_ptr(eye_clip_plane(std::nullopt, camera)));
  glUniform1ui(m.color_highlight, options.highlight_face ? *options.highlight_face + 1u : 0u);
  // Key light fixed in the world (+Y up): from above, a little to +X and +Z.
  glm::dvec3 key_eye = glm::dmat3(camera.view()) * glm::normalize(glm::dvec3(0.2, 1.0, 0.35));
  glUniform3f(m.color_key, float(key_eye.x), float(key_eye.y), float(key_eye.z));
  for (std::size_t i = 0; i < m.parts.size(); ++i) {
    if (i < options.hidden.size() && options.hidden[i]) continue;
    const Impl::PartGpu& g = m.parts[i];
    if (g.index_count == 0) continue;
    glm::mat4 mv = m.modelview(camera, i, scene.parts[i].translation);
    glUniformMatrix4fv(m.color_mv, 1, GL_FALSE, glm::value_ptr(mv));
    glUniform1ui(m.color_first, g.first_face);
    glm::vec3 c = part_color(i);
    glUniform3f(m.color_rgb, c.x, c.y, c.z);
    const bool tinted =
        (options.highlight_part && *options.highlight_part == i) ||
        std::find(options.also_highlight.begin(), options.also_highlight.end(), i) != options.also_highlight.end();
    glUniform1f(m.color_tint, tinted ? 0.45f : 0.0f);
    glBindVertexArray(g.vao);
    glDrawElements(GL_TRIANGLES, g.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, vp.width, vp.height, 0, 0, vp.width, vp.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, m.resolve_fbo);
  ImageRGBA img(vp.width, vp.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, vp.width, vp.height, GL_RGBA, GL_UNSIGNED_BYTE, img.pixels.data());
  flip_rows(img.pixels, vp.width, vp.height, 4);
  m.end_state();
  if (glGetError() != GL_NO_ERROR) throw Error("renderer: OpenGL error in the colour pass");
  return img;
}

// ---- false colour ----

ImageRGBA item_false_color(const ItemDepth& b) {
  ImageRGBA img(b.width, b.height);
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      std::uint32_t id = b.item_at(x, y);
      std::uint8_t* p = img.at(x, y);
      p[3] = 255;
      if (id == 0) continue;
      std::uint32_t h = id * 2654435761u;  // Knuth's multiplicative hash
      h ^= h >> 15;
      p[0] = std::uint8_t(64 + (h & 0xBF));
      p[1] = std::uint8_t(64 + ((h >> 8) & 0xBF));
      p[2] = std::uint8_t(64 + ((h >> 16) & 0xBF));
    }
  return img;
}

ImageRGBA depth_false_color(const ItemDepth& b) {
  ImageRGBA img(b.width, b.height);
  float lo = 0, hi = 0;
  bool any = false;
  for (std::size_t i = 0; i < b.item.size(); ++i)
    if (b.item[i]) {
      float d = b.depth[i];
      if (!any) lo = hi = d, any = true;
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
  float span = hi > lo ? hi - lo : 1.0f;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[3] = 255;
      if (!b.item_at(x, y)) continue;
      float t = (b.depth_at(x, y) - lo) / span;  // 0 nearest, 1 farthest
      auto v = std::uint8_t(std::lround(255.0f - t * 200.0f));
      p[0] = p[1] = p[2] = v;
    }
  return img;
}

}  // namespace ofs

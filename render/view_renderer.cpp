// ViewRenderer: per-slot targets (colour texture, depth, the X-ray's OIT layers, a multisampled
// twin), the shaded, translucent, line and composite passes.
#include "render/view_renderer.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include "geometry/error.h"
#include "geometry/mesh_edges.h"
#include "geometry/mesh_order.h"
#include "render/gl_buffers.h"
#include "render/gl_program.h"
#include "render/shaders.h"
#include "render/view_shaders.h"

namespace ofs {

namespace {

constexpr float kBackground[4] = {0.92f, 0.92f, 0.93f, 1.0f};
constexpr float kXrayAlpha = 0.22f;      // opacity of each translucent layer in X-ray
constexpr float kLineTowardEye = 4e-4f;  // fraction of the eye distance a line is moved forward
constexpr float kEdgeRgba[4] = {0.08f, 0.08f, 0.10f, 0.85f};
constexpr float kOutlineRgba[4] = {1.0f, 0.55f, 0.05f, 1.0f};
constexpr float kOutlineHalfPx = 1.5f;  // the outline is 3 pixels wide

// One corner of an outline quad (kOutlineVertex): its end of the edge, the other end, its side.
struct OutlineCorner {
  float pos[3], other[3], side;
};

bool software_rasterizer() {
  const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string s = r ? r : "";
  return s.find("llvmpipe") != std::string::npos || s.find("softpipe") != std::string::npos ||
         s.find("SwiftShader") != std::string::npos;
}

// The uniforms of every view program, looked up by name (-1 where a program has none: setting
// it is then a no-op).
struct Uniforms {
  GLint mv = -1, proj = -1, clip = -1, first = -1, highlight = -1, color = -1, tint = -1, key = -1, caps = -1,
        alpha = -1, toward = -1, rgba = -1, viewport = -1, half = -1;
  void find(GLuint p) {
    const std::pair<GLint*, const char*> names[] = {{&mv, "u_modelview"},
                                                    {&proj, "u_projection"},
                                                    {&clip, "u_clip"},
                                                    {&first, "u_first_face"},
                                                    {&highlight, "u_highlight_face"},
                                                    {&color, "u_color"},
                                                    {&tint, "u_tint"},
                                                    {&key, "u_key"},
                                                    {&caps, "u_caps"},
                                                    {&alpha, "u_alpha"},
                                                    {&toward, "u_toward_eye"},
                                                    {&rgba, "u_rgba"},
                                                    {&viewport, "u_viewport"},
                                                    {&half, "u_half_px"}};
    for (const auto& [loc, name] : names) *loc = glGetUniformLocation(p, name);
  }
  // A line program (the feature edges, the outline's quads): uses p and sets what is the same
  // for every part of a frame.
  void begin_lines(GLuint p, const glm::mat4& projection, const glm::vec4& clip_plane, const float* line_rgba,
                   const Viewport& vp) const {
    glUseProgram(p);
    glUniformMatrix4fv(proj, 1, GL_FALSE, glm::value_ptr(projection));
    glUniform4fv(clip, 1, glm::value_ptr(clip_plane));
    glUniform1f(toward, kLineTowardEye);
    glUniform4fv(rgba, 1, line_rgba);
    glUniform2f(viewport, float(vp.width), float(vp.height));
    glUniform1f(half, kOutlineHalfPx);
  }
};

}  // namespace

struct ViewRenderer::Impl {
  const Renderer& renderer;
  struct PartLines {
    GLuint vao = 0, ibo = 0;
    GLsizei count = 0;  // indices
    MeshEdges edges;
    bool closed = false;
  };
  std::vector<PartLines> parts;
  // shade_hl: with the highlighted face (reads gl_PrimitiveID, which costs a software
  // rasterizer its vertex reuse: only drawn when a face is highlighted).
  GLuint shade = 0, shade_hl = 0, oit = 0, lines = 0, outline = 0, composite = 0;
  Uniforms us, uh, uo;
  Uniforms ul, uq;  // the edges' and the outline's
  GLint c_accum = -1, c_reveal = -1;
  GLuint empty_vao = 0;
  // An outlined part (kept while outlined): its world vertices at rest, for its silhouette, and
  // the silhouette's quads uploaded for the eye they were found from (in the part's rest frame:
  // the eye minus its translation): a frame from the same eye draws them without a rebuild.
  struct Outlined {
    std::vector<glm::dvec3> rest;
    GLuint vao = 0, vbo = 0;
    GLsizei corners = 0;
    glm::dvec3 eye{0.0};  // the eye of the quads uploaded (once vao exists)
  };
  std::map<std::size_t, Outlined> outlined;
  void release(Outlined& o) {
    glDeleteVertexArrays(1, &o.vao);
    glDeleteBuffers(1, &o.vbo);
  }
  int samples = 0;

  struct Target {
    int w = 0, h = 0;
    GLuint fbo = 0, color = 0, depth = 0;  // single-sampled: the texture shown
    GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;
    GLuint oit_fbo = 0, accum = 0, reveal = 0;  // X-ray layers (share `depth`)
    int drag_ready_w = 0, drag_ready_h = 0;     // prepare_drag_frames' viewport
  };
  std::map<int, Target> targets;
  // A drag's static image per slot (ViewStyle::static_key): colour and depth, as many samples
  // as the target it is copied into.
  struct Cache {
    int w = 0, h = 0, samples = 0;
    GLuint fbo = 0, color = 0, depth = 0;  // renderbuffers
    std::uint64_t key = 0;                 // 0: nothing cached
  };
  std::map<int, Cache> caches;
  std::size_t static_images = 0;  // static_images_drawn
  ChunkDraws chunk_draws;         // scratch of draw_parts
  SidedDraws sided_draws;
  bool solid_culling = true;  // ViewRendererOptions::solid_culling

  // Which parts a pass draws: all, those that stay (not moving) or the moving ones.
  enum class Subset { All, Static, Moving };
  static bool in_subset(std::size_t i, Subset which, const std::vector<char>& moving) {
    const bool m = i < moving.size() && moving[i];
    return which == Subset::All || (which == Subset::Moving) == m;
  }

  explicit Impl(const Renderer& r) : renderer(r) {}
  void ensure(Target& t, int w, int h);
  void release(Target& t);
  void ensure_cache(Cache& c, int w, int h, int samples);
  void release_cache(Cache& c);
  void draw_parts(const Scene& scene, const Camera& camera, const ViewStyle& style, bool translucent,
                  const glm::mat4& proj, const glm::vec4& clip, Subset which, const std::vector<char>& moving);
  void draw_highlight(const Scene& scene, const Camera& camera, const ViewStyle& style, const glm::mat4& proj,
                      const glm::vec4& clip, bool reversed);
  void draw_edges(const Scene& scene, const Camera& camera, const Viewport& vp, const ViewStyle& style,
                  const glm::mat4& proj, const glm::vec4& clip);
  void draw_outline(const Scene& scene, const Camera& camera, const Viewport& vp, const ViewStyle& style,
                    const glm::mat4& proj, const glm::vec4& clip);
  // The GL state of a shaded pass into `fbo` (depth test, clip plane, reversed-Z), its clear,
  // and the state draw leaves behind.
  void begin_pass(GLuint fbo, const Viewport& vp, bool section) const;
  void clear_pass() const;
  void end_state() const;
  static std::vector<char> moving_flags(const ViewStyle& style, std::size_t parts);
  // Throws for a scene of other parts or an empty viewport (draw, prepare_static).
  void check(const Scene& scene, const Viewport& vp) const;
  // Whether the style draws the parts that stay from a cached image (ViewStyle::static_key).
  static bool caches_static(const ViewStyle& style) {
    return !style.moving.empty() && !style.xray && style.static_key != 0;
  }
  // Whether slot's static image is the one for `key` at this size and sample count.
  bool static_current(int slot, std::uint64_t key, const Viewport& vp, int samples) const;
  // Draws the parts that stay into cache c (made to vp and `samples` if needed) as image `key`.
  void draw_static(Cache& c, std::uint64_t key, int samples, const Scene& scene, const Camera& camera,
                   const Viewport& vp, const ViewStyle& style, const std::vector<char>& moving);
};

namespace {

// The state a cached static image depends on besides its key.
std::uint64_t static_state_hash(const Camera& c, const Viewport& vp, const ViewStyle& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(&c.eye, sizeof c.eye), mix(&c.target, sizeof c.target), mix(&c.up, sizeof c.up);
  mix(&c.fov_deg, sizeof c.fov_deg), mix(&c.znear, sizeof c.znear), mix(&c.zfar, sizeof c.zfar);
  mix(&vp.width, sizeof vp.width), mix(&vp.height, sizeof vp.height);
  if (s.section) mix(&s.section->normal, sizeof s.section->normal), mix(&s.section->offset, sizeof s.section->offset);
  for (bool hid : s.colors.hidden) {
    const char x = hid ? 1 : 0;
    mix(&x, 1);
  }
  for (std::size_t m : s.moving) mix(&m, sizeof m);
  return h;
}

}  // namespace

namespace {

GLuint texture(GLenum internal, GLenum format, GLenum type, int w, int h) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), w, h, 0, format, type, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  return t;
}

GLuint renderbuffer(GLenum internal, int samples, int w, int h) {
  GLuint r = 0;
  glGenRenderbuffers(1, &r);
  glBindRenderbuffer(GL_RENDERBUFFER, r);
  if (samples > 0)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, internal, w, h);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, internal, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  return r;
}

void check_complete(const char* what) {
  const GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (st != GL_FRAMEBUFFER_COMPLETE)
    throw Error(std::string("view renderer: ") + what + " framebuffer incomplete (status " + std::to_string(st) + ")");
}

// A framebuffer of an RGBA8 and a float depth renderbuffer with `samples` samples (0: one).
void renderbuffer_target(int samples, int w, int h, GLuint& fbo, GLuint& color, GLuint& depth, const char* what) {
  color = renderbuffer(GL_RGBA8, samples, w, h);
  depth = renderbuffer(GL_DEPTH_COMPONENT32F, samples, w, h);
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  check_complete(what);
}

}  // namespace

void ViewRenderer::Impl::release(Target& t) {
  const GLuint fbos[3] = {t.fbo, t.ms_fbo, t.oit_fbo};
  glDeleteFramebuffers(3, fbos);
  const GLuint texs[3] = {t.color, t.accum, t.reveal};
  glDeleteTextures(3, texs);
  const GLuint rbs[3] = {t.depth, t.ms_color, t.ms_depth};
  glDeleteRenderbuffers(3, rbs);
  t = Target{};
}

void ViewRenderer::Impl::ensure(Target& t, int w, int h) {
  if (t.fbo && t.w == w && t.h == h) return;
  release(t);
  t.w = w, t.h = h;
  t.color = texture(GL_RGBA8, GL_RGBA, GL_UNSIGNED_BYTE, w, h);
  t.depth = renderbuffer(GL_DEPTH_COMPONENT32F, 0, w, h);
  glGenFramebuffers(1, &t.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.color, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  check_complete("view");
  t.accum = texture(GL_RGBA16F, GL_RGBA, GL_FLOAT, w, h);
  t.reveal = texture(GL_R16F, GL_RED, GL_FLOAT, w, h);
  glGenFramebuffers(1, &t.oit_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, t.oit_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.accum, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, t.reveal, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, bufs);
  check_complete("X-ray");
  if (samples > 0) renderbuffer_target(samples, w, h, t.ms_fbo, t.ms_color, t.ms_depth, "multisampled view");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void ViewRenderer::Impl::release_cache(Cache& c) {
  glDeleteFramebuffers(1, &c.fbo);
  const GLuint rbs[2] = {c.color, c.depth};
  glDeleteRenderbuffers(2, rbs);
  c = Cache{};
}

void ViewRenderer::Impl::ensure_cache(Cache& c, int w, int h, int n) {
  if (c.fbo && c.w == w && c.h == h && c.samples == n) return;
  release_cache(c);
  c.w = w, c.h = h, c.samples = n;
  renderbuffer_target(n, w, h, c.fbo, c.color, c.depth, "static image");
}

void ViewRenderer::Impl::begin_pass(GLuint fbo, const Viewport& vp, bool section) const {
  const bool reversed = renderer.reversed_z();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, vp.width, vp.height);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  if (reversed) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  if (section) glEnable(GL_CLIP_DISTANCE0);
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glFrontFace(GL_CCW);
  glDepthFunc(reversed ? GL_GEQUAL : GL_LEQUAL);
}

void ViewRenderer::Impl::clear_pass() const {
  const float far_z = renderer.reversed_z() ? 0.0f : 1.0f;
  glClearBufferfv(GL_COLOR, 0, kBackground);
  glClearBufferfv(GL_DEPTH, 0, &far_z);
}

void ViewRenderer::Impl::end_state() const {
  if (renderer.reversed_z()) glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glDisable(GL_CLIP_DISTANCE0);
  glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void ViewRenderer::Impl::check(const Scene& scene, const Viewport& vp) const {
  if (scene.parts.size() != parts.size())
    throw Error("view renderer: the scene has " + std::to_string(scene.parts.size()) + " parts but it was built for " +
                std::to_string(parts.size()));
  if (vp.width < 1 || vp.height < 1) throw Error("view renderer: empty viewport");
}

std::vector<char> ViewRenderer::Impl::moving_flags(const ViewStyle& style, std::size_t parts) {
  std::vector<char> moving(parts, 0);
  for (std::size_t i : style.moving)
    if (i < moving.size()) moving[i] = 1;
  return moving;
}

bool ViewRenderer::Impl::static_current(int slot, std::uint64_t key, const Viewport& vp, int n) const {
  const auto it = caches.find(slot);
  return key != 0 && it != caches.end() && it->second.fbo && it->second.key == key && it->second.w == vp.width &&
         it->second.h == vp.height && it->second.samples == n;
}

void ViewRenderer::Impl::draw_static(Cache& c, std::uint64_t key, int n, const Scene& scene, const Camera& camera,
                                     const Viewport& vp, const ViewStyle& style, const std::vector<char>& moving) {
  ensure_cache(c, vp.width, vp.height, n);
  begin_pass(c.fbo, vp, style.section.has_value());
  clear_pass();
  draw_parts(scene, camera, style, false, renderer.projection(camera, vp), eye_clip_plane(style.section, camera),
             Subset::Static, moving);
  c.key = key;
  ++static_images;
}

ViewRenderer::ViewRenderer(const Renderer& renderer, const Scene& scene, const ViewRendererOptions& options)
    : impl_(std::make_unique<Impl>(renderer)) {
  Impl& m = *impl_;
  const std::string version = "#version 330 core\n";
  m.shade = link_program(shaders::kVertex, (version + view_shaders::kShadeFragment).c_str(), "view renderer");
  m.shade_hl = link_program(shaders::kVertex, (version + "#define HIGHLIGHT\n" + view_shaders::kShadeFragment).c_str(),
                            "view renderer");
  m.oit = link_program(shaders::kVertex, (version + "#define OIT\n" + view_shaders::kShadeFragment).c_str(),
                       "view renderer");
  m.lines = link_program(view_shaders::kLineVertex, view_shaders::kLineFragment, "view renderer");
  m.composite = link_program(view_shaders::kCompositeVertex, view_shaders::kCompositeFragment, "view renderer");
  m.us.find(m.shade);
  m.uh.find(m.shade_hl);
  m.uo.find(m.oit);
  m.outline = link_program(view_shaders::kOutlineVertex, view_shaders::kLineFragment, "view renderer");
  m.ul.find(m.lines);
  m.uq.find(m.outline);
  m.c_accum = glGetUniformLocation(m.composite, "u_accum");
  m.c_reveal = glGetUniformLocation(m.composite, "u_reveal");
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  m.samples = options.samples >= 0 ? std::min(options.samples, int(max_samples))
                                   : (software_rasterizer() ? 0 : std::min(4, int(max_samples)));
  if (m.samples == 1) m.samples = 0;
  m.solid_culling = options.solid_culling;
  m.parts.resize(scene.parts.size());
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    Impl::PartLines& pl = m.parts[i];
    const Part& p = scene.parts[i];
    const std::vector<glm::dvec3> world = p.world_vertices_at_rest();
    const std::vector<std::uint32_t>& up = renderer.uploaded_vertices(i);
    // Welded as the renderer uploaded the part (its vertex ids are a weld by position).
    pl.edges = mesh_edges(world, p.mesh.triangles, up, options.crease_deg);
    pl.closed = p.info.closed;
    const Renderer::PartMesh pm = renderer.part_mesh(i);
    pl.count = GLsizei(pl.edges.feature.size() * 2);
    if (pl.count == 0) continue;
    std::vector<glm::dvec3> mids(pl.edges.feature.size());
    for (std::size_t k = 0; k < mids.size(); ++k)
      mids[k] = 0.5 * (world[pl.edges.feature[k].x] + world[pl.edges.feature[k].y]);
    static_assert(sizeof(glm::uvec2) == 2 * sizeof(GLuint), "uvec2 must be tightly packed");
    std::vector<glm::uvec2> lines_up;
    lines_up.reserve(mids.size());
    for (const std::uint32_t k : spatial_order(mids))
      lines_up.push_back({up[pl.edges.feature[k].x], up[pl.edges.feature[k].y]});
    pl.vao = indexed_vertex_array(pm.vbo, pl.ibo, lines_up.data(), lines_up.size() * sizeof(glm::uvec2));
  }
  glGenVertexArrays(1, &m.empty_vao);
  if (glGetError() != GL_NO_ERROR) throw Error("view renderer: OpenGL error while uploading the edges");
}

ViewRenderer::~ViewRenderer() {
  Impl& m = *impl_;
  for (auto& [slot, t] : m.targets) m.release(t);
  for (auto& [slot, c] : m.caches) m.release_cache(c);
  for (auto& pl : m.parts) {
    glDeleteVertexArrays(1, &pl.vao);
    glDeleteBuffers(1, &pl.ibo);
  }
  for (auto& [part, o] : m.outlined) m.release(o);
  glDeleteVertexArrays(1, &m.empty_vao);
  for (GLuint p : {m.shade, m.shade_hl, m.oit, m.lines, m.outline, m.composite}) glDeleteProgram(p);
}

int ViewRenderer::samples() const { return impl_->samples; }

std::size_t ViewRenderer::static_images_drawn() const { return impl_->static_images; }

std::size_t ViewRenderer::feature_edge_count(std::size_t part) const {
  if (part >= impl_->parts.size())
    throw Error("view renderer: part index " + std::to_string(part) + " is out of range");
  return impl_->parts[part].edges.feature.size();
}

void ViewRenderer::Impl::draw_parts(const Scene& scene, const Camera& camera, const ViewStyle& style, bool translucent,
                                    const glm::mat4& proj, const glm::vec4& clip, Subset which,
                                    const std::vector<char>& moving) {
  const Uniforms& u = translucent ? uo : us;
  glUseProgram(translucent ? oit : shade);
  glUniformMatrix4fv(u.proj, 1, GL_FALSE, glm::value_ptr(proj));
  glUniform4fv(u.clip, 1, glm::value_ptr(clip));
  const ColorOptions& co = style.colors;
  const glm::dvec3 key_eye = glm::dmat3(camera.view()) * glm::normalize(glm::dvec3(0.2, 1.0, 0.35));
  glUniform3f(u.key, float(key_eye.x), float(key_eye.y), float(key_eye.z));
  glUniform1f(u.alpha, kXrayAlpha);
  auto draw_one = [&](std::size_t i) {
    if (i < co.hidden.size() && co.hidden[i]) return;
    const bool is_xray = style.xray && *style.xray == i;
    if (style.xray && is_xray == translucent) return;  // X-ray: that part opaque, the rest translucent
    const Renderer::PartMesh pm = renderer.part_mesh(i);
    if (pm.index_count == 0) return;
    const bool caps = style.section && parts[i].closed;
    const glm::mat4 mv = renderer.modelview(camera, i, scene.parts[i].translation);
    glUniformMatrix4fv(u.mv, 1, GL_FALSE, glm::value_ptr(mv));
    glUniform1ui(u.first, pm.first_face);
    const glm::vec3 c = part_color(i);
    glUniform3f(u.color, c.x, c.y, c.z);
    const bool tinted = (co.highlight_part && *co.highlight_part == i) ||
                        std::find(co.also_highlight.begin(), co.also_highlight.end(), i) != co.also_highlight.end();
    glUniform1f(u.tint, tinted ? 0.45f : 0.0f);
    glUniform1i(u.caps, caps ? 1 : 0);
    // In spatial order (Renderer::PartMesh::spatial_vao), without the runs of it that are
    // off-screen, cut away or culled faces only (render/draw_chunks.h: the same pixels); the
    // highlighted face is drawn from the file-order buffer, where its index is.
    glBindVertexArray(pm.spatial_vao);
    if (translucent || caps || !solid_culling) {
      // The section's caps are a closed part's back faces; an X-ray layer is every front face
      // (a closed part's back faces are behind them).
      const bool cull_back = parts[i].closed && !caps;
      if (cull_back)
        glEnable(GL_CULL_FACE), glCullFace(GL_BACK);
      else
        glDisable(GL_CULL_FACE);
      visible_chunks(*pm.chunks, glm::dmat4(mv), glm::dmat4(proj), glm::dvec4(clip),
                     cull_back ? FaceCull::Back : FaceCull::None, chunk_draws);
      draw_chunks(chunk_draws);
    } else {
      // Both faces, less those a solid's other faces hide (a closed part's back faces; in an
      // open part, those of its shells that bound solids).
      visible_sided_chunks(*pm.chunks, glm::dmat4(mv), glm::dmat4(proj), camera.znear, glm::dvec4(clip), sided_draws);
      draw_sided_chunks(sided_draws);
    }
  };
  // The parts that stay first, then the moving ones (the order a cached image implies).
  for (Subset pass : {Subset::Static, Subset::Moving})
    if (which == Subset::All || which == pass)
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (in_subset(i, pass, moving)) draw_one(i);
  glDisable(GL_CULL_FACE);
}

// The highlighted face (a drag's movement surface) drawn again over itself, its one triangle
// with the depth test EQUAL (the vertex stage is invariant): the rest is drawn without reading
// gl_PrimitiveID, which costs a software rasterizer its vertex reuse.
void ViewRenderer::Impl::draw_highlight(const Scene& scene, const Camera& camera, const ViewStyle& style,
                                        const glm::mat4& proj, const glm::vec4& clip, bool reversed) {
  const ColorOptions& co = style.colors;
  if (!co.highlight_face || *co.highlight_face >= scene.face_count()) return;
  const FaceRef f = scene.face(*co.highlight_face);
  if ((f.part < co.hidden.size() && co.hidden[f.part]) || (style.xray && *style.xray != f.part)) return;
  const Renderer::PartMesh pm = renderer.part_mesh(f.part);
  glUseProgram(shade_hl);
  glUniformMatrix4fv(uh.proj, 1, GL_FALSE, glm::value_ptr(proj));
  glUniform4fv(uh.clip, 1, glm::value_ptr(clip));
  const glm::dvec3 key_eye = glm::dmat3(camera.view()) * glm::normalize(glm::dvec3(0.2, 1.0, 0.35));
  glUniform3f(uh.key, float(key_eye.x), float(key_eye.y), float(key_eye.z));
  glUniformMatrix4fv(uh.mv, 1, GL_FALSE,
                     glm::value_ptr(renderer.modelview(camera, f.part, scene.parts[f.part].translation)));
  glUniform1ui(uh.first, *co.highlight_face);  // gl_PrimitiveID is 0 for the one triangle drawn
  glUniform1ui(uh.highlight, *co.highlight_face + 1u);
  const glm::vec3 c = part_color(f.part);
  glUniform3f(uh.color, c.x, c.y, c.z);
  glUniform1f(uh.tint, 0.0f);
  glUniform1i(uh.caps, 0);
  glDepthFunc(GL_EQUAL);
  glDepthMask(GL_FALSE);
  glBindVertexArray(pm.vao);
  glDrawElements(GL_TRIANGLES, 3, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(std::uintptr_t(f.triangle) * 3u * sizeof(GLuint)));
  glDepthMask(GL_TRUE);
  glDepthFunc(reversed ? GL_GEQUAL : GL_LEQUAL);
}

// Every shown part's feature edges (one colour: their order does not change the image).
void ViewRenderer::Impl::draw_edges(const Scene& scene, const Camera& camera, const Viewport& vp,
                                    const ViewStyle& style, const glm::mat4& proj, const glm::vec4& clip) {
  if (!style.edges) return;
  ul.begin_lines(lines, proj, clip, kEdgeRgba, vp);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  const ColorOptions& co = style.colors;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if ((i < co.hidden.size() && co.hidden[i]) || parts[i].count == 0) continue;
    glUniformMatrix4fv(ul.mv, 1, GL_FALSE, glm::value_ptr(renderer.modelview(camera, i, scene.parts[i].translation)));
    glBindVertexArray(parts[i].vao);
    glDrawElements(GL_LINES, parts[i].count, GL_UNSIGNED_INT, nullptr);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void ViewRenderer::Impl::draw_outline(const Scene& scene, const Camera& camera, const Viewport& vp,
                                      const ViewStyle& style, const glm::mat4& proj, const glm::vec4& clip) {
  const ColorOptions& co = style.colors;
  for (auto it = outlined.begin(); it != outlined.end();) {  // parts no longer outlined
    if (std::find(style.outline.begin(), style.outline.end(), it->first) != style.outline.end()) {
      ++it;
      continue;
    }
    release(it->second);
    it = outlined.erase(it);
  }
  for (const std::size_t i : style.outline) {
    if (i >= parts.size() || (i < co.hidden.size() && co.hidden[i])) continue;
    Outlined& o = outlined[i];
    if (o.rest.empty()) o.rest = scene.parts[i].world_vertices_at_rest();
    const glm::dvec3 eye = camera.eye - scene.parts[i].translation;
    if (!o.vao || o.eye != eye) {
      const std::vector<glm::uvec2> sil = silhouette_edges(parts[i].edges, o.rest, scene.parts[i].mesh.triangles, eye);
      // Two triangles per edge, their corners in the part's uploaded coordinates (rest minus the
      // renderer's centre, as floats: the same numbers as its vertex buffer).
      const glm::dvec3 centre = renderer.part_mesh(i).centre;
      auto at = [&](std::uint32_t v) { return glm::vec3(o.rest[v] - centre); };
      std::vector<OutlineCorner> quads;
      quads.reserve(sil.size() * 6);
      for (const glm::uvec2& e : sil) {
        const glm::vec3 a = at(e.x), b = at(e.y);
        const OutlineCorner c0{{a.x, a.y, a.z}, {b.x, b.y, b.z}, 1.0f}, c1{{a.x, a.y, a.z}, {b.x, b.y, b.z}, -1.0f};
        const OutlineCorner c2{{b.x, b.y, b.z}, {a.x, a.y, a.z}, -1.0f}, c3{{b.x, b.y, b.z}, {a.x, a.y, a.z}, 1.0f};
        for (const OutlineCorner& c : {c0, c1, c2, c2, c1, c3}) quads.push_back(c);  // c2 shares c0's side
      }
      if (!o.vao) {
        glGenVertexArrays(1, &o.vao);
        glGenBuffers(1, &o.vbo);
        glBindVertexArray(o.vao);
        glBindBuffer(GL_ARRAY_BUFFER, o.vbo);
        for (GLuint k = 0; k < 3; ++k) glEnableVertexAttribArray(k);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OutlineCorner), reinterpret_cast<const void*>(0));
        glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(OutlineCorner),
                              reinterpret_cast<const void*>(3 * sizeof(float)));
        glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(OutlineCorner),
                              reinterpret_cast<const void*>(6 * sizeof(float)));
      }
      glBindBuffer(GL_ARRAY_BUFFER, o.vbo);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(quads.size() * sizeof(OutlineCorner)), quads.data(), GL_DYNAMIC_DRAW);
      o.corners = GLsizei(quads.size());
      o.eye = eye;
    }
    if (o.corners == 0) continue;
    uq.begin_lines(outline, proj, clip, kOutlineRgba, vp);
    glUniformMatrix4fv(uq.mv, 1, GL_FALSE, glm::value_ptr(renderer.modelview(camera, i, scene.parts[i].translation)));
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    if (style.xray && *style.xray == i) glDisable(GL_DEPTH_TEST);  // seen through the others
    glBindVertexArray(o.vao);
    glDrawArrays(GL_TRIANGLES, 0, o.corners);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
  }
}

unsigned ViewRenderer::draw(int slot, const Scene& scene, const Camera& camera, const Viewport& vp,
                            const ViewStyle& style) {
  Impl& m = *impl_;
  m.check(scene, vp);
  Impl::Target& t = m.targets[slot];
  m.ensure(t, vp.width, vp.height);
  const bool reversed = m.renderer.reversed_z();
  const glm::mat4 proj = m.renderer.projection(camera, vp);
  const glm::vec4 clip = eye_clip_plane(style.section, camera);
  const bool ms = m.samples > 0 && !style.xray;
  const GLuint target_fbo = ms ? t.ms_fbo : t.fbo;
  const std::vector<char> moving = Impl::moving_flags(style, m.parts.size());
  // The parts that stay, then the moving ones; the edges over all of them, then the highlighted
  // face: the same order with or without the cached image of the parts that stay (touching
  // parts, the common case, must not depend on it).
  using Subset = Impl::Subset;
  auto begin_pass = [&](GLuint fbo) { m.begin_pass(fbo, vp, style.section.has_value()); };
  const std::uint64_t key = style.static_key ^ static_state_hash(camera, vp, style);
  const int cache_samples = ms ? m.samples : 0;
  const bool current = Impl::caches_static(style) && m.static_current(slot, key, vp, cache_samples);
  // Deferred and not drawn yet: one pass now, prepare_static draws the image later.
  const bool cached = Impl::caches_static(style) && (current || !style.defer_static);
  if (cached) {
    // The parts that stay, drawn once per key into the cache, copied in each frame.
    Impl::Cache& c = m.caches[slot];
    if (!current) m.draw_static(c, key, cache_samples, scene, camera, vp, style, moving);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, c.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_fbo);
    glBlitFramebuffer(0, 0, vp.width, vp.height, 0, 0, vp.width, vp.height, GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT,
                      GL_NEAREST);
    begin_pass(target_fbo);
    m.draw_parts(scene, camera, style, false, proj, clip, Subset::Moving, moving);
  } else {
    begin_pass(target_fbo);
    m.clear_pass();
    m.draw_parts(scene, camera, style, false, proj, clip, Subset::All, moving);
  }
  if (style.xray) {
    glBindFramebuffer(GL_FRAMEBUFFER, t.oit_fbo);
    const float zero[4] = {0, 0, 0, 0}, one[4] = {1, 1, 1, 1};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferfv(GL_COLOR, 1, one);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFunci(0, GL_ONE, GL_ONE);
    glBlendFunci(1, GL_ZERO, GL_ONE_MINUS_SRC_COLOR);
    m.draw_parts(scene, camera, style, true, proj, clip, Subset::All, moving);
    glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(m.composite);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, t.accum);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, t.reveal);
    glUniform1i(m.c_accum, 0);
    glUniform1i(m.c_reveal, 1);
    glBindVertexArray(m.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindTexture(GL_TEXTURE_2D, 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
  }
  m.draw_edges(scene, camera, vp, style, proj, clip);
  m.draw_highlight(scene, camera, style, proj, clip, reversed);
  m.draw_outline(scene, camera, vp, style, proj, clip);
  if (ms) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, t.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.fbo);
    glBlitFramebuffer(0, 0, vp.width, vp.height, 0, 0, vp.width, vp.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  m.end_state();
  if (glGetError() != GL_NO_ERROR) throw Error("view renderer: OpenGL error while drawing a view");
  return t.color;
}

bool ViewRenderer::prepare_static(int slot, const Scene& scene, const Camera& camera, const Viewport& vp,
                                  const ViewStyle& style) {
  Impl& m = *impl_;
  if (!Impl::caches_static(style)) return false;
  m.check(scene, vp);
  const std::uint64_t key = style.static_key ^ static_state_hash(camera, vp, style);
  const int samples = m.samples;  // (not with X-ray, as draw's cache)
  if (m.static_current(slot, key, vp, samples)) return false;
  m.draw_static(m.caches[slot], key, samples, scene, camera, vp, style, Impl::moving_flags(style, m.parts.size()));
  m.end_state();
  if (glGetError() != GL_NO_ERROR) throw Error("view renderer: OpenGL error while drawing a static image");
  return true;
}

void ViewRenderer::prepare_drag_frames(int slot, const Scene& scene, const Camera& camera, const Viewport& vp,
                                       ViewStyle style, std::size_t moving) {
  Impl::Target& t = impl_->targets[slot];
  if (t.drag_ready_w == vp.width && t.drag_ready_h == vp.height) return;
  const Renderer::PartMesh pm = impl_->renderer.part_mesh(moving);
  if (pm.index_count == 0) return;
  style.moving = {moving};
  style.outline = {moving};
  style.xray.reset();
  style.static_key = ~std::uint64_t(0);
  style.defer_static = false;  // (the frame primes the cache's memory too)
  style.colors.highlight_part = static_cast<std::uint32_t>(moving);
  style.colors.highlight_face = pm.first_face;
  const std::size_t counted = impl_->static_images;
  struct Restore {  // (also when draw throws)
    Impl& m;
    int slot;
    std::size_t counted;
    ~Restore() {
      m.caches[slot].key = 0;     // not a press's image,
      m.static_images = counted;  // nor counted as one
    }
  } restore{*impl_, slot, counted};
  draw(slot, scene, camera, vp, style);
  t.drag_ready_w = vp.width, t.drag_ready_h = vp.height;
}

void ViewRenderer::present(int slot, int x0, int y0, int window_height) const {
  auto it = impl_->targets.find(slot);
  if (it == impl_->targets.end()) throw Error("view renderer: nothing drawn into slot " + std::to_string(slot));
  const Impl::Target& t = it->second;
  const int gl_y = window_height - (y0 + t.h);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glDisable(GL_SCISSOR_TEST);
  glBlitFramebuffer(0, 0, t.w, t.h, x0, gl_y, x0 + t.w, gl_y + t.h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

ImageRGBA ViewRenderer::read(int slot) const {
  auto it = impl_->targets.find(slot);
  if (it == impl_->targets.end()) throw Error("view renderer: nothing drawn into slot " + std::to_string(slot));
  const Impl::Target& t = it->second;
  ImageRGBA img(t.w, t.h);
  std::vector<std::uint8_t> raw(std::size_t(t.w) * t.h * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, t.w, t.h, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  for (int y = 0; y < t.h; ++y)
    std::memcpy(img.at(0, y), &raw[std::size_t(t.h - 1 - y) * t.w * 4], std::size_t(t.w) * 4);
  return img;
}

}  // namespace ofs

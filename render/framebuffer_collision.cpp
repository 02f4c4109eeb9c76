// FramebufferCollision (render/framebuffer_collision.h): CInDeR-style edge-in-solid counting
// with the stencil buffer and occlusion queries, on the renderer's uploaded meshes.
#include "render/framebuffer_collision.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <epoxy/gl.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "geometry/error.h"
#include "render/gl_program.h"

namespace ofs {

namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
)";
// No colour buffer: the fragment shader writes nothing; depth and stencil do the work.
constexpr const char* kFragment = R"(#version 330 core
void main() {}
)";

Bounds box_at(const Bounds& rest, const glm::dvec3& t) {
  Bounds b = rest;
  if (!b.empty) b.min += t, b.max += t;
  return b;
}

bool overlap(const Bounds& a, const Bounds& b, double grow) {
  if (a.empty || b.empty) return false;
  for (int k = 0; k < 3; ++k)
    if (a.min[k] - grow > b.max[k] || b.min[k] - grow > a.max[k]) return false;
  return true;
}

}  // namespace

struct FramebufferCollision::Impl {
  Renderer& renderer;
  const Scene& scene;
  std::vector<Bounds> rest_bounds;  // per part, world, translation not applied
  GLuint program = 0, fbo = 0, zs = 0;
  GLuint queries[2] = {0, 0};
  GLint mvp_loc = -1;
  int fbo_size = 0;

  Impl(Renderer& r, const Scene& s) : renderer(r), scene(s) {}
  ~Impl() {
    if (queries[0]) glDeleteQueries(2, queries);
    glDeleteFramebuffers(1, &fbo);
    glDeleteRenderbuffers(1, &zs);
    glDeleteProgram(program);
  }

  void ensure(int res) {
    if (!program) {
      program = link_program(kVertex, kFragment, "framebuffer collision");
      mvp_loc = glGetUniformLocation(program, "u_mvp");
      glGenQueries(2, queries);
    }
    if (fbo && fbo_size == res) return;
    if (!fbo) {
      glGenFramebuffers(1, &fbo);
      glGenRenderbuffers(1, &zs);
    }
    fbo_size = res;
    glBindRenderbuffer(GL_RENDERBUFFER, zs);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH32F_STENCIL8, res, res);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, zs);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("framebuffer collision: depth/stencil framebuffer of " + std::to_string(res) + "^2 is incomplete");
  }

  void draw(const glm::dmat4& pv, std::size_t part, const glm::dvec3& t) {
    const Renderer::PartMesh pm = renderer.part_mesh(part);
    if (pm.index_count == 0) return;
    const glm::mat4 mvp(pv * glm::translate(glm::dmat4(1.0), pm.centre + t));
    glUniformMatrix4fv(mvp_loc, 1, GL_FALSE, glm::value_ptr(mvp));
    glBindVertexArray(pm.vao);
    glDrawElements(GL_TRIANGLES, pm.index_count, GL_UNSIGNED_INT, nullptr);
  }

  // One direction: edges of `edges` (with their translations) tested inside the closed solids
  // `solids`. Issues the passes and ends query q; the result is read later.
  void direction(const glm::dmat4& pv, const std::vector<std::pair<std::size_t, glm::dvec3>>& edges,
                 const std::vector<std::pair<std::size_t, glm::dvec3>>& solids, GLuint q) {
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glClearDepth(1.0);
    glClearStencil(0);
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    // (a) nearest edge fragment per pixel into the depth buffer.
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_DEPTH_CLAMP);
    glDepthFunc(GL_LESS);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    for (const auto& [i, t] : edges) draw(pv, i, t);
    // (b) winding count of the solids' surfaces in front of that fragment.
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glDepthMask(GL_FALSE);
    glEnable(GL_DEPTH_CLAMP);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 0, 0xFF);
    glStencilOpSeparate(GL_FRONT, GL_KEEP, GL_KEEP, GL_INCR_WRAP);
    glStencilOpSeparate(GL_BACK, GL_KEEP, GL_KEEP, GL_DECR_WRAP);
    for (const auto& [i, t] : solids) draw(pv, i, t);
    // (c) count the edge pixels whose winding number is not zero.
    glDisable(GL_DEPTH_CLAMP);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glDepthFunc(GL_LEQUAL);
    glStencilFunc(GL_NOTEQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glBeginQuery(GL_SAMPLES_PASSED, q);
    for (const auto& [i, t] : edges) draw(pv, i, t);
    glEndQuery(GL_SAMPLES_PASSED);
  }
};

FramebufferCollision::FramebufferCollision(Renderer& renderer, const Scene& scene, int resolution)
    : impl_(std::make_unique<Impl>(renderer, scene)), resolution_(resolution) {
  GLint max_rb = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  if (resolution < 16 || resolution > max_rb)
    throw Error("framebuffer collision: resolution " + std::to_string(resolution) + " is outside 16.." +
                std::to_string(max_rb));
  impl_->rest_bounds.resize(scene.parts.size());
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    for (const auto& v : scene.parts[i].world_vertices_at_rest()) impl_->rest_bounds[i].add(v);
}

FramebufferCollision::~FramebufferCollision() = default;

void FramebufferCollision::set_view_direction(const glm::dvec3& d) {
  const double len = glm::length(d);
  if (!(len > 0.0) || !std::isfinite(len))
    throw Error("framebuffer collision: view direction must be a finite non-zero vector");
  view_dir_ = d / len;
}

bool FramebufferCollision::penetrating(std::size_t moving_part, const glm::dvec3& translation,
                                       const std::vector<std::size_t>& static_parts) {
  Impl& m = *impl_;
  last_ = Stats{};
  const std::size_t n = m.scene.parts.size();
  if (moving_part >= n)
    throw Error("framebuffer collision: moving part index " + std::to_string(moving_part) + " is out of range");
  for (std::size_t i : static_parts)
    if (i >= n) throw Error("framebuffer collision: static part index " + std::to_string(i) + " is out of range");
  const Bounds mb = box_at(m.rest_bounds[moving_part], translation);
  if (mb.empty) return false;

  // The view: orthographic along view_dir_, square pixels, fitted to M's box + 2 pixels.
  const glm::dvec3 f = glm::normalize(view_dir_);
  const glm::dvec3 up0 = std::abs(f.y) < 0.99 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 r = glm::normalize(glm::cross(f, up0)), u = glm::cross(r, f);
  const glm::dvec3 c = mb.center();
  double er = 0, eu = 0, ef = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 p{k & 1 ? mb.max.x : mb.min.x, k & 2 ? mb.max.y : mb.min.y, k & 4 ? mb.max.z : mb.min.z};
    er = std::max(er, std::abs(glm::dot(p - c, r)));
    eu = std::max(eu, std::abs(glm::dot(p - c, u)));
    ef = std::max(ef, std::abs(glm::dot(p - c, f)));
  }
  const double size = std::max({er, eu, ef, 1e-12});
  const double half = std::max(std::max(er, eu), 1e-9 * size) * resolution_ / (resolution_ - 4.0);
  const double pixel = 2.0 * half / resolution_;
  const double depth = ef + 2.0 * pixel + 1e-9 * size;

  // Broad phase: boxes grown by a pixel (what the image could still see).
  std::vector<std::pair<std::size_t, glm::dvec3>> mover{{moving_part, translation}}, closed, all;
  for (std::size_t i : static_parts) {
    if (i == moving_part) continue;
    const Part& p = m.scene.parts[i];
    if (!overlap(mb, box_at(m.rest_bounds[i], p.translation), pixel)) continue;
    all.emplace_back(i, p.translation);
    if (p.info.closed) closed.emplace_back(i, p.translation);
  }
  last_.static_parts_drawn = int(all.size());
  if (all.empty()) return false;
  last_.pixel_size = pixel;

  const glm::dmat4 view = glm::lookAt(c, c + f, u);
  const glm::dmat4 proj = glm::ortho(-half, half, -half, half, -depth, depth);
  const glm::dmat4 pv = proj * view;

  m.ensure(resolution_);
  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  glViewport(0, 0, resolution_, resolution_);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glEnable(GL_DEPTH_TEST);
  glFrontFace(GL_CCW);
  glUseProgram(m.program);
  const bool d1 = !closed.empty();
  const bool d2 = m.scene.parts[moving_part].info.closed;
  // Direction 2 runs only when direction 1 saw nothing (one readback each).
  GLuint64 s1 = 0, s2 = 0;
  if (d1) {
    m.direction(pv, mover, closed, m.queries[0]);
    glGetQueryObjectui64v(m.queries[0], GL_QUERY_RESULT, &s1);
  }
  if (d2 && s1 == 0) {
    m.direction(pv, all, mover, m.queries[1]);
    glGetQueryObjectui64v(m.queries[1], GL_QUERY_RESULT, &s2);
  }

  // Leave the state as the renderer expects it.
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);
  glStencilMask(0xFF);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_DEPTH_CLAMP);
  glDisable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (glGetError() != GL_NO_ERROR) throw Error("framebuffer collision: OpenGL error during the test");
  last_.samples_mover_edges = s1;
  last_.samples_static_edges = s2;
  last_.decided_by = d1 || d2 ? Decision::Image : Decision::NoSolid;
  return s1 + s2 > 0;
}

}  // namespace ofs

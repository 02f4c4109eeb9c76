// Draw chunks: per-run boxes and normal cones, and the runs a draw can skip.
#include "render/draw_chunks.h"

#include <algorithm>
#include <cmath>

#include <epoxy/gl.h>

namespace ofs {

namespace {

constexpr double kHalfPi = 1.5707963267948966;
// Margins: relative, for the float vertex stage's rounding (~1e-7) many times over; and 1e-3
// radians of facing, far from any triangle GL could see edge-on the other way.
constexpr double kRel = 1e-5;
constexpr double kFacing = 1e-3;

}  // namespace

std::vector<DrawChunk> make_draw_chunks(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                                        std::uint32_t per_chunk) {
  std::vector<DrawChunk> out;
  per_chunk = std::max<std::uint32_t>(per_chunk, 1);
  std::vector<glm::dvec3> normals;
  for (std::size_t a = 0; a < triangles.size(); a += per_chunk) {
    DrawChunk c;
    c.first = std::uint32_t(a);
    c.count = std::uint32_t(std::min<std::size_t>(per_chunk, triangles.size() - a));
    bool any = false, bad = false;
    normals.clear();
    glm::dvec3 sum(0.0);
    for (std::size_t t = a; t < a + c.count; ++t) {
      const glm::uvec3& tri = triangles[t];
      if (tri.x >= positions.size() || tri.y >= positions.size() || tri.z >= positions.size()) {
        bad = true;  // (the renderer rejects such meshes; never culled here)
        continue;
      }
      const glm::dvec3 p[3] = {glm::dvec3(positions[tri.x]), glm::dvec3(positions[tri.y]), glm::dvec3(positions[tri.z])};
      for (const glm::dvec3& q : p) {
        if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) bad = true;
        c.lo = any ? glm::min(c.lo, q) : q;
        c.hi = any ? glm::max(c.hi, q) : q;
        any = true;
      }
      const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
      const double len = glm::length(n);
      if (len > 0.0 && std::isfinite(len)) normals.push_back(n / len), sum += n / len;
    }
    if (!any || bad) {  // an index out of range or a non-finite corner: never culled
      c.lo = glm::dvec3(-HUGE_VAL), c.hi = glm::dvec3(HUGE_VAL);
    } else if (glm::length(sum) > 1e-9 * double(normals.size())) {
      c.axis = glm::normalize(sum);
      double widest = 0.0;
      for (const glm::dvec3& n : normals) widest = std::max(widest, std::acos(std::clamp(glm::dot(n, c.axis), -1.0, 1.0)));
      if (widest < kHalfPi - kFacing) c.half_angle = widest;
    }
    out.push_back(c);
  }
  return out;
}

namespace {

// Whether no pixel can come from the chunk: outside one side of the frustum, wholly cut away by
// the section, or facing wholly the side GL culls.
bool culled(const DrawChunk& c, const glm::dmat4& mv, const glm::dmat4& mvp, const glm::dvec4& eye_clip,
            const glm::dvec3& eye, FaceCull cull) {
  if (!std::isfinite(c.lo.x) || !std::isfinite(c.hi.x)) return false;  // (make_draw_chunks' mark)
  bool right = true, left = true, top = true, bottom = true, behind = true, cut = eye_clip != glm::dvec4(0, 0, 0, 1);
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 p(k & 1 ? c.hi.x : c.lo.x, k & 2 ? c.hi.y : c.lo.y, k & 4 ? c.hi.z : c.lo.z, 1.0);
    const glm::dvec4 h = mvp * p;
    right = right && h.x - h.w > kRel * (std::abs(h.x) + std::abs(h.w));
    left = left && -h.x - h.w > kRel * (std::abs(h.x) + std::abs(h.w));
    top = top && h.y - h.w > kRel * (std::abs(h.y) + std::abs(h.w));
    bottom = bottom && -h.y - h.w > kRel * (std::abs(h.y) + std::abs(h.w));
    behind = behind && h.w < 0.0;
    if (cut) {
      const glm::dvec4 e = mv * p;
      cut = glm::dot(eye_clip, e) < -kRel * (glm::length(glm::dvec3(e)) + std::abs(eye_clip.w));
    }
  }
  if (right || left || top || bottom || behind || cut) return true;
  if (cull == FaceCull::None || c.half_angle < 0.0) return false;
  // Every normal within half_angle of the axis, every corner within r of the centre: the angle
  // between a normal and the direction to the eye differs from the axis's to the centre's by at
  // most half_angle + asin(r / D).
  const glm::dvec3 centre = 0.5 * (c.lo + c.hi), d = eye - centre;
  const double r = 0.5 * glm::length(c.hi - c.lo), dist = glm::length(d);
  if (!(dist > r * (1.0 + kRel)) || !std::isfinite(dist)) return false;
  const double spread = c.half_angle + std::asin(std::min(1.0, r / dist));
  const double gamma = std::acos(std::clamp(glm::dot(d, c.axis) / dist, -1.0, 1.0));
  if (cull == FaceCull::Front) return gamma + spread < kHalfPi - kFacing;  // every face toward the eye
  return gamma - spread > kHalfPi + kFacing;                              // every face away from it
}

}  // namespace

void visible_chunks(const std::vector<DrawChunk>& chunks, const glm::dmat4& modelview, const glm::dmat4& projection,
                    const glm::dvec4& eye_clip, FaceCull cull, ChunkDraws& out) {
  out.counts.clear();
  out.offsets.clear();
  out.triangles = 0;
  const glm::dmat4 mvp = projection * modelview;
  const glm::dvec3 eye(glm::inverse(modelview) * glm::dvec4(0.0, 0.0, 0.0, 1.0));
  // The facing test looks from the eye point through a perspective projection (w = -z_eye) and a
  // modelview that keeps orientation; for anything else it is not made.
  const bool perspective = projection[3][3] == 0.0 && projection[2][3] != 0.0;
  if (!perspective || !(glm::determinant(glm::dmat3(modelview)) > 0.0)) cull = FaceCull::None;
  std::uint32_t run_first = 0, run_end = 0;
  bool open = false;
  auto close = [&] {
    if (!open) return;
    out.counts.push_back(int((run_end - run_first) * 3));
    out.offsets.push_back(reinterpret_cast<const void*>(std::uintptr_t(run_first) * 3 * sizeof(std::uint32_t)));
    out.triangles += run_end - run_first;
    open = false;
  };
  for (const DrawChunk& c : chunks) {
    if (culled(c, modelview, mvp, eye_clip, eye, cull)) {
      close();
      continue;
    }
    if (open && c.first == run_end) {
      run_end += c.count;
    } else {
      close();
      run_first = c.first, run_end = c.first + c.count, open = true;
    }
  }
  close();
}

void draw_chunks(const ChunkDraws& draws) {
  if (draws.counts.empty()) return;
  static_assert(sizeof(GLsizei) == sizeof(int), "GLsizei must be an int");
  glMultiDrawElements(GL_TRIANGLES, draws.counts.data(), GL_UNSIGNED_INT, draws.offsets.data(), GLsizei(draws.offsets.size()));
}

}  // namespace ofs

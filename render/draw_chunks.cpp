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

std::vector<DrawChunk> make_draw_chunks(const std::vector<glm::vec3>& positions,
                                        const std::vector<glm::uvec3>& triangles, std::uint32_t per_chunk,
                                        const std::vector<std::uint32_t>& solid_of,
                                        const std::vector<DrawSolid>& solids) {
  std::vector<DrawChunk> out;
  per_chunk = std::max<std::uint32_t>(per_chunk, 1);
  // The hidden side of triangle t's solid (None without one).
  auto side = [&](std::size_t t) {
    const std::uint32_t s = t < solid_of.size() ? solid_of[t] : kNoSolid;
    return s < solids.size() ? solids[s].hidden : FaceCull::None;
  };
  std::vector<glm::dvec3> normals;
  for (std::size_t a = 0; a < triangles.size();) {
    DrawChunk c;
    c.first = std::uint32_t(a);
    c.hidden = side(a);
    std::size_t end = a + 1;
    while (end < triangles.size() && end - a < per_chunk && side(end) == c.hidden) ++end;
    c.count = std::uint32_t(end - a);
    bool any = false, bad = false, any_solid = false;
    normals.clear();
    glm::dvec3 sum(0.0);
    for (std::size_t t = a; t < end; ++t) {
      if (c.hidden != FaceCull::None) {
        const DrawSolid& s = solids[solid_of[t]];
        c.solid_lo = any_solid ? glm::min(c.solid_lo, s.lo) : s.lo;
        c.solid_hi = any_solid ? glm::max(c.solid_hi, s.hi) : s.hi;
        any_solid = true;
      }
      const glm::uvec3& tri = triangles[t];
      if (tri.x >= positions.size() || tri.y >= positions.size() || tri.z >= positions.size()) {
        bad = true;  // (the renderer rejects such meshes; never culled here)
        continue;
      }
      const glm::dvec3 p[3] = {glm::dvec3(positions[tri.x]), glm::dvec3(positions[tri.y]),
                               glm::dvec3(positions[tri.z])};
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
      c.hidden = FaceCull::None;
    } else if (glm::length(sum) > 1e-9 * double(normals.size())) {
      c.axis = glm::normalize(sum);
      double widest = 0.0;
      for (const glm::dvec3& n : normals)
        widest = std::max(widest, std::acos(std::clamp(glm::dot(n, c.axis), -1.0, 1.0)));
      if (widest < kHalfPi - kFacing) c.half_angle = widest;
    }
    out.push_back(c);
    a = end;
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
  return gamma - spread > kHalfPi + kFacing;                               // every face away from it
}

}  // namespace

namespace {

// Appends chunks to a ChunkDraws, consecutive ones merged into one entry.
class Runs {
 public:
  explicit Runs(ChunkDraws& out) : out_(out) {
    out_.counts.clear();
    out_.offsets.clear();
    out_.triangles = 0;
  }
  ~Runs() { close(); }
  void add(const DrawChunk& c) {
    if (open_ && c.first == end_) {
      end_ += c.count;
      return;
    }
    close();
    first_ = c.first, end_ = c.first + c.count, open_ = true;
  }
  void close() {
    if (!open_) return;
    out_.counts.push_back(int((end_ - first_) * 3));
    out_.offsets.push_back(reinterpret_cast<const void*>(std::uintptr_t(first_) * 3 * sizeof(std::uint32_t)));
    out_.triangles += end_ - first_;
    open_ = false;
  }

 private:
  ChunkDraws& out_;
  std::uint32_t first_ = 0, end_ = 0;
  bool open_ = false;
};

// The facing test looks from the eye point through a perspective projection (w = -z_eye) and a
// modelview that keeps orientation; for anything else it is not made.
bool facing_testable(const glm::dmat4& modelview, const glm::dmat4& projection) {
  const bool perspective = projection[3][3] == 0.0 && projection[2][3] != 0.0;
  return perspective && glm::determinant(glm::dmat3(modelview)) > 0.0;
}

glm::dvec3 eye_of(const glm::dmat4& modelview) {
  return glm::dvec3(glm::inverse(modelview) * glm::dvec4(0.0, 0.0, 0.0, 1.0));
}

// Whether the run's solids lie wholly beyond the near plane (eye distance `near`) and, with a
// section, wholly on its kept side: then their hidden faces are behind their others.
bool solids_whole(const DrawChunk& c, const glm::dmat4& mv, double near, const glm::dvec4& eye_clip) {
  if (c.hidden == FaceCull::None || !std::isfinite(c.solid_lo.x) || !std::isfinite(c.solid_hi.x)) return false;
  const bool section = eye_clip != glm::dvec4(0, 0, 0, 1);
  for (int k = 0; k < 8; ++k) {
    const glm::dvec4 p(k & 1 ? c.solid_hi.x : c.solid_lo.x, k & 2 ? c.solid_hi.y : c.solid_lo.y,
                       k & 4 ? c.solid_hi.z : c.solid_lo.z, 1.0);
    const glm::dvec4 e = mv * p;
    const double size = glm::length(glm::dvec3(e));
    if (!(-e.z > near + kRel * (size + near))) return false;
    if (section && !(glm::dot(eye_clip, e) > kRel * (size + std::abs(eye_clip.w)))) return false;
  }
  return true;
}

}  // namespace

void visible_chunks(const std::vector<DrawChunk>& chunks, const glm::dmat4& modelview, const glm::dmat4& projection,
                    const glm::dvec4& eye_clip, FaceCull cull, ChunkDraws& out) {
  const glm::dmat4 mvp = projection * modelview;
  const glm::dvec3 eye = eye_of(modelview);
  if (!facing_testable(modelview, projection)) cull = FaceCull::None;
  Runs runs(out);
  for (const DrawChunk& c : chunks)
    if (!culled(c, modelview, mvp, eye_clip, eye, cull)) runs.add(c);
}

void visible_sided_chunks(const std::vector<DrawChunk>& chunks, const glm::dmat4& modelview,
                          const glm::dmat4& projection, double near, const glm::dvec4& eye_clip, SidedDraws& out) {
  const glm::dmat4 mvp = projection * modelview;
  const glm::dvec3 eye = eye_of(modelview);
  const bool sided = facing_testable(modelview, projection) && near > 0.0 && std::isfinite(near);
  Runs both(out.both), back(out.cull_back), front(out.cull_front);
  for (const DrawChunk& c : chunks) {
    const FaceCull cull = sided && solids_whole(c, modelview, near, eye_clip) ? c.hidden : FaceCull::None;
    if (culled(c, modelview, mvp, eye_clip, eye, cull)) continue;
    (cull == FaceCull::Back ? back : cull == FaceCull::Front ? front : both).add(c);
  }
}

void draw_chunks(const ChunkDraws& draws) {
  if (draws.counts.empty()) return;
  static_assert(sizeof(GLsizei) == sizeof(int), "GLsizei must be an int");
  glMultiDrawElements(GL_TRIANGLES, draws.counts.data(), GL_UNSIGNED_INT, draws.offsets.data(),
                      GLsizei(draws.offsets.size()));
}

void draw_sided_chunks(const SidedDraws& draws) {
  glDisable(GL_CULL_FACE);
  draw_chunks(draws.both);
  glEnable(GL_CULL_FACE);
  if (!draws.cull_back.counts.empty()) glCullFace(GL_BACK), draw_chunks(draws.cull_back);
  if (!draws.cull_front.counts.empty()) glCullFace(GL_FRONT), draw_chunks(draws.cull_front);
  glDisable(GL_CULL_FACE);
}

}  // namespace ofs

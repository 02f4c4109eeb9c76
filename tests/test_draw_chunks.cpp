// Draw chunks (render/draw_chunks.h): every triangle in exactly one run, inside its run's box
// and normal cone; and a run is skipped only when each of its triangles is certainly dropped by
// GL (outside one side of the frustum, wholly cut away by the section, or facing the culled
// side), checked triangle by triangle with plain math over many seeded cameras, while runs do
// get skipped (a camera looking away, a section through the middle, a sphere's front half).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/mesh_builders.h"
#include "geometry/mesh_order.h"
#include "render/draw_chunks.h"

using namespace ofs;

namespace {

struct Drawn {
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;  // spatial order
};

// A sphere of radius 1 about the origin (a lathe of a half circle, 25,344 triangles), in spatial order.
Drawn sphere() {
  std::vector<glm::dvec2> profile;
  for (int k = 0; k <= 100; ++k) {
    const double a = -M_PI / 2 + M_PI * k / 100;
    profile.push_back({k == 0 || k == 100 ? 0.0 : std::cos(a), std::sin(a)});
  }
  const Mesh m = make_lathe(profile, unit_circle(128));
  Drawn d;
  for (const glm::dvec3& v : m.vertices) d.positions.push_back(glm::vec3(v));
  for (std::uint32_t t : triangle_spatial_order(m.vertices, m.triangles)) d.triangles.push_back(m.triangles[t]);
  return d;
}

glm::dvec3 at(const Drawn& d, std::uint32_t v) { return glm::dvec3(d.positions[v]); }

TEST(DrawChunks, EveryTriangleIsInOneRunInsideItsBoxAndNormalCone) {
  const Drawn d = sphere();
  const std::vector<DrawChunk> chunks = make_draw_chunks(d.positions, d.triangles, 64);
  ASSERT_EQ(chunks.size(), (d.triangles.size() + 63) / 64);
  std::uint32_t next = 0;
  int with_cone = 0;
  for (const DrawChunk& c : chunks) {
    EXPECT_EQ(c.first, next);
    next += c.count;
    if (c.half_angle >= 0.0) ++with_cone;
    for (std::uint32_t t = c.first; t < c.first + c.count; ++t) {
      const glm::uvec3& tri = d.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 p = at(d, tri[k]);
        EXPECT_TRUE(p.x >= c.lo.x && p.y >= c.lo.y && p.z >= c.lo.z && p.x <= c.hi.x && p.y <= c.hi.y && p.z <= c.hi.z);
      }
      const glm::dvec3 n = glm::cross(at(d, tri.y) - at(d, tri.x), at(d, tri.z) - at(d, tri.x));
      if (c.half_angle >= 0.0 && glm::length(n) > 0.0) {
        EXPECT_LE(std::acos(std::clamp(glm::dot(glm::normalize(n), c.axis), -1.0, 1.0)), c.half_angle + 1e-9);
      }
    }
  }
  EXPECT_EQ(next, d.triangles.size());
  EXPECT_GT(with_cone, int(chunks.size()) * 3 / 4) << "runs of a smooth sphere have narrow cones";
}

// Whether GL certainly draws nothing of the triangle (a..c in model space): all corners outside
// one side of the frustum, all cut away, or (FaceCull::Front) facing the eye.
bool dropped(const glm::dvec3 p[3], const glm::dmat4& mv, const glm::dmat4& proj, const glm::dvec4& clip, FaceCull cull,
             const glm::dvec3& eye) {
  bool side[5] = {true, true, true, true, true};
  bool cut = clip != glm::dvec4(0, 0, 0, 1);
  for (int k = 0; k < 3; ++k) {
    const glm::dvec4 e = mv * glm::dvec4(p[k], 1.0), h = proj * e;
    side[0] = side[0] && h.x > h.w;
    side[1] = side[1] && h.x < -h.w;
    side[2] = side[2] && h.y > h.w;
    side[3] = side[3] && h.y < -h.w;
    side[4] = side[4] && h.w < 0.0;
    cut = cut && glm::dot(clip, e) < 0.0;
  }
  for (bool s : side)
    if (s) return true;
  if (cut) return true;
  const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
  if (cull == FaceCull::Front) return glm::dot(n, eye - p[0]) > 0.0;
  if (cull == FaceCull::Back) return glm::dot(n, eye - p[0]) < 0.0;
  return false;
}

TEST(DrawChunks, ARunIsSkippedOnlyWhenEachOfItsTrianglesIsDropped) {
  const Drawn d = sphere();
  const std::vector<DrawChunk> chunks = make_draw_chunks(d.positions, d.triangles, 64);
  std::mt19937 rng(2005);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const glm::dmat4 proj = glm::perspective(glm::radians(45.0), 1.5, 0.1, 100.0);
  std::size_t skipped_total = 0, kept_total = 0;
  for (int trial = 0; trial < 120; ++trial) {
    // (Every tenth eye inside the sphere, within the runs' bounding spheres.)
    const double dist = trial % 10 == 9 ? 0.5 : 1.3 + 4.0 * (u(rng) + 1.0);
    const glm::dvec3 eye = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng))) * dist;
    const glm::dvec3 target = glm::dvec3(u(rng), u(rng), u(rng)) * (trial % 3 == 0 ? 3.0 : 0.5);
    const glm::dmat4 mv = glm::lookAt(eye, target, glm::dvec3(0, 1, 0));
    glm::dvec4 clip(0, 0, 0, 1);
    if (trial % 2 == 1) {  // a section plane through the sphere, as eye_clip_plane makes it
      const glm::dvec3 n = glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
      clip = glm::transpose(glm::inverse(mv)) * glm::dvec4(-n, 0.3 * u(rng));
    }
    const FaceCull cull = trial % 3 == 0 ? FaceCull::None : trial % 3 == 1 ? FaceCull::Front : FaceCull::Back;
    ChunkDraws draws;
    visible_chunks(chunks, mv, proj, clip, cull, draws);
    std::vector<bool> drawn(d.triangles.size(), false);
    for (std::size_t r = 0; r < draws.counts.size(); ++r) {
      ASSERT_EQ(draws.counts[r] % 3, 0);
      const std::size_t first =
          std::size_t(reinterpret_cast<std::uintptr_t>(draws.offsets[r])) / (3 * sizeof(std::uint32_t));
      for (std::size_t t = first; t < first + std::size_t(draws.counts[r] / 3); ++t) drawn[t] = true;
    }
    std::size_t n_drawn = 0;
    for (std::size_t t = 0; t < d.triangles.size(); ++t) {
      n_drawn += drawn[t];
      if (drawn[t]) continue;
      const glm::dvec3 p[3] = {at(d, d.triangles[t].x), at(d, d.triangles[t].y), at(d, d.triangles[t].z)};
      ASSERT_TRUE(dropped(p, mv, proj, clip, cull, eye)) << "trial " << trial << " triangle " << t;
    }
    EXPECT_EQ(n_drawn, draws.triangles);
    skipped_total += d.triangles.size() - n_drawn;
    kept_total += n_drawn;
  }
  EXPECT_GT(skipped_total, kept_total / 4) << "culling must skip runs";

  // The three reasons, each on its own.
  ChunkDraws draws;
  const glm::dmat4 away = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 10), glm::dvec3(0, 1, 0));
  visible_chunks(chunks, away, proj, glm::dvec4(0, 0, 0, 1), FaceCull::None, draws);
  EXPECT_EQ(draws.triangles, 0u) << "behind the eye";
  const glm::dmat4 look = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0, 0, 0), glm::dvec3(0, 1, 0));
  visible_chunks(chunks, look, proj, glm::dvec4(0, 0, 0, 1), FaceCull::None, draws);
  EXPECT_EQ(draws.triangles, d.triangles.size()) << "in full view, nothing culled";
  visible_chunks(chunks, look, proj, glm::dvec4(0, 0, 0, 1), FaceCull::Front, draws);
  // The cap within ~65 degrees of the view axis, less the runs whose cones reach past it.
  EXPECT_LT(draws.triangles, d.triangles.size() * 9 / 10) << "the front half of the sphere, facing the eye";
  EXPECT_GT(draws.triangles, d.triangles.size() / 3);
  // An orthographic projection (no eye point): no facing test, nothing culled in full view.
  visible_chunks(chunks, look, glm::ortho(-3.0, 3.0, -2.0, 2.0, 0.1, 100.0), glm::dvec4(0, 0, 0, 1), FaceCull::Front,
                 draws);
  EXPECT_EQ(draws.triangles, d.triangles.size());
  const glm::dvec4 half = glm::transpose(glm::inverse(look)) * glm::dvec4(-1.0, 0.0, 0.0, 0.0);  // x > 0 cut away
  visible_chunks(chunks, look, proj, half, FaceCull::None, draws);
  EXPECT_LT(draws.triangles, d.triangles.size() * 3 / 4) << "the cut-away half";
  EXPECT_GT(draws.triangles, d.triangles.size() / 3);
}

// Runs over solids (DrawChunk::hidden): cut where the hidden side changes, each with its
// solids' box; a two-sided draw culls a run's hidden side only when every corner of that box is
// beyond the near plane (so the eye is outside it and none of it is clipped) and, with a
// section, on the kept side; and the runs of a solid seen from outside then leave out its far
// half.
TEST(DrawChunks, ASolidsHiddenSideIsCulledOnlyFromOutsideItAndWholeInView) {
  Drawn d = sphere();
  const std::size_t n = d.triangles.size();
  // The same sphere turned inside out and moved to x = 3 (a cavity's shell: its front faces hidden).
  for (std::size_t t = 0; t < n; ++t) {
    glm::uvec3 tri = d.triangles[t];
    std::swap(tri.y, tri.z);
    d.triangles.push_back(tri + glm::uvec3(std::uint32_t(d.positions.size())));
  }
  const std::size_t nv = d.positions.size();
  for (std::size_t v = 0; v < nv; ++v) d.positions.push_back(d.positions[v] + glm::vec3(3, 0, 0));
  const std::vector<DrawSolid> solids = {{{-1, -1, -1}, {1, 1, 1}, FaceCull::Back},
                                         {{2, -1, -1}, {4, 1, 1}, FaceCull::Front}};
  std::vector<std::uint32_t> solid_of(2 * n);
  for (std::size_t t = 0; t < 2 * n; ++t) solid_of[t] = t < n ? 0 : 1;
  solid_of[5] = kNoSolid;  // one triangle of the first sphere on no solid: its run is two-sided
  const std::vector<DrawChunk> chunks = make_draw_chunks(d.positions, d.triangles, 64, solid_of, solids);
  for (const DrawChunk& c : chunks) {
    for (std::uint32_t t = c.first; t < c.first + c.count; ++t) {
      const FaceCull side = solid_of[t] == kNoSolid ? FaceCull::None : solids[solid_of[t]].hidden;
      ASSERT_EQ(c.hidden, side) << "a run never mixes sides";
    }
    if (c.hidden == FaceCull::Back) {
      EXPECT_EQ(c.solid_hi, glm::dvec3(1, 1, 1));
    }
    if (c.hidden == FaceCull::Front) {
      EXPECT_EQ(c.solid_lo, glm::dvec3(2, -1, -1));
    }
  }
  EXPECT_EQ(chunks[0].count, 5u);
  EXPECT_EQ(chunks[1].count, 1u);
  EXPECT_EQ(chunks[1].hidden, FaceCull::None);

  const glm::dmat4 proj = glm::perspective(glm::radians(45.0), 1.5, 0.1, 100.0);
  auto count = [](const ChunkDraws& c) { return c.triangles; };
  auto sided = [&](const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec4& clip, double near = 0.1) {
    SidedDraws out;
    visible_sided_chunks(chunks, glm::lookAt(eye, target, glm::dvec3(0, 1, 0)), proj, near, clip, out);
    return out;
  };
  const glm::dvec4 keep_all(0, 0, 0, 1);
  // From outside both, both whole in view: each culls its hidden side, and the facing test
  // leaves out the runs wholly on that side (the far half of each: the inside-out sphere's far
  // half faces the eye); only the run of the lone triangle draws both faces.
  SidedDraws far = sided({1.5, 0, 12}, {1.5, 0, 0}, keep_all);
  EXPECT_EQ(count(far.both), 1u) << "the run of the lone triangle";
  EXPECT_GT(count(far.cull_back), n / 3);
  EXPECT_LT(count(far.cull_back), n * 3 / 4);
  EXPECT_GT(count(far.cull_front), n / 3);
  EXPECT_LT(count(far.cull_front), n * 3 / 4);
  // The eye inside the first sphere: its faces all drawn, both sides.
  SidedDraws inside = sided({0, 0, 0.5}, {0, 0, -1}, keep_all);
  EXPECT_EQ(count(inside.cull_back), 0u);
  // Outside its box, but the near plane reaching into it (a far near plane): not culled.
  SidedDraws clipped = sided({0, 0, 1.5}, {0, 0, 0}, keep_all, 0.6);
  EXPECT_EQ(count(clipped.cull_back), 0u);
  SidedDraws unclipped = sided({0, 0, 1.5}, {0, 0, 0}, keep_all, 0.4);
  EXPECT_GT(count(unclipped.cull_back), 0u);
  // A section through the first sphere (x > 0.5 cut away, in eye space): its inside shows, so
  // it is drawn two-sided; the second lies beyond the cut and is culled by it.
  const glm::dmat4 look = glm::lookAt(glm::dvec3(1.5, 0, 12), glm::dvec3(1.5, 0, 0), glm::dvec3(0, 1, 0));
  const glm::dvec4 cut = glm::transpose(glm::inverse(look)) * glm::dvec4(-1.0, 0.0, 0.0, 0.5);
  SidedDraws sectioned = sided({1.5, 0, 12}, {1.5, 0, 0}, cut);
  EXPECT_EQ(count(sectioned.cull_back), 0u);
  EXPECT_EQ(count(sectioned.cull_front), 0u);
  EXPECT_GT(count(sectioned.both), n / 3);
  // A section that keeps both whole: culled as without it.
  const glm::dvec4 aside = glm::transpose(glm::inverse(look)) * glm::dvec4(-1.0, 0.0, 0.0, 5.0);
  SidedDraws kept = sided({1.5, 0, 12}, {1.5, 0, 0}, aside);
  EXPECT_EQ(count(kept.cull_back), count(far.cull_back));
  EXPECT_EQ(count(kept.cull_front), count(far.cull_front));
  // An orthographic projection: everything two-sided.
  SidedDraws ortho;
  visible_sided_chunks(chunks, look, glm::ortho(-6.0, 6.0, -4.0, 4.0, 0.1, 100.0), 0.1, keep_all, ortho);
  EXPECT_EQ(count(ortho.both), 2 * n);
}

}  // namespace

// The upload's vertex numbering (geometry/mesh_order.h vertices_by_first_use): a permutation in
// which, walking the triangles in draw order, each vertex met for the first time gets the next
// number; unused vertices follow in their order; indices out of range are ignored.
TEST(VerticesByFirstUse, NumbersVerticesInTheOrderTheDrawFirstUsesThem) {
  std::vector<glm::dvec2> profile;
  for (int k = 0; k <= 20; ++k) {
    const double a = -M_PI / 2 + M_PI * k / 20;
    profile.push_back({k == 0 || k == 20 ? 0.0 : std::cos(a), std::sin(a)});
  }
  Mesh m = make_lathe(profile, unit_circle(24));
  const std::uint32_t n = std::uint32_t(m.vertices.size()) + 2;  // two vertices no triangle uses
  m.triangles.push_back({0, 1, n + 5});                          // and a corner out of range
  const std::vector<std::uint32_t> order = triangle_spatial_order(m.vertices, m.triangles);
  const std::vector<std::uint32_t> r = vertices_by_first_use(m.triangles, order, n);
  ASSERT_EQ(r.size(), n);
  std::vector<char> hit(n, 0);
  for (std::uint32_t v : r) {
    ASSERT_LT(v, n);
    EXPECT_FALSE(hit[v]) << "a permutation";
    hit[v] = 1;
  }
  std::uint32_t next = 0;
  std::vector<char> seen(n, 0);
  for (std::uint32_t t : order)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = m.triangles[t][c];
      if (v >= n || seen[v]) continue;
      seen[v] = 1;
      EXPECT_EQ(r[v], next++) << "vertex " << v;
    }
  EXPECT_EQ(r[n - 2], next);
  EXPECT_EQ(r[n - 1], next + 1);
}

// Property test: classify agrees with an independent exact reference on >= 2000 seeded random
// translations of random small convex meshes (boxes, tetrahedra, octahedra on a dyadic grid, so
// that coplanar faces, touching edges and vertex contacts are frequent).
//
// The reference (CGAL Epeck, exact constructions, no code shared with geometry/exact_*): for
// convex closed parts M and P, C = M n P is the convex hull of the vertices of each inside the
// other plus the edge-triangle intersection points; they touch iff C is non-empty, and their
// interiors overlap iff the centroid of those points is strictly inside both (it lies in the
// relative interior of C, which is interior to both exactly when C is 3-dimensional).
// Seed: OFS_PROPERTY_SEED in the environment, printed on failure.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cstdlib>
#include <map>
#include <random>

#include "geometry/exact.h"
#include "test_exact_meshes.h"

using namespace ofs;
using namespace ofs::test;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using P3 = K::Point_3;

struct Convex {
  std::vector<P3> verts;
  std::vector<K::Triangle_3> tris;
  std::vector<K::Plane_3> planes;
  std::vector<K::Segment_3> edges;
};

Convex to_convex(const Mesh& m, glm::dvec3 t) {
  Convex c;
  const K::Vector_3 off(t.x, t.y, t.z);
  for (const auto& v : m.vertices) c.verts.push_back(P3(v.x, v.y, v.z) + off);
  std::set<std::pair<unsigned, unsigned>> seen;
  for (const auto& tr : m.triangles) {
    c.tris.emplace_back(c.verts[tr.x], c.verts[tr.y], c.verts[tr.z]);
    c.planes.emplace_back(c.verts[tr.x], c.verts[tr.y], c.verts[tr.z]);
    const unsigned idx[3] = {tr.x, tr.y, tr.z};
    for (int k = 0; k < 3; ++k) {
      unsigned a = idx[k], b = idx[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      if (seen.insert({a, b}).second) c.edges.emplace_back(c.verts[a], c.verts[b]);
    }
  }
  return c;
}

bool inside_closed(const Convex& c, const P3& p) {
  for (const auto& pl : c.planes)
    if (pl.oriented_side(p) == CGAL::ON_POSITIVE_SIDE) return false;
  return true;
}
bool inside_open(const Convex& c, const P3& p) {
  for (const auto& pl : c.planes)
    if (pl.oriented_side(p) != CGAL::ON_NEGATIVE_SIDE) return false;
  return true;
}

void edge_face_points(const Convex& a, const Convex& b, std::vector<P3>& out) {
  for (const auto& e : a.edges)
    for (const auto& f : b.tris) {
      if (!CGAL::do_intersect(e, f)) continue;
      const auto res = CGAL::intersection(e, f);
      if (!res) continue;
      if (const P3* p = boost::get<P3>(&*res)) out.push_back(*p);
      else if (const K::Segment_3* s = boost::get<K::Segment_3>(&*res)) {
        out.push_back(s->source());
        out.push_back(s->target());
      }
    }
}

Relation reference(const Convex& m, const std::vector<Convex>& statics) {
  bool touch = false;
  for (const Convex& p : statics) {
    std::vector<P3> pts;
    for (const auto& v : m.verts)
      if (inside_closed(p, v)) pts.push_back(v);
    for (const auto& v : p.verts)
      if (inside_closed(m, v)) pts.push_back(v);
    edge_face_points(m, p, pts);
    edge_face_points(p, m, pts);
    if (pts.empty()) continue;
    touch = true;
    K::FT x = 0, y = 0, z = 0;
    for (const auto& q : pts) x += q.x(), y += q.y(), z += q.z();
    const K::FT n = static_cast<int>(pts.size());
    const P3 centroid(x / n, y / n, z / n);
    if (inside_open(m, centroid) && inside_open(p, centroid)) return Relation::Penetrating;
  }
  return touch ? Relation::Contact : Relation::Separate;
}

double grid(std::mt19937& rng, int lo, int hi, double step) {
  return std::uniform_int_distribution<int>(lo, hi)(rng) * step;
}

Mesh random_shape(std::mt19937& rng) {
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  if (kind == 0) {
    glm::dvec3 lo(grid(rng, -4, 2, 0.25), grid(rng, -4, 2, 0.25), grid(rng, -4, 2, 0.25));
    glm::dvec3 sz(grid(rng, 1, 6, 0.25), grid(rng, 1, 6, 0.25), grid(rng, 1, 6, 0.25));
    return box_mesh(lo, lo + sz);
  }
  if (kind == 1) {
    for (;;) {
      glm::dvec3 p[4];
      for (auto& v : p) v = {grid(rng, -4, 4, 0.25), grid(rng, -4, 4, 0.25), grid(rng, -4, 4, 0.25)};
      const double vol = glm::dot(glm::cross(p[1] - p[0], p[2] - p[0]), p[3] - p[0]);
      if (std::abs(vol) > 0.05) return tetra_mesh(p[0], p[1], p[2], p[3]);
    }
  }
  return octahedron_mesh({grid(rng, -3, 3, 0.25), grid(rng, -3, 3, 0.25), grid(rng, -3, 3, 0.25)},
                         grid(rng, 1, 4, 0.25));
}

}  // namespace

TEST(ExactProperty, RandomConvexMeshesAgreeWithEpeckReference) {
  unsigned seed = 20240601u;
  if (const char* env = std::getenv("OFS_PROPERTY_SEED")) seed = static_cast<unsigned>(std::strtoul(env, nullptr, 10));
  std::mt19937 rng(seed);
  std::map<Relation, int> counts;
  int trials = 0;
  for (int scene_i = 0; scene_i < 1000 && !HasFailure(); ++scene_i) {
    const int nstat = std::uniform_int_distribution<int>(1, 2)(rng);
    std::vector<Mesh> statics;
    for (int i = 0; i < nstat; ++i) statics.push_back(random_shape(rng));
    const Mesh mover = random_shape(rng);
    std::vector<Part> parts;
    for (int i = 0; i < nstat; ++i) parts.push_back(make_part("s" + std::to_string(i), statics[i]));
    parts.push_back(make_part("m", mover));
    Scene s = make_scene(parts);
    ExactStatic st(s, all_but(s, s.parts.size() - 1));
    ExactMover mv(s.parts.back());
    for (int k = 0; k < 9; ++k) {
      // Near contact: t on the 1/8 grid within the range where the bounding boxes overlap.
      const Bounds sb = s.bounds();
      const Bounds mb = s.part_bounds(s.parts.size() - 1);
      glm::dvec3 t;
      for (int c = 0; c < 3; ++c) {
        const int lo = static_cast<int>(std::floor((sb.min[c] - mb.max[c]) * 8));
        const int hi = static_cast<int>(std::ceil((sb.max[c] - mb.min[c]) * 8));
        t[c] = grid(rng, lo, hi, 0.125);
        if (k % 2) t[c] = std::round(t[c] * 4) / 4;  // the shapes' own grid: more exact contacts
      }
      const int jitter = std::uniform_int_distribution<int>(0, 7)(rng);
      if (jitter == 0) t.x += std::ldexp(1.0, -40);
      if (jitter == 1) t.y -= std::ldexp(1.0, -40);
      if (jitter == 2) t.z += 1e-12;
      std::vector<Convex> refs;
      for (const auto& m : statics) refs.push_back(to_convex(m, {0, 0, 0}));
      const Relation want = reference(to_convex(mover, t), refs);
      const Relation got = classify(mv, t, st);
      ++trials;
      ++counts[want];
      ASSERT_EQ(got, want) << "seed " << seed << " scene " << scene_i << " trial " << k << " t=("
                           << t.x << ", " << t.y << ", " << t.z << ") want " << to_string(want)
                           << " got " << to_string(got);
    }
  }
  EXPECT_GE(trials, 2000);
  std::printf("property: %d trials, separate %d, contact %d, penetrating %d (seed %u)\n", trials,
              counts[Relation::Separate], counts[Relation::Contact], counts[Relation::Penetrating], seed);
  EXPECT_GE(counts[Relation::Contact], 300) << "seed " << seed;
  EXPECT_GE(counts[Relation::Penetrating], 500) << "seed " << seed;
}

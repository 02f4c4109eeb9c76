// Issue 15 part 2: the live clearance (src/core/clearance.h) against closed-form distances: a
// sphere over a plane, box to box, a shaft in a bore at a known offset; contact reads 0 and a
// stored press fit its depth, negated; a drag reports it per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry/builtin/params.h"
#include "geometry/mesh_builders.h"
#include "geometry/tolerance.h"
#include "src/core/clearance.h"
#include "tests/drag_harness.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

Part part_of(const std::string& name, Mesh mesh) {
  Part p;
  p.name = name;
  p.mesh = std::move(mesh);
  return p;
}

Scene two_parts(Mesh fixed, Mesh moving) {
  Scene s;
  s.parts.push_back(part_of("fixed", std::move(fixed)));
  s.parts.push_back(part_of("moving", std::move(moving)));
  s.finalize();
  return s;
}

Clearance clearance_of(const Scene& s, std::size_t mover, const glm::dvec3& t, double tolerance = 0.0) {
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != mover) others.push_back(i);
  ExactStatic st(s, others);
  st.set_tolerance(tolerance);
  const auto c = clearance_at(s, ExactMover(s.parts[mover]), t, st, tolerance, false);
  EXPECT_TRUE(c);
  return c ? *c : Clearance{};
}

}  // namespace

TEST(Clearance, ASphereOverAPlaneIsItsLowestVertexHeight) {
  // A lathe sphere (its poles are vertices) of radius 0.1 over the top y = 0 of a box.
  std::vector<glm::dvec2> profile;
  for (int k = 0; k <= 16; ++k) {
    const double a = M_PI * k / 16;
    profile.push_back({k == 0 || k == 16 ? 0.0 : 0.1 * std::sin(a), -0.1 * std::cos(a)});
  }
  Scene s = two_parts(make_box({-1, -0.1, -1}, {1, 0, 1}), make_lathe(profile, unit_circle(24)));
  // The builders put vertices on the 2^-32 m grid: the south pole is at -snap(0.1).
  double pole = INFINITY;
  for (const glm::dvec3& v : s.parts[1].mesh.vertices) pole = std::min(pole, v.y);
  for (double h : {0.5, 0.1 + 1e-3, 0.1 + 1e-9}) {
    const glm::dvec3 t{0.3, h, 0.1};
    const Clearance c = clearance_of(s, 1, t);
    EXPECT_NEAR(c.distance, t.y + pole, 1e-15) << h;
    EXPECT_EQ(c.part, 0u);
    EXPECT_EQ(c.moved_feature, ClosestFeature::Vertex);
    EXPECT_EQ(c.other_feature, ClosestFeature::Face);
    EXPECT_NEAR(c.on_other.y, 0.0, 1e-15);
  }
  EXPECT_EQ(clearance_of(s, 1, {0.3, -pole, 0.1}).distance, 0.0);  // resting on it: exactly 0
}

TEST(Clearance, BoxToBoxAcrossAnEdgeIsTheDiagonalOfTheGaps) {
  Scene s = two_parts(make_box({0, 0, 0}, {1, 1, 1}), make_box({0, 0, 0}, {1, 1, 1}));
  const Clearance c = clearance_of(s, 1, {1.5, 1.2, 0.3});  // gaps 0.5 (x) and 0.2 (y), z overlapping
  EXPECT_NEAR(c.distance, std::sqrt(0.5 * 0.5 + 0.2 * 0.2), 1e-15);
  EXPECT_EQ(c.moved_feature, ClosestFeature::Edge);
  EXPECT_EQ(c.other_feature, ClosestFeature::Edge);
  const Clearance corner = clearance_of(s, 1, {1.5, 1.2, 1.4});  // corner to corner
  EXPECT_NEAR(corner.distance, std::sqrt(0.25 + 0.04 + 0.16), 1e-15);
  EXPECT_EQ(corner.moved_feature, ClosestFeature::Vertex);
  EXPECT_EQ(corner.other_feature, ClosestFeature::Vertex);
  const Clearance face = clearance_of(s, 1, {0.25, 1.125, 0.5});  // straight above
  EXPECT_EQ(face.distance, 0.125);
  EXPECT_EQ(face.moved_feature, ClosestFeature::Face);
  EXPECT_EQ(face.other_feature, ClosestFeature::Face);
}

TEST(Clearance, AShaftInItsBoreOffAxisIsTheApothemGapLessTheOffset) {
  // bolt-plate-loose: the 48-gon shaft (radius r) in the 48-gon hole (radius 1.01 r) of the same
  // circle, lifted 2 mm off its seat (the head clear of the plate) and moved by d along +x: the
  // walls facing +x within 3.75 degrees are the nearest, (R - r - d) cos(pi/48) apart, face to
  // face. (The builders put the walls' vertices on the 2^-32 m grid: the closed form of the
  // polygons as built is the apothem gap of their first wall, from its vertices.)
  using namespace builtin;
  Scene s = make_builtin_scene("bolt-plate-loose");
  const std::size_t bolt = s.part_index("bolt");
  const glm::dvec3 seated{kHoleX - kBoltStartX, -kShaftLength + 0.002, kHoleZ - kBoltStartZ};
  // The polygons as built: wall k from vertex k to k+1 of the circle at the radius, each
  // coordinate snapped; the gap is the least distance between the walls of the two rings in the
  // (x, z) plane (the walls are vertical), over each pair of neighbouring walls.
  const UnitCircle circle = unit_circle(48);
  auto ring = [&](double r, double dx) {
    std::vector<glm::dvec2> v;
    for (const glm::dvec2& u : circle.dir) v.push_back({snap_to_grid(r * u.x) + dx, snap_to_grid(r * u.y)});
    return v;
  };
  auto point_segment = [](glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 e = b - a;
    const double u = std::clamp(glm::dot(p - a, e) / glm::dot(e, e), 0.0, 1.0);
    return glm::length(p - (a + u * e));
  };
  auto ring_gap = [&](double d) {
    const auto hole = ring(kLooseHoleRadius, 0.0), shaft = ring(kBoltRadius, d);
    const std::size_t n = hole.size();
    double best = INFINITY;
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j : {(k + n - 1) % n, k, (k + 1) % n}) {
        const glm::dvec2 h0 = hole[j], h1 = hole[(j + 1) % n], s0 = shaft[k], s1 = shaft[(k + 1) % n];
        best = std::min({best, point_segment(s0, h0, h1), point_segment(s1, h0, h1), point_segment(h0, s0, s1),
                         point_segment(h1, s0, s1)});
      }
    return best;
  };
  for (double d : {0.0, 1e-5, 3e-5}) {
    const Clearance c = clearance_of(s, bolt, seated + glm::dvec3(d, 0, 0));
    EXPECT_NEAR(c.distance, ring_gap(d), 1e-15) << d;
    EXPECT_NEAR(c.distance, (kLooseHoleRadius - kBoltRadius - d) * std::cos(M_PI / 48), 5e-10) << d;
    EXPECT_EQ(s.parts[c.part].name, "plate");
    EXPECT_EQ(c.moved_feature, ClosestFeature::Face);
    EXPECT_EQ(c.other_feature, ClosestFeature::Face);
  }
  // Seated in the zero-clearance plate: in contact, exactly 0.
  Scene tight = make_builtin_scene("bolt-plate");
  EXPECT_EQ(clearance_of(tight, tight.part_index("bolt"), {kHoleX - kBoltStartX, -kShaftLength, kHoleZ - kBoltStartZ})
                .distance,
            0.0);
}

TEST(Clearance, AStoredPressFitReadsItsDepthNegated) {
  Scene s = make_builtin_scene("turned-pin-stored");
  const std::size_t pin = s.part_index("pin");
  const double eps = default_tolerance(s);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != pin) others.push_back(i);
  ExactStatic st(s, others);
  st.set_tolerance(eps);
  const ExactMover mv(s.parts[pin]);
  const std::vector<PartContact> stored = allow_stored_interference(mv, s.parts[pin].translation, st, eps);
  ASSERT_EQ(stored.size(), 1u);
  const auto c = clearance_at(s, mv, s.parts[pin].translation, st, eps, true);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->distance, -stored[0].depth);
  EXPECT_EQ(s.parts[c->part].name, "block");
  EXPECT_LT(c->distance, -eps);
}

TEST(Clearance, ADragReportsItEveryStep) {
  // The blocks of Figure 1: P dragged off s onto t; with DragOptions::clearance every step
  // has one, 0 while P rests on something, and it names the part.
  Scene s = make_builtin_scene("blocks");
  GlContext::shared_headless();
  Renderer renderer(s);
  const Camera cam = look_at({0, 3, 3}, {0, 0.6, 0});
  const Viewport vp{800, 600};
  DragOptions o;
  o.technique = parse_technique("ofs");
  o.clearance = true;
  DragSession session(s, renderer, s.part_index("P"), cam, vp, pixel_of(cam, vp, {0.4, 1.2, 0.0}), o);
  const glm::dvec2 to = pixel_of(cam, vp, {-0.6, 1.2, 0.0});
  const glm::dvec2 from = pixel_of(cam, vp, {0.4, 1.2, 0.0});
  for (int k = 1; k <= 20; ++k) {
    const DragStep st = session.update(glm::round(from + (to - from) * (k / 20.0)));
    ASSERT_TRUE(st.clearance) << k;
    EXPECT_GE(st.clearance->distance, 0.0);
    EXPECT_EQ(s.parts[st.clearance->part].name, "background");
    if (st.relation == Relation::Contact) {
      EXPECT_EQ(st.clearance->distance, 0.0);
    }
    EXPECT_GT(st.timings.clearance_ms, 0.0);
  }
}

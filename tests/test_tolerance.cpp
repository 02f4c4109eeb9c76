// The contact tolerance (geometry/tolerance.h, geometry/exact/exact.h) and stored interference:
// float32 parts resting on faces turned off every axis are in Contact (at tolerance 0 their
// rounding makes them Penetrating), stay in contact when slid and snapped, and penetrate once
// deeper than the tolerance; the degenerate cases first (flush, touching edges, zero
// clearance, exactly eps deep); a separately tessellated shaft stored interfering in its bore
// can be pulled out along its axis and pushed back to exactly the stored pose, but not sideways.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/builtin/params.h"
#include "geometry/builtin/scenes.h"
#include "geometry/builtin/turned.h"
#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/tolerance.h"
#include "test_exact_meshes.h"

using namespace ofs;
using namespace ofs::test;

namespace {

const Mesh kFloor = box_mesh({-2, -1, -2}, {2, 0, 2});
const Mesh kCube = box_mesh({0, 0, 0}, {1, 1, 1});

Relation classify_at(const Mesh& mover, const std::vector<Mesh>& statics, const glm::dvec3& t, double eps) {
  std::vector<Part> parts{make_part("m", mover)};
  for (std::size_t i = 0; i < statics.size(); ++i) parts.push_back(make_part("s" + std::to_string(i), statics[i]));
  Scene s = make_scene(parts);
  ExactStatic st(s, all_but(s, 0));
  st.set_tolerance(eps);
  return classify(ExactMover(s.parts[0]), t, st);
}

struct Turned {
  Scene scene;
  TurnedFitInfo info;
  double eps = 0.0;
  std::unique_ptr<ExactStatic> statics;  // everything but the pin
  std::unique_ptr<ExactMover> pin;
};

Turned turned(const TurnedFitParams& p) {
  Turned t;
  t.scene = make_turned_fit(p, &t.info);
  t.eps = default_tolerance(t.scene);
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < t.scene.parts.size(); ++i)
    if (t.scene.parts[i].name != "pin") others.push_back(i);
  t.statics = std::make_unique<ExactStatic>(t.scene, others);
  t.statics->set_tolerance(t.eps);
  t.pin = std::make_unique<ExactMover>(t.scene.parts[t.scene.part_index("pin")]);
  return t;
}

// The lowest signed height of the pin's vertices over the block's top plane (world, doubles).
double lowest_over_top(const Turned& t, const glm::dvec3& translation) {
  const Part& pin = t.scene.parts[t.scene.part_index("pin")];
  double lo = HUGE_VAL;
  for (std::size_t i = 0; i < pin.mesh.vertices.size(); ++i)
    lo = std::min(lo, glm::dot(pin.world_vertex(i) + translation - t.info.hole_top, t.info.axis));
  return lo;
}

}  // namespace

// ---- the definition, degenerate cases first ----

TEST(Tolerance, ZeroIsExactContact) {
  // eps = 0 is today's behaviour: flush is Contact, 1e-12 deeper is Penetrating.
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, 0, 0}, 0.0), Relation::Contact);
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, -1e-12, 0}, 0.0), Relation::Penetrating);
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, 1e-12, 0}, 0.0), Relation::Separate);
}

TEST(Tolerance, FlushTouchingAndShallowAreContactDeeperIsPenetrating) {
  const double eps = 1e-6;
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, 0, 0}, eps), Relation::Contact);        // flush
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, 1e-9, 0}, eps), Relation::Separate);    // a gap stays a gap
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, -0.5e-6, 0}, eps), Relation::Contact);  // within eps
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, -eps, 0}, eps), Relation::Contact);     // exactly eps deep
  EXPECT_EQ(classify_at(kCube, {kFloor}, {0, -1.01e-6, 0}, eps), Relation::Penetrating);
  // Edge on edge, pushed in diagonally by less and by more than eps on each axis.
  const Mesh wall = box_mesh({1, 1, -2}, {2, 3, 2});
  EXPECT_EQ(classify_at(kCube, {wall}, {0, 0, 0}, eps), Relation::Contact);
  EXPECT_EQ(classify_at(kCube, {wall}, {0.9e-6, 0.9e-6, 0}, eps), Relation::Contact);
  EXPECT_EQ(classify_at(kCube, {wall}, {1.1e-6, 1.1e-6, 0}, eps), Relation::Penetrating);
  // The octahedron sunk to its equator has no crossing at all (rule 3): any eps below its
  // depth keeps it Penetrating.
  EXPECT_EQ(classify_at(octahedron_mesh({0, 0, 0}, 1.0), {kFloor}, {0, 0, 0}, eps), Relation::Penetrating);
}

TEST(Tolerance, ZeroClearanceShaftStaysContact) {
  // A zero-clearance fit is Contact at every tolerance; a sideways push deeper than eps is not.
  Scene s = make_builtin_scene("bolt-plate");
  ExactStatic st(s, {s.part_index("plate")});
  ExactMover bolt(s.parts[s.part_index("bolt")]);
  const glm::dvec3 seated{builtin::kHoleX - builtin::kBoltStartX, -builtin::kShaftLength,
                          builtin::kHoleZ - builtin::kBoltStartZ};
  for (double eps : {0.0, 1e-9, 1e-6}) {
    st.set_tolerance(eps);
    EXPECT_EQ(classify(bolt, seated, st), Relation::Contact) << "tolerance " << eps;
  }
  st.set_tolerance(1e-6);
  EXPECT_EQ(classify(bolt, seated + glm::dvec3(0.5e-6, 0, 0), st), Relation::Contact);
  EXPECT_EQ(classify(bolt, seated + glm::dvec3(3e-6, 0, 0), st), Relation::Penetrating);
}

TEST(Tolerance, DefaultComesFromTheData) {
  EXPECT_EQ(default_tolerance(make_builtin_scene("bolt-plate")), 0.0);
  Scene f = make_turned_fit({});
  EXPECT_TRUE(f.float32_data);
  const double eps = default_tolerance(f);
  EXPECT_GT(eps, 0.0);
  EXPECT_LT(eps, 1e-7);  // a few float32 ulps of ~0.05 m
  f.deflection = 1e-4;
  EXPECT_EQ(default_tolerance(f), 1e-4);
  EXPECT_EQ(float32_ulp(1.0), std::ldexp(1.0, -23));
  EXPECT_THROW(ExactStatic(f, {0}).set_tolerance(-1.0), Error);
}

// ---- float32 data turned off every axis ----

class TurnedRest : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(TurnedRest, FloatRoundedRestIsContactAndSlides) {
  auto [deg, clearance] = GetParam();
  TurnedFitParams p;
  p.turn_deg = deg;
  p.clearance = clearance;
  p.turn_axis = {0.3, 0.2 + deg / 200.0, 0.9};
  Turned t = turned(p);
  const glm::dvec3 zero(0.0);
  // Today's behaviour: the float32 rounding of the pin's tip and the block's tilted top makes
  // the stored rest pose penetrate at tolerance 0.
  ExactStatic exact0(t.scene, {t.scene.part_index("block")});
  const Relation at0 = classify(*t.pin, zero, exact0);
  EXPECT_NE(at0, Relation::Separate);
  EXPECT_EQ(classify(*t.pin, zero, *t.statics), Relation::Contact) << "tolerance " << t.eps;
  // Slide along the tilted top, toward the hole's side and across: nothing blocks until the
  // chamfered mouth (FirstPenetration), and the slid pose is still in contact.
  const glm::dvec3 across = t.info.rotation * glm::dvec3(0.0, 0.0, 1.0);
  Impact slide = time_of_impact(*t.pin, zero, across, 0.0, 0.01, *t.statics, ImpactUntil::FirstPenetration);
  EXPECT_FALSE(slide.hit) << "blocked at s = " << slide.s;
  const glm::dvec3 slid = 0.01 * across;
  EXPECT_EQ(classify(*t.pin, slid, *t.statics), Relation::Contact);
  // Lifted off by 1e-5 and snapped back down the axis: lands on the top within the tolerance
  // (never hovering, never deeper than eps |n|_1 <= eps sqrt(3)).
  const glm::dvec3 lifted = slid + 1e-5 * t.info.axis;
  EXPECT_EQ(classify(*t.pin, lifted, *t.statics), Relation::Separate);
  Impact snap = time_of_impact(*t.pin, lifted, -t.info.axis, 0.0, 1.0, *t.statics, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(snap.hit);
  EXPECT_EQ(snap.relation, Relation::Contact);
  const double h = lowest_over_top(t, snap.translation);
  EXPECT_LE(h, 1e-9);
  EXPECT_GE(h, -std::sqrt(3.0) * t.eps - 1e-9);
  // Deeper than the tolerance along the axis: Penetrating.
  EXPECT_EQ(classify(*t.pin, snap.translation - 20.0 * t.eps * t.info.axis, *t.statics), Relation::Penetrating);
}

INSTANTIATE_TEST_SUITE_P(Turns, TurnedRest,
                         ::testing::Combine(::testing::Values(20.0, 35.0, 61.0),
                                            ::testing::Values(0.001, 0.003, 0.005)));

// ---- stored interference ----

TEST(StoredInterference, SeparatelyTessellatedShaftPullsOutAndBack) {
  TurnedFitParams p;
  p.clearance = -0.004, p.hole_segments = 24, p.pin_segments = 17, p.seated = true, p.wall = true;
  p.chamfer = false;
  Turned t = turned(p);
  const glm::dvec3 zero(0.0);
  // As stored, the 17-gon crosses the 24-gon: Penetrating even with the tolerance.
  ASSERT_EQ(classify(*t.pin, zero, *t.statics), Relation::Penetrating);
  const std::vector<PartContact> stored = allow_stored_interference(*t.pin, zero, *t.statics, t.eps);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(t.scene.parts[stored[0].scene_part].name, "block");
  // The 17-gon's vertices (radius r) reach past the 24-gon's edges (at hole_r cos(pi/24)): the
  // max-norm depth is at most that radial overlap and well above eps.
  const double overlap = t.info.pin_radius - t.info.hole_radius * std::cos(M_PI / 24);
  EXPECT_GT(stored[0].depth, 10 * t.eps);
  EXPECT_LE(stored[0].depth, overlap * (1 + 1e-9));
  EXPECT_NE(classify(*t.pin, zero, *t.statics), Relation::Penetrating);
  // Pulled out along the axis: nothing blocks (the head leaves the top, the shaft its bore).
  const double out = t.info.shaft_length + 0.01;
  Impact pull = time_of_impact(*t.pin, zero, t.info.axis, 0.0, out, *t.statics, ImpactUntil::FirstPenetration);
  EXPECT_FALSE(pull.hit) << "blocked at " << pull.s;
  const glm::dvec3 outside = out * t.info.axis;
  EXPECT_EQ(classify(*t.pin, outside, *t.statics), Relation::Separate);
  // Pushed back along the axis to exactly the stored pose: never blocked before it.
  Impact push = time_of_impact(*t.pin, outside, -t.info.axis, 0.0, out, *t.statics, ImpactUntil::FirstPenetration);
  EXPECT_TRUE(!push.hit || push.s >= out) << "blocked at " << push.s << " of " << out;
  EXPECT_NE(classify(*t.pin, zero, *t.statics), Relation::Penetrating);
  // Sideways from the stored pose: blocked once some pair goes deeper than the stored depth
  // (the allowance is the part pair's deepest pair, so the shallower side has that much play).
  for (const glm::dvec3 side : {t.info.rotation * glm::dvec3(1, 0, 0), t.info.rotation * glm::dvec3(0, 0, 1)}) {
    Impact sw = time_of_impact(*t.pin, zero, side, 0.0, 0.001, *t.statics, ImpactUntil::FirstPenetration);
    ASSERT_TRUE(sw.hit);
    EXPECT_LT(sw.s, 2.0 * (stored[0].depth + t.eps));
    EXPECT_EQ(classify(*t.pin, 1e-4 * side, *t.statics), Relation::Penetrating);
  }
  // Out of its bore, the shaft pushed sideways into the wall stops at the wall (the wall's
  // pair was never stored).
  const glm::dvec3 toward_wall = -(t.info.rotation * glm::dvec3(1, 0, 0));
  Impact wall = time_of_impact(*t.pin, outside, toward_wall, 0.0, 0.1, *t.statics, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(wall.hit);
  // The wall's face is at local x = -0.028; the shaft (radius r, its 17-gon's vertex nearest
  // -x within r (1 - cos(pi/17))) meets it first, below the wall's top.
  EXPECT_NEAR(wall.s, 0.028 - t.info.pin_radius, t.info.pin_radius * (1 - std::cos(M_PI / 17)) + 1e-6);
  EXPECT_EQ(t.scene.face(wall.static_face).part, t.scene.part_index("wall"));
}

TEST(StoredInterference, PartContactsReportDepthAndWitness) {
  TurnedFitParams p;
  p.clearance = -0.004, p.hole_segments = 24, p.pin_segments = 17, p.seated = true, p.wall = true;
  Turned t = turned(p);
  const std::vector<PartContact> cs = part_contacts(*t.pin, glm::dvec3(0.0), *t.statics);
  ASSERT_EQ(cs.size(), 1u);  // the block; the wall stands apart
  EXPECT_EQ(cs[0].relation, Relation::Penetrating);
  EXPECT_GT(cs[0].depth, 0.0);
  // The witness lies on the hole's wall: at the hole's radius from its axis, within the block.
  const glm::dvec3 w = cs[0].point - t.info.hole_top;
  const double along = glm::dot(w, t.info.axis);
  const double radial = glm::length(w - along * t.info.axis);
  EXPECT_NEAR(radial, t.info.hole_radius, 0.0002);
  EXPECT_LE(along, 1e-6);
  EXPECT_GE(along, -0.02 - 1e-6);
  EXPECT_EQ(t.scene.face(cs[0].static_face).part, t.scene.part_index("block"));
}

// Issue 15, "stop at clearance C" (DragOptions::keep_clearance, ofs replay --keep-clearance):
// the dragged part never comes closer than C to any other part; it slides at exactly C above a
// floor, above a tilted float32 face and along what it meets, and goes into a bore at C from
// its walls and its top. Every distance here is the test's own brute force over all triangle
// pairs (no code shared with the core), every "never penetrates" the independent Epeck
// reference (tests/reference/reference.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/builtin/turned.h"
#include "geometry/error.h"
#include "geometry/tolerance.h"
#include "tests/drag_harness.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

using V = glm::dvec3;
const Viewport kVp{800, 600};

// ---- the reference distance: vertex-face and edge-edge, in its own words ----

double point_segment(const V& p, const V& a, const V& b) {
  const V ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double u = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + u * ab));
}

double point_triangle(const V& p, const V t[3]) {
  const V n = glm::normalize(glm::cross(t[1] - t[0], t[2] - t[0]));
  const double h = glm::dot(p - t[0], n);
  const V q = p - h * n;
  bool inside = true;
  for (int k = 0; k < 3; ++k)
    if (glm::dot(glm::cross(t[(k + 1) % 3] - t[k], q - t[k]), n) < 0.0) inside = false;
  if (inside) return std::abs(h);
  double d = INFINITY;
  for (int k = 0; k < 3; ++k) d = std::min(d, point_segment(p, t[k], t[(k + 1) % 3]));
  return d;
}

// Least |(p + s u) - (q + r w)| over s, r in [0, 1]: the interior stationary point when it is in
// the square, else the least of the four end-point-to-segment distances.
double segment_segment(const V& p, const V& p1, const V& q, const V& q1) {
  const V u = p1 - p, w = q1 - q, d = p - q;
  const double a = glm::dot(u, u), b = glm::dot(u, w), c = glm::dot(w, w), e = glm::dot(u, d), f = glm::dot(w, d);
  const double det = a * c - b * b;
  double best =
      std::min({point_segment(p, q, q1), point_segment(p1, q, q1), point_segment(q, p, p1), point_segment(q1, p, p1)});
  if (det > 1e-30 * a * c) {
    const double s = (b * f - c * e) / det, r = (a * f - b * e) / det;
    if (s >= 0.0 && s <= 1.0 && r >= 0.0 && r <= 1.0) best = std::min(best, glm::length(d + s * u - r * w));
  }
  return best;
}

// The distance between two triangles that do not cross (the reference classify says so).
double triangle_triangle(const V a[3], const V b[3]) {
  double d = INFINITY;
  for (int k = 0; k < 3; ++k) d = std::min({d, point_triangle(a[k], b), point_triangle(b[k], a)});
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d = std::min(d, segment_segment(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]));
  return d;
}

struct Tri {
  V v[3];
  V lo, hi;
};

std::vector<Tri> triangles(const Scene& s, std::size_t part, const V& t) {
  const Part& p = s.parts[part];
  const std::vector<V> w = p.world_vertices_at_rest();
  std::vector<Tri> out;
  for (const glm::uvec3& tr : p.mesh.triangles) {
    Tri x;
    for (int k = 0; k < 3; ++k) x.v[k] = w[tr[k]] + t;
    x.lo = glm::min(x.v[0], glm::min(x.v[1], x.v[2]));
    x.hi = glm::max(x.v[0], glm::max(x.v[1], x.v[2]));
    out.push_back(x);
  }
  return out;
}

// Part `part` at world translation t to part `other` (at its own pose).
double distance(const Scene& s, std::size_t part, const V& t, std::size_t other) {
  const std::vector<Tri> a = triangles(s, part, t), b = triangles(s, other, s.parts[other].translation);
  double best = INFINITY;
  for (const Tri& x : a)
    for (const Tri& y : b) {
      const V gap = glm::max(glm::max(y.lo - x.hi, x.lo - y.hi), V(0.0));
      if (glm::length(gap) >= best) continue;
      best = std::min(best, triangle_triangle(x.v, y.v));
    }
  return best;
}

Camera orbit(const V& target, double elevation_deg, double azimuth_deg, double dist) {
  const double e = glm::radians(elevation_deg), a = glm::radians(azimuth_deg);
  return look_at(target + dist * V(std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)), target);
}

// The turned fit with a 1% radial clearance (g = 5e-5), each polygon tessellated as a CAD export
// would for it (the hole's chord sag below a third of the clearance), the pin separately.
Scene one_percent_fit(TurnedFitInfo& info) {
  TurnedFitParams p;
  p.clearance = 0.01;
  p.hole_segments = std::max(48, int(std::ceil(M_PI / std::acos(1.0 - p.clearance / 3.0))));
  p.pin_segments = p.hole_segments - 7;
  return make_turned_fit(p, &info);
}

// Straight down the hole's axis, 0.16 m above its mouth.
Camera down_the_axis(const TurnedFitInfo& info) {
  Camera k = look_at(info.hole_top + 0.16 * info.axis, info.hole_top, 30.0);
  k.up = info.rotation * V(0, 0, -1);
  return k;
}

DragOptions keeping(double c) {
  DragOptions o;
  o.keep_clearance = c;
  return o;
}

// The slack the drag keeps the clearance within: the contact tolerance, plus a distance's
// rounding at the scene's size (KeepClearance::clearance_slack).
double slack_of(const Scene& s) { return default_tolerance(s) + 1e-9 * s.size(); }

}  // namespace

double lowest_y(const Scene& s, std::size_t part, const V& t) {
  double lo = INFINITY;
  for (const V& v : s.parts[part].world_vertices_at_rest()) lo = std::min(lo, v.y + t.y);
  return lo;
}

// T slid on the floor of builtin:step toward S (the paper's Figure 5): it rides exactly C above
// the floor; where the raster chooses S's top s1 and T is over it there, it lands C above s1
// (the paper's pop puts it on s1), else it stops C from S's face. At every step it is exactly C
// above the plane of its movement surface (C from the floor when on the floor), never in
// mid-air between the two, and never closer than C to anything.
TEST(KeepClearance, RidesAtCAboveTheFloorThenAboveTheStep) {
  Scene s = make_builtin_scene("step");
  const std::size_t T = s.part_index("T"), S = s.part_index("S"), floor = s.part_index("floor");
  const double slack = slack_of(s), top = s.part_bounds(S).max.y;
  int landed = 0;
  for (double c : {0.01, 0.001}) {
    for (double azimuth : {0.0, 30.0}) {
      SCOPED_TRACE("C " + std::to_string(c) + " azimuth " + std::to_string(int(azimuth)));
      const Camera cam = orbit({-0.2, 0.2, 0.0}, 30.0, azimuth, 3.0);
      const std::vector<glm::dvec2> path{pixel_of(cam, kVp, {-0.8, 0.4, 0.0}), pixel_of(cam, kVp, {0.3, 0.4, 0.1})};
      const DragRun run = drag_with(s, "T", cam, kVp, path, keeping(c), 30);
      ASSERT_EQ(run.steps.size(), 31u);
      for (std::size_t i = 0; i < run.steps.size(); ++i) {
        const DragStep& st = run.steps[i];
        SCOPED_TRACE("step " + std::to_string(i) + " [" + moves_text(st.moves) + "]");
        const V t = s.parts[T].translation + st.translation;
        ASSERT_NE(reference_classify(s, T, t, {S, floor}, 0.0), Relation::Penetrating);
        ASSERT_EQ(st.mode, StepMode::Surface);
        const double y = lowest_y(s, T, t), to_floor = distance(s, T, t, floor), to_s = distance(s, T, t, S);
        EXPECT_GE(std::min(to_floor, to_s), c - slack);
        if (s.face(*st.surface_face).part == floor) {
          EXPECT_NEAR(to_floor, c, slack);
          EXPECT_NEAR(y, c, slack);
        } else {
          EXPECT_EQ(s.face(*st.surface_face).part, S);
          EXPECT_NEAR(y, top + c, slack);
        }
        EXPECT_EQ(st.relation, Relation::Separate);
        landed += st.has(Move::Landed);
      }
      // Where it ends on the floor it was stopped C from S's face (the mouse went on over s1).
      const V t = s.parts[T].translation + run.final_translation;
      if (s.face(*run.steps.back().surface_face).part == floor) {
        EXPECT_NEAR(distance(s, T, t, S), c, slack);
      }
    }
  }
  EXPECT_GT(landed, 0);  // some views put it on s1
}

// A crate pushed on the floor into the wall of wall-shelf, whose top is out of its image: it
// rides C above the floor, stops C from the wall and slides on along it, C from both.
TEST(KeepClearance, StopsAtCFromAWallAndSlidesAlongIt) {
  Scene s = make_builtin_scene("wall-shelf");
  const std::size_t crate = s.part_index("crate"), wall = s.part_index("wall"), floor = s.part_index("floor");
  const double slack = slack_of(s), c = 0.005;
  for (double azimuth : {-25.0, 25.0}) {
    SCOPED_TRACE("azimuth " + std::to_string(int(azimuth)));
    const Camera cam = orbit({0.0, 0.3, 0.6}, 45.0, azimuth, 2.2);
    const std::vector<glm::dvec2> path{pixel_of(cam, kVp, {0.0, 0.3, 0.6}), pixel_of(cam, kVp, {0.3, 0.3, -0.2})};
    const DragRun run = drag_with(s, "crate", cam, kVp, path, keeping(c), 30);
    bool stopped = false;
    for (std::size_t i = 0; i < run.steps.size(); ++i) {
      SCOPED_TRACE("step " + std::to_string(i) + " [" + moves_text(run.steps[i].moves) + "]");
      const V t = s.parts[crate].translation + run.steps[i].translation;
      ASSERT_NE(reference_classify(s, crate, t, {wall, floor}, 0.0), Relation::Penetrating);
      EXPECT_NEAR(distance(s, crate, t, floor), c, slack);
      EXPECT_GE(distance(s, crate, t, wall), c - slack);
      stopped = stopped || run.steps[i].has(Move::Stopped);
    }
    EXPECT_TRUE(stopped);
    const V t = s.parts[crate].translation + run.final_translation;
    EXPECT_NEAR(distance(s, crate, t, wall), c, slack);
    EXPECT_NEAR(s.part_bounds(crate).min.z + run.final_translation.z, c, slack);  // the wall's face is z = 0
    EXPECT_GT(std::abs(run.final_translation.x), 0.05);                           // it slid along the wall
  }
}

// The pin of turned-pin (float32, turned 20 degrees: no face is axis-aligned) slid across the
// block's tilted top away from the hole rides exactly C above it at every step.
TEST(KeepClearance, SlidesAtCAboveATiltedFloat32Face) {
  TurnedFitParams p;
  TurnedFitInfo info;
  Scene s = make_turned_fit(p, &info);
  const std::size_t pin = s.part_index("pin"), block = s.part_index("block");
  const double slack = slack_of(s), c = 2e-4;
  const V up = info.axis, head_top = info.pin_tip + (info.shaft_length + 0.006) * up;
  const Camera cam = look_at(info.hole_top + info.rotation * V(0.05, 0.12, 0.1), info.hole_top, 30.0);
  const V away = info.rotation * V(0.0, 0.0, 0.025);
  const std::vector<glm::dvec2> path{pixel_of(cam, kVp, head_top), pixel_of(cam, kVp, head_top + away)};
  const DragRun run = drag_with(s, "pin", cam, kVp, path, keeping(c), 20);
  ASSERT_EQ(run.steps.size(), 21u);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const V t = s.parts[pin].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, pin, t, {block}, default_tolerance(s)), Relation::Penetrating) << "step " << i;
    EXPECT_NEAR(distance(s, pin, t, block), c, slack) << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
  }
  // It went across the top, in the plane C above it.
  const V moved = run.final_translation - s.parts[pin].translation;
  EXPECT_GT(glm::dot(moved, glm::normalize(away)), 0.02);
  EXPECT_NEAR(glm::dot(moved, up), c, slack);
}

// The pin of a 1% turned fit (radial gap g = 5e-5), seen straight down its hole's axis and
// brought over the hole, goes in keeping C = 2e-5: its head stops C above the block's top, its
// shaft at least C from the bore's wall (centred within g - C), and no step comes closer.
TEST(KeepClearance, GoesIntoABoreAtCFromItsWalls) {
  TurnedFitInfo info;
  Scene s = one_percent_fit(info);
  const std::size_t pin = s.part_index("pin"), block = s.part_index("block");
  const double slack = slack_of(s), c = 2e-5, gap = info.hole_radius - info.pin_radius;
  const V up = info.axis;
  const double lift = info.shaft_length + 0.006;
  const Camera cam = down_the_axis(info);
  const glm::dvec2 over = pixel_of(cam, kVp, info.hole_top + lift * up);
  const std::vector<glm::dvec2> path{pixel_of(cam, kVp, info.pin_tip + lift * up), over};
  const DragRun run = drag_with(s, "pin", cam, kVp, path, keeping(c), 20);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const V t = s.parts[pin].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, pin, t, {block}, default_tolerance(s)), Relation::Penetrating) << "step " << i;
    EXPECT_GE(distance(s, pin, t, block), c - slack) << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
  }
  const V t = s.parts[pin].translation + run.final_translation;
  const V tip = info.pin_tip + run.final_translation;
  const double along = glm::dot(tip - info.hole_top, up);
  const double off_axis = glm::length((tip - info.hole_top) - along * up);
  EXPECT_NEAR(along, c - info.shaft_length, slack) << "the head C above the top";
  EXPECT_LE(off_axis, gap - c + 1e-6) << "centred within the gap less C";
  EXPECT_NEAR(distance(s, pin, t, block), c, slack);
}

// A clearance that is not a length, or with a technique that has no surface to keep it from,
// is refused with one line.
TEST(KeepClearance, RefusesANegativeClearanceAndOtherTechniques) {
  Scene s = make_builtin_scene("step");
  const Camera cam = orbit({-0.2, 0.2, 0.0}, 30.0, 0.0, 3.0);
  const glm::dvec2 press = pixel_of(cam, kVp, {-0.8, 0.4, 0.0});
  GlContext::shared_headless();
  Renderer renderer(s);
  DragOptions o = keeping(-0.01);
  try {
    DragSession d(s, renderer, s.part_index("T"), cam, kVp, press, o);
    FAIL() << "a negative clearance was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("keep-clearance must be a finite length >= 0"), std::string::npos) << e.what();
  }
  o = keeping(0.01);
  o.technique = parse_technique("view-plane");
  try {
    DragSession d(s, renderer, s.part_index("T"), cam, kVp, press, o);
    FAIL() << "keep-clearance with view-plane was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("keep-clearance needs the ofs technique"), std::string::npos) << e.what();
  }
}

// In the bore, the pin is held while the cursor stays within kBreakawayPx of its grab point
// (a few pixels' wobble does not pull it out), and pulled out beyond that, keeping C all the way.
TEST(KeepClearance, HeldInTheBoreUntilPulledOut) {
  TurnedFitInfo info;
  Scene s = one_percent_fit(info);
  const std::size_t pin = s.part_index("pin"), block = s.part_index("block");
  const double slack = slack_of(s), c = 2e-5;
  const V up = info.axis;
  const double lift = info.shaft_length + 0.006;
  const Camera cam = down_the_axis(info);
  const glm::dvec2 over = pixel_of(cam, kVp, info.hole_top + lift * up);
  const std::vector<glm::dvec2> path{pixel_of(cam, kVp, info.pin_tip + lift * up), over, over + glm::dvec2(6, 3),
                                     over + glm::dvec2(-5, 4), over + glm::dvec2(150, 0)};
  const DragRun run = drag_with(s, "pin", cam, kVp, path, keeping(c), 20);
  ASSERT_EQ(run.steps.size(), 4u * 21u);
  const V seated = run.steps[20].translation;
  EXPECT_LT(glm::dot(info.pin_tip + seated - info.hole_top, up), -0.02);  // in the bore
  for (std::size_t i = 21; i < 63; ++i) EXPECT_EQ(run.steps[i].translation, seated) << "step " << i;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const V t = s.parts[pin].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, pin, t, {block}, default_tolerance(s)), Relation::Penetrating) << "step " << i;
    EXPECT_GE(distance(s, pin, t, block), c - slack) << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
  }
  const V out = info.pin_tip + run.final_translation;
  EXPECT_GT(glm::dot(out - info.hole_top, up), 0.0);  // pulled out, C above the top again
}

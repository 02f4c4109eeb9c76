// Issue 13: a popped part lands on a supporting surface, never stuck to a wall in mid-air. A
// chair with a backrest taller than the table's top, pushed backrest-first into the table from
// elevated views, ends on the table top or stopped on the floor at the table; a picture frame on
// a wall pushed into a shelf stays on the wall. No step penetrates, by the independent reference
// (tests/reference/reference.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry/builtin/params.h"
#include "geometry/tolerance.h"
#include "tests/drag_harness.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

const Viewport kVp{800, 600};

// Looking at `target` from `elevation_deg` above the horizon, from azimuth `azimuth_deg` (0:
// from +z; positive toward +x), `dist` away.
Camera orbit(const glm::dvec3& target, double elevation_deg, double azimuth_deg, double dist) {
  const double e = glm::radians(elevation_deg), a = glm::radians(azimuth_deg);
  return look_at(target + dist * glm::dvec3(std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)), target);
}

// The scene's +Y turned by `deg` about +Y (the turned scene's world point for a scene point).
glm::dvec3 turned(const glm::dvec3& p, double deg) {
  const double a = glm::radians(deg), c = std::cos(a), s = std::sin(a);
  return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
}

std::vector<std::size_t> others_than(const Scene& s, std::size_t part) { return s.other_parts(part); }

// Within `delta` of part `other` (max-norm): some corner of the cube [-delta, delta]^3 added to
// the pose touches or crosses it (float32 data: an exact contact on a tilted face is not
// representable, so a part stopped at it may rest a rounding away).
bool near_part(const Scene& s, std::size_t part, const glm::dvec3& t, std::size_t other, double eps, double delta) {
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 d{c & 1 ? delta : -delta, c & 2 ? delta : -delta, c & 4 ? delta : -delta};
    if (reference_classify(s, part, t + d, {other}, eps) != Relation::Separate) return true;
  }
  return reference_classify(s, part, t, {other}, eps) != Relation::Separate;
}

double lowest_y(const Scene& s, std::size_t part, const glm::dvec3& t) {
  double lo = INFINITY;
  for (const glm::dvec3& v : s.parts[part].world_vertices_at_rest()) lo = std::min(lo, v.y + t.y);
  return lo;
}

struct ChairCase {
  const char* scene;
  double turn_deg;
  double elevation, azimuth;
  int between;  // interpolated events per leg: 30 a slow drag, 1 a quick mouse jump
};

std::string name_of(const ChairCase& c) {
  return std::string(c.scene) + " elevation " + std::to_string(int(c.elevation)) + " azimuth " +
         std::to_string(int(c.azimuth)) + (c.between < 5 ? " (quick)" : "");
}

// Pushes the chair backrest-first into the table: pressed on its seat, the cursor goes to where
// the seat would be just in front of the table's top, then on to above the table's middle.
// Returns the run; checks every step against the reference and the floating band.
void push_chair(const ChairCase& c) {
  SCOPED_TRACE(name_of(c));
  Scene s = make_builtin_scene(c.scene);
  const std::size_t chair = s.part_index("chair"), table = s.part_index("table");
  const double eps = default_tolerance(s);
  const double top = builtin::kTableTop;
  const Camera cam = orbit(turned({0.0, 0.4, 0.5}, c.turn_deg), c.elevation, c.azimuth + c.turn_deg, 3.4);
  const glm::dvec3 seat = turned({0.0, 0.46, 1.15}, c.turn_deg);
  const glm::dvec3 at_table = turned({0.0, 0.46, 0.35}, c.turn_deg);
  const glm::dvec3 over_top = turned({0.0, 0.46 + top, -0.1}, c.turn_deg);
  const DragRun run =
      drag(s, "chair", cam, kVp, {pixel_of(cam, kVp, seat), pixel_of(cam, kVp, at_table), pixel_of(cam, kVp, over_top)},
           "ofs", c.between);
  ASSERT_FALSE(run.steps.empty());
  const std::vector<std::size_t> others = others_than(s, chair);
  const double slack = 1e-6;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const glm::dvec3 t = s.parts[chair].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, chair, t, others, eps), Relation::Penetrating) << "step " << i;
    // Never floating: on the floor, or at or above the table top (on it or over it).
    const double y = lowest_y(s, chair, t);
    EXPECT_TRUE(y <= slack || y >= top - slack)
        << "step " << i << ": lowest point at y = " << y << " [" << moves_text(run.steps[i].moves) << "]";
  }
  // The end: on the table top, or on the floor at the table (stopped at it).
  const double y = lowest_y(s, chair, run.final_translation);
  EXPECT_TRUE(std::abs(y) <= slack || std::abs(y - top) <= slack) << "ends with its lowest point at y = " << y;
  // The paper: "the technique moves the chair onto the table ... as soon as the backside of the
  // backrest of the chair collides with the table". From 45 degrees up the top is in reach.
  if (c.elevation >= 45.0) {
    EXPECT_LE(std::abs(y - top), slack) << "not on the table top";
  }
  EXPECT_NE(reference_classify(s, chair, run.final_translation, {table}, eps), Relation::Penetrating);
  EXPECT_TRUE(near_part(s, chair, run.final_translation, table, eps, slack))
      << "ends at y = " << y << " away from the table";
}

}  // namespace

TEST(PopSupport, ChairPushedBackrestFirstIntoTheTableEndsOnTheTopOrAtTheTable) {
  for (double elevation : {30.0, 45.0, 60.0})
    for (double azimuth : {-35.0, 0.0, 35.0}) push_chair({"chair-backrest", 0.0, elevation, azimuth, 30});
}

TEST(PopSupport, ChairQuickMouseJumpsIntoTheTable) {
  for (double elevation : {30.0, 45.0, 60.0}) push_chair({"chair-backrest", 0.0, elevation, 20.0, 1});
}

TEST(PopSupport, TurnedFloat32ChairIntoTheTable) {
  for (double elevation : {30.0, 45.0, 60.0})
    for (double azimuth : {-20.0, 15.0}) push_chair({"turned-chair-backrest", 25.0, elevation, azimuth, 30});
}

namespace {

double lowest_z(const Scene& s, std::size_t part, const glm::dvec3& t) {
  double lo = INFINITY;
  for (const glm::dvec3& v : s.parts[part].world_vertices_at_rest()) lo = std::min(lo, v.z + t.z);
  return lo;
}

}  // namespace

// The picture slides on the wall (its up is the wall's normal, +z) into the shelf's end: it
// stays on the wall at every step (its back at z = 0, on a face in the wall's plane), never
// on the shelf's front 25 cm out nor on its top, and stops at the shelf's end (SolidWorks'
// "stop at collision"), touching it.
TEST(PopSupport, PictureSlidOnTheWallIntoAShelfStaysOnTheWall) {
  Scene s = make_builtin_scene("wall-shelf");
  const std::size_t picture = s.part_index("picture"), shelf = s.part_index("shelf");
  const double shelf_end = s.part_bounds(shelf).min.x;
  for (double elevation : {0.0, 15.0, 30.0})
    for (double azimuth : {-20.0, 0.0, 20.0}) {
      SCOPED_TRACE("elevation " + std::to_string(int(elevation)) + " azimuth " + std::to_string(int(azimuth)));
      const Camera cam = orbit({0.0, 1.25, 0.0}, elevation, azimuth, 2.8);
      const glm::dvec3 front{-0.7, 1.25, 0.03};
      const DragRun run =
          drag(s, "picture", cam, kVp, {pixel_of(cam, kVp, front), pixel_of(cam, kVp, {0.6, 1.25, 0.03})}, "ofs", 40);
      ASSERT_FALSE(run.steps.empty());
      const std::vector<std::size_t> others = others_than(s, picture);
      for (std::size_t i = 0; i < run.steps.size(); ++i) {
        const glm::dvec3 t = s.parts[picture].translation + run.steps[i].translation;
        ASSERT_NE(reference_classify(s, picture, t, others, 0.0), Relation::Penetrating) << "step " << i;
        EXPECT_EQ(lowest_z(s, picture, t), 0.0) << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
        ASSERT_TRUE(run.steps[i].surface_face) << "step " << i;
        const auto plane = face_plane(s, *run.steps[i].surface_face);
        ASSERT_TRUE(plane);
        EXPECT_EQ(plane->normal, glm::dvec3(0, 0, 1)) << "step " << i << " on face " << *run.steps[i].surface_face;
        EXPECT_EQ(plane->point.z, 0.0) << "step " << i << " on face " << *run.steps[i].surface_face;
      }
      const glm::dvec3 t = s.parts[picture].translation + run.final_translation;
      EXPECT_EQ(run.steps.back().relation, Relation::Contact);
      EXPECT_NEAR(s.part_bounds(picture).max.x + run.final_translation.x, shelf_end, 1e-9);  // stopped at its end
      EXPECT_EQ(reference_classify(s, picture, t, {shelf}, 0.0), Relation::Contact);
    }
}

// A crate pushed on the floor into the wall, whose top is far out of its image: no support is
// reachable, so it stops at the wall on the floor (SolidWorks' "stop at collision") instead of
// climbing the wall's face.
TEST(PopSupport, CratePushedIntoAWallStopsAtItOnTheFloor) {
  Scene s = make_builtin_scene("wall-shelf");
  const std::size_t crate = s.part_index("crate"), wall = s.part_index("wall");
  for (double elevation : {30.0, 45.0, 60.0})
    for (double azimuth : {-25.0, 0.0, 25.0}) {
      SCOPED_TRACE("elevation " + std::to_string(int(elevation)) + " azimuth " + std::to_string(int(azimuth)));
      const Camera cam = orbit({0.0, 0.3, 0.6}, elevation, azimuth, 2.2);
      const glm::dvec3 top{0.0, 0.3, 0.6};
      const DragRun run =
          drag(s, "crate", cam, kVp, {pixel_of(cam, kVp, top), pixel_of(cam, kVp, {0.0, 0.3, -0.2})}, "ofs", 30);
      ASSERT_FALSE(run.steps.empty());
      const std::vector<std::size_t> others = others_than(s, crate);
      bool stopped = false;
      for (std::size_t i = 0; i < run.steps.size(); ++i) {
        const glm::dvec3 t = s.parts[crate].translation + run.steps[i].translation;
        ASSERT_NE(reference_classify(s, crate, t, others, 0.0), Relation::Penetrating) << "step " << i;
        EXPECT_EQ(lowest_y(s, crate, t), 0.0) << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
        stopped = stopped || run.steps[i].has(Move::Stopped);
      }
      EXPECT_TRUE(stopped);
      EXPECT_EQ(lowest_z(s, crate, run.final_translation), 0.0);  // against the wall
      EXPECT_EQ(reference_classify(s, crate, run.final_translation, {wall}, 0.0), Relation::Contact);
    }
}

// The curved benchmark scenes (geometry/builtin/curved.h): what they are (closed parts, float32
// coordinates, the stated triangle counts, the mover clear of the terrain) and a drag on them:
// a ball slid over the bumpy terrain stays on it and no step penetrates deeper than the contact
// tolerance, by the independent reference (tests/reference/reference.h).
#include <gtest/gtest.h>

#include <cmath>

#include "drag_harness.h"
#include "geometry/builtin/curved.h"
#include "geometry/error.h"
#include "geometry/sanitizer.h"
#include "geometry/tolerance.h"
#include "src/core/drag_tuning.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

bool float32_exact(const Scene& s) {
  for (const Part& p : s.parts)
    for (const glm::dvec3& v : p.mesh.vertices)
      for (int k = 0; k < 3; ++k)
        if (static_cast<double>(static_cast<float>(v[k])) != v[k]) return false;
  return true;
}

// The relation at the scene's contact tolerance (float32 data: a ball resting on the floor
// may dip a rounding below it).
Relation relation_eps(const Scene& s, const std::string& name, const glm::dvec3& t) {
  const std::size_t i = s.part_index(name);
  std::vector<std::size_t> others;
  for (std::size_t k = 0; k < s.parts.size(); ++k)
    if (k != i) others.push_back(k);
  ExactStatic st(s, others);
  st.set_tolerance(default_tolerance(s));
  return classify(ExactMover(s.parts[i]), t, st);
}

}  // namespace

TEST(TerrainScene, ClosedFloat32PartsOfTheStatedSize) {
  for (int grid : {8, 64}) {
    const Scene s = make_terrain_scene(grid, "ball", 4500);
    const Part& terrain = s.parts[s.part_index("terrain")];
    EXPECT_EQ(terrain.triangle_count(), std::size_t(2 * grid * grid + 12 * grid));
    EXPECT_TRUE(terrain.info.closed) << "grid " << grid;
    EXPECT_TRUE(s.parts[s.part_index("mover")].info.closed);
    EXPECT_NEAR(double(s.parts[s.part_index("mover")].triangle_count()), 4500.0, 300.0);
    EXPECT_TRUE(s.float32_data);
    EXPECT_TRUE(float32_exact(s));
    EXPECT_EQ(relation_of(s, "mover", s.parts[s.part_index("mover")].translation), Relation::Separate);
  }
  const Scene torus = make_terrain_scene(16, "torus", 2000);
  EXPECT_TRUE(torus.parts[torus.part_index("mover")].info.closed);
  EXPECT_THROW(make_terrain_scene(1), Error);
  EXPECT_THROW(make_terrain_scene(8, "cube"), Error);
}

TEST(ChannelScene, TheBallHasClearanceToBothWalls) {
  const Scene s = make_channel_scene();
  for (const char* name : {"floor", "wall-inner", "wall-outer", "ball"})
    EXPECT_TRUE(s.parts[s.part_index(name)].info.closed) << name;
  EXPECT_TRUE(float32_exact(s));
  EXPECT_NE(relation_eps(s, "ball", s.parts[s.part_index("ball")].translation), Relation::Penetrating);
  // 4 mm each way: 3 mm toward either wall is free, 5 mm is not.
  const glm::dvec3 t = s.parts[s.part_index("ball")].translation, x(1, 0, 0);
  const glm::dvec3 lift(0, 1e-4, 0);
  EXPECT_NE(relation_eps(s, "ball", t + lift + 0.003 * x), Relation::Penetrating);
  EXPECT_NE(relation_eps(s, "ball", t + lift - 0.003 * x), Relation::Penetrating);
  EXPECT_EQ(relation_eps(s, "ball", t + lift + 0.005 * x), Relation::Penetrating);
  EXPECT_EQ(relation_eps(s, "ball", t + lift - 0.005 * x), Relation::Penetrating);
}

// The 1,200-triangle ball on the 24-cell terrain, seen by the scene's camera at 800x600, pressed
// on its top.
struct BallOnTerrain {
  Scene s = make_terrain_scene(24, "ball", 1200);
  double eps = default_tolerance(s);
  std::size_t ball = s.part_index("mover"), terrain = s.part_index("terrain");
  Camera cam = s.cameras.front();
  Viewport vp{800, 600};
  glm::dvec3 top = top_of(s.part_bounds(ball));
  static glm::dvec3 top_of(const Bounds& b) { return {0.5 * (b.min.x + b.max.x), b.max.y, 0.5 * (b.min.z + b.max.z)}; }
};

TEST(TerrainDrag, ABallSlidOverTheBumpsStaysOnThemNeverPenetrating) {
  BallOnTerrain f;
  Scene& s = f.s;
  const double eps = f.eps;
  const std::size_t ball = f.ball, terrain = f.terrain;
  const Camera& cam = f.cam;
  const Viewport vp = f.vp;
  const glm::dvec3 top = f.top;
  const DragRun run =
      drag(s, "mover", cam, vp, {pixel_of(cam, vp, top), pixel_of(cam, vp, top + glm::dvec3(1.2, 0, 0))}, "ofs",
           kAddressSanitizer ? 10 : 30);
  int on_surface = 0;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const glm::dvec3 t = s.parts[ball].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, ball, t, {terrain}, eps), Relation::Penetrating) << "step " << i;
    on_surface += run.steps[i].relation == Relation::Contact;
  }
  // It rides the bumps: in contact on most steps, and it got across.
  EXPECT_GE(on_surface, int(run.steps.size()) * 3 / 4);
  EXPECT_GT(run.final_translation.x - s.parts[ball].translation.x, 0.8);
}

// Quick mouse jumps (~57 px an event) over the bumps: where the plane move is blocked and no
// fit guides the ball, it pops onto the bump under the cursor; it is not deepened along the new
// ray from where it was, which left it 50 and then 100 px behind the cursor.
TEST(TerrainDrag, AQuickJumpingCursorKeepsTheBallUnderIt) {
  BallOnTerrain f;
  Scene& s = f.s;
  const std::size_t ball = f.ball, terrain = f.terrain;
  const Camera& cam = f.cam;
  const Viewport vp = f.vp;
  const glm::dvec3 top = f.top;
  const double eps = f.eps;
  const glm::dvec2 p0 = pixel_of(cam, vp, top), p1 = pixel_of(cam, vp, top + glm::dvec3(1.2, 0, 0));
  std::vector<glm::dvec2> path;
  for (int k = 0; k <= 8; ++k) path.push_back(glm::round(p0 + (p1 - p0) * (k / 8.0)));
  ASSERT_GT(glm::length(path[2] - path[1]), 50.0);
  const DragRun run = drag(s, "mover", cam, vp, path);
  ASSERT_EQ(run.steps.size(), 8u);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const glm::dvec3 t = s.parts[ball].translation + run.steps[i].translation;
    ASSERT_NE(reference_classify(s, ball, t, {terrain}, eps), Relation::Penetrating) << "step " << i;
    const glm::dvec2 grab = pixel_of(cam, vp, run.grab + run.steps[i].translation);
    EXPECT_LE(glm::length(grab - path[i + 1]), tuning::kSlideAllowancePx + 1.0)
        << "step " << i << " [" << moves_text(run.steps[i].moves) << "]";
  }
}

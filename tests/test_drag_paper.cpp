// The paper's scenarios (Figures 1, 2, 3, 5 and free space) through the DragSession API.
#include <gtest/gtest.h>

#include <set>

#include "drag_harness.h"
#include "geometry/builtin/params.h"
#include "geometry/mesh_builders.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

// Global face ids of a part's triangles whose plane is y = height with normal +y.
std::set<std::uint32_t> top_faces(const Scene& s, const std::string& part, double height) {
  std::set<std::uint32_t> out;
  const Part& p = s.parts[s.part_index(part)];
  for (std::size_t f = 0; f < p.mesh.triangles.size(); ++f) {
    auto plane = face_plane(s, p.first_face + static_cast<std::uint32_t>(f));
    if (!plane || plane->normal != glm::dvec3(0, 1, 0)) continue;
    if (p.world_vertex(p.mesh.triangles[f].x).y == height) out.insert(p.first_face + static_cast<std::uint32_t>(f));
  }
  return out;
}

bool on(const DragStep& st, const std::set<std::uint32_t>& faces) {
  return st.surface_face && faces.count(*st.surface_face);
}

const Viewport kVp{800, 600};

// Figure 3's view: from the chair's side, looking down on the table at about 55 degrees.
Camera figure3_camera() { return look_at({0.0, 3.3, 2.1}, {0.0, 0.35, 0.0}); }

}  // namespace

// Figure 1's view: from above, in front and to the right: s and t face the viewer at different
// depths, and P's front and right faces show.
Camera figure1_camera() { return look_at({2.4, 6.4, 4.8}, {0.0, 0.6, 0.0}, 25.0); }

TEST(PaperFigure1, OfsIsPredictableWhereverThePartIsGrabbed) {
  Scene s = make_builtin_scene("blocks");
  const Camera cam = figure1_camera();
  ASSERT_EQ(top_faces(s, "background", snap_to_grid(0.8)).size(), 2u);
  const glm::dvec2 front = pixel_of(cam, kVp, {0.4, 1.0, 0.2});  // centre of P's front face
  const glm::dvec2 right = pixel_of(cam, kVp, {0.6, 1.0, 0.0});  // centre of P's right face
  // The delta that takes the front-face grab over t: off s, far enough to drop onto t.
  const glm::dvec2 delta = pixel_of(cam, kVp, {-0.45, 1.0, 0.2}) - front;
  DragRun a = drag(s, "P", cam, kVp, {front, front + delta}, "ofs", 40);
  DragRun b = drag(s, "P", cam, kVp, {right, right + delta}, "ofs", 40);
  const auto t_faces = top_faces(s, "background", snap_to_grid(0.4));
  ASSERT_TRUE(on(a.steps.back(), t_faces));
  ASSERT_TRUE(on(b.steps.back(), t_faces));
  EXPECT_EQ(a.final_translation.y, snap_to_grid(0.4) - snap_to_grid(0.8));  // resting on t, exactly
  EXPECT_EQ(b.final_translation.y, snap_to_grid(0.4) - snap_to_grid(0.8));
  EXPECT_EQ(a.steps.back().relation, Relation::Contact);
  EXPECT_EQ(b.steps.back().relation, Relation::Contact);
  // The two grabs differ only by the perspective scaling of the same mouse delta.
  EXPECT_LT(glm::length(a.final_translation - b.final_translation), 0.05 * glm::length(a.final_translation));
}

TEST(PaperFigure1, MouseRayDependsOnWhereThePartIsGrabbed) {
  Scene s = make_builtin_scene("blocks");
  const Camera cam = figure1_camera();
  const glm::dvec2 front = pixel_of(cam, kVp, {0.4, 1.0, 0.2});
  const glm::dvec2 right = pixel_of(cam, kVp, {0.6, 1.0, 0.0});
  const glm::dvec2 delta = pixel_of(cam, kVp, {-0.45, 1.0, 0.2}) - front;  // as for ofs
  DragRun a = drag(s, "P", cam, kVp, {front, front + delta}, "mouse-ray", 40);
  DragRun b = drag(s, "P", cam, kVp, {right, right + delta}, "mouse-ray", 40);
  // The same mouse motion: grabbed on the front face the cursor ends over t and P drops onto
  // it; grabbed on the right face the cursor is still off t (over s, then nothing) and P
  // stays at s's height.
  const auto t_faces = top_faces(s, "background", snap_to_grid(0.4));
  EXPECT_TRUE(on(a.steps.back(), t_faces));
  EXPECT_FALSE(on(b.steps.back(), t_faces));
  EXPECT_EQ(a.final_translation.y, snap_to_grid(0.4) - snap_to_grid(0.8));
  EXPECT_EQ(b.final_translation.y, 0.0);
  EXPECT_GT(glm::length(a.final_translation - b.final_translation), 0.05 * glm::length(a.final_translation));
}

TEST(PaperFigure2, SlidesOnSWhileItOverlapsThenLandsOnT) {
  Scene s = make_builtin_scene("blocks");
  const Camera cam = look_at({0, 3, 3}, {0, 0.6, 0});
  const auto s_faces = top_faces(s, "background", snap_to_grid(0.8));
  const auto t_faces = top_faces(s, "background", snap_to_grid(0.4));
  const glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.2, 0.0});  // P's top
  DragRun run = drag(s, "P", cam, kVp, {press, press + glm::dvec2(-230, 0)}, "ofs", 30);
  bool landed = false;
  for (const DragStep& st : run.steps) {
    EXPECT_EQ(st.relation, Relation::Contact) << "hovering or penetrating at pixel " << st.pixel.x;
    EXPECT_EQ(st.mode, StepMode::Surface);
    if (on(st, t_faces)) landed = true;
    if (!landed) {
      EXPECT_TRUE(on(st, s_faces));
      EXPECT_EQ(st.translation.y, 0.0);
    } else {
      EXPECT_TRUE(on(st, t_faces)) << "went back up at pixel " << st.pixel.x;
      EXPECT_EQ(st.translation.y, snap_to_grid(0.4) - snap_to_grid(0.8));
    }
  }
  EXPECT_TRUE(landed);
}

// The chair is grabbed on its backrest; targets are where the grab point should go.
struct ChairPath {
  glm::dvec2 press, under, into_leg, over_top, onto_leg;
};
ChairPath chair_path(const Scene& s, const Camera& cam) {
  const Part& chair = s.parts[s.part_index("chair")];
  const glm::dvec3 grab_point{0.0, 0.6, chair.transform[3].z + 0.21};  // backrest, facing the camera
  ChairPath p;
  p.press = pixel_of(cam, kVp, grab_point);
  p.under = pixel_of(cam, kVp, grab_point + glm::dvec3(0, 0, -0.95));        // chair centred under the top
  p.into_leg = pixel_of(cam, kVp, grab_point + glm::dvec3(0.45, 0, -1.25));  // into the back-right leg
  p.over_top = pixel_of(cam, kVp, grab_point + glm::dvec3(0, 0, -1.1));      // cursor over the top
  p.onto_leg = pixel_of(cam, kVp, grab_point + glm::dvec3(0.45, 0, -0.55));  // chair over the front-right leg
  return p;
}

TEST(PaperFigure3, OfsSlidesTheChairUnderTheTableThenPopsOntoIt) {
  Scene s = make_builtin_scene("chair-table");
  const Camera cam = figure3_camera();
  const ChairPath path = chair_path(s, cam);
  DragRun run = drag(s, "chair", cam, kVp, {path.press, path.under}, "ofs", 30);
  for (const DragStep& st : run.steps) EXPECT_NE(st.relation, Relation::Penetrating) << st.pixel.x << "," << st.pixel.y;
  // Under the table: inside its footprint, below its top, on the floor.
  Scene moved = s;
  moved.parts[moved.part_index("chair")].translation = run.final_translation;
  Bounds chair = moved.part_bounds(moved.part_index("chair"));
  Bounds table = moved.part_bounds(moved.part_index("table"));
  EXPECT_EQ(run.final_translation.y, 0.0);
  EXPECT_EQ(run.steps.back().relation, Relation::Contact);
  EXPECT_GE(chair.min.x, table.min.x);
  EXPECT_LE(chair.max.x, table.max.x);
  EXPECT_GE(chair.min.z, table.min.z);
  EXPECT_LE(chair.max.z, table.max.z);
  EXPECT_LT(chair.max.y, snap_to_grid(0.72));
  // Pushing further, into a leg: it pops onto the table top.
  DragRun push = drag(s, "chair", cam, kVp, {path.press, path.under, path.into_leg}, "ofs", 30);
  bool popped = false;
  for (const DragStep& st : push.steps) {
    EXPECT_NE(st.relation, Relation::Penetrating);
    popped = popped || st.mode == StepMode::Popped;
  }
  EXPECT_TRUE(popped);
  EXPECT_EQ(push.final_translation.y, snap_to_grid(0.75));  // standing on the table top
}

TEST(PaperFigure3, VisibleSlidesOverTheTableTopAndNeverPenetrates) {
  Scene s = make_builtin_scene("chair-table");
  const Camera cam = figure3_camera();
  const ChairPath path = chair_path(s, cam);
  DragRun run = drag(s, "chair", cam, kVp, {path.press, path.under}, "visible", 30);
  bool on_table = false;
  for (const DragStep& st : run.steps) {
    EXPECT_NE(st.relation, Relation::Penetrating);
    on_table = on_table || st.translation.y == snap_to_grid(0.75);
  }
  EXPECT_TRUE(on_table);
  EXPECT_EQ(run.final_translation.y, snap_to_grid(0.75));
}

TEST(PaperFigure3, MouseRayPutsTheChairOnTheTableThenIntoIt) {
  Scene s = make_builtin_scene("chair-table");
  const Camera cam = figure3_camera();
  const ChairPath path = chair_path(s, cam);
  DragRun run = drag(s, "chair", cam, kVp, {path.press, path.over_top, path.onto_leg}, "mouse-ray", 30);
  bool on_table = false, penetrated = false;
  for (const DragStep& st : run.steps) {
    on_table = on_table || st.translation.y == snap_to_grid(0.75);
    penetrated = penetrated || (on_table && st.relation == Relation::Penetrating);
  }
  EXPECT_TRUE(on_table);
  EXPECT_TRUE(penetrated);
}

TEST(PaperFigure5, TSlidesOnTheFloorThenPopsOntoS1) {
  Scene s = make_builtin_scene("step");
  const Camera cam = s.cameras.at(0);
  const glm::dvec2 press = pixel_of(cam, kVp, {-0.8, 0.4, 0.0});  // T's top
  const glm::dvec2 over = pixel_of(cam, kVp, {0.4, 0.4, 0.0});
  DragRun run = drag(s, "T", cam, kVp, {press, over}, "ofs", 30);
  bool up = false;
  for (const DragStep& st : run.steps) {
    EXPECT_NE(st.relation, Relation::Penetrating);
    if (!up && st.translation.y == snap_to_grid(0.3)) {
      up = true;
      EXPECT_EQ(st.mode, StepMode::Popped);
    }
    if (!up) {
      EXPECT_EQ(st.translation.y, 0.0);
    }
  }
  EXPECT_TRUE(up);
  EXPECT_EQ(run.final_translation.y, snap_to_grid(0.3));
  EXPECT_EQ(run.steps.back().relation, Relation::Contact);
}

TEST(FreeSpace, FromTheFrontThePartMovesInXY) {
  Scene s = make_builtin_scene("blocks");
  const Camera cam = look_at({0.4, 1.0, 6.0}, {0.4, 1.0, 0.0});
  const glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.0, 0.2});
  DragRun run = drag(s, "P", cam, kVp, {press, press + glm::dvec2(0, -250)}, "ofs", 10);
  ASSERT_EQ(run.steps.back().mode, StepMode::Free);
  EXPECT_EQ(run.final_translation.z, 0.0);
  EXPECT_GT(run.final_translation.y, 0.3);
}

TEST(FreeSpace, FromAboveThePartMovesInXZ) {
  Scene s = make_builtin_scene("blocks");
  Camera cam = look_at({0.4, 6.0, 0.0}, {0.4, 0.0, 0.0});
  cam.up = {0, 0, -1};
  const glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.2, 0.0});
  DragRun run = drag(s, "P", cam, kVp, {press, press + glm::dvec2(0, -280)}, "ofs", 10);
  ASSERT_EQ(run.steps.back().mode, StepMode::Free);
  EXPECT_EQ(run.final_translation.y, 0.0);
  EXPECT_LT(run.final_translation.z, -0.6);
}

TEST(StartsPenetrating, APartStoredInsideAnotherCanBeDraggedOut) {
  Scene s = make_builtin_scene("blocks");
  const std::size_t p = s.part_index("P");
  s.parts[p].translation = {0.0, -0.1, 0.0};  // sunk 0.1 into s, as a badly stored file might have it
  ASSERT_EQ(relation_of(s, "P", s.parts[p].translation), Relation::Penetrating);
  const Camera cam = look_at({0, 3, 3}, {0, 0.6, 0});
  const glm::dvec2 press = pixel_of(cam, kVp, {0.4, 1.1, 0.0});  // P's top
  DragRun run = drag(s, "P", cam, kVp, {press, press + glm::dvec2(-230, 0)}, "ofs", 30);
  EXPECT_NE(run.steps.back().relation, Relation::Penetrating);
  bool cleared = false;
  for (const DragStep& st : run.steps) {
    if (st.relation != Relation::Penetrating) cleared = true;
    if (cleared) {
      EXPECT_NE(st.relation, Relation::Penetrating) << "back into penetration at " << st.pixel.x;
    }
  }
  EXPECT_TRUE(cleared);
}

// Issue 15 part 1: ride-along groups from the contact graph. A tray carries its cups and the
// tall cup stops the group at a cabinet's opening; a base carries its post and the seat on the
// post (a chain); a plate carries the bolt seated in it; with the group off the riders stay.
// No part of a group ever penetrates, by the independent reference (tests/reference/reference.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "geometry/builtin/params.h"
#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "geometry/mesh_builders.h"
#include "geometry/tolerance.h"
#include "src/core/ride_along.h"
#include "tests/drag_harness.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

const Viewport kVp{800, 600};

std::vector<std::string> names(const Scene& s, const std::vector<std::size_t>& idx) {
  std::vector<std::string> out;
  for (std::size_t i : idx) out.push_back(s.parts[i].name);
  std::sort(out.begin(), out.end());
  return out;
}

// A drag with DragOptions::group: the steps, and the scene as committed at the release.
struct GroupRun {
  std::vector<DragStep> steps;
  std::vector<std::size_t> riders;
  std::vector<std::vector<glm::dvec3>> poses;  // per step: every part's translation
  Scene after;
};

GroupRun drag_group(const Scene& scene, const std::string& part, const Camera& cam, const std::vector<glm::dvec2>& path,
                    bool group, int between) {
  GlContext::shared_headless();
  Renderer renderer(scene);
  DragOptions o;
  o.technique = parse_technique("ofs");
  o.group = group;
  DragSession s(scene, renderer, scene.part_index(part), cam, kVp, path.at(0), o);
  GroupRun run;
  run.riders = s.riders();
  for (std::size_t i = 1; i < path.size(); ++i)
    for (int k = 1; k <= between + 1; ++k) {
      run.steps.push_back(s.update(glm::round(path[i - 1] + (path[i] - path[i - 1]) * (double(k) / (between + 1)))));
      Scene at = scene;
      s.commit(at);
      std::vector<glm::dvec3> pose;
      for (const Part& p : at.parts) pose.push_back(p.translation);
      run.poses.push_back(pose);
    }
  run.after = scene;
  s.commit(run.after);
  return run;
}

// Every part of the group at step pose `pose` against every part outside it, by the reference.
void expect_group_clear(const Scene& s, const std::vector<std::size_t>& group, const std::vector<glm::dvec3>& pose,
                        const std::string& where) {
  Scene at = s;
  for (std::size_t i = 0; i < at.parts.size(); ++i) at.parts[i].translation = pose[i];
  std::vector<std::size_t> outside;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (std::find(group.begin(), group.end(), i) == group.end()) outside.push_back(i);
  for (std::size_t g : group)
    ASSERT_NE(reference_classify(at, g, at.parts[g].translation, outside), Relation::Penetrating)
        << where << ": " << s.parts[g].name;
}

Camera tray_camera() { return look_at({-0.3, 2.0, 1.5}, {0.0, 0.75, 0.0}); }

}  // namespace

TEST(RideAlong, RidersAreWhatRestsOnThePartAndWhatRestsOnThose) {
  Scene s = make_builtin_scene("tray-cups");
  EXPECT_EQ(names(s, find_riders(s, s.part_index("tray"), {0, 1, 0}, 0.0)),
            (std::vector<std::string>{"cup-1", "cup-2", "cup-3"}));
  // The table carries the tray, its cups and the cabinet; a cup carries nothing; the floor
  // under the table does not ride it.
  EXPECT_EQ(names(s, find_riders(s, s.part_index("table"), {0, 1, 0}, 0.0)),
            (std::vector<std::string>{"cabinet", "cup-1", "cup-2", "cup-3", "tray"}));
  EXPECT_TRUE(find_riders(s, s.part_index("cup-1"), {0, 1, 0}, 0.0).empty());
  // With "up" along -Y the table "rests" on the tray, and the floor on the table's legs.
  EXPECT_EQ(names(s, find_riders(s, s.part_index("tray"), {0, -1, 0}, 0.0)),
            (std::vector<std::string>{"floor", "table"}));
}

TEST(RideAlong, ATrayCarriesItsCupsAndTheTallCupStopsTheGroupAtTheCabinet) {
  const Scene s = make_builtin_scene("tray-cups");
  const Camera cam = tray_camera();
  const std::size_t tray = s.part_index("tray"), tall = s.part_index("cup-3");
  // Pressed on the tray's top between the cups, pushed in +x toward the cabinet's opening.
  const glm::dvec3 press{-0.72, 0.77, 0.12};
  const GroupRun run = drag_group(
      s, "tray", cam, {pixel_of(cam, kVp, press), pixel_of(cam, kVp, press + glm::dvec3(0.9, 0, 0))}, true, 40);
  ASSERT_EQ(names(s, run.riders), (std::vector<std::string>{"cup-1", "cup-2", "cup-3"}));
  std::vector<std::size_t> group{tray};
  group.insert(group.end(), run.riders.begin(), run.riders.end());
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    expect_group_clear(s, group, run.poses[i], "step " + std::to_string(i));
    // Every rider moved exactly as the tray did.
    for (std::size_t r : run.riders)
      ASSERT_EQ(run.poses[i][r] - s.parts[r].translation, run.poses[i][tray] - s.parts[tray].translation)
          << "step " << i;
  }
  // Stopped with the tall cup against the cabinet's body (x = 0.3), still on the table.
  Scene end = run.after;
  const Bounds cup = end.part_bounds(tall), body = s.part_bounds(s.part_index("cabinet"));
  EXPECT_EQ(end.part_bounds(tray).min.y, s.part_bounds(tray).min.y);
  EXPECT_EQ(cup.max.x, body.min.x);
  EXPECT_GT(end.parts[tray].translation.x - s.parts[tray].translation.x, 0.3);
}

TEST(RideAlong, WithTheGroupOffTheCupsStayWhereTheyAre) {
  const Scene s = make_builtin_scene("tray-cups");
  const Camera cam = tray_camera();
  const glm::dvec3 press{-0.72, 0.77, 0.12};
  const GroupRun run = drag_group(
      s, "tray", cam, {pixel_of(cam, kVp, press), pixel_of(cam, kVp, press + glm::dvec3(0.3, 0, 0))}, false, 20);
  EXPECT_TRUE(run.riders.empty());
  for (const char* c : {"cup-1", "cup-2", "cup-3"})
    EXPECT_EQ(run.after.parts[s.part_index(c)].translation, s.parts[s.part_index(c)].translation) << c;
  EXPECT_NE(run.after.parts[s.part_index("tray")].translation, s.parts[s.part_index("tray")].translation);
}

TEST(RideAlong, ABaseCarriesItsPostAndTheSeatOnThePost) {
  // The office chair assembled (the paper's Figure 8 done): the post on the base's column, the
  // seat on the post. Dragging the base takes both along, a chain of two.
  Scene s = make_builtin_scene("chair-assembly");
  const std::size_t base = s.part_index("base"), post = s.part_index("post"), seat = s.part_index("seat");
  const Bounds bb = s.part_bounds(base), pb = s.part_bounds(post), sb = s.part_bounds(seat);
  s.parts[post].translation = {bb.center().x - pb.center().x, bb.max.y - pb.min.y, bb.center().z - pb.center().z};
  const Bounds pb2 = s.part_bounds(post);
  s.parts[seat].translation = {pb2.center().x - sb.center().x, pb2.max.y - sb.min.y, pb2.center().z - sb.center().z};
  ASSERT_EQ(relation_of(s, "seat", s.parts[seat].translation), Relation::Contact);
  EXPECT_EQ(names(s, find_riders(s, base, {0, 1, 0}, 0.0)), (std::vector<std::string>{"post", "seat"}));
  const Camera cam = s.cameras.at(0);
  const glm::dvec3 arm{bb.center().x + 0.012, 0.2, bb.center().z + 0.026};  // the column's side
  const GroupRun run = drag_group(
      s, "base", cam, {pixel_of(cam, kVp, arm), pixel_of(cam, kVp, arm + glm::dvec3(-0.3, 0, 0.25))}, true, 30);
  ASSERT_EQ(names(s, run.riders), (std::vector<std::string>{"post", "seat"}));
  for (std::size_t i = 0; i < run.steps.size(); ++i)
    expect_group_clear(s, {base, post, seat}, run.poses[i], "step " + std::to_string(i));
  const glm::dvec3 moved = run.after.parts[base].translation - s.parts[base].translation;
  EXPECT_GT(glm::length(moved), 0.1);
  EXPECT_EQ(run.after.parts[seat].translation - s.parts[seat].translation, moved);
  EXPECT_EQ(run.after.parts[post].translation - s.parts[post].translation, moved);
}

// builtin:bolt-plate with the bolt seated in its hole (head on the plate, on the axis).
Scene seated_bolt_plate() {
  Scene s = make_builtin_scene("bolt-plate");
  using namespace builtin;
  s.parts[s.part_index("bolt")].translation = {kHoleX - kBoltStartX, -kShaftLength, kHoleZ - kBoltStartZ};
  return s;
}

TEST(RideAlong, APlateCarriesTheBoltSeatedInIt) {
  const Scene s = seated_bolt_plate();
  const std::size_t bolt = s.part_index("bolt");
  ASSERT_EQ(relation_of(s, "bolt", s.parts[bolt].translation), Relation::Contact);
  EXPECT_EQ(names(s, find_riders(s, s.part_index("plate"), {0, 1, 0}, 0.0)), (std::vector<std::string>{"bolt"}));
}

// Each blocks the other across the axis, but the smaller is the one held: the seated bolt
// dragged leaves the plate where it is (and a seated pin of the float-authored assembly its block).
TEST(RideAlong, ADraggedBoltLeavesThePlateItIsSeatedIn) {
  const Scene s = seated_bolt_plate();
  const std::size_t bolt = s.part_index("bolt");
  ASSERT_EQ(relation_of(s, "bolt", s.parts[bolt].translation), Relation::Contact);
  EXPECT_TRUE(find_riders(s, bolt, {0, 1, 0}, 0.0).empty());
  const Scene a = make_builtin_scene("turned-assembly");
  const double tol = default_tolerance(a);
  EXPECT_EQ(names(a, find_riders(a, a.part_index("pin-1"), {0, 1, 0}, tol)), std::vector<std::string>{});
  EXPECT_EQ(names(a, find_riders(a, a.part_index("block-1"), {0, 1, 0}, tol)), (std::vector<std::string>{"pin-1"}));
}

// A part already interfering with the dragged one is blocked every way: smaller, it is held and
// rides; larger, it stays. A closed box stored wholly inside a closed housing (containment: no
// surfaces touch) rides with the housing, and the housing stays when the inner box is dragged.
// The real ToyCar (float32 glTF): its glass is stored interfering with the body, which carries
// it; the fabric the car stands on does not ride, and the dragged glass carries nothing.
TEST(RideAlong, APartStoredInterferingRidesWhenSmaller) {
  Scene s;
  for (const auto& [name, h] : {std::pair<const char*, double>{"housing", 1.0}, {"inner", 0.2}}) {
    Part p;
    p.name = name;
    p.mesh = make_box({-h, -h, -h}, {h, h, h});
    s.parts.push_back(std::move(p));
  }
  s.finalize();
  ASSERT_EQ(relation_of(s, "inner", s.parts[1].translation), Relation::Penetrating);
  EXPECT_EQ(names(s, find_riders(s, 0, {0, 1, 0}, 0.0)), (std::vector<std::string>{"inner"}));
  EXPECT_TRUE(find_riders(s, 1, {0, 1, 0}, 0.0).empty());

  const Scene car = load_scene(std::string(OFS_SHARED_DIR) + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
  const std::size_t body = car.part_index("ToyCar"), glass = car.part_index("Glass");
  const double tol = default_tolerance(car);
  {
    ExactStatic st(car, {body});
    st.set_tolerance(tol);
    ASSERT_EQ(classify(ExactMover(car.parts[glass]), car.parts[glass].translation, st), Relation::Penetrating);
  }
  EXPECT_EQ(names(car, find_riders(car, body, {0, 1, 0}, tol)), (std::vector<std::string>{"Glass"}));
  EXPECT_TRUE(find_riders(car, glass, {0, 1, 0}, tol).empty());
}

// The caller's structure of the pressed part alone (the viewer keeps one per part) gives the
// same riders as the one the search builds, for every part of the tray, the chair and the bolt
// scenes and the ToyCar, used twice (its tolerance set again); another part's is refused.
TEST(RideAlong, ThePartsOwnStructureGivenGivesTheSameRiders) {
  std::vector<Scene> scenes{make_builtin_scene("tray-cups"), make_builtin_scene("chair-assembly"), seated_bolt_plate(),
                            load_scene(std::string(OFS_SHARED_DIR) + "/data/gltf/ToyCar/glTF/ToyCar.gltf")};
  int with_riders = 0;
  for (const Scene& s : scenes) {
    const double tol = default_tolerance(s);
    for (std::size_t p = 0; p < s.parts.size(); ++p) {
      const std::vector<std::size_t> built = find_riders(s, p, {0, 1, 0}, tol);
      ExactStatic alone(s, {p});
      for (int k = 0; k < 2; ++k)
        EXPECT_EQ(find_riders(s, p, {0, 1, 0}, tol, {}, &alone), built) << s.parts[p].name << " use " << k;
      with_riders += !built.empty();
    }
    if (s.parts.size() > 1) {
      ExactStatic other(s, {1});
      EXPECT_THROW(find_riders(s, 0, {0, 1, 0}, tol, {}, &other), Error);
    }
  }
  EXPECT_GE(with_riders, 4);  // the tray, the chair's base and post, the plate, the car's body
}

// DragOptions::mover (the viewer keeps the last presses' moving structures): a session given the
// group's structure from an earlier one drags exactly as one that builds it; a structure of
// another part is refused at begin with one line.
TEST(RideAlong, AKeptMovingStructureDragsAsABuiltOne) {
  GlContext::shared_headless();
  const Scene s = make_builtin_scene("tray-cups");
  const Camera cam = tray_camera();
  Renderer renderer(s);
  const glm::dvec3 press{-0.72, 0.77, 0.12};
  const glm::dvec2 p0 = pixel_of(cam, kVp, press);
  DragOptions o;
  o.technique = parse_technique("ofs");
  o.group = true;
  DragSession built(s, renderer, s.part_index("tray"), cam, kVp, p0, o);
  ASSERT_EQ(built.riders().size(), 3u);
  DragOptions again = o;
  again.riders = built.riders();
  again.mover = built.exact_mover();
  DragSession reused(s, renderer, s.part_index("tray"), cam, kVp, p0, again);
  EXPECT_EQ(reused.exact_mover(), built.exact_mover());
  for (int k = 1; k <= 30; ++k) {
    const glm::dvec2 p = glm::round(p0 + (pixel_of(cam, kVp, press + glm::dvec3(0.9, 0, 0)) - p0) * (k / 30.0));
    const DragStep a = built.update(p), b = reused.update(p);
    ASSERT_EQ(a.translation, b.translation) << "step " << k;
    ASSERT_EQ(a.relation, b.relation) << "step " << k;
  }
  DragOptions wrong = o;
  wrong.mover = std::make_shared<ExactMover>(s.parts[s.part_index("cup-1")]);
  try {
    DragSession bad(s, renderer, s.part_index("tray"), cam, kVp, p0, wrong);
    FAIL() << "a structure of another part was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the given mover structure has"), std::string::npos) << e.what();
  }
}

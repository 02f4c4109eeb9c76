// Issue 16, part 1: mates inferred from contact (geometry/mate.h, src/core/drag_mates.cpp). A
// bolt brought into its hole becomes an axial mate with the plate; its next drag keeps to the
// axis until the cursor is pulled kBreakawayPx off, which releases the mate; the float32 turned
// pin in its hole becomes an axial mate along the hole's tilted axis; a block slid onto a step
// and resting there flat becomes a planar mate; mates off ignores the mate.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "drag_harness.h"
#include "geometry/builtin/params.h"
#include "geometry/builtin/turned.h"
#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "shell.h"
#include "src/core/drag_tuning.h"

using namespace ofs;
using namespace ofs::testing;
namespace fs = std::filesystem;

namespace {

const Viewport kVp{800, 600};

const Scenario& scenario(const std::string& name) {
  for (const Scenario& s : paper_scenarios())
    if (s.name == name) return s;
  throw Error("no scenario " + name);
}

// Runs scenario `name` (interpolated) and commits it into `scene`; returns the run. The bolt
// scenarios run on bolt-plate-loose too (the same plate and bolt, a 1% clearance).
DragRun run_committed(Scene& scene, const std::string& name, int between = 20) {
  const Scenario& sc = scenario(name);
  const Camera cam = sc.camera(scene);
  return drag(scene, sc.part, cam, kVp, scenario_pixels(sc, scene, cam, kVp), "ofs", between, true);
}

}  // namespace

TEST(Mates, ABoltBroughtIntoItsHoleBecomesAnAxialMateWithThePlate) {
  Scene s = make_builtin_scene("bolt-plate");
  const DragRun run = run_committed(s, "bolt-35deg");
  ASSERT_TRUE(scenario("bolt-35deg").done(s, s.part_index("bolt"), run.final_translation, run.steps.back().relation));
  ASSERT_EQ(s.mates.size(), 1u);
  const Mate& m = s.mates[0];
  EXPECT_EQ(m.kind, MateKind::Axial);
  EXPECT_EQ(m.part, "bolt");
  EXPECT_EQ(m.other, "plate");
  EXPECT_EQ(std::abs(m.axis.y), 1.0);  // the hole's axis, exactly (a grid-exact fit)
  EXPECT_EQ(m.clearance, 0.0);         // zero clearance: in contact
}

TEST(Mates, TheNextDragKeepsToTheAxisUntilPulledOffAndThenReleasesIt) {
  Scene s = make_builtin_scene("bolt-plate-loose");
  run_committed(s, "bolt-35deg");
  ASSERT_EQ(s.mates.size(), 1u);
  const std::size_t bolt = s.part_index("bolt");
  const glm::dvec3 seated = s.parts[bolt].translation;
  const Camera cam = scenario("bolt-35deg").camera(s);
  GlContext::shared_headless();
  Renderer renderer(s);
  const Bounds b = s.part_bounds(bolt);
  const glm::dvec2 press = pixel_of(cam, kVp, {b.center().x, b.max.y, b.center().z});
  DragOptions o;
  DragSession d(s, renderer, bolt, cam, kVp, press, o);
  ASSERT_TRUE(d.mate_at_press());
  EXPECT_EQ(d.mate_at_press()->kind, MateKind::Axial);
  // Up the screen and sideways, within the breakaway: only along the axis (x and z stay
  // exactly, in a loose fit that would let them move by its clearance).
  for (int k = 1; k <= 12; ++k) {
    const DragStep st = d.update(press + glm::dvec2(2.0 * k, -3.0 * k));
    EXPECT_EQ(st.translation.x, 0.0) << "step " << k;
    EXPECT_EQ(st.translation.z, 0.0) << "step " << k;
    EXPECT_NE(st.relation, Relation::Penetrating);
  }
  EXPECT_GT(d.part_translation().y, seated.y + 0.005);  // drawn up the axis
  EXPECT_FALSE(d.mate_released());
  // Far off: the mate lets go.
  for (int k = 1; k <= 12; ++k) d.update(press + glm::dvec2(24.0 + 20.0 * k, -36.0));
  EXPECT_TRUE(d.mate_released());
  d.commit(s);
  EXPECT_TRUE(s.mates.empty() || s.mates[0].kind != MateKind::Axial) << "the bolt is out of its hole";
}

TEST(Mates, MatesOffIgnoresTheMate) {
  Scene s = make_builtin_scene("bolt-plate-loose");
  run_committed(s, "bolt-35deg");
  const std::size_t bolt = s.part_index("bolt");
  const Camera cam = scenario("bolt-35deg").camera(s);
  GlContext::shared_headless();
  Renderer renderer(s);
  const Bounds b = s.part_bounds(bolt);
  DragOptions o;
  o.mates = false;
  const glm::dvec2 press = pixel_of(cam, kVp, {b.center().x, b.max.y, b.center().z});
  DragSession d(s, renderer, bolt, cam, kVp, press, o);
  EXPECT_FALSE(d.mate_at_press());
  // The same cursor as with the mate: without it the loose bolt is pinned in its hole (the
  // pocket rule) instead of drawn up its axis.
  for (int k = 1; k <= 6; ++k)
    EXPECT_EQ(d.update(press + glm::dvec2(2.0 * k, -3.0 * k)).translation, glm::dvec3(0.0)) << k;
  EXPECT_FALSE(d.mate_released());
}

TEST(Mates, TheTurnedFloat32PinInItsHoleBecomesAnAxialMateAlongTheTiltedAxis) {
  TurnedFitParams p;
  TurnedFitInfo info;
  Scene s = make_turned_fit(p, &info);
  const double tilt = glm::radians(35.0), dist = 0.16;
  const glm::dvec3 eye = info.hole_top + info.rotation * glm::dvec3(0.0, dist * std::cos(tilt), dist * std::sin(tilt));
  Camera cam = look_at(eye, info.hole_top, 30.0);
  cam.up = info.rotation * glm::dvec3(0, 1, 0);
  const double head = info.shaft_length + 0.006;
  const glm::dvec2 press = pixel_of(cam, kVp, info.pin_tip + head * info.axis);
  const glm::dvec2 over = pixel_of(cam, kVp, info.hole_top + head * info.axis);
  const glm::dvec2 down{over.x, pixel_of(cam, kVp, info.hole_top + 0.006 * info.axis).y};
  drag(s, "pin", cam, kVp, {press, over, down}, "ofs", 20, true);
  ASSERT_EQ(s.mates.size(), 1u);
  const Mate& m = s.mates[0];
  EXPECT_EQ(m.kind, MateKind::Axial);
  EXPECT_EQ(m.other, "block");
  EXPECT_GT(std::abs(glm::dot(m.axis, info.axis)), 1.0 - 1e-6);  // the hole's tilted axis
  EXPECT_LE(m.clearance, (info.hole_radius - info.pin_radius) * 1.01);
}

TEST(Mates, ABlockRestingFlatOnTheStepBecomesAPlanarMate) {
  Scene s = make_builtin_scene("blocks");
  const DragRun run = run_committed(s, "fig2-blocks-slide");
  ASSERT_EQ(run.steps.back().relation, Relation::Contact);
  ASSERT_EQ(s.mates.size(), 1u);
  const Mate& m = s.mates[0];
  EXPECT_EQ(m.kind, MateKind::Planar);
  EXPECT_EQ(m.part, "P");
  EXPECT_EQ(m.other, "background");
  EXPECT_EQ(m.axis, glm::dvec3(0, 1, 0));
  EXPECT_EQ(m.point.y, snap_to_grid(0.4));  // the lower step t
  EXPECT_EQ(m.clearance, 0.0);
}

// Through the CLI: the replay that brings the loose bolt into its hole prints the axial mate and
// saves it; a replay of the saved file starts constrained by it (mate_at_press), and with
// --mates off it does not.
TEST(Mates, AReplaySavesTheMateAndTheNextReplayStartsInIt) {
  const fs::path dir = fs::temp_directory_path() / ("ofs_mates_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Scene s = make_builtin_scene("bolt-plate-loose");
  const Scenario& sc = scenario("bolt-35deg");
  const Camera cam = sc.camera(s);
  std::string path, camera;
  for (const glm::dvec2& p : scenario_pixels(sc, s, cam, kVp))
    path += (path.empty() ? "" : " ") + std::to_string(int(p.x)) + "," + std::to_string(int(p.y));
  char c[512];
  std::snprintf(c, sizeof c, "eye=%.17g,%.17g,%.17g target=%.17g,%.17g,%.17g up=%.17g,%.17g,%.17g fov=%.17g", cam.eye.x,
                cam.eye.y, cam.eye.z, cam.target.x, cam.target.y, cam.target.z, cam.up.x, cam.up.y, cam.up.z,
                cam.fov_deg);
  camera = c;
  const fs::path saved = dir / "mated.gltf";
  const auto r = run_ofs("replay builtin:bolt-plate-loose --part bolt --camera '" + camera + "' --path '" + path +
                             "' --steps 40 --save '" + saved.string() + "'",
                         "mates_cli");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["final"]["mate"].is_object()) << j["final"].dump();
  EXPECT_EQ(j["final"]["mate"]["kind"], "axial");
  EXPECT_EQ(j["final"]["mate"]["other"], "plate");
  const Scene loaded = load_scene(saved.string());
  ASSERT_EQ(loaded.mates.size(), 1u);
  EXPECT_EQ(loaded.mates[0].kind, MateKind::Axial);
  // The next replay, pressing the seated bolt's head: it starts in its mate.
  const Bounds b = loaded.part_bounds(loaded.part_index("bolt"));
  const glm::dvec2 head = pixel_of(cam, kVp, {b.center().x, b.max.y, b.center().z});
  const std::string press = std::to_string(int(head.x)) + "," + std::to_string(int(head.y));
  const std::string up = std::to_string(int(head.x) + 4) + "," + std::to_string(int(head.y) - 6);
  for (const char* mates : {"on", "off"}) {
    const auto r2 = run_ofs("replay '" + saved.string() + "' --part bolt --camera '" + camera + "' --path '" + press +
                                " " + up + "' --mates " + mates,
                            "mates_cli");
    ASSERT_EQ(r2.status, 0) << r2.err;
    const nlohmann::json j2 = nlohmann::json::parse(r2.out);
    if (std::string(mates) == "on") {
      ASSERT_TRUE(j2["final"]["mate_at_press"].is_object()) << j2["final"].dump();
      EXPECT_EQ(j2["final"]["mate_at_press"]["kind"], "axial");
    } else {
      EXPECT_TRUE(j2["final"]["mate_at_press"].is_null()) << j2["final"].dump();
    }
  }
  fs::remove_all(dir);
}

// A planar mate keeps the part to its plane: P, mated resting on the lower step t, pushed right
// into the higher step's face stops there on t's plane (without the mate it pops onto s, the
// paper's Figure 1), until the cursor is pulled 40 px on: then the mate lets go and it pops.
TEST(Mates, APlanarMateKeepsThePartOnItsPlaneUntilPulledOff) {
  Scene s = make_builtin_scene("blocks");
  const std::size_t P = s.part_index("P");
  // P put on the lower step t (x in [-0.6, -0.2], resting at y = 0.4), then nudged left on it: the
  // drag records the planar mate.
  s.parts[P].translation = {-0.8, snap_to_grid(0.4) - snap_to_grid(0.8), 0.0};
  const Camera cam = look_at({0, 3, 3}, {0, 0.6, 0});
  Bounds b = s.part_bounds(P);
  const glm::dvec2 top = pixel_of(cam, kVp, {b.center().x, b.max.y, b.center().z});
  drag(s, "P", cam, kVp, {top, top + glm::dvec2(-6, 0)}, "ofs", 3, true);
  ASSERT_EQ(s.mates.size(), 1u);
  ASSERT_EQ(s.mates[0].kind, MateKind::Planar);
  EXPECT_EQ(s.mates[0].other, "background");
  const double on_t = s.parts[P].translation.y;
  GlContext::shared_headless();
  Renderer renderer(s);
  b = s.part_bounds(P);
  const glm::dvec2 press = pixel_of(cam, kVp, {b.center().x, b.max.y, b.center().z});
  // Where the grab point would be with P's right face at the step's face x = 0, and 15 px on.
  const glm::dvec2 at_face = pixel_of(cam, kVp, {b.center().x - b.max.x, b.max.y, b.center().z});
  for (bool mates : {true, false}) {
    SCOPED_TRACE(mates ? "mates on" : "mates off");
    DragOptions o;
    o.mates = mates;
    DragSession d(s, renderer, P, cam, kVp, press, o);
    EXPECT_EQ(bool(d.mate_at_press()), mates);
    DragStep last;
    const glm::dvec2 past = at_face + glm::dvec2(15, 0);
    for (int k = 1; k <= 20; ++k) last = d.update(glm::round(press + (past - press) * (k / 20.0)));
    EXPECT_NE(last.relation, Relation::Penetrating);
    if (!mates) {
      EXPECT_GT(d.part_translation().y, on_t) << moves_text(last.moves);  // popped onto s, the paper's way
      continue;
    }
    EXPECT_EQ(d.part_translation().y, on_t) << moves_text(last.moves);  // stopped at the step, on t's plane
    EXPECT_EQ(moves_text(last.moves), "plane mate stopped");
    EXPECT_FALSE(d.mate_released());
    // Pulled on, far past the step: the mate lets go and the usual rules pop it onto s.
    for (int k = 1; k <= 12; ++k) last = d.update(glm::round(past + glm::dvec2(6.0 * k, 0.0)));
    EXPECT_TRUE(d.mate_released());
    EXPECT_GT(d.part_translation().y, on_t) << moves_text(last.moves);
    EXPECT_NE(last.relation, Relation::Penetrating);
  }
}

// `ofs replay` through the CLI: the JSON it prints, --save, and bad input (one clear line,
// exit 2, naming the problem).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "geometry/builtin/curved.h"
#include "geometry/builtin/scenes.h"
#include "geometry/camera.h"
#include "geometry/io/scene_io.h"
#include "geometry/raycast.h"
#include "shell.h"
#include "src/core/scenarios.h"
#include "tests/reference/reference.h"

namespace fs = std::filesystem;

namespace {

using Result = ofs::testing::CliResult;
Result run(const std::string& args) { return ofs::testing::run_ofs(args, "replay"); }

const char* kCam = "--camera \"eye=0,3,3 target=0,0.6,0 up=0,1,0 fov=45\" --size 800x600";

void expect_one_line(const Result& r, const std::string& words) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << "expected '" << words << "' in: " << r.err;
}

}  // namespace

TEST(ReplayCli, PrintsTheDocumentedJson) {
  Result r = run(std::string("replay builtin:blocks --part P --path \"475,200 300,200\" --steps 5 ") + kCam);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scene"], "builtin:blocks");
  EXPECT_EQ(j["part"], "P");
  EXPECT_EQ(j["technique"], "ofs");
  EXPECT_EQ(j["collision"], "exact");
  EXPECT_EQ(j["viewport"], nlohmann::json({800, 600}));
  EXPECT_EQ(j["camera"]["fov_deg"], 45.0);
  EXPECT_EQ(j["grab"]["pixel"], nlohmann::json({475.0, 200.0}));
  ASSERT_EQ(j["steps"].size(), 6u);  // 5 interpolated events + the last point
  for (const auto& s : j["steps"]) {
    EXPECT_TRUE(s["mode"] == "surface" || s["mode"] == "free" || s["mode"] == "popped");
    EXPECT_EQ(s["penetrating"], false);
    EXPECT_TRUE(s["surface"].is_null() || s["surface"]["part"] == "background");
    EXPECT_EQ(s["translation"].size(), 3u);
    // The live clearance: P slides on the background (0 while it rests on it), named.
    ASSERT_TRUE(s["clearance"].is_number());
    EXPECT_GE(s["clearance"].get<double>(), 0.0);
    if (s["contact"] == true) {
      EXPECT_EQ(s["clearance"].get<double>(), 0.0);
    }
    EXPECT_EQ(s["clearance_part"], "background");
    EXPECT_EQ(s["clearance_points"].size(), 2u);
    EXPECT_EQ(s["clearance_features"].size(), 2u);
  }
  EXPECT_EQ(j["final"]["translation"], j["steps"].back()["translation"]);
  EXPECT_EQ(j["final"]["penetrating"], false);
  EXPECT_EQ(j["final"]["rotation"], nlohmann::json({0.0, 0.0, 0.0, 1.0}));  // never turned
  EXPECT_LT(j["final"]["translation"][0].get<double>(), -0.3);              // moved left
}

TEST(ReplayCli, SaveWritesTheFinalPose) {
  const fs::path out = fs::temp_directory_path() / ("ofs_replay_" + std::to_string(::getpid()) + ".gltf");
  Result r = run(std::string("replay builtin:blocks --part P --path \"475,200 400,200\" --save '") + out.string() +
                 "' " + kCam);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ofs::Scene saved = ofs::load_scene(out.string());
  ofs::Scene original = ofs::make_builtin_scene("blocks");
  const auto& t = j["final"]["translation"];
  const ofs::Part& p = saved.parts[saved.part_index("P")];
  const ofs::Part& q = original.parts[original.part_index("P")];
  const glm::dvec3 moved = p.world_vertex(0) - q.world_vertex(0);
  EXPECT_EQ(moved.x, t[0].get<double>());
  EXPECT_EQ(moved.y, t[1].get<double>());
  EXPECT_EQ(moved.z, t[2].get<double>());
  fs::remove(out);
}

TEST(ReplayCli, FramesWritesOnePngPerStep) {
  const fs::path dir = fs::temp_directory_path() / ("ofs_replay_frames_" + std::to_string(::getpid()));
  Result r = run(std::string("replay builtin:blocks --part P --path \"475,200 400,200\" --steps 2 --frames '") +
                 dir.string() + "' " + kCam);
  ASSERT_EQ(r.status, 0) << r.err;
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir))
    pngs += e.path().extension() == ".png" && fs::file_size(e.path()) > 1000;
  EXPECT_EQ(pngs, 3u);  // 2 interpolated events + the last point
  fs::remove_all(dir);
}

TEST(ReplayCli, BadInputIsOneClearLine) {
  const std::string base = "replay builtin:blocks ";
  expect_one_line(run(base + "--part Q --path \"475,200 300,200\" " + kCam), "unknown part 'Q'");
  expect_one_line(run(base + "--part P --path \"10,10 300,200\" " + kCam), "misses part 'P'");
  expect_one_line(run(base + "--part P --path \"475,200\" " + kCam), "at least 2 points");
  expect_one_line(run(base + "--part P --path \"475,200 900,200\" " + kCam), "pixel (900,200) is outside the 800x600");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --camera \"eye=1,1,1 target=1,1,1 up=0,1,0 fov=45\""),
                  "eye equals target");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --camera \"eye=0,3,0 target=0,0,0 up=0,1,0 fov=45\""),
                  "up is parallel");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --technique warp " + kCam),
                  "unknown technique 'warp'");
  expect_one_line(run(base + "--part P --path \"475,200 3x0,200\" " + kCam), "'3x0,200' is not a pixel");
  expect_one_line(run(base + "--path \"475,200 300,200\" " + kCam), "--part NAME is required");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --group maybe " + kCam),
                  "--group: 'maybe' is not on or off");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --group on --collision framebuffer " + kCam),
                  "--group on needs --collision exact");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --keep-clearance -0.01 " + kCam),
                  "--keep-clearance: '-0.01' must be a finite length >= 0");
  expect_one_line(run(base + "--part P --path \"475,200 300,200\" --keep-clearance 1cm " + kCam),
                  "--keep-clearance: '1cm' is not a length");
  expect_one_line(
      run(base + "--part P --path \"475,200 300,200\" --keep-clearance 0.01 --technique view-plane " + kCam),
      "--keep-clearance needs --technique ofs and --collision exact");
  for (const char* bad : {"0", "-5", "lots", "12k", "1e5"})
    expect_one_line(run(base + "--part P --path \"475,200 300,200\" --step-budget " + bad + " " + kCam),
                    std::string("--step-budget: '") + bad + "' is not a whole number of work units (1 or more) or off");
}

// --step-budget: the JSON states the budget and each step whether it was cut; a budget of one
// work unit cuts the slides of a ball over the bumpy terrain, the release waits for the part to
// catch up (catch_up_steps), and the final pose is never penetrating, as with the budget off.
TEST(ReplayCli, StepBudgetCutsAndTheReleaseCatchesUp) {
  // The ball over the terrain (geometry/builtin/curved.h), saved as a glTF file, pressed on its
  // top and led 0.6 m along +x.
  const fs::path file = fs::temp_directory_path() / ("ofs_replay_terrain_" + std::to_string(::getpid()) + ".gltf");
  ofs::Scene scene = ofs::make_terrain_scene(24, "ball", 1200);
  ofs::save_scene(scene, file.string());
  const ofs::Camera cam = scene.cameras.front();
  const ofs::Viewport vp{800, 600};
  const ofs::Bounds bb = scene.part_bounds(scene.part_index("mover"));
  const glm::dvec3 top(0.5 * (bb.min.x + bb.max.x), bb.max.y, 0.5 * (bb.min.z + bb.max.z));
  const glm::dvec2 p0 = glm::round(ofs::pixel_of(cam, vp, top));
  const glm::dvec2 p1 = glm::round(ofs::pixel_of(cam, vp, top + glm::dvec3(0.6, 0.0, 0.0)));
  char camera[512], path[96];
  std::snprintf(camera, sizeof camera,
                "--camera \"eye=%.17g,%.17g,%.17g target=%.17g,%.17g,%.17g up=%.17g,%.17g,%.17g fov=%.17g\"", cam.eye.x,
                cam.eye.y, cam.eye.z, cam.target.x, cam.target.y, cam.target.z, cam.up.x, cam.up.y, cam.up.z,
                cam.fov_deg);
  std::snprintf(path, sizeof path, "--path \"%g,%g %g,%g\"", p0.x, p0.y, p1.x, p1.y);
  const std::string base =
      "replay '" + file.string() + "' --part mover " + path + " --steps 12 --size 800x600 " + camera + " ";
  Result off = run(base + "--step-budget off");
  ASSERT_EQ(off.status, 0) << off.err;
  Result tight = run(base + "--step-budget 1");
  ASSERT_EQ(tight.status, 0) << tight.err;
  const auto a = nlohmann::json::parse(off.out), b = nlohmann::json::parse(tight.out);
  EXPECT_EQ(a["step_work_budget"], 0);
  EXPECT_EQ(b["step_work_budget"], 1);
  int cuts_off = 0, cuts = 0;
  for (const auto& s : a["steps"]) cuts_off += s["cut"].get<bool>();
  for (const auto& s : b["steps"]) cuts += s["cut"].get<bool>();
  EXPECT_EQ(cuts_off, 0);
  EXPECT_EQ(a["catch_up_steps"], 0);
  EXPECT_GE(cuts, 1);
  if (b["steps"].back()["cut"] == true) {
    EXPECT_GE(b["catch_up_steps"].get<int>(), 1);
  }
  EXPECT_EQ(b["final"]["penetrating"], false);
  EXPECT_EQ(a["final"]["penetrating"], false);
  EXPECT_GT(b["steps"][0]["queries"]["nodes"].get<long>(), 0);
  fs::remove(file);
}

// --keep-clearance C: the JSON says C, and every step's clearance is C or more (exactly C while
// P slides over its step: the clearance readout is the same exact distance).
TEST(ReplayCli, KeepClearanceHoldsThePartAtC) {
  Result r = run("replay builtin:blocks --part P --path \"475,200 300,200\" --steps 10 --keep-clearance 0.02 " +
                 std::string(kCam));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["keep_clearance"].get<double>(), 0.02);
  ASSERT_EQ(j["steps"].size(), 11u);
  for (const auto& st : j["steps"]) {
    EXPECT_GE(st["clearance"].get<double>(), 0.02 - 1e-8) << st.dump();
    EXPECT_FALSE(st["penetrating"].get<bool>());
  }
  EXPECT_NEAR(j["steps"][0]["clearance"].get<double>(), 0.02, 1e-8);
  EXPECT_EQ(j["steps"][0]["clearance_part"], "background");
}

TEST(ReplayCli, GroupOnListsTheRidersAndMovesThemWithThePart) {
  // The tray of builtin:tray-cups pressed on its top and pushed in +x: its three cups ride.
  const std::string cam = "--camera \"eye=-0.3,2,1.5 target=0,0.75,0 up=0,1,0 fov=45\" --size 800x600";
  const ofs::Scene s = ofs::make_builtin_scene("tray-cups");
  const ofs::Camera c = ofs::parse_camera("eye=-0.3,2,1.5 target=0,0.75,0 up=0,1,0 fov=45");
  const glm::dvec3 a = c.project({800, 600}, {-0.72, 0.77, 0.12}), b = c.project({800, 600}, {-0.5, 0.77, 0.12});
  const std::string path = std::to_string(int(a.x)) + "," + std::to_string(int(a.y)) + " " + std::to_string(int(b.x)) +
                           "," + std::to_string(int(b.y));
  for (const char* group : {"on", "off"}) {
    Result r =
        run("replay builtin:tray-cups --part tray --path \"" + path + "\" --steps 3 --group " + group + " " + cam);
    ASSERT_EQ(r.status, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    if (std::string(group) == "off") {
      EXPECT_TRUE(j["riders"].empty());
      EXPECT_FALSE(j["steps"].back().contains("riders"));
      continue;
    }
    EXPECT_EQ(j["riders"], nlohmann::json({"cup-1", "cup-2", "cup-3"}));
    for (const auto& st : j["steps"])
      for (const char* cup : {"cup-1", "cup-2", "cup-3"}) EXPECT_EQ(st["riders"][cup], st["translation"]) << cup;
    EXPECT_GT(j["final"]["translation"][0].get<double>(), 0.1);
  }
}

// --hide NAME,...: a hidden part is no movement surface but still collides. The bolt dragged
// over the plate: shown, the plate is its surface; hidden, no step slides on a plate face (it
// moves in free space) and no step interpenetrates the plate (the brute-force reference, no
// code shared with the core). --section likewise keeps the cut-away half out of the choice.
TEST(ReplayCli, HiddenPartsAndTheSectionAreNoSurfacesButStillCollide) {
  const ofs::Scene scene = ofs::load_scene("builtin:bolt-plate");
  const std::string cam = "eye=0.0673,0.0959,0.1165 target=0,0.01825,0 up=0,1,0 fov=45";
  const ofs::Camera c = ofs::parse_camera(cam);
  const std::size_t plate = scene.part_index("plate"), bolt = scene.part_index("bolt");
  // The press: the first pixel down from the bolt's top centre whose ray hits the bolt first.
  const ofs::Bounds bb = scene.part_bounds(bolt);
  glm::dvec3 a = c.project({800, 600}, {bb.center().x, bb.max.y, bb.center().z});
  bool found = false;
  for (int dy = 0; dy < 200 && !found; ++dy) {
    const ofs::Ray r = c.ray({800, 600}, glm::dvec2(int(a.x), int(a.y) + dy) + glm::dvec2(0.5));
    const auto hb = ofs::raycast_part(scene, bolt, r), hp = ofs::raycast_part(scene, plate, r);
    if (hb && (!hp || hb->distance < hp->distance)) a.y = int(a.y) + dy, found = true;
  }
  ASSERT_TRUE(found);
  const glm::dvec3 b = c.project({800, 600}, {-0.03, 0.01, -0.03});
  char path[96];
  std::snprintf(path, sizeof path, "%d,%d %d,%d", int(a.x), int(a.y), int(b.x), int(b.y));
  const std::string base = "replay builtin:bolt-plate --part bolt --path \"" + std::string(path) +
                           "\" --steps 16 --camera \"" + cam + "\" --size 800x600";
  auto on_plate = [&](const nlohmann::json& st) {
    return !st["surface"].is_null() && st["surface"]["part"] == "plate";
  };
  auto translation = [](const nlohmann::json& st) {
    return glm::dvec3(st["translation"][0].get<double>(), st["translation"][1].get<double>(),
                      st["translation"][2].get<double>());
  };
  Result shown = run(base);
  ASSERT_EQ(shown.status, 0) << shown.err;
  const auto js = nlohmann::json::parse(shown.out);
  EXPECT_TRUE(std::all_of(js["steps"].begin() + 1, js["steps"].end(), on_plate))
      << "the shown plate is the surface: " << path;
  Result hidden = run(base + " --hide plate");
  ASSERT_EQ(hidden.status, 0) << hidden.err;
  const auto jh = nlohmann::json::parse(hidden.out);
  EXPECT_EQ(jh["hidden"], nlohmann::json::array({"plate"}));
  for (const auto& st : jh["steps"]) {
    EXPECT_FALSE(on_plate(st)) << st.dump();
    EXPECT_NE(ofs::reference_classify(scene, bolt, translation(st), {plate}), ofs::Relation::Penetrating) << st.dump();
  }
  // The section z < -0.02 cut away (normal -z, offset 0.02): the plate's far strip is no surface.
  Result cut = run(base + " --section 0,0,-1,0.02");
  ASSERT_EQ(cut.status, 0) << cut.err;
  const auto jc = nlohmann::json::parse(cut.out);
  EXPECT_EQ(jc["section"]["offset"].get<double>(), 0.02);
  for (const auto& st : jc["steps"]) {
    if (on_plate(st)) {
      // A face of the kept part: some corner at z >= -0.02.
      const ofs::Part& p = scene.parts[plate];
      const glm::uvec3 t = p.mesh.triangles[st["surface"]["face"].get<std::uint32_t>() - p.first_face];
      EXPECT_GE(std::max({p.world_vertex(t.x).z, p.world_vertex(t.y).z, p.world_vertex(t.z).z}), -0.02) << st.dump();
    }
    EXPECT_NE(ofs::reference_classify(scene, bolt, translation(st), {plate}), ofs::Relation::Penetrating) << st.dump();
  }
  expect_one_line(run(base + " --hide nut"), "--hide: unknown part 'nut'");
  expect_one_line(run(base + " --hide bolt"), "--hide: 'bolt' is the dragged part");
  expect_one_line(run(base + " --section 1,0,0"), "--section: '1,0,0' is not NX,NY,NZ,OFFSET");
  expect_one_line(run(base + " --section 0,0,0,1"), "--section: the normal of '0,0,0,1' is zero");
}

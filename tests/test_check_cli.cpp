// `ofs check` (the interference report) and the tolerance in `ofs info` / `ofs replay`: exit
// status 0 / 1 / 2, the JSON, and pair-by-pair agreement with the independent Epeck reference
// (tests/reference/reference.h) that knows the tolerance.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>

#include "geometry/builtin/scenes.h"
#include "geometry/builtin/turned.h"
#include "geometry/exact/interference.h"
#include "geometry/io/scene_io.h"
#include "geometry/tolerance.h"
#include "shell.h"
#include "src/core/scenarios.h"
#include "tests/reference/reference.h"

namespace fs = std::filesystem;
using namespace ofs;

namespace {

using Result = ofs::testing::CliResult;
Result run(const std::string& args) { return ofs::testing::run_ofs(args, "check"); }

void expect_one_line(const Result& r, const std::string& words) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << "expected '" << words << "' in: " << r.err;
}

// Every pair of parts: the report's verdict against the reference's, at the same tolerance.
void expect_agrees_with_reference(const Scene& s, double tol) {
  const InterferenceReport rep = check_interference(s, tol);
  std::map<std::pair<std::size_t, std::size_t>, const PairReport*> inter, contact;
  for (const PairReport& r : rep.interferences) inter[{r.a, r.b}] = &r;
  for (const PairReport& r : rep.contacts) contact[{r.a, r.b}] = &r;
  for (std::size_t a = 0; a < s.parts.size(); ++a)
    for (std::size_t b = a + 1; b < s.parts.size(); ++b) {
      const Relation ref = reference_classify(s, a, s.parts[a].translation, {b}, tol);
      const std::string what = s.source + ": " + s.parts[a].name + " / " + s.parts[b].name;
      EXPECT_EQ(inter.count({a, b}) > 0, ref == Relation::Penetrating) << what;
      EXPECT_EQ(contact.count({a, b}) > 0, ref == Relation::Contact) << what;
      const auto it = inter.find({a, b});
      if (it != inter.end() && it->second->depth > 0) {
        // The core's depth is an upper bound of the reference's bisected one.
        const double d = reference_depth(s, a, s.parts[a].translation, b);
        const double core = it->second->depth;
        EXPECT_GE(core, d * (1 - 1e-9)) << what;
        EXPECT_LE(core, d * (1 + 1e-5) + 1e-15) << what;
      }
    }
}

}  // namespace

TEST(CheckCli, CleanSceneExitsZeroAndListsContacts) {
  Result r = run("check builtin:bolt-plate --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tolerance"], 0.0);
  EXPECT_EQ(j["parts"], 2);
  EXPECT_TRUE(j["interferences"].empty());
  ASSERT_EQ(j["contacts"].size(), 1u);  // the bolt stands on the plate
  EXPECT_EQ(j["contacts"][0]["a"], "plate");
  EXPECT_EQ(j["contacts"][0]["b"], "bolt");
}

TEST(CheckCli, StoredPressFitExitsOneWithDepthAndWitness) {
  Result r = run("check builtin:turned-pin-stored --json");
  ASSERT_EQ(r.status, 1) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["tolerance"].get<double>(), 0.0);
  ASSERT_EQ(j["interferences"].size(), 1u);
  EXPECT_EQ(j["interferences"][0]["a"], "block");
  EXPECT_EQ(j["interferences"][0]["b"], "pin");
  EXPECT_GT(j["interferences"][0]["depth"].get<double>(), 1e-6);
  EXPECT_EQ(j["interferences"][0]["point"].size(), 3u);
  ASSERT_EQ(j["contacts"].size(), 1u);
  EXPECT_EQ(j["contacts"][0]["b"], "wall");
  // The text form says the same in lines.
  Result t = run("check builtin:turned-pin-stored");
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.out.find("interference: 'block' and 'pin', depth"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("1 interfering pairs, 1 pairs in contact"), std::string::npos) << t.out;
}

TEST(CheckCli, ToleranceZeroSeesFloatRoundingAsInterference) {
  // The pin rests on the block's tilted top: at the data's tolerance a contact; at 0, its
  // float32 rounding crosses the face.
  EXPECT_EQ(run("check builtin:turned-pin").status, 0);
  EXPECT_EQ(run("check builtin:turned-pin --tolerance 0").status, 1);
  Result info = run("info builtin:turned-pin --json");
  ASSERT_EQ(info.status, 0) << info.err;
  auto j = nlohmann::json::parse(info.out);
  EXPECT_GT(j["tolerance"]["length"].get<double>(), 0.0);
  EXPECT_EQ(j["tolerance"]["from"], "4 float32 ulps of the largest coordinate");
  EXPECT_EQ(nlohmann::json::parse(run("info builtin:bolt-plate --json").out)["tolerance"]["length"], 0.0);
  EXPECT_EQ(nlohmann::json::parse(run("info builtin:turned-pin --json --tolerance 1e-5").out)["tolerance"]["length"],
            1e-5);
}

TEST(CheckCli, AgreesWithTheReferencePairByPair) {
  for (const std::string name : {"turned-pin", "turned-pin-stored", "chair-assembly", "bolt-plate-loose"}) {
    const Scene s = make_builtin_scene(name);
    expect_agrees_with_reference(s, default_tolerance(s));
  }
  const Scene s = make_builtin_scene("turned-pin");
  expect_agrees_with_reference(s, 0.0);  // the rounding's crossing, found by both
}

TEST(CheckCli, BadInputIsOneLineExitTwo) {
  expect_one_line(run("check /nonexistent/scene.glb"), "no such file");
  expect_one_line(run("check builtin:bolt-plate --tolerance -1"), "--tolerance");
  expect_one_line(run("check builtin:bolt-plate --tolerance abc"), "--tolerance");
  expect_one_line(run("check builtin:bolt-plate --frobnicate"), "unknown option");
  expect_one_line(run("check"), "check SCENE");
}

TEST(ReplayCli, ReportsToleranceStoredPairsAndEngagedSteps) {
  // The seated press fit: the pin is stored interfering with the block; nudged on screen it
  // stays engaged (a stored pair may stay as deep as stored), and no step is penetrating.
  const Scene s = make_builtin_scene("turned-pin-stored");
  TurnedFitParams p;  // the scene's (geometry/builtin/scenes.cpp)
  p.clearance = -0.004, p.hole_segments = 24, p.pin_segments = 17, p.seated = true, p.wall = true;
  TurnedFitInfo info;
  make_turned_fit(p, &info);
  const glm::dvec3 head_top = info.pin_tip + (info.shaft_length + 0.006) * info.axis;
  const glm::dvec2 press = pixel_of(s.cameras.at(0), Viewport{800, 600}, head_top);
  const std::string px = std::to_string(int(press.x)) + "," + std::to_string(int(press.y));
  const std::string px2 = std::to_string(int(press.x) + 2) + "," + std::to_string(int(press.y));
  Result r = run("replay builtin:turned-pin-stored --part pin --path \"" + px + " " + px2 + "\" --steps 2");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["tolerance"].get<double>(), default_tolerance(s));
  ASSERT_EQ(j["stored"].size(), 1u);
  EXPECT_EQ(j["stored"][0]["part"], "block");
  EXPECT_GT(j["stored"][0]["depth"].get<double>(), 0.0);
  ASSERT_FALSE(j["steps"].empty());
  for (const auto& st : j["steps"]) {
    EXPECT_FALSE(st["penetrating"].get<bool>());
    ASSERT_TRUE(st["engaged"].is_array());
  }
  EXPECT_EQ(j["steps"][0]["engaged"], nlohmann::json::array({"block"}));
}

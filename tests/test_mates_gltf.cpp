// Mates in glTF (issue 16): saved as node extras.ofs_mates (a new document and the edited
// original alike), loaded back equal, removed from the file when released, checked by the
// Khronos validator; a malformed entry fails the load with one line naming the node and field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "gltf_validator.h"

namespace fs = std::filesystem;
using namespace ofs;

namespace {

fs::path temp_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("ofs_mates_gltf_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Mate axial() {
  Mate m;
  m.kind = MateKind::Axial;
  m.part = "bolt";
  m.other = "plate";
  m.axis = {0.0, 1.0, 0.0};
  m.point = {0.0, 0.0125, 0.0};
  m.clearance = 5.0e-5;
  return m;
}

void expect_same(const Mate& a, const Mate& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.part, b.part);
  EXPECT_EQ(a.other, b.other);
  EXPECT_EQ(a.axis, b.axis);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.clearance, b.clearance);
  EXPECT_EQ(a.part_face, b.part_face);
  EXPECT_EQ(a.other_face, b.other_face);
}

}  // namespace

TEST(MatesGltf, SavedAsNodeExtrasAndLoadedBackEqual) {
  const fs::path d = temp_dir("round");
  Scene s = make_builtin_scene("bolt-plate-loose");
  s.mates.push_back(axial());
  Mate planar;
  planar.kind = MateKind::Planar;
  planar.part = "plate";
  planar.other = "bolt";
  planar.axis = {0.0, -1.0, 0.0};
  planar.point = {0.1, 0.0, -0.2};
  planar.part_face = 3;
  planar.other_face = 17;
  s.mates.push_back(planar);
  save_scene(s, (d / "fresh.gltf").string());
  EXPECT_EQ(ofs::testing::validator_problem(d / "fresh.gltf"), "");
  Scene back = load_scene((d / "fresh.gltf").string());
  ASSERT_EQ(back.mates.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const Mate& want = s.mates[k];
    const auto got = mates_of(back.mates, want.part);
    ASSERT_EQ(got.size(), 1u) << want.part;
    expect_same(back.mates[got[0]], want);
  }
  // The opened document edited: the bolt's mate released (gone from its node), the plate's kept.
  back.mates.erase(back.mates.begin() + long(mates_of(back.mates, "bolt")[0]));
  save_scene(back, (d / "edited.gltf").string());
  EXPECT_EQ(ofs::testing::validator_problem(d / "edited.gltf"), "");
  const nlohmann::json doc = nlohmann::json::parse(std::ifstream(d / "edited.gltf"));
  for (const auto& n : doc["nodes"])
    if (n.value("name", "") == "bolt") {
      EXPECT_FALSE(n.contains("extras")) << n.dump();
    }
  const Scene again = load_scene((d / "edited.gltf").string());
  ASSERT_EQ(again.mates.size(), 1u);
  expect_same(again.mates[0], planar);
  fs::remove_all(d);
}

TEST(MatesGltf, AMalformedMateFailsTheLoadWithOneLine) {
  const fs::path d = temp_dir("bad");
  Scene s = make_builtin_scene("bolt-plate-loose");
  s.mates.push_back(axial());
  save_scene(s, (d / "good.gltf").string());
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(d / "good.gltf"));
  auto with = [&](const std::string& key, const nlohmann::json& value) {
    nlohmann::json doc = good;
    for (auto& n : doc["nodes"])
      if (n.value("name", "") == "bolt") n["extras"]["ofs_mates"][0][key] = value;
    const fs::path f = d / ("bad-" + key + ".gltf");
    std::ofstream(f) << doc.dump();
    return f;
  };
  auto refused = [&](const fs::path& f, const std::string& words) {
    try {
      load_scene(f.string());
      ADD_FAILURE() << "loaded " << f;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(words), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  };
  refused(with("kind", "hinge"), "extras.ofs_mates[0].kind 'hinge' is not axial, planar or pocket");
  refused(with("axis", {1, 2}), "extras.ofs_mates[0].axis is not 3 numbers");
  refused(with("axis", {1, 1, 0}), "extras.ofs_mates[0].axis is not a unit vector");
  refused(with("other", 7), "extras.ofs_mates[0].other is not a string");
  refused(with("clearance", "wide"), "extras.ofs_mates[0].clearance is not a number");
  // A mate with a part the file does not have is dropped, and said so.
  const Scene dropped = load_scene(with("other", "nothing").string());
  EXPECT_TRUE(dropped.mates.empty());
  bool said = false;
  for (const std::string& n : dropped.notes)
    said = said || n.find("mate of 'bolt' with 'nothing' dropped") != std::string::npos;
  EXPECT_TRUE(said);
  fs::remove_all(d);
}

// `ofs check` lists the file's mates, in its text and in its JSON.
TEST(MatesGltf, CheckListsTheMates) {
  const fs::path d = temp_dir("check");
  Scene s = make_builtin_scene("bolt-plate-loose");
  s.mates.push_back(axial());
  save_scene(s, (d / "mated.gltf").string());
  const auto text = ofs::testing::run_ofs("check '" + (d / "mated.gltf").string() + "'", "mates_check");
  EXPECT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("mate: 'bolt' axial with 'plate', axis (0, 1, 0), clearance 5e-05 m"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find(", 1 mates"), std::string::npos) << text.out;
  const auto js = ofs::testing::run_ofs("check '" + (d / "mated.gltf").string() + "' --json", "mates_check");
  ASSERT_EQ(js.status, 0) << js.err;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  ASSERT_EQ(j["mates"].size(), 1u);
  EXPECT_EQ(j["mates"][0]["kind"], "axial");
  EXPECT_EQ(j["mates"][0]["part"], "bolt");
  EXPECT_EQ(j["mates"][0]["other"], "plate");
  EXPECT_EQ(j["mates"][0]["clearance"].get<double>(), 5e-5);
  fs::remove_all(d);
}

// Saving glTF: round trips on copies of the shared models (the moved part lands exactly where
// it was moved, every other JSON member is unchanged, a .glb's BIN chunk is kept byte for
// byte), format changes across folders, atomic failure that leaves the original untouched,
// and fresh documents for scenes without a glTF origin (mesh files, built-in scenes).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include <nlohmann/json.hpp>

#include "geometry/builtin_scenes.h"
#include "geometry/error.h"
#include "geometry/scene_io.h"

using namespace ofs;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(OFS_SHARED_DIR) / "data" / "gltf";

// A fresh temporary folder per test, removed (made writable first) at the end.
class Save : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ofs_gltf_save_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    for (auto& e : fs::recursive_directory_iterator(dir_, ec)) ::chmod(e.path().c_str(), 0755);
    ::chmod(dir_.c_str(), 0755);
    fs::remove_all(dir_, ec);
  }
  // Copies model files into a sub-folder of the temporary folder; never writes into shared/.
  fs::path copy(const std::string& sub, const std::vector<std::string>& files, const std::string& into = "in") {
    fs::path d = dir_ / into;
    fs::create_directories(d);
    for (const auto& f : files) fs::copy_file(kData / sub / f, d / f, fs::copy_options::overwrite_existing);
    return d;
  }
  fs::path dir_;
};

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Glb {
  json doc;
  std::string bin;
};

Glb read_any(const fs::path& p) {
  std::string s = bytes_of(p);
  Glb g;
  if (s.compare(0, 4, "glTF") != 0) {
    g.doc = json::parse(s);
    return g;
  }
  std::uint32_t jlen, blen;
  std::memcpy(&jlen, s.data() + 12, 4);
  g.doc = json::parse(s.substr(20, jlen));
  if (s.size() > 20 + jlen) {
    std::memcpy(&blen, s.data() + 20 + jlen, 4);
    g.bin = s.substr(28 + jlen, blen);
  }
  return g;
}

// The document with "translation" and "matrix" removed from the given nodes.
json without_transforms(json doc, const std::vector<int>& nodes) {
  for (int n : nodes) {
    doc["nodes"][n].erase("translation");
    doc["nodes"][n].erase("matrix");
  }
  return doc;
}

const Part& by_node(const Scene& s, int node) {
  for (const Part& p : s.parts)
    if (p.gltf_node == node) return p;
  throw std::runtime_error("no part for node " + std::to_string(node));
}

Bounds bounds_of(const Scene& s, const Part& p) { return s.part_bounds(static_cast<std::size_t>(&p - s.parts.data())); }

void expect_shifted(const Bounds& before, const Bounds& after, const glm::dvec3& t, double tol) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(after.min[k], before.min[k] + t[k], tol) << "axis " << k;
    EXPECT_NEAR(after.max[k], before.max[k] + t[k], tol) << "axis " << k;
  }
}

// Moves the part of `node`, saves to `out`, reloads; checks every part's bounds and returns
// the reloaded scene.
Scene move_save_reload(const fs::path& in, int node, glm::dvec3 t, const fs::path& out) {
  Scene s = load_scene(in.string());
  std::vector<Bounds> before;
  for (std::size_t i = 0; i < s.parts.size(); ++i) before.push_back(s.part_bounds(i));
  s.parts[static_cast<std::size_t>(&by_node(s, node) - s.parts.data())].translation = t;
  save_scene(s, out.string());
  Scene r = load_scene(out.string());
  EXPECT_EQ(r.parts.size(), s.parts.size());
  for (std::size_t i = 0; i < s.parts.size(); ++i) {
    const Part& q = by_node(r, s.parts[i].gltf_node);
    EXPECT_EQ(q.name, s.parts[i].name);
    EXPECT_EQ(q.translation, glm::dvec3(0.0));
    expect_shifted(before[i], bounds_of(r, q), s.parts[i].gltf_node == node ? t : glm::dvec3(0.0), 1e-9);
  }
  return r;
}

TEST_F(Save, GltfRoundTripMovesOnlyThatNode) {
  fs::path d = copy("Box/glTF", {"Box.gltf", "Box0.bin"});
  const json original = json::parse(bytes_of(d / "Box.gltf"));
  const glm::dvec3 t(0.125, -0.25, 0.5);
  move_save_reload(d / "Box.gltf", 1, t, d / "moved.gltf");
  const json saved = json::parse(bytes_of(d / "moved.gltf"));
  EXPECT_EQ(without_transforms(saved, {1}), without_transforms(original, {1}));
  // Node 1's parent (node 0) rotates -90 deg about X: P_lin^-1 t = (tx, -tz, ty).
  ASSERT_TRUE(saved["nodes"][1].contains("translation"));
  EXPECT_NEAR(saved["nodes"][1]["translation"][0].get<double>(), 0.125, 1e-15);
  EXPECT_NEAR(saved["nodes"][1]["translation"][1].get<double>(), -0.5, 1e-15);
  EXPECT_NEAR(saved["nodes"][1]["translation"][2].get<double>(), -0.25, 1e-15);
}

TEST_F(Save, SavingOverTheSourceFileWorks) {
  fs::path d = copy("OrientationTest/glTF", {"OrientationTest.gltf", "OrientationTest.bin"});
  const json original = json::parse(bytes_of(d / "OrientationTest.gltf"));
  // Node 1 (ArrowX2) has a "matrix"; node 0 (ArrowX1) has TRS.
  move_save_reload(d / "OrientationTest.gltf", 1, {1.5, 0.0, -2.25}, d / "OrientationTest.gltf");
  json saved = json::parse(bytes_of(d / "OrientationTest.gltf"));
  EXPECT_EQ(without_transforms(saved, {1}), without_transforms(original, {1}));
  EXPECT_NEAR(saved["nodes"][1]["matrix"][12].get<double>(), -5.0 + 1.5, 1e-12);
  EXPECT_NEAR(saved["nodes"][1]["matrix"][14].get<double>(), -2.25, 1e-12);
  move_save_reload(d / "OrientationTest.gltf", 0, {0.0, 3.0, 0.0}, d / "OrientationTest.gltf");
  saved = json::parse(bytes_of(d / "OrientationTest.gltf"));
  EXPECT_EQ(without_transforms(saved, {0, 1}), without_transforms(original, {0, 1}));
}

TEST_F(Save, MovingAParentKeepsChildPartsInPlace) {
  // CesiumMilkTruck: the truck body (node 4) is the parent of the wheels' nodes (1, 3 -> 0, 2),
  // all under a rotated root. Moving the body must not move the wheel parts.
  fs::path d = copy("CesiumMilkTruck/glTF", {"CesiumMilkTruck.gltf", "CesiumMilkTruck_data.bin"});
  const json original = json::parse(bytes_of(d / "CesiumMilkTruck.gltf"));
  move_save_reload(d / "CesiumMilkTruck.gltf", 4, {0.3, 0.7, -1.1}, d / "out.gltf");
  const json saved = json::parse(bytes_of(d / "out.gltf"));
  EXPECT_EQ(without_transforms(saved, {0, 2, 4}), without_transforms(original, {0, 2, 4}));
  // A wheel alone: only its node changes.
  move_save_reload(d / "CesiumMilkTruck.gltf", 2, {0.0, 0.0, 0.5}, d / "wheel.gltf");
  EXPECT_EQ(without_transforms(json::parse(bytes_of(d / "wheel.gltf")), {2}), without_transforms(original, {2}));
}

TEST_F(Save, GlbRoundTripKeepsBinChunkByteForByte) {
  fs::path d = copy("GlamVelvetSofa/glTF-Binary", {"GlamVelvetSofa.glb"});
  const Glb original = read_any(d / "GlamVelvetSofa.glb");
  move_save_reload(d / "GlamVelvetSofa.glb", 0, {0.0, 0.0, 0.75}, d / "moved.glb");
  const Glb saved = read_any(d / "moved.glb");
  EXPECT_EQ(saved.bin, original.bin);
  EXPECT_EQ(without_transforms(saved.doc, {0}), without_transforms(original.doc, {0}));
  EXPECT_EQ(bytes_of(d / "moved.glb").size() % 4, 0u);
}

TEST_F(Save, FormatChangesAcrossFoldersKeepBuffersWorking) {
  fs::path gltf = copy("Duck/glTF", {"Duck.gltf", "Duck0.bin", "DuckCM.png"});
  fs::create_directories(dir_ / "elsewhere");
  Scene a = move_save_reload(gltf / "Duck.gltf", 2, {1, 2, 3}, dir_ / "elsewhere" / "duck.glb");
  Scene b = move_save_reload(gltf / "Duck.gltf", 2, {1, 2, 3}, dir_ / "elsewhere" / "duck.gltf");
  EXPECT_EQ(a.face_count(), 4212u);
  EXPECT_EQ(b.face_count(), 4212u);
  // Saved in another folder as .gltf: the buffer and the image travel inside the file.
  const json doc = json::parse(bytes_of(dir_ / "elsewhere" / "duck.gltf"));
  EXPECT_EQ(doc["buffers"][0]["uri"].get<std::string>().rfind("data:application/octet-stream;base64,", 0), 0u);
  EXPECT_EQ(doc["images"][0]["uri"].get<std::string>().rfind("data:image/png;base64,", 0), 0u);

  fs::path glb = copy("Box/glTF-Binary", {"Box.glb"}, "glb");
  Scene c = move_save_reload(glb / "Box.glb", 1, {0, 0, -1}, dir_ / "elsewhere" / "box.gltf");
  EXPECT_EQ(c.face_count(), 12u);
  const Glb orig = read_any(glb / "Box.glb");
  const json box = json::parse(bytes_of(dir_ / "elsewhere" / "box.gltf"));
  json box_no_uri = box;
  box_no_uri["buffers"][0].erase("uri");  // the BIN chunk became a data URI; all else is as it was
  EXPECT_EQ(without_transforms(box_no_uri, {1}), without_transforms(orig.doc, {1}));
}

TEST_F(Save, FailedSaveLeavesTheOriginalByteIdentical) {
  fs::path d = copy("Box/glTF", {"Box.gltf", "Box0.bin"});
  const std::string before = bytes_of(d / "Box.gltf");
  Scene s = load_scene((d / "Box.gltf").string());
  s.parts[0].translation = {1, 0, 0};
  auto expect_fails = [&](const fs::path& out) {
    try {
      save_scene(s, out.string());
      ADD_FAILURE() << "saving to " << out << " succeeded";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(out.string() + ": cannot save", 0), 0u) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    EXPECT_EQ(bytes_of(d / "Box.gltf"), before);
    for (auto& e : fs::directory_iterator(d))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  };
  // Read-only folder: only meaningful where permissions are enforced (not for root).
  if (::geteuid() != 0) {
    ASSERT_EQ(::chmod(d.c_str(), 0555), 0);
    expect_fails(d / "Box.gltf");
    expect_fails(d / "new.gltf");
    ::chmod(d.c_str(), 0755);
  }
  // The rename fails: the target is an existing directory.
  fs::create_directories(d / "taken.gltf");
  expect_fails(d / "taken.gltf");
  // The folder does not exist.
  expect_fails(d / "no_such_folder" / "x.glb");
  // Not a glTF name.
  EXPECT_THROW(save_scene(s, (d / "x.obj").string()), Error);
}

TEST_F(Save, MeshFileSceneGetsAFreshDocument) {
  const fs::path off = dir_ / "tet.off";
  std::ofstream(off) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  for (const char* name : {"tet.gltf", "tet.glb"}) {
    Scene s = load_scene(off.string());
    s.parts[0].translation = {0.5, 0.25, -2};
    const Bounds b = s.part_bounds(0);
    save_scene(s, (dir_ / name).string());
    Scene r = load_scene((dir_ / name).string());
    ASSERT_EQ(r.parts.size(), 1u);
    EXPECT_EQ(r.parts[0].name, "tet");
    EXPECT_EQ(r.parts[0].triangle_count(), 4u);
    EXPECT_TRUE(r.parts[0].info.closed);
    expect_shifted(b, r.part_bounds(0), glm::dvec3(0.0), 0.0);  // exact: coordinates are floats
  }
}

TEST_F(Save, DoublePositionsSurviveAndStaleCopiesAreIgnored) {
  const fs::path off = dir_ / "fine.off";
  // 0.1 and 1/3 are not floats: only the double copy keeps them.
  std::ofstream(off) << std::setprecision(17) << "OFF\n3 1 0\n0.1 0 0\n1 0.3333333333333333 0\n0 1 0.7\n3 0 1 2\n";
  Scene s = load_scene(off.string());
  ASSERT_EQ(s.parts[0].mesh.vertices[0].x, 0.1);
  save_scene(s, (dir_ / "fine.gltf").string());
  Scene r = load_scene((dir_ / "fine.gltf").string());
  EXPECT_EQ(r.parts[0].mesh.vertices, s.parts[0].mesh.vertices);
  EXPECT_TRUE(r.notes.empty() || r.notes[0].find("ofs_positions_f64") == std::string::npos);
  // A copy that no longer matches POSITION (as after another tool edited the floats) or does
  // not fit it is ignored: the floats win, with a note.
  json doc = json::parse(bytes_of(dir_ / "fine.gltf"));
  json shifted = doc["bufferViews"][2];
  shifted["byteOffset"] = shifted["byteOffset"].get<int>() - 8;  // doubles read one slot early
  doc["bufferViews"].push_back(shifted);
  for (int view : {3, 1}) {
    doc["meshes"][0]["primitives"][0]["extras"]["ofs_positions_f64"]["bufferView"] = view;
    std::ofstream(dir_ / "stale.gltf") << doc.dump();
    Scene q = load_scene((dir_ / "stale.gltf").string());
    EXPECT_EQ(q.parts[0].mesh.vertices[0].x, double(0.1f));
    bool noted = false;
    for (const auto& n : q.notes) noted = noted || n.find("ofs_positions_f64 ignored") != std::string::npos;
    EXPECT_TRUE(noted) << view;
  }
}

TEST_F(Save, DeepHierarchyLoadsAndSavesWithoutRecursion) {
  // A chain of 50,000 nodes, each translating by 1 mm along x, with the triangle at the end.
  const int depth = 50000;
  std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::string bin(reinterpret_cast<const char*>(pos.data()), 36);
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (std::size_t i = 0; i < bin.size(); i += 3) {
    std::uint32_t v = std::uint8_t(bin[i]) << 16 | std::uint8_t(bin[i + 1]) << 8 | std::uint8_t(bin[i + 2]);
    for (int k = 18; k >= 0; k -= 6) b64 += t[v >> k & 63];
  }
  json doc = {{"asset", {{"version", "2.0"}}}, {"scenes", {{{"nodes", {0}}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
              {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
              {"buffers", {{{"byteLength", 36}, {"uri", "data:application/octet-stream;base64," + b64}}}}};
  json nodes = json::array();
  for (int i = 0; i < depth; ++i) {
    json n = {{"translation", {0.001, 0, 0}}};
    if (i + 1 < depth) n["children"] = {i + 1};
    else n["mesh"] = 0;
    nodes.push_back(n);
  }
  doc["nodes"] = nodes;
  const fs::path in = dir_ / "deep.gltf";
  std::ofstream(in) << doc.dump();
  Scene r = move_save_reload(in, depth - 1, {0, 0, 1}, dir_ / "deep_out.gltf");
  EXPECT_NEAR(r.part_bounds(0).min.x, depth * 0.001, 1e-6);
}

TEST_F(Save, BuiltinScenesExportAndLoadBack) {
  const std::vector<std::string> names = builtin_scene_names();
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    Scene s = load_scene("builtin:" + name);
    for (const char* ext : {".gltf", ".glb"}) {
      const fs::path out = dir_ / (name + ext);
      save_scene(s, out.string());
      Scene r = load_scene(out.string());
      ASSERT_EQ(r.parts.size(), s.parts.size()) << out;
      EXPECT_EQ(r.cameras.size(), s.cameras.size()) << out;
      for (std::size_t i = 0; i < s.parts.size(); ++i) {
        EXPECT_EQ(r.parts[i].name, s.parts[i].name);
        ASSERT_EQ(r.parts[i].triangle_count(), s.parts[i].triangle_count());
        EXPECT_EQ(r.parts[i].mesh.triangles, s.parts[i].mesh.triangles);
        // Exact: the double copy beside the float POSITION is used on loading.
        EXPECT_EQ(r.parts[i].mesh.vertices, s.parts[i].mesh.vertices) << name << " " << s.parts[i].name;
        EXPECT_EQ(r.part_bounds(i).min, s.part_bounds(i).min);
        EXPECT_EQ(r.part_bounds(i).max, s.part_bounds(i).max);
      }
    }
  }
}

}  // namespace

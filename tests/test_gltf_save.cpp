// Saving glTF: round trips on copies of the shared models (the moved part lands exactly where
// it was moved, every other JSON member is unchanged, a .glb's BIN chunk is kept byte for
// byte), format changes across folders, atomic failure that leaves the original untouched,
// and fresh documents for scenes without a glTF origin (mesh files, built-in scenes); turned
// parts saved into the original document (full node transforms), and repeated saves over the
// opened file from the document held in memory. Saved files pass the Khronos glTF-Validator
// (where tools/node_modules has it).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/io/gltf_load.h"
#include "geometry/io/scene_io.h"
#include "gltf_validator.h"
#include "shell.h"

using namespace ofs;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(OFS_SHARED_DIR) / "data" / "gltf";

// A fresh temporary folder per test, removed (made writable first) at the end.
class Save : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ofs_gltf_save_" + std::to_string(::getpid()) + "_" +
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

using ofs::testing::capture;

// The validator (tests/gltf_validator.h), saying when it is not installed.
std::string validator_problem(const fs::path& file) {
  if (!ofs::testing::validator_installed())
    std::cout << "[ NOTE ] glTF-Validator not installed (npm install --prefix tools); " << file << " not validated\n";
  return ofs::testing::validator_problem(file);
}

// A quarter turn of part i about the world Y axis through its bounds centre, as the viewer's
// R key makes it: the new transform (translation kept).
glm::dmat4 quarter_turn_y(const Scene& s, std::size_t i) {
  const Part& p = s.parts[i];
  const glm::dvec3 c = s.part_bounds(i).center();
  glm::dmat4 r(0.0);
  r[3][3] = 1.0;
  r[1][1] = 1.0;
  r[2][0] = 1.0;   // z -> x
  r[0][2] = -1.0;  // x -> -z
  const glm::dmat3 r3(r);
  glm::dmat4 out = r * p.transform;
  out[3] += glm::dvec4(r3 * p.translation - r3 * c + c - p.translation, 0.0);
  return out;
}

// Every part of `got` (matched by node) has each vertex where `want` puts it, to `tol`.
void expect_same_world(const Scene& want, const Scene& got, double tol) {
  ASSERT_EQ(got.parts.size(), want.parts.size());
  for (const Part& w : want.parts) {
    const Part& g = by_node(got, w.gltf_node);
    ASSERT_EQ(g.mesh.vertices.size(), w.mesh.vertices.size()) << w.name;
    double worst = 0.0;
    for (std::size_t v = 0; v < w.mesh.vertices.size(); ++v)
      worst = std::max(worst, glm::length(g.world_vertex(v) - w.world_vertex(v)));
    EXPECT_LE(worst, tol) << "part '" << w.name << "' (node " << w.gltf_node << ")";
  }
}

// The document with every transform member removed from the given nodes.
json without_trs(json doc, const std::vector<int>& nodes) {
  for (int n : nodes)
    for (const char* k : {"translation", "rotation", "scale", "matrix"}) doc["nodes"][n].erase(k);
  return doc;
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

// Box.gltf with a second box node below its mesh node: node 1 (a part) has a child part,
// node 2, with a translation, a rotation and a non-uniform scale.
fs::path box_with_child_part(const fs::path& d) {
  json doc = json::parse(bytes_of(d / "Box.gltf"));
  doc["nodes"][1]["children"] = {2};
  doc["nodes"].push_back({{"name", "child"},
                          {"mesh", 0},
                          {"translation", {2.0, 0.0, 0.5}},
                          {"rotation", {0.25881904510252074, 0.0, 0.0, 0.9659258262890683}},
                          {"scale", {1.0, 2.0, 1.0}}});
  std::ofstream(d / "nested.gltf") << doc.dump(2);
  return d / "nested.gltf";
}

TEST_F(Save, TurnedPartsSaveIntoTheOriginalDocument) {
  // A part under a matrix parent (Box node 1), a TRS node with a non-uniform scale and a
  // matrix node (OrientationTest 0 and 1), a part with a child part (whose node gets the
  // opposite correction, so it stays where it was), each saved over its source file.
  struct Case {
    std::string model, file, bin;
    int node;
    std::vector<int> edited;  // the nodes whose transforms may change
  };
  const std::vector<Case> cases = {
      {"Box", "Box.gltf", "Box0.bin", 1, {1}},
      {"OrientationTest", "OrientationTest.gltf", "OrientationTest.bin", 0, {0}},
      {"OrientationTest", "OrientationTest.gltf", "OrientationTest.bin", 1, {1}},
      {"Box", "nested.gltf", "Box0.bin", 1, {1, 2}},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file + " node " + std::to_string(c.node));
    const std::string plain = c.file == "nested.gltf" ? "Box.gltf" : c.file;
    const fs::path d = copy(c.model + "/glTF", {plain, c.bin}, "turn" + std::to_string(k++));
    const fs::path in = c.file == "nested.gltf" ? box_with_child_part(d) : d / c.file;
    const json original = json::parse(bytes_of(in));
    SourceDocument doc;
    Scene s = load_scene(in.string(), doc);
    ASSERT_FALSE(doc.empty());
    const std::size_t i = static_cast<std::size_t>(&by_node(s, c.node) - s.parts.data());
    s.parts[i].translation = {0.25, -0.125, 0.5};
    s.parts[i].transform = quarter_turn_y(s, i);
    save_scene(s, in.string(), doc);
    const Scene r = load_scene(in.string());
    expect_same_world(s, r, 1e-12);
    // The original document, edited only in the turned node and the parts below it; a matrix
    // node stays a matrix node, a TRS node stays TRS.
    const json saved = json::parse(bytes_of(in));
    EXPECT_EQ(without_trs(saved, c.edited), without_trs(original, c.edited));
    for (int n : c.edited) {
      EXPECT_NE(saved["nodes"][n], original["nodes"][n]) << "node " << n;
      EXPECT_EQ(saved["nodes"][n].contains("matrix"), original["nodes"][n].contains("matrix")) << "node " << n;
    }
    EXPECT_EQ(validator_problem(in), "");
  }
}

TEST_F(Save, TurnsThatANodeCannotHoldAreRefusedWithOneLine) {
  // (1) A child part under a non-uniformly scaled parent: turned about world Y it would shear
  // in the child's frame. (2) The milk truck: its root's quaternion is not quite unit, so a
  // turned body leaves its animated wheel nodes a trace of shear that TRS cannot hold, and an
  // animation needs TRS. Both saves fail, naming the node, and leave the file as it was.
  fs::path d = copy("Box/glTF", {"Box.gltf", "Box0.bin"});
  json doc = json::parse(bytes_of(d / "Box.gltf"));
  doc["nodes"][0].erase("matrix");
  doc["nodes"][0]["scale"] = {1.0, 3.0, 1.0};
  doc["nodes"][0]["rotation"] = {0.0, 0.0, 0.3826834323650898, 0.9238795325112867};  // 45 deg about Z
  std::ofstream(d / "scaled.gltf") << doc.dump();
  const fs::path truck = copy("CesiumMilkTruck/glTF", {"CesiumMilkTruck.gltf", "CesiumMilkTruck_data.bin"}, "truck");
  const std::vector<std::tuple<fs::path, int, std::string>> cases = {
      {d / "scaled.gltf", 1, "node 1: the new transform is not translation * rotation * scale"},
      {truck / "CesiumMilkTruck.gltf", 4, "node 0: an animated node's new transform is not exactly"}};
  for (const auto& [file, node, want] : cases) {
    const std::string before = bytes_of(file);
    SourceDocument sd;
    Scene s = load_scene(file.string(), sd);
    const std::size_t i = static_cast<std::size_t>(&by_node(s, node) - s.parts.data());
    s.parts[i].transform = quarter_turn_y(s, i);
    try {
      save_scene(s, file.string(), sd);
      ADD_FAILURE() << file << ": the turn was saved";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(want), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    EXPECT_EQ(bytes_of(file), before);
  }
}

TEST_F(Save, TurnedPartInAGlbKeepsItsBinChunk) {
  fs::path d = copy("GlamVelvetSofa/glTF-Binary", {"GlamVelvetSofa.glb"});
  const Glb original = read_any(d / "GlamVelvetSofa.glb");
  SourceDocument doc;
  Scene s = load_scene((d / "GlamVelvetSofa.glb").string(), doc);
  s.parts[0].transform = quarter_turn_y(s, 0);
  save_scene(s, (d / "turned.glb").string(), doc);
  const Glb saved = read_any(d / "turned.glb");
  EXPECT_EQ(saved.bin, original.bin);
  EXPECT_EQ(without_trs(saved.doc, {s.parts[0].gltf_node}), without_trs(original.doc, {s.parts[0].gltf_node}));
  expect_same_world(s, load_scene((d / "turned.glb").string()), 1e-12);
  EXPECT_EQ(validator_problem(d / "turned.glb"), "");
}

TEST_F(Save, SavingTwiceOverTheOpenedFileEditsTheDocumentAsLoaded) {
  // Open a copy, move, save over it, move again (and turn), save over it again: the file
  // holds the second pose, not the first one added twice, and no other file appears.
  for (const std::string name : {"Box.gltf", "Box.glb"}) {
    SCOPED_TRACE(name);
    const bool glb = name == "Box.glb";
    const fs::path d =
        glb ? copy("Box/glTF-Binary", {"Box.glb"}, "twice_glb") : copy("Box/glTF", {"Box.gltf", "Box0.bin"}, "twice");
    const fs::path in = d / name;
    const Glb original = read_any(in);
    SourceDocument doc;
    Scene s = load_scene(in.string(), doc);
    const Scene loaded = s;
    s.parts[0].translation = {1.0, 0.5, -0.25};
    save_scene(s, in.string(), doc);
    expect_same_world(s, load_scene(in.string()), 1e-12);
    s.parts[0].translation = {-2.0, 0.75, 3.0};
    save_scene(s, in.string(), doc);
    Scene r = load_scene(in.string());
    expect_same_world(s, r, 1e-12);
    expect_shifted(loaded.part_bounds(0), r.part_bounds(0), {-2.0, 0.75, 3.0}, 1e-12);
    EXPECT_EQ(validator_problem(in), "");
    // A turn on top, a third save; then back to the loaded pose, a fourth: the file's node is
    // the original's again, bit for bit.
    s.parts[0].transform = quarter_turn_y(s, 0);
    save_scene(s, in.string(), doc);
    expect_same_world(s, load_scene(in.string()), 1e-12);
    EXPECT_EQ(validator_problem(in), "");
    save_scene(loaded, in.string(), doc);
    const Glb back = read_any(in);
    EXPECT_EQ(back.doc, original.doc);
    EXPECT_EQ(back.bin, original.bin);
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(d)) {
      ++files;
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
    EXPECT_EQ(files, glb ? 1u : 2u);
  }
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
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scenes", {{{"nodes", {0}}}}},
              {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
              {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}}}},
              {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
              {"buffers", {{{"byteLength", 36}, {"uri", "data:application/octet-stream;base64," + b64}}}}};
  json nodes = json::array();
  for (int i = 0; i < depth; ++i) {
    json n = {{"translation", {0.001, 0, 0}}};
    if (i + 1 < depth)
      n["children"] = {i + 1};
    else
      n["mesh"] = 0;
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

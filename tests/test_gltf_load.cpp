// glTF loading: the shared real-world models (triangle counts from their README, world bounds
// against the accessors' min/max moved by node matrices computed here independently), and
// small generated files for strips, fans, unindexed and 8/16-bit indices, strides, hierarchy,
// cameras, extensions and names.
#include <gtest/gtest.h>

#include "temp_dir.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"

using namespace ofs;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kData = std::string(OFS_SHARED_DIR) + "/data/gltf/";

fs::path temp_dir() { return ofs::testing::temp_dir("gltf_load"); }

json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (s.compare(0, 4, "glTF") == 0) {
    std::uint32_t n;
    std::memcpy(&n, s.data() + 12, 4);
    return json::parse(s.substr(20, n));
  }
  return json::parse(s);
}

// The test's own node matrix (kept apart from the loader's code on purpose).
glm::dmat4 node_matrix(const json& n) {
  if (n.contains("matrix")) {
    std::vector<double> m = n["matrix"].get<std::vector<double>>();
    return glm::make_mat4(m.data());
  }
  glm::dmat4 t(1.0), r(1.0), s(1.0);
  if (n.contains("translation")) {
    auto v = n["translation"].get<std::vector<double>>();
    t[3] = glm::dvec4(v[0], v[1], v[2], 1.0);
  }
  if (n.contains("rotation")) {
    auto q = n["rotation"].get<std::vector<double>>();
    r = glm::dmat4(glm::mat3_cast(glm::dquat(q[3], q[0], q[1], q[2])));
  }
  if (n.contains("scale")) {
    auto v = n["scale"].get<std::vector<double>>();
    s[0][0] = v[0], s[1][1] = v[1], s[2][2] = v[2];
  }
  return t * r * s;
}

struct Expected {
  Bounds box;         // accessor boxes' corners moved by the world matrix: contains the truth
  bool axis_aligned;  // world linear part is a scaled permutation (box is then exact)
};

// Node index -> expected world box, for every node with a triangle mesh in the default scene.
std::map<int, Expected> expected_boxes(const json& doc) {
  std::map<int, Expected> out;
  std::vector<std::pair<int, glm::dmat4>> stack;
  for (int root : doc["scenes"][doc.value("scene", 0)]["nodes"]) stack.emplace_back(root, glm::dmat4(1.0));
  while (!stack.empty()) {
    auto [i, parent] = stack.back();
    stack.pop_back();
    const json& n = doc["nodes"][i];
    glm::dmat4 w = parent * node_matrix(n);
    for (int c : n.value("children", std::vector<int>{})) stack.emplace_back(c, w);
    if (!n.contains("mesh")) continue;
    Expected e;
    double biggest = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) biggest = std::max(biggest, std::abs(w[c][r]));
    e.axis_aligned = true;
    for (int c = 0; c < 3; ++c) {
      int nonzero = 0;
      for (int r = 0; r < 3; ++r) nonzero += std::abs(w[c][r]) > 1e-6 * biggest;
      e.axis_aligned = e.axis_aligned && nonzero == 1;
    }
    for (const json& p : doc["meshes"][n["mesh"].get<int>()]["primitives"]) {
      int mode = p.value("mode", 4);
      if (mode < 4) continue;
      const json& a = doc["accessors"][p["attributes"]["POSITION"].get<int>()];
      auto lo = a["min"].get<std::vector<double>>(), hi = a["max"].get<std::vector<double>>();
      for (int k = 0; k < 8; ++k) {
        glm::dvec3 c(k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]);
        e.box.add(glm::dvec3(w * glm::dvec4(c, 1.0)));
      }
    }
    out[i] = e;
  }
  return out;
}

struct Model {
  const char* file;
  std::size_t triangles;
  std::size_t parts;
};

class SharedModels : public ::testing::TestWithParam<Model> {};

TEST_P(SharedModels, TriangleCountsAndWorldBounds) {
  const Model m = GetParam();
  const std::string path = kData + m.file;
  Scene scene = load_scene(path);
  EXPECT_EQ(scene.face_count(), m.triangles);
  EXPECT_EQ(scene.parts.size(), m.parts);
  const std::map<int, Expected> want = expected_boxes(read_json(path));
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const Part& p = scene.parts[i];
    ASSERT_TRUE(want.count(p.gltf_node)) << p.name;
    const Expected& e = want.at(p.gltf_node);
    const Bounds b = scene.part_bounds(i);
    const double tol = 1e-6 * std::max(1e-30, glm::length(e.box.max - e.box.min));
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(b.min[k], e.box.min[k] - tol) << m.file << " part " << p.name << " axis " << k;
      EXPECT_LE(b.max[k], e.box.max[k] + tol) << m.file << " part " << p.name << " axis " << k;
      if (e.axis_aligned) {
        EXPECT_NEAR(b.min[k], e.box.min[k], tol) << m.file << " part " << p.name << " axis " << k;
        EXPECT_NEAR(b.max[k], e.box.max[k], tol) << m.file << " part " << p.name << " axis " << k;
      }
    }
  }
}

// Triangle counts from OFS_SHARED_DIR/data/gltf/README.md.
INSTANTIATE_TEST_SUITE_P(Readme, SharedModels,
                         ::testing::Values(Model{"Box/glTF/Box.gltf", 12, 1}, Model{"Box/glTF-Binary/Box.glb", 12, 1},
                                           Model{"Duck/glTF/Duck.gltf", 4212, 1},
                                           Model{"OrientationTest/glTF/OrientationTest.gltf", 524, 13},
                                           Model{"CesiumMilkTruck/glTF/CesiumMilkTruck.gltf", 3624, 3},
                                           Model{"SheenChair/glTF/SheenChair.gltf", 39936, 4},
                                           Model{"GlamVelvetSofa/glTF-Binary/GlamVelvetSofa.glb", 4196, 3},
                                           Model{"ToyCar/glTF/ToyCar.gltf", 108936, 3}));

TEST(RealModels, BoxIsClosedManifoldAfterWelding) {
  Scene s = load_scene(kData + "Box/glTF/Box.gltf");
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_EQ(s.parts[0].mesh.vertices.size(), 24u);  // split per face in the file
  EXPECT_TRUE(s.parts[0].info.closed);
  EXPECT_TRUE(s.parts[0].info.manifold);
  EXPECT_EQ(s.parts[0].info.degenerate_triangles, 0u);
  EXPECT_EQ(s.parts[0].name, "node_1");  // unnamed node
}

TEST(RealModels, MaterialOnlyRequiredExtensionIsNoted) {
  Scene s = load_scene(kData + "SheenChair/glTF/SheenChair.gltf");
  bool noted = false;
  for (const auto& n : s.notes) noted = noted || n.find("KHR_texture_transform") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(RealModels, SharedMeshGivesTwoPartsAndCamerasLoad) {
  Scene truck = load_scene(kData + "CesiumMilkTruck/glTF/CesiumMilkTruck.gltf");
  EXPECT_TRUE(truck.find_part("Wheels") && truck.find_part("Wheels.001") && truck.find_part("Cesium_Milk_Truck"));
  Scene car = load_scene(kData + "ToyCar/glTF/ToyCar.gltf");
  ASSERT_EQ(car.cameras.size(), 8u);
  EXPECT_EQ(car.cameras[0].name, "Camera001");
  EXPECT_NEAR(car.cameras[0].eye.x, -0.0169006381, 1e-12);
  EXPECT_NEAR(car.cameras[0].eye.y, 0.0253599286, 1e-12);
  EXPECT_NEAR(car.cameras[0].eye.z, 0.0302319955, 1e-12);
  // Looking down the node's -Z: the rotation applied to (0, 0, -1).
  glm::dquat q(0.8971969, -0.330993533, -0.274300218, -0.101194724);
  glm::dvec3 fwd = glm::normalize(glm::mat3_cast(q) * glm::dvec3(0, 0, -1));
  EXPECT_NEAR(glm::dot(car.cameras[0].forward(), fwd), 1.0, 1e-9);
}

// ---- small generated files ----

std::string base64(const std::vector<unsigned char>& d) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < d.size(); i += 3) {
    std::uint32_t v = d[i] << 16 | (i + 1 < d.size() ? d[i + 1] << 8 : 0) | (i + 2 < d.size() ? d[i + 2] : 0);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < d.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < d.size() ? t[v & 63] : '=';
  }
  return out;
}

struct Builder {
  std::vector<unsigned char> bin;
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", json::array()}}}},
              {"nodes", json::array()},
              {"meshes", json::array()},
              {"accessors", json::array()},
              {"bufferViews", json::array()}};
  template <class T>
  int view(const std::vector<T>& data, std::size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", data.size() * sizeof(T)}};
    if (stride) v["byteStride"] = stride;
    const auto* p = reinterpret_cast<const unsigned char*>(data.data());
    bin.insert(bin.end(), p, p + data.size() * sizeof(T));
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size()) - 1;
  }
  int accessor(int view, int component, std::size_t count, const char* type, std::size_t offset = 0) {
    doc["accessors"].push_back(
        {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}, {"byteOffset", offset}});
    return int(doc["accessors"].size()) - 1;
  }
  int positions(const std::vector<float>& xyz) { return accessor(view(xyz), 5126, xyz.size() / 3, "VEC3"); }
  int mesh(json primitives) {
    doc["meshes"].push_back({{"primitives", primitives}});
    return int(doc["meshes"].size()) - 1;
  }
  int node(json n, bool root = true) {
    doc["nodes"].push_back(n);
    int i = int(doc["nodes"].size()) - 1;
    if (root) doc["scenes"][0]["nodes"].push_back(i);
    return i;
  }
  std::string write(const std::string& name) {
    json d = doc;
    d["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    std::string path = (temp_dir() / name).string();
    std::ofstream(path) << d.dump();
    return path;
  }
};

const std::vector<float> kFive = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0};

TEST(Generated, StripFanAndUnindexedTriangles) {
  Builder b;
  int pos = b.positions(kFive);
  int strip = b.mesh({{{"attributes", {{"POSITION", pos}}}, {"mode", 5}}});
  int fan = b.mesh({{{"attributes", {{"POSITION", pos}}}, {"mode", 6}}});
  int six = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1});
  int tris = b.mesh({{{"attributes", {{"POSITION", six}}}}});  // mode defaults to TRIANGLES
  b.node({{"name", "strip"}, {"mesh", strip}});
  b.node({{"name", "fan"}, {"mesh", fan}});
  b.node({{"name", "tris"}, {"mesh", tris}});
  Scene s = load_scene(b.write("modes.gltf"));
  ASSERT_EQ(s.parts.size(), 3u);
  const auto& st = s.parts[0].mesh.triangles;
  ASSERT_EQ(st.size(), 3u);  // spec: (i, i+1+i%2, i+2-i%2)
  EXPECT_EQ(st[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(st[1], glm::uvec3(1, 3, 2));
  EXPECT_EQ(st[2], glm::uvec3(2, 3, 4));
  const auto& fa = s.parts[1].mesh.triangles;
  ASSERT_EQ(fa.size(), 3u);  // spec: (i+1, i+2, 0)
  EXPECT_EQ(fa[0], glm::uvec3(1, 2, 0));
  EXPECT_EQ(fa[2], glm::uvec3(3, 4, 0));
  const auto& tr = s.parts[2].mesh.triangles;
  ASSERT_EQ(tr.size(), 2u);
  EXPECT_EQ(tr[1], glm::uvec3(3, 4, 5));
  EXPECT_EQ(s.parts[2].mesh.vertices[4], glm::dvec3(1, 0, 1));
}

TEST(Generated, ByteShortIntIndicesStridesAndMergedPrimitives) {
  Builder b;
  // Interleaved positions: 16-byte stride, the 4th float is padding.
  std::vector<float> inter = {0, 0, 0, 9, 1, 0, 0, 9, 0, 1, 0, 9, 0, 0, 1, 9};
  int pos = b.accessor(b.view(inter, 16), 5126, 4, "VEC3");
  int i8 = b.accessor(b.view(std::vector<std::uint8_t>{0, 2, 1, 0, 1, 3}), 5121, 6, "SCALAR");
  int i16 = b.accessor(b.view(std::vector<std::uint16_t>{0, 3, 2}), 5123, 3, "SCALAR");
  int i32 = b.accessor(b.view(std::vector<std::uint32_t>{7, 1, 2, 3}), 5125, 3, "SCALAR", 4);  // offset skips the 7
  int m = b.mesh({{{"attributes", {{"POSITION", pos}}}, {"indices", i8}},
                  {{"attributes", {{"POSITION", pos}}}, {"indices", i16}},
                  {{"attributes", {{"POSITION", pos}}}, {"indices", i32}},
                  {{"attributes", {{"POSITION", pos}}}, {"mode", 1}}});  // LINES: skipped with a note
  b.node({{"name", "tet"}, {"mesh", m}});
  Scene s = load_scene(b.write("indices.gltf"));
  ASSERT_EQ(s.parts.size(), 1u);
  const Part& p = s.parts[0];
  ASSERT_EQ(p.mesh.triangles.size(), 4u);
  ASSERT_EQ(p.mesh.vertices.size(), 12u);  // each triangle primitive appends its vertices
  EXPECT_EQ(p.mesh.triangles[0], glm::uvec3(0, 2, 1));
  EXPECT_EQ(p.mesh.triangles[1], glm::uvec3(0, 1, 3));
  EXPECT_EQ(p.mesh.triangles[2], glm::uvec3(4, 7, 6));
  EXPECT_EQ(p.mesh.triangles[3], glm::uvec3(9, 10, 11));
  EXPECT_EQ(p.mesh.vertices[3], glm::dvec3(0, 0, 1));
  EXPECT_EQ(p.mesh.vertices[9], glm::dvec3(1, 0, 0));
  bool noted = false;
  for (const auto& n : s.notes) noted = noted || n.find("LINES") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Generated, HierarchyMatrixAndTrsFlattenToWorld) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  int m = b.mesh({{{"attributes", {{"POSITION", pos}}}}});
  // parent: translate (10,0,0), rotate 90 deg about +Y, scale 2; child: matrix translating (0,0,1).
  const double h = std::sqrt(0.5);
  b.node({{"name", "parent"},
          {"translation", {10, 0, 0}},
          {"rotation", {0, h, 0, h}},
          {"scale", {2, 2, 2}},
          {"children", {1}}});
  b.node({{"name", "child"}, {"mesh", m}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1}}}, false);
  Scene s = load_scene(b.write("hierarchy.gltf"));
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_EQ(s.parts[0].name, "child");
  EXPECT_EQ(s.parts[0].gltf_node, 1);
  // Rotating +90 deg about Y maps x -> -z, z -> x. Local (1,0,0) -> child (1,0,1) -> scaled (2,0,2)
  // -> rotated (2,0,-2) -> translated (12,0,-2).
  glm::dvec3 v1 = s.parts[0].world_vertex(1);
  EXPECT_NEAR(v1.x, 12.0, 1e-12);
  EXPECT_NEAR(v1.y, 0.0, 1e-12);
  EXPECT_NEAR(v1.z, -2.0, 1e-12);
  glm::dvec3 v2 = s.parts[0].world_vertex(2);
  EXPECT_NEAR(v2.x, 12.0, 1e-12);
  EXPECT_NEAR(v2.y, 2.0, 1e-12);
  EXPECT_NEAR(v2.z, 0.0, 1e-12);
}

TEST(Generated, PerspectiveCameraNode) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.node({{"name", "tri"}, {"mesh", b.mesh({{{"attributes", {{"POSITION", pos}}}}})}});
  b.doc["cameras"] = {
      {{"type", "perspective"}, {"name", "cam"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}},
      {{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}}};
  b.node({{"camera", 0}, {"translation", {0, 0, 5}}});
  b.node({{"camera", 1}, {"translation", {0, 0, 6}}});
  Scene s = load_scene(b.write("camera.gltf"));
  ASSERT_EQ(s.cameras.size(), 1u);
  const Camera& c = s.cameras[0];
  EXPECT_EQ(c.name, "cam");
  EXPECT_EQ(c.eye, glm::dvec3(0, 0, 5));
  EXPECT_EQ(c.forward(), glm::dvec3(0, 0, -1));
  EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));
  EXPECT_NEAR(c.fov_deg, 0.8 * 180.0 / M_PI, 1e-12);
  bool noted = false;
  for (const auto& n : s.notes) noted = noted || n.find("orthographic") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Generated, DuplicateAndMissingNamesAreMadeUnique) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  int m = b.mesh({{{"attributes", {{"POSITION", pos}}}}});
  b.node({{"name", "Leg"}, {"mesh", m}});
  b.node({{"name", "Leg"}, {"mesh", m}});
  b.node({{"mesh", m}});
  Scene s = load_scene(b.write("names.gltf"));
  ASSERT_EQ(s.parts.size(), 3u);
  EXPECT_EQ(s.parts[0].name, "Leg");
  EXPECT_EQ(s.parts[1].name, "Leg#2");
  EXPECT_EQ(s.parts[2].name, "node_2");
  EXPECT_EQ(s.parts[2].first_face, 2u);
  EXPECT_EQ(s.face(2).part, 2u);
}

TEST(Generated, RequiredExtensions) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.node({{"mesh", b.mesh({{{"attributes", {{"POSITION", pos}}}}})}});
  b.doc["extensionsRequired"] = {"KHR_materials_sheen", "KHR_texture_transform"};
  Scene ok = load_scene(b.write("ext_ok.gltf"));
  bool noted = false;
  for (const auto& n : ok.notes)
    noted = noted || (n.find("KHR_materials_sheen") != std::string::npos &&
                      n.find("KHR_texture_transform") != std::string::npos);
  EXPECT_TRUE(noted);
  for (const char* ext :
       {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization", "ACME_warp"}) {
    b.doc["extensionsRequired"] = {ext};
    const std::string path = b.write("ext_bad.gltf");
    try {
      load_scene(path);
      ADD_FAILURE() << ext << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(ext), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(Generated, UriLeavingTheFolderIsRefused) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.node({{"mesh", b.mesh({{{"attributes", {{"POSITION", pos}}}}})}});
  const std::string path = b.write("escape.gltf");
  for (const char* uri : {"../secret.bin", "/etc/passwd", "sub/../../x.bin", "file:///etc/passwd"}) {
    json d = b.doc;
    d["buffers"] = {{{"byteLength", 36}, {"uri", uri}}};
    std::ofstream(path) << d.dump();
    try {
      load_scene(path);
      ADD_FAILURE() << uri << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("folder"), std::string::npos) << e.what();
    }
  }
}

TEST(Generated, MissingTexturesAreNotNeeded) {
  Builder b;
  int pos = b.positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.node({{"mesh", b.mesh({{{"attributes", {{"POSITION", pos}}}, {"material", 0}}})}});
  b.doc["images"] = {{{"uri", "does_not_exist.png"}}};
  b.doc["textures"] = {{{"source", 0}}};
  b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  Scene s = load_scene(b.write("texture.gltf"));
  EXPECT_EQ(s.face_count(), 1u);
}

// Mutated copies of a real .glb (random bytes, and random edits of its JSON values) either
// load or throw ofs::Error: never another exception, never a crash.
TEST(Robustness, MutatedGlbThrowsOnlyOfsError) {
  std::ifstream in(kData + "Box/glTF-Binary/Box.glb", std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::uint32_t jlen;
  std::memcpy(&jlen, glb.data() + 12, 4);
  const json doc = json::parse(glb.substr(20, jlen));
  const std::string bin_chunk = glb.substr(20 + jlen);
  const std::string path = (temp_dir() / "mutated.glb").string();
  std::mt19937 rng(12345);
  const double values[] = {-1, 0, 1, 2, 3, 5, 255, 65535, 2147483647.0, 4294967296.0, 1e300, 0.5, 5121, 5123, 5126};
  for (int it = 0; it < 600; ++it) {
    std::string bytes;
    if (it % 2 == 0) {
      bytes = glb;
      for (int k = 0, n = 1 + int(rng() % 4); k < n; ++k) {
        std::size_t at = rng() % bytes.size();
        if (rng() % 3 == 0)
          bytes.resize(at + 1);
        else
          bytes[at] = char(rng());
      }
    } else {
      json d = doc;
      std::vector<json*> all;
      std::vector<json*> todo = {&d};
      while (!todo.empty()) {
        json* j = todo.back();
        todo.pop_back();
        all.push_back(j);
        if (j->is_structured())
          for (auto& v : *j) todo.push_back(&v);
      }
      json* target = all[rng() % all.size()];
      if (rng() % 4 == 0 && target->is_object() && !target->empty())
        target->erase(target->begin());
      else
        *target = values[rng() % (sizeof values / sizeof *values)];
      std::string j = d.dump();
      while (j.size() % 4) j += ' ';
      auto put = [&](std::uint32_t v) { bytes.append(reinterpret_cast<const char*>(&v), 4); };
      bytes = "glTF";
      put(2);
      put(static_cast<std::uint32_t>(20 + j.size() + bin_chunk.size()));
      put(static_cast<std::uint32_t>(j.size()));
      put(0x4E4F534Au);
      bytes += j + bin_chunk;
    }
    std::ofstream(path, std::ios::binary) << bytes;
    try {
      load_scene(path);
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "iteration " << it << ": " << e.what();
    }
  }
}

}  // namespace

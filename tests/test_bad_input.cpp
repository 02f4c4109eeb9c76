// Bad input through the CLI: `ofs info FILE` on each malformed file prints exactly one line on
// stderr that names the file and the problem, and exits with status 2 (never a crash).
// The files are generated here, in a temporary folder, from small JSON documents.
#include <gtest/gtest.h>

#include "shell.h"
#include "temp_dir.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <tuple>

#include <nlohmann/json.hpp>

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return ofs::testing::temp_dir("bad_input"); }

struct Result {
  int status = -1;  // exit status, -1 when killed by a signal
  std::string err;  // stderr
};

Result run_info(const std::string& scene) {
  const std::string cmd = std::string("'") + OFS_CLI + "' info '" + scene + "' 2>&1 >/dev/null";
  Result r;
  std::tie(r.err, r.status) = ofs::testing::capture(cmd);
  return r;
}

// Exit 2, exactly one line, naming `path` and containing every word of `problem`.
void expect_one_line_error(const std::string& path, const std::vector<std::string>& problem) {
  const Result r = run_info(path);
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("ofs info: " + path, 0), 0u) << r.err;
  for (const auto& w : problem) EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
}

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = (temp_dir() / name).string();
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string base64(const std::string& d) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < d.size(); i += 3) {
    std::uint32_t v = std::uint8_t(d[i]) << 16 | (i + 1 < d.size() ? std::uint8_t(d[i + 1]) << 8 : 0) |
                      (i + 2 < d.size() ? std::uint8_t(d[i + 2]) : 0);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < d.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < d.size() ? t[v & 63] : '=';
  }
  return out;
}

template <class T>
std::string raw(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// One triangle: 3 float positions (36 bytes) then 3 uint16 indices (6 bytes), in one buffer.
struct Tri {
  std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<std::uint16_t> idx = {0, 1, 2};
  json doc;
  Tri() {
    doc = {{"asset", {{"version", "2.0"}}},
           {"scene", 0},
           {"scenes", {{{"nodes", {0}}}}},
           {"nodes", {{{"name", "tri"}, {"mesh", 0}}}},
           {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}}}}}},
           {"accessors",
            {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
             {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}}},
           {"bufferViews",
            {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
             {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}}}}};
  }
  std::string bin() const { return raw(pos) + raw(idx); }
  // Writes NAME.gltf with the buffer as a data URI.
  std::string gltf(const std::string& name) {
    json d = doc;
    const std::string b = bin();
    d["buffers"] = {{{"byteLength", b.size()}, {"uri", "data:application/octet-stream;base64," + base64(b)}}};
    return write(name + ".gltf", d.dump());
  }
};

TEST(BadInput, MissingFile) {
  const std::string p = (temp_dir() / "nothing_here.gltf").string();
  expect_one_line_error(p, {"no such file"});
}

TEST(BadInput, NotGltf) {
  expect_one_line_error(write("text.gltf", "hello, I am not JSON\n"), {"not a glTF file"});
  expect_one_line_error(write("json.gltf", "{\"hello\": 1}"), {"not a glTF file", "asset"});
}

TEST(BadInput, TruncatedGlb) {
  std::ifstream in(std::string(OFS_SHARED_DIR) + "/data/gltf/Box/glTF-Binary/Box.glb", std::ios::binary);
  std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(glb.size(), 1000u);
  expect_one_line_error(write("cut.glb", glb.substr(0, glb.size() / 2)), {"truncated"});
  expect_one_line_error(write("cut_header.glb", glb.substr(0, 10)), {"truncated"});
  // A forged chunk length inside a file of the right total length.
  std::string forged = glb;
  std::uint32_t big = 0x7fffffff;
  std::memcpy(&forged[12], &big, 4);
  expect_one_line_error(write("forged.glb", forged), {"truncated"});
}

TEST(BadInput, BufferShorterThanByteLength) {
  Tri t;
  // External .bin file, 10 bytes short.
  const std::string b = t.bin();
  write("short.bin", b.substr(0, b.size() - 10));
  json d = t.doc;
  d["buffers"] = {{{"byteLength", b.size()}, {"uri", "short.bin"}}};
  expect_one_line_error(write("short_ext.gltf", d.dump()), {"buffer 0", "shorter than its byteLength"});
  // Data URI that holds less than byteLength.
  d["buffers"] = {{{"byteLength", b.size() + 30}, {"uri", "data:application/octet-stream;base64," + base64(b)}}};
  expect_one_line_error(write("short_data.gltf", d.dump()), {"buffer 0", "shorter than its byteLength"});
}

TEST(BadInput, IndexOutOfRange) {
  Tri t;
  t.idx = {0, 1, 7};
  expect_one_line_error(t.gltf("index"), {"index", "7", "3 vertices"});
}

TEST(BadInput, AccessorOutOfItsBufferView) {
  Tri t;
  t.doc["accessors"][0]["count"] = 4;  // 48 bytes from a 36-byte view
  expect_one_line_error(t.gltf("accessor_count"), {"accessor 0", "bufferView 0"});
  Tri u;
  u.doc["accessors"][1]["byteOffset"] = 2;  // 2 + 6 > 6
  expect_one_line_error(u.gltf("accessor_offset"), {"accessor 1", "bufferView 1"});
  Tri v;
  v.doc["bufferViews"][1]["byteLength"] = 600;  // view past the buffer's end
  expect_one_line_error(v.gltf("view_past_buffer"), {"bufferView 1", "outside buffer 0"});
  Tri w;
  w.doc["accessors"][0]["count"] = 2000000000;  // must be refused before anything is allocated
  expect_one_line_error(w.gltf("huge_count"), {"accessor 0"});
}

TEST(BadInput, NaNCoordinate) {
  Tri t;
  t.pos[4] = std::nanf("");
  expect_one_line_error(t.gltf("nan"), {"not finite"});
  Tri u;
  u.pos[0] = INFINITY;
  expect_one_line_error(u.gltf("inf"), {"not finite"});
}

TEST(BadInput, PointsOrLinesOnly) {
  Tri t;
  t.doc["meshes"][0]["primitives"][0]["mode"] = 0;
  expect_one_line_error(t.gltf("points"), {"no triangles", "points or lines"});
  t.doc["meshes"][0]["primitives"][0]["mode"] = 1;
  expect_one_line_error(t.gltf("lines"), {"no triangles", "points or lines"});
}

TEST(BadInput, EmptyScene) {
  Tri t;
  t.doc["scenes"] = {{{"nodes", json::array()}}};
  expect_one_line_error(t.gltf("empty"), {"empty scene"});
  Tri u;
  u.doc.erase("scenes");
  u.doc.erase("scene");
  expect_one_line_error(u.gltf("no_scenes"), {"empty scene"});
}

TEST(BadInput, InstancingBombIsRefusedBeforeCopying) {
  // One fan of 100,000 triangles (100 kB of uint8 indices) used by 600 nodes: 60 million
  // triangles, over the 50 million cap; refused before any part is built.
  Tri t;
  const std::size_t n = 100002;
  std::string idx(n, '\0');
  for (std::size_t i = 0; i < n; ++i) idx[i] = char(i % 3);
  const std::string bin = raw(t.pos) + idx;
  t.doc["accessors"][1] = {{"bufferView", 1}, {"componentType", 5121}, {"count", n}, {"type", "SCALAR"}};
  t.doc["bufferViews"][1] = {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", n}};
  t.doc["meshes"][0]["primitives"][0]["mode"] = 6;
  json nodes = json::array(), roots = json::array();
  for (int i = 0; i < 600; ++i) nodes.push_back({{"mesh", 0}}), roots.push_back(i);
  t.doc["nodes"] = nodes;
  t.doc["scenes"][0]["nodes"] = roots;
  t.doc["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
  expect_one_line_error(write("bomb.gltf", t.doc.dump()), {"more than 50000000 triangles"});
}

TEST(BadInput, UnknownBuiltin) {
  const Result r = run_info("builtin:no_such_scene");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("no_such_scene"), std::string::npos) << r.err;
}

TEST(BadInput, MoreMalformedGltf) {
  Tri a;
  a.doc["accessors"][0]["componentType"] = 5123;  // POSITION as unsigned short
  expect_one_line_error(a.gltf("pos_type"), {"POSITION", "float VEC3"});
  Tri b;
  b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  expect_one_line_error(b.gltf("draco"), {"KHR_draco_mesh_compression", "not supported"});
  Tri c;
  c.doc["nodes"][0]["children"] = {0};  // a cycle
  expect_one_line_error(c.gltf("cycle"), {"node 0"});
  Tri d;
  d.doc["nodes"][0]["mesh"] = 5;
  expect_one_line_error(d.gltf("mesh_index"), {"mesh 5"});
  Tri e;
  e.doc["asset"]["version"] = "1.0";
  expect_one_line_error(e.gltf("version"), {"version 1.0"});
  Tri g;
  json zero = g.doc;
  zero["buffers"] = {{{"byteLength", 0}, {"uri", "data:application/octet-stream;base64,"}}};
  expect_one_line_error(write("zero_buffer.gltf", zero.dump()), {"buffer 0", "byteLength 0"});
  Tri f;
  json doc = f.doc;
  doc["buffers"] = {{{"byteLength", 42}, {"uri", "../outside.bin"}}};
  expect_one_line_error(write("escape.gltf", doc.dump()), {"../outside.bin", "folder"});
}

TEST(BadInput, MalformedMeshFiles) {
  expect_one_line_error(write("huge.off", "OFF\n999999999 1 0\n0 0 0\n"), {"vertex count", "more than the file"});
  expect_one_line_error(write("badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), {});
  expect_one_line_error(write("empty.stl", ""), {"empty"});
  std::string stl(84, '\0');
  std::uint32_t n = 1000;
  std::memcpy(&stl[80], &n, 4);
  expect_one_line_error(write("short.stl", stl + std::string(50, '\0')), {"binary STL", "1000 triangles"});
  expect_one_line_error(write("scene.xyz", "whatever"), {"unknown scene file type"});
}

}  // namespace

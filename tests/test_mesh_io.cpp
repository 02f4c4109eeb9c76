// Single-part mesh files (STL ascii/binary, OBJ, OFF, PLY) and the topology facts computed at
// load: welding, closed, manifold (edge, orientation, vertex), exact degeneracy.
#include <gtest/gtest.h>

#include "temp_dir.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "geometry/mesh_topology.h"

using namespace ofs;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return ofs::testing::temp_dir("mesh_io"); }

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = (temp_dir() / name).string();
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// A unit cube as 8 vertices and 6 quads, outward (counter-clockwise seen from outside).
const char* kCubeOff =
    "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

void expect_unit_cube(const Scene& s, const std::string& name) {
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_EQ(s.parts[0].name, name);
  EXPECT_EQ(s.parts[0].triangle_count(), 12u);
  EXPECT_TRUE(s.parts[0].info.closed);
  EXPECT_TRUE(s.parts[0].info.manifold);
  Bounds b = s.part_bounds(0);
  EXPECT_EQ(b.min, glm::dvec3(0.0));
  EXPECT_EQ(b.max, glm::dvec3(1.0));
}

TEST(MeshFiles, OffObjPlyAndBothStls) {
  expect_unit_cube(load_scene(write("cube.off", kCubeOff)), "cube");
  std::string obj =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";
  expect_unit_cube(load_scene(write("cube.obj", obj)), "cube");
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
      "property double z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";
  expect_unit_cube(load_scene(write("cube.ply", ply)), "cube");

  // STL: the same cube as 12 separate triangles.
  const int q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  const float v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::string ascii = "solid cube\n", binary(80, ' ');
  std::uint32_t n = 12;
  binary.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : q)
    for (int t = 0; t < 2; ++t) {
      int tri[3] = {f[0], f[1 + t], f[2 + t]};
      ascii += " facet normal 0 0 0\n  outer loop\n";
      float normal[3] = {0, 0, 0};
      binary.append(reinterpret_cast<const char*>(normal), 12);
      for (int k : tri) {
        ascii += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " +
                 std::to_string(v[k][2]) + "\n";
        binary.append(reinterpret_cast<const char*>(v[k]), 12);
      }
      ascii += "  endloop\n endfacet\n";
      binary.append(2, '\0');
    }
  ascii += "endsolid cube\n";
  expect_unit_cube(load_scene(write("ascii.stl", ascii)), "ascii");
  expect_unit_cube(load_scene(write("BINARY.STL", binary)), "BINARY");
}

TEST(MeshFiles, BadFilesThrowNamingTheFile) {
  for (auto [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"},
           {"bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"},
           {"no_faces.obj", "v 0 0 0\nv 1 0 0\n"},
           {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"},
           {"garbage.ply", "this is not a ply file\n"},
           // CGAL 5.5's PLY reader crashes on a property before any element; we refuse it first.
           {"property_first.ply", "ply\nformat ascii 1.0\nproperty double x\nelement vertex 1\nend_header\n0\n"},
           {"huge_element.ply",
            "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty double x\nend_header\n"}}) {
    const std::string p = write(name, text);
    try {
      load_scene(p);
      ADD_FAILURE() << name << " loaded";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(p + ": ", 0), 0u) << e.what();
    }
  }
}

Mesh mesh_of(std::vector<glm::dvec3> v, std::vector<glm::uvec3> t) { return Mesh{std::move(v), std::move(t)}; }

const std::vector<glm::dvec3> kTet = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<glm::uvec3> kTetFaces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

TEST(Topology, TetrahedronClosedManifold) {
  MeshInfo i = compute_mesh_info(mesh_of(kTet, kTetFaces));
  EXPECT_TRUE(i.closed);
  EXPECT_TRUE(i.manifold);
  EXPECT_EQ(i.degenerate_triangles, 0u);
}

TEST(Topology, SplitVerticesAreWelded) {
  std::vector<glm::dvec3> v;
  std::vector<glm::uvec3> t;
  for (const auto& f : kTetFaces) {
    unsigned b = static_cast<unsigned>(v.size());
    v.push_back(kTet[f.x]), v.push_back(kTet[f.y]), v.push_back(kTet[f.z]);
    t.emplace_back(b, b + 1, b + 2);
  }
  MeshInfo i = compute_mesh_info(mesh_of(v, t));
  EXPECT_TRUE(i.closed);
  EXPECT_TRUE(i.manifold);
}

TEST(Topology, OpenFlippedAndNonManifold) {
  // One face missing: open, still manifold.
  MeshInfo open = compute_mesh_info(mesh_of(kTet, {kTetFaces.begin(), kTetFaces.end() - 1}));
  EXPECT_FALSE(open.closed);
  EXPECT_TRUE(open.manifold);
  // One face flipped: closed (two uses per edge) but not consistently oriented.
  auto flipped = kTetFaces;
  flipped[3] = {1, 3, 2};
  MeshInfo f = compute_mesh_info(mesh_of(kTet, flipped));
  EXPECT_TRUE(f.closed);
  EXPECT_FALSE(f.manifold);
  // Three triangles on one edge: not closed, not manifold.
  MeshInfo fin = compute_mesh_info(
      mesh_of({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}));
  EXPECT_FALSE(fin.closed);
  EXPECT_FALSE(fin.manifold);
  // Two tetrahedra sharing only a vertex (a bow tie): closed, edge-manifold, not vertex-manifold.
  std::vector<glm::dvec3> v = kTet;
  for (const auto& p : kTet) v.push_back(-p);  // vertex 4 == vertex 0 == origin
  std::vector<glm::uvec3> t = kTetFaces;
  for (const auto& f : kTetFaces) t.emplace_back(f.x + 4, f.z + 4, f.y + 4);  // mirrored: flip winding
  MeshInfo bow = compute_mesh_info(mesh_of(v, t));
  EXPECT_TRUE(bow.closed);
  EXPECT_FALSE(bow.manifold);
}

TEST(Topology, ExactDegeneracy) {
  // Points exactly on one line are degenerate; moving one of them by one ulp off the line makes
  // the triangle non-degenerate (only an exact predicate tells these apart).
  std::vector<glm::dvec3> v = {{0, 0, 0}, {0.5, 0.25, 0.125}, {1, 0.5, 0.25}, {1, 0.5, 0.2500000000000001}, {0, 0, 0}};
  MeshInfo i = compute_mesh_info(mesh_of(v, {{0, 1, 2}, {0, 1, 3}, {0, 4, 2}, {0, 2, 1}}));
  ASSERT_EQ(i.degenerate.size(), 4u);
  EXPECT_TRUE(i.degenerate[0]);   // exactly collinear
  EXPECT_FALSE(i.degenerate[1]);  // off the line by one ulp: not degenerate
  EXPECT_TRUE(i.degenerate[2]);   // repeated position
  EXPECT_TRUE(i.degenerate[3]);
  EXPECT_EQ(i.degenerate_triangles, 3u);
}

}  // namespace

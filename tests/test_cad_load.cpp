// STEP / IGES / BREP import (geometry/io/cad_load.h) on real CAD files from Debian's occt-misc
// (/usr/share/opencascade/data, read where the package puts them, never copied here; skipped
// when missing) and on small STEP files written by the test (a 10 x 20 x 30 mm box, an assembly
// of two placed instances of it): parts, names, triangle counts, closed and outward, bounds in
// metres turned from Z-up to +Y up, the deflection and its note, --deflection, `ofs info` and
// `ofs export`, and one-line errors for broken files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/cad_load.h"
#include "geometry/io/scene_io.h"
#include "tests/shell.h"
#include "tests/temp_dir.h"

namespace fs = std::filesystem;

namespace {

const fs::path kData = "/usr/share/opencascade/data";

#define REQUIRE_FILE(path)                                                                         \
  do {                                                                                             \
    if (!fs::is_regular_file(path))                                                                \
      GTEST_SKIP() << (path) << " is missing (Debian package occt-misc: scripts/install-deps.sh)"; \
  } while (0)

fs::path tmp() { return ofs::testing::temp_dir("cad_load"); }

// Signed volume of a part's mesh (its own frame; the transforms here are rotations).
double volume(const ofs::Mesh& m) {
  double v = 0.0;
  for (const glm::uvec3& t : m.triangles) v += glm::dot(m.vertices[t.x], glm::cross(m.vertices[t.y], m.vertices[t.z]));
  return v / 6.0;
}

bool has_note(const ofs::Scene& s, const std::string& words) {
  for (const std::string& n : s.notes)
    if (n.find(words) != std::string::npos) return true;
  return false;
}

// ---- STEP files written here: a box [0,sx]x[0,sy]x[0,sz] mm, optionally placed twice -------

struct StepWriter {
  std::vector<std::string> ents;
  std::string add(const std::string& e) {
    ents.push_back(e);
    return "#" + std::to_string(ents.size());
  }
  std::string num(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    std::string t = s.str();
    if (t.find_first_of(".eE") == std::string::npos) t += ".";
    return t;
  }
  std::string pt(double x, double y, double z) {
    return add("CARTESIAN_POINT('',(" + num(x) + "," + num(y) + "," + num(z) + "))");
  }
  std::string dir(double x, double y, double z) {
    return add("DIRECTION('',(" + num(x) + "," + num(y) + "," + num(z) + "))");
  }
  std::string text() const {
    std::string s =
        "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ofs test'),'2;1');\nFILE_NAME('t.step','2024-01-01T00:00:00',(''),"
        "(''),'','','');\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n";
    for (std::size_t i = 0; i < ents.size(); ++i) s += "#" + std::to_string(i + 1) + " = " + ents[i] + ";\n";
    return s + "ENDSEC;\nEND-ISO-10303-21;\n";
  }
};

// A box product (mm) and, with `instances` > 0, an assembly 'asm' holding it that many times:
// instance k at placements[k] (origin, z axis, x axis in mm).
struct Placement {
  glm::dvec3 origin, z, x;
};

std::string step_file(double sx, double sy, double sz, const std::vector<Placement>& placements = {}) {
  StepWriter w;
  const std::string ac = w.add("APPLICATION_CONTEXT('automotive design')");
  w.add("APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000," + ac + ")");
  const std::string pc = w.add("PRODUCT_CONTEXT(''," + ac + ",'mechanical')");
  const std::string pdc = w.add("PRODUCT_DEFINITION_CONTEXT('part definition'," + ac + ",'design')");
  const std::string mm = w.add("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )");
  const std::string rad = w.add("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )");
  const std::string sr = w.add("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )");
  const std::string unc = w.add("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07)," + mm +
                                ",'distance_accuracy_value','confusion accuracy')");
  const std::string ctx =
      w.add("( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((" + unc +
            ")) GLOBAL_UNIT_ASSIGNED_CONTEXT((" + mm + "," + rad + "," + sr + ")) REPRESENTATION_CONTEXT('',''))");
  auto product = [&](const std::string& name) {
    const std::string p = w.add("PRODUCT('" + name + "','" + name + "','',(" + pc + "))");
    const std::string f = w.add("PRODUCT_DEFINITION_FORMATION('',''," + p + ")");
    return w.add("PRODUCT_DEFINITION('design',''," + f + "," + pdc + ")");
  };
  const std::string box_pd = product("box");
  const std::string box_pds = w.add("PRODUCT_DEFINITION_SHAPE(''," + std::string("''") + "," + box_pd + ")");
  auto corner = [&](int i, int j, int k) { return glm::dvec3(i * sx, j * sy, k * sz); };
  std::string vtx[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const glm::dvec3 c = corner(i, j, k);
        vtx[i][j][k] = w.add("VERTEX_POINT(''," + w.pt(c.x, c.y, c.z) + ")");
      }
  std::vector<std::pair<std::pair<int, int>, std::string>> edges;
  auto id = [](const glm::ivec3& c) { return c.x * 4 + c.y * 2 + c.z; };
  auto edge = [&](const glm::ivec3& a, const glm::ivec3& b, std::string& sense) {
    for (auto& e : edges) {
      if (e.first == std::make_pair(id(b), id(a))) {
        sense = ".F.";
        return e.second;
      }
    }
    sense = ".T.";
    const glm::dvec3 pa = corner(a.x, a.y, a.z), pb = corner(b.x, b.y, b.z), d = pb - pa;
    const double len = glm::length(d);
    const std::string v = w.add("VECTOR(''," + w.dir(d.x / len, d.y / len, d.z / len) + "," + w.num(len) + ")");
    const std::string line = w.add("LINE(''," + w.pt(pa.x, pa.y, pa.z) + "," + v + ")");
    const std::string e =
        w.add("EDGE_CURVE(''," + vtx[a.x][a.y][a.z] + "," + vtx[b.x][b.y][b.z] + "," + line + ",.T.)");
    edges.push_back({{id(a), id(b)}, e});
    return e;
  };
  const std::vector<std::pair<glm::ivec3, std::vector<glm::ivec3>>> quads = {
      {{0, 0, -1}, {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}},
      {{0, 0, 1}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}},
      {{0, -1, 0}, {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}},
      {{0, 1, 0}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}}},
      {{-1, 0, 0}, {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}},
      {{1, 0, 0}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}}};
  std::string faces;
  for (const auto& [n, q] : quads) {
    std::string oes;
    for (int m = 0; m < 4; ++m) {
      std::string sense;
      const std::string e = edge(q[m], q[(m + 1) % 4], sense);
      oes += (m ? "," : "") + w.add("ORIENTED_EDGE('',*,*," + e + "," + sense + ")");
    }
    const std::string bound = w.add("FACE_OUTER_BOUND(''," + w.add("EDGE_LOOP('',(" + oes + "))") + ",.T.)");
    const glm::dvec3 c = corner(q[0].x, q[0].y, q[0].z);
    const std::string ref = n.x == 0 ? w.dir(1, 0, 0) : w.dir(0, 1, 0);
    const std::string ax =
        w.add("AXIS2_PLACEMENT_3D(''," + w.pt(c.x, c.y, c.z) + "," + w.dir(n.x, n.y, n.z) + "," + ref + ")");
    faces += (faces.empty() ? "" : ",") +
             w.add("ADVANCED_FACE('',(" + bound + ")," + w.add("PLANE(''," + ax + ")") + ",.T.)");
  }
  const std::string solid = w.add("MANIFOLD_SOLID_BREP('box'," + w.add("CLOSED_SHELL('',(" + faces + "))") + ")");
  const std::string box_origin =
      w.add("AXIS2_PLACEMENT_3D(''," + w.pt(0, 0, 0) + "," + w.dir(0, 0, 1) + "," + w.dir(1, 0, 0) + ")");
  const std::string box_rep =
      w.add("ADVANCED_BREP_SHAPE_REPRESENTATION('',(" + box_origin + "," + solid + ")," + ctx + ")");
  w.add("SHAPE_DEFINITION_REPRESENTATION(" + box_pds + "," + box_rep + ")");
  if (!placements.empty()) {
    const std::string pd = product("asm");
    const std::string pds = w.add("PRODUCT_DEFINITION_SHAPE(''," + std::string("''") + "," + pd + ")");
    const std::string origin =
        w.add("AXIS2_PLACEMENT_3D(''," + w.pt(0, 0, 0) + "," + w.dir(0, 0, 1) + "," + w.dir(1, 0, 0) + ")");
    std::vector<std::string> axes;
    for (const Placement& p : placements)
      axes.push_back(w.add("AXIS2_PLACEMENT_3D(''," + w.pt(p.origin.x, p.origin.y, p.origin.z) + "," +
                           w.dir(p.z.x, p.z.y, p.z.z) + "," + w.dir(p.x.x, p.x.y, p.x.z) + ")"));
    std::string items = origin;
    for (const std::string& a : axes) items += "," + a;
    const std::string rep = w.add("SHAPE_REPRESENTATION('',(" + items + ")," + ctx + ")");
    w.add("SHAPE_DEFINITION_REPRESENTATION(" + pds + "," + rep + ")");
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string n = w.add("NEXT_ASSEMBLY_USAGE_OCCURRENCE('" + std::to_string(k + 1) + "','box" +
                                  std::to_string(k + 1) + "',''," + pd + "," + box_pd + ",$)");
      const std::string s = w.add("PRODUCT_DEFINITION_SHAPE(''," + std::string("''") + "," + n + ")");
      const std::string t = w.add("ITEM_DEFINED_TRANSFORMATION('',''," + box_origin + "," + axes[k] + ")");
      const std::string r =
          w.add("( REPRESENTATION_RELATIONSHIP('',''," + box_rep + "," + rep +
                ") REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(" + t + ") SHAPE_REPRESENTATION_RELATIONSHIP() )");
      w.add("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(" + r + "," + s + ")");
    }
  }
  return w.text();
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = tmp() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

void expect_near3(const glm::dvec3& got, const glm::dvec3& want, double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tol) << what << " axis " << i;
}

// ---- the generated box and assembly ----------------------------------------------------------

TEST(CadLoad, BoxInMetresTurnedToYUp) {
  const std::string path = write("box.step", step_file(10, 20, 30));
  const ofs::Scene s = ofs::load_scene(path);
  ASSERT_EQ(s.parts.size(), 1u);
  const ofs::Part& p = s.parts[0];
  EXPECT_EQ(p.name, "box");
  EXPECT_EQ(p.triangle_count(), 12u);
  EXPECT_TRUE(p.info.closed);
  EXPECT_TRUE(p.info.manifold);
  EXPECT_NEAR(volume(p.mesh), 10e-3 * 20e-3 * 30e-3, 1e-12);  // outward
  // The file's (x, y, z) in mm is the scene's (x, z, -y) in m: Z-up to +Y up.
  const ofs::Bounds b = s.bounds();
  expect_near3(b.min, {0, 0, -0.02}, 1e-12, "min");
  expect_near3(b.max, {0.01, 0.03, 0}, 1e-12, "max");
  // The turn is exact (0 and +-1 entries).
  EXPECT_EQ(p.transform[1][2], -1.0);
  EXPECT_EQ(p.transform[2][1], 1.0);
  EXPECT_EQ(p.transform[0][0], 1.0);
  EXPECT_EQ(p.transform[1][1], 0.0);
  const double diag = std::sqrt(10.0 * 10 + 20 * 20 + 30 * 30) * 1e-3;
  EXPECT_NEAR(s.deflection, 1e-3 * diag, 1e-3 * diag * 1e-3);
  EXPECT_TRUE(has_note(s, "STEP Z-up turned to glTF's +Y up; units: metres")) << ::testing::PrintToString(s.notes);
  EXPECT_TRUE(has_note(s, "tessellated at deflection")) << ::testing::PrintToString(s.notes);
}

TEST(CadLoad, AssemblyInstancesArePartsWithTheirPlacements) {
  // Instance 1 moved to x = 100 mm; instance 2 at y = 200 mm, turned 90 deg about z.
  const std::string path = write(
      "asm.STEP", step_file(10, 20, 30, {{{100, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, 200, 0}, {0, 0, 1}, {0, 1, 0}}}));
  const ofs::Scene s = ofs::load_scene(path);  // upper-case extension
  ASSERT_EQ(s.parts.size(), 2u);
  EXPECT_EQ(s.parts[0].name, "box");
  EXPECT_EQ(s.parts[1].name, "box#2");  // the same product twice: made unique by load_scene
  // Both share the mesh in the part's own frame; the placement is in the transform.
  EXPECT_EQ(s.parts[0].mesh.vertices, s.parts[1].mesh.vertices);
  const ofs::Bounds a = s.part_bounds(0), b = s.part_bounds(1);
  expect_near3(a.min, {0.1, 0, -0.02}, 1e-12, "instance 1 min");
  expect_near3(a.max, {0.11, 0.03, 0}, 1e-12, "instance 1 max");
  // File: x' = -y in [-20, 0], y' = 200 + x in [200, 210] -> scene x = x', z = -y'.
  expect_near3(b.min, {-0.02, 0, -0.21}, 1e-12, "instance 2 min");
  expect_near3(b.max, {0, 0.03, -0.2}, 1e-12, "instance 2 max");
  for (const ofs::Part& p : s.parts) {
    EXPECT_TRUE(p.info.closed) << p.name;
    EXPECT_GT(volume(p.mesh), 0.0) << p.name;
  }
}

// The same triangles in this process and in the reading child, run after run (tessellation is
// sequential: OCCT's parallel meshing differs slightly between runs).
TEST(CadLoad, InProcessAndIsolatedAgree) {
  const fs::path screw = kData / "step/screw.step";
  const std::string path = fs::is_regular_file(screw) ? screw.string() : write("box2.stp", step_file(1, 2, 3));
  ofs::CadOptions in;
  in.isolate = false;
  const ofs::Scene a = ofs::load_cad(path, in), b = ofs::load_cad(path);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  EXPECT_EQ(a.parts[0].mesh.vertices, b.parts[0].mesh.vertices);
  EXPECT_EQ(a.parts[0].mesh.triangles, b.parts[0].mesh.triangles);
  EXPECT_EQ(a.parts[0].transform, b.parts[0].transform);
  EXPECT_EQ(a.notes, b.notes);
  EXPECT_EQ(a.deflection, b.deflection);
}

// ---- real files (occt-misc) ------------------------------------------------------------------

struct RealFile {
  const char* file;
  const char* name;       // the one part's name
  bool closed;            // a closed, outward solid
  std::size_t triangles;  // at the default deflection (the range allows +-35%)
  glm::dvec3 extent;      // of the exact model, in the scene's frame (m)
};

void PrintTo(const RealFile& f, std::ostream* os) { *os << f.file; }

class CadRealFile : public ::testing::TestWithParam<RealFile> {};

TEST_P(CadRealFile, LoadsAsExpected) {
  const RealFile& f = GetParam();
  const fs::path path = kData / f.file;
  REQUIRE_FILE(path);
  const auto t0 = std::chrono::steady_clock::now();
  const ofs::Scene s = ofs::load_scene(path.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("load_seconds", std::to_string(seconds));
  std::cout << "[ time     ] " << f.file << ": loaded in " << seconds << " s, " << s.face_count() << " triangles\n";
  ASSERT_EQ(s.parts.size(), 1u);
  const ofs::Part& p = s.parts[0];
  EXPECT_EQ(p.name, f.name);
  EXPECT_GE(p.triangle_count(), f.triangles * 65 / 100);
  EXPECT_LE(p.triangle_count(), f.triangles * 135 / 100);
  EXPECT_EQ(p.info.closed, f.closed);
  if (f.closed) {
    EXPECT_TRUE(p.info.manifold);
    EXPECT_GT(volume(p.mesh), 0.0) << "inside-out";
  }
  // Bounds in metres: the tessellation's vertices lie on the surfaces, so its box is the exact
  // one less at most about a deflection per side.
  const ofs::Bounds b = s.bounds();
  ASSERT_GT(s.deflection, 0.0);
  expect_near3(b.max - b.min, f.extent, 2.5 * s.deflection + 1e-9, "extent");
  // The default deflection: 0.001 x the model's diagonal.
  EXPECT_NEAR(s.deflection, 1e-3 * glm::length(f.extent), 1e-3 * glm::length(f.extent) * 0.02);
  EXPECT_TRUE(has_note(s, "Z-up turned to glTF's +Y up; units: metres")) << ::testing::PrintToString(s.notes);
  EXPECT_TRUE(has_note(s, "tessellated at deflection")) << ::testing::PrintToString(s.notes);
}

// Extents: OCCT's tight box of the exact model (mm), as (x, z, y) in metres.
INSTANTIATE_TEST_SUITE_P(
    Occt, CadRealFile,
    ::testing::Values(RealFile{"step/linkrods.step", "the product name", true, 5844, {0.00502028, 0.002, 0.0015}},
                      RealFile{"step/screw.step", "the product name", true, 1344, {0.0198431, 0.0422952, 0.020}},
                      RealFile{"occ/mal_vis.brep", "solid_1", true, 1348, {0.040, 0.065, 0.040}},
                      RealFile{"occ/mal_ecrou.brep", "solid_1", true, 228, {0.044, 0.020, 0.044}},
                      RealFile{"occ/mal_tige.brep", "solid_1", true, 364, {0.240, 0.020, 0.060}},
                      RealFile{"occ/Pump_Nut.brep", "solid_1", true, 2478, {0.0531281, 0.0599512, 0.015}},
                      RealFile{"occ/Pump_TopCover.brep", "solid_1", true, 5000, {0.320, 0.320, 0.139059}},
                      // Trimmed surfaces, no solid: sewn into one open shell. The file's global section says
                      // millimetres; its numbers look like metres (a 0.1 mm bearing, as the file says).
                      RealFile{"iges/bearing.iges", "shell_1", false, 7369, {1.00977e-4, 3.13517e-5, 1.21977e-4}}),
    [](const ::testing::TestParamInfo<RealFile>& i) {
      std::string n = i.param.file;
      for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

TEST(CadLoad, DeflectionChangesTheTessellation) {
  const fs::path path = kData / "step/screw.step";
  REQUIRE_FILE(path);
  ofs::LoadOptions coarse, fine;
  coarse.deflection = 1e-3;
  fine.deflection = 1e-5;
  const ofs::Scene c = ofs::load_scene(path.string(), coarse), f = ofs::load_scene(path.string(), fine);
  EXPECT_EQ(c.deflection, 1e-3);
  EXPECT_EQ(f.deflection, 1e-5);
  EXPECT_LT(c.face_count() * 2, f.face_count()) << c.face_count() << " vs " << f.face_count();
  EXPECT_TRUE(c.parts[0].info.closed);
  EXPECT_TRUE(f.parts[0].info.closed);
  EXPECT_TRUE(has_note(c, "tessellated at deflection 0.001 m"));
  // Finer than 1e-6 of the model's size: refused, not ground through.
  ofs::LoadOptions absurd;
  absurd.deflection = 1e-9;
  try {
    ofs::load_scene(path.string(), absurd);
    ADD_FAILURE() << "a 1 nm deflection was accepted";
  } catch (const ofs::Error& e) {
    EXPECT_NE(std::string(e.what()).find("too fine"), std::string::npos) << e.what();
  }
}

// ---- the CLI -----------------------------------------------------------------------------------

TEST(CadCli, InfoJsonListsProductNamesAndDeflection) {
  const fs::path path = kData / "step/screw.step";
  REQUIRE_FILE(path);
  auto [out, status] = ofs::testing::capture(std::string(OFS_CLI) + " info '" + path.string() + "' --json");
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j["parts"].size(), 1u);
  EXPECT_EQ(j["parts"][0]["name"], "the product name");
  EXPECT_TRUE(j["parts"][0]["closed"].get<bool>());
  EXPECT_GT(j["deflection"].get<double>(), 0.0);
  const std::string asm_path = write(
      "asm-cli.step", step_file(10, 20, 30, {{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, {{50, 0, 0}, {0, 0, 1}, {1, 0, 0}}}));
  auto [out2, status2] = ofs::testing::capture(std::string(OFS_CLI) + " info '" + asm_path + "' --deflection 0.0001");
  ASSERT_EQ(status2, 0) << out2;
  EXPECT_NE(out2.find("part 'box'"), std::string::npos) << out2;
  EXPECT_NE(out2.find("part 'box#2'"), std::string::npos) << out2;
  EXPECT_NE(out2.find("tessellation deflection: 0.0001 m"), std::string::npos) << out2;
}

TEST(CadCli, ExportedStepLoadsBackWithTheSameTriangles) {
  const fs::path path = kData / "step/screw.step";
  REQUIRE_FILE(path);
  const ofs::Scene s = ofs::load_scene(path.string());
  const std::string out = (tmp() / "screw.glb").string();
  auto [text, status] =
      ofs::testing::capture(std::string(OFS_CLI) + " export '" + path.string() + "' '" + out + "' 2>&1");
  ASSERT_EQ(status, 0) << text;
  const ofs::Scene back = ofs::load_scene(out);
  ASSERT_EQ(back.parts.size(), s.parts.size());
  EXPECT_EQ(back.face_count(), s.face_count());
  EXPECT_EQ(back.parts[0].name, s.parts[0].name);
  const ofs::Bounds a = s.bounds(), b = back.bounds();
  expect_near3(b.min, a.min, 1e-9, "min");
  expect_near3(b.max, a.max, 1e-9, "max");
  EXPECT_EQ(back.parts[0].info.closed, s.parts[0].info.closed);
}

TEST(CadCli, BadDeflectionIsOneLineNamingTheOption) {
  for (const char* v : {"abc", "0", "-1", "nan", "inf", "1mm"}) {
    auto [out, status] =
        ofs::testing::capture(std::string(OFS_CLI) + " info builtin:blocks --deflection '" + v + "' 2>&1");
    EXPECT_EQ(status, 2) << v;
    EXPECT_EQ(out.rfind("ofs info: --deflection: ", 0), 0u) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  }
  for (const char* cmd : {"render builtin:blocks --out x.png", "export builtin:blocks x.glb",
                          "replay builtin:blocks --part a --path '1,1 2,2'"}) {
    auto [out, status] = ofs::testing::capture(std::string(OFS_CLI) + " " + cmd + " --deflection -3 2>&1");
    EXPECT_EQ(status, 2) << cmd << ": " << out;
    EXPECT_NE(out.find("--deflection: '-3'"), std::string::npos) << cmd << ": " << out;
  }
}

TEST(CadCli, BrokenFilesExit2WithOneLine) {
  const fs::path bad = fs::path(OFS_SOURCE_DIR) / "tests" / "data" / "bad";
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(bad)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".step" && ext != ".stp" && ext != ".iges" && ext != ".igs" && ext != ".brep") continue;
    ++n;
    auto [out, status] = ofs::testing::capture(std::string(OFS_CLI) + " info '" + e.path().string() + "' 2>&1");
    EXPECT_EQ(status, 2) << e.path() << ": " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_EQ(out.rfind("ofs info: " + e.path().string() + ": ", 0), 0u) << out;
    // In process too (except where OCCT itself crashes, which only the child survives): a
    // one-line error, never another exception.
    if (out.find("OCCT crashed") != std::string::npos) continue;
    ofs::CadOptions in;
    in.isolate = false;
    try {
      ofs::load_cad(e.path().string(), in);
      ADD_FAILURE() << e.path() << " loaded";
    } catch (const ofs::Error& err) {
      EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos) << err.what();
    }
  }
  EXPECT_GE(n, 10u);
}

// Every sample file of occt-misc (STEP, IGES, BREP; terrain.brep aside: a 3.4 MB B-spline that
// takes about 45 s to tessellate at the default deflection, so it is stopped at its time budget)
// loads, or fails in one line naming it (edge.brep and asahi.brep hold no face).
TEST(CadCli, EveryOcctSampleLoadsOrFailsInOneLine) {
  if (!fs::is_directory(kData)) GTEST_SKIP() << kData << " is missing (occt-misc)";
  std::size_t loaded = 0, failed = 0;
  for (const char* dir : {"step", "iges", "occ"}) {
    if (!fs::is_directory(kData / dir)) continue;
    for (const auto& e : fs::directory_iterator(kData / dir)) {
      const std::string ext = e.path().extension().string();
      if (ext != ".step" && ext != ".iges" && ext != ".brep") continue;
      if (e.path().filename() == "terrain.brep") continue;
      auto [out, status] = ofs::testing::capture(std::string(OFS_CLI) + " info '" + e.path().string() + "' 2>&1");
      if (status == 0) {
        ++loaded;
        EXPECT_NE(out.find(" parts, "), std::string::npos) << out;
      } else {
        ++failed;
        EXPECT_EQ(status, 2) << e.path() << ": " << out;
        EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
        EXPECT_EQ(out.find("OCCT crashed"), std::string::npos) << out;
      }
    }
  }
  EXPECT_GE(loaded, 30u) << failed << " failed";
  EXPECT_LE(failed, 2u);
}

}  // namespace

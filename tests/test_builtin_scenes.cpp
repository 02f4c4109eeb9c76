// Built-in scenes and the mesh builders behind them: every part closed, manifold, welded,
// outward; scene invariants (resting contacts, no overlaps, chair under table); the bolt-plate's
// zero clearance (bit-identical hole and shaft walls) and the loose variant's 1% clearance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <numeric>
#include <set>

#include "geometry/builtin/params.h"
#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"

using namespace ofs;
using glm::dvec2;
using glm::dvec3;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Signed volume of each connected shell (vertices shared by index), in shell order.
std::vector<double> shell_volumes(const Mesh& m) {
  std::vector<std::uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t v) {
    return parent[v] == v ? v : parent[v] = find(parent[v]);
  };
  for (const auto& t : m.triangles) {
    parent[find(t.y)] = find(t.x);
    parent[find(t.z)] = find(t.x);
  }
  std::map<std::uint32_t, double> vol;
  for (const auto& t : m.triangles) {
    const dvec3 a = m.vertices[t.x], b = m.vertices[t.y], c = m.vertices[t.z];
    vol[find(t.x)] += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  std::vector<double> out;
  for (const auto& [root, v] : vol) out.push_back(v);
  return out;
}

// True if an edge of one triangle pierces the other's interior (endpoints strictly on both
// sides of its plane, the crossing point strictly inside it): a transversal crossing. A sanity
// check in doubles with a tolerance, not an exact predicate.
bool edge_pierces(const dvec3& p, const dvec3& q, const dvec3* t, double eps) {
  const dvec3 n = glm::normalize(glm::cross(t[1] - t[0], t[2] - t[0]));
  const double dp = glm::dot(n, p - t[0]), dq = glm::dot(n, q - t[0]);
  if (!((dp > eps && dq < -eps) || (dp < -eps && dq > eps))) return false;
  const dvec3 x = p + (q - p) * (dp / (dp - dq));
  for (int i = 0; i < 3; ++i) {
    const dvec3 e = t[(i + 1) % 3] - t[i];
    const dvec3 inward = glm::normalize(glm::cross(n, e));
    if (glm::dot(inward, x - t[i]) <= eps) return false;
  }
  return true;
}

bool triangles_cross(const dvec3* a, const dvec3* b, double eps) {
  for (int i = 0; i < 3; ++i)
    if (edge_pierces(a[i], a[(i + 1) % 3], b, eps) || edge_pierces(b[i], b[(i + 1) % 3], a, eps)) return true;
  return false;
}

// Pairs of triangles that share no vertex and still cross: a self-intersecting mesh.
std::size_t self_crossings(const Mesh& m) {
  const std::size_t n = m.triangles.size();
  std::vector<Bounds> box(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) box[i].add(m.vertices[m.triangles[i][k]]);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto x, auto y) { return box[x].min.x < box[y].min.x; });
  std::size_t crossings = 0;
  for (std::size_t oi = 0; oi < n; ++oi)
    for (std::size_t oj = oi + 1; oj < n && box[order[oj]].min.x <= box[order[oi]].max.x; ++oj) {
      const std::size_t i = order[oi], j = order[oj];
      if (box[i].max.y < box[j].min.y || box[j].max.y < box[i].min.y || box[i].max.z < box[j].min.z ||
          box[j].max.z < box[i].min.z)
        continue;
      const auto &ti = m.triangles[i], &tj = m.triangles[j];
      bool shared = false;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) shared = shared || ti[a] == tj[b];
      if (shared) continue;
      const dvec3 a[3] = {m.vertices[ti.x], m.vertices[ti.y], m.vertices[ti.z]};
      const dvec3 b[3] = {m.vertices[tj.x], m.vertices[tj.y], m.vertices[tj.z]};
      if (triangles_cross(a, b, 1e-12)) ++crossings;
    }
  return crossings;
}

void expect_good_mesh(const Mesh& m, const std::string& what) {
  ASSERT_FALSE(m.triangles.empty()) << what;
  MeshInfo info = compute_mesh_info(m);
  EXPECT_TRUE(info.closed) << what;
  EXPECT_TRUE(info.manifold) << what;
  EXPECT_EQ(info.degenerate_triangles, 0u) << what;
  std::set<std::tuple<double, double, double>> unique;
  for (const auto& v : m.vertices) unique.insert({v.x, v.y, v.z});
  EXPECT_EQ(unique.size(), m.vertices.size()) << what << ": vertices are not welded";
  for (double vol : shell_volumes(m)) EXPECT_GT(vol, 0.0) << what << ": a shell faces inward";
  EXPECT_EQ(self_crossings(m), 0u) << what << ": self-intersecting";
}

const Part& part(const Scene& s, const std::string& name) { return s.parts[s.part_index(name)]; }
Bounds bounds(const Scene& s, const std::string& name) { return s.part_bounds(s.part_index(name)); }

}  // namespace

// ---- mesh builders ----

TEST(MeshBuilders, BoxAndBoxUnion) {
  Mesh box = make_box({0, 0, 0}, {1, 2, 3});
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  expect_good_mesh(box, "box");
  EXPECT_DOUBLE_EQ(shell_volumes(box)[0], 6.0);
  // Two boxes sharing part of a face: one closed mesh, volume the sum.
  Mesh u = make_box_union({{{0, 0, 0}, {1, 1, 1}}, {{0.25, 1, 0.25}, {0.75, 3, 0.75}}});
  expect_good_mesh(u, "box union");
  EXPECT_NEAR(shell_volumes(u)[0], 1.0 + 0.5, 1e-12);
  EXPECT_THROW(make_box({0, 0, 0}, {1, 0, 1}), Error);
  // The self-intersection check used below does see crossings: two overlapping shells.
  Mesh two = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(two, make_box({0.3, 0.6, 0.45}, {1.4, 1.7, 1.2}));
  EXPECT_GT(self_crossings(two), 0u);
  Mesh apart = make_box({0, 0, 0}, {1, 1, 1});
  append_mesh(apart, make_box({1, 0, 0}, {2, 1, 1}));  // touching faces only
  EXPECT_EQ(self_crossings(apart), 0u);
}

TEST(MeshBuilders, LatheTorusSweepSlab) {
  const UnitCircle c = unit_circle(24, 0.1);
  Mesh cyl = make_lathe({{0, 0}, {1, 0}, {1, 2}, {0, 2}}, c);
  expect_good_mesh(cyl, "cylinder");
  // A regular 24-gon prism of circumradius 1 and height 2 (to grid rounding).
  EXPECT_NEAR(shell_volumes(cyl)[0], 2.0 * 0.5 * 24 * std::sin(2 * M_PI / 24), 1e-8);
  Mesh ring = make_lathe({{1, 0}, {2, 0}, {2, 1}, {1, 1}}, c, /*closed=*/true);
  expect_good_mesh(ring, "ring");
  expect_good_mesh(make_torus(1.0, 0.25, 32, 12), "torus");
  std::vector<dvec3> path{{0, 0, 0}, {0, 1, 0}, {0, 1.5, -0.5}, {0, 1.7, -1.2}};
  expect_good_mesh(make_sweep(rounded_rectangle(0.3, 0.1, 0.05, 4), path, {1, 0, 0}), "sweep");
  expect_good_mesh(make_rounded_slab(0.5, 0.3, 0.2, 0.1, 0.05, 6, 4), "slab");
  std::vector<dvec2> hexagon;
  for (int k = 0; k < 6; ++k) hexagon.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3));
  Mesh prism = make_prism(hexagon, 0.0, 2.0);
  expect_good_mesh(prism, "prism");
  EXPECT_EQ(prism.triangles.size(), 24u);
  EXPECT_NEAR(shell_volumes(prism)[0], 2.0 * 1.5 * std::sqrt(3.0), 1e-8);
  EXPECT_THROW(unit_circle(2), Error);
  EXPECT_THROW(make_lathe({{0, 0}, {0, 1}, {1, 1}, {0, 2}}, c), Error);  // r = 0 inside the profile
}

TEST(MeshBuilders, PolygonLoopRefusesToCutCorners) {
  const std::vector<dvec2> square{{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  EXPECT_THROW(polygon_loop(unit_circle(6), square, 0.0), Error);  // no direction at 45 deg
  auto loop = polygon_loop(unit_circle(8), square, 0.5);
  ASSERT_EQ(loop.size(), 8u);
  EXPECT_EQ(loop[0], dvec3(1, 0.5, 0));
  EXPECT_EQ(loop[1], dvec3(1, 0.5, 1));  // the corner itself
  for (const auto& p : loop) EXPECT_DOUBLE_EQ(std::max(std::fabs(p.x), std::fabs(p.z)), 1.0);
}

TEST(MeshBuilders, GridValuesAddExactly) {
  const double a = snap_to_grid(0.025), b = snap_to_grid(0.0041234567);
  EXPECT_EQ((b + a) - a, b);
  EXPECT_EQ(snap_to_grid(a), a);
}

// ---- scenes ----

TEST(BuiltinScenes, NamesInDocumentationOrder) {
  EXPECT_EQ(builtin_scene_names(),
            (std::vector<std::string>{"blocks", "chair-table", "step", "bolt-plate", "bolt-plate-loose", "lounge",
                                      "chair-assembly", "turned-pin", "turned-pin-stored", "chair-backrest",
                                      "turned-chair-backrest", "wall-shelf", "tray-cups", "turned-assembly"}));
}

// The grid-exact scenes (every vertex on the 2^-32 m grid, parts only touching); the turned
// ones are float-authored on purpose (geometry/builtin/turned.h).
bool grid_exact(const std::string& name) { return name.rfind("turned-", 0) != 0; }

TEST(BuiltinScenes, TurnedScenesAreFloatDataAsACadExportWritesThem) {
  for (const std::string name : {"turned-pin", "turned-pin-stored", "turned-assembly"}) {
    Scene s = make_builtin_scene(name);
    EXPECT_TRUE(s.float32_data) << name;
    for (const Part& p : s.parts)
      for (const dvec3& v : p.mesh.vertices)
        for (int k = 0; k < 3; ++k) ASSERT_EQ(double(float(v[k])), v[k]) << name << "/" << p.name;
    // No face of the block lies in a coordinate plane (turned off every axis).
    const Part& block = part(s, s.find_part("block") ? "block" : "block-1");
    for (const auto& t : block.mesh.triangles) {
      const dvec3 n = glm::cross(block.mesh.vertices[t.y] - block.mesh.vertices[t.x],
                                 block.mesh.vertices[t.z] - block.mesh.vertices[t.x]);
      EXPECT_FALSE((n.x == 0 && n.y == 0) || (n.y == 0 && n.z == 0) || (n.x == 0 && n.z == 0)) << name;
    }
  }
}

TEST(BuiltinScenes, EveryPartIsClosedManifoldWeldedAndOutward) {
  for (const auto& name : builtin_scene_names()) {
    Scene s = make_builtin_scene(name);
    EXPECT_EQ(s.source, "builtin:" + name);
    ASSERT_GE(s.parts.size(), 2u) << name;
    std::uint32_t faces = 0;
    for (const auto& p : s.parts) {
      expect_good_mesh(p.mesh, name + "/" + p.name);
      EXPECT_TRUE(p.info.closed && p.info.manifold) << name << "/" << p.name << ": info not filled";
      EXPECT_EQ(p.first_face, faces);
      faces += static_cast<std::uint32_t>(p.triangle_count());
      EXPECT_EQ(p.translation, dvec3(0.0));
    }
    EXPECT_EQ(s.face_count(), faces) << name;
    EXPECT_TRUE(s.notes.empty()) << name << ": " << s.notes.front();
  }
}

TEST(BuiltinScenes, UnknownNameListsKnownOnes) {
  try {
    make_builtin_scene("chair");
    FAIL() << "no throw";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("unknown built-in scene 'chair'"), std::string::npos) << msg;
    for (const auto& n : builtin_scene_names()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST(BuiltinScenes, DefaultCameraSeesEveryPart) {
  const Viewport vp{800, 600};
  for (const auto& name : builtin_scene_names()) {
    Scene s = make_builtin_scene(name);
    ASSERT_FALSE(s.cameras.empty()) << name;
    const Camera& cam = s.cameras.front();
    EXPECT_EQ(cam.name, "default");
    EXPECT_NO_THROW(cam.validate());
    EXPECT_GT(cam.eye.y, cam.target.y) << name;  // from above
    EXPECT_GT(cam.eye.z, cam.target.z) << name;  // from the +z side
    for (std::size_t i = 0; i < s.parts.size(); ++i) {
      if (s.parts[i].name == "floor") continue;
      Bounds b = s.part_bounds(i);
      for (int k = 0; k < 8; ++k) {
        dvec3 corner{k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z};
        dvec3 p = cam.project(vp, corner);
        EXPECT_TRUE(p.x >= 0 && p.x <= vp.width && p.y >= 0 && p.y <= vp.height && p.z > cam.znear)
            << name << "/" << s.parts[i].name << " corner " << k << " at pixel " << p.x << "," << p.y;
      }
    }
  }
}

// Parts only touch at rest: no two bounding boxes overlap with positive volume.
TEST(BuiltinScenes, NoTwoPartsOverlap) {
  for (const auto& name : builtin_scene_names()) {
    if (!grid_exact(name)) continue;
    Scene s = make_builtin_scene(name);
    for (std::size_t i = 0; i < s.parts.size(); ++i)
      for (std::size_t j = i + 1; j < s.parts.size(); ++j) {
        Bounds a = s.part_bounds(i), b = s.part_bounds(j);
        bool separated = false;
        for (int k = 0; k < 3; ++k)
          separated = separated || std::min(a.max[k], b.max[k]) <= std::max(a.min[k], b.min[k]);
        EXPECT_TRUE(separated) << name << ": " << s.parts[i].name << " overlaps " << s.parts[j].name;
      }
  }
}

// Every part that stands on something has its lowest y equal to the support's highest y,
// exactly, with footprints that overlap (it stands on it, not beside it).
TEST(BuiltinScenes, PartsRestExactlyOnTheirSupports) {
  const std::vector<std::tuple<std::string, std::string, std::string>> rests{
      {"blocks", "P", "background"},
      {"chair-table", "table", "floor"},
      {"chair-table", "chair", "floor"},
      {"step", "S", "floor"},
      {"step", "T", "floor"},
      {"bolt-plate", "bolt", "plate"},
      {"bolt-plate-loose", "bolt", "plate"},
      {"lounge", "leg-1", "floor"},
      {"lounge", "leg-2", "floor"},
      {"lounge", "leg-3", "floor"},
      {"lounge", "leg-4", "floor"},
      {"lounge", "frame", "leg-1"},
      {"lounge", "frame", "leg-4"},
      {"lounge", "seat-cushion", "frame"},
      {"lounge", "backrest", "frame"},
      {"lounge", "armrest-left", "frame"},
      {"lounge", "armrest-right", "frame"},
      {"lounge", "ottoman", "floor"},
      {"chair-assembly", "base", "floor"},
      {"chair-assembly", "post", "floor"},
      {"chair-assembly", "seat", "floor"},
      {"chair-assembly", "backrest", "floor"},
      {"chair-assembly", "armrest-left", "floor"},
      {"chair-assembly", "armrest-right", "floor"},
      {"chair-backrest", "table", "floor"},
      {"chair-backrest", "platform", "floor"},
      {"chair-backrest", "chair", "floor"},
      {"wall-shelf", "crate", "floor"},
      {"tray-cups", "table", "floor"},
      {"tray-cups", "cabinet", "table"},
      {"tray-cups", "tray", "table"},
      {"tray-cups", "cup-1", "tray"},
      {"tray-cups", "cup-2", "tray"},
      {"tray-cups", "cup-3", "tray"}};
  // Parts hung on a wall (its front face at its highest z): their lowest z is the wall's.
  const std::vector<std::tuple<std::string, std::string, std::string>> hangs{{"wall-shelf", "picture", "wall"},
                                                                             {"wall-shelf", "shelf", "wall"}};
  std::map<std::string, std::set<std::string>> covered;
  // p's lowest coordinate along `axis` is the support's highest, their extents overlapping across it.
  auto check = [&](const std::string& scene, const std::string& p, const std::string& support, int axis) {
    Scene s = make_builtin_scene(scene);
    Bounds a = bounds(s, p), b = bounds(s, support);
    EXPECT_EQ(a.min[axis], b.max[axis]) << scene << ": " << p << " on " << support;
    for (int k = 0; k < 3; ++k) {
      if (k == axis) continue;
      EXPECT_TRUE(a.min[k] < b.max[k] && b.min[k] < a.max[k]) << scene << ": " << p << " is not on " << support;
    }
    covered[scene].insert(p);
  };
  for (const auto& [scene, p, wall] : hangs) check(scene, p, wall, 2);
  for (const auto& [scene, p, support] : rests) check(scene, p, support, 1);
  // Every part is either listed or is a scene's bottom (floor, plate, background, wall).
  for (const auto& name : builtin_scene_names()) {
    if (!grid_exact(name)) continue;
    Scene s = make_builtin_scene(name);
    for (const auto& p : s.parts)
      if (p.name != "floor" && p.name != "plate" && p.name != "background" && p.name != "wall") {
        EXPECT_TRUE(covered[name].count(p.name)) << name << "/" << p.name << " rests on nothing listed";
      }
  }
}

TEST(BuiltinScenes, BlocksHasStepFacesSAndT) {
  Scene s = make_builtin_scene("blocks");
  const Part& bg = part(s, "background");
  int s_tris = 0, t_tris = 0;
  for (const auto& t : bg.mesh.triangles) {
    dvec3 a = bg.world_vertex(t.x), b = bg.world_vertex(t.y), c = bg.world_vertex(t.z);
    dvec3 n = glm::cross(b - a, c - a);
    if (!(n.y > 0 && n.x == 0 && n.z == 0)) continue;
    if (a.y == snap_to_grid(0.8)) {
      ++s_tris;
      EXPECT_GE(std::min({a.x, b.x, c.x}), 0.0);
    }
    if (a.y == snap_to_grid(0.4)) {
      ++t_tris;
      EXPECT_LE(std::max({a.x, b.x, c.x}), 0.0);
    }
  }
  EXPECT_EQ(s_tris, 2);
  EXPECT_EQ(t_tris, 2);
  Bounds p = bounds(s, "P");
  EXPECT_GE(p.min.x, 0.0);  // P rests on s only
  EXPECT_EQ(p.min.y, snap_to_grid(0.8));
}

TEST(BuiltinScenes, StepTIsTallerThanSAndApproachesIt) {
  Scene s = make_builtin_scene("step");
  Bounds S = bounds(s, "S"), T = bounds(s, "T");
  EXPECT_LT(T.max.x, S.min.x);
  EXPECT_GT(T.max.y, S.max.y);
  EXPECT_TRUE(T.min.z < S.max.z && S.min.z < T.max.z);  // on a collision course along +x
}

TEST(BuiltinScenes, ChairFitsUnderTable) {
  Scene s = make_builtin_scene("chair-table");
  const Part& table = part(s, "table");
  Bounds tb = bounds(s, "table"), cb = bounds(s, "chair");
  // Clearance: the lowest table vertex above the feet is the top's underside.
  double clearance = tb.max.y;
  std::set<double> foot_x, foot_z;
  for (std::size_t i = 0; i < table.mesh.vertices.size(); ++i) {
    dvec3 v = table.world_vertex(i);
    if (v.y > tb.min.y) clearance = std::min(clearance, v.y);
    if (v.y == tb.min.y) foot_x.insert(v.x), foot_z.insert(v.z);
  }
  ASSERT_EQ(foot_x.size(), 4u);
  ASSERT_EQ(foot_z.size(), 4u);
  const double gap_x = *std::next(foot_x.begin(), 2) - *std::next(foot_x.begin(), 1);
  const double gap_z = *std::next(foot_z.begin(), 2) - *std::next(foot_z.begin(), 1);
  EXPECT_LT(cb.max.y - cb.min.y, clearance - tb.min.y);
  EXPECT_LT(cb.max.x - cb.min.x, gap_x);
  EXPECT_LT(cb.max.z - cb.min.z, gap_z);
  EXPECT_GT(cb.min.z, tb.max.z);  // it starts in front of the table, toward the camera
}

TEST(BuiltinScenes, LoungeSizeAndParts) {
  Scene s = make_builtin_scene("lounge");
  EXPECT_GE(s.parts.size(), 8u);
  EXPECT_LE(s.parts.size(), 12u);
  EXPECT_GE(s.face_count(), 12000u);
  EXPECT_LE(s.face_count(), 14500u);
}

TEST(BuiltinScenes, ChairAssemblyBaseIsOnePartWithFiveRollers) {
  Scene s = make_builtin_scene("chair-assembly");
  const Part& base = part(s, "base");
  EXPECT_EQ(shell_volumes(base.mesh).size(), 6u);  // arms + column, and five rollers
  for (const char* p : {"post", "seat", "backrest", "armrest-left", "armrest-right", "floor"})
    EXPECT_TRUE(s.find_part(p).has_value()) << p;
}

// ---- bolt-plate ----

namespace {

struct Walls {
  std::set<std::pair<std::uint64_t, std::uint64_t>> hole, shaft;  // (x, z) bit patterns
  std::vector<double> hole_r, shaft_r;
};

// World vertices of the plate at radius ~hole_r around the axis, and of the bolt (moved onto
// the axis and seated) at radius ~r.
Walls walls(const std::string& scene, double hole_r) {
  using namespace builtin;
  Scene s = make_builtin_scene(scene);
  Part plate = part(s, "plate"), bolt = part(s, "bolt");
  bolt.translation = dvec3(kHoleX - kBoltStartX, -kShaftLength, kHoleZ - kBoltStartZ);
  Walls w;
  auto radius = [](const dvec3& v) { return std::hypot(v.x - kHoleX, v.z - kHoleZ); };
  for (std::size_t i = 0; i < plate.mesh.vertices.size(); ++i) {
    dvec3 v = plate.world_vertex(i);
    if (std::fabs(radius(v) - hole_r) < 1e-7) w.hole.insert({bits(v.x), bits(v.z)}), w.hole_r.push_back(radius(v));
  }
  for (std::size_t i = 0; i < bolt.mesh.vertices.size(); ++i) {
    dvec3 v = bolt.world_vertex(i);
    if (std::fabs(radius(v) - kBoltRadius) < 1e-7)
      w.shaft.insert({bits(v.x), bits(v.z)}), w.shaft_r.push_back(radius(v));
  }
  return w;
}

}  // namespace

TEST(BoltPlate, HoleAndShaftWallsAreBitIdentical) {
  using namespace builtin;
  Walls w = walls("bolt-plate", kBoltRadius);
  EXPECT_EQ(w.hole.size(), std::size_t(kBoltSegments));
  EXPECT_EQ(w.hole_r.size(), 2u * kBoltSegments);   // wall from y = 0 to the chamfer
  EXPECT_EQ(w.shaft_r.size(), 2u * kBoltSegments);  // wall from the tip chamfer to the head
  EXPECT_EQ(w.hole, w.shaft);
}

TEST(BoltPlate, ChamfersHeadAndLengthLetTheBoltPassAndSeat) {
  using namespace builtin;
  Scene s = make_builtin_scene("bolt-plate");
  const Part& plate = part(s, "plate");
  const Part& bolt = part(s, "bolt");
  Bounds pb = bounds(s, "plate"), bb = bounds(s, "bolt");
  EXPECT_EQ(pb.min.y, 0.0);
  EXPECT_EQ(pb.max.y, kPlateThickness);
  EXPECT_EQ(bb.min.y, pb.max.y);  // standing on the plate, not in it
  EXPECT_EQ(bb.max.y - bb.min.y, kShaftLength + kHeadHeight);
  EXPECT_GT(kShaftLength, kPlateThickness);
  int entry = 0, tip = 0;
  for (const auto& v : plate.mesh.vertices)
    if (v.y == kPlateThickness && std::fabs(std::hypot(v.x, v.z) - (kBoltRadius + kChamfer)) < 1e-9) ++entry;
  double head_min_r = 1e9;
  for (const auto& v : bolt.mesh.vertices) {
    if (v.y == 0.0 && std::fabs(std::hypot(v.x, v.z) - (kBoltRadius - kChamfer)) < 1e-9) ++tip;
    if (v.y == kShaftLength + kHeadHeight && (v.x != 0 || v.z != 0))
      head_min_r = std::min(head_min_r, std::hypot(v.x, v.z));
  }
  EXPECT_EQ(entry, kBoltSegments);
  EXPECT_EQ(tip, kBoltSegments);
  EXPECT_NEAR(head_min_r, kHeadAcrossFlats / 2, 1e-9);  // the flats' midpoints
  EXPECT_GT(head_min_r, kBoltRadius + kChamfer);        // the head covers the chamfer
}

TEST(BoltPlate, LooseHasOnePercentClearance) {
  using namespace builtin;
  Walls w = walls("bolt-plate-loose", kLooseHoleRadius);
  ASSERT_EQ(w.hole_r.size(), 2u * kBoltSegments);
  ASSERT_EQ(w.shaft_r.size(), 2u * kBoltSegments);
  double hole = std::accumulate(w.hole_r.begin(), w.hole_r.end(), 0.0) / w.hole_r.size();
  double shaft = std::accumulate(w.shaft_r.begin(), w.shaft_r.end(), 0.0) / w.shaft_r.size();
  EXPECT_NEAR(hole / shaft, 1.01, 1e-7);
  EXPECT_GT(*std::min_element(w.hole_r.begin(), w.hole_r.end()), *std::max_element(w.shaft_r.begin(), w.shaft_r.end()));
}

// Issue 16, part 2: exact face-flush turning (src/core/flush_turn.h). A box lying on one edge on
// a tilted ramp is turned flush onto the ramp and rests there in contact, by the independent
// Epeck reference (tests/reference/reference.h); a turn into a block on the ramp is refused with
// one line naming it; bad indices are refused with one line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "geometry/error.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"
#include "src/core/flush_turn.h"
#include "tests/ramp_scene.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;

namespace {

using V = glm::dvec3;
constexpr double kTol = 1e-9;  // the stated contact tolerance of these checks

}  // namespace

TEST(FlushTurn, ABoxOnAnEdgeOfATiltedRampTurnsFlushOntoItAndRestsInContact) {
  Ramp r = ramp_scene();
  const std::uint32_t onto = top_face(r), face = facing(r.scene, r.box, r.up);
  // On its edge: its lowest corners on the ramp's plane within a rounding, not crossing it.
  ASSERT_NE(reference_classify(r.scene, r.box, r.scene.parts[r.box].translation, {r.ramp}, kTol),
            Relation::Penetrating);
  const FlushTurn t = flush_turn(r.scene, r.box, face, onto, kTol);
  EXPECT_NEAR(t.angle_deg, 30.0, 1e-9);
  EXPECT_NEAR(glm::length(t.rotation), 1.0, 1e-15);
  EXPECT_LE(t.flatness, kTol * (std::abs(r.up.x) + std::abs(r.up.y)) + 1e-12);
  // The pivot is on the contact edge: on the ramp's plane.
  EXPECT_NEAR(glm::dot(t.pivot, r.up), 0.0, 1e-12);
  Scene after = r.scene;
  after.parts[r.box].transform = t.transform;
  after.parts[r.box].translation = t.translation;
  EXPECT_EQ(reference_classify(after, r.box, t.translation, {r.ramp}, kTol), Relation::Contact);
  // Flush: every corner of the box's bottom face (both its triangles) on the ramp's plane, and
  // the whole box on the ramp's side of it.
  double lowest = INFINITY, highest_bottom = -INFINITY;
  for (const V& v : after.parts[r.box].world_vertices_at_rest())
    lowest = std::min(lowest, glm::dot(r.up, v + t.translation));
  const auto plane = face_plane(after, after.parts[r.box].first_face + face);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(glm::dot(plane->normal, -r.up), 1.0, 1e-14);
  for (std::uint32_t k = 0; k < after.parts[r.box].mesh.triangles.size(); ++k) {
    const auto pl = face_plane(after, after.parts[r.box].first_face + k);
    if (!pl || glm::dot(pl->normal, -r.up) < 1.0 - 1e-12) continue;
    for (int c = 0; c < 3; ++c) {
      const V w = after.parts[r.box].world_vertex(after.parts[r.box].mesh.triangles[k][c]);
      highest_bottom = std::max(highest_bottom, std::abs(glm::dot(r.up, w)));
    }
  }
  // (A max-norm tolerance lets a part settle up to kTol |n|_1 into what it rests on.)
  const double along = kTol * (std::abs(r.up.x) + std::abs(r.up.y) + std::abs(r.up.z));
  EXPECT_GE(lowest, -along - 1e-15);
  EXPECT_LE(highest_bottom, along + 1e-12);
}

TEST(FlushTurn, ATurnIntoABlockOnTheRampIsRefusedWithOneLine) {
  Ramp r = ramp_scene();
  const std::uint32_t onto = top_face(r), face = facing(r.scene, r.box, r.up);
  add_block_under_turn(r, face, onto, kTol);
  ASSERT_NE(reference_classify(r.scene, r.box, r.scene.parts[r.box].translation, {2}, kTol), Relation::Penetrating);
  try {
    flush_turn(r.scene, r.box, face, onto, kTol);
    FAIL() << "the turn into the block was taken";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("would interpenetrate 'block'; not turned"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(FlushTurn, BadFacesAreRefusedWithOneLine) {
  Ramp r = ramp_scene();
  const std::uint32_t onto = top_face(r);
  auto refused = [&](std::size_t part, std::uint32_t face, std::uint32_t target, const std::string& words) {
    try {
      flush_turn(r.scene, part, face, target, kTol);
      ADD_FAILURE() << "taken: " << words;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused(r.box, 12, onto, "part 'box' has no face 12 (it has 12)");
  refused(r.box, 0, 9999, "the scene has no face 9999");
  refused(r.box, 0, r.scene.parts[r.box].first_face + 3, "face 3 of 'box' is the turned part's own");
  refused(7, 0, onto, "part index 7 is out of range");
}

TEST(FlushTurn, RotationBetweenTakesOneNormalOntoTheOther) {
  for (const auto& [a, b] : std::vector<std::pair<V, V>>{{{0, 1, 0}, {0, -1, 0}},
                                                         {{1, 0, 0}, {0, 0, 1}},
                                                         {glm::normalize(V(1, 2, 3)), glm::normalize(V(-3, 1, 0.5))},
                                                         {{0, 0, 1}, {0, 0, 1}}}) {
    const glm::dquat q = rotation_between(a, b);
    EXPECT_NEAR(glm::length(q * a - b), 0.0, 1e-15) << a.x << "," << a.y << "," << a.z;
  }
}

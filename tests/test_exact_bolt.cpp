// The zero-clearance bolt of builtin:bolt-plate: Contact at >= 1000 positions along the hole's
// axis (including the seated pose and the plate's top and bottom levels), Penetrating for any
// lateral offset of 1e-9 r while the shaft is in the hole; toi seats it exactly; the tip flush on
// the hole's chamfer is decided by the double filter alone (exact normals of grid facets).
#include <gtest/gtest.h>

#include "geometry/builtin/params.h"
#include "geometry/builtin/scenes.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/stats.h"

using namespace ofs;
using namespace ofs::builtin;

namespace {
struct Bolt {
  Scene scene = make_builtin_scene("bolt-plate");
  std::size_t bolt = scene.part_index("bolt");
  std::size_t plate = scene.part_index("plate");
  ExactStatic st{scene, {plate}};
  ExactMover mv{scene.parts[bolt]};
  // Translation that puts the bolt on the axis with offset dy along it.
  glm::dvec3 on_axis(double dy) const {
    return scene.parts[bolt].translation + glm::dvec3(kHoleX - kBoltStartX, dy, kHoleZ - kBoltStartZ);
  }
};
}  // namespace

TEST(ExactBolt, ContactAlongTheWholeAxis) {
  Bolt b;
  int positions = 0;
  // dy from -kShaftLength (seated) to -2 kChamfer: every pose is a zero-clearance contact.
  const double lo = -kShaftLength, hi = -2 * kChamfer;
  for (int k = 0; k <= 1000; ++k) {
    const double dy = k == 1000 ? hi : lo + (hi - lo) * k / 1000.0;
    ASSERT_EQ(classify(b.mv, b.on_axis(dy), b.st), Relation::Contact) << "dy=" << dy;
    ++positions;
  }
  // Levels where the tip is exactly at the plate's bottom, where the shaft's chamfer ends at
  // the top, and the seated pose.
  for (double dy :
       {-kPlateThickness, -kPlateThickness + kChamfer, -kShaftLength, -2 * kChamfer, -kPlateThickness - kChamfer}) {
    EXPECT_EQ(classify(b.mv, b.on_axis(dy), b.st), Relation::Contact) << dy;
    ++positions;
  }
  EXPECT_GE(positions, 1000);
}

TEST(ExactBolt, LateralOffsetPenetrates) {
  Bolt b;
  const double e = 1e-9 * kBoltRadius;
  for (int k = 0; k <= 20; ++k) {
    const double dy = -kShaftLength + (kShaftLength - 2 * kChamfer) * k / 20.0;
    const glm::dvec3 t = b.on_axis(dy);
    EXPECT_EQ(classify(b.mv, t + glm::dvec3(e, 0, 0), b.st), Relation::Penetrating) << dy;
    EXPECT_EQ(classify(b.mv, t + glm::dvec3(0, 0, -e), b.st), Relation::Penetrating) << dy;
    EXPECT_EQ(classify(b.mv, t + glm::dvec3(-0.6 * e, 0, 0.8 * e), b.st), Relation::Penetrating) << dy;
  }
}

TEST(ExactBolt, DropOntoTheAxisSeatsExactly) {
  Bolt b;
  // Lifted above the plate on the axis, dropped along -y: it falls through the hole and seats
  // with the head's underside on the plate's top (zero clearance all the way).
  const glm::dvec3 t0 = b.on_axis(0.01);
  const Impact imp = time_of_impact(b.mv, t0, {0, -1, 0}, 0.0, 1.0, b.st, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(imp.hit);
  EXPECT_EQ(imp.translation, b.on_axis(-kShaftLength));
  EXPECT_EQ(imp.relation, Relation::Contact);
}

// The bolt's tip on the hole's chamfer (dy = -2 kChamfer: the 45-degree cones flush, their
// facets coplanar in pairs, none of them with an axis-parallel edge): grid coordinates give
// every facet an exact normal in doubles, so the filter decides every pair and the answer
// (Contact) needs no exact arithmetic (it took 944 such pairs and 8 ms before); a lateral
// offset of 1e-9 r is Penetrating.
TEST(ExactBolt, ChamferOnChamferIsDecidedInDoubles) {
  Bolt b;
  const ExactSideQueries no_memo;  // every query computed (the pair counts below), none memoised
  const glm::dvec3 t = b.on_axis(-2 * kChamfer);
  const ExactStats q0 = exact_stats();
  EXPECT_EQ(classify(b.mv, t, b.st), Relation::Contact);
  const ExactStats d = exact_stats() - q0;
  EXPECT_GT(d.pairs, 0u);
  EXPECT_EQ(d.slow_pairs, 0u);
  const double e = 1e-9 * kBoltRadius;
  EXPECT_EQ(classify(b.mv, t + glm::dvec3(e, 0.0, 0.0), b.st), Relation::Penetrating);
}

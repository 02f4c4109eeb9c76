// The pieces that seat a part in a fit: channels (a line the contacts hold the part on), the
// fit snap (flush face pairs vote for the centring correction), and the breakaway of a part
// held in a pocket once the cursor is far from it.
#include <gtest/gtest.h>

#include <cmath>

#include "drag_harness.h"
#include "geometry/builtin/curved.h"
#include "geometry/builtin/params.h"
#include "geometry/builtin/turned.h"
#include "geometry/exact/stats.h"
#include "geometry/io/scene_io.h"
#include "geometry/tolerance.h"
#include "src/core/channel.h"
#include "src/core/fit_snap.h"
#include "src/core/guided_slide.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::testing;
using namespace ofs::builtin;

namespace {

struct Bolt {
  Scene scene;
  std::size_t bolt = 0;
  std::unique_ptr<ExactMover> mover;
  std::unique_ptr<ExactStatic> plate;
  explicit Bolt(const char* name) : scene(make_builtin_scene(name)) {
    bolt = scene.part_index("bolt");
    mover = std::make_unique<ExactMover>(scene.parts[bolt]);
    plate = std::make_unique<ExactStatic>(scene, std::vector<std::size_t>{scene.part_index("plate")});
  }
  // The translation that puts the bolt on the hole's axis, its tip dy below the plate's top.
  static glm::dvec3 on_axis(double dy) { return {kHoleX - kBoltStartX, -dy, kHoleZ - kBoltStartZ}; }
};

const double kReach = 6.7e-4;  // 5 px at the bolt's depth in the drag tests

}  // namespace

TEST(Channel, AxisOfAHolesWallNormalsIsTheHoleAxisExactly) {
  // Wall normals of a 48-gon hole around y, plus two chamfer facets that lean inward.
  std::vector<glm::dvec3> normals;
  for (int k = 0; k < 6; ++k) {
    const double a = (k + 0.5) * 2.0 * M_PI / 48.0;
    normals.push_back({-std::cos(a), 0.0, -std::sin(a)});
  }
  normals.push_back(glm::normalize(glm::dvec3(-1, 1, 0)));
  normals.push_back(glm::normalize(glm::dvec3(0, 1, -1)));
  auto u = channel_axis(normals);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->x, 0.0);
  EXPECT_EQ(u->z, 0.0);
  EXPECT_EQ(std::abs(u->y), 1.0);
  EXPECT_FALSE(channel_axis({{1, 0, 0}}));
  EXPECT_FALSE(channel_axis({{1, 0, 0}, {1, 0, 0}}));
}

TEST(Channel, NearestPointOfALineToARay) {
  const Ray ray{{0, 0, 5}, {0, 0, -1}};
  auto n = nearest_on_line({1, 2, 0}, {0, 1, 0}, ray);
  ASSERT_TRUE(n);
  EXPECT_DOUBLE_EQ(n->s, -2.0);
  EXPECT_DOUBLE_EQ(n->distance, 1.0);
  EXPECT_DOUBLE_EQ(n->sin2, 1.0);
  EXPECT_FALSE(nearest_on_line({1, 2, 0}, {0, 0, 1}, ray));  // parallel
}

TEST(Channel, AShaftInItsHoleIsHeldSidewaysAPartOnTheFloorIsNot) {
  Bolt tight("bolt-plate"), loose("bolt-plate-loose");
  const glm::dvec3 down(0, -1, 0);
  EXPECT_TRUE(laterally_confined(*tight.mover, *tight.plate, Bolt::on_axis(0.006), down, kReach));
  EXPECT_TRUE(laterally_confined(*loose.mover, *loose.plate, Bolt::on_axis(0.006), down, kReach));
  // Resting beside the hole on the plate's top: free sideways.
  EXPECT_FALSE(laterally_confined(*tight.mover, *tight.plate, glm::dvec3(0.0), down, kReach));
}

// The contacts met order the sideways tries: the same answers, and a bolt resting on the
// plate's top (its contact pointing up) tested along a horizontal line (-z) is found free by the
// first try (up), where the fixed order needs two (down into the plate first, then up).
TEST(Channel, ContactsMetOrderTheSidewaysTriesNotTheAnswer) {
  Bolt tight("bolt-plate");
  const glm::dvec3 down(0, -1, 0), along(0, 0, -1), up(0, 1, 0);
  EXPECT_TRUE(laterally_confined(*tight.mover, *tight.plate, Bolt::on_axis(0.006), down, kReach, {{1, 0, 0}}));
  const glm::dvec3 on_top(0.0);
  ExactStats a = exact_stats();
  EXPECT_FALSE(laterally_confined(*tight.mover, *tight.plate, on_top, along, kReach));
  const std::uint64_t fixed = (exact_stats() - a).toi;
  Bolt fresh("bolt-plate");  // (no memo of the first's queries)
  a = exact_stats();
  EXPECT_FALSE(laterally_confined(*fresh.mover, *fresh.plate, on_top, along, kReach, {up}));
  const std::uint64_t ordered = (exact_stats() - a).toi;
  EXPECT_EQ(ordered, 1u);
  EXPECT_EQ(fixed, 2u);
}

TEST(FitSnap, CentresAShaftStuckAtTheMouthOfAZeroClearanceHole) {
  Bolt b("bolt-plate");
  FitSnap fit(b.scene, b.bolt, *b.plate);
  // Off the axis by 2.2e-5 and 2.8e-5 m with the tip in the chamfer: Separate, and it cannot go in.
  const glm::dvec3 stuck = Bolt::on_axis(0.00196) + glm::dvec3(2.17e-5, 0.0, 2.83e-5);
  ASSERT_EQ(classify(*b.mover, stuck, *b.plate), Relation::Separate);
  ASSERT_TRUE(time_of_impact(*b.mover, stuck, {0, -1, 0}, 0.0, 0.01, *b.plate, ImpactUntil::FirstPenetration).hit);
  auto f = fit.flush_pose(*b.mover, *b.plate, stuck, kReach);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->translation.x, kHoleX - kBoltStartX);  // exactly on the axis
  EXPECT_EQ(f->translation.z, kHoleZ - kBoltStartZ);
  EXPECT_LE(std::abs(f->translation.y - stuck.y), std::ldexp(1.0, -32));  // along the axis: onto the grid only
  EXPECT_EQ(f->axis, glm::dvec3(0, -1, 0) * (f->axis.y < 0 ? 1.0 : -1.0));
  // From there it goes all the way down, in contact.
  const Impact in =
      time_of_impact(*b.mover, f->translation, {0, -1, 0}, 0.0, 0.05, *b.plate, ImpactUntil::FirstPenetration);
  ASSERT_TRUE(in.hit);
  EXPECT_EQ(in.translation.y, -kShaftLength);
  EXPECT_EQ(classify(*b.mover, in.translation, *b.plate), Relation::Contact);
}

TEST(FitSnap, CentresALooseShaftWithEqualClearance) {
  Bolt b("bolt-plate-loose");
  FitSnap fit(b.scene, b.bolt, *b.plate);
  const glm::dvec3 stuck = Bolt::on_axis(0.00145) + glm::dvec3(4.0e-4, 0.0, -4.4e-4);
  auto f = fit.flush_pose(*b.mover, *b.plate, stuck, kReach);
  ASSERT_TRUE(f);
  const double off = std::hypot(f->translation.x - (kHoleX - kBoltStartX), f->translation.z - (kHoleZ - kBoltStartZ));
  EXPECT_LE(off, 1e-9);  // the middle of the clearance, on the dyadic grid
  EXPECT_NE(classify(*b.mover, f->translation, *b.plate), Relation::Penetrating);
}

TEST(FitSnap, NothingToCentreOnAFlatFloor) {
  Scene s = make_builtin_scene("blocks");
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != s.part_index("P")) others.push_back(i);
  const ExactStatic rest(s, others);
  FitSnap fit(s, s.part_index("P"), rest);
  // P resting on its block: flush with it, but no walls around an axis to centre between.
  for (const auto& c : fit.corrections(s.parts[s.part_index("P")].translation, 0.01)) EXPECT_LT(c.prism, 3);
}

// The ring centrings' wide scan is kept while the part's box stays inside it (FitSnap::
// wide_faces): along a drag's poses, one FitSnap answers as a fresh one does at each pose, on a
// separately tessellated pin over its bore (its ring found) and on the real ToyCar's glass in
// its body (a part inside a large one: the wide scan meets ~90k faces).
void expect_rings_as_fresh(const Scene& s, std::size_t part, const std::vector<glm::dvec3>& poses, double reach,
                           std::size_t* found) {
  const std::vector<std::size_t> others = s.other_parts(part);
  const ExactStatic rest(s, others);
  const FitSnap kept(s, part, rest);
  for (const glm::dvec3& t : poses) {
    const FitSnap fresh(s, part, rest);
    const auto a = kept.ring_centrings(t, reach), b = fresh.ring_centrings(t, reach);
    ASSERT_EQ(a.size(), b.size()) << "at " << t.x << "," << t.y << "," << t.z;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].d, b[k].d);
      EXPECT_EQ(a[k].axis, b[k].axis);
      EXPECT_EQ(a[k].support, b[k].support);
    }
    *found += a.size();
  }
}

TEST(FitSnap, TheKeptWideScanAnswersAsAFreshOne) {
  TurnedFitParams p;
  p.clearance = 0.02;
  p.hole_segments = 64;
  p.pin_segments = 57;
  p.turn_deg = 20.0;
  TurnedFitInfo info;
  const Scene fit = make_turned_fit(p, &info);
  std::vector<glm::dvec3> poses;
  // Down onto the mouth, off the axis by up to a tenth of the radius, then sideways.
  const glm::dvec3 over = info.seat_translation + (info.shaft_length + 0.002) * info.axis;
  const glm::dvec3 side = glm::normalize(glm::cross(info.axis, glm::dvec3(1, 0, 0)));
  for (int k = 0; k < 12; ++k) poses.push_back(over - 0.0004 * k * info.axis + 0.0005 * std::sin(k) * side);
  for (int k = 0; k < 8; ++k) poses.push_back(over + 0.002 * k * side);
  std::size_t found = 0;
  expect_rings_as_fresh(fit, fit.part_index("pin"), poses, 0.004, &found);
  EXPECT_GT(found, 0u) << "the pin's ring is centred on the bore's";

  const Scene car = load_scene(std::string(OFS_SHARED_DIR) + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
  const std::size_t glass = car.part_index("Glass");
  const Bounds b = car.part_bounds(glass);
  poses.clear();
  for (int k = 0; k < 10; ++k) poses.push_back(glm::dvec3(2e-4 * k, 1e-4 * (k % 3), -1.5e-4 * k) * (b.radius() / 0.01));
  std::size_t car_found = 0;
  expect_rings_as_fresh(car, glass, poses, 2e-4, &car_found);
}

// A slide that starts on a contact it knows (the snap's, met moving the same way) does not meet
// it again with a time of impact at s = 0: it ends where the slide that meets it does, at one
// time of impact less, and reports the contact among those it met.
TEST(GuidedSlide, AKnownStartingContactIsNotMetAgain) {
  Bolt b("bolt-plate");
  const glm::dvec3 from(0.0);  // the bolt resting on the plate's top, beside the hole
  ASSERT_EQ(classify(*b.mover, from, *b.plate), Relation::Contact);
  const glm::dvec3 goal = from + glm::dvec3(-0.003, -0.01, 0.0);  // into the top, toward the hole
  SlideCap cap{Ray{{0.0, 1.0, 0.0}, {0.0, -1.0, 0.0}}, glm::dvec3(0.0), HUGE_VAL};
  const ExactStats q0 = exact_stats();
  const SlideResult met = guided_slide(*b.mover, *b.plate, from, goal, cap);
  const ExactStats q1 = exact_stats();
  cap.known_contacts = {glm::dvec3(0.0, 1.0, 0.0)};
  const SlideResult known = guided_slide(*b.mover, *b.plate, from, goal, cap);
  const ExactStats q2 = exact_stats();
  EXPECT_EQ(met.translation, glm::dvec3(-0.003, 0.0, 0.0));  // along the top, as far as the goal allows
  EXPECT_EQ(known.translation, met.translation);
  // (Times of impact asked: evaluated, or answered by the memo of the same line's queries.)
  EXPECT_EQ((q2 - q1).toi + (q2 - q1).toi_memo + 1, (q1 - q0).toi + (q1 - q0).toi_memo);
  ASSERT_FALSE(met.normals.empty());
  EXPECT_EQ(met.normals.front(), glm::dvec3(0.0, 1.0, 0.0));
  ASSERT_FALSE(known.normals.empty());
  EXPECT_EQ(known.normals.front(), glm::dvec3(0.0, 1.0, 0.0));
  EXPECT_EQ(known.constraints, met.constraints);
}

TEST(DragFits, SeatedFromSixtyDegreesThroughAChannelAndLiftedBackAlongIt) {
  Scene s = make_builtin_scene("bolt-plate");
  const double t = 60.0 * M_PI / 180.0, dist = 0.16;
  const Camera cam =
      look_at({0.0, kPlateThickness + dist * std::cos(t), dist * std::sin(t)}, {0.0, kPlateThickness, 0.0}, 30.0);
  const Viewport vp{800, 600};
  const glm::dvec3 head_top{kBoltStartX, kBoltStartY + kShaftLength + kHeadHeight, kBoltStartZ};
  const glm::dvec2 press = pixel_of(cam, vp, head_top);
  const glm::dvec2 over = pixel_of(cam, vp, {kHoleX, head_top.y, kHoleZ});
  const glm::dvec2 seated = pixel_of(cam, vp, {kHoleX, head_top.y - kShaftLength, kHoleZ});
  const glm::dvec2 half = pixel_of(cam, vp, {kHoleX, head_top.y - 0.5 * kShaftLength, kHoleZ});
  DragRun r = drag(s, "bolt", cam, vp, {press, over, {over.x, seated.y}, {over.x, half.y}}, "ofs", 20);
  bool channel = false, seated_once = false;
  for (const DragStep& st : r.steps) {
    EXPECT_NE(st.relation, Relation::Penetrating);
    channel = channel || st.has(Move::Channel) || st.has(Move::FitChannel);
    seated_once = seated_once || st.translation.y == -kShaftLength;
  }
  EXPECT_TRUE(channel);
  EXPECT_TRUE(seated_once);
  // Back up to half depth: still on the axis, in contact, about halfway up.
  const glm::dvec3 fin = r.final_translation;
  EXPECT_EQ(fin.x, kHoleX - kBoltStartX);
  EXPECT_EQ(fin.z, kHoleZ - kBoltStartZ);
  EXPECT_NEAR(fin.y, -0.5 * kShaftLength, 0.15 * kShaftLength);
  EXPECT_EQ(r.steps.back().relation, Relation::Contact);
}

TEST(DragFits, APartHeldInAPocketBreaksAwayWhenTheCursorIsFarFromIt) {
  // The lounge's seat cushion pushed into its backrest: held while the cursor is near (the
  // contacts pin it); once the cursor is 40 px from its grab point it is no longer pinned, and
  // it is never popped into mid-air in front of the backrest (issue 13): it stays on the frame,
  // stopped at the backrest, or lands where it rests (across the armrests' tops, met along the
  // ray), and drawn back toward the viewer it slides where it rests. Resting: lowered by a
  // micrometre it would penetrate (the independent reference).
  Scene s = make_builtin_scene("lounge");
  const Camera cam = s.cameras.at(0);
  const Viewport vp{800, 600};
  const std::vector<glm::dvec2> path{pixel_of(cam, vp, {0.0, 0.43, 0.3}), pixel_of(cam, vp, {0.15, 0.43, -0.1}),
                                     pixel_of(cam, vp, {0.1, 0.43, 0.75})};
  DragRun r = drag(s, "seat-cushion", cam, vp, path, "ofs", 59);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_TRUE(r.steps.front().has(Move::Pinned));
  const std::size_t cushion = s.part_index("seat-cushion");
  const double on_frame = s.part_bounds(s.part_index("frame")).max.y;
  std::size_t first_out = r.steps.size();
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    EXPECT_NE(r.steps[i].relation, Relation::Penetrating) << "step " << i;
    if (first_out == r.steps.size() && !r.steps[i].has(Move::Pinned)) first_out = i;
    Scene at = s;
    at.parts[cushion].translation += r.steps[i].translation;
    const bool on_the_frame = at.part_bounds(cushion).min.y == on_frame;
    const std::vector<std::size_t> others = s.other_parts(cushion);
    EXPECT_TRUE(on_the_frame || reference_classify(s, cushion, at.parts[cushion].translation - glm::dvec3(0, 1e-6, 0),
                                                   others) == Relation::Penetrating)
        << "step " << i << " floats [" << moves_text(r.steps[i].moves) << "]";
  }
  ASSERT_LT(first_out, 60u) << "never broke away";
  EXPECT_TRUE(r.steps[first_out].has(Move::Stopped) || r.steps[first_out].has(Move::Landed))
      << moves_text(r.steps[first_out].moves);
}

// An escape (the directions tried when the contacts' cone blocks every remaining motion) is not
// tried when less than cap.min_escape remains to the goal: a ball pushed into the bumps of a
// terrain from its rest pose. Each slide then either ends where it ends without the rule, or
// stops nearer its goal than min_escape, with no more times of impact; and some slides are
// spared escapes.
TEST(GuidedSlide, NoEscapeWhenLessThanMinEscapeRemains) {
  const Scene s = make_terrain_scene(64, "ball", 4500);
  const std::size_t ball = s.part_index("mover");
  const ExactMover mover(s.parts[ball]);
  ExactStatic ground(s, {s.part_index("terrain")});
  ground.set_tolerance(default_tolerance(s));  // as the drag has it (float32 data)
  const double size = 2.0 * s.part_bounds(ball).radius();
  // Dropped onto the ground from where it was made.
  const Impact drop = time_of_impact(mover, s.parts[ball].translation, {0.0, -1.0, 0.0}, 0.0, 4.0 * size, ground,
                                     ImpactUntil::FirstPenetration);
  ASSERT_TRUE(drop.hit);
  const glm::dvec3 from = drop.translation;
  ASSERT_EQ(classify(mover, from, ground), Relation::Contact);
  const double m = 1e-2 * size;
  int spared = 0, slides = 0;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.0 * M_PI * i / 48.0;
    // Along the ground, a little into it (the ball's plane move over a bump), by less than m.
    const glm::dvec3 goal =
        from + glm::dvec3(0.02 * size * std::cos(a), -0.3 * m * (1 + i % 3), 0.02 * size * std::sin(a));
    SlideCap cap{Ray{from + glm::dvec3(0.0, 1.0, 0.0), {0.0, -1.0, 0.0}}, glm::dvec3(0.0), HUGE_VAL};
    cap.leave_contacts = true;
    const ExactStats q0 = exact_stats();
    const SlideResult all = guided_slide(mover, ground, from, goal, cap);
    const ExactStats q1 = exact_stats();
    cap.min_escape = m;
    const SlideResult near = guided_slide(mover, ground, from, goal, cap);
    const ExactStats q2 = exact_stats();
    ++slides;
    // Times of impact asked (evaluated, or answered by the memo of the same line's queries).
    const auto asked_all = (q1 - q0).toi + (q1 - q0).toi_memo, asked_near = (q2 - q1).toi + (q2 - q1).toi_memo;
    EXPECT_LE(asked_near, asked_all) << "slide " << i;
    if (near.translation != all.translation) {
      EXPECT_LT(glm::length(goal - near.translation), m) << "slide " << i;
      EXPECT_TRUE(near.converged) << "slide " << i;
    }
    spared += asked_near < asked_all;
  }
  std::printf("%d of %d slides spared escapes\n", spared, slides);
  EXPECT_GT(spared, 0);
}

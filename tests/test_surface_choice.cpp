// The paper's Figure 4 on hand-made buffers: smallest non-negative difference, the bias,
// the shift by the mouse delta, negative differences for the pop, and the visible variant.
#include <gtest/gtest.h>

#include "src/core/surface_choice.h"

using namespace ofs;

namespace {

ItemDepth buffers(int w, int h) {
  ItemDepth b;
  b.width = w, b.height = h;
  b.item.assign(std::size_t(w) * h, 0);
  b.depth.assign(std::size_t(w) * h, 0.0f);
  return b;
}
void set(ItemDepth& b, int x, int y, std::uint32_t item, float depth) {
  b.item[std::size_t(y) * b.width + x] = item;
  b.depth[std::size_t(y) * b.width + x] = depth;
}

}  // namespace

TEST(SurfaceChoice, SmallestNonNegativeDifferenceWins) {
  ItemDepth front = buffers(4, 1), back = buffers(4, 1);
  set(front, 0, 0, 11, 5.0f);  // face 10, 1.0 behind the back face
  set(front, 1, 0, 21, 4.5f);  // face 20, 0.5 behind: the foremost surface behind the part
  set(front, 2, 0, 31, 3.0f);  // face 30, in front of the back face: ignored
  for (int x = 0; x < 3; ++x) set(back, x, 0, 1, 4.0f);
  auto c = choose_surface(front, back, {});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].face, 20u);
  EXPECT_DOUBLE_EQ(c[0].diff, 0.5);
  EXPECT_EQ(c[1].face, 10u);
}

TEST(SurfaceChoice, TieKeepsTheCurrentSurface) {
  ItemDepth front = buffers(2, 1), back = buffers(2, 1);
  set(front, 0, 0, 11, 4.0f);
  set(front, 1, 0, 21, 4.0f);
  set(back, 0, 0, 1, 4.0f);
  set(back, 1, 0, 1, 4.0f);
  SurfaceChoiceOptions o;
  o.current_face = 20;
  EXPECT_EQ(choose_surface(front, back, o)[0].face, 20u);
  o.current_face = 10;
  EXPECT_EQ(choose_surface(front, back, o)[0].face, 10u);
}

TEST(SurfaceChoice, RasterisedContactNoiseCountsAsZero) {
  ItemDepth front = buffers(1, 1), back = buffers(1, 1);
  set(front, 0, 0, 6, 3.9999f);  // a resting contact a float ulp or so in front
  set(back, 0, 0, 1, 4.0f);
  EXPECT_TRUE(choose_surface(front, back, {}).empty());
  SurfaceChoiceOptions o;
  o.tie_tolerance = 1e-3;
  auto c = choose_surface(front, back, o);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].face, 5u);
  EXPECT_EQ(c[0].diff, 0.0);
}

TEST(SurfaceChoice, BackImageIsShiftedByTheMouseDelta) {
  ItemDepth front = buffers(4, 1), back = buffers(4, 1);
  set(front, 3, 0, 8, 6.0f);
  set(back, 1, 0, 1, 5.0f);
  EXPECT_TRUE(choose_surface(front, back, {}).empty());  // unshifted: nothing behind
  SurfaceChoiceOptions o;
  o.shift_x = 2;
  auto c = choose_surface(front, back, o);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].face, 7u);
  EXPECT_EQ(c[0].x, 3);
}

TEST(SurfaceChoice, NegativeDifferencesForThePopPickTheForemost) {
  ItemDepth front = buffers(3, 1), back = buffers(3, 1);
  set(front, 0, 0, 2, 2.0f);  // far in front of the back face: foremost
  set(front, 1, 0, 3, 3.5f);
  set(front, 2, 0, 4, 7.0f);
  for (int x = 0; x < 3; ++x) set(back, x, 0, 1, 4.0f);
  SurfaceChoiceOptions o;
  o.allow_negative = true;
  auto c = choose_surface(front, back, o);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].face, 1u);
  EXPECT_DOUBLE_EQ(c[0].diff, -2.0);
}

TEST(SurfaceChoice, EmptyWhenNothingIsBehindFreeSpace) {
  ItemDepth front = buffers(2, 2), back = buffers(2, 2);
  set(back, 0, 0, 1, 4.0f);
  EXPECT_TRUE(choose_surface(front, back, {}).empty());
  EXPECT_TRUE(choose_visible_surface(front, back, {}).empty());
}

TEST(SurfaceChoice, VisibleTakesTheForemostOverlappingSurface) {
  ItemDepth front = buffers(2, 1), back = buffers(2, 1);
  set(front, 0, 0, 5, 9.0f);
  set(front, 1, 0, 6, 1.0f);  // in front of the part: the visible technique still takes it
  set(back, 0, 0, 1, 4.0f);
  set(back, 1, 0, 1, 4.0f);
  auto c = choose_visible_surface(front, back, {});
  ASSERT_FALSE(c.empty());
  EXPECT_EQ(c[0].face, 5u);
}

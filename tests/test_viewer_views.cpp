// The viewer's view cameras (src/viewer/views.h) without a window: the depth range a drag holds
// (hold_depth_range), so that a drag frame can reuse the image of the parts that stay, and the
// fitted range it starts from (view_camera, as `ofs replay` fits it).
#include <gtest/gtest.h>

#include <optional>

#include "geometry/mesh_builders.h"
#include "geometry/scene.h"
#include "src/viewer/views.h"

using namespace ofs;
using namespace ofs::viewer;

namespace {

Scene two_boxes(double x) {
  Scene s;
  for (double at : {0.0, x}) {
    Part p;
    p.name = at == 0.0 ? "base" : "moved";
    p.mesh = make_box({at - 0.5, -0.5, -0.5}, {at + 0.5, 0.5, 0.5});
    s.parts.push_back(std::move(p));
  }
  s.finalize();
  return s;
}

View perspective() {
  View v;
  v.camera.eye = {0.0, 1.0, 6.0};
  v.camera.target = {0.0, 0.0, 0.0};
  v.camera.up = {0.0, 1.0, 0.0};
  v.camera.fov_deg = 45.0;
  v.rect = {0, 0, 320, 200};
  return v;
}

// A drag's first frame holds the fitted range widened; while the part moves within it the
// range stays exactly the same (the cached static image stays valid); when the part leaves it,
// the side it left grows to hold the new fit (the other side stays), and then stays again.
TEST(ViewerViews, ADragHoldsTheDepthRangeWhileThePartStaysInsideIt) {
  const View v = perspective();
  std::optional<DepthRange> held;
  const Camera fit0 = view_camera(v, two_boxes(1.5));
  ASSERT_GT(fit0.znear, 0.0);
  ASSERT_GT(fit0.zfar, fit0.znear);
  const Camera c0 = hold_depth_range(held, fit0);
  ASSERT_TRUE(held);
  EXPECT_DOUBLE_EQ(c0.znear, 0.5 * fit0.znear);
  EXPECT_DOUBLE_EQ(c0.zfar, 1.5 * fit0.zfar);
  EXPECT_EQ(c0.eye, fit0.eye);
  EXPECT_EQ(c0.target, fit0.target);
  EXPECT_EQ(c0.fov_deg, fit0.fov_deg);
  // Small moves change the fitted range (the scene's bounds change) but not the held one.
  for (double x : {1.6, 1.9, 1.2}) {
    const Camera fit = view_camera(v, two_boxes(x));
    EXPECT_NE(fit.zfar, fit0.zfar) << x;
    const Camera c = hold_depth_range(held, fit);
    EXPECT_EQ(c.znear, c0.znear) << x;
    EXPECT_EQ(c.zfar, c0.zfar) << x;
  }
  // Far to the side and behind: beyond the held far plane; the range grows to hold it.
  Scene far = two_boxes(1.5);
  far.parts[1].translation = {0.0, 0.0, -40.0};
  const Camera fit_far = view_camera(v, far);
  ASSERT_GT(fit_far.zfar, c0.zfar);
  const Camera c1 = hold_depth_range(held, fit_far);
  EXPECT_LE(c1.znear, fit_far.znear);
  EXPECT_GE(c1.zfar, fit_far.zfar);
  EXPECT_LE(c1.znear, c0.znear);
  // Back where it began: the grown range holds, unchanged.
  const Camera c2 = hold_depth_range(held, fit0);
  EXPECT_EQ(c2.znear, c1.znear);
  EXPECT_EQ(c2.zfar, c1.zfar);
  // Only the side left behind grows: a fit beyond the far plane keeps the near one.
  std::optional<DepthRange> h = DepthRange{1.0, 30.0};
  Camera f = fit0;
  f.znear = 2.0, f.zfar = 40.0;
  const Camera g = hold_depth_range(h, f);
  EXPECT_EQ(g.znear, 1.0);
  EXPECT_EQ(g.zfar, 60.0);
  f.znear = 0.8, f.zfar = 50.0;
  const Camera k = hold_depth_range(h, f);
  EXPECT_EQ(k.znear, 0.4);
  EXPECT_EQ(k.zfar, 60.0);
}

}  // namespace

// The viewer's view renderer (render/view_renderer.h) headless: feature and silhouette edges
// (geometry/mesh_edges.h) counted on known meshes; and in pixels: edges drawn over faces,
// hidden parts left out, the section plane's cut-away half gone and its cut face capped in the
// part's colour, X-ray showing an inner part through the one in front, the outline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>

#include "geometry/camera.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_edges.h"
#include "geometry/mesh_order.h"
#include "geometry/raycast.h"
#include "geometry/scene.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "render/view_renderer.h"
#include "tests/no_display.h"

using namespace ofs;

namespace {

using ofs::headless::kNoDisplay;

// A box [lo, hi] as 8 vertices and 12 outward CCW triangles.
Mesh box(glm::dvec3 lo, glm::dvec3 hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  auto v = [](int x, int y, int z) { return unsigned(x | (y << 1) | (z << 2)); };
  const unsigned quads[6][4] = {
      {v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)}, {v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)},
      {v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0)}, {v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1)},
      {v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)}, {v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0)},
  };
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// The same box with every triangle's corners its own vertices (as exporters split per normal).
Mesh split(const Mesh& m) {
  Mesh out;
  for (const glm::uvec3& t : m.triangles) {
    const unsigned b = unsigned(out.vertices.size());
    for (int k = 0; k < 3; ++k) out.vertices.push_back(m.vertices[t[k]]);
    out.triangles.push_back({b, b + 1, b + 2});
  }
  return out;
}

Part part(const std::string& name, Mesh m) {
  Part p;
  p.name = name;
  p.mesh = std::move(m);
  p.info.closed = true;
  return p;
}

// Part 0 "front": a thin slab in front (z in [0.4, 0.5]); part 1 "inner": a box behind it.
Scene two_boxes() {
  Scene s;
  s.parts.push_back(part("front", box({-0.5, -0.5, 0.4}, {0.5, 0.5, 0.5})));
  s.parts.push_back(part("inner", box({-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3})));
  s.finalize();
  return s;
}

Camera front_camera() {
  Camera c;
  c.eye = {0.6, 0.5, 3.0};
  c.target = {0.0, 0.0, 0.0};
  c.up = {0, 1, 0};
  c.fov_deg = 40;
  c.znear = 0.5;
  c.zfar = 10;
  return c;
}

const Viewport kVp{200, 160};
const glm::dvec3 kBackground(0.92, 0.92, 0.93);

glm::dvec3 rgb(const ImageRGBA& img, glm::dvec2 p) {
  const std::uint8_t* q = img.at(int(p.x), int(p.y));
  return glm::dvec3(q[0], q[1], q[2]) / 255.0;
}

glm::dvec2 pixel_of(const Camera& c, const glm::dvec3& w) { return glm::floor(glm::dvec2(c.project(kVp, w))); }

// How close a colour's hue is to `want` (cosine of the angle between the RGB vectors).
double hue_match(glm::dvec3 got, glm::dvec3 want) { return glm::dot(glm::normalize(got), glm::normalize(want)); }

struct Fixture {
  Scene scene = two_boxes();
  Renderer* renderer = nullptr;
  ViewRenderer* view = nullptr;
  Fixture() {
    GlContext::shared_headless();
    renderer = new Renderer(scene);
    view = new ViewRenderer(*renderer, scene, ViewRendererOptions{30.0, 0});
  }
  ~Fixture() {
    delete view;
    delete renderer;
  }
  ImageRGBA draw(const ViewStyle& style, const Camera& c = front_camera()) {
    view->draw(0, scene, c, kVp, style);
    return view->read(0);
  }
};

}  // namespace

TEST(MeshEdges, ABoxHasTwelveFeatureEdgesWeldedOrSplit) {
  const Mesh b = box({0, 0, 0}, {1, 2, 3});
  for (const Mesh& m : {b, split(b)}) {
    const MeshEdges e = mesh_edges(m.vertices, m.triangles, 30.0);
    EXPECT_EQ(e.feature.size(), 12u);  // the face diagonals are flat (0 degrees): not features
    EXPECT_EQ(e.boundary.size(), 0u);
    EXPECT_EQ(e.shared.size(), 18u);  // 12 box edges + 6 diagonals
  }
}

TEST(MeshEdges, AnOpenSquareHasFourBoundaryEdgesAndCreasesFollowTheAngle) {
  Mesh sq;
  sq.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  sq.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MeshEdges e = mesh_edges(sq.vertices, sq.triangles, 30.0);
  EXPECT_EQ(e.boundary.size(), 4u);
  EXPECT_EQ(e.feature.size(), 4u);
  // A fold of 20 degrees along y = 0 ... x axis: a crease at 10 degrees, not at 30.
  Mesh fold;
  const double a = 20.0 * M_PI / 180.0;
  fold.vertices = {
      {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, -std::cos(a), std::sin(a)}, {0, -std::cos(a), std::sin(a)}};
  fold.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {0, 5, 4}};
  EXPECT_EQ(mesh_edges(fold.vertices, fold.triangles, 30.0).feature.size(), 6u);  // the boundary only
  EXPECT_EQ(mesh_edges(fold.vertices, fold.triangles, 10.0).feature.size(), 7u);  // and the fold
}

TEST(MeshEdges, ABoxSeenFromACornerDirectionHasASilhouetteOfSixEdges) {
  const Mesh b = box({0, 0, 0}, {1, 1, 1});
  const MeshEdges e = mesh_edges(b.vertices, b.triangles, 30.0);
  EXPECT_EQ(silhouette_edges(e, b.vertices, b.triangles, {5, 6, 7}).size(), 6u);
  EXPECT_EQ(silhouette_edges(e, b.vertices, b.triangles, {0.5, 0.5, 5}).size(), 4u);  // face-on: its rim
}

// The drawing order (geometry/mesh_order.h): a permutation; on a shuffled grid of points each
// step of the order is short (a Z-order curve) where the file order jumps; equal points keep
// their order; non-finite points and triangles with an index out of range come last.
TEST(MeshOrder, TheSpatialOrderIsAPermutationWithShortSteps) {
  std::vector<glm::dvec3> pts;
  for (int x = 0; x < 32; ++x)
    for (int y = 0; y < 32; ++y)
      for (int z = 0; z < 32; ++z) pts.push_back({0.1 * x - 1.0, 0.1 * y + 5.0, -0.1 * z});
  std::mt19937 rng(7);
  std::shuffle(pts.begin(), pts.end(), rng);
  const std::vector<std::uint32_t> order = spatial_order(pts);
  ASSERT_EQ(order.size(), pts.size());
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k);
  auto mean_step = [&](auto at) {
    double sum = 0.0;
    for (std::size_t k = 1; k < pts.size(); ++k) sum += glm::length(at(k) - at(k - 1));
    return sum / double(pts.size() - 1);
  };
  const double file = mean_step([&](std::size_t k) { return pts[k]; });
  const double spatial = mean_step([&](std::size_t k) { return pts[order[k]]; });
  EXPECT_GT(file, 1.0);      // about a third of the grid's 3.1 side
  EXPECT_LT(spatial, 0.25);  // a Z-order curve's mean step on a 0.1 grid
  // The first eight points of the order are one 2x2x2 cell of the grid.
  glm::dvec3 lo(1e9), hi(-1e9);
  for (int k = 0; k < 8; ++k) lo = glm::min(lo, pts[order[k]]), hi = glm::max(hi, pts[order[k]]);
  EXPECT_LT(glm::length(hi - lo), 0.1 * std::sqrt(3.0) + 1e-9);
}

TEST(MeshOrder, EqualPointsKeepTheirOrderAndNonFiniteOnesComeLast) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<glm::dvec3> pts = {{1, 1, 1}, {nan, 0, 0}, {0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(spatial_order(pts), (std::vector<std::uint32_t>{2, 4, 0, 3, 5, 1}));
  EXPECT_TRUE(spatial_order({}).empty());
  EXPECT_EQ(spatial_order({{3, 3, 3}}), std::vector<std::uint32_t>{0});
  const std::vector<glm::dvec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {9, 9, 9}, {10, 9, 9}, {9, 10, 9}};
  const std::vector<glm::uvec3> t = {{3, 4, 5}, {0, 1, 7}, {0, 1, 2}};
  EXPECT_EQ(triangle_spatial_order(v, t), (std::vector<std::uint32_t>{2, 0, 1}));
}

// The shaded passes draw each part's triangles in spatial order, the highlighted face from the
// renderer's buffer in file order: on a sphere of shuffled triangles, the face under a pixel is
// the yellow one.
TEST(ViewRenderer, OnAShuffledMeshTheFaceUnderThePixelIsHighlighted) {
  Mesh sphere = make_lathe(
      [] {
        std::vector<glm::dvec2> prof;
        for (int k = 0; k <= 24; ++k) prof.push_back({0.45 * std::sin(M_PI * k / 24), -0.45 * std::cos(M_PI * k / 24)});
        return prof;
      }(),
      unit_circle(48));
  std::mt19937 rng(3);
  std::shuffle(sphere.triangles.begin(), sphere.triangles.end(), rng);
  Scene s;
  s.parts.push_back(part("ball", sphere));
  s.finalize();
  GlContext::shared_headless();
  Renderer r(s);
  ViewRenderer view(r, s, ViewRendererOptions{30.0, 0});
  const Camera c = front_camera();
  int checked = 0;
  for (const glm::dvec3& w : {glm::dvec3(0.1, 0.1, 0.42), glm::dvec3(-0.2, 0.25, 0.3), glm::dvec3(0.3, -0.1, 0.3)}) {
    const glm::dvec2 p = pixel_of(c, w);
    const auto hit = raycast_part(s, 0, c.ray(kVp, p + glm::dvec2(0.5)));
    ASSERT_TRUE(hit);
    ViewStyle style;
    style.colors.highlight_face = s.parts[0].first_face + hit->triangle;
    view.draw(0, s, c, kVp, style);
    const glm::dvec3 got = rgb(view.read(0), p);
    EXPECT_GT(hue_match(got, {1.0, 0.86, 0.1}), 0.99) << got.r << "," << got.g << "," << got.b;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

TEST(ViewRenderer, EdgesAreDrawnOverTheFacesTheyBound) {
  Fixture f;
  const Camera c = front_camera();
  // The front slab's top-front edge, at its middle: dark with edges, the part's shade without.
  const glm::dvec2 p = pixel_of(c, {0.0, 0.5, 0.5});
  ViewStyle with;
  with.edges = true;
  ViewStyle without;
  const glm::dvec3 on = rgb(f.draw(with), p), off = rgb(f.draw(without), p);
  EXPECT_LT(on.r + on.g + on.b, 0.6) << "edge pixel " << on.r << "," << on.g << "," << on.b;
  EXPECT_GT(off.r + off.g + off.b, 0.6);
  // Inside the slab's front face, away from every edge: the same either way.
  const glm::dvec2 q = pixel_of(c, {0.2, 0.1, 0.5});
  EXPECT_EQ(rgb(f.draw(with), q), rgb(f.draw(without), q));
  EXPECT_EQ(f.view->feature_edge_count(0), 12u);
}

TEST(ViewRenderer, HiddenPartsAreNotDrawn) {
  Fixture f;
  const Camera c = front_camera();
  const glm::dvec2 p = pixel_of(c, {0.2, 0.1, 0.5});  // on the slab, the inner box behind it
  ViewStyle style;
  EXPECT_GT(hue_match(rgb(f.draw(style), p), glm::dvec3(part_color(0))), 0.99);
  style.colors.hidden = {true, false};
  EXPECT_GT(hue_match(rgb(f.draw(style), p), glm::dvec3(part_color(1))), 0.99);  // the inner box shows
  style.colors.hidden = {true, true};
  EXPECT_LT(glm::length(rgb(f.draw(style), p) - kBackground), 0.02);
}

TEST(ViewRenderer, TheSectionCutsAwayOneHalfAndCapsTheCutInThePartsColour) {
  Fixture f;
  const Camera c = front_camera();
  ViewStyle style;
  style.colors.hidden = {true, false};  // the inner box alone
  // Cut away x > 0: at a pixel of the removed half's front face (x = 0.2 on z = 0.3) the ray
  // now enters the solid through the plane... no: it misses the kept half there, background.
  style.section = SectionPlane{{1, 0, 0}, 0.0};
  const ImageRGBA cut = f.draw(style);
  // A ray through the plane x = 0 inside the box (seen from +x, the eye is at x = 0.6): the cut face.
  const glm::dvec2 cap = pixel_of(c, {0.0, 0.1, 0.1});
  const glm::dvec3 got = rgb(cut, cap);
  EXPECT_GT(hue_match(got, glm::dvec3(part_color(1))), 0.98) << got.r << "," << got.g << "," << got.b;
  // The cap is not lit like a face: its shade is the part colour times 0.55 or 0.8 (hatched).
  const double k = glm::length(got) / glm::length(glm::dvec3(part_color(1)));
  EXPECT_TRUE(std::abs(k - 0.55) < 0.04 || std::abs(k - 0.8) < 0.04) << k;
  // The picked point through that pixel is behind the plane: a ray kept-span check agrees.
  const Ray r = c.ray(kVp, cap + glm::dvec2(0.5));
  const RaySpan span = ray_span_kept(r, SectionPlane{{1, 0, 0}, 0.0});
  const auto hit = raycast_part(f.scene, 1, r, glm::dvec3(0.0), span);
  ASSERT_TRUE(hit);
  EXPECT_LE(hit->point.x, 1e-12);
  // A pixel of the removed half with nothing of the kept half behind it: background.
  const glm::dvec2 gone = pixel_of(c, {0.29, 0.29, 0.3});
  const auto kept_hit = raycast_part(f.scene, 1, c.ray(kVp, gone + glm::dvec2(0.5)), glm::dvec3(0.0),
                                     ray_span_kept(c.ray(kVp, gone + glm::dvec2(0.5)), SectionPlane{{1, 0, 0}, 0.0}));
  ASSERT_FALSE(kept_hit);
  EXPECT_LT(glm::length(rgb(cut, gone) - kBackground), 0.02);
  // Without the section the same pixel is the lit face.
  ViewStyle whole;
  whole.colors.hidden = {true, false};
  EXPECT_GT(hue_match(rgb(f.draw(whole), gone), glm::dvec3(part_color(1))), 0.98);
}

TEST(ViewRenderer, XrayShowsTheInnerPartThroughThePartInFront) {
  Fixture f;
  const Camera c = front_camera();
  const glm::dvec2 p = pixel_of(c, {0.05, 0.05, 0.5});  // the slab in front of the inner box
  ViewStyle style;
  const glm::dvec3 normal = rgb(f.draw(style), p);
  EXPECT_GT(hue_match(normal, glm::dvec3(part_color(0))), 0.99);
  style.xray = 1;
  const glm::dvec3 xray = rgb(f.draw(style), p);
  // Mostly the inner box's colour now, the slab a translucent veil over it.
  EXPECT_GT(hue_match(xray, glm::dvec3(part_color(1))), hue_match(xray, glm::dvec3(part_color(0))))
      << xray.r << "," << xray.g << "," << xray.b;
  EXPECT_GT(hue_match(xray, glm::dvec3(part_color(1))), 0.97);
  // Beside the inner box (slab only, translucent over the background): pale, not the slab's full colour.
  const glm::dvec2 q = pixel_of(c, {-0.45, 0.45, 0.5});
  EXPECT_GT(glm::length(rgb(f.draw(style), q) - rgb(f.draw(ViewStyle{}), q)), 0.2);
}

TEST(ViewRenderer, TheOutlineFollowsTheSelectionsSilhouette) {
  Fixture f;
  const Camera c = front_camera();
  ViewStyle style;
  style.outline = {0};
  // The slab's top-left front corner region: its silhouette edge x = -0.5 on the front face.
  const glm::dvec2 p = pixel_of(c, {-0.5, 0.0, 0.5});
  const glm::dvec3 got = rgb(f.draw(style), p);
  EXPECT_GT(got.r, 0.9);
  EXPECT_LT(got.b, 0.3);
}

// The outline's quads are kept for the eye they were found from: the same view drawn again is
// the same image, another eye gets its own silhouette (the image a fresh renderer draws), and
// going back gives the first image again.
TEST(ViewRenderer, TheOutlineIsRebuiltOnlyWhenTheEyeMoves) {
  Fixture f;
  ViewStyle style;
  style.outline = {0, 1};
  const Camera a = front_camera();
  Camera b = a;
  b.eye = {-1.2, 0.9, 2.6};
  const ImageRGBA first = f.draw(style, a);
  EXPECT_EQ(f.draw(style, a).pixels, first.pixels);
  const ImageRGBA moved = f.draw(style, b);
  EXPECT_NE(moved.pixels, first.pixels);
  Fixture fresh;
  EXPECT_EQ(fresh.draw(style, b).pixels, moved.pixels);
  EXPECT_EQ(f.draw(style, a).pixels, first.pixels);
}

TEST(ViewRenderer, EveryOutlinedPartGetsItsSilhouette) {
  Fixture f;
  const Camera c = front_camera();
  f.scene.parts[1].translation = {0.9, 0.0, 0.0};  // the inner box moved out beside the slab
  // The box's front-right edge (x = 1.2, between its face to the eye and its face turned away).
  const glm::dvec2 p = pixel_of(c, {1.2, 0.0, 0.3});
  ViewStyle one;
  one.outline = {0};
  ViewStyle both = one;
  both.outline = {0, 1};  // a drag's part and its rider
  const glm::dvec3 a = rgb(f.draw(one), p), b = rgb(f.draw(both), p);
  EXPECT_FALSE(a.r > 0.9 && a.b < 0.3) << a.r << "," << a.g << "," << a.b;
  EXPECT_GT(b.r, 0.9);
  EXPECT_LT(b.b, 0.3);
  EXPECT_GT(rgb(f.draw(both), pixel_of(c, {-0.5, 0.0, 0.5})).r, 0.9);  // the slab's still there
}

TEST(ViewRenderer, TheHighlightedFaceIsYellow) {
  Fixture f;
  const Camera c = front_camera();
  const glm::dvec2 p = pixel_of(c, {0.2, 0.1, 0.5});  // the slab's +z face: triangles 8 and 9
  const auto hit = raycast_part(f.scene, 0, c.ray(kVp, p + glm::dvec2(0.5)));
  ASSERT_TRUE(hit);
  ViewStyle style;
  style.colors.highlight_face = f.scene.parts[0].first_face + hit->triangle;
  const glm::dvec3 got = rgb(f.draw(style), p);
  EXPECT_GT(hue_match(got, {1.0, 0.86, 0.1}), 0.99) << got.r << "," << got.g << "," << got.b;
  EXPECT_GT(hue_match(rgb(f.draw(ViewStyle{}), p), glm::dvec3(part_color(0))), 0.99);
}

// A drag frame (ViewStyle::moving with a static_key): the parts that stay come from the cached
// image, the moving part is drawn over it: the same pixels as drawing everything, at every
// pose of the moving part (edges, outline, tint and the highlighted face on).
TEST(ViewRenderer, ADragsCachedStaticImageDrawsTheSameAsEverything) {
  Fixture f;
  const Camera c = front_camera();
  const glm::dvec2 p = pixel_of(c, {0.2, 0.1, 0.5});
  const auto hit = raycast_part(f.scene, 0, c.ray(kVp, p + glm::dvec2(0.5)));
  ASSERT_TRUE(hit);
  ViewStyle all;
  all.edges = true;
  all.outline = {1};
  all.colors.highlight_part = 1;
  all.colors.highlight_face = f.scene.parts[0].first_face + hit->triangle;
  ViewStyle cached = all;
  cached.moving = {1};
  cached.static_key = 42;
  int differing_poses = 0;
  ImageRGBA first;
  for (const glm::dvec3& t :
       {glm::dvec3(0.0), glm::dvec3(0.8, 0.05, 0.0), glm::dvec3(-0.2, 0.0, 0.3), glm::dvec3(0.0, 0.4, 0.6)}) {
    f.scene.parts[1].translation = t;
    const ImageRGBA a = f.draw(all), b = f.draw(cached);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    std::size_t diff = 0;
    for (std::size_t k = 0; k < a.pixels.size(); ++k) diff += a.pixels[k] != b.pixels[k];
    EXPECT_EQ(diff, 0u) << "pose " << t.x << "," << t.y << "," << t.z;
    if (first.pixels.empty())
      first = a;
    else
      differing_poses += first.pixels != a.pixels;
  }
  EXPECT_EQ(differing_poses, 3) << "the moving part must show where it is";
  // The highlighted face is drawn in every frame, from the cache too.
  f.scene.parts[1].translation = glm::dvec3(0.0);
  EXPECT_GT(hue_match(rgb(f.draw(cached), p), {1.0, 0.86, 0.1}), 0.99);
}

// A drag's static image is drawn once per press while the camera stays (static_images_drawn),
// again for a new press or a changed camera; readying a slot for drag frames
// (prepare_drag_frames) draws one such frame, counts none, and leaves every later image as
// drawn without it.
TEST(ViewRenderer, TheStaticImageIsDrawnOncePerPressAndPreparingCountsNone) {
  Fixture f;
  const Camera c = front_camera();
  ViewStyle plain;
  plain.edges = true;
  const ImageRGBA before = f.draw(plain);
  ViewStyle drag = plain;
  drag.moving = {1};
  drag.outline = {1};
  drag.static_key = 7;
  f.scene.parts[1].translation = {0.1, 0.0, 0.0};
  const ImageRGBA drag_before = f.draw(drag);
  EXPECT_EQ(f.view->static_images_drawn(), 1u);
  for (double x : {0.2, 0.3, 0.4}) {
    f.scene.parts[1].translation = {x, 0.0, 0.0};
    f.draw(drag);
  }
  EXPECT_EQ(f.view->static_images_drawn(), 1u) << "the camera stayed: the image is reused";
  Camera other = c;
  other.zfar *= 1.25;  // as the viewer's fitted depth range would change
  f.draw(drag, other);
  EXPECT_EQ(f.view->static_images_drawn(), 2u);
  drag.static_key = 8;  // the next press
  f.draw(drag, other);
  EXPECT_EQ(f.view->static_images_drawn(), 3u);

  Fixture g;  // a fresh renderer, readied first
  g.view->prepare_drag_frames(0, g.scene, c, kVp, plain, 0);
  const ImageRGBA prepared = g.view->read(0);  // a drag frame: the largest part tinted, outlined
  EXPECT_NE(prepared.pixels, before.pixels);
  EXPECT_EQ(g.view->static_images_drawn(), 0u);
  EXPECT_EQ(g.draw(plain).pixels, before.pixels);
  g.view->prepare_drag_frames(0, g.scene, c, kVp, plain, 0);  // readied at this size: nothing drawn
  EXPECT_EQ(g.view->read(0).pixels, before.pixels);
  g.scene.parts[1].translation = {0.1, 0.0, 0.0};
  EXPECT_EQ(g.draw(drag).pixels, drag_before.pixels);
  EXPECT_EQ(g.view->static_images_drawn(), 1u);
}

// ViewStyle::defer_static (the viewer's drags): a press's first frame is drawn in one pass and
// draws no static image; prepare_static (an idle frame) draws it once (again: nothing), and the
// drag frames after it reuse it; every image is the one drawn without the cache.
TEST(ViewRenderer, ADeferredStaticImageIsDrawnByPrepareStaticAndTheImagesAreTheSame) {
  Fixture f;
  const Camera c = front_camera();
  ViewStyle all;
  all.edges = true;
  all.outline = {1};
  all.colors.highlight_part = 1;
  ViewStyle drag = all;
  drag.moving = {1};
  drag.static_key = 9;
  drag.defer_static = true;
  f.scene.parts[1].translation = {0.1, 0.0, 0.0};
  const ImageRGBA reference = f.draw(all);
  EXPECT_EQ(f.draw(drag).pixels, reference.pixels);
  EXPECT_EQ(f.view->static_images_drawn(), 0u) << "the press's frame: one pass, no static image";
  EXPECT_TRUE(f.view->prepare_static(0, f.scene, c, kVp, drag));
  EXPECT_EQ(f.view->static_images_drawn(), 1u);
  EXPECT_FALSE(f.view->prepare_static(0, f.scene, c, kVp, drag)) << "already current";
  for (double x : {0.2, 0.35}) {
    f.scene.parts[1].translation = {x, 0.0, 0.0};
    const ImageRGBA a = f.draw(all), b = f.draw(drag);
    EXPECT_EQ(a.pixels, b.pixels) << "pose " << x;
  }
  EXPECT_EQ(f.view->static_images_drawn(), 1u) << "the drag frames reuse it";
  Camera other = c;
  other.zfar *= 1.25;  // a new camera: deferred again, and prepared again
  f.draw(drag, other);
  EXPECT_EQ(f.view->static_images_drawn(), 1u);
  EXPECT_TRUE(f.view->prepare_static(0, f.scene, other, kVp, drag));
  EXPECT_EQ(f.view->static_images_drawn(), 2u);
  ViewStyle none = all;  // nothing moving: nothing to prepare
  EXPECT_FALSE(f.view->prepare_static(0, f.scene, c, kVp, none));
}

// The raster front end: item / linear-depth buffers of a unit cube against analytic values
// (ray-plane intersections), the rectangle passes, the colour pass, and `ofs render`.
// Every test renders with DISPLAY (and WAYLAND_DISPLAY) unset: the headless EGL context must
// not need a display server (see kNoDisplay and the NoDisplay test).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>  // header-only (libstb-dev); the test target has no stb include path

#include "geometry/builtin/scenes.h"
#include "geometry/camera.h"
#include "geometry/error.h"
#include "geometry/scene.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "tests/no_display.h"

using namespace ofs;

namespace {

using ofs::headless::kNoDisplay;

// A unit cube [0,1]^3 in its own frame: 8 vertices, 12 CCW triangles (outward normals).
// Faces in this order, two triangles each (q0,q1,q2), (q0,q2,q3) of the quad q listed CCW
// seen from outside: +x, -x, +y, -y, +z, -z. So triangles 8, 9 are +z and 10, 11 are -z.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  auto v = [](int x, int y, int z) { return unsigned(x | (y << 1) | (z << 2)); };
  const unsigned quads[6][4] = {
      {v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)},  // +x
      {v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)},  // -x
      {v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0)},  // +y
      {v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1)},  // -y
      {v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)},  // +z
      {v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0)},  // -z
  };
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Part 0: a small cube far to the left (so the test cube's face ids start at 12);
// part 1: the unit cube, loaded transform translate(2, 1, -3), pose translation (0.25, -0.5, 0.125).
Scene cube_scene() {
  Scene s;
  s.source = "test:cubes";
  Part a;
  a.name = "other";
  a.mesh = unit_cube();
  a.transform = glm::dmat4(0.2);
  a.transform[3] = glm::dvec4(-6.0, 1.0, -3.0, 1.0);
  Part c;
  c.name = "cube";
  c.mesh = unit_cube();
  c.transform = glm::dmat4(1.0);
  c.transform[3] = glm::dvec4(2.0, 1.0, -3.0, 1.0);
  c.translation = {0.25, -0.5, 0.125};
  s.parts = {a, c};
  s.finalize();
  return s;
}

const glm::dvec3 kCubeMin{2.25, 0.5, -2.875};  // world min corner of part 1 at its pose

Camera test_camera() {
  Camera cam;
  glm::dvec3 centre = kCubeMin + glm::dvec3(0.5);
  cam.eye = centre + glm::dvec3(0.3, 0.2, 4.0);
  cam.target = centre;
  cam.up = {0.0, 1.0, 0.0};
  cam.fov_deg = 40.0;
  cam.znear = 0.5;
  cam.zfar = 20.0;
  return cam;
}

const Viewport kVp{160, 120};

Renderer& shared_renderer(const Scene& s) {
  GlContext::shared_headless();
  static Renderer r(s);
  return r;
}

// The same scene with the classic (non-reversed) depth mapping, the 3.3 fallback path.
Renderer& classic_renderer(const Scene& s) {
  GlContext::shared_headless();
  static Renderer r(s, RendererOptions{false});
  return r;
}

// Barycentric inside test of p (on the triangle's plane) with a margin.
bool inside(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& p, double margin) {
  glm::dvec3 n = glm::cross(b - a, c - a);
  double area = glm::dot(n, n);
  double u = glm::dot(glm::cross(c - b, p - b), n) / area;
  double v = glm::dot(glm::cross(a - c, p - c), n) / area;
  double w = 1.0 - u - v;
  return u > margin && v > margin && w > margin;
}

struct Hit {
  std::uint32_t item;  // expected global face id + 1
  double depth;        // analytic linear eye depth
};

// Intersects the centre ray of pixel (x, y) with the plane {p : p[axis] = value} and returns
// which of the two triangles (part 1's tri0, tri0 + 1) of that cube face contains the hit.
Hit analytic(const Scene& s, const Camera& cam, int x, int y, int axis, double value, std::uint32_t tri0) {
  Ray r = cam.ray(kVp, {x + 0.5, y + 0.5});
  double t = (value - r.origin[axis]) / r.direction[axis];
  glm::dvec3 p = r.origin + t * r.direction;
  const Part& part = s.parts[1];
  for (std::uint32_t k = 0; k < 2; ++k) {
    glm::uvec3 tri = part.mesh.triangles[tri0 + k];
    if (inside(part.world_vertex(tri.x), part.world_vertex(tri.y), part.world_vertex(tri.z), p, 0.02))
      return {part.first_face + tri0 + k + 1, cam.eye_depth(p)};
  }
  ADD_FAILURE() << "pixel " << x << "," << y << " is not well inside either triangle " << tri0;
  return {0, 0.0};
}

// Pixel (top-left origin) whose centre is nearest to the projection of world point w.
glm::ivec2 pixel_of(const Camera& cam, const glm::dvec3& w) {
  glm::dvec3 s = cam.project(kVp, w);
  return {int(std::floor(s.x)), int(std::floor(s.y))};
}

}  // namespace

TEST(Render, NoDisplay) {
  ASSERT_TRUE(kNoDisplay);
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  GlContext& ctx = GlContext::shared_headless();  // renders with DISPLAY unset
  EXPECT_FALSE(ctx.renderer_name().empty());
  std::printf("headless GL: %s\n", ctx.description().c_str());
}

// The software rasterizer's threads: twice the cores on a 2-4 core machine unless the user
// chose (LP_NUM_THREADS), set before the first context (render/gl_context.h).
TEST(Render, SpareRasterThreadsOnlyWhereTheUserChoseNone) {
  GlContext::shared_headless();
  const int set = use_spare_raster_threads();  // (once per process: the context's call decided)
  const unsigned cores = std::thread::hardware_concurrency();
  const char* env = std::getenv("LP_NUM_THREADS");
  if (set > 0) {
    EXPECT_TRUE(cores >= 2 && cores <= 4);
    EXPECT_EQ(set, int(2 * cores));
    ASSERT_NE(env, nullptr);
    EXPECT_EQ(std::string(env), std::to_string(set));
  } else if (cores >= 2 && cores <= 4) {
    EXPECT_NE(env, nullptr) << "left unset only where the user had set it";
  }
}

class DepthMapping : public testing::TestWithParam<bool> {
 protected:
  // GetParam(): true = reversed-Z where available (the default), false = classic mapping.
  Renderer& renderer(const Scene& s) { return GetParam() ? shared_renderer(s) : classic_renderer(s); }
};

INSTANTIATE_TEST_SUITE_P(Render, DepthMapping, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& i) { return i.param ? "Default" : "Classic"; });

TEST_P(DepthMapping, FrontPassFaceIdsAndLinearDepth) {
  Scene s = cube_scene();
  ASSERT_EQ(s.parts[1].first_face, 12u);
  Camera cam = test_camera();
  Renderer& r = renderer(s);
  if (!GetParam()) {
    EXPECT_FALSE(r.reversed_z());
  }
  ItemDepth b = r.front(s, cam, kVp, {true, true});
  ASSERT_EQ(b.width, kVp.width);
  ASSERT_EQ(b.height, kVp.height);
  const double zf = kCubeMin.z + 1.0;  // the +z face, facing the camera
  // Points well inside each of the +z face's two triangles: (0.75, 0.25) below the diagonal
  // q0-q2 (triangle 8), (0.25, 0.75) above it (triangle 9), and the centre region.
  struct Probe {
    double u, v;
    std::uint32_t tri;
  };
  for (Probe pr : {Probe{0.75, 0.25, 8}, Probe{0.25, 0.75, 9}, Probe{0.6, 0.4, 8}, Probe{0.4, 0.6, 9}}) {
    glm::ivec2 px = pixel_of(cam, kCubeMin + glm::dvec3(pr.u, pr.v, 1.0));
    Hit h = analytic(s, cam, px.x, px.y, 2, zf, 8);
    EXPECT_EQ(h.item, 12u + pr.tri + 1u) << "probe " << pr.u << "," << pr.v;
    EXPECT_EQ(b.item_at(px.x, px.y), h.item) << "pixel " << px.x << "," << px.y;
    EXPECT_NEAR(b.depth_at(px.x, px.y), h.depth, 1e-5 * h.depth) << "pixel " << px.x << "," << px.y;
  }
  // From an oblique eye (right, above, in front) the +x, +y and +z faces are all visible.
  {
    Camera oblique = cam;
    oblique.eye = kCubeMin + glm::dvec3(0.5) + glm::dvec3(2.5, 2.0, 3.0);
    ItemDepth o = r.front(s, oblique, kVp, {true, true});
    struct Side {
      glm::dvec3 local;
      int axis;
      std::uint32_t tri0;
    };
    for (Side sd : {Side{{1.0, 0.3, 0.62}, 0, 0}, Side{{0.35, 1.0, 0.6}, 1, 4}, Side{{0.7, 0.35, 1.0}, 2, 8}}) {
      glm::dvec3 w = kCubeMin + sd.local;
      glm::ivec2 px = pixel_of(oblique, w);
      Hit h = analytic(s, oblique, px.x, px.y, sd.axis, w[sd.axis], sd.tri0);
      EXPECT_EQ(o.item_at(px.x, px.y), h.item) << "axis " << sd.axis << " pixel " << px.x << "," << px.y;
      EXPECT_NEAR(o.depth_at(px.x, px.y), h.depth, 1e-5 * h.depth) << "axis " << sd.axis;
    }
  }
  // Empty pixels: item 0, depth 0 (front pass).
  for (glm::ivec2 px : {glm::ivec2{0, 0}, glm::ivec2{kVp.width - 1, kVp.height - 1}, glm::ivec2{5, 60}}) {
    EXPECT_EQ(b.item_at(px.x, px.y), 0u);
    EXPECT_EQ(b.depth_at(px.x, px.y), 0.0f);
  }
  // Row 0 is the top: the cube's top edge projects above its bottom edge; the bottom-most
  // covered row is below the centre row, the top-most above.
  int top = -1, bottom = -1;
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      if (b.item_at(x, y)) {
        if (top < 0) top = y;
        bottom = y;
      }
  double top_expected = cam.project(kVp, kCubeMin + glm::dvec3(0.5, 1.0, 1.0)).y;
  double bottom_expected = cam.project(kVp, kCubeMin + glm::dvec3(0.5, 0.0, 1.0)).y;
  EXPECT_NEAR(top, top_expected, 2.0);
  EXPECT_NEAR(bottom, bottom_expected, 2.0);
}

TEST(Render, ExcludedPartsAreNotDrawn) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = shared_renderer(s);
  ItemDepth b = r.front(s, cam, kVp, {true, false});
  for (std::uint32_t id : b.item) EXPECT_TRUE(id == 0 || id <= 12u);  // only part 0 (off-screen here)
  glm::ivec2 px = pixel_of(cam, kCubeMin + glm::dvec3(0.5, 0.5, 1.0));
  EXPECT_EQ(b.item_at(px.x, px.y), 0u);
}

TEST_P(DepthMapping, BackPassKeepsFarthestBackFace) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = renderer(s);
  // Render at a different translation than the scene's: shifted by (0, 0, -0.5).
  glm::dvec3 t = s.parts[1].translation + glm::dvec3(0.0, 0.0, -0.5);
  ItemDepth b = r.back(s, 1, t, cam, kVp);
  const double zb = kCubeMin.z - 0.5;  // the -z face at that pose
  // Triangle 10 of -z is (q0,q1,q2) = (000, 010, 110): the region y > x; 11 is x > y.
  Scene moved = s;
  moved.parts[1].translation = t;
  struct Probe {
    double u, v;
    std::uint32_t tri;
  };
  for (Probe pr : {Probe{0.3, 0.7, 10}, Probe{0.7, 0.3, 11}, Probe{0.4, 0.6, 10}}) {
    glm::ivec2 px = pixel_of(cam, kCubeMin + glm::dvec3(pr.u, pr.v, -0.5));
    Hit h = analytic(moved, cam, px.x, px.y, 2, zb, 10);
    EXPECT_EQ(h.item, 12u + pr.tri + 1u) << "probe " << pr.u << "," << pr.v;
    EXPECT_EQ(b.item_at(px.x, px.y), h.item) << "pixel " << px.x << "," << px.y;
    EXPECT_NEAR(b.depth_at(px.x, px.y), h.depth, 1e-5 * h.depth) << "pixel " << px.x << "," << px.y;
  }
  // Empty pixels: item 0, depth znear (back pass).
  for (glm::ivec2 px : {glm::ivec2{0, 0}, glm::ivec2{kVp.width - 1, 0}, glm::ivec2{5, 60}}) {
    EXPECT_EQ(b.item_at(px.x, px.y), 0u);
    EXPECT_EQ(b.depth_at(px.x, px.y), float(cam.znear));
  }
}

// The drag's back pass reads only coverage: item 1 exactly where the face-id pass has a face,
// the same depths, for one part and for a group.
TEST(Render, CoverageBackPassHasTheFacePassDepthsAndCoverage) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = shared_renderer(s);
  const glm::dvec3 t = s.parts[1].translation + glm::dvec3(-0.1, 0.05, 0.0);
  const PixelRect rect = r.screen_rect(1, t, cam, kVp);
  const ItemDepth faces = r.back(s, 1, t, cam, kVp, rect);
  const ItemDepth cover = r.back(s, 1, t, cam, kVp, rect, BackItems::Coverage);
  ASSERT_EQ(cover.width, faces.width);
  ASSERT_EQ(cover.height, faces.height);
  std::size_t covered = 0;
  for (int y = 0; y < faces.height; ++y)
    for (int x = 0; x < faces.width; ++x) {
      EXPECT_EQ(cover.item_at(x, y), faces.item_at(x, y) ? 1u : 0u) << x << "," << y;
      EXPECT_EQ(cover.depth_at(x, y), faces.depth_at(x, y)) << x << "," << y;
      covered += faces.item_at(x, y) != 0;
    }
  EXPECT_GT(covered, 100u);
  const ItemDepth group_faces =
      r.back(s, {0, 1}, {s.parts[0].translation, t}, cam, kVp, PixelRect{0, 0, kVp.width, kVp.height});
  const ItemDepth group_cover = r.back(s, {0, 1}, {s.parts[0].translation, t}, cam, kVp,
                                       PixelRect{0, 0, kVp.width, kVp.height}, BackItems::Coverage);
  for (std::size_t i = 0; i < group_faces.item.size(); ++i) {
    ASSERT_EQ(group_cover.item[i], group_faces.item[i] ? 1u : 0u) << i;
    ASSERT_EQ(group_cover.depth[i], group_faces.depth[i]) << i;
  }
}

TEST(Render, RectanglePassesMatchFullPasses) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = shared_renderer(s);
  glm::dvec3 t = s.parts[1].translation + glm::dvec3(-0.1, 0.05, 0.0);
  ItemDepth full = r.back(s, 1, t, cam, kVp);
  PixelRect rect = r.screen_rect(1, t, cam, kVp);
  ASSERT_FALSE(rect.empty());
  EXPECT_LT(rect.width * rect.height, kVp.width * kVp.height / 2);
  ItemDepth part = r.back(s, 1, t, cam, kVp, rect);
  EXPECT_EQ(part.x0, rect.x0);
  EXPECT_EQ(part.y0, rect.y0);
  ASSERT_EQ(part.width, rect.width);
  ASSERT_EQ(part.height, rect.height);
  std::size_t covered = 0;
  for (int y = 0; y < kVp.height; ++y)
    for (int x = 0; x < kVp.width; ++x) {
      if (part.contains_vp(x, y)) {
        EXPECT_EQ(part.item_vp(x, y), full.item_at(x, y));
        EXPECT_EQ(part.depth_vp(x, y), full.depth_at(x, y));
        covered += part.item_vp(x, y) != 0;
      } else {
        EXPECT_EQ(full.item_at(x, y), 0u) << "screen_rect misses covered pixel " << x << "," << y;
      }
    }
  EXPECT_GT(covered, 100u);
  // The exposed mesh handle matches the part.
  Renderer::PartMesh pm = r.part_mesh(1);
  EXPECT_NE(pm.vao, 0u);
  EXPECT_EQ(pm.index_count, 36);
  EXPECT_EQ(pm.first_face, 12u);
  EXPECT_NEAR(pm.centre.x, 2.5, 1e-12);  // rest bounds [2,3]x[1,2]x[-3,-2]
  EXPECT_NEAR(pm.centre.z, -2.5, 1e-12);
  // A rectangle partly outside the viewport is clipped; one fully outside is empty.
  ItemDepth clipped = r.front(s, cam, kVp, {true, true}, PixelRect{-10, -10, 30, 20});
  EXPECT_EQ(clipped.x0, 0);
  EXPECT_EQ(clipped.width, 20);
  EXPECT_EQ(clipped.height, 10);
  ItemDepth none = r.front(s, cam, kVp, {true, true}, PixelRect{500, 500, 10, 10});
  EXPECT_EQ(none.width * none.height, 0);
  EXPECT_TRUE(none.item.empty());
}

TEST(Render, ColourPassIsLitAndDistinct) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = shared_renderer(s);
  ImageRGBA img = r.color(s, cam, kVp);
  ASSERT_EQ(img.width, kVp.width);
  const std::uint8_t* bg = img.at(0, 0);
  EXPECT_GT(bg[0], 200);  // light background
  glm::ivec2 px = pixel_of(cam, kCubeMin + glm::dvec3(0.5, 0.5, 1.0));
  const std::uint8_t* c = img.at(px.x, px.y);
  EXPECT_GT(int(c[0]) + c[1] + c[2], 120);  // lit, not black
  EXPECT_NE(int(c[0]) * 65536 + c[1] * 256 + c[2], int(bg[0]) * 65536 + bg[1] * 256 + bg[2]);
  // Highlighting the +z face's triangle changes that pixel's colour.
  ItemDepth b = r.front(s, cam, kVp, {true, true});
  ColorOptions opt;
  opt.highlight_face = b.item_at(px.x, px.y) - 1;
  ImageRGBA hi = r.color(s, cam, kVp, opt);
  const std::uint8_t* h = hi.at(px.x, px.y);
  EXPECT_NE(int(h[0]) * 65536 + h[1] * 256 + h[2], int(c[0]) * 65536 + c[1] * 256 + c[2]);
  // Hidden parts are not drawn.
  ColorOptions hide;
  hide.hidden = {false, true};
  ImageRGBA hid = r.color(s, cam, kVp, hide);
  EXPECT_EQ(std::vector<std::uint8_t>(hid.at(px.x, px.y), hid.at(px.x, px.y) + 3),
            std::vector<std::uint8_t>(bg, bg + 3));
}

TEST(Render, BadViewportAndPartAreErrors) {
  Scene s = cube_scene();
  Camera cam = test_camera();
  Renderer& r = shared_renderer(s);
  EXPECT_THROW(r.front(s, cam, Viewport{0, 10}, {true, true}), Error);
  EXPECT_THROW(r.back(s, 7, glm::dvec3(0.0), cam, kVp), Error);
  Scene fewer = s;
  fewer.parts.pop_back();
  fewer.finalize();
  EXPECT_THROW(r.color(fewer, cam, kVp), Error);
}

// ---- the CLI ----

namespace {

struct CliRun {
  int code;
  std::string err;
};

CliRun run_cli(const std::string& args) {
  // One file per test process: ctest runs the RenderCli tests in parallel processes.
  std::string errfile = testing::TempDir() + "ofs_render_stderr_" + std::to_string(::getpid()) + ".txt";
  std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY \"" OFS_CLI "\" " + args + " >/dev/null 2>\"" + errfile + "\"";
  int status = std::system(cmd.c_str());
  std::ifstream in(errfile);
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

// Decodes a PNG; returns the number of distinct RGB colours (0 if it does not decode).
int distinct_colours(const std::string& path, int* w, int* h) {
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), w, h, &n, 3);
  if (!data) return 0;
  std::set<int> colours;
  for (int i = 0; i < *w * *h; ++i) colours.insert(data[3 * i] << 16 | data[3 * i + 1] << 8 | data[3 * i + 2]);
  stbi_image_free(data);
  return int(colours.size());
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace

TEST(RenderCli, WritesColourAndBufferPngs) {
  std::string dir = testing::TempDir() + "ofs_render_cli";
  std::filesystem::create_directories(dir);
  std::string out = dir + "/blocks.png", prefix = dir + "/blocks";
  std::filesystem::remove(out);
  CliRun r = run_cli("render builtin:blocks --out \"" + out + "\" --buffers \"" + prefix + "\" --size 320x240");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string& f : {out, prefix + "-item.png", prefix + "-depth.png"}) {
    int w = 0, h = 0;
    int colours = distinct_colours(f, &w, &h);
    EXPECT_EQ(w, 320) << f;
    EXPECT_EQ(h, 240) << f;
    EXPECT_GE(colours, 3) << f << " looks blank";
  }
}

TEST(RenderCli, BadCameraAndSizeExitTwoWithOneLine) {
  std::string out = testing::TempDir() + "ofs_render_bad.png";
  CliRun a = run_cli("render builtin:blocks --out \"" + out + "\" --camera \"eye=0,0 target=0,0,0 up=0,1,0 fov=40\"");
  EXPECT_EQ(a.code, 2);
  EXPECT_EQ(count_lines(a.err), 1) << a.err;
  EXPECT_NE(a.err.find("--camera"), std::string::npos) << a.err;
  CliRun b = run_cli("render builtin:blocks --out \"" + out + "\" --size 800by600");
  EXPECT_EQ(b.code, 2);
  EXPECT_EQ(count_lines(b.err), 1) << b.err;
  EXPECT_NE(b.err.find("--size"), std::string::npos) << b.err;
  CliRun c = run_cli("render builtin:blocks --out \"" + out + "\" --camera \"eye=1,1,1 target=1,1,1 up=0,1,0 fov=40\"");
  EXPECT_EQ(c.code, 2);
  EXPECT_EQ(count_lines(c.err), 1) << c.err;
  EXPECT_NE(c.err.find("camera"), std::string::npos) << c.err;
  CliRun d = run_cli("render builtin:blocks");
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("--out"), std::string::npos) << d.err;
}

TEST(RenderCli, DemoWritesOnePngPerBuiltinScene) {
  std::string dir = testing::TempDir() + "ofs_demo_out";
  std::filesystem::remove_all(dir);
  CliRun r = run_cli("demo --out \"" + dir + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const std::string& name : builtin_scene_names()) {
    int w = 0, h = 0;
    std::string f = dir + "/" + name + ".png";
    EXPECT_GE(distinct_colours(f, &w, &h), 3) << f << " missing or blank";
    EXPECT_EQ(w, 800) << f;
    EXPECT_EQ(h, 600) << f;
  }
}

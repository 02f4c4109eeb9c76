// ofs-viewer's CAD view aids (issue 17), driven for real under xvfb-run with xdotool
// (tests/test_viewer_harness.h): the part tree lists every part of a glTF and of a STEP file;
// hiding the block lets a click select the pin behind it while the block still collides
// (checked step by step with `ofs replay --hide` against the brute-force reference); isolate and
// show all; the section plane's cut face of the bolt in a screenshot and the bolt still seated;
// X-ray showing the inner pin over the block; the measure tool's exact distances.
#include "tests/test_viewer_harness.h"

#include <cmath>

#include "geometry/builtin/params.h"
#include "geometry/raycast.h"
#include "geometry/tolerance.h"
#include "render/renderer.h"
#include "src/core/scenarios.h"
#include "tests/reference/reference.h"

namespace {

using namespace ofs_viewer_test;

const ofs::Viewport kVp{960, 640};

// The parts a pixel's ray meets, nearest first (index, distance).
std::vector<std::pair<std::size_t, double>> hits(const ofs::Scene& scene, const ofs::Camera& cam, glm::dvec2 p) {
  const ofs::Ray ray = cam.ray(kVp, p + glm::dvec2(0.5));
  std::vector<std::pair<std::size_t, double>> out;
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (auto h = ofs::raycast_part(scene, i, ray)) out.emplace_back(i, h->distance);
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.second < b.second; });
  return out;
}

struct Png {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  explicit Png(const fs::path& p) {
    int n = 0;
    unsigned char* d = stbi_load(p.string().c_str(), &w, &h, &n, 4);
    if (d) px.assign(d, d + std::size_t(w) * h * 4), stbi_image_free(d);
  }
  glm::dvec3 at(glm::dvec2 p) const {
    const std::size_t i = (std::size_t(p.y) * w + std::size_t(p.x)) * 4;
    return glm::dvec3(px[i], px[i + 1], px[i + 2]) / 255.0;
  }
};

double hue_match(glm::dvec3 got, glm::dvec3 want) { return glm::dot(glm::normalize(got), glm::normalize(want)); }

std::string line_with(const std::string& text, const std::string& words) {
  const auto at = text.find(words);
  if (at == std::string::npos) return "";
  const auto start = text.rfind('\n', at);
  return text.substr(start == std::string::npos ? 0 : start + 1,
                     text.find('\n', at) - (start == std::string::npos ? 0 : start + 1));
}

// The tree rows the viewer printed (OFS_VIEWER_TREE=1): name -> the row's text, the last print.
std::map<std::string, std::string> tree_rows(const std::string& out) {
  std::map<std::string, std::string> rows;
  const auto last = out.rfind("ofs-viewer: tree end");
  const std::string upto = out.substr(0, last);
  const auto begin = upto.rfind("ofs-viewer: tree end");  // the print before the last, if any
  std::istringstream in(upto.substr(begin == std::string::npos ? 0 : begin));
  std::string line;
  const std::regex re(
      "^ofs-viewer: tree \"(.*)\" depth (\\d+) triangles (\\d+) state \"([^\"]*)\" visible (\\d) at (\\d+),(\\d+) eye "
      "(\\d+),(\\d+)$");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, re)) rows[m[1]] = line;
  }
  return rows;
}

void expect_tree_lists(const std::string& file, const std::string& name) {
  TempDir dir(name);
  const ofs::Scene scene = ofs::load_scene(file);
  setenv("OFS_VIEWER_TREE", "1", 1);  // the viewer prints the tree's rows
  const Session s = run_viewer(dir.path, "'" + file + "' --size 960x640",
                               "xdotool key p; wait_for 'ofs-viewer: tree end'; sleep 0.5\nxdotool key ctrl+q\n");
  ASSERT_EQ(s.status, 0) << s.err;
  const auto rows = tree_rows(s.out);
  EXPECT_EQ(rows.size(), scene.parts.size()) << s.out;
  for (const ofs::Part& p : scene.parts) {
    const auto it = rows.find(p.name);
    ASSERT_NE(it, rows.end()) << "no row for '" << p.name << "'\n" << s.out;
    EXPECT_NE(it->second.find(" depth " + std::to_string(p.groups.size()) + " triangles " +
                              std::to_string(p.triangle_count())),
              std::string::npos)
        << it->second;
  }
  // Each group above a part has its row.
  for (const ofs::Part& p : scene.parts)
    for (const std::string& g : p.groups)
      EXPECT_NE(s.out.find("ofs-viewer: tree group \"" + g + "\""), std::string::npos) << g;
}

}  // namespace

TEST(ViewerAids, TheTreeListsEveryPartOfAGltfAndOfAStepFile) {
  REQUIRE_X_TOOLS();
  const std::string truck = std::string(OFS_SHARED_DIR) + "/data/gltf/CesiumMilkTruck/glTF/CesiumMilkTruck.gltf";
  ASSERT_TRUE(fs::exists(truck)) << truck;
  expect_tree_lists(truck, "tree_gltf");
  const ofs::Scene truck_scene = ofs::load_scene(truck);
  EXPECT_TRUE(std::any_of(truck_scene.parts.begin(), truck_scene.parts.end(), [](const ofs::Part& p) {
    return !p.groups.empty();
  })) << "the truck's wheels sit under a node: the tree must nest";
  const std::string step = "/usr/share/opencascade/data/step/linkrods.step";
  if (!fs::exists(step)) GTEST_SKIP() << step << " missing (occt-misc)";
  expect_tree_lists(step, "tree_step");
}

// turned-assembly as glTF (15 float32 parts in general orientations): pin-1 seated in its
// hole in block-1, seen from the side so that the block's wall hides the pin.
struct PinScene {
  TempDir dir;
  fs::path orig, doc;
  ofs::Scene scene;
  ofs::Camera cam;
  glm::dvec2 through{0.0};  // a pixel whose 3x3 neighbourhood has the block in front of the pin
  explicit PinScene(const std::string& name) : dir(name) {
    orig = dir.path / "orig.gltf";
    doc = dir.path / "pins.gltf";
    scene = export_builtin("turned-assembly", orig, doc);
    if (scene.parts.empty()) return;
    const std::size_t pi = scene.part_index("pin-1");
    const ofs::Bounds pin = scene.part_bounds(pi);
    cam.target = pin.center();
    cam.eye = cam.target + glm::dvec3(-0.06, 0.03, 0.14);
    cam.up = {0, 1, 0};
    cam.fov_deg = 40;
    const std::size_t bi = scene.part_index("block-1");
    auto block_then_pin = [&](glm::dvec2 q) {  // the block first, the pin behind it (those two only)
      const ofs::Ray ray = cam.ray(kVp, q + glm::dvec2(0.5));
      const auto hb = ofs::raycast_part(scene, bi, ray), hp = ofs::raycast_part(scene, pi, ray);
      return hb && hp && hb->distance < hp->distance;
    };
    auto block_first = [&](glm::dvec2 q) {  // and no other part in front
      const auto h = hits(scene, cam, q);
      return !h.empty() && h[0].first == bi;
    };
    const glm::dvec2 c = glm::floor(glm::dvec2(cam.project(kVp, pin.center())));
    for (int r = 0; r < 40 && through == glm::dvec2(0.0); ++r)
      for (int dy = -r; dy <= r && through == glm::dvec2(0.0); ++dy)
        for (int dx = -r; dx <= r && through == glm::dvec2(0.0); ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
          const glm::dvec2 q = c + glm::dvec2(dx, dy);
          if (!block_then_pin(q)) continue;
          bool all = true;
          for (int k = 0; k < 9 && all; ++k) all = block_then_pin(q + glm::dvec2(k % 3 - 1, k / 3 - 1));
          if (all && block_first(q)) through = q;
        }
  }
  std::string args(const std::string& extra = "") const {
    return "'" + doc.string() + "' --size 960x640 --camera '" + camera_text(cam) + "'" + extra;
  }
};

TEST(ViewerAids, HidingTheBlockLetsAClickSelectThePinBehindItAndTheBlockStillCollides) {
  REQUIRE_X_TOOLS();
  PinScene f("hide");
  ASSERT_FALSE(f.scene.parts.empty());
  ASSERT_NE(f.through, glm::dvec2(0.0)) << "no pixel with the block in front of the pin";
  const glm::dvec2 p = f.through;
  std::ostringstream body;
  body << "xdotool mousemove " << p.x << " " << p.y
       << "; sleep 0.3; xdotool click 1; wait_for \"ofs-viewer: selected 'block-1'\"\n"
       << "xdotool key h; wait_for \"ofs-viewer: hid 'block-1'\"\n"
       << "sleep 0.3; xdotool click 1; wait_for \"ofs-viewer: selected 'pin-1'\"\n"
       << "xdotool mousedown 1; sleep 0.3\n";
  for (int i = 1; i <= 20; ++i) body << "xdotool mousemove " << p.x - 2 * i << " " << p.y + 4 * i << "; sleep 0.04\n";
  body << "xdotool mouseup 1; sleep 0.5\n"
       << "xdotool key ctrl+q; sleep 0.5; xdotool key d\n";
  const Session s = run_viewer(f.dir.path, f.args(), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  EXPECT_EQ(s.err.find("session: timed out"), std::string::npos) << s.err;
  EXPECT_NE(s.out.find("1 of 15 parts hidden (hidden parts still collide)"), std::string::npos) << s.out;
  const auto m = parse_moved(s.out);
  ASSERT_TRUE(m) << "the pin did not move\n" << s.out;
  EXPECT_EQ(m->part, "pin-1");
  EXPECT_NE(line_with(s.out, "ofs-viewer: moved part").find("hide \"block-1\""), std::string::npos) << s.out;
  // Every step of the same drag, replayed with the block hidden: never into the block, by the
  // reference (no code shared with the core) at the scene's contact tolerance.
  const std::string cmd = replay_command(f.doc, "pin-1", *m, "--hide block-1");
  const auto [out, status] = capture(cmd + " 2>&1");
  ASSERT_EQ(status, 0) << out;
  const json j = json::parse(out);
  // The allowance: the tolerance, or the stored pair's depth + the tolerance where the replay
  // found the pin stored interfering (float32 fits as exported: no deeper than as stored).
  const double tol = ofs::default_tolerance(f.scene);
  double allowance = tol;
  bool skip_volume = false;
  for (const auto& sp : j["stored"])
    if (sp["part"] == "block-1") allowance = sp["depth"].get<double>() + tol, skip_volume = sp["volume"].get<bool>();
  const std::size_t pin = f.scene.part_index("pin-1"), block = f.scene.part_index("block-1");
  for (const auto& st : j["steps"]) {
    const glm::dvec3 t(st["translation"][0].get<double>(), st["translation"][1].get<double>(),
                       st["translation"][2].get<double>());
    EXPECT_NE(ofs::reference_classify(f.scene, pin, t, {block}, {allowance}, {skip_volume}), ofs::Relation::Penetrating)
        << st.dump();
    EXPECT_TRUE(st["surface"].is_null() || st["surface"]["part"] != "block-1") << st.dump();
  }
  EXPECT_LE(
      glm::length(glm::dvec3(j["final"]["translation"][0], j["final"]["translation"][1], j["final"]["translation"][2]) -
                  m->translation),
      1e-12)
      << line_with(s.out, "ofs-viewer: moved part") << "\n"
      << j["final"].dump() << "\n"
      << j["steps"][0].dump();
}

TEST(ViewerAids, IsolateThenShowAllRestoresEveryPart) {
  REQUIRE_X_TOOLS();
  PinScene f("isolate");
  ASSERT_NE(f.through, glm::dvec2(0.0));
  const glm::dvec2 p = f.through;
  // A pixel of the block only (its ray meets nothing else).
  const ofs::Bounds b = f.scene.part_bounds(f.scene.part_index("block-1"));
  glm::dvec2 block_px{-1.0};
  const glm::dvec2 c =
      glm::floor(glm::dvec2(f.cam.project(kVp, {b.center().x, b.min.y + 0.3 * (b.max.y - b.min.y), b.max.z})));
  for (int r = 0; r < 60 && block_px.x < 0; ++r)
    for (int dx = -r; dx <= r && block_px.x < 0; ++dx) {
      const auto h = hits(f.scene, f.cam, c + glm::dvec2(dx, r));
      if (!h.empty() && f.scene.parts[h[0].first].name == "block-1") block_px = c + glm::dvec2(dx, r);
    }
  ASSERT_GE(block_px.x, 0.0) << "no pixel of the block";
  std::ostringstream body;
  body << "xdotool mousemove " << p.x << " " << p.y
       << "; sleep 0.3; xdotool click 1; wait_for \"ofs-viewer: selected 'block-1'\"\n"
       << "xdotool key h; wait_for \"ofs-viewer: hid 'block-1'\"\n"
       << "sleep 0.3; xdotool click 1; wait_for \"ofs-viewer: selected 'pin-1'\"\n"
       << "xdotool key alt+h; wait_for 'ofs-viewer: 0 of 15 parts hidden'\n"
       << "xdotool key shift+h; wait_for \"ofs-viewer: isolated 'pin-1'\"\n"
       << "sleep 0.3; xdotool key F12; wait_count 'ofs-viewer: screenshot' 1\n"
       << "xdotool key alt+h; wait_count 'ofs-viewer: 0 of 15 parts hidden' 2\n"
       << "sleep 0.3; xdotool key F12; wait_count 'ofs-viewer: screenshot' 2\n"
       << "xdotool key ctrl+q\n";
  const Session s = run_viewer(f.dir.path, f.args(" --screenshot iso.png"), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  EXPECT_EQ(s.err.find("session: timed out"), std::string::npos) << s.err;
  EXPECT_NE(s.out.find("14 of 15 parts hidden"), std::string::npos) << s.out;
  const Png isolated(f.dir.path / "iso.png"), shown(f.dir.path / "iso-2.png");
  ASSERT_FALSE(isolated.px.empty());
  ASSERT_FALSE(shown.px.empty());
  keep_screenshot(f.dir.path / "iso.png");
  // Isolated: the block's pixel is the background; shown again: the block's colour.
  // (Isolated: behind the block there may be other parts, hidden too: the background.)
  EXPECT_LT(glm::length(isolated.at(block_px) - glm::dvec3(0.92, 0.92, 0.93)), 0.03);
  EXPECT_GT(hue_match(shown.at(block_px), glm::dvec3(ofs::part_color(f.scene.part_index("block-1")))), 0.98);
}

TEST(ViewerAids, XrayDrawsTheSelectedInnerPinOverTheBlockInFront) {
  REQUIRE_X_TOOLS();
  PinScene f("xray");
  ASSERT_NE(f.through, glm::dvec2(0.0));
  const glm::dvec2 p = f.through;
  // Select the pin from the tree (its row's pixel, as the viewer prints it), then X.
  std::ostringstream body;
  body << "xdotool key p; wait_for 'ofs-viewer: tree end'; sleep 0.5\n"
       << "X=$(grep -o 'tree \"pin-1\" .* at [0-9]*,[0-9]*' out.txt | tail -1 | sed 's/.* at //')\n"
       << "xdotool mousemove ${X%,*} ${X#*,}; sleep 0.3; xdotool click 1; wait_for \"ofs-viewer: selected 'pin-1'\"\n"
       << "xdotool key p; sleep 0.3; xdotool key l; wait_for 'ofs-viewer: edges off'; sleep 0.3\n"
       << "xdotool key F12; wait_count 'ofs-viewer: screenshot' 1\n"
       << "xdotool key x; wait_for 'ofs-viewer: X-ray on'; sleep 0.3\n"
       << "xdotool key F12; wait_count 'ofs-viewer: screenshot' 2\n"
       << "xdotool key ctrl+q\n";
  setenv("OFS_VIEWER_TREE", "1", 1);
  const Session s = run_viewer(f.dir.path, f.args(" --screenshot xray.png"), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  ASSERT_NE(s.out.find("ofs-viewer: selected 'pin-1'"), std::string::npos) << s.out << s.err;
  const Png before(f.dir.path / "xray.png"), after(f.dir.path / "xray-2.png");
  ASSERT_FALSE(after.px.empty());
  keep_screenshot(f.dir.path / "xray.png");
  keep_screenshot(f.dir.path / "xray-2.png");
  const glm::dvec3 block_c(ofs::part_color(f.scene.part_index("block-1"))),
      pin_c(ofs::part_color(f.scene.part_index("pin-1")));
  EXPECT_GT(hue_match(before.at(p), block_c), hue_match(before.at(p), pin_c));  // the block in front
  const glm::dvec3 x = after.at(p);
  EXPECT_GT(hue_match(x, pin_c), hue_match(x, block_c)) << x.r << "," << x.g << "," << x.b;  // the pin through it
}

TEST(ViewerAids, TheSectionShowsTheBoltsCutFaceAndTheBoltStillSeats) {
  REQUIRE_X_TOOLS();
  TempDir dir("section");
  const BoltScenario b = bolt_35deg(dir.path, kVp);
  ASSERT_EQ(b.px.size(), 3u);
  const fs::path& doc = b.doc;
  const ofs::Scene& orig = b.orig;
  const ofs::Camera& cam = b.cam;
  const std::vector<glm::dvec2>& px = b.px;
  std::ostringstream body;
  // C held, Z: the plane z = centre; one wheel notch up moves it to +1% of the scene's size.
  body << "xdotool mousemove 600 300; sleep 0.2\n"
       << "xdotool keydown c; sleep 0.3; xdotool key z; wait_for 'ofs-viewer: section Z at'\n"
       << "xdotool click 4; wait_count 'ofs-viewer: section Z at' 2; sleep 0.2; xdotool keyup c; sleep 0.3\n"
       << "xdotool key F12; wait_count 'ofs-viewer: screenshot' 1\n"
       << press_path_lines(px, 20) << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
       << "sleep 0.3; xdotool key F12; wait_count 'ofs-viewer: screenshot' 2\n"
       << "xdotool key ctrl+q; sleep 0.5; xdotool key d\n";
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --screenshot cut.png --camera '" + camera_text(cam) + "'",
      body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  // The plane's offset as the viewer said it the second time.
  const std::string moved_line = line_with(s.out.substr(s.out.find("section Z at") + 1), "section Z at");
  double offset = NAN;
  std::sscanf(moved_line.substr(moved_line.find("section Z at ") + 13).c_str(), "%lf", &offset);
  ASSERT_TRUE(std::isfinite(offset)) << s.out;
  EXPECT_GT(offset, 0.0);
  // The cut face of the bolt's shank, where the plane crosses its middle: the bolt's colour,
  // unlit and hatched (0.55 or 0.8 of it).
  const Png cut(dir.path / "cut.png");
  ASSERT_FALSE(cut.px.empty());
  keep_screenshot(dir.path / "cut.png");
  keep_screenshot(dir.path / "cut-2.png");
  const std::size_t bolt = orig.part_index("bolt");
  const glm::dvec3 bolt_c(ofs::part_color(bolt));
  int capped = 0;
  for (double y : {0.45, 0.5, 0.55}) {
    const glm::dvec2 q = glm::floor(glm::dvec2(cam.project(
        kVp, {ofs::builtin::kBoltStartX, ofs::builtin::kBoltStartY + y * ofs::builtin::kShaftLength, offset})));
    const glm::dvec3 c = cut.at(q);
    const double k = glm::length(c) / glm::length(bolt_c);
    if (hue_match(c, bolt_c) > 0.98 && (std::abs(k - 0.55) < 0.06 || std::abs(k - 0.8) < 0.06)) ++capped;
  }
  EXPECT_GE(capped, 2) << "the bolt's cut face is not where the plane crosses it";
  // The bolt still seats with the section on: head on the plate, on the hole's axis within the
  // clearance, in contact, and not interpenetrating by the reference.
  const auto m = parse_moved(s.out);
  ASSERT_TRUE(m) << s.out;
  EXPECT_NE(line_with(s.out, "ofs-viewer: moved part").find(" section \""), std::string::npos);
  EXPECT_EQ(m->relation, "contact") << s.out;
  EXPECT_NEAR(m->translation.y, -ofs::builtin::kShaftLength, 1e-12);
  EXPECT_LE(std::hypot(ofs::builtin::kBoltStartX + m->translation.x - ofs::builtin::kHoleX,
                       ofs::builtin::kBoltStartZ + m->translation.z - ofs::builtin::kHoleZ),
            ofs::builtin::kLooseHoleRadius - ofs::builtin::kBoltRadius + 1e-9);
  EXPECT_NE(ofs::reference_classify(orig, bolt, m->translation, {orig.part_index("plate")}),
            ofs::Relation::Penetrating);
}

TEST(ViewerAids, MeasureReadsTheExactDistanceBetweenTwoBoxCornersAndBetweenParts) {
  REQUIRE_X_TOOLS();
  TempDir dir("measure");
  const fs::path doc = dir.path / "blocks.gltf", first = dir.path / "orig.gltf";
  const ofs::Scene orig = export_builtin("blocks", first, doc);
  ASSERT_FALSE(orig.parts.empty());
  const ofs::Camera cam = ofs::parse_camera("eye=0.4,3,3 target=0.4,1,0 up=0,1,0 fov=45");
  // Two corners of P's top face (y = 1.2), clicked 3 px inside the face: snapped to the corners.
  const glm::dvec3 a{0.2, 1.2, 0.2}, b{0.6, 1.2, -0.2};
  auto inside = [&](const glm::dvec3& corner) {
    const glm::dvec2 c = glm::dvec2(cam.project(kVp, corner));
    const glm::dvec2 centre = glm::dvec2(cam.project(kVp, {0.4, 1.2, 0.0}));
    return glm::floor(c + 3.0 * glm::normalize(centre - c));
  };
  const glm::dvec2 pa = inside(a), pb = inside(b);
  const glm::dvec2 background = glm::floor(glm::dvec2(cam.project(kVp, {-0.7, 0.8, 0.3})));
  std::ostringstream body;
  body << "xdotool key d; wait_for 'ofs-viewer: measure: click two points'\n"
       << "xdotool mousemove " << pa.x << " " << pa.y
       << "; sleep 0.3; xdotool click 1; wait_for 'ofs-viewer: measure: point 1'\n"
       << "xdotool mousemove " << pb.x << " " << pb.y
       << "; sleep 0.3; xdotool click 1; wait_for 'ofs-viewer: measure: point 2'\n"
       << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n"
       << "xdotool mousemove " << pa.x << " " << pa.y << "; sleep 0.3\n"
       << "xdotool keydown ctrl; xdotool click 1; sleep 0.3\n"
       << "xdotool mousemove " << background.x << " " << background.y
       << "; sleep 0.3; xdotool click 1; xdotool keyup ctrl\n"
       << "wait_for 'ofs-viewer: measure: distance'\n"
       << "xdotool key ctrl+q\n";
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --screenshot measure.png --camera '" + camera_text(cam) + "'",
      body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  keep_screenshot(dir.path / "measure.png");
  const std::string l1 = line_with(s.out, "measure: point 1"), l2 = line_with(s.out, "measure: point 2");
  EXPECT_NE(l1.find("(vertex)"), std::string::npos) << l1;
  EXPECT_NE(l2.find("(vertex)"), std::string::npos) << l2;
  double d = NAN;
  std::sscanf(l2.substr(l2.find("distance ") + 9).c_str(), "%lf", &d);
  EXPECT_NEAR(d, std::sqrt(0.32), 1e-8) << l2;  // the box's vertices are exact (grid) in float32
  // Ctrl+click P then the background: the exact minimum distance between them, 0 (P rests on it).
  const std::string lp = line_with(s.out, "measure: distance 'P' to 'background'");
  EXPECT_NE(lp.find("' 0 (contact) (exact)"), std::string::npos) << s.out;
}

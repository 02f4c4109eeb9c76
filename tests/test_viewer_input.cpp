// ofs-viewer's drag extras, driven for real under xvfb-run (tests/test_viewer_harness.h):
// Depth-Pop (the wheel during a drag steps the part to the next contact pose along the mouse
// ray), Shift-lift (onto the free-space plane through the grab point), the axis technique's
// handles (an arrow moves along one axis only, a square in one plane only, exactly), and files
// dropped on the window through a real XDND drop (tests/tools/xdnd_drop.c, compiled here with
// the system C compiler and Xlib). Poses are checked against the exact library (classify) and
// `ofs replay`, and in the saved files; and the viewer's own timings (--timings).
// Skipped (with a message) where xvfb-run, xdotool or (for the drop) cc / Xlib is missing.
#include "tests/test_viewer_harness.h"

#include <cmath>

#include "geometry/exact/exact.h"
#include "geometry/raycast.h"
#include "src/core/scenarios.h"
#include "tests/ramp_scene.h"
#include "tests/reference/reference.h"

namespace {

using namespace ofs_viewer_test;

const char* kCamera = "eye=1.2,1.75,2.45 target=0,0.375,0.38 up=0,1,0 fov=45";
const ofs::Viewport kVp{960, 640};

// A pixel of part `name` near the projection of world point `near` whose ray meets that part
// first (searched outwards from there), so a press there grabs it.
glm::dvec2 pixel_on_part(const ofs::Scene& scene, const std::string& name, const ofs::Camera& cam,
                         const glm::dvec3& near) {
  const std::size_t want = scene.part_index(name);
  const glm::dvec2 c = glm::floor(glm::dvec2(cam.project(kVp, near)));
  for (int r = 0; r < 40; ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const glm::dvec2 p = c + glm::dvec2(dx, dy);
        const ofs::Ray ray = cam.ray(kVp, p + glm::dvec2(0.5));
        std::optional<std::size_t> best;
        double bd = INFINITY;
        for (std::size_t i = 0; i < scene.parts.size(); ++i)
          if (auto h = ofs::raycast_part(scene, i, ray); h && h->distance < bd) bd = h->distance, best = i;
        if (best == want) return p;
      }
  ADD_FAILURE() << "no pixel of '" << name << "' near " << vec(near);
  return c;
}

// The exact relation of part `name` at translation t (on top of its transform) to the other
// parts (or only to part `only`).
ofs::Relation relation_at(const ofs::Scene& scene, const std::string& name, const glm::dvec3& t,
                          const std::string& only = "") {
  const std::size_t i = scene.part_index(name);
  std::vector<std::size_t> others;
  for (std::size_t k = 0; k < scene.parts.size(); ++k)
    if (k != i && (only.empty() || scene.parts[k].name == only)) others.push_back(k);
  const ofs::ExactStatic st(scene, others);
  const ofs::ExactMover mover(scene.parts[i]);
  return ofs::classify(mover, t, st);
}

// World translation of the part named `name` in `saved` relative to `orig`, read from the
// reloaded scenes' transforms (translation column).
glm::dvec3 saved_offset(const ofs::Scene& orig, const ofs::Scene& saved, const std::string& name) {
  return glm::dvec3(saved.parts[saved.part_index(name)].transform[3]) -
         glm::dvec3(orig.parts[orig.part_index(name)].transform[3]);
}

double distance_to_line(const glm::dvec3& p, const ofs::Ray& r) {
  const glm::dvec3 w = p - r.origin;
  return glm::length(w - glm::dot(w, r.direction) * r.direction);
}

std::string line_after(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  if (at == std::string::npos) return "";
  return text.substr(at + prefix.size(), text.find('\n', at) - at - prefix.size());
}

glm::dvec3 parse_vec(const std::string& s) {
  glm::dvec3 v(NAN);
  std::sscanf(s.c_str(), "%lf,%lf,%lf", &v.x, &v.y, &v.z);
  return v;
}

// The left button pressed at window pixel p (the pointer moved there first).
std::string press_at(glm::dvec2 p) {
  std::ostringstream s;
  s << "xdotool mousemove " << p.x << " " << p.y << "; sleep 0.3; xdotool mousedown 1; sleep 0.3\n";
  return s.str();
}

std::string drag_path(glm::dvec2 from, glm::dvec2 to, int n) {
  std::ostringstream s;
  for (int i = 1; i <= n; ++i) {
    const glm::dvec2 p = glm::floor(from + (to - from) * (double(i) / n));
    s << "xdotool mousemove " << p.x << " " << p.y << "; sleep 0.04\n";
  }
  return s.str();
}

struct Fixture {
  TempDir dir;
  fs::path orig, doc;
  ofs::Scene scene;
  explicit Fixture(const std::string& name) : dir(name) {
    orig = dir.path / "orig.gltf";
    doc = dir.path / "chair-table.gltf";
    scene = export_builtin("chair-table", orig, doc);
  }
  // A pixel on the chair's seat (under kCamera), where the drags press.
  glm::dvec2 chair_press(const ofs::Camera& cam) const {
    const ofs::Bounds chair = scene.part_bounds(scene.part_index("chair"));
    return pixel_on_part(scene, "chair", cam, {chair.center().x, 0.45, chair.center().z});
  }
  std::string args() const { return "'" + doc.string() + "' --size 960x640 --camera '" + kCamera + "'"; }
};

TEST(ViewerInput, DepthPopStepsToTheNextContactAlongTheRay) {
  REQUIRE_X_TOOLS();
  Fixture f("depthpop");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const glm::dvec2 press = f.chair_press(cam);
  // Toward the table: the drag slides the chair under it (on the floor); along the ray through
  // the last pixel, the table is the nearer contact. The wheel: farther first (there is none),
  // then nearer (against the table).
  const glm::dvec2 to = glm::floor(glm::dvec2(cam.project(kVp, {0.0, 0.75, 0.0})));
  std::ostringstream body;
  body << press_at(press) << drag_path(press, to, 14) << "sleep 0.3\n"
       << "xdotool click 4; wait_for 'ofs-viewer: Depth-Pop'; sleep 0.2\n"
       << "xdotool click 5; wait_for 'ofs-viewer: Depth-Pop: contact'; sleep 0.2\n"
       << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
       << "xdotool key ctrl+s; wait_for 'ofs-viewer: saved'; xdotool key ctrl+q\n";
  const Session s = run_viewer(f.dir.path, f.args(), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;

  EXPECT_NE(s.out.find("ofs-viewer: Depth-Pop: no contact farther along the ray"), std::string::npos) << s.out;
  // "Depth-Pop: contact I of N along the ray, translation X,Y,Z RELATION"
  const std::string pop = line_after(s.out, "ofs-viewer: Depth-Pop: contact ");
  int i = 0, n = 0;
  char tr[200] = {0}, rel[32] = {0};
  ASSERT_EQ(std::sscanf(pop.c_str(), "%d of %d along the ray, translation %199s %31s", &i, &n, tr, rel), 4)
      << s.out << s.err;
  EXPECT_EQ(n, 2) << "the table and the floor";
  EXPECT_EQ(i, 1) << "the nearer one";
  EXPECT_STREQ(rel, "contact");
  const glm::dvec3 popped = parse_vec(tr);

  const auto moved = parse_moved(s.out);
  ASSERT_TRUE(moved) << s.out;
  EXPECT_EQ(moved->part, "chair");
  EXPECT_EQ(moved->replayable, "no");
  EXPECT_EQ(moved->mode, "depth-pop");
  EXPECT_EQ(moved->relation, "contact");
  EXPECT_EQ(moved->translation, popped);  // released where the wheel put it, bit for bit

  // The same path without the wheel (ofs replay): on the floor under the table, in contact.
  const json r = replay(f.dir.path, f.orig, *moved, f.dir.path / "replay.gltf");
  ASSERT_TRUE(r.contains("final")) << r.dump();
  const glm::dvec3 plain(r["final"]["translation"][0].get<double>(), r["final"]["translation"][1].get<double>(),
                         r["final"]["translation"][2].get<double>());
  EXPECT_EQ(plain.y, 0.0) << vec(plain);
  EXPECT_EQ(relation_at(f.scene, "chair", plain), ofs::Relation::Contact) << vec(plain);
  EXPECT_EQ(relation_at(f.scene, "chair", plain, "floor"), ofs::Relation::Contact) << vec(plain);
  // The wheel's pose: another contact, nearer along the ray through the last pixel, where the
  // chair first meets the table coming from the viewer (touching it, off the floor).
  EXPECT_EQ(relation_at(f.scene, "chair", popped), ofs::Relation::Contact) << vec(popped);
  EXPECT_EQ(relation_at(f.scene, "chair", popped, "table"), ofs::Relation::Contact) << vec(popped);
  EXPECT_EQ(relation_at(f.scene, "chair", popped, "floor"), ofs::Relation::Separate) << vec(popped);
  const glm::dvec3 step = popped - plain;
  const ofs::Camera mcam = ofs::parse_camera(moved->camera);
  const std::string last = moved->path.substr(moved->path.rfind(' ') + 1);
  glm::dvec2 lp;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf", &lp.x, &lp.y), 2);
  const glm::dvec3 dir = mcam.ray(kVp, lp + glm::dvec2(0.5)).direction;
  EXPECT_LT(glm::length(glm::cross(glm::normalize(step), dir)), 1e-9)
      << "not along the mouse ray: " << vec(plain) << " -> " << vec(popped) << "\n"
      << s.out;
  EXPECT_LT(glm::dot(step, dir), 0.0) << "not nearer";

  // Saved: the file puts the chair there, and the reloaded scene does not penetrate.
  const ofs::Scene saved = ofs::load_scene(f.doc.string());
  const glm::dvec3 off = saved_offset(f.scene, saved, "chair");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(off[k], popped[k], 1e-12) << k;
  EXPECT_NE(relation_at(saved, "chair", glm::dvec3(0.0)), ofs::Relation::Penetrating);
  if (validator_installed()) {
    EXPECT_EQ(validator_problem(f.doc), "");
  }
}

// A technique key during a drag switches the drag itself (DragSession::set_technique): the part
// goes on from where it is with the new technique, and the release says so.
TEST(ViewerInput, ATechniqueKeyDuringADragSwitchesThatDrag) {
  REQUIRE_X_TOOLS();
  Fixture f("switch");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const glm::dvec2 press = f.chair_press(cam);
  std::ostringstream body;
  body << press_at(press) << drag_path(press, press + glm::dvec2(30, 0), 4) << "sleep 0.3\n"
       << "xdotool key 4; wait_for 'ofs-viewer: technique view-plane'; sleep 0.2\n"
       << drag_path(press + glm::dvec2(30, 0), press + glm::dvec2(30, -120), 10) << "sleep 0.3\n"
       << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
       << "xdotool key ctrl+s; wait_for 'ofs-viewer: saved'; xdotool key ctrl+q\n";
  const Session s = run_viewer(f.dir.path, f.args(), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const auto moved = parse_moved(s.out);
  ASSERT_TRUE(moved) << s.out;
  EXPECT_EQ(moved->technique, "view-plane");
  EXPECT_EQ(moved->replayable, "no");
  // On the floor while the OFS technique had it; then in the view plane, up with the cursor.
  EXPECT_GT(moved->translation.y, 0.05) << vec(moved->translation);
}

TEST(ViewerInput, ShiftLiftsOntoTheFreeSpacePlaneThroughTheGrabPoint) {
  REQUIRE_X_TOOLS();
  Fixture f("lift");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const glm::dvec2 press = f.chair_press(cam);
  std::ostringstream body;
  body << press_at(press) << "xdotool keydown shift; wait_for 'ofs-viewer: lifted'; sleep 0.2\n"
       << drag_path(press, press + glm::dvec2(40, -120), 12) << "sleep 0.3\n"
       << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'; xdotool keyup shift; sleep 0.2\n"
       << "xdotool key ctrl+s; wait_for 'ofs-viewer: saved'; xdotool key ctrl+q\n";
  const Session s = run_viewer(f.dir.path, f.args(), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;

  // The free-space plane: the axis plane most orthogonal to the view direction.
  const glm::dvec3 fwd = glm::abs(cam.forward());
  const int normal = fwd.x >= fwd.y && fwd.x >= fwd.z ? 0 : fwd.y >= fwd.z ? 1 : 2;
  const char* plane = normal == 0 ? "axis:YZ" : normal == 1 ? "axis:XZ" : "axis:XY";
  EXPECT_NE(s.out.find(std::string("ofs-viewer: lifted onto the free-space plane (") + plane + "), mode free"),
            std::string::npos)
      << s.out;
  const auto moved = parse_moved(s.out);
  ASSERT_TRUE(moved) << s.out;
  EXPECT_EQ(moved->mode, "free");
  EXPECT_EQ(moved->relation, "separate");
  EXPECT_EQ(moved->replayable, "no");
  const glm::dvec3 t = moved->translation;
  EXPECT_EQ(t[normal], 0.0) << vec(t) << ": left the plane through the grab point";
  EXPECT_GT(t.y, 0.05) << vec(t) << ": not lifted off the floor";
  EXPECT_EQ(relation_at(f.scene, "chair", t), ofs::Relation::Separate) << vec(t);
  // The grab point, carried by the move, lies on the ray through the last mouse pixel.
  const ofs::Camera mcam = ofs::parse_camera(moved->camera);
  const auto grab = ofs::raycast_part(f.scene, f.scene.part_index("chair"), mcam.ray(kVp, press + glm::dvec2(0.5)));
  ASSERT_TRUE(grab);
  glm::dvec2 lp;
  ASSERT_EQ(std::sscanf(moved->path.substr(moved->path.rfind(' ') + 1).c_str(), "%lf,%lf", &lp.x, &lp.y), 2);
  EXPECT_LT(distance_to_line(grab->point + t, mcam.ray(kVp, lp + glm::dvec2(0.5))), 1e-9);
  // Saved off the floor, where the viewer left it.
  const ofs::Scene saved = ofs::load_scene(f.doc.string());
  const glm::dvec3 off = saved_offset(f.scene, saved, "chair");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(off[k], t[k], 1e-12) << k;
  EXPECT_EQ(relation_at(saved, "chair", glm::dvec3(0.0)), ofs::Relation::Separate);
}

TEST(ViewerInput, RepeatedSavesAndATurnGoIntoTheOpenedFile) {
  // Move, save over the opened file, move again, save again, turn (R), save a third time:
  // each save edits the document as opened (held in memory), so the file ends with the last
  // pose, the turn included, every other node as it was, and nothing else in the folder.
  REQUIRE_X_TOOLS();
  Fixture f("resave");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const glm::dvec2 press = f.chair_press(cam);
  std::ostringstream body;
  body << drag_lines(press, {4, 3}, 8, false) << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1\n"
       << drag_lines(press + glm::dvec2(32, 24), {5, 2}, 8, false)  // the grab point followed the cursor
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 2\n"
       << "xdotool key r; wait_for \"ofs-viewer: rotated 'chair'\"\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 3; xdotool key ctrl+q\n";
  const Session s = run_viewer(f.dir.path, f.args(), body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const std::vector<Moved> moves = parse_all_moved(s.out);
  ASSERT_EQ(moves.size(), 2u) << s.out << s.err;
  for (const char* line : {"saved ", "rotated 'chair' 90 degrees +about Y"})
    EXPECT_NE(s.out.find(std::string("ofs-viewer: ") + line), std::string::npos) << s.out;
  EXPECT_EQ(s.out.find("new document"), std::string::npos) << s.out;
  EXPECT_TRUE(s.err.find("ofs-viewer: ") == std::string::npos) << s.err;

  // The expected pose: both moves, then the quarter turn about +Y through the part's centre
  // (as src/viewer/rotation.cpp makes it).
  ofs::Scene want = f.scene;
  ofs::Part& p = want.parts[want.part_index("chair")];
  p.translation = moves[0].translation + moves[1].translation;
  const glm::dvec3 c = want.part_bounds(want.part_index("chair")).center();
  glm::dmat4 r(0.0);
  r[3][3] = r[1][1] = 1.0;
  r[2][0] = 1.0, r[0][2] = -1.0;
  const glm::dmat3 r3(r);
  glm::dmat4 turned = r * p.transform;
  turned[3] += glm::dvec4(r3 * p.translation - r3 * c + c - p.translation, 0.0);
  p.transform = turned;
  const ofs::Scene saved = ofs::load_scene(f.doc.string());
  ASSERT_EQ(saved.parts.size(), want.parts.size());
  for (std::size_t i = 0; i < want.parts.size(); ++i) {
    const ofs::Part& w = want.parts[i];
    const ofs::Part& g = saved.parts[saved.part_index(w.name)];
    double worst = 0.0;
    for (std::size_t v = 0; v < w.mesh.vertices.size(); ++v)
      worst = std::max(worst, glm::length(g.world_vertex(v) - w.world_vertex(v)));
    EXPECT_LE(worst, 1e-12) << w.name;
  }
  for (const char* other : {"floor", "table", "default"})
    EXPECT_EQ(node_named(f.doc, other), node_named(f.orig, other)) << other;
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(f.dir.path)) files.insert(e.path().filename().string());
  for (const auto& name : files)
    EXPECT_TRUE(name == "orig.gltf" || name == "chair-table.gltf" || name == "session.sh" ||
                name.rfind(".txt") == name.size() - 4)
        << name;
  if (validator_installed()) {
    EXPECT_EQ(validator_problem(f.doc), "");
  }
}

// The handles' size as the viewer draws them (src/viewer/handles.cpp: 90 pixels long).
double handle_length(const ofs::Camera& cam, const glm::dvec3& origin) {
  const double depth = std::max(cam.eye_depth(origin), 1e-6);
  return 90.0 * 2.0 * depth * std::tan(glm::radians(cam.fov_deg) * 0.5) / kVp.height;
}

glm::dvec2 px(const ofs::Camera& cam, const glm::dvec3& w) { return glm::floor(glm::dvec2(cam.project(kVp, w))); }

TEST(ViewerInput, AxisHandlesMoveAlongOneAxisOrInOnePlaneExactly) {
  REQUIRE_X_TOOLS();
  Fixture f("handles");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const std::size_t ci = f.scene.part_index("chair");
  const glm::dvec3 o = f.scene.part_bounds(ci).center();
  const double len = handle_length(cam, o);
  const glm::dvec2 sel = pixel_on_part(f.scene, "chair", cam, {o.x, 0.45, o.z});
  // The X arrow, 80% out; drag along its screen direction, away from the table.
  const glm::dvec2 x0 = px(cam, o + 0.8 * len * glm::dvec3(1, 0, 0));
  const glm::dvec2 xdir =
      glm::normalize(glm::dvec2(cam.project(kVp, o + len * glm::dvec3(1, 0, 0))) - glm::dvec2(cam.project(kVp, o)));
  const glm::dvec2 x1 = glm::floor(x0 + 70.0 * xdir);
  std::ostringstream body;
  body << "xdotool key 5; wait_for 'ofs-viewer: technique axis'\n"
       << "xdotool mousemove " << sel.x << " " << sel.y
       << "; sleep 0.2; xdotool click 1; wait_for \"selected 'chair'\"\n"
       << press_at(x0) << drag_path(x0, x1, 8) << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n"
       << "xdotool mouseup 1; wait_count 'ofs-viewer: moved part' 1\n";
  // The XZ square of the moved part, at its centre: drag down and right (toward the viewer,
  // away from the table).
  const Session first = [&] {
    std::string b = body.str() + "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1; xdotool key ctrl+q\n";
    return run_viewer(f.dir.path, f.args() + " --screenshot '" + (f.dir.path / "handle.png").string() + "'", b);
  }();
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  const auto along = parse_moved(first.out);
  ASSERT_TRUE(along) << first.out << first.err;
  EXPECT_EQ(along->technique, "axis:X");
  EXPECT_EQ(along->mode, "handle");
  EXPECT_GT(along->translation.x, 0.02) << vec(along->translation);
  EXPECT_EQ(along->translation.y, 0.0) << vec(along->translation);
  EXPECT_EQ(along->translation.z, 0.0) << vec(along->translation);
  EXPECT_EQ(along->relation, "contact");  // still standing on the floor
  expect_not_blank(f.dir.path / "handle.png");
  {  // Saved: only the x of the chair node's translation changed, bit for bit.
    const json a = node_named(f.orig, "chair"), b = node_named(f.doc, "chair");
    ASSERT_TRUE(a.contains("matrix") && b.contains("matrix")) << a << b;
    EXPECT_NE(b["matrix"][12], a["matrix"][12]);
    EXPECT_EQ(b["matrix"][13], a["matrix"][13]);
    EXPECT_EQ(b["matrix"][14], a["matrix"][14]);
  }

  // Second session, on the saved file: the XZ square.
  const ofs::Scene moved_scene = ofs::load_scene(f.doc.string());
  const glm::dvec3 o2 = moved_scene.part_bounds(ci).center();
  const double len2 = handle_length(cam, o2);
  const glm::dvec2 sel2 = pixel_on_part(moved_scene, "chair", cam, {o2.x, 0.45, o2.z});
  const glm::dvec2 q0 = px(cam, o2 + 0.375 * len2 * glm::dvec3(1, 0, 1));
  const glm::dvec2 q1 = q0 + glm::dvec2(30, 40);
  std::ostringstream body2;
  body2 << "xdotool key 5; wait_for 'ofs-viewer: technique axis'\n"
        << "xdotool mousemove " << sel2.x << " " << sel2.y
        << "; sleep 0.2; xdotool click 1; wait_for \"selected 'chair'\"\n"
        << press_at(q0) << drag_path(q0, q1, 8) << "sleep 0.3; xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
        << "xdotool key ctrl+s; wait_for 'ofs-viewer: saved'; xdotool key ctrl+q\n";
  const Session second = run_viewer(f.dir.path, f.args(), body2.str());
  ASSERT_EQ(second.status, 0) << second.out << second.err;
  const auto in_plane = parse_moved(second.out);
  ASSERT_TRUE(in_plane) << second.out << second.err;
  EXPECT_EQ(in_plane->technique, "axis:XZ");
  EXPECT_EQ(in_plane->mode, "handle");
  EXPECT_EQ(in_plane->translation.y, 0.0) << vec(in_plane->translation);
  EXPECT_GT(std::abs(in_plane->translation.x), 0.01) << vec(in_plane->translation);
  EXPECT_GT(std::abs(in_plane->translation.z), 0.01) << vec(in_plane->translation);
  // In the file: the chair node's height is the original's, bit for bit.
  const json a = node_named(f.orig, "chair"), b = node_named(f.doc, "chair");
  ASSERT_TRUE(a.contains("matrix") && b.contains("matrix")) << a << b;
  EXPECT_EQ(b["matrix"][13], a["matrix"][13]);
  EXPECT_NE(b["matrix"][12], a["matrix"][12]);
  EXPECT_NE(b["matrix"][14], a["matrix"][14]);
}

TEST(ViewerInput, DroppedFilesOpenAndABadOneKeepsTheScene) {
  REQUIRE_X_TOOLS();
  TempDir dir("drop");
  const fs::path tool = dir.path / "xdnd_drop";
  const auto [cc_out, cc_status] = capture("cc -O1 -o '" + tool.string() + "' '" + std::string(OFS_SOURCE_DIR) +
                                           "/tests/tools/xdnd_drop.c' -lX11 2>&1");
  if (cc_status != 0) GTEST_SKIP() << "cannot build the XDND helper (cc, libx11-dev): " << cc_out;
  const fs::path good = dir.path / "good scene.gltf", bad = dir.path / "bad.gltf";
  ASSERT_EQ(capture("'" + std::string(OFS_CLI) + "' export builtin:chair-table '" + good.string() + "'").second, 0);
  std::ofstream(bad) << "{ \"asset\": { \"version\": \"2.0\" }, \"nodes\": [ { \"mesh\": 7 } ]";  // truncated JSON
  std::ostringstream body;
  body << "'" << tool.string() << "' '" << good.string() << "' >> drop.txt 2>&1; wait_count 'ofs-viewer: opened' 2\n"
       << "'" << tool.string() << "' '" << bad.string() << "' >> drop.txt 2>&1; wait_for 'keeping'\n"
       << save_as_lines(dir.path / "kept.gltf", 1) << "xdotool key ctrl+q\n";
  const Session s = run_viewer(dir.path, "builtin:blocks --size 800x600", body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const std::string drops = read_text(dir.path / "drop.txt");
  EXPECT_EQ(drops, "xdnd_drop: accepted 1 file(s)\nxdnd_drop: accepted 1 file(s)\n");
  // The URI (file:// and %20) arrived as the path; the good file opened.
  EXPECT_NE(s.out.find("ofs-viewer: dropped " + good.string() + "\n"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("ofs-viewer: opened " + good.string() + " (3 parts"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("ofs-viewer: dropped " + bad.string() + "\n"), std::string::npos) << s.out;
  // The bad one: one error line naming it, and the good scene is kept (and saves).
  const std::string err = line_after(s.err, "ofs-viewer: " + bad.string() + ": ");
  EXPECT_FALSE(err.empty()) << s.err;
  EXPECT_NE(err.find("(keeping " + good.string() + ")"), std::string::npos) << err;
  const ofs::Scene kept = ofs::load_scene((dir.path / "kept.gltf").string());
  ASSERT_EQ(kept.parts.size(), 3u);
  EXPECT_TRUE(kept.find_part("table") && kept.find_part("chair") && kept.find_part("floor"));
}

// --timings FILE (issue 12 item 3): the viewer's own frame, grab and drag-frame times, written
// as JSON when it exits (src/viewer/timings.h; scripts/bench_viewer.sh runs it on ToyCar and
// benchmarks/report.py reads the file as viewer.json).
TEST(ViewerInput, TimingsRecordFramesTheGrabAndTheDragFrames) {
  REQUIRE_X_TOOLS();
  Fixture f("timings");
  const ofs::Camera cam = ofs::parse_camera(kCamera);
  const glm::dvec2 press = f.chair_press(cam);
  const fs::path file = f.dir.path / "timings.json";
  std::ostringstream body;
  body << "sleep 0.5\n"
       << drag_lines(press, {4, 3}, 10, false)
       << "xdotool key ctrl+q; sleep 0.7; xdotool key d; wait_for 'ofs-viewer: timings'\n";  // d: quit, not saving
  const Session s = run_viewer(f.dir.path, f.args() + " --timings '" + file.string() + "'", body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  EXPECT_NE(s.out.find("ofs-viewer: timings " + file.string() + "\n"), std::string::npos) << s.out;
  ASSERT_TRUE(parse_moved(s.out)) << s.out << s.err;
  const json j = json::parse(read_text(file), nullptr, false);
  ASSERT_TRUE(j.is_object()) << read_text(file);
  EXPECT_EQ(j.value("scene", ""), f.doc.string());
  EXPECT_EQ(j.value("width", 0), kVp.width);
  EXPECT_EQ(j.value("height", 0), kVp.height);
  EXPECT_EQ(j.value("triangles", std::size_t(0)), std::size_t(f.scene.face_count()));
  EXPECT_EQ(j.value("dragged", ""), "chair");
  EXPECT_EQ(j.value("grabs", 0), 1);
  for (const char* k : {"frame_ms_median", "grab_ms", "drag_frame_ms_p95", "grab_session_ms", "scene_ms_median"}) {
    ASSERT_TRUE(j.contains(k) && j[k].is_number()) << k << " " << j.dump();
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  }
  EXPECT_GE(j["grab_ms"].get<double>(), j["grab_session_ms"].get<double>());  // the first frame is in grab_ms
  EXPECT_LE(j["frame_ms_median"].get<double>(), j["frame_ms_max"].get<double>());
  EXPECT_LE(j["drag_frame_ms_p95"].get<double>(), j["drag_frame_ms_max"].get<double>());
  EXPECT_GE(j.value("frames", 0), 5);  // idle frames before the press, and the drag's
  EXPECT_GE(j.value("drag_frames", 0), 1);
  EXPECT_GE(j.value("drag_moves", 0), j.value("drag_frames", 0));
  // The parts that stay are drawn once for the press (one view), not at every drag frame: the
  // view's depth range is held through the drag (src/viewer/views.h hold_depth_range).
  EXPECT_EQ(j.value("static_images", -1), 1) << j.dump();
}

}  // namespace

// The interference panel (issue 11): the button checks the scene as it stands; the stored press
// fit of builtin:turned-pin-stored is listed with its depth, and a click on it selects the
// first part of the pair (both are drawn highlighted).
TEST(ViewerInput, InterferencePanelListsTheStoredFitAndSelectsIt) {
  REQUIRE_X_TOOLS();
  TempDir dir("interference");
  std::ostringstream body;
  // The main panel's button (the panel is at the window's top left; its layout is fixed), then
  // the first row of the Interference panel (below it).
  body << "sleep 0.5; xdotool mousemove 82 270; sleep 0.3; xdotool click 1\n"
       << "wait_for 'ofs-viewer: interference check: 1 interfering pairs, 1 in contact'\n"
       << "xdotool mousemove 60 401; sleep 0.3; xdotool click 1\n"
       << "wait_for \"ofs-viewer: interference: 'block' and 'pin'\"\n"
       << "xdotool key F12; wait_for 'ofs-viewer: screenshot'; xdotool key ctrl+q\n";
  const Session s = run_viewer(dir.path, "builtin:turned-pin-stored --size 1200x760 --screenshot shot.png", body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  EXPECT_NE(s.out.find("interference: 'block' and 'pin'"), std::string::npos) << s.out;
  EXPECT_TRUE(fs::exists(dir.path / "shot.png"));
}

TEST(ViewerInput, ATrayDraggedWithRideAlongCarriesItsCupsAndUndoesAsOneStep) {
  // Ride-along is on by default: the tray's three cups move with it, are tinted during the drag,
  // undo (Ctrl+Z) puts all four back and redo moves all four again; the save writes every
  // moved node. G turns it off: the next drag moves the tray alone.
  REQUIRE_X_TOOLS();
  TempDir dir("ride-along");
  const fs::path doc = dir.path / "tray.gltf", first = dir.path / "orig.gltf";
  const ofs::Scene orig = export_builtin("tray-cups", first, doc);
  ASSERT_FALSE(orig.parts.empty());
  const char* camera = "eye=-0.3,2,1.5 target=0,0.75,0 up=0,1,0 fov=45";
  const ofs::Camera cam = ofs::parse_camera(camera);
  const glm::dvec2 press = pixel_on_part(orig, "tray", cam, {-0.72, 0.77, 0.12});
  std::ostringstream body;
  body << drag_lines(press, {4, 0}, 10, true) << "xdotool key ctrl+z; wait_for 'ofs-viewer: undo move'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1; cp tray.gltf undone.gltf\n"
       << "xdotool key ctrl+y; wait_for 'ofs-viewer: redo move'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 2\n"
       << "xdotool key g; wait_for 'ofs-viewer: ride-along off'\n"
       << drag_lines(press + glm::dvec2(40, 0), {4, 0}, 6, false) << "xdotool key ctrl+q; sleep 0.5; xdotool key d\n";
  const Session s =
      run_viewer(dir.path, "'" + doc.string() + "' --size 960x640 --screenshot tray-drag.png --camera '" + camera + "'",
                 body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const std::vector<Moved> moves = parse_all_moved(s.out);
  ASSERT_EQ(moves.size(), 2u) << s.out;
  EXPECT_NE(s.out.find("riders 3 (replay with --group on)"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("undo move 'tray' translation"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("with 3 riders"), std::string::npos) << s.out;
  EXPECT_GT(moves[0].translation.x, 0.05);
  // The saved file (after the redo): the tray and every cup moved by the same translation.
  const ofs::Scene saved = ofs::load_scene(doc.string());
  for (const char* name : {"tray", "cup-1", "cup-2", "cup-3"}) {
    const glm::dvec3 off = saved_offset(orig, saved, name);
    EXPECT_LE(glm::length(off - moves[0].translation), 1e-12) << name << " moved by " << vec(off);
  }
  // Saved after the undo: every part back where it was.
  const ofs::Scene undone = ofs::load_scene((dir.path / "undone.gltf").string());
  for (const ofs::Part& p : orig.parts) EXPECT_EQ(saved_offset(orig, undone, p.name), glm::dvec3(0.0)) << p.name;
  EXPECT_EQ(node_named(doc, "cabinet"), node_named(first, "cabinet"));
  keep_screenshot(dir.path / "tray-drag.png");
  // The second drag, ride-along off: no riders reported.
  const std::string second = s.out.substr(s.out.rfind("ofs-viewer: moved part"));
  EXPECT_EQ(second.find("riders"), std::string::npos) << second;
}

TEST(ViewerInput, KeepClearanceHoldsADraggedPartAtC) {
  // --keep-clearance 0.02 (the panel's "clearance m" field): P of builtin:blocks dragged over
  // its step rides 0.02 above it; the viewer's line says so, and the replay CLI with the same
  // clearance reproduces the drag.
  REQUIRE_X_TOOLS();
  TempDir dir("keep-clearance");
  const fs::path doc = dir.path / "blocks.gltf", first = dir.path / "orig.gltf";
  const ofs::Scene orig = export_builtin("blocks", first, doc);
  ASSERT_FALSE(orig.parts.empty());
  const char* camera = "eye=0,3,3 target=0,0.6,0 up=0,1,0 fov=45";
  const ofs::Camera cam = ofs::parse_camera(camera);
  const glm::dvec2 press = pixel_on_part(orig, "P", cam, {0.4, 1.2, 0.0});
  const std::string body = drag_lines(press, {-3, 0}, 8, false) + "xdotool key ctrl+q; sleep 0.5; xdotool key d\n";
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --keep-clearance 0.02 --camera '" + camera + "'", body);
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  const auto m = parse_moved(s.out);
  ASSERT_TRUE(m) << s.out;
  EXPECT_NE(s.out.find("keep-clearance 0.02"), std::string::npos) << s.out;
  EXPECT_NEAR(m->translation.y, 0.02, 1e-6);  // C above the step's top (float32 data: within its tolerance)
  EXPECT_LT(m->translation.x, -0.01);
  const std::string cmd = replay_command(doc, "P", *m, "--keep-clearance 0.02");
  const auto [out, status] = capture(cmd);
  ASSERT_EQ(status, 0) << out;
  const json j = json::parse(out);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j["final"]["translation"][k].get<double>(), m->translation[k]) << k;
}

TEST(ViewerInput, TThenAClickTurnsTheSelectionFlushOntoTheFaceClicked) {
  // The box of the ramp scene (tests/ramp_scene.h) lies on an edge of a 20-degree ramp: click it
  // (selects it), T, click the ramp's top: it is turned 30 degrees flush onto the ramp and rests
  // there (saved, by the independent reference within the file's rounding); Ctrl+Z undoes it.
  REQUIRE_X_TOOLS();
  TempDir dir("flush-turn");
  ofs::testing::Ramp r = ofs::testing::ramp_scene();
  const fs::path doc = dir.path / "ramp.gltf";
  ofs::save_scene(r.scene, doc.string());
  const ofs::Scene orig = ofs::load_scene(doc.string());
  const char* camera = "eye=0.4,0.6,1.6 target=0,0,0 up=0,1,0 fov=45";
  const ofs::Camera cam = ofs::parse_camera(camera);
  const glm::dvec2 on_box = pixel_on_part(orig, "box", cam, orig.part_bounds(orig.part_index("box")).center());
  const glm::dvec2 on_top = pixel_on_part(orig, "ramp", cam, ofs::testing::turn_z({-0.5, 0.0, 0.2}, 20.0));
  std::ostringstream body;
  body << "xdotool mousemove " << on_box.x << " " << on_box.y << "; sleep 0.3; xdotool click 1\n"
       << "wait_for \"ofs-viewer: selected 'box'\"\n"
       << "xdotool key t; wait_for 'ofs-viewer: turn '\n"
       << "xdotool mousemove " << on_top.x << " " << on_top.y << "; sleep 0.3; xdotool click 1\n"
       << "wait_for \"ofs-viewer: turned 'box'\"\n"
       << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1; cp ramp.gltf turned.gltf\n"
       << "xdotool key ctrl+z; wait_for 'ofs-viewer: undo turn'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 2\n"
       << "xdotool key ctrl+q\n";
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --screenshot flush-turn.png --camera '" + camera + "'",
      body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  keep_screenshot(dir.path / "flush-turn.png");
  EXPECT_NE(s.out.find("flush onto face"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("of 'ramp' (30 degrees)"), std::string::npos) << s.out;
  const ofs::Scene turned = ofs::load_scene((dir.path / "turned.gltf").string());
  const std::size_t box = turned.part_index("box"), ramp = turned.part_index("ramp");
  EXPECT_LE(ofs::reference_depth(turned, box, turned.parts[box].translation, ramp), 1e-15);
  double lowest = INFINITY;
  for (std::size_t v = 0; v < turned.parts[box].mesh.vertices.size(); ++v)
    lowest = std::min(lowest, glm::dot(r.up, turned.parts[box].world_vertex(v)));
  EXPECT_NEAR(lowest, 0.0, 1e-12);  // on the ramp's top
  // Four corners (the bottom face) on the top's plane: flush.
  int on_plane = 0;
  for (std::size_t v = 0; v < turned.parts[box].mesh.vertices.size(); ++v)
    on_plane += std::abs(glm::dot(r.up, turned.parts[box].world_vertex(v))) <= 1e-12;
  EXPECT_EQ(on_plane, 4);
  // Undone and saved: the box as it was.
  const ofs::Scene undone = ofs::load_scene(doc.string());
  for (std::size_t v = 0; v < orig.parts[box].mesh.vertices.size(); ++v)
    EXPECT_LE(glm::length(undone.parts[box].world_vertex(v) - orig.parts[box].world_vertex(v)), 1e-15) << v;
}

TEST(ViewerInput, ABoltDraggedIntoItsHoleRecordsAnAxialMateThatIsSaved) {
  // The loose bolt brought over its hole and down into it from 35 degrees off the axis: the
  // viewer's line names the mate, the saved file holds it (node extras.ofs_mates), and undo
  // takes it back.
  REQUIRE_X_TOOLS();
  TempDir dir("mates");
  const BoltScenario b = bolt_35deg(dir.path, kVp);
  ASSERT_EQ(b.px.size(), 3u);
  const fs::path& doc = b.doc;
  const ofs::Camera& cam = b.cam;
  const std::vector<glm::dvec2>& px = b.px;
  std::ostringstream body;
  body << press_path_lines(px, 20) << "xdotool mouseup 1; wait_for 'ofs-viewer: moved part'\n"
       << "sleep 0.3; xdotool key F12; wait_for 'ofs-viewer: screenshot'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 1; cp bolt.gltf mated.gltf\n"
       << "xdotool key ctrl+z; wait_for 'ofs-viewer: undo move'\n"
       << "xdotool key ctrl+s; wait_count 'ofs-viewer: saved' 2\n"
       << "xdotool key ctrl+q\n";
  const std::string camera = camera_text(cam);
  const Session s = run_viewer(
      dir.path, "'" + doc.string() + "' --size 960x640 --screenshot mate.png --camera '" + camera + "'", body.str());
  ASSERT_EQ(s.status, 0) << s.out << s.err;
  keep_screenshot(dir.path / "mate.png");
  EXPECT_NE(s.out.find("mate axial with 'plate'"), std::string::npos) << s.out;
  const ofs::Scene mated = ofs::load_scene((dir.path / "mated.gltf").string());
  ASSERT_EQ(mated.mates.size(), 1u);
  EXPECT_EQ(mated.mates[0].kind, ofs::MateKind::Axial);
  EXPECT_EQ(mated.mates[0].part, "bolt");
  EXPECT_EQ(mated.mates[0].other, "plate");
  EXPECT_EQ(validator_problem(dir.path / "mated.gltf"), "");
  EXPECT_TRUE(ofs::load_scene(doc.string()).mates.empty());  // undone and saved: no mate
}

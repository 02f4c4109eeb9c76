// `ofs turn` through the CLI (issue 16, part 2): a box lying on an edge of a tilted ramp, saved
// as glTF (float32 data), is turned flush onto the ramp: the JSON gives the turn (a unit
// quaternion, 30 degrees) and the saved scene has the box resting flush on the ramp, by the
// independent reference; bad input and a refused turn are one line, exit 2.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "geometry/camera.h"
#include "geometry/io/scene_io.h"
#include "geometry/tolerance.h"
#include "shell.h"
#include "tests/ramp_scene.h"
#include "tests/reference/reference.h"

namespace fs = std::filesystem;
using namespace ofs;
using namespace ofs::testing;

namespace {

CliResult run(const std::string& args) { return run_ofs(args, "turn"); }

void expect_one_line(const CliResult& r, const std::string& words) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << "expected '" << words << "' in: " << r.err;
}

struct Saved {
  fs::path dir, file;
  std::uint32_t face = 0, onto = 0;  // the box's bottom triangle, the ramp's top triangle (part-local)
};

Saved save_ramp(const std::string& tag, bool with_block) {
  Saved s;
  s.dir = fs::temp_directory_path() / ("ofs_turn_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(s.dir);
  fs::create_directories(s.dir);
  Ramp r = ramp_scene();
  s.face = facing(r.scene, r.box, r.up);
  s.onto = top_face(r) - r.scene.parts[r.ramp].first_face;
  if (with_block) add_block_under_turn(r, s.face, top_face(r), 1e-9);
  s.file = s.dir / "ramp.gltf";
  save_scene(r.scene, s.file.string());
  return s;
}

}  // namespace

TEST(TurnCli, TurnsTheBoxFlushOntoTheRampAndSavesIt) {
  const Saved s = save_ramp("flush", false);
  const fs::path out = s.dir / "turned.gltf";
  const CliResult r = run("turn '" + s.file.string() + "' --part box --face " + std::to_string(s.face) +
                          " --onto ramp:" + std::to_string(s.onto) + " --save '" + out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["part"], "box");
  EXPECT_EQ(j["onto"]["part"], "ramp");
  EXPECT_NEAR(j["angle_deg"].get<double>(), 30.0, 1e-5);  // float32 vertices: the normals within ~1e-7
  double q2 = 0.0;
  for (int k = 0; k < 4; ++k) q2 += j["rotation"][k].get<double>() * j["rotation"][k].get<double>();
  EXPECT_NEAR(q2, 1.0, 1e-14);
  EXPECT_EQ(j["relation"], "contact");
  // The saved file: the box turned and resting flush on the ramp. The turn is decided exactly on
  // the rotated doubles; the file's node transform (the turn and the settle in one matrix) rounds
  // them again, so the saved box meets the ramp within that rounding (1e-15 m here), no deeper.
  const Scene saved = load_scene(out.string());
  const std::size_t box = saved.part_index("box"), ramp = saved.part_index("ramp");
  EXPECT_LE(reference_depth(saved, box, saved.parts[box].translation, ramp), 1e-15);
  const auto top = face_plane(saved, saved.parts[ramp].first_face + s.onto);
  const auto bottom = face_plane(saved, saved.parts[box].first_face + s.face);
  ASSERT_TRUE(top && bottom);
  EXPECT_NEAR(glm::dot(top->normal, bottom->normal), -1.0, 1e-12);
  for (std::size_t v = 0; v < saved.parts[box].mesh.vertices.size(); ++v)
    EXPECT_GE(glm::dot(top->normal, saved.parts[box].world_vertex(v) - top->point), -1e-6);
  for (int c = 0; c < 3; ++c) {
    const glm::dvec3 w = saved.parts[box].world_vertex(saved.parts[box].mesh.triangles[s.face][c]);
    EXPECT_NEAR(glm::dot(top->normal, w - top->point), 0.0, 1e-6) << "corner " << c;
  }
  // A replay of the turned file gives the box's rotation next to its translation: the turn.
  const Camera cam = parse_camera("eye=0.4,0.6,1.6 target=0,0,0 up=0,1,0 fov=45");
  const glm::dvec3 p = cam.project({800, 600}, saved.part_bounds(box).center());
  const std::string px = std::to_string(int(p.x)) + "," + std::to_string(int(p.y));
  const CliResult rp = run("replay '" + out.string() +
                           "' --part box --camera 'eye=0.4,0.6,1.6 target=0,0,0 up=0,1,0 "
                           "fov=45' --path '" +
                           px + " " + px + "'");
  ASSERT_EQ(rp.status, 0) << rp.err;
  const nlohmann::json jr = nlohmann::json::parse(rp.out);
  const double sign = j["rotation"][3].get<double>() < 0.0 ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(jr["final"]["rotation"][k].get<double>(), sign * j["rotation"][k].get<double>(), 1e-12) << k;
  fs::remove_all(s.dir);
}

TEST(TurnCli, BadInputAndARefusedTurnAreOneClearLine) {
  const Saved s = save_ramp("bad", true);
  const std::string base = "turn '" + s.file.string() + "' ";
  const std::string ok_faces = "--face " + std::to_string(s.face) + " --onto ramp:" + std::to_string(s.onto);
  expect_one_line(run(base + "--part boxx " + ok_faces), "unknown part 'boxx'");
  expect_one_line(run(base + "--part box --face x --onto ramp:0"), "--face: 'x' is not a face index");
  expect_one_line(run(base + "--part box --face 0 --onto ramp"), "--onto: 'ramp' is not PART:FACE");
  expect_one_line(run(base + "--part box --face 0 --onto ramp:99"), "--onto: part 'ramp' has no face 99 (it has 12)");
  expect_one_line(run(base + "--part box --face 0"), "--onto is required");
  expect_one_line(run(base + "--part box " + ok_faces), "would interpenetrate 'block'; not turned");
  // Refused: the file is untouched and nothing was saved.
  expect_one_line(run(base + "--part box " + ok_faces + " --save '" + (s.dir / "x.gltf").string() + "'"),
                  "would interpenetrate 'block'");
  EXPECT_FALSE(fs::exists(s.dir / "x.gltf"));
  fs::remove_all(s.dir);
}

// `ofs turn`: exact face-flush turning (src/core/flush_turn.h) for scripts: prints the turn as
// JSON and, with --save, writes the scene with the part turned.
#include <fstream>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"
#include "src/core/flush_turn.h"

namespace ofs::cli {
namespace {

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::uint32_t face_index(const std::string& option, const std::string& text) {
  try {
    std::size_t used = 0;
    const long v = std::stol(text, &used);
    if (used != text.size() || v < 0 || v > 0xffffffffL) throw std::invalid_argument("");
    return static_cast<std::uint32_t>(v);
  } catch (const std::exception&) {
    throw Error(option + ": '" + text + "' is not a face index (a whole number >= 0)");
  }
}

int run_turn(const std::vector<std::string>& argv) {
  Args args(argv, {"--part", "--face", "--onto", "--save", "--json", "--tolerance", "--deflection"}, {});
  const std::string usage =
      "turn SCENE --part NAME --face F --onto PART:FACE [--save OUT] [--json FILE] "
      "[--tolerance L] [--deflection L]";
  args.expect_positional(1, usage);
  for (const char* required : {"--part", "--face", "--onto"})
    if (!args.get(required)) throw Error(std::string(required) + " is required (" + usage + ")");
  const std::uint32_t face = face_index("--face", *args.get("--face"));
  const std::string onto = *args.get("--onto");
  const std::size_t colon = onto.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw Error("--onto: '" + onto + "' is not PART:FACE (a part's name, a colon, a face index)");
  const std::uint32_t onto_face = face_index("--onto", onto.substr(colon + 1));
  parse_tolerance_option(args.get("--tolerance"));  // a bad value fails before the load
  Scene scene = load_scene(args.positional()[0], load_options_for(args.get("--deflection")));
  const double tolerance = tolerance_for(scene, args.get("--tolerance"));
  const std::size_t part = scene.part_index(*args.get("--part"));
  const std::size_t target = scene.part_index(onto.substr(0, colon));
  if (onto_face >= scene.parts[target].mesh.triangles.size())
    throw Error("--onto: part '" + scene.parts[target].name + "' has no face " + std::to_string(onto_face) +
                " (it has " + std::to_string(scene.parts[target].mesh.triangles.size()) + ")");
  const FlushTurn t = flush_turn(scene, part, face, scene.parts[target].first_face + onto_face, tolerance);

  nlohmann::json out;
  out["scene"] = args.positional()[0];
  out["part"] = scene.parts[part].name;
  out["face"] = face;
  out["onto"] = {{"part", scene.parts[target].name}, {"face", onto_face}};
  out["tolerance"] = tolerance;
  out["pivot"] = vec(t.pivot);
  out["angle_deg"] = t.angle_deg;
  out["rotation"] = {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};  // glTF's order: x, y, z, w
  out["translation"] = vec(t.translation - scene.parts[part].translation);
  out["flatness"] = t.flatness;
  out["relation"] = "contact";
  if (auto save = args.get("--save")) {
    scene.parts[part].transform = t.transform;
    scene.parts[part].translation = t.translation;
    save_scene(scene, *save);
  }
  write_json_result(args.get("--json"), out);
  return 0;
}

}  // namespace

OFS_COMMAND("turn",
            "turn SCENE --part NAME --face F --onto PART:FACE [--save OUT] [--json FILE] [--tolerance LENGTH] "
            "[--deflection LENGTH]",
            run_turn);

}  // namespace ofs::cli

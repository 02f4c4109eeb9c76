// ofs info SCENE [--json]: what a scene holds: parts (name, triangles, world bounds at the
// current pose, closed, manifold, degenerate triangles, first face id), cameras and notes.
// JSON schema: {"scene": S, "parts": [{"name", "triangles", "bounds": {"min": [x,y,z],
// "max": [x,y,z]}, "closed", "manifold", "degenerate_triangles", "first_face"}],
// "cameras": [{"name", "eye", "target", "up", "fov_deg"}], "tolerance": {"length", "from"},
// "deflection": metres or null, "notes": [strings]}. A CAD file's parts are named after its
// products (geometry/io/cad_load.h); --deflection LENGTH sets its tessellation.
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "geometry/io/scene_io.h"
#include "src/cli/cli_common.h"
#include "src/cli/command.h"

namespace ofs::cli {
namespace {

constexpr const char* kUsage = "info SCENE [--json] [--tolerance LENGTH] [--deflection LENGTH]";

nlohmann::ordered_json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string text(const glm::dvec3& v) {
  std::ostringstream s;
  s << std::setprecision(6) << "(" << v.x << ", " << v.y << ", " << v.z << ")";
  return s.str();
}

int run_info(const std::vector<std::string>& argv) {
  Args args(argv, {"--tolerance", "--deflection"}, {"--json"});
  args.expect_positional(1, kUsage);
  parse_tolerance_option(args.get("--tolerance"));
  const LoadOptions load = load_options_for(args.get("--deflection"));
  const Scene scene = load_scene(args.positional()[0], load);
  // The contact tolerance commands use on this scene (geometry/tolerance.h), and its source.
  const double tol = tolerance_for(scene, args.get("--tolerance"));
  const char* tol_from = args.get("--tolerance") ? "--tolerance"
                         : scene.deflection > 0  ? "tessellation deflection"
                         : scene.float32_data    ? "4 float32 ulps of the largest coordinate"
                                                 : "exact data";
  if (args.has("--json")) {
    nlohmann::ordered_json j;
    j["scene"] = scene.source;
    j["parts"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < scene.parts.size(); ++i) {
      const Part& p = scene.parts[i];
      const Bounds b = scene.part_bounds(i);
      j["parts"].push_back({{"name", p.name},
                            {"triangles", p.triangle_count()},
                            {"bounds", {{"min", vec(b.min)}, {"max", vec(b.max)}}},
                            {"closed", p.info.closed},
                            {"manifold", p.info.manifold},
                            {"degenerate_triangles", p.info.degenerate_triangles},
                            {"first_face", p.first_face}});
    }
    j["cameras"] = nlohmann::ordered_json::array();
    for (const Camera& c : scene.cameras)
      j["cameras"].push_back({{"name", c.name},
                              {"eye", vec(c.eye)},
                              {"target", vec(c.target)},
                              {"up", vec(c.up)},
                              {"fov_deg", c.fov_deg}});
    j["tolerance"] = {{"length", tol}, {"from", tol_from}};
    // CAD imports: the tessellation's chordal deflection (m); null for other sources.
    j["deflection"] = scene.deflection > 0 ? nlohmann::ordered_json(scene.deflection) : nlohmann::ordered_json();
    j["notes"] = scene.notes;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << scene.source << ": " << scene.parts.size() << " parts, " << scene.face_count() << " triangles\n";
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    const Part& p = scene.parts[i];
    const Bounds b = scene.part_bounds(i);
    std::cout << "  part '" << p.name << "': " << p.triangle_count() << " triangles (faces " << p.first_face << ".."
              << p.first_face + p.triangle_count() - (p.triangle_count() ? 1 : 0) << "), bounds " << text(b.min)
              << " - " << text(b.max) << ", " << (p.info.closed ? "closed" : "open") << ", "
              << (p.info.manifold ? "manifold" : "not manifold");
    if (p.info.degenerate_triangles) std::cout << ", " << p.info.degenerate_triangles << " degenerate";
    std::cout << "\n";
  }
  std::cout << "  contact tolerance: " << tol << " m (" << tol_from << ")\n";
  if (scene.deflection > 0) std::cout << "  tessellation deflection: " << scene.deflection << " m\n";
  for (const Camera& c : scene.cameras)
    std::cout << "  camera '" << c.name << "': eye " << text(c.eye) << " target " << text(c.target) << " up "
              << text(c.up) << " fov " << c.fov_deg << " deg\n";
  for (const std::string& n : scene.notes) std::cout << "  note: " << n << "\n";
  return 0;
}

}  // namespace

OFS_COMMAND("info", kUsage, run_info);

}  // namespace ofs::cli

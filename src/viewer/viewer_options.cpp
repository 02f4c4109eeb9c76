// Command-line parsing for ofs-viewer.
#include "src/viewer/viewer_options.h"

#include "geometry/error.h"
#include "src/cli/cli_common.h"

namespace ofs::viewer {

const char* viewer_usage() {
  return "usage: ofs-viewer [SCENE] [--size WxH] [--camera \"eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG\"]\n"
         "                  [--technique ofs|visible|mouse-ray|view-plane|axis:XZ] [--collision exact|framebuffer]\n"
         "                  [--screenshot FILE] [--four-view] [--deflection LENGTH] [--tolerance LENGTH]\n"
         "                  [--keep-clearance LENGTH] [--mates on|off] [--step-budget N|off] [--timings FILE]\n"
         "  SCENE: builtin:NAME, .gltf, .glb, .stl, .obj, .off, .ply, .step, .stp, .iges, .igs or .brep\n"
         "         (default builtin:chair-assembly); --deflection: CAD tessellation in metres;\n"
         "         --tolerance: contact tolerance in metres (default: from the data);\n"
         "         --keep-clearance: OFS drags (exact collision) keep this distance from every part;\n"
         "         --step-budget: exact work units after which a drag step's guidance stops and goes on\n"
         "         at the next frame (default 150000; off: never);\n"
         "         --timings: record the viewer's own frame, grab and drag-frame times and write them\n"
         "         as JSON to FILE at exit (views re-rendered every frame outside drags; format:\n"
         "         benchmarks/report.py)\n"
         "  keys: 1-5 technique, Tab four-view, F frame, G ride-along, M mates, R/Shift+R/E rotate, T flush turn,\n"
         "        P parts panel, H hide, Shift+H isolate, Alt+H show all, C section (hold: X/Y/Z/V, wheel),\n"
         "        X X-ray, L edges, D measure (Ctrl+click: part distance),\n"
         "        Ctrl+Z/Y undo/redo, Ctrl+S save, Ctrl+Shift+S save as, Ctrl+O open, F12 screenshot, Ctrl+Q quit\n";
}

ViewerOptions parse_viewer_options(int argc, const char* const* argv) {
  ViewerOptions o;
  bool have_scene = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--size") {
      const std::string v = value();
      try {
        o.size = parse_size(v);
      } catch (const Error& e) {
        throw Error("--size: " + std::string(e.what()));
      }
    } else if (a == "--camera") {
      o.camera = cli::parse_camera_option(value());
    } else if (a == "--technique") {
      const std::string v = value();
      try {
        o.technique = parse_technique(v);
      } catch (const Error& e) {
        throw Error("--technique: " + std::string(e.what()));
      }
    } else if (a == "--collision") {
      const std::string v = value();
      try {
        o.collision = parse_collision(v);
      } catch (const Error& e) {
        throw Error("--collision: " + std::string(e.what()));
      }
    } else if (a == "--screenshot") {
      o.screenshot = value();
      if (o.screenshot.empty()) throw Error("--screenshot: the file name is empty");
    } else if (a == "--timings") {
      o.timings = value();
      if (o.timings.empty()) throw Error("--timings: the file name is empty");
    } else if (a == "--tolerance") {
      o.tolerance = cli::parse_tolerance_option(value());
    } else if (a == "--keep-clearance") {
      o.keep_clearance = *cli::parse_length_option("--keep-clearance", value());
    } else if (a == "--mates") {
      const std::string v = value();
      if (v != "on" && v != "off") throw Error("--mates: '" + v + "' is not on or off");
      o.mates = v == "on";
    } else if (a == "--step-budget") {
      o.step_budget = cli::parse_step_budget_option(value());
    } else if (a == "--deflection") {
      o.load = cli::load_options_for(value());
    } else if (a == "--four-view") {
      o.four_view = true;
    } else if (a.size() > 1 && a[0] == '-') {
      throw Error("unknown option '" + a + "' (see --help)");
    } else {
      if (have_scene) throw Error("'" + a + "': only one SCENE can be opened (already '" + o.scene + "')");
      o.scene = a;
      have_scene = true;
    }
  }
  return o;
}

}  // namespace ofs::viewer

// ViewerOptions: what `ofs-viewer` was asked to open and how (scene, window size, camera,
// technique, screenshot file), parsed from the command line.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "geometry/camera.h"
#include "geometry/io/scene_io.h"
#include "src/core/technique.h"

namespace ofs::viewer {

struct ViewerOptions {
  std::string scene = "builtin:chair-assembly";
  Viewport size{1280, 800};      // window (= single view) size in pixels
  std::optional<Camera> camera;  // --camera: the perspective view's camera
  Technique technique;           // --technique (default ofs)
  CollisionCheck collision = CollisionCheck::Exact;
  std::string screenshot = "ofs-viewer-screenshot.png";  // where F12 writes
  std::string timings;                       // --timings FILE: the viewer's own timings, JSON, written at exit
  bool four_view = false;                    // --four-view: start in the four-view layout
  LoadOptions load;                          // --deflection LENGTH: CAD tessellation (every file opened)
  std::optional<double> tolerance;           // --tolerance LENGTH: the contact tolerance (else the data's)
  double keep_clearance = 0.0;               // --keep-clearance LENGTH: stop at clearance C (0: contact)
  bool mates = true;                         // --mates on|off: drags keep to recorded mates (the M key)
  std::optional<std::uint64_t> step_budget;  // --step-budget N|off: a drag step's work budget (else the default)
  bool help = false;
};

// The usage text (several lines).
const char* viewer_usage();

// Parses argv (argv[0] is the program). Options: [SCENE] --size WxH --camera "eye=.. target=..
// up=.. fov=.." --technique T --collision exact|framebuffer --screenshot FILE --four-view
// --deflection LENGTH --tolerance LENGTH --keep-clearance LENGTH --mates on|off --step-budget N|off
// --timings FILE --help.
// Throws ofs::Error with one line naming the bad argument (unknown option, missing value,
// malformed size / camera / technique, a second SCENE). Safe on untrusted input.
ViewerOptions parse_viewer_options(int argc, const char* const* argv);

}  // namespace ofs::viewer

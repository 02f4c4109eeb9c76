// Helpers the CLI's sub-commands share: the view a command renders or drags in (the
// --camera / --size options or the scene's default) with a depth range fitted to the scene.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "geometry/camera.h"
#include "geometry/io/scene_io.h"
#include "geometry/scene.h"

namespace ofs::cli {

// The viewport from a --size value ("WxH"), or 800x600 when absent.
// Throws ofs::Error("--size: ...") naming the text if malformed.
Viewport viewport_for(const std::optional<std::string>& size_opt);

// The camera a command uses:
//   1. --camera "eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG" when given (parse_camera); a
//      malformed or degenerate value throws ofs::Error whose line starts with "--camera: ";
//   2. else the scene's first camera (glTF), validated (throws naming the scene source);
//   3. else auto_camera around the scene's bounds (azimuth 30 deg, elevation 30 deg, fitting
//      the bounding sphere in `vp`).
// In every case znear/zfar are then set by fit_depth_range (the file's or the option's own
// clip distances are replaced), so that depth precision follows the scene, not the file.
Camera camera_for(const Scene& scene, const std::optional<std::string>& camera_opt, const Viewport& vp);

// The --camera value parsed on its own (nothing when absent), so that a command can reject a
// malformed option before loading a large scene. Throws ofs::Error("--camera: ...").
std::optional<Camera> parse_camera_option(const std::optional<std::string>& camera_opt);
// camera_for with an already parsed --camera (the same rules 1-3 and depth-range fitting).
Camera camera_for_parsed(const Scene& scene, const std::optional<Camera>& camera, const Viewport& vp);

// Sets camera.znear / zfar from the scene's world bounds at the current pose. With dmin / dmax
// the smallest / largest eye depth of the bounds' 8 corners and r the bounds' radius:
//   zfar  = max(dmax, 0) + 2 r                 (room for parts dragged away from the eye)
//   znear = max(min(dmin - r, dmin / 2), zfar * 1e-4)
//           (room for parts popped toward the eye; never below 1e-4 of zfar, which also
//            covers an eye inside the scene, where dmin <= 0)
// An empty scene leaves the camera unchanged. O(1) after Scene::bounds() (O(vertices)).
void fit_depth_range(Camera& camera, const Scene& scene);

// The contact tolerance a command uses: --tolerance LENGTH (metres, >= 0, finite) when given,
// else default_tolerance(scene) (geometry/tolerance.h). Throws ofs::Error("--tolerance: ...")
// naming the text when it is not such a length.
double tolerance_for(const Scene& scene, const std::optional<std::string>& tolerance_opt);
// A command's JSON result: indented, to `json_file` (its --json FILE) when given, else to stdout.
// Throws ofs::Error("FILE: cannot write") when the file cannot be written.
void write_json_result(const std::optional<std::string>& json_file, const nlohmann::json& out);

// A length option (metres, finite, >= 0) parsed: nothing when absent; throws
// ofs::Error("FLAG: ...") naming the text when it is not such a length.
std::optional<double> parse_length_option(const std::string& flag, const std::optional<std::string>& text);
// --step-budget: a whole number of exact work units, 1 or more (DragOptions::step_work_budget),
// or "off" (0: no budget). Throws ofs::Error("--step-budget: ...") naming the text otherwise.
std::uint64_t parse_step_budget_option(const std::string& text);
// The --tolerance value parsed on its own (nothing when absent), to reject it before loading.
std::optional<double> parse_tolerance_option(const std::optional<std::string>& tolerance_opt);

// The load options from --deflection LENGTH (the CAD tessellation's chordal deflection in
// metres: finite, > 0; absent: the default, 0.001 x the model's diagonal; see
// geometry/io/cad_load.h). Throws ofs::Error("--deflection: ...") naming the text when malformed.
LoadOptions load_options_for(const std::optional<std::string>& deflection_opt);

}  // namespace ofs::cli

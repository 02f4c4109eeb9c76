// Shared CLI helpers: viewport and camera from options or the scene's default view.
#include "src/cli/cli_common.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "geometry/error.h"
#include "geometry/tolerance.h"

namespace ofs::cli {

Viewport viewport_for(const std::optional<std::string>& size_opt) {
  return size_opt ? parse_size(*size_opt) : Viewport{};
}

void fit_depth_range(Camera& camera, const Scene& scene) {
  Bounds b = scene.bounds();
  if (b.empty) return;
  double r = b.radius();
  if (!(r > 0.0)) r = std::max(1e-3, 1e-3 * glm::length(b.center() - camera.eye));
  double dmin = 1e300, dmax = -1e300;
  for (int c = 0; c < 8; ++c) {
    glm::dvec3 p{c & 1 ? b.max.x : b.min.x, c & 2 ? b.max.y : b.min.y, c & 4 ? b.max.z : b.min.z};
    double d = camera.eye_depth(p);
    dmin = std::min(dmin, d), dmax = std::max(dmax, d);
  }
  camera.zfar = std::max(dmax, 0.0) + 2.0 * r;
  camera.znear = std::max(std::min(dmin - r, dmin * 0.5), camera.zfar * 1e-4);
}

std::optional<Camera> parse_camera_option(const std::optional<std::string>& camera_opt) {
  if (!camera_opt) return std::nullopt;
  try {
    return parse_camera(*camera_opt);
  } catch (const Error& e) {
    std::string m = e.what();
    if (m.rfind("--camera", 0) != 0) m = "--camera: " + m;
    throw Error(m);
  }
}

Camera camera_for(const Scene& scene, const std::optional<std::string>& camera_opt, const Viewport& vp) {
  return camera_for_parsed(scene, parse_camera_option(camera_opt), vp);
}

Camera camera_for_parsed(const Scene& scene, const std::optional<Camera>& camera, const Viewport& vp) {
  Camera cam;
  if (camera) {
    cam = *camera;
  } else if (!scene.cameras.empty()) {
    cam = scene.cameras.front();
    try {
      cam.validate();
    } catch (const Error& e) {
      throw Error(scene.source + ": camera '" + cam.name + "' cannot be used: " + e.what());
    }
  } else {
    Bounds b = scene.bounds();
    cam = auto_camera(b.empty ? glm::dvec3(0.0) : b.center(), b.radius(), vp);
  }
  fit_depth_range(cam, scene);
  return cam;
}

void write_json_result(const std::optional<std::string>& json_file, const nlohmann::json& out) {
  const std::string text = out.dump(1) + "\n";
  if (const auto& json = json_file) {
    std::ofstream f(*json);
    if (!f || !(f << text)) throw Error(*json + ": cannot write");
  } else {
    std::cout << text;
  }
}

std::uint64_t parse_step_budget_option(const std::string& text) {
  if (text == "off") return 0;
  try {
    std::size_t used = 0;
    const unsigned long long n = std::stoull(text, &used);
    if (used == text.size() && n >= 1 && text[0] != '-' && text[0] != '+') return n;
  } catch (const std::exception&) {
  }
  throw Error("--step-budget: '" + text + "' is not a whole number of work units (1 or more) or off");
}

std::optional<double> parse_length_option(const std::string& flag, const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  double v = 0.0;
  try {
    std::size_t used = 0;
    v = std::stod(*text, &used);
    if (used != text->size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw Error(flag + ": '" + *text + "' is not a length (a number of metres >= 0)");
  }
  if (!(v >= 0.0) || !std::isfinite(v)) throw Error(flag + ": '" + *text + "' must be a finite length >= 0");
  return v;
}

std::optional<double> parse_tolerance_option(const std::optional<std::string>& tolerance_opt) {
  return parse_length_option("--tolerance", tolerance_opt);
}

double tolerance_for(const Scene& scene, const std::optional<std::string>& tolerance_opt) {
  if (auto v = parse_tolerance_option(tolerance_opt)) return *v;
  return default_tolerance(scene);
}

LoadOptions load_options_for(const std::optional<std::string>& deflection_opt) {
  LoadOptions o;
  if (!deflection_opt) return o;
  try {
    std::size_t used = 0;
    o.deflection = std::stod(*deflection_opt, &used);
    if (used != deflection_opt->size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw Error("--deflection: '" + *deflection_opt + "' is not a length (a number of metres > 0)");
  }
  if (!(o.deflection > 0.0) || !std::isfinite(o.deflection))
    throw Error("--deflection: '" + *deflection_opt + "' must be a finite length > 0 (metres)");
  return o;
}

}  // namespace ofs::cli

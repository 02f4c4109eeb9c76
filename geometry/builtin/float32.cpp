// Float-authored generated scenes: float32 rounding and the loader's finishing steps.
#include "geometry/builtin/float32.h"

#include "geometry/mesh_topology.h"

namespace ofs {

// Through a volatile store: GCC 12 at -O2 folded the plain cast pair away (a loop then kept
// the doubles), which a test caught.
double to_float32(double v) {
  volatile float f = static_cast<float>(v);
  return static_cast<double>(f);
}

glm::dvec3 to_float32(const glm::dvec3& v) { return {to_float32(v.x), to_float32(v.y), to_float32(v.z)}; }

void finish_float32_scene(Scene& s, std::optional<Camera> camera) {
  s.float32_data = true;
  for (Part& p : s.parts) p.info = compute_mesh_info(p.mesh);
  s.finalize();
  Camera cam = camera ? *camera : auto_camera(s.bounds().center(), s.bounds().radius(), Viewport{800, 600}, 45.0);
  cam.name = "default";
  s.cameras.push_back(cam);
}

}  // namespace ofs

// default_tolerance: the contact tolerance a scene's data supports (geometry/tolerance.h).
#include "geometry/tolerance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ofs {

double float32_ulp(double x) {
  const float f = static_cast<float>(std::min(std::abs(x), 3.0e38));
  return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity())) - static_cast<double>(f);
}

double default_tolerance(const Scene& scene) {
  double eps = 0.0;
  if (scene.float32_data) {
    double c = 0.0;
    for (const Part& p : scene.parts)
      for (std::size_t i = 0; i < p.mesh.vertices.size(); ++i) {
        const glm::dvec3 w = p.world_vertex(i);
        c = std::max({c, std::abs(w.x), std::abs(w.y), std::abs(w.z)});
      }
    eps = 4.0 * float32_ulp(c);
  }
  return std::max(eps, scene.deflection);
}

}  // namespace ofs

// Curved benchmark scenes (geometry/builtin/curved.h).
#include "geometry/builtin/curved.h"

#include <algorithm>
#include <cmath>

#include "geometry/builtin/float32.h"
#include "geometry/error.h"
#include "geometry/mesh_builders.h"

namespace ofs {
namespace {

constexpr double kPi = 3.14159265358979323846;

void add_part(Scene& s, const std::string& name, Mesh mesh, const glm::dvec3& at) {
  Part p;
  p.name = name;
  for (glm::dvec3& v : mesh.vertices) v = to_float32(v + at);
  p.mesh = std::move(mesh);
  s.parts.push_back(std::move(p));
}

// Appends triangle (a, b, c), reversed when its normal points against `out`.
void add_oriented(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, const glm::dvec3& out) {
  const glm::dvec3 n = glm::cross(m.vertices[b] - m.vertices[a], m.vertices[c] - m.vertices[a]);
  if (glm::dot(n, out) < 0.0) std::swap(b, c);
  m.triangles.emplace_back(a, b, c);
}

Mesh terrain_mesh(int n) {
  Mesh m;
  auto top = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -1.0 + 2.0 * i / n, z = -1.0 + 2.0 * j / n;
      m.vertices.emplace_back(x, terrain_height(x, z), z);
    }
  const glm::dvec3 up(0, 1, 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      add_oriented(m, top(i, j), top(i, j + 1), top(i + 1, j), up);
      add_oriented(m, top(i + 1, j), top(i, j + 1), top(i + 1, j + 1), up);
    }
  // The boundary ring of the top (i, j) in order, with a bottom vertex under each.
  std::vector<std::pair<int, int>> ring;
  for (int i = 0; i < n; ++i) ring.emplace_back(i, 0);
  for (int j = 0; j < n; ++j) ring.emplace_back(n, j);
  for (int i = n; i > 0; --i) ring.emplace_back(i, n);
  for (int j = n; j > 0; --j) ring.emplace_back(0, j);
  const std::uint32_t base = static_cast<std::uint32_t>(m.vertices.size());
  for (const auto& [i, j] : ring) {
    const glm::dvec3 t = m.vertices[top(i, j)];
    m.vertices.emplace_back(t.x, -0.2, t.z);
  }
  const std::uint32_t centre = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0.0, -0.2, 0.0);
  const std::size_t k = ring.size();
  for (std::size_t a = 0; a < k; ++a) {
    const std::size_t b = (a + 1) % k;
    const std::uint32_t ta = top(ring[a].first, ring[a].second), tb = top(ring[b].first, ring[b].second);
    const std::uint32_t ba = base + static_cast<std::uint32_t>(a), bb = base + static_cast<std::uint32_t>(b);
    const glm::dvec3 mid = 0.5 * (m.vertices[ta] + m.vertices[tb]);
    const glm::dvec3 out(mid.x, 0.0, mid.z);  // away from the slab's vertical axis
    add_oriented(m, ta, ba, tb, out);
    add_oriented(m, tb, ba, bb, out);
    add_oriented(m, centre, bb, ba, glm::dvec3(0, -1, 0));
  }
  return m;
}

Mesh ball_mesh(double r, int triangles) {
  // 2 s (rings - 1) triangles with s ~ 1.8 rings.
  const int rings = std::max(4, static_cast<int>(std::lround(std::sqrt(triangles / 3.6))));
  const int s = std::max(8, static_cast<int>(std::lround(triangles / (2.0 * (rings - 1)))));
  std::vector<glm::dvec2> profile;
  for (int k = 0; k <= rings; ++k) {
    const double th = kPi * k / rings;
    profile.emplace_back(k == 0 || k == rings ? 0.0 : r * std::sin(th), -r * std::cos(th));
  }
  return make_lathe(profile, unit_circle(s, 0.37 / s));
}

Camera view(const glm::dvec3& eye, const glm::dvec3& target) {
  Camera cam;
  cam.eye = eye, cam.target = target, cam.fov_deg = 45.0, cam.name = "default";
  return cam;
}

}  // namespace

double terrain_height(double x, double z) {
  return 0.035 * std::sin(2.0 * kPi * x / 0.6 + 0.3) * std::cos(2.0 * kPi * z / 0.45) +
         0.02 * std::sin(2.0 * kPi * (x + 0.7 * z) / 0.35);
}

Scene make_terrain_scene(int grid, const std::string& mover, int mover_triangles) {
  if (grid < 2) throw Error("terrain scene: the grid needs at least 2 cells a side");
  if (mover_triangles < 64) throw Error("terrain scene: the mover needs at least 64 triangles");
  Scene s;
  s.source = "generated:terrain";
  add_part(s, "terrain", terrain_mesh(grid), glm::dvec3(0.0));
  Mesh m;
  if (mover == "ball") {
    m = ball_mesh(0.1, mover_triangles);
  } else if (mover == "torus") {
    const int seg = std::max(8, static_cast<int>(std::lround(std::sqrt(mover_triangles / 2.0))));
    m = make_torus(0.1, 0.035, seg, seg);
  } else {
    throw Error("terrain scene: unknown mover '" + mover + "' (known: ball, torus)");
  }
  // 1 cm above the highest terrain point under the mover's footprint.
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const glm::dvec3& v : m.vertices) lo = std::min(lo, v.y);
  double ground = -HUGE_VAL;
  for (const glm::dvec3& v : m.vertices) {
    hi = std::max(hi, v.y);
    ground = std::max(ground, terrain_height(-0.6 + v.x, v.z) + 0.003);  // (the grid's chords lie below)
  }
  add_part(s, "mover", m, glm::dvec3(-0.6, ground - lo + 0.01, 0.0));
  finish_float32_scene(s, view({0.0, 1.3, 1.6}, {0.0, 0.0, 0.0}));
  return s;
}

glm::dvec3 channel_point(double deg) {
  const double a = deg * kPi / 180.0;
  return {0.5 * std::cos(a), 0.0, 0.5 * std::sin(a)};
}

Scene make_channel_scene() {
  Scene s;
  s.source = "generated:channel";
  add_part(s, "floor", make_box({-0.1, -0.02, -0.1}, {1.1 - 0.5, 0.0, 1.1 - 0.5}), glm::dvec3(0.0));
  auto wall = [](double radius) {
    std::vector<glm::dvec3> path;
    for (int k = 0; k <= 192; ++k) {
      const double a = 0.5 * kPi * k / 192.0;
      path.emplace_back(radius * std::cos(a), 0.0, radius * std::sin(a));
    }
    // Section in (u, v): u along the up hint (y), v = u x tangent (radial); 4 cm high, 1 cm thick.
    return make_sweep({{0.0, -0.005}, {0.04, -0.005}, {0.04, 0.005}, {0.0, 0.005}}, path, {0, 1, 0});
  };
  // Walls' inner faces 0.034 from the centre line: 4 mm of clearance to a ball of radius 0.03.
  add_part(s, "wall-inner", wall(0.5 - 0.034 - 0.005), glm::dvec3(0.0));
  add_part(s, "wall-outer", wall(0.5 + 0.034 + 0.005), glm::dvec3(0.0));
  add_part(s, "ball", ball_mesh(0.03, 4480), channel_point(0.0) + glm::dvec3(0.0, 0.03, 0.0));
  finish_float32_scene(s, view({0.55, 0.6, 0.55}, {0.3, 0.0, 0.3}));
  return s;
}

}  // namespace ofs

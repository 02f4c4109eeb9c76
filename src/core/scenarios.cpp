// The paper's scenarios (see scenarios.h).
#include "src/core/scenarios.h"

#include <algorithm>
#include <cmath>

#include "geometry/builtin/params.h"
#include "geometry/builtin/scenes.h"
#include "geometry/mesh_builders.h"
#include "geometry/raycast.h"

namespace ofs {

Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, double fov_deg) {
  Camera c;
  c.eye = eye, c.target = target, c.up = {0, 1, 0}, c.fov_deg = fov_deg;
  const double d = glm::length(target - eye);
  c.znear = d * 0.01, c.zfar = d * 10.0;
  return c;
}

glm::dvec2 pixel_of(const Camera& camera, const Viewport& vp, const glm::dvec3& world) {
  const glm::dvec3 p = camera.project(vp, world);
  return {std::floor(p.x), std::floor(p.y)};
}

std::optional<glm::dvec3> seen_point(const Scene& scene, std::size_t part, const Camera& camera, const Viewport& vp,
                                     std::size_t stride) {
  const Part& p = scene.parts[part];
  for (std::size_t k = 0; k < p.triangle_count(); k += std::max<std::size_t>(stride, 1)) {
    const glm::uvec3 t = p.mesh.triangles[k];
    const glm::dvec3 c = (p.world_vertex(t.x) + p.world_vertex(t.y) + p.world_vertex(t.z)) / 3.0;
    if (auto hit = raycast_part(scene, part, camera.ray(vp, pixel_of(camera, vp, c) + glm::dvec2(0.5))))
      return hit->point;
  }
  return std::nullopt;
}

namespace {

Bounds bounds_at(const Scene& s, std::size_t part, const glm::dvec3& t) {
  Scene c = s;
  c.parts[part].translation = t;
  return c.part_bounds(part);
}

// The bolt views of tests/test_drag_bolt.cpp: `tilt_deg` off the hole's axis, toward +z.
Camera bolt_camera(double tilt_deg) {
  using namespace builtin;
  const double t = glm::radians(tilt_deg), dist = 0.16;
  Camera c =
      look_at({0.0, kPlateThickness + dist * std::cos(t), dist * std::sin(t)}, {0.0, kPlateThickness, 0.0}, 30.0);
  if (tilt_deg == 0.0) c.up = {0, 0, -1};
  return c;
}

std::vector<Scenario> make_scenarios() {
  using namespace builtin;
  std::vector<Scenario> v;
  const double s04 = snap_to_grid(0.4), s08 = snap_to_grid(0.8);
  v.push_back({"fig1-blocks", "Figure 1: P grabbed on its front face, moved off s onto t",
               [] { return make_builtin_scene("blocks"); }, "P",
               [](const Scene&) {
                 return look_at({2.4, 6.4, 4.8}, {0.0, 0.6, 0.0}, 25.0);
               },
               [](const Scene&) {
                 return std::vector<glm::dvec3>{{0.4, 1.0, 0.2}, {-0.45, 1.0, 0.2}};
               },
               [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == s04 - s08 && r == Relation::Contact;
               }});
  v.push_back({"fig2-blocks-slide", "Figure 2: P slides on s while it overlaps s, then lands on t",
               [] { return make_builtin_scene("blocks"); }, "P",
               [](const Scene&) {
                 return look_at({0, 3, 3}, {0, 0.6, 0});
               },
               [](const Scene&) {
                 return std::vector<glm::dvec3>{{0.4, 1.2, 0.0}, {-0.6, 1.2, 0.0}};
               },
               [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == s04 - s08 && r == Relation::Contact;
               }});
  v.push_back({"fig3-chair-under-table", "Figure 3: the chair slid under the table",
               [] { return make_builtin_scene("chair-table"); }, "chair",
               [](const Scene&) {
                 return look_at({0.0, 3.3, 2.1}, {0.0, 0.35, 0.0});
               },
               [](const Scene& s) {
                 const double z = s.parts[s.part_index("chair")].transform[3].z + 0.21;
                 return std::vector<glm::dvec3>{{0.0, 0.6, z}, {0.0, 0.6, z - 0.95}};
               },
               [](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 const Bounds c = bounds_at(s, p, t), tb = s.part_bounds(s.part_index("table"));
                 return t.y == 0.0 && r == Relation::Contact && c.min.x >= tb.min.x && c.max.x <= tb.max.x &&
                        c.min.z >= tb.min.z && c.max.z <= tb.max.z && c.max.y < snap_to_grid(0.72);
               }});
  v.push_back({"fig5-step", "Figure 5: T slides to S and pops onto its top s1",
               [] { return make_builtin_scene("step"); }, "T", [](const Scene& s) { return s.cameras.at(0); },
               [](const Scene&) {
                 return std::vector<glm::dvec3>{{-0.8, 0.4, 0.0}, {0.4, 0.4, 0.0}};
               },
               [](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == snap_to_grid(0.3) && r == Relation::Contact;
               }});
  for (double tilt : {0.0, 35.0, 60.0}) {
    const glm::dvec3 seated{kHoleX - kBoltStartX, -kShaftLength, kHoleZ - kBoltStartZ};
    const double head_top = kBoltStartY + kShaftLength + kHeadHeight;
    v.push_back({"bolt-" + std::to_string(int(tilt)) + "deg",
                 "the zero-clearance bolt into its hole, " + std::to_string(int(tilt)) + " deg off the axis",
                 [] { return make_builtin_scene("bolt-plate"); }, "bolt",
                 [tilt](const Scene&) { return bolt_camera(tilt); },
                 [=](const Scene&) {
                   // Press on the head's top, bring it over the hole, then (oblique views) down
                   // on screen to where the seated head shows.
                   std::vector<glm::dvec3> p{{kBoltStartX, head_top, kBoltStartZ}, {kHoleX, head_top, kHoleZ}};
                   if (tilt != 0.0) p.push_back({kHoleX, head_top - kShaftLength, kHoleZ});
                   return p;
                 },
                 [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                   return glm::length(t - seated) <= 1e-9 && r == Relation::Contact;
                 }});
  }
  // Chair assembly: the post onto the base's column; then (post placed) the seat onto the post.
  auto post_target = [](const Scene& s) {
    const std::size_t p = s.part_index("post");
    const Bounds pb = s.part_bounds(p), base = s.part_bounds(s.part_index("base"));
    return glm::dvec3(base.center().x - pb.center().x, base.max.y - pb.min.y, base.center().z - pb.center().z);
  };
  auto on_top_of = [](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r, const Bounds& below) {
    const Bounds b = bounds_at(s, p, t);
    const double dx = b.center().x - below.center().x, dz = b.center().z - below.center().z;
    return r == Relation::Contact && b.min.y == below.max.y && std::sqrt(dx * dx + dz * dz) <= 0.005;
  };
  v.push_back({"assembly-post-onto-base", "Figure 8: the post onto the base's column",
               [] { return make_builtin_scene("chair-assembly"); }, "post",
               [](const Scene& s) { return s.cameras.at(0); },
               [=](const Scene& s) {
                 const Bounds pb = s.part_bounds(s.part_index("post"));
                 const glm::dvec3 top{pb.center().x, pb.max.y, pb.center().z};
                 return std::vector<glm::dvec3>{top, top + post_target(s)};
               },
               [=](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 return on_top_of(s, p, t, r, s.part_bounds(s.part_index("base")));
               }});
  v.push_back({"assembly-seat-onto-post", "Figure 8: the seat onto the post",
               [=] {
                 Scene s = make_builtin_scene("chair-assembly");
                 s.parts[s.part_index("post")].translation = post_target(s);
                 return s;
               },
               "seat", [](const Scene& s) { return s.cameras.at(0); },
               [](const Scene& s) {
                 const Bounds sb = s.part_bounds(s.part_index("seat")), pb = s.part_bounds(s.part_index("post"));
                 const glm::dvec3 top{sb.center().x, sb.max.y, sb.center().z};
                 const glm::dvec3 goal{pb.center().x, pb.max.y + (sb.max.y - sb.min.y), pb.center().z};
                 return std::vector<glm::dvec3>{top, goal};
               },
               [=](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 return on_top_of(s, p, t, r, s.part_bounds(s.part_index("post")));
               }});
  return v;
}

}  // namespace

const std::vector<Scenario>& paper_scenarios() {
  static const std::vector<Scenario> all = make_scenarios();
  return all;
}

std::vector<glm::dvec2> scenario_pixels(const Scenario& s, const Scene& scene, const Camera& camera,
                                        const Viewport& vp) {
  std::vector<glm::dvec2> out;
  for (const glm::dvec3& w : s.path_world(scene)) out.push_back(pixel_of(camera, vp, w));
  return out;
}

}  // namespace ofs

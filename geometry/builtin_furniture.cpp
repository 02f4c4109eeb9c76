// Furniture scenes for the pop's support rule (geometry/builtin_furniture.h).
#include "geometry/builtin_furniture.h"

#include <cmath>
#include <utility>

#include "geometry/builtin_float32.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"

namespace ofs {
namespace {

using glm::dvec3;
using BoxList = std::vector<std::pair<dvec3, dvec3>>;

double g(double v) { return snap_to_grid(v); }

BoxList snapped(BoxList boxes) {
  for (auto& b : boxes) b = {snap_to_grid(b.first), snap_to_grid(b.second)};
  return boxes;
}

void add_part(Scene& s, const std::string& name, Mesh mesh, const dvec3& at) {
  Part p;
  p.name = name;
  p.mesh = std::move(mesh);
  p.transform = glm::dmat4(1.0);
  p.transform[3] = glm::dvec4(snap_to_grid(at), 1.0);
  s.parts.push_back(std::move(p));
}

Mesh table_mesh() {
  BoxList table{{{-0.6, 0.72, -0.4}, {0.6, 0.75, 0.4}}};
  for (double x : {-0.6, 0.55})
    for (double z : {-0.4, 0.35}) table.push_back({{x, 0.0, z}, {x + 0.05, 0.72, z + 0.05}});
  return make_box_union(snapped(table));
}

// Seat toward +z of its backrest: the backrest stands on the seat's -z edge.
Mesh chair_mesh() {
  BoxList chair{{{-0.22, 0.42, -0.22}, {0.22, 0.46, 0.22}}, {{-0.22, 0.46, -0.22}, {0.22, 1.0, -0.18}}};
  for (double x : {-0.22, 0.18})
    for (double z : {-0.22, 0.18}) chair.push_back({{x, 0.0, z}, {x + 0.04, 0.42, z + 0.04}});
  return make_box_union(snapped(chair));
}

// Every vertex turned about +Y by `deg` into world coordinates (the part's transform folded
// in), rounded to float32.
void turn_to_float32(Scene& s, double deg) {
  const double a = glm::radians(deg), c = std::cos(a), sn = std::sin(a);
  for (Part& p : s.parts) {
    for (dvec3& v : p.mesh.vertices) {
      const dvec3 w = dvec3(p.transform * glm::dvec4(v, 1.0));
      v = to_float32(dvec3(c * w.x + sn * w.z, w.y, -sn * w.x + c * w.z));
    }
    p.transform = glm::dmat4(1.0);
  }
}

void finish_grid_scene(Scene& s) {
  for (Part& p : s.parts) p.info = compute_mesh_info(p.mesh);
  s.finalize();
}

}  // namespace

double chair_backrest_table_top() { return g(0.75); }

Scene make_chair_backrest_scene(double turn_deg) {
  Scene s;
  add_part(s, "floor", make_box(snap_to_grid(dvec3(-2.0, -0.05, -2.0)), snap_to_grid(dvec3(2.0, 0.0, 2.0))), dvec3(0.0));
  add_part(s, "table", table_mesh(), dvec3(0.0));
  add_part(s, "platform", make_box(snap_to_grid(dvec3(1.1, 0.0, -0.8)), snap_to_grid(dvec3(1.9, 0.15, 0.8))), dvec3(0.0));
  add_part(s, "chair", chair_mesh(), {0.0, 0.0, 1.1});
  if (turn_deg != 0.0) {
    turn_to_float32(s, turn_deg);
    finish_float32_scene(s);
    s.cameras.clear();
  } else {
    finish_grid_scene(s);
  }
  return s;
}

Scene make_wall_shelf_scene() {
  Scene s;
  add_part(s, "wall", make_box(snap_to_grid(dvec3(-1.5, 0.0, -0.1)), snap_to_grid(dvec3(1.5, 2.5, 0.0))), dvec3(0.0));
  add_part(s, "floor", make_box(snap_to_grid(dvec3(-1.5, -0.05, 0.0)), snap_to_grid(dvec3(1.5, 0.0, 1.5))), dvec3(0.0));
  add_part(s, "shelf", make_box(snap_to_grid(dvec3(0.2, 1.2, 0.0)), snap_to_grid(dvec3(1.0, 1.23, 0.25))), dvec3(0.0));
  add_part(s, "picture", make_box(snap_to_grid(dvec3(-0.2, -0.15, 0.0)), snap_to_grid(dvec3(0.2, 0.15, 0.03))),
           {-0.7, 1.25, 0.0});
  add_part(s, "crate", make_box(snap_to_grid(dvec3(-0.15, 0.0, -0.15)), snap_to_grid(dvec3(0.15, 0.3, 0.15))),
           {0.0, 0.0, 0.6});
  finish_grid_scene(s);
  return s;
}

Scene make_tray_cups_scene() {
  Scene s;
  add_part(s, "floor", make_box(snap_to_grid(dvec3(-2.0, -0.05, -2.0)), snap_to_grid(dvec3(2.0, 0.0, 2.0))), dvec3(0.0));
  BoxList table{{{-0.8, 0.72, -0.4}, {0.8, 0.75, 0.4}}};
  for (double x : {-0.8, 0.75})
    for (double z : {-0.4, 0.35}) table.push_back({{x, 0.0, z}, {x + 0.05, 0.72, z + 0.05}});
  add_part(s, "table", make_box_union(snapped(table)), dvec3(0.0));
  add_part(s, "cabinet",
           make_box_union(snapped({{{0.3, 0.92, -0.4}, {0.7, 1.6, 0.4}},
                                   {{0.3, 0.75, -0.4}, {0.7, 0.92, -0.36}},
                                   {{0.3, 0.75, 0.36}, {0.7, 0.92, 0.4}}})),
           dvec3(0.0));
  add_part(s, "tray", make_box(snap_to_grid(dvec3(-0.2, 0.0, -0.15)), snap_to_grid(dvec3(0.2, 0.02, 0.15))),
           {-0.55, 0.75, 0.0});
  const UnitCircle circle = unit_circle(24);
  auto cup = [&](double h) { return make_lathe({{0.0, 0.0}, {g(0.04), 0.0}, {g(0.04), g(h)}, {0.0, g(h)}}, circle); };
  add_part(s, "cup-1", cup(0.1), {-0.65, 0.77, -0.07});
  add_part(s, "cup-2", cup(0.1), {-0.65, 0.77, 0.07});
  add_part(s, "cup-3", cup(0.2), {-0.45, 0.77, 0.0});
  finish_grid_scene(s);
  return s;
}

}  // namespace ofs

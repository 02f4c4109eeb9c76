// Built-in scenes (geometry/builtin/scenes.h), generated in code.
//
// turned-pin, turned-pin-stored, turned-assembly and turned-chair-backrest are the exception to the grid rule below:
// float-authored fits turned 20 deg off vertical with float32 world coordinates
// (geometry/builtin/turned.h): turned-pin has a pin (41-gon) beside a 0.3% clearance hole
// (48-gon), chamfered; turned-pin-stored has the pin (17-gon) seated in a 24-gon hole with 0.4%
// interference (as a CAD export stores a press fit), and a wall standing beside the hole;
// turned-assembly has 7 such fits (96-gon holes, 89-gon pins, ~13k triangles) on a floor plate,
// the first pin stored seated with a 0.2% press fit.
//
// THE BUILT-IN SCENES, in one place. Metres, +Y up, glTF's right-handed frame. Every part is a
// closed, manifold, welded, outward-oriented mesh built by geometry/mesh_builders.h; every vertex
// and placement is on the 2^-32 m grid, so moving a part by a grid translation is exact. Each
// part's mesh is in its own frame (footprint centred on its origin, bottom at y = 0, unless said
// otherwise) and `transform` is a pure translation that places it; `translation` starts at 0.
// At rest no two parts' bounding boxes overlap in volume (parts only touch: a part standing on
// another has its lowest y equal to the other's highest y, exactly). Floors are boxes 0.05 thick
// with their top at y = 0. Each scene has one camera, "default": azimuth 30 deg, elevation 30 deg
// (auto_camera, 800x600, fov 45) framing every part but the floor.
//
// blocks (paper Fig. 1/2: predictability, sliding off a step; 2 parts, no floor)
//   background  a step: x in [-1, 0] is 0.4 high (top face t, y = 0.4), x in [0, 1] is 0.8 high
//               (top face s, y = 0.8); z in [-0.5, 0.5]; bottom at y = 0. One box-union mesh;
//               s and t are each one rectangle (2 triangles).
//   P           cube, edge 0.4, resting on s: x in [0.2, 0.6], y in [0.8, 1.2], z in [-0.2, 0.2].
//               Sliding P left (-x) keeps it on s while its image overlaps s, then drops it on t.
// chair-table (paper Fig. 3: slide the chair under the table)
//   floor       x, z in [-1.5, 1.5].
//   table       top 1.2 (x) by 0.8 (z), y in [0.72, 0.75], on four 0.05 x 0.05 legs at its corners;
//               centred at the origin. Clearance under the top 0.72; between the legs 1.1 x 0.7.
//   chair       seat 0.42 x 0.42, y in [0.40, 0.44], four 0.04 x 0.04 legs, backrest 0.04 thick
//               up to y = 0.70 along its +z edge (toward the default camera). Centred at
//               (0, 0, 0.95): in front of the table, seat facing it. Height 0.70 < 0.72 and
//               footprint 0.42 x 0.42 inside the legs' 1.1 x 0.7: it fits under the table.
// step (paper Fig. 5: T pops onto S's top face s1)
//   floor       x in [-1.5, 1.5], z in [-1, 1].
//   S           box x in [0, 0.8], y in [0, 0.3], z in [-0.4, 0.4]; its top face s1 at y = 0.3.
//   T           cube, edge 0.4, on the floor at x in [-1.0, -0.6], z in [-0.2, 0.2]; pushing it
//               toward +x it meets S's vertical face x = 0 and must pop up onto s1.
// bolt-plate (tight fit: zero clearance; 2 parts, no floor; numbers in geometry/builtin/params.h)
//   plate       square 0.08 x 0.08, 0.01 thick (y in [0, 0.01]), centred on the hole's axis, the
//               vertical line x = z = 0. Through-hole radius r = 0.005 with a 45 deg entry chamfer
//               0.001 deep (radius r + 0.001 at the top face, r from y = 0.009 down to 0).
//   bolt        hex head (0.016 across flats, 0.0065 high, corners at k 60 deg) on a shaft of
//               radius exactly r, 0.02 long (tip to head underside), tip chamfered 45 deg by
//               0.001. Stands on its tip on the plate's top at x = 0.025, z = 0 (frame origin =
//               tip centre). The shaft is longer than the plate is thick and the head wider than
//               the chamfer, so it passes through and seats with its head on the plate.
//   Hole and shaft share ONE unit_circle(48, phase 0): their wall vertices have bit-identical
//   (x, z) doubles once the bolt is moved onto the axis, so seated it is in Contact, and any
//   lateral offset penetrates.
// bolt-plate-loose: the same, with the hole's radius 1.01 r (1% radial clearance).
// lounge (paper Fig. 6: performance; about 13,200 triangles in 11 parts, curved surfaces)
//   floor          x in [-1, 1], z in [-1.2, 1.6].
//   leg-1..leg-4   turned legs (lathe, 44 segments), radius 0.022 at the foot to 0.03 at the top,
//                  0.25 high, at (+-0.27, +-0.7).
//   frame          rounded slab 0.68 x 1.64, 0.06 thick (y in [0.25, 0.31]), on the legs.
//   seat-cushion   rounded cushion 0.54 x 1.2, 0.12 high, on the frame, z in [-0.41, 0.79].
//   backrest       curved panel swept up and back from its foot on the frame at z = -0.45
//                  (0.52 wide, 0.08 thick), reaching y of about 0.95.
//   armrest-left/-right  arched tubes (radius 0.025) on the frame at x = -+0.295 from z = -0.1
//                  to z = 0.6, up to y = 0.5.
//   ottoman        round pouf (lathe), radius 0.25, 0.4 high, on the floor at (0, 1.2).
// chair-assembly (paper Fig. 8: assemble an office chair; the base is not to be moved)
//   floor          x in [-1.5, 1.5], z in [-1, 1].
//   base           ONE part: five arms (star, 0.32 from the centre to the tips, 0.05 wide,
//                  y in [0.055, 0.085]) with a centre column (radius 0.03, up to y = 0.30), and
//                  five ball rollers (radius 0.025) under the arm tips, 5 mm below the arms (the
//                  rollers are separate closed shells of the same mesh: they must not touch the
//                  arms). Centred at the origin; rests on the floor on the balls' lowest points.
//   post           the gas-lift post (paper: "shape #1", moved first onto the rollers' column):
//                  cylinder radius 0.025, 0.25 high, standing at (0.6, -0.45).
//   seat           rounded cushion 0.5 x 0.48, 0.08 high, lying at (0.9, 0.35).
//   backrest       rounded panel 0.44 x 0.56, 0.05 thick, lying flat at (-0.9, 0.3).
//   armrest-left/-right  T-shaped: a 0.03 x 0.2 x 0.05 bar under a 0.06 x 0.03 x 0.25 pad, standing
//                  at (-0.6, -0.5) and (-0.3, -0.65).
// chair-backrest (issue 13: a pop lands on a supporting surface)
//   floor       x, z in [-2, 2].
//   table       as chair-table's (top 1.2 x 0.8, y in [0.72, kTableTop = 0.75], four 0.05 legs).
//   platform    a raised box x in [1.1, 1.9], z in [-0.8, 0.8], 0.15 high.
//   chair       seat 0.44 x 0.44, y in [0.42, 0.46], four 0.04 legs, backrest 0.04 thick on the
//               seat's -z edge (toward the table) up to y = 1.0, above the table's top; standing at
//               (0, 0, 1.1): its backrest's back 0.48 from the table's front edge (z = 0.4).
// turned-chair-backrest: the same turned 25 deg about +Y, every coordinate rounded to float32
//   (horizontal faces stay exactly horizontal, no vertical face is axis-aligned).
// wall-shelf (issue 13)
//   wall        x in [-1.5, 1.5], y in [0, 2.5], front face z = 0 (facing +z).
//   floor       x in [-1.5, 1.5], z in [0, 1.5], in front of the wall.
//   shelf       x in [0.2, 1.0], y in [1.20, 1.23], z in [0, 0.25], on the wall.
//   picture     a frame 0.4 wide, 0.3 high, 0.03 thick, x in [-0.9, -0.5], y in [1.1, 1.4], its back
//               on the wall; pushed along the wall toward +x it meets the shelf's end.
//   crate       a 0.3 cube on the floor at x = 0, z in [0.45, 0.75]; pushed toward the wall it meets
//               a face whose top is far out of sight.
// tray-cups (issue 15: ride-along)
//   floor       x, z in [-2, 2].
//   table       top 1.6 x 0.8, y in [0.72, 0.75], four 0.05 legs.
//   cabinet     on the table, x in [0.3, 0.7]: a body y in [0.92, 1.6] over z in [-0.4, 0.4] on two
//               side panels at |z| in [0.36, 0.4], leaving an opening y in [0.75, 0.92], |z| < 0.36.
//   tray        0.4 x 0.3, 0.02 thick, on the table at x in [-0.75, -0.35], |z| <= 0.15.
//   cup-1..3    cylinders of radius 0.04 (24-gons) on the tray: cup-1 and cup-2 0.1 high at
//               (-0.65, -+0.07), cup-3 0.2 high (taller than the opening) at (-0.45, 0).
#include "geometry/builtin/scenes.h"

#include <cmath>
#include <functional>
#include <utility>

#include "geometry/builtin/float32.h"
#include "geometry/builtin/params.h"
#include "geometry/builtin/turned.h"
#include "geometry/error.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"

namespace ofs {
namespace {

using glm::dvec2;
using glm::dvec3;
using BoxList = std::vector<std::pair<dvec3, dvec3>>;
constexpr double kPi = 3.14159265358979323846;

double g(double v) { return snap_to_grid(v); }

void add_part(Scene& s, const std::string& name, Mesh mesh, dvec3 at) {
  Part p;
  p.name = name;
  p.mesh = std::move(mesh);
  p.transform = glm::dmat4(1.0);
  p.transform[3] = glm::dvec4(snap_to_grid(at), 1.0);
  s.parts.push_back(std::move(p));
}

// A box given by its footprint half extents, standing on y = 0 in its own frame.
Mesh standing_box(double hx, double height, double hz) { return make_box({-hx, 0.0, -hz}, {hx, height, hz}); }

Bounds local_bounds(const Mesh& m) {
  Bounds b;
  for (const auto& v : m.vertices) b.add(v);
  return b;
}

void add_floor(Scene& s, double x0, double x1, double z0, double z1) {
  add_part(s, "floor", make_box({x0, -0.05, z0}, {x1, 0.0, z1}), {0.0, 0.0, 0.0});
}

// ---- blocks, chair-table, step: box unions ----

void build_blocks(Scene& s) {
  add_part(s, "background", make_box_union({{{-1.0, 0.0, -0.5}, {0.0, 0.4, 0.5}}, {{0.0, 0.0, -0.5}, {1.0, 0.8, 0.5}}}),
           {0.0, 0.0, 0.0});
  add_part(s, "P", standing_box(0.2, 0.4, 0.2), {0.4, 0.8, 0.0});
}

// A table centred at the origin: its top [-hx, hx] x [-hz, hz] at y in [0.72, kTableTop] on four
// 0.05 x 0.05 legs at its corners.
Mesh table_mesh(double hx, double hz) {
  BoxList table{{{-hx, 0.72, -hz}, {hx, builtin::kTableTop, hz}}};
  for (double x : {-hx, hx - 0.05})
    for (double z : {-hz, hz - 0.05}) table.push_back({{x, 0.0, z}, {x + 0.05, 0.72, z + 0.05}});
  return make_box_union(table);
}

void build_chair_table(Scene& s) {
  add_floor(s, -1.5, 1.5, -1.5, 1.5);
  add_part(s, "table", table_mesh(0.6, 0.4), {0.0, 0.0, 0.0});
  BoxList chair{{{-0.21, 0.40, -0.21}, {0.21, 0.44, 0.21}}, {{-0.21, 0.44, 0.17}, {0.21, 0.70, 0.21}}};
  for (double x : {-0.21, 0.17})
    for (double z : {-0.21, 0.17}) chair.push_back({{x, 0.0, z}, {x + 0.04, 0.40, z + 0.04}});
  add_part(s, "chair", make_box_union(chair), {0.0, 0.0, 0.95});
}

// ---- chair-backrest, wall-shelf, tray-cups: the pop's support rule and ride-along ----

void build_chair_backrest(Scene& s) {
  add_floor(s, -2.0, 2.0, -2.0, 2.0);
  add_part(s, "table", table_mesh(0.6, 0.4), {0.0, 0.0, 0.0});
  add_part(s, "platform", make_box({1.1, 0.0, -0.8}, {1.9, 0.15, 0.8}), {0.0, 0.0, 0.0});
  BoxList chair{{{-0.22, 0.42, -0.22}, {0.22, 0.46, 0.22}}, {{-0.22, 0.46, -0.22}, {0.22, 1.0, -0.18}}};
  for (double x : {-0.22, 0.18})
    for (double z : {-0.22, 0.18}) chair.push_back({{x, 0.0, z}, {x + 0.04, 0.42, z + 0.04}});
  add_part(s, "chair", make_box_union(chair), {0.0, 0.0, 1.1});
}

// Every vertex turned about +Y by `deg` into world coordinates (the part's transform folded
// in), rounded to float32, as a CAD export in a general orientation stores them.
void turn_to_float32(Scene& s, double deg) {
  const double a = glm::radians(deg), c = std::cos(a), sn = std::sin(a);
  for (Part& p : s.parts) {
    for (dvec3& v : p.mesh.vertices) {
      const dvec3 w = dvec3(p.transform * glm::dvec4(v, 1.0));
      v = to_float32(dvec3(c * w.x + sn * w.z, w.y, -sn * w.x + c * w.z));
    }
    p.transform = glm::dmat4(1.0);
  }
  s.float32_data = true;
}

void build_wall_shelf(Scene& s) {
  add_part(s, "wall", make_box({-1.5, 0.0, -0.1}, {1.5, 2.5, 0.0}), {0.0, 0.0, 0.0});
  add_floor(s, -1.5, 1.5, 0.0, 1.5);
  add_part(s, "shelf", make_box({0.2, 1.2, 0.0}, {1.0, 1.23, 0.25}), {0.0, 0.0, 0.0});
  add_part(s, "picture", make_box({-0.2, -0.15, 0.0}, {0.2, 0.15, 0.03}), {-0.7, 1.25, 0.0});
  add_part(s, "crate", standing_box(0.15, 0.3, 0.15), {0.0, 0.0, 0.6});
}

void build_tray_cups(Scene& s) {
  add_floor(s, -2.0, 2.0, -2.0, 2.0);
  add_part(s, "table", table_mesh(0.8, 0.4), {0.0, 0.0, 0.0});
  add_part(s, "cabinet",
           make_box_union({{{0.3, 0.92, -0.4}, {0.7, 1.6, 0.4}},
                           {{0.3, 0.75, -0.4}, {0.7, 0.92, -0.36}},
                           {{0.3, 0.75, 0.36}, {0.7, 0.92, 0.4}}}),
           {0.0, 0.0, 0.0});
  add_part(s, "tray", make_box({-0.2, 0.0, -0.15}, {0.2, 0.02, 0.15}), {-0.55, 0.75, 0.0});
  const UnitCircle circle = unit_circle(24);
  auto cup = [&](double h) { return make_lathe({{0.0, 0.0}, {0.04, 0.0}, {0.04, h}, {0.0, h}}, circle); };
  add_part(s, "cup-1", cup(0.1), {-0.65, 0.77, -0.07});
  add_part(s, "cup-2", cup(0.1), {-0.65, 0.77, 0.07});
  add_part(s, "cup-3", cup(0.2), {-0.45, 0.77, 0.0});
}

void build_step(Scene& s) {
  add_floor(s, -1.5, 1.5, -1.0, 1.0);
  add_part(s, "S", standing_box(0.4, 0.3, 0.4), {0.4, 0.0, 0.0});
  add_part(s, "T", standing_box(0.2, 0.4, 0.2), {-0.8, 0.0, 0.0});
}

// ---- bolt-plate ----

Mesh make_plate(double hole_r, const UnitCircle& c) {
  using namespace builtin;
  const double a = kPlateHalfWidth, t = kPlateThickness;
  const std::vector<dvec2> square{{a, a}, {-a, a}, {-a, -a}, {a, -a}};
  return make_loft({polygon_loop(c, square, 0.0), polygon_loop(c, square, t), circle_loop(c, hole_r + kChamfer, t),
                    circle_loop(c, hole_r, t - kChamfer), circle_loop(c, hole_r, 0.0)},
                   /*closed=*/true);
}

Mesh make_bolt(const UnitCircle& c) {
  using namespace builtin;
  const double r = kBoltRadius, L = kShaftLength, top = kShaftLength + kHeadHeight;
  const double corner = g(kHeadAcrossFlats * 0.5 / std::cos(kPi / 6.0));
  std::vector<dvec2> hex;
  for (int k = 0; k < 6; ++k) hex.emplace_back(corner * std::cos(k * kPi / 3.0), corner * std::sin(k * kPi / 3.0));
  return make_loft({{dvec3(0.0)},
                    circle_loop(c, r - kChamfer, 0.0),
                    circle_loop(c, r, kChamfer),
                    circle_loop(c, r, L),
                    polygon_loop(c, hex, L),
                    polygon_loop(c, hex, top),
                    {dvec3(0.0, top, 0.0)}});
}

void build_bolt_plate(Scene& s, double hole_r) {
  using namespace builtin;
  const UnitCircle circle = unit_circle(kBoltSegments, kBoltPhase);  // ONE polygonisation for both
  add_part(s, "plate", make_plate(hole_r, circle), {kHoleX, 0.0, kHoleZ});
  add_part(s, "bolt", make_bolt(circle), {kBoltStartX, kBoltStartY, kBoltStartZ});
}

// ---- lounge ----

// A profile arc: points centre + radius (cos a, sin a) for a from a0 to a1 in `n` steps,
// including both ends.
void arc(std::vector<dvec2>& out, dvec2 centre, double radius, double a0, double a1, int n) {
  for (int i = 0; i <= n; ++i) {
    double a = a0 + (a1 - a0) * i / n;
    out.push_back(centre + radius * dvec2(std::cos(a), std::sin(a)));
  }
}

void build_lounge(Scene& s) {
  add_floor(s, -1.0, 1.0, -1.2, 1.6);
  const UnitCircle leg_circle = unit_circle(44);
  std::vector<dvec2> leg{{0.0, 0.0},    {0.019, 0.0},   {0.022, 0.003}, {0.023, 0.05}, {0.0245, 0.10},
                         {0.026, 0.15}, {0.0275, 0.20}, {0.03, 0.245},  {0.03, 0.25},  {0.0, 0.25}};
  int n = 1;
  for (double x : {-0.27, 0.27})
    for (double z : {-0.7, 0.7}) add_part(s, "leg-" + std::to_string(n++), make_lathe(leg, leg_circle), {x, 0.0, z});
  add_part(s, "frame", make_rounded_slab(0.34, 0.82, 0.06, 0.08, 0.02, 8, 4), {0.0, 0.25, 0.0});

  // Backrest: a rounded section swept up from its foot (first segment vertical, so the foot is
  // flat on the frame) and bending back along an arc.
  std::vector<dvec3> back{{0.0, 0.0, 0.0}, {0.0, 0.05, 0.0}};
  const int back_steps = 28;
  for (int i = 1; i <= back_steps; ++i) {
    double a = 0.55 * i / back_steps;  // lean angle from vertical, radians
    back.emplace_back(0.0, 0.05 + 1.2 * std::sin(a), -1.2 * (1.0 - std::cos(a)));
  }
  add_part(s, "backrest", make_sweep(rounded_rectangle(0.26, 0.04, 0.035, 8), back, {1.0, 0.0, 0.0}),
           {0.0, 0.31, -0.45});
  // The cushion touches the backrest's foot: place its rear face exactly at the foot's front.
  Mesh cushion = make_rounded_slab(0.27, 0.6, 0.12, 0.1, 0.05, 16, 10);
  const double back_front = s.part_bounds(s.parts.size() - 1).max.z;
  add_part(s, "seat-cushion", cushion, {0.0, 0.31, back_front - local_bounds(cushion).min.z});

  // Armrests: a tube of radius 0.025 along an arch: up, over (half ellipse), down.
  std::vector<dvec2> tube;
  arc(tube, {0.0, 0.0}, 0.025, 0.0, 2.0 * kPi * 15.0 / 16.0, 15);
  std::vector<dvec3> arch{{0.0, 0.0, 0.0}};
  const int arch_steps = 36;
  for (int i = 0; i <= arch_steps; ++i) {
    double a = kPi * (1.0 - double(i) / arch_steps);
    arch.emplace_back(0.0, 0.04 + 0.15 * std::sin(a), 0.35 + 0.35 * std::cos(a));
  }
  arch.emplace_back(0.0, 0.0, 0.7);
  const Mesh armrest = make_sweep(tube, arch, {1.0, 0.0, 0.0});
  add_part(s, "armrest-left", armrest, {-0.295, 0.31, -0.1});
  add_part(s, "armrest-right", armrest, {0.295, 0.31, -0.1});

  std::vector<dvec2> pouf{{0.0, 0.0}};
  arc(pouf, {0.19, 0.06}, 0.06, -kPi / 2.0, 0.0, 8);
  arc(pouf, {0.17, 0.32}, 0.08, 0.0, kPi / 2.0, 8);
  pouf.emplace_back(0.0, 0.4);
  add_part(s, "ottoman", make_lathe(pouf, unit_circle(56)), {0.0, 0.0, 1.2});
}

// ---- chair-assembly ----

Mesh make_five_roller_base() {
  const double arm_len = 0.32, half_w = 0.025, y0 = 0.055, y1 = 0.085, col_r = 0.03, col_top = 0.30;
  std::vector<dvec2> star;
  for (int j = 0; j < 5; ++j) {
    double phi = kPi / 2.0 + 2.0 * kPi * j / 5.0;
    dvec2 d{std::cos(phi), std::sin(phi)}, perp{-d.y, d.x};
    star.push_back(arm_len * d - half_w * perp);
    star.push_back(arm_len * d + half_w * perp);
    double psi = phi + kPi / 5.0;
    star.push_back(half_w / std::sin(kPi / 5.0) * dvec2(std::cos(psi), std::sin(psi)));
  }
  const UnitCircle c = merge_polygon_angles(unit_circle(32), star);
  Mesh base = make_loft({{dvec3(0.0, y0, 0.0)},
                         polygon_loop(c, star, y0),
                         polygon_loop(c, star, y1),
                         circle_loop(c, col_r, y1),
                         circle_loop(c, col_r, col_top),
                         {dvec3(0.0, col_top, 0.0)}});
  // Ball rollers: radius 0.025, lowest point on y = 0, top 5 mm below the arms.
  std::vector<dvec2> ball{{0.0, 0.0}};
  for (int i = 1; i < 8; ++i) {
    double a = kPi * i / 8.0;
    ball.emplace_back(0.025 * std::sin(a), 0.025 - 0.025 * std::cos(a));
  }
  ball.emplace_back(0.0, 0.05);
  const Mesh roller = make_lathe(ball, unit_circle(16));
  for (int j = 0; j < 5; ++j) {
    double phi = kPi / 2.0 + 2.0 * kPi * j / 5.0;
    append_mesh(base, translated(roller, {0.29 * std::cos(phi), 0.0, 0.29 * std::sin(phi)}));
  }
  return base;
}

void build_chair_assembly(Scene& s) {
  add_floor(s, -1.5, 1.5, -1.0, 1.0);
  add_part(s, "base", make_five_roller_base(), {0.0, 0.0, 0.0});
  add_part(s, "post",
           make_lathe({{0.0, 0.0}, {0.024, 0.0}, {0.025, 0.001}, {0.025, 0.249}, {0.024, 0.25}, {0.0, 0.25}},
                      unit_circle(32)),
           {0.6, 0.0, -0.45});
  add_part(s, "seat", make_rounded_slab(0.25, 0.24, 0.08, 0.06, 0.03, 8, 6), {0.9, 0.0, 0.35});
  add_part(s, "backrest", make_rounded_slab(0.22, 0.28, 0.05, 0.05, 0.02, 8, 4), {-0.9, 0.0, 0.3});
  const Mesh arm =
      make_box_union({{{-0.015, 0.0, -0.025}, {0.015, 0.2, 0.025}}, {{-0.03, 0.2, -0.125}, {0.03, 0.23, 0.125}}});
  add_part(s, "armrest-left", arm, {-0.6, 0.0, -0.5});
  add_part(s, "armrest-right", arm, {-0.3, 0.0, -0.65});
}

// A generated scene as a built-in scene (keeping the registry's source name).
void take_generated(Scene& s, Scene made) {
  const std::string source = s.source;
  s = std::move(made);
  s.source = source;
  s.cameras.clear();  // the registry adds the default camera
}

void take_turned(Scene& s, const TurnedFitParams& p) { take_generated(s, make_turned_fit(p)); }

struct Entry {
  const char* name;
  std::function<void(Scene&)> build;
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> entries{
      {"blocks", build_blocks},
      {"chair-table", build_chair_table},
      {"step", build_step},
      {"bolt-plate", [](Scene& s) { build_bolt_plate(s, builtin::kBoltRadius); }},
      {"bolt-plate-loose", [](Scene& s) { build_bolt_plate(s, builtin::kLooseHoleRadius); }},
      {"lounge", build_lounge},
      {"chair-assembly", build_chair_assembly},
      // Float-authored turned fits (geometry/builtin/turned.h): not on the grid, float32.
      {"turned-pin", [](Scene& s) { take_turned(s, TurnedFitParams{}); }},
      {"turned-pin-stored",
       [](Scene& s) {
         TurnedFitParams p;
         p.clearance = -0.004, p.hole_segments = 24, p.pin_segments = 17, p.seated = true, p.wall = true;
         take_turned(s, p);
       }},
      // The pop's support rule, and ride-along.
      {"chair-backrest", build_chair_backrest},
      {"turned-chair-backrest", [](Scene& s) { build_chair_backrest(s), turn_to_float32(s, 25.0); }},
      {"wall-shelf", build_wall_shelf},
      {"tray-cups", build_tray_cups},
      {"turned-assembly", [](Scene& s) { take_generated(s, make_turned_assembly(7)); }},
  };
  return entries;
}

}  // namespace

std::vector<std::string> builtin_scene_names() {
  std::vector<std::string> names;
  for (const auto& e : registry()) names.push_back(e.name);
  return names;
}

Scene make_builtin_scene(const std::string& name) {
  for (const auto& e : registry()) {
    if (name != e.name) continue;
    Scene s;
    s.source = "builtin:" + name;
    e.build(s);
    for (auto& p : s.parts) p.info = compute_mesh_info(p.mesh);
    s.make_names_unique();
    s.finalize();
    Bounds framed;
    for (std::size_t i = 0; i < s.parts.size(); ++i)
      if (s.parts[i].name != "floor") framed.add(s.part_bounds(i));
    Camera cam = auto_camera(framed.center(), framed.radius(), Viewport{800, 600}, 45.0);
    cam.name = "default";
    s.cameras.push_back(cam);
    return s;
  }
  std::string known;
  for (const auto& n : builtin_scene_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown built-in scene '" + name + "' (known: " + known + ")");
}

}  // namespace ofs

// Furniture scenes for the pop's support rule (issue 13): a chair whose backrest is taller than
// a table's top, pushed backrest-first into the table, and a picture frame on a wall with a
// shelf, and a crate on the floor in front of the wall. Boxes in metres, +Y up, as a low-poly furniture export writes them.
#pragma once

#include "geometry/scene.h"

namespace ofs {

// Parts "floor" (x, z in [-2, 2], top at y = 0), "table" (top 1.2 x 0.8 at y in [0.72, 0.75],
// centred at the origin, four 0.05 legs), "platform" (a raised box x in [1.1, 1.9], z in
// [-0.8, 0.8], 0.15 high) and "chair": seat 0.44 x 0.44 at y in [0.42, 0.46] on four 0.04 legs,
// backrest 0.04 thick on the seat's -z edge (facing the table) up to y = 1.0, above the table's
// top. The chair stands on the floor at (0, 0, 1.1): its backrest's back 0.48 from the table's
// front edge (z = 0.4).
// turn_deg = 0: grid-exact coordinates (builtin_params.h's grid). Otherwise the whole scene is
// turned by turn_deg about +Y and every coordinate rounded to float32 (scene.float32_data):
// horizontal faces stay exactly horizontal, no vertical face is axis-aligned.
// Finished (mesh facts, face ids), without cameras (make_builtin_scene adds its default view).
Scene make_chair_backrest_scene(double turn_deg = 0.0);

// The chair's table-top height (0.75 on the grid) and its floor height (0).
double chair_backrest_table_top();

// Parts "wall" (x in [-1.5, 1.5], y in [0, 2.5], front face z = 0 facing +z), "floor" (in front
// of it), "shelf" (x in [0.2, 1.0], y in [1.20, 1.23], z in [0, 0.25], touching the wall) and
// "picture" (a frame 0.4 wide, 0.3 high, 0.03 thick, x in [-0.9, -0.5], y in [1.1, 1.4], its
// back on the wall), and "crate" (a 0.3 m cube on the floor at x = 0, z in [0.45, 0.75]).
// Pushed along the wall toward +x the picture meets the shelf's end; pushed toward the wall the
// crate meets a face whose top is far out of sight. Grid-exact coordinates; finished, without
// cameras.
Scene make_wall_shelf_scene();

// Ride-along (issue 15): parts "floor", "table" (top 1.6 x 0.8 at y in [0.72, 0.75], centred at
// the origin), "cabinet" standing on the table (x in [0.3, 0.7]: a body y in [0.92, 1.6] over
// z in [-0.4, 0.4] on two side panels at |z| in [0.36, 0.4], leaving an opening y in [0.75,
// 0.92], |z| < 0.36 under it), "tray" (0.4 x 0.3, 0.02 thick, on the table at x in [-0.75,
// -0.35], |z| <= 0.15) and three cups standing on the tray (cylinders of radius 0.04, 24-gons):
// "cup-1" (0.1 high) at (-0.65, -0.07), "cup-2" (0.1 high) at (-0.65, 0.07), "cup-3" (0.2 high,
// taller than the opening) at (-0.45, 0). Grid-exact; finished, without cameras.
Scene make_tray_cups_scene();

}  // namespace ofs

// Curved benchmark scenes (issue 12): the data users drag on that the grid-exact built-ins are
// not: a closed, bumpy terrain slab with a ball or a torus on it, at any size, and a rounded part
// in a curved channel. Every vertex is a world coordinate rounded to float32, as loaded from
// glTF (scene.float32_data is set: the default contact tolerance applies).
#pragma once
#include <string>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// The terrain's height over (x, z) in [-1, 1]^2 (metres): smooth bumps of about +-6 cm
// (three sines, wavelengths 0.35 to 0.6 m), so a ball of radius 0.1 m rests on one point.
double terrain_height(double x, double z);

// Parts "terrain" (one closed part: a grid x grid heightfield top over [-1, 1]^2, sides, and a
// fanned bottom at y = -0.2; 2 grid^2 + 12 grid triangles) and "mover": a "ball" (UV sphere of
// radius 0.1) or a "torus" (major radius 0.1, minor 0.035, lying flat) of about
// `mover_triangles` triangles, hovering 1 cm above the terrain at (x, z) = (-0.6, 0). Camera
// "default" 1.3 m up and 1.6 m back looking at the centre (~40 deg down). Throws ofs::Error for
// grid < 2, an unknown mover or fewer than 64 mover triangles.
Scene make_terrain_scene(int grid, const std::string& mover = "ball", int mover_triangles = 4500);

// A rounded part in a curved channel: "floor" (a 1.2 x 1.2 m plate), "wall-inner" and
// "wall-outer" (quarter-circle walls 4 cm high, swept along arcs of radius 0.5 -+ 0.034 around
// the origin, 192 segments each), and "ball" (radius 0.03, 4,480 triangles) resting on the floor
// at the channel's start (angle 0: x = 0.5, z = 0) with 4 mm of clearance to each wall. The
// channel runs to angle 90 deg (x = 0, z = 0.5). Camera "default" above the channel's middle.
Scene make_channel_scene();

// Where the channel's centre line is at angle `deg` (0 to 90) on the floor's top (y = 0).
glm::dvec3 channel_point(double deg);

}  // namespace ofs

// Single-part mesh files (STL ascii and binary, OBJ, OFF, PLY) read through CGAL's polygon-soup
// I/O into one Part. Used by load_scene (geometry/io/scene_io.h); call that instead.
#pragma once
#include <string>

#include "geometry/scene.h"

namespace ofs {

// Reads a single-part mesh file, choosing the format by extension (.stl, .obj, .off, .ply,
// any letter case).
// Input: path of an existing file.
// Output: a Part named after the file stem, identity transform, gltf_node -1, vertices as
// stored in the file (doubles), polygons triangulated as fans (v0, vi, vi+1); MeshInfo is NOT
// computed (load_scene does that).
// Degenerate input: polygons with fewer than 3 vertices, indices out of range, non-finite
// coordinates, no faces at all, or header counts larger than the file can hold throw. OFF
// (ASCII and plain "OFF BINARY") and OBJ files are checked line by line before CGAL reads them
// (every count, each face's vertex count, every index), so errors name the face or line;
// n-dimensional OFF and binary OFF with colours/normals/textures/homogeneous are refused.
// Cost: O(file size). Safe on untrusted input: every count is checked before it is used;
// errors are ofs::Error("<path>: <problem>").
Part load_mesh_file(const std::string& path);

}  // namespace ofs

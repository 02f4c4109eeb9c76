// Mesh builders: closed, manifold, outward-oriented triangle meshes generated in code (boxes,
// unions of axis-aligned boxes, lofts between loops, solids of revolution, swept tubes, rounded
// slabs) for the built-in scenes and for tests. Plain glm types; no CGAL, no GL.
//
// Conventions shared by every builder:
// - Output vertices are welded (one index per position, shared by all incident triangles), and
//   every coordinate is rounded to the 2^-32 m grid (snap_to_grid), so that adding a grid
//   translation (a part's transform or pose) to a vertex is exact in double arithmetic. That is
//   what keeps a zero-clearance fit at zero clearance after a part is moved.
// - Triangles wind counter-clockwise seen from outside (normals point out of the solid).
// - Angles go from +x toward +z: a point at angle a and radius r around the y axis is
//   (r cos a, y, r sin a). Seen from above (+y), that is clockwise.
// - Builders are for trusted input from code: they check what would give a broken mesh and throw
//   ofs::Error naming the argument, but they do not try to repair input.
#pragma once
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// Rounds v to the nearest multiple of 2^-32 (about 2.3e-10). constexpr so that scene constants
// can be exact grid values. Valid for |v| < 2^20; sums of grid values below 2^20 are exact.
constexpr double snap_to_grid(double v) {
  return static_cast<double>(static_cast<long long>(v * 4294967296.0 + (v >= 0.0 ? 0.5 : -0.5))) / 4294967296.0;
}
inline glm::dvec3 snap_to_grid(const glm::dvec3& p) {
  return {snap_to_grid(p.x), snap_to_grid(p.y), snap_to_grid(p.z)};
}

// A polygonisation of the unit circle around the y axis: angle[k] = phase + 2 pi k / n and
// dir[k] = (cos angle[k], sin angle[k]) in the (x, z) plane. Compute it ONCE and share it
// between parts that must fit: the same circle scaled by the same r gives bit-identical vertices.
struct UnitCircle {
  std::vector<double> angle;    // strictly increasing, within [phase, phase + 2 pi)
  std::vector<glm::dvec2> dir;  // (x, z) unit directions
  std::size_t size() const { return dir.size(); }
};

// Inputs: segments >= 3, phase in radians. Output: the circle above. Throws ofs::Error if
// segments < 3. Cost: O(segments) sin/cos.
UnitCircle unit_circle(int segments, double phase = 0.0);

// Adds the angles of a star-shaped polygon's vertices (around the origin, in the (x, z) plane)
// to a circle, so that polygon_loop can hit the polygon's corners exactly. Angles within 1e-9 rad
// of an existing one are merged into it. Output: the merged circle, angles increasing.
UnitCircle merge_polygon_angles(const UnitCircle& circle, const std::vector<glm::dvec2>& polygon_xz);

// Loops: closed rings of points, one per circle direction.
// circle_loop: points (r dir.x, y, r dir.y), snapped. r > 0.
std::vector<glm::dvec3> circle_loop(const UnitCircle& circle, double r, double y);
// polygon_loop: where each circle direction's ray from the y axis leaves a polygon that is
// star-shaped about the axis (vertices in the (x, z) plane, in increasing angle order), at height
// y. Every polygon vertex must lie on one of the circle's directions (within 1e-9 rad), so that
// corners are not cut; the loop then contains the vertices themselves. Throws ofs::Error if a
// vertex is missed or a ray leaves the polygon nowhere. Cost: O(#circle * #polygon).
std::vector<glm::dvec3> polygon_loop(const UnitCircle& circle, const std::vector<glm::dvec2>& polygon_xz, double y);

// Axis-aligned box [min, max]: 8 vertices, 12 triangles. Throws ofs::Error unless min < max on
// every axis.
Mesh make_box(const glm::dvec3& min, const glm::dvec3& max);

// The union of axis-aligned boxes as ONE closed mesh: the boxes' coordinates define a grid, cells
// inside some box are solid, and every face between a solid and an empty cell is emitted (2
// triangles per cell face, so coplanar faces share the grid's vertices: no T-junctions). Boxes
// may overlap or share faces. The result is manifold only if no two solid cells meet along just
// an edge or a vertex (e.g. a table top on four legs is fine; two boxes touching at a corner is
// not); compute_mesh_info tells. Cost: O(#boxes^3) cells, for the few boxes of a chair or table.
Mesh make_box_union(const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes);

// Loft: the surface through a sequence of loops, each with the same number of points n (or, for
// the first and last loop of an open loft, a single point: an apex closed with a triangle fan).
// Consecutive loops are joined by quads (two triangles each). If `closed`, the last loop is also
// joined to the first (a torus-like or ring solid; no apex allowed). Otherwise an end loop of n
// points is capped with a fan around its centroid (the loop must be planar and star-shaped about
// its centroid; a coordinate shared by all its points is kept exactly).
// Orientation: with loops winding in increasing angle (see the conventions) around the direction
// in which the loft advances, the normals point away from that axis. For a solid of revolution:
// profile up the outside, inward over the top, down the inside. Output is welded and snapped.
// Throws ofs::Error on fewer than 2 loops or mismatched loop sizes.
Mesh make_loft(const std::vector<std::vector<glm::dvec3>>& loops, bool closed = false);

// Prism: a polygon in the (x, z) plane (increasing angle order, star-shaped about its vertex
// centroid, e.g. convex) extruded from y0 to y1 > y0, with flat fan caps. Example (a hexagonal
// nut blank): make_prism(hexagon, 0.0, 0.008). Throws ofs::Error on < 3 vertices or y1 <= y0.
Mesh make_prism(const std::vector<glm::dvec2>& polygon_xz, double y0, double y1);

// Solid of revolution about the y axis. profile: (r, y) points, r >= 0; r == 0 is allowed only
// at the first and last point of an open profile (the axis apexes). Counter-clockwise in the
// (r, y) half plane (bottom outward, up the outside, top inward) gives outward normals. closed:
// the profile is a closed loop that never touches the axis (a ring, e.g. a plate's hole).
// Example (a cylinder of radius 1, height 2): make_lathe({{0,0},{1,0},{1,2},{0,2}}, unit_circle(32)).
Mesh make_lathe(const std::vector<glm::dvec2>& profile_ry, const UnitCircle& circle, bool closed = false);

// Swept tube: the 2D section (counter-clockwise in (u, v), star-shaped about its centroid, e.g. a
// circle or rounded rectangle) carried along a polyline path. At each path point the section's u
// axis is `up_hint` made orthogonal to the tangent (the average of the adjacent segment
// directions) and v = u x tangent. Open paths get flat end caps. closed_path: the path is a loop
// (a torus). Throws ofs::Error on < 2 path points, a zero-length segment, or up_hint parallel to
// a tangent.
Mesh make_sweep(const std::vector<glm::dvec2>& section_uv, const std::vector<glm::dvec3>& path,
                const glm::dvec3& up_hint, bool closed_path = false);

// Torus around the y axis through the origin: major radius R, minor radius r < R.
Mesh make_torus(double major_r, double minor_r, int major_segments, int minor_segments);

// A rounded rectangle in the (x, z) plane, centred at the origin: half extents (hx, hz), corner
// radius rc < min(hx, hz), corner_segments >= 1 segments per quarter arc; increasing angle order.
std::vector<glm::dvec2> rounded_rectangle(double hx, double hz, double rc, int corner_segments);

// A cushion-like slab resting on y = 0: flat bottom and top (fans), rounded edges. Footprint
// half extents (hx, hz) with corner radius rc; the vertical edges are rounded by quarter arcs of
// radius e (edge_segments each) at the bottom and top, 0 < e < rc, 2 e < height.
Mesh make_rounded_slab(double hx, double hz, double height, double rc, double e, int corner_segments,
                       int edge_segments);

// Returns the mesh with `offset` added to every vertex (snapped). Exact for grid offsets.
Mesh translated(const Mesh& mesh, const glm::dvec3& offset);
// Appends src's vertices and triangles to dst as separate shells (no welding). The shells must
// not touch or overlap if the result is to be one closed manifold part.
void append_mesh(Mesh& dst, const Mesh& src);

}  // namespace ofs

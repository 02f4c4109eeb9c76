// Mesh topology facts used by `ofs info`, the loaders and the exact core.
#pragma once
#include <cstdint>
#include <vector>

#include "geometry/scene.h"

namespace ofs {

// Computes closed / manifold / degenerate facts of a mesh.
// Inputs: mesh with #V vertices and #F triangles (indices must be < #V).
// Output: MeshInfo with `degenerate` sized #F (true where the three vertices are exactly
// collinear or repeated, decided by an exact predicate). Vertices at equal positions are
// welded before edges are counted, so a mesh split per face (as glTF exporters often write
// it) still counts as closed. Degenerate triangles are ignored for closed/manifold.
// Also the shells: `shell` sized #F (the connected component of each non-degenerate triangle,
// by shared welded edges; a vertex alone does not connect; kNoShell for degenerate ones),
// numbered by first triangle, and `shell_closed` per shell (each of its edges used exactly
// twice). A slab and a cube floating above it in one mesh: two shells, both closed.
// Cost: O(#F log #F). Safe on any input whose indices are in range.
// Example: MeshInfo info = compute_mesh_info(part.mesh);
MeshInfo compute_mesh_info(const Mesh& mesh);

// A part's MeshInfo: its own (part.info) when it was computed for its mesh (its per-triangle
// fields sized to the triangles, as the loaders and builders leave it), else compute_mesh_info
// of its mesh, into `scratch`. The returned reference is to one of the two.
const MeshInfo& mesh_info_of(const Part& part, MeshInfo& scratch);

// The MeshInfo of meshes appended one after the other (each part's triangles after the previous
// ones', as a ride-along group's mesh is made), each welded on its own: the parts' infos
// concatenated, their shells renumbered after the previous parts' (in first-triangle order, as
// compute_mesh_info numbers them), closed and manifold when every part is. It equals
// compute_mesh_info of the appended mesh when no two parts share a position; where they do,
// each part keeps its own shells (a bolt resting on its plate's vertices stays a closed solid)
// where that would weld them into one. O(#F).
MeshInfo concatenated_mesh_info(const std::vector<const MeshInfo*>& parts);

// The signed volume a closed mesh encloses (the sum over its triangles of the tetrahedra they
// make with the origin): positive when its faces turn outward (CCW seen from outside). In
// doubles; O(#F).
double signed_volume(const Mesh& mesh);

// Which side of each shell (info.shell_closed's numbering) its own other faces hide from any
// eye outside it: +1 for a closed shell whose faces are consistently oriented outward (its back
// faces, CCW front, are hidden), -1 for one oriented inward (its front faces are), 0 for any
// other (open, a directed edge used twice, or a signed volume too small to say which way it
// turns: under 1e-6 of its box's diagonal cubed). `info` must be compute_mesh_info's for `mesh`
// (its shell per triangle). Treats a closed shell as a solid's boundary (not self-crossing), as
// the rest of the project does. O(#F) for a manifold mesh (oriented as a whole), else
// O(#F log #F).
std::vector<int> shell_solid_sides(const Mesh& mesh, const MeshInfo& info);

// Welded vertex ids: vertices at exactly equal positions (-0 and +0 alike) share one id; the
// ids are 0, 1, ... up to the number of distinct positions, in order of position. O(#V log #V).
std::vector<std::uint32_t> weld_positions(const std::vector<glm::dvec3>& vertices);

}  // namespace ofs

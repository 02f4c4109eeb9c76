// MeshEdges: the edges a CAD view draws over a shaded mesh: feature edges (boundary edges,
// non-manifold edges, and creases sharper than a crease angle between the two faces' normals)
// and, for silhouette outlines, every two-face edge with its faces. Vertices are welded by
// equal position first, so a mesh split per normal (as glTF exporters write it) has the same
// edges as the welded mesh. Plain doubles: this is drawing, not a geometric decision.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace ofs {

struct MeshEdges {
  // A two-face edge: its vertex indices (into the mesh's vertices) and its two triangles.
  struct Shared {
    glm::uvec2 v{0u};
    std::uint32_t a = 0, b = 0;
  };
  std::vector<glm::uvec2> feature;   // boundary, non-manifold and crease edges (vertex index pairs)
  std::vector<glm::uvec2> boundary;  // edges with one triangle (a subset of feature)
  std::vector<Shared> shared;        // every edge with exactly two triangles
  std::vector<glm::dvec3> normals;   // per triangle, unit (zero for a degenerate triangle)
};

// The edges of (vertices, triangles): a two-face edge is a crease when its faces' normals are
// more than crease_deg apart; an edge beside a degenerate triangle counts by its other faces.
// `welded`: a weld of the vertices (geometry/mesh_topology.h weld_positions, or any ids that
// are equal exactly for equal positions, as the renderer's upload); without it they are welded
// here. O(#F log #F).
MeshEdges mesh_edges(const std::vector<glm::dvec3>& vertices, const std::vector<glm::uvec3>& triangles,
                     const std::vector<std::uint32_t>& welded, double crease_deg);
MeshEdges mesh_edges(const std::vector<glm::dvec3>& vertices, const std::vector<glm::uvec3>& triangles,
                     double crease_deg);

// The silhouette seen from `eye` (in the vertices' frame): the two-face edges between a
// triangle turned toward the eye and one turned away, and the boundary edges. O(#F).
std::vector<glm::uvec2> silhouette_edges(const MeshEdges& edges, const std::vector<glm::dvec3>& vertices,
                                         const std::vector<glm::uvec3>& triangles, const glm::dvec3& eye);

}  // namespace ofs

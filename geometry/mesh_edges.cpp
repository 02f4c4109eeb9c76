// Feature and silhouette edges: the welded edges sorted, each classified by its faces.
#include "geometry/mesh_edges.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "geometry/mesh_topology.h"

namespace ofs {

MeshEdges mesh_edges(const std::vector<glm::dvec3>& vertices, const std::vector<glm::uvec3>& triangles,
                     double crease_deg) {
  return mesh_edges(vertices, triangles, weld_positions(vertices), crease_deg);
}

MeshEdges mesh_edges(const std::vector<glm::dvec3>& vertices, const std::vector<glm::uvec3>& triangles,
                     const std::vector<std::uint32_t>& canon, double crease_deg) {
  MeshEdges out;
  out.normals.resize(triangles.size(), glm::dvec3(0.0));
  struct HalfEdge {
    std::uint32_t lo, hi;  // welded vertex ids, lo < hi
    std::uint32_t tri;
    glm::uvec2 v;  // original vertex ids
    bool operator<(const HalfEdge& o) const { return std::tie(lo, hi, tri) < std::tie(o.lo, o.hi, o.tri); }
  };
  std::vector<HalfEdge> half;
  half.reserve(triangles.size() * 3);
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    const glm::uvec3 tri = triangles[t];
    if (tri.x >= vertices.size() || tri.y >= vertices.size() || tri.z >= vertices.size() || tri.x >= canon.size() ||
        tri.y >= canon.size() || tri.z >= canon.size())
      continue;
    const glm::dvec3 n = glm::cross(vertices[tri.y] - vertices[tri.x], vertices[tri.z] - vertices[tri.x]);
    const double len = glm::length(n);
    if (len > 0.0 && std::isfinite(len)) out.normals[t] = n / len;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      const std::uint32_t ca = canon[a], cb = canon[b];
      if (ca == cb) continue;
      half.push_back({std::min(ca, cb), std::max(ca, cb), t, {a, b}});
    }
  }
  std::sort(half.begin(), half.end());
  const double cos_crease = std::cos(crease_deg * M_PI / 180.0);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    const std::size_t count = j - i;
    if (count == 1) {
      out.boundary.push_back(half[i].v);
      out.feature.push_back(half[i].v);
    } else if (count == 2) {
      const std::uint32_t a = half[i].tri, b = half[i + 1].tri;
      out.shared.push_back({half[i].v, a, b});
      const glm::dvec3 na = out.normals[a], nb = out.normals[b];
      const bool degenerate = na == glm::dvec3(0.0) || nb == glm::dvec3(0.0);
      if (!degenerate && glm::dot(na, nb) < cos_crease) out.feature.push_back(half[i].v);
    } else {
      out.feature.push_back(half[i].v);  // non-manifold
    }
    i = j;
  }
  return out;
}

std::vector<glm::uvec2> silhouette_edges(const MeshEdges& edges, const std::vector<glm::dvec3>& vertices,
                                         const std::vector<glm::uvec3>& triangles, const glm::dvec3& eye) {
  std::vector<signed char> facing(triangles.size(), 0);
  for (std::size_t t = 0; t < triangles.size() && t < edges.normals.size(); ++t) {
    if (triangles[t].x >= vertices.size()) continue;
    const double d = glm::dot(edges.normals[t], eye - vertices[triangles[t].x]);
    facing[t] = d > 0.0 ? 1 : d < 0.0 ? -1 : 0;
  }
  std::vector<glm::uvec2> out = edges.boundary;
  for (const MeshEdges::Shared& e : edges.shared)
    if (facing[e.a] * facing[e.b] < 0) out.push_back(e.v);
  return out;
}

}  // namespace ofs

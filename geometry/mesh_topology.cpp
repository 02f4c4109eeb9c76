// Mesh topology facts: welding equal positions, edge-use counts, closed / manifold, and exact
// degeneracy (CGAL::collinear on Epick points, an exact predicate on the stored doubles).
#include "geometry/mesh_topology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace ofs {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

}  // namespace

std::vector<std::uint32_t> weld_positions(const std::vector<glm::dvec3>& v) {
  std::vector<std::uint32_t> order(v.size());
  std::iota(order.begin(), order.end(), 0u);
  auto key = [&](std::uint32_t i) { return std::make_tuple(v[i].x, v[i].y, v[i].z); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<std::uint32_t> id(v.size());
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && key(order[k]) != key(order[k - 1])) ++next;
    id[order[k]] = next;
  }
  return id;
}

namespace {

// The signed volume of the tetrahedron (origin, a, b, c): a closed mesh's sum is its volume,
// positive when its faces turn outward (CCW seen from outside).
double tetra_volume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return glm::dot(a, glm::cross(b, c)) / 6.0;
}

struct DirectedEdge {
  std::uint32_t a, b;
  std::uint32_t tri = 0;  // index into the welded triangle list (not compared)
  bool operator<(const DirectedEdge& o) const { return a != o.a ? a < o.a : b < o.b; }
  bool operator==(const DirectedEdge& o) const { return a == o.a && b == o.b; }
};

// Small union-find over local indices.
struct UnionFind {
  std::vector<std::uint32_t> parent;
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace

const MeshInfo& mesh_info_of(const Part& part, MeshInfo& scratch) {
  const std::size_t nf = part.mesh.triangles.size();
  if (part.info.degenerate.size() == nf && part.info.shell.size() == nf) return part.info;
  scratch = compute_mesh_info(part.mesh);
  return scratch;
}

MeshInfo concatenated_mesh_info(const std::vector<const MeshInfo*>& parts) {
  MeshInfo out;
  out.closed = out.manifold = true;
  bool any_shell = false;
  for (const MeshInfo* p : parts) {
    const std::uint32_t base = static_cast<std::uint32_t>(out.shell_closed.size());
    out.degenerate_triangles += p->degenerate_triangles;
    out.degenerate.insert(out.degenerate.end(), p->degenerate.begin(), p->degenerate.end());
    for (std::uint32_t s : p->shell) out.shell.push_back(s == MeshInfo::kNoShell ? s : base + s);
    out.shell_closed.insert(out.shell_closed.end(), p->shell_closed.begin(), p->shell_closed.end());
    // A part with no shell (empty, or all degenerate) is neither closed nor manifold there, and
    // changes nothing here (compute_mesh_info ignores such triangles).
    if (p->shell_closed.empty()) continue;
    any_shell = true;
    out.closed = out.closed && p->closed;
    out.manifold = out.manifold && p->manifold;
  }
  if (!any_shell) out.closed = out.manifold = false;
  return out;
}

MeshInfo compute_mesh_info(const Mesh& mesh) {
  MeshInfo info;
  const std::size_t nf = mesh.triangles.size();
  info.degenerate.assign(nf, false);
  std::vector<Epick::Point_3> pts;
  pts.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) pts.emplace_back(p.x, p.y, p.z);

  const std::vector<std::uint32_t> id = weld_positions(mesh.vertices);
  std::vector<std::array<std::uint32_t, 3>> tris;  // welded, non-degenerate
  std::vector<std::uint32_t> face_of;              // input triangle per entry of tris
  tris.reserve(nf);
  face_of.reserve(nf);
  info.shell.assign(nf, MeshInfo::kNoShell);
  for (std::size_t f = 0; f < nf; ++f) {
    const glm::uvec3& t = mesh.triangles[f];
    if (CGAL::collinear(pts[t.x], pts[t.y], pts[t.z])) {
      info.degenerate[f] = true;
      ++info.degenerate_triangles;
      continue;
    }
    tris.push_back({id[t.x], id[t.y], id[t.z]});
    face_of.push_back(static_cast<std::uint32_t>(f));
  }
  if (tris.empty()) return info;  // nothing to be closed or manifold about

  // Directed edges, sorted: a directed edge used twice means inconsistent orientation or a
  // non-manifold edge.
  std::vector<DirectedEdge> directed;
  directed.reserve(tris.size() * 3);
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int k = 0; k < 3; ++k) directed.push_back({tris[i][k], tris[i][(k + 1) % 3], static_cast<std::uint32_t>(i)});
  std::sort(directed.begin(), directed.end());
  bool oriented = std::adjacent_find(directed.begin(), directed.end()) == directed.end();

  // Undirected edge uses.
  std::vector<DirectedEdge> undirected(directed.size());
  for (std::size_t i = 0; i < directed.size(); ++i)
    undirected[i] = {std::min(directed[i].a, directed[i].b), std::max(directed[i].a, directed[i].b), directed[i].tri};
  std::sort(undirected.begin(), undirected.end());
  // Shells: triangles sharing an undirected edge are in one component; a component with an
  // edge used other than twice is open.
  UnionFind comp;
  comp.parent.resize(tris.size());
  std::iota(comp.parent.begin(), comp.parent.end(), 0u);
  bool closed = true, edge_manifold = true;
  for (std::size_t i = 0; i < undirected.size();) {
    std::size_t j = i;
    while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
    std::size_t uses = j - i;
    if (uses != 2) closed = false;
    if (uses > 2) edge_manifold = false;
    for (std::size_t k = i + 1; k < j; ++k) comp.unite(undirected[i].tri, undirected[k].tri);
    i = j;
  }
  {
    std::vector<std::uint32_t> label(tris.size(), MeshInfo::kNoShell);  // by root
    for (std::size_t i = 0; i < tris.size(); ++i) {
      std::uint32_t& l = label[comp.find(static_cast<std::uint32_t>(i))];
      if (l == MeshInfo::kNoShell) {
        l = static_cast<std::uint32_t>(info.shell_closed.size());
        info.shell_closed.push_back(true);
      }
      info.shell[face_of[i]] = l;
    }
    for (std::size_t i = 0; i < undirected.size();) {
      std::size_t j = i;
      while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
      if (j - i != 2) info.shell_closed[label[comp.find(undirected[i].tri)]] = false;
      i = j;
    }
  }

  // Vertex-manifold: the link of every vertex (the opposite edges of its triangles) forms a
  // single connected fan or cycle. With edge-manifoldness and consistent orientation, link
  // vertices have degree <= 2, so one connected component is exactly one fan or cycle.
  bool vertex_manifold = true;
  if (edge_manifold && oriented) {
    std::uint32_t nv = 0;
    for (const auto& t : tris) nv = std::max({nv, t[0] + 1, t[1] + 1, t[2] + 1});
    std::vector<std::uint32_t> start(nv + 1, 0);
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> link(start[nv]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) link[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
    std::unordered_map<std::uint32_t, std::uint32_t> local;
    UnionFind uf;
    for (std::uint32_t v = 0; v < nv && vertex_manifold; ++v) {
      if (start[v] == start[v + 1]) continue;
      local.clear();
      uf.parent.clear();
      auto index = [&](std::uint32_t w) {
        auto [it, added] = local.emplace(w, static_cast<std::uint32_t>(uf.parent.size()));
        if (added) uf.parent.push_back(it->second);
        return it->second;
      };
      for (std::uint32_t e = start[v]; e < start[v + 1]; ++e) uf.unite(index(link[e].first), index(link[e].second));
      std::uint32_t root = uf.find(0);
      for (std::uint32_t k = 1; k < uf.parent.size(); ++k)
        if (uf.find(k) != root) {
          vertex_manifold = false;
          break;
        }
    }
  }

  info.closed = closed;
  info.manifold = edge_manifold && oriented && vertex_manifold;
  return info;
}

double signed_volume(const Mesh& mesh) {
  double v = 0.0;
  for (const glm::uvec3& t : mesh.triangles)
    v += tetra_volume(mesh.vertices[t.x], mesh.vertices[t.y], mesh.vertices[t.z]);
  return v;
}

std::vector<int> shell_solid_sides(const Mesh& mesh, const MeshInfo& info) {
  const std::size_t shells = info.shell_closed.size();
  std::vector<int> side(shells, 0);
  if (shells == 0 || info.shell.size() != mesh.triangles.size()) return side;
  for (std::uint32_t s = 0; s < shells; ++s)
    if (info.shell_closed[s]) side[s] = 1;  // until an edge or the volume says otherwise
  std::vector<double> volume(shells, 0.0);
  std::vector<Bounds> box(shells);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const std::uint32_t s = info.shell[f];
    if (s >= shells || !info.shell_closed[s]) continue;
    const glm::uvec3& t = mesh.triangles[f];
    const glm::dvec3 &a = mesh.vertices[t.x], &b = mesh.vertices[t.y], &c = mesh.vertices[t.z];
    volume[s] += tetra_volume(a, b, c);
    box[s].add(a), box[s].add(b), box[s].add(c);
  }
  // Consistently oriented: no directed edge twice within a shell (a closed shell's edges have
  // two uses each, so each appears once in each direction). A manifold mesh is oriented as a
  // whole (MeshInfo::manifold), so only the others are looked at edge by edge.
  if (!info.manifold) {
    const std::vector<std::uint32_t> id = weld_positions(mesh.vertices);
    std::vector<DirectedEdge> directed;  // (tri: the shell)
    directed.reserve(mesh.triangles.size() * 3);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const std::uint32_t s = info.shell[f];
      if (s >= shells || !info.shell_closed[s]) continue;
      const glm::uvec3& t = mesh.triangles[f];
      const std::uint32_t v[3] = {id[t.x], id[t.y], id[t.z]};
      for (int k = 0; k < 3; ++k) directed.push_back({v[k], v[(k + 1) % 3], s});
    }
    std::sort(directed.begin(), directed.end(), [](const DirectedEdge& x, const DirectedEdge& y) {
      return std::tie(x.tri, x.a, x.b) < std::tie(y.tri, y.a, y.b);
    });
    for (std::size_t i = 1; i < directed.size(); ++i)
      if (directed[i].tri == directed[i - 1].tri && directed[i].a == directed[i - 1].a &&
          directed[i].b == directed[i - 1].b)
        side[directed[i].tri] = 0;
  }
  for (std::uint32_t s = 0; s < shells; ++s) {
    if (side[s] == 0) continue;
    // (The volume about the box's corner would round less; the threshold is far above either.)
    const double diag = glm::length(box[s].max - box[s].min);
    if (!(std::abs(volume[s]) > 1e-6 * diag * diag * diag))
      side[s] = 0;
    else
      side[s] = volume[s] > 0.0 ? 1 : -1;
  }
  return side;
}

}  // namespace ofs

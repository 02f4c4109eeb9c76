// Small mesh builders shared by the exact-core tests: boxes, octahedra, tetrahedra, an n-gon
// shaft and a plate with the matching zero-clearance hole, a slab with fan-triangulated caps,
// and a scene wrapper.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "geometry/exact/exact.h"
#include "geometry/mesh_topology.h"
#include "geometry/scene.h"

namespace ofs::test {

inline Mesh box_mesh(glm::dvec3 lo, glm::dvec3 hi) {
  Mesh m;
  m.vertices = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  return m;
}

// Octahedron with centre c and "radius" r (vertices c +- r along each axis).
inline Mesh octahedron_mesh(glm::dvec3 c, double r) {
  Mesh m;
  m.vertices = {c + glm::dvec3(0, r, 0),  c + glm::dvec3(0, -r, 0), c + glm::dvec3(r, 0, 0),
                c + glm::dvec3(-r, 0, 0), c + glm::dvec3(0, 0, r),  c + glm::dvec3(0, 0, -r)};
  m.triangles = {{0, 4, 2}, {0, 2, 5}, {0, 5, 3}, {0, 3, 4}, {1, 2, 4}, {1, 5, 2}, {1, 3, 5}, {1, 4, 3}};
  return m;
}

// Tetrahedron with outward faces (p must not be coplanar).
inline Mesh tetra_mesh(glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3) {
  Mesh m;
  m.vertices = {p0, p1, p2, p3};
  const int f[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  for (const auto& t : f) {
    glm::dvec3 n = glm::cross(m.vertices[t[1]] - m.vertices[t[0]], m.vertices[t[2]] - m.vertices[t[0]]);
    if (glm::dot(n, m.vertices[t[3]] - m.vertices[t[0]]) > 0)
      m.triangles.push_back(glm::uvec3(t[0], t[2], t[1]));
    else
      m.triangles.push_back(glm::uvec3(t[0], t[1], t[2]));
  }
  return m;
}

// Regular n-gon ring points (x = r cos, z = r sin) at height y; the same doubles every call.
inline glm::dvec3 ring(int i, int n, double r, double y) {
  const double a = 2.0 * M_PI * (i % n) / n;
  return {r * std::cos(a), y, r * std::sin(a)};
}

// Closed n-gon prism (shaft) of radius r from y0 to y1, outward faces.
inline Mesh shaft_mesh(int n, double r, double y0, double y1) {
  Mesh m;
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, r, y0));
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, r, y1));
  auto B = [&](int i) { return unsigned(i % n); };
  auto T = [&](int i) { return unsigned(n + i % n); };
  for (int i = 0; i < n; ++i) {
    // side: outward (away from the axis); ring goes counter-clockwise seen from -y... check by
    // construction: (B i, T i, T i+1) has normal (dz, 0, -dx)-ish; orientation verified below.
    m.triangles.push_back({B(i), T(i), T(i + 1)});
    m.triangles.push_back({B(i), T(i + 1), B(i + 1)});
  }
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({B(0), B(i), B(i + 1)});  // bottom cap
    m.triangles.push_back({T(0), T(i + 1), T(i)});  // top cap
  }
  // Flip everything if the first side face points inward.
  const glm::dvec3 a = m.vertices[m.triangles[0].x], b = m.vertices[m.triangles[0].y], c = m.vertices[m.triangles[0].z];
  const glm::dvec3 nrm = glm::cross(b - a, c - a);
  if (glm::dot(nrm, glm::dvec3(a.x, 0, a.z)) < 0)
    for (auto& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

// Closed round plate (outer n-gon radius R) from y0 to y1 with an n-gon hole of radius r.
inline Mesh plate_mesh(int n, double r, double R, double y0, double y1) {
  Mesh m;
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, r, y0));  // inner bottom 0..n-1
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, r, y1));  // inner top n..2n-1
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, R, y0));  // outer bottom
  for (int i = 0; i < n; ++i) m.vertices.push_back(ring(i, n, R, y1));  // outer top
  auto IB = [&](int i) { return unsigned(i % n); };
  auto IT = [&](int i) { return unsigned(n + i % n); };
  auto OB = [&](int i) { return unsigned(2 * n + i % n); };
  auto OT = [&](int i) { return unsigned(3 * n + i % n); };
  std::vector<glm::uvec3> tris;
  for (int i = 0; i < n; ++i) {
    tris.push_back({IT(i), IT(i + 1), OT(i + 1)});  // top annulus (want +y)
    tris.push_back({IT(i), OT(i + 1), OT(i)});
    tris.push_back({IB(i), OB(i + 1), IB(i + 1)});  // bottom annulus (want -y)
    tris.push_back({IB(i), OB(i), OB(i + 1)});
    tris.push_back({OB(i), OT(i), OT(i + 1)});  // outer wall (want outward)
    tris.push_back({OB(i), OT(i + 1), OB(i + 1)});
    tris.push_back({IB(i), IT(i + 1), IT(i)});  // hole wall (want toward the axis)
    tris.push_back({IB(i), IB(i + 1), IT(i + 1)});
  }
  m.triangles = tris;
  // Orient by the top annulus: its normal must be +y; if not, flip all.
  const glm::dvec3 a = m.vertices[tris[0].x], b = m.vertices[tris[0].y], c = m.vertices[tris[0].z];
  if (glm::cross(b - a, c - a).y < 0)
    for (auto& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

// Closed slab [-hx, hx] x [y0, y1] x [-hz, hz] whose top and bottom faces are fans from their
// centres to n points per side of the rim (long slivers, like a lathe's or a rounded slab's
// cap), with one quad (two triangles) per rim segment on the sides. Outward oriented.
inline Mesh fan_slab_mesh(double hx, double hz, double y0, double y1, int n) {
  Mesh m;
  std::vector<glm::dvec2> rim;  // counter-clockwise seen from +y... fixed below by a check
  for (int i = 0; i < n; ++i) rim.push_back({-hx + 2 * hx * i / n, -hz});
  for (int i = 0; i < n; ++i) rim.push_back({hx, -hz + 2 * hz * i / n});
  for (int i = 0; i < n; ++i) rim.push_back({hx - 2 * hx * i / n, hz});
  for (int i = 0; i < n; ++i) rim.push_back({-hx, hz - 2 * hz * i / n});
  const unsigned r = static_cast<unsigned>(rim.size());
  for (const auto& p : rim) m.vertices.push_back({p.x, y1, p.y});  // top rim 0..r-1
  for (const auto& p : rim) m.vertices.push_back({p.x, y0, p.y});  // bottom rim r..2r-1
  m.vertices.push_back({0, y1, 0});                                // 2r: top centre
  m.vertices.push_back({0, y0, 0});                                // 2r+1: bottom centre
  for (unsigned i = 0; i < r; ++i) {
    const unsigned j = (i + 1) % r;
    m.triangles.push_back({2 * r, j, i});              // top (normal +y for this rim order)
    m.triangles.push_back({2 * r + 1, r + i, r + j});  // bottom
    m.triangles.push_back({i, j, r + j});              // side quad
    m.triangles.push_back({i, r + j, r + i});
  }
  const glm::dvec3 a = m.vertices[2 * r], b = m.vertices[1], c = m.vertices[0];
  if (glm::cross(b - a, c - a).y < 0)
    for (auto& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

inline Part make_part(const std::string& name, Mesh mesh) {
  Part p;
  p.name = name;
  p.mesh = std::move(mesh);
  p.info = compute_mesh_info(p.mesh);
  return p;
}

// A scene of parts; returns it finalized.
inline Scene make_scene(std::vector<Part> parts) {
  Scene s;
  s.source = "test";
  s.parts = std::move(parts);
  s.finalize();
  return s;
}

// Static side = all parts but `mover`.
inline std::vector<std::size_t> all_but(const Scene& s, std::size_t mover) {
  std::vector<std::size_t> v;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != mover) v.push_back(i);
  return v;
}

// Classify a mover mesh at translation t against static meshes (all closed by construction).
inline Relation classify_meshes(const Mesh& mover, const std::vector<Mesh>& statics, glm::dvec3 t) {
  std::vector<Part> parts;
  for (std::size_t i = 0; i < statics.size(); ++i) parts.push_back(make_part("s" + std::to_string(i), statics[i]));
  Scene s = make_scene(parts);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < statics.size(); ++i) idx.push_back(i);
  ExactStatic st(s, idx);
  ExactMover mv(make_part("m", mover));
  return classify(mv, t, st);
}

}  // namespace ofs::test

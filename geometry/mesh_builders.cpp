// Mesh builders (see mesh_builders.h): boxes, box unions, lofts, lathes, sweeps, slabs.
#include "geometry/mesh_builders.h"

#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "geometry/error.h"

namespace ofs {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kAngleTol = 1e-9;

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// |a - b| modulo 2 pi.
double angle_distance(double a, double b) { return std::fabs(std::remainder(a - b, kTwoPi)); }

glm::dvec3 unit(const glm::dvec3& v) { return v / std::sqrt(glm::dot(v, v)); }

std::uint32_t add_vertex(Mesh& m, const glm::dvec3& p) {
  m.vertices.push_back(snap_to_grid(p));
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

}  // namespace

UnitCircle unit_circle(int segments, double phase) {
  if (segments < 3) throw Error("unit_circle: segments must be >= 3 (got " + std::to_string(segments) + ")");
  UnitCircle c;
  for (int k = 0; k < segments; ++k) {
    double a = phase + kTwoPi * k / segments;
    c.angle.push_back(a);
    c.dir.emplace_back(std::cos(a), std::sin(a));
  }
  return c;
}

UnitCircle merge_polygon_angles(const UnitCircle& circle, const std::vector<glm::dvec2>& polygon_xz) {
  if (circle.size() == 0) throw Error("merge_polygon_angles: empty circle");
  const double phase = circle.angle.front();
  std::vector<std::pair<double, glm::dvec2>> all;
  for (std::size_t k = 0; k < circle.size(); ++k) all.emplace_back(circle.angle[k], circle.dir[k]);
  for (const auto& p : polygon_xz) {
    double a = std::atan2(p.y, p.x);
    while (a < phase) a += kTwoPi;
    while (a >= phase + kTwoPi) a -= kTwoPi;
    bool known = false;
    for (const auto& e : all) known = known || angle_distance(e.first, a) < kAngleTol;
    if (!known) all.emplace_back(a, glm::dvec2(std::cos(a), std::sin(a)));
  }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  UnitCircle out;
  for (const auto& e : all) {
    out.angle.push_back(e.first);
    out.dir.push_back(e.second);
  }
  return out;
}

std::vector<glm::dvec3> circle_loop(const UnitCircle& circle, double r, double y) {
  if (!(r > 0.0)) throw Error("circle_loop: radius must be > 0");
  std::vector<glm::dvec3> loop;
  loop.reserve(circle.size());
  for (const auto& d : circle.dir) loop.push_back(snap_to_grid(glm::dvec3(r * d.x, y, r * d.y)));
  return loop;
}

std::vector<glm::dvec3> polygon_loop(const UnitCircle& circle, const std::vector<glm::dvec2>& polygon_xz, double y) {
  const std::size_t np = polygon_xz.size();
  if (np < 3) throw Error("polygon_loop: polygon needs >= 3 vertices");
  std::vector<double> vertex_angle(np);
  std::vector<bool> used(np, false);
  for (std::size_t i = 0; i < np; ++i) vertex_angle[i] = std::atan2(polygon_xz[i].y, polygon_xz[i].x);
  std::vector<glm::dvec3> loop;
  loop.reserve(circle.size());
  for (std::size_t k = 0; k < circle.size(); ++k) {
    glm::dvec2 hit{0.0};
    bool found = false;
    for (std::size_t i = 0; i < np && !found; ++i) {
      if (angle_distance(vertex_angle[i], circle.angle[k]) < kAngleTol) {
        hit = polygon_xz[i];
        used[i] = found = true;
      }
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < np && !found; ++i) {
      const glm::dvec2 p = polygon_xz[i], e = polygon_xz[(i + 1) % np] - p, d = circle.dir[k];
      double den = cross2(d, e);
      if (den == 0.0) continue;
      double s = cross2(p, e) / den, t = cross2(p, d) / den;
      if (s > 0.0 && t >= -1e-12 && t <= 1.0 + 1e-12 && s < best) {
        best = s;
        hit = p + std::clamp(t, 0.0, 1.0) * e;
      }
    }
    if (!found && best == std::numeric_limits<double>::infinity())
      throw Error("polygon_loop: the ray at angle " + std::to_string(circle.angle[k]) +
                  " leaves the polygon nowhere (not star-shaped about the axis?)");
    loop.push_back(snap_to_grid(glm::dvec3(hit.x, y, hit.y)));
  }
  for (std::size_t i = 0; i < np; ++i)
    if (!used[i])
      throw Error("polygon_loop: polygon vertex " + std::to_string(i) +
                  " is on no circle direction (its corner would be cut); use merge_polygon_angles");
  return loop;
}

Mesh make_box(const glm::dvec3& min, const glm::dvec3& max) {
  if (!(min.x < max.x && min.y < max.y && min.z < max.z)) throw Error("make_box: min must be < max on every axis");
  return make_box_union({{min, max}});
}

Mesh make_box_union(const std::vector<std::pair<glm::dvec3, glm::dvec3>>& boxes) {
  if (boxes.empty()) throw Error("make_box_union: no boxes");
  std::array<std::vector<double>, 3> g;
  for (const auto& b : boxes) {
    glm::dvec3 lo = snap_to_grid(b.first), hi = snap_to_grid(b.second);
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) throw Error("make_box_union: a box has min >= max on some axis");
    for (int a = 0; a < 3; ++a) {
      g[a].push_back(lo[a]);
      g[a].push_back(hi[a]);
    }
  }
  for (auto& v : g) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  const std::array<std::size_t, 3> n{g[0].size() - 1, g[1].size() - 1, g[2].size() - 1};  // cells per axis
  auto cell_index = [&](std::array<std::size_t, 3> c) { return (c[0] * n[1] + c[1]) * n[2] + c[2]; };
  std::vector<char> solid(n[0] * n[1] * n[2], 0);
  for (std::size_t i = 0; i < n[0]; ++i)
    for (std::size_t j = 0; j < n[1]; ++j)
      for (std::size_t k = 0; k < n[2]; ++k) {
        glm::dvec3 c{(g[0][i] + g[0][i + 1]) * 0.5, (g[1][j] + g[1][j + 1]) * 0.5, (g[2][k] + g[2][k + 1]) * 0.5};
        for (const auto& b : boxes)
          if (glm::all(glm::greaterThan(c, b.first)) && glm::all(glm::lessThan(c, b.second)))
            solid[cell_index({i, j, k})] = 1;
      }
  auto is_solid = [&](std::array<long, 3> c) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= static_cast<long>(n[a])) return false;
    return solid[cell_index({std::size_t(c[0]), std::size_t(c[1]), std::size_t(c[2])})] != 0;
  };
  Mesh m;
  std::vector<std::int64_t> vid((n[0] + 1) * (n[1] + 1) * (n[2] + 1), -1);
  auto vertex = [&](std::array<std::size_t, 3> p) {
    std::int64_t& id = vid[(p[0] * (n[1] + 1) + p[1]) * (n[2] + 1) + p[2]];
    if (id < 0) id = add_vertex(m, {g[0][p[0]], g[1][p[1]], g[2][p[2]]});
    return static_cast<std::uint32_t>(id);
  };
  for (long i = 0; i < long(n[0]); ++i)
    for (long j = 0; j < long(n[1]); ++j)
      for (long k = 0; k < long(n[2]); ++k) {
        const std::array<long, 3> c{i, j, k};
        if (!is_solid(c)) continue;
        for (int a = 0; a < 3; ++a)
          for (int side = 0; side < 2; ++side) {
            std::array<long, 3> nb = c;
            nb[a] += side ? 1 : -1;
            if (is_solid(nb)) continue;
            const int b = (a + 1) % 3, cc = (a + 2) % 3;  // e_b x e_c = e_a
            std::array<std::uint32_t, 4> q;
            const int corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int v = 0; v < 4; ++v) {
              std::array<std::size_t, 3> p{std::size_t(i), std::size_t(j), std::size_t(k)};
              p[a] += side;
              p[b] += corners[v][0];
              p[cc] += corners[v][1];
              q[v] = vertex(p);
            }
            if (side) {  // normal +a
              m.triangles.emplace_back(q[0], q[1], q[2]);
              m.triangles.emplace_back(q[0], q[2], q[3]);
            } else {
              m.triangles.emplace_back(q[0], q[2], q[1]);
              m.triangles.emplace_back(q[0], q[3], q[2]);
            }
          }
      }
  return m;
}

Mesh make_loft(const std::vector<std::vector<glm::dvec3>>& loops, bool closed) {
  const std::size_t nl = loops.size();
  if (nl < 2) throw Error("make_loft: needs >= 2 loops");
  std::size_t n = 0;
  for (const auto& l : loops) n = std::max(n, l.size());
  if (n < 3) throw Error("make_loft: loops need >= 3 points");
  for (std::size_t i = 0; i < nl; ++i) {
    bool end = !closed && (i == 0 || i + 1 == nl);
    if (loops[i].size() != n && !(end && loops[i].size() == 1))
      throw Error("make_loft: loop " + std::to_string(i) + " has " + std::to_string(loops[i].size()) +
                  " points, expected " + std::to_string(n) + (end ? " (or 1 for an apex)" : ""));
  }
  // The ring sequence, with a centroid apex added before/after an open loft's full end loops.
  auto centroid = [&](const std::vector<glm::dvec3>& l) {
    glm::dvec3 c{0.0};
    for (const auto& p : l) c += p;
    c /= double(l.size());
    for (int a = 0; a < 3; ++a) {
      bool same = true;
      for (const auto& p : l) same = same && p[a] == l[0][a];
      if (same) c[a] = l[0][a];
    }
    return std::vector<glm::dvec3>{c};
  };
  std::vector<std::vector<glm::dvec3>> seq;
  if (!closed && loops.front().size() == n) seq.push_back(centroid(loops.front()));
  seq.insert(seq.end(), loops.begin(), loops.end());
  if (!closed && loops.back().size() == n) seq.push_back(centroid(loops.back()));

  Mesh m;
  std::vector<std::vector<std::uint32_t>> ids(seq.size());
  for (std::size_t i = 0; i < seq.size(); ++i)
    for (const auto& p : seq[i]) ids[i].push_back(add_vertex(m, p));
  const std::size_t bands = closed ? seq.size() : seq.size() - 1;
  for (std::size_t i = 0; i < bands; ++i) {
    const auto& a = ids[i];
    const auto& c = ids[(i + 1) % seq.size()];
    if (a.size() == 1 && c.size() == 1) throw Error("make_loft: two apexes in a row");
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t k1 = (k + 1) % n;
      auto A = [&](std::size_t j) { return a.size() == 1 ? a[0] : a[j]; };
      auto C = [&](std::size_t j) { return c.size() == 1 ? c[0] : c[j]; };
      if (a.size() != 1) m.triangles.emplace_back(A(k), C(k), A(k1));
      if (c.size() != 1) m.triangles.emplace_back(A(k1), C(k), C(k1));
    }
  }
  return m;
}

Mesh make_lathe(const std::vector<glm::dvec2>& profile_ry, const UnitCircle& circle, bool closed) {
  if (profile_ry.size() < 2) throw Error("make_lathe: profile needs >= 2 points");
  std::vector<std::vector<glm::dvec3>> loops;
  for (std::size_t i = 0; i < profile_ry.size(); ++i) {
    const glm::dvec2 p = profile_ry[i];
    bool end = !closed && (i == 0 || i + 1 == profile_ry.size());
    if (p.x < 0.0 || (p.x == 0.0 && !end))
      throw Error("make_lathe: profile point " + std::to_string(i) +
                  " has r <= 0 (only an open profile's end points may lie on the axis)");
    if (p.x == 0.0)
      loops.push_back({snap_to_grid(glm::dvec3(0.0, p.y, 0.0))});
    else
      loops.push_back(circle_loop(circle, p.x, p.y));
  }
  return make_loft(loops, closed);
}

Mesh make_prism(const std::vector<glm::dvec2>& polygon_xz, double y0, double y1) {
  if (polygon_xz.size() < 3) throw Error("make_prism: polygon needs >= 3 vertices");
  if (!(y0 < y1)) throw Error("make_prism: need y0 < y1");
  std::vector<glm::dvec3> bottom, top;
  for (const auto& p : polygon_xz) {
    bottom.emplace_back(p.x, y0, p.y);
    top.emplace_back(p.x, y1, p.y);
  }
  return make_loft({bottom, top});
}

Mesh make_sweep(const std::vector<glm::dvec2>& section_uv, const std::vector<glm::dvec3>& path,
                const glm::dvec3& up_hint, bool closed_path) {
  const std::size_t np = path.size();
  if (np < 2) throw Error("make_sweep: path needs >= 2 points");
  if (section_uv.size() < 3) throw Error("make_sweep: section needs >= 3 points");
  const std::size_t nseg = closed_path ? np : np - 1;
  std::vector<glm::dvec3> dir(nseg);
  for (std::size_t i = 0; i < nseg; ++i) {
    glm::dvec3 d = path[(i + 1) % np] - path[i];
    if (glm::dot(d, d) == 0.0) throw Error("make_sweep: path segment " + std::to_string(i) + " has zero length");
    dir[i] = unit(d);
  }
  std::vector<std::vector<glm::dvec3>> loops;
  for (std::size_t i = 0; i < np; ++i) {
    glm::dvec3 t;
    if (closed_path)
      t = dir[(i + nseg - 1) % nseg] + dir[i];
    else
      t = i == 0 ? dir[0] : i + 1 == np ? dir[nseg - 1] : dir[i - 1] + dir[i];
    if (glm::dot(t, t) == 0.0) throw Error("make_sweep: path reverses at point " + std::to_string(i));
    t = unit(t);
    glm::dvec3 u = up_hint - glm::dot(up_hint, t) * t;
    if (glm::dot(u, u) < 1e-24)
      throw Error("make_sweep: up_hint is parallel to the path at point " + std::to_string(i));
    u = unit(u);
    const glm::dvec3 v = glm::cross(u, t);
    std::vector<glm::dvec3> loop;
    for (const auto& s : section_uv) loop.push_back(path[i] + s.x * u + s.y * v);
    loops.push_back(std::move(loop));
  }
  return make_loft(loops, closed_path);
}

Mesh make_torus(double major_r, double minor_r, int major_segments, int minor_segments) {
  if (!(minor_r > 0.0 && minor_r < major_r)) throw Error("make_torus: need 0 < minor radius < major radius");
  UnitCircle big = unit_circle(major_segments), small = unit_circle(minor_segments);
  std::vector<glm::dvec3> path;
  for (const auto& d : big.dir) path.emplace_back(major_r * d.x, 0.0, major_r * d.y);
  std::vector<glm::dvec2> section;
  for (const auto& d : small.dir) section.push_back(minor_r * d);
  return make_sweep(section, path, {0.0, 1.0, 0.0}, true);
}

std::vector<glm::dvec2> rounded_rectangle(double hx, double hz, double rc, int corner_segments) {
  if (!(rc > 0.0 && rc < hx && rc < hz)) throw Error("rounded_rectangle: need 0 < corner radius < half extents");
  if (corner_segments < 1) throw Error("rounded_rectangle: corner_segments must be >= 1");
  const glm::dvec2 centres[4] = {
      {hx - rc, hz - rc}, {-(hx - rc), hz - rc}, {-(hx - rc), -(hz - rc)}, {hx - rc, -(hz - rc)}};
  std::vector<glm::dvec2> out;
  for (int c = 0; c < 4; ++c)
    for (int s = 0; s <= corner_segments; ++s) {
      double a = kTwoPi * 0.25 * (c + double(s) / corner_segments);
      out.push_back(centres[c] + rc * glm::dvec2(std::cos(a), std::sin(a)));
    }
  return out;
}

Mesh make_rounded_slab(double hx, double hz, double height, double rc, double e, int corner_segments,
                       int edge_segments) {
  if (!(e > 0.0 && e < rc && 2.0 * e < height))
    throw Error("make_rounded_slab: need 0 < e < corner radius and 2 e < height");
  if (edge_segments < 1) throw Error("make_rounded_slab: edge_segments must be >= 1");
  std::vector<std::vector<glm::dvec3>> loops;
  auto ring = [&](double inset, double y) {
    std::vector<glm::dvec3> l;
    for (const auto& p : rounded_rectangle(hx - inset, hz - inset, rc - inset, corner_segments))
      l.emplace_back(p.x, y, p.y);
    loops.push_back(std::move(l));
  };
  for (int s = 0; s <= edge_segments; ++s) {  // bottom edge: inset e -> 0
    double a = kTwoPi * 0.25 * s / edge_segments;
    ring(s == edge_segments ? 0.0 : e - e * std::sin(a), s == 0 ? 0.0 : e - e * std::cos(a));
  }
  for (int s = 0; s <= edge_segments; ++s) {  // top edge: inset 0 -> e
    double a = kTwoPi * 0.25 * s / edge_segments;
    ring(s == 0 ? 0.0 : e - e * std::cos(a), s == edge_segments ? height : height - e + e * std::sin(a));
  }
  return make_loft(loops, false);
}

Mesh translated(const Mesh& mesh, const glm::dvec3& offset) {
  Mesh out = mesh;
  for (auto& v : out.vertices) v = snap_to_grid(v + offset);
  return out;
}

void append_mesh(Mesh& dst, const Mesh& src) {
  const auto base = static_cast<std::uint32_t>(dst.vertices.size());
  dst.vertices.insert(dst.vertices.end(), src.vertices.begin(), src.vertices.end());
  for (const auto& t : src.triangles) dst.triangles.emplace_back(t.x + base, t.y + base, t.z + base);
}

}  // namespace ofs

// Building the exact core's structures once per drag: the static scene's and the mover's
// triangle sets (rest vertices, exact degeneracy filter, padded boxes) and their BVHs; plus
// to_string(Relation) and face_plane.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>

#include "geometry/error.h"
#include "geometry/exact_kernel.h"
#include "geometry/mesh_topology.h"

namespace ofs {

const char* to_string(Relation r) {
  switch (r) {
    case Relation::Separate: return "separate";
    case Relation::Contact: return "contact";
    case Relation::Penetrating: return "penetrating";
  }
  return "?";
}

namespace exact {
namespace {

// Exactly collinear (or repeated) vertices: cross product of the edges is exactly zero.
bool degenerate(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  // Fast certain "no": a cross-product component far above its rounding error bound.
  {
    const glm::dvec3 u = b - a, v = c - a, n = glm::cross(u, v);
    const double m = std::max({std::abs(u.x), std::abs(u.y), std::abs(u.z)}) *
                     std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    const double nm = std::max({std::abs(n.x), std::abs(n.y), std::abs(n.z)});
    if (std::isfinite(nm) && nm > 1e-12 * m && m > 1e-290) return false;
  }
  {
    Protect protect;
    try {
      const P3<IA> pa(a), pb(b), pc(c);
      return is_zero(cross(pb - pa, pc - pa));
    } catch (const Uncertain&) {
    }
  }
  const P3<EX> pa(a), pb(b), pc(c);
  return is_zero(cross(pb - pa, pc - pa));
}

// BVH build: centroids sorted along a 63-bit Morton (Z-order) curve by an LSD radix sort, then
// split top-down at the highest Morton bit that differs within a range (a linear BVH; the
// index median where all codes are equal), boxes unioned bottom-up. O(F) after the sort.
std::uint64_t spread3(std::uint64_t v) {  // 21 bits -> every third bit
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

struct BuildCtx {
  const std::vector<Box>& boxes;
  const std::vector<std::uint64_t>& code;  // sorted, parallel to out.prim
  Bvh& out;
};

void build_rec(BuildCtx& c, std::uint32_t node, std::uint32_t first, std::uint32_t count) {
  Bvh::Node& nd = c.out.nodes[node];
  if (count <= 4) {
    Box box;
    for (std::uint32_t i = first; i < first + count; ++i) box.add(c.boxes[c.out.prim[i]]);
    nd.box = box;
    nd.first = first;
    nd.count = count;
    return;
  }
  const std::uint64_t a = c.code[first], b = c.code[first + count - 1];
  std::uint32_t split = first + count / 2;
  if (a != b) {
    // First index whose code has the highest differing bit set.
    const int bit = 63 - __builtin_clzll(a ^ b);
    const std::uint64_t mask = ~0ULL << bit;
    const std::uint64_t target = (a & mask) | (1ULL << bit);
    split = static_cast<std::uint32_t>(
        std::lower_bound(c.code.begin() + first, c.code.begin() + first + count, target) - c.code.begin());
  }
  const std::uint32_t left = static_cast<std::uint32_t>(c.out.nodes.size());
  c.out.nodes.emplace_back();
  c.out.nodes.emplace_back();
  c.out.nodes[node].first = left;
  c.out.nodes[node].count = 0;
  build_rec(c, left, first, split - first);
  build_rec(c, left + 1, split, first + count - split);
  Box box = c.out.nodes[left].box;
  box.add(c.out.nodes[left + 1].box);
  c.out.nodes[node].box = box;
}

// Rest vertices of a part and its non-degenerate triangles appended to set, grouped by shell
// (MeshInfo::shell; the part's own info when it is filled in for this mesh, else computed):
// its closed shells first, in shell order, then its open shells, then the triangles the info
// calls degenerate (one open group; the exact test here may keep one). Each non-empty group
// is appended to shells (first_tri in set's numbering) and every triangle's shell index to
// shell_of; closed_tris counts the triangles of the closed shells. tri_index (optional) gets
// the part's triangle index per appended triangle.
// Throws ofs::Error on an index out of range.
void append_part(const Part& part, TriSet& set, std::vector<std::uint32_t>* tri_index,
                 std::vector<ShellRec>& shells, std::vector<std::uint32_t>& shell_of,
                 std::uint32_t& closed_tris) {
  const std::vector<glm::dvec3> v = part.world_vertices_at_rest();
  const std::size_t nf = part.mesh.triangles.size();
  for (std::size_t i = 0; i < nf; ++i) {
    const glm::uvec3& tr = part.mesh.triangles[i];
    if (tr.x >= v.size() || tr.y >= v.size() || tr.z >= v.size())
      throw Error("part '" + part.name + "': triangle " + std::to_string(i) +
                  " indexes a vertex out of range (" + std::to_string(v.size()) + " vertices)");
  }
  MeshInfo computed;
  const bool own = part.info.degenerate.size() == nf && part.info.shell.size() == nf;
  if (!own) computed = compute_mesh_info(part.mesh);
  const MeshInfo& info = own ? part.info : computed;
  // Group of each shell: closed shells 0..nc-1, open ones after, degenerate ones last (ns).
  const std::size_t ns = info.shell_closed.size();
  std::vector<std::uint32_t> group(ns + 1);
  std::uint32_t ng = 0;
  for (std::size_t k = 0; k < ns; ++k)
    if (info.shell_closed[k]) group[k] = ng++;
  const std::uint32_t n_closed_groups = ng;
  for (std::size_t k = 0; k < ns; ++k)
    if (!info.shell_closed[k]) group[k] = ng++;
  group[ns] = ng++;
  auto group_of = [&](std::size_t i) {
    const std::uint32_t sh = info.shell[i];
    return group[sh < ns ? sh : ns];
  };
  // Counting sort of the triangles by group (stable: each shell keeps the mesh's order).
  std::vector<std::uint32_t> start(ng + 1, 0), order(nf);
  for (std::size_t i = 0; i < nf; ++i) ++start[group_of(i) + 1];
  for (std::uint32_t g = 0; g < ng; ++g) start[g + 1] += start[g];
  for (std::size_t i = 0; i < nf; ++i) order[start[group_of(i)]++] = static_cast<std::uint32_t>(i);

  const std::uint32_t base = static_cast<std::uint32_t>(set.verts.size());
  set.verts.insert(set.verts.end(), v.begin(), v.end());
  // Grown geometrically: an exact reserve per part would copy everything once per part.
  auto grow = [n = nf](auto& vec) {
    if (vec.capacity() < vec.size() + n) vec.reserve(std::max(vec.size() + n, 2 * vec.capacity()));
  };
  grow(set.tris);
  grow(set.flt);
  grow(shell_of);
  if (tri_index) grow(*tri_index);
  closed_tris = 0;
  std::uint32_t cur = 0xffffffffu;
  for (const std::uint32_t i : order) {
    const glm::uvec3& tr = part.mesh.triangles[i];
    if (degenerate(v[tr.x], v[tr.y], v[tr.z])) continue;
    const std::uint32_t g = group_of(i);
    if (g != cur) {
      cur = g;
      ShellRec sh;
      sh.first_tri = static_cast<std::uint32_t>(set.tris.size());
      sh.closed = g < n_closed_groups;
      shells.push_back(sh);
    }
    ++shells.back().tri_count;
    if (shells.back().closed) ++closed_tris;
    shell_of.push_back(static_cast<std::uint32_t>(shells.size() - 1));
    set.tris.push_back(glm::uvec3(tr.x + base, tr.y + base, tr.z + base));
    set.flt.push_back(make_tri_filter(v[tr.x], v[tr.y], v[tr.z]));
    if (tri_index) tri_index->push_back(i);
  }
}

bool part_closed(const Part& part) {
  if (part.info.degenerate.size() == part.mesh.triangles.size()) return part.info.closed;
  return compute_mesh_info(part.mesh).closed;
}

}  // namespace

void Bvh::build(const std::vector<Box>& boxes) {
  nodes.clear();
  const std::size_t n = boxes.size();
  prim.resize(n);
  std::iota(prim.begin(), prim.end(), 0u);
  if (boxes.empty()) return;
  Box cb;
  for (const Box& b : boxes) cb.add((b.lo + b.hi) * 0.5);
  const glm::dvec3 ext = cb.hi - cb.lo;
  glm::dvec3 scale(0.0);
  for (int k = 0; k < 3; ++k)
    if (ext[k] > 0 && std::isfinite(ext[k])) scale[k] = 2097151.0 / ext[k];
  std::vector<std::uint64_t> code(n), code2(n);
  std::vector<std::uint32_t> prim2(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 c = (boxes[i].lo + boxes[i].hi) * 0.5;
    std::uint64_t q[3];
    for (int k = 0; k < 3; ++k) {
      const double v = (c[k] - cb.lo[k]) * scale[k];
      q[k] = v >= 0 && v <= 2097151.0 ? static_cast<std::uint64_t>(v) : 0;  // NaN -> 0
    }
    code[i] = spread3(q[0]) << 2 | spread3(q[1]) << 1 | spread3(q[2]);
  }
  // LSD radix sort by 8-bit digits (passes where every digit is equal are skipped).
  for (int shift = 0; shift < 64; shift += 8) {
    std::size_t count[257] = {0};
    for (std::size_t i = 0; i < n; ++i) ++count[((code[i] >> shift) & 255) + 1];
    if (count[((code[0] >> shift) & 255) + 1] == n) continue;
    for (int k = 0; k < 256; ++k) count[k + 1] += count[k];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t dst = count[(code[i] >> shift) & 255]++;
      code2[dst] = code[i];
      prim2[dst] = prim[i];
    }
    code.swap(code2);
    prim.swap(prim2);
  }
  BuildCtx c{boxes, code, *this};
  nodes.reserve(2 * n / 2 + 2);
  nodes.emplace_back();
  build_rec(c, 0, 0, static_cast<std::uint32_t>(n));
}

}  // namespace exact

ExactStatic::ExactStatic(const Scene& scene, const std::vector<std::size_t>& parts)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  for (std::size_t pi : parts) {
    if (pi >= scene.parts.size())
      throw Error("exact scene: part index " + std::to_string(pi) + " is out of range (scene has " +
                  std::to_string(scene.parts.size()) + " parts)");
    const Part& part = scene.parts[pi];
    Impl::PartRec rec;
    rec.scene_part = pi;
    rec.offset = part.translation;
    rec.closed = exact::part_closed(part);
    rec.first_tri = static_cast<std::uint32_t>(s.set.tris.size());
    rec.first_shell = static_cast<std::uint32_t>(s.shells.size());
    std::vector<std::uint32_t> idx;
    exact::append_part(part, s.set, &idx, s.shells, s.shell_of, rec.closed_tris);
    rec.shell_count = static_cast<std::uint32_t>(s.shells.size()) - rec.first_shell;
    rec.tri_count = static_cast<std::uint32_t>(s.set.tris.size()) - rec.first_tri;
    rec.first_face = part.first_face;
    rec.face_count = static_cast<std::uint32_t>(part.mesh.triangles.size());
    rec.face_base = static_cast<std::uint32_t>(s.tri_of_face.size());
    s.tri_of_face.resize(s.tri_of_face.size() + rec.face_count, Impl::kNoTri);
    for (std::size_t k = 0; k < idx.size(); ++k) s.tri_of_face[rec.face_base + idx[k]] = rec.first_tri + static_cast<std::uint32_t>(k);
    for (std::uint32_t i : idx) {
      s.face_id.push_back(part.first_face + i);
      s.part_of.push_back(static_cast<std::uint32_t>(s.parts.size()));
    }
    s.parts.push_back(rec);
  }
  double scale = 0.0;
  for (const auto& v : s.set.verts) scale = std::max(scale, exact::max_abs(v));
  for (const auto& p : s.parts) scale = std::max(scale, scale + exact::max_abs(p.offset));
  s.scale = scale;
  const double pad = exact::pad_for(scale);
  s.set.boxes.resize(s.set.tris.size());
  for (std::size_t i = 0; i < s.set.tris.size(); ++i) {
    exact::Box b;
    for (int k = 0; k < 3; ++k) b.add(s.set.a(static_cast<std::uint32_t>(i), k));
    s.parts[s.part_of[i]].rest.add(b);
    s.shells[s.shell_of[i]].rest.add(b);
    const glm::dvec3& off = s.parts[s.part_of[i]].offset;
    b = exact::shifted(b, off, pad);
    s.set.boxes[i] = b;
    s.parts[s.part_of[i]].box.add(b);
    s.shells[s.shell_of[i]].box.add(b);
    s.bounds.add(b);
  }
  s.set.bvh.build(s.set.boxes);
  {
    std::vector<glm::dvec3> offsets;
    for (const Impl::PartRec& p : s.parts) offsets.push_back(p.offset);
    exact::build_slabs(s.set, &s.part_of, &offsets);
  }
  // Node parts, children after parents in the node array: fill from the back.
  const std::vector<exact::Bvh::Node>& nodes = s.set.bvh.nodes;
  s.node_part.assign(nodes.size(), Impl::kMixed);
  for (std::size_t n = nodes.size(); n-- > 0;) {
    const exact::Bvh::Node& nd = nodes[n];
    std::uint32_t p;
    if (nd.count) {
      p = s.part_of[s.set.bvh.prim[nd.first]];
      for (std::uint32_t x = nd.first + 1; x < nd.first + nd.count; ++x)
        if (s.part_of[s.set.bvh.prim[x]] != p) p = Impl::kMixed;
    } else {
      p = s.node_part[nd.first] == s.node_part[nd.first + 1] ? s.node_part[nd.first] : Impl::kMixed;
    }
    s.node_part[n] = p;
  }
}

std::vector<std::uint32_t> ExactStatic::Impl::tris_of_faces(const std::vector<std::uint32_t>& face_ids) const {
  std::vector<std::uint32_t> out;
  out.reserve(face_ids.size());
  std::size_t last = 0;
  for (std::uint32_t f : face_ids) {
    if (parts.empty()) break;
    if (!(f >= parts[last].first_face && f - parts[last].first_face < parts[last].face_count)) {
      last = parts.size();
      for (std::size_t i = 0; i < parts.size(); ++i)
        if (f >= parts[i].first_face && f - parts[i].first_face < parts[i].face_count) {
          last = i;
          break;
        }
      if (last == parts.size()) {
        last = 0;
        continue;  // not a face of this static set: ignored
      }
    }
    const std::uint32_t tri = tri_of_face[parts[last].face_base + (f - parts[last].first_face)];
    if (tri != kNoTri) out.push_back(tri);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::uint32_t> ExactStatic::faces_near(const glm::dvec3& lo, const glm::dvec3& hi) const {
  const Impl& s = *impl_;
  std::vector<std::uint32_t> out;
  const exact::Bvh& bvh = s.set.bvh;
  if (bvh.empty()) return out;
  exact::Box q;
  q.lo = lo, q.hi = hi;
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t n = stack.back();
    stack.pop_back();
    const exact::Bvh::Node& nd = bvh.nodes[n];
    if (!exact::overlap(nd.box, q)) continue;
    const std::uint32_t p = s.node_part[n];
    if (p != Impl::kMixed && s.parts[p].ignored) continue;
    if (!nd.count) {
      stack.push_back(nd.first);
      stack.push_back(nd.first + 1);
      continue;
    }
    for (std::uint32_t x = nd.first; x < nd.first + nd.count; ++x) {
      const std::uint32_t t = bvh.prim[x];
      if (!s.parts[s.part_of[t]].ignored && exact::overlap(s.set.boxes[t], q)) out.push_back(s.face_id[t]);
    }
  }
  return out;
}

ExactStatic::~ExactStatic() = default;
ExactStatic::ExactStatic(ExactStatic&&) noexcept = default;
std::size_t ExactStatic::triangle_count() const { return impl_->set.tris.size(); }

ExactMover::ExactMover(const Part& part) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  static std::atomic<std::uint64_t> next_id{1};
  m.id = next_id++;
  exact::append_part(part, m.set, &m.tri_index, m.shells, m.shell_of, m.closed_tris);
  m.closed = exact::part_closed(part);
  double scale = 0.0;
  for (const auto& v : m.set.verts) scale = std::max(scale, exact::max_abs(v));
  m.scale = scale;
  m.set.boxes.resize(m.set.tris.size());
  for (std::size_t i = 0; i < m.set.tris.size(); ++i) {
    exact::Box b;
    for (int k = 0; k < 3; ++k) b.add(m.set.a(static_cast<std::uint32_t>(i), k));
    m.set.boxes[i] = b;
    m.box.add(b);
    m.shells[m.shell_of[i]].rest.add(b);
  }
  m.set.bvh.build(m.set.boxes);
  exact::build_slabs(m.set, nullptr, nullptr);
}

ExactMover::~ExactMover() = default;
ExactMover::ExactMover(ExactMover&&) noexcept = default;
std::size_t ExactMover::triangle_count() const { return impl_->set.tris.size(); }

std::optional<FacePlane> face_plane(const Scene& scene, std::uint32_t face_id) {
  const FaceRef ref = scene.face(face_id);
  const Part& part = scene.parts[ref.part];
  const glm::uvec3 tr = part.mesh.triangles[ref.triangle];
  const std::size_t nv = part.mesh.vertices.size();
  if (tr.x >= nv || tr.y >= nv || tr.z >= nv)
    throw Error("part '" + part.name + "': face " + std::to_string(face_id) +
                " indexes a vertex out of range");
  const glm::dvec3 a = part.world_vertex(tr.x), b = part.world_vertex(tr.y),
                   c = part.world_vertex(tr.z);
  if (exact::degenerate(part.mesh.vertices[tr.x], part.mesh.vertices[tr.y],
                        part.mesh.vertices[tr.z]) ||
      exact::degenerate(a, b, c))
    return std::nullopt;
  glm::dvec3 n = glm::cross(b - a, c - a);
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  return FacePlane{n / len, a};
}

}  // namespace ofs

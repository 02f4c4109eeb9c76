// Building the exact core's structures once per drag: the static scene's and the mover's
// triangle sets (rest vertices, exact degeneracy filter, padded boxes) and their BVHs; plus
// to_string(Relation) and face_plane.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string>

#include "geometry/error.h"
#include "geometry/exact/internal/kernel.h"
#include "geometry/mesh_order.h"
#include "geometry/mesh_topology.h"
#include "geometry/parallel.h"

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

// BVH build: centroids sorted along a 63-bit Morton (Z-order) curve (morton_code) by an LSD radix sort, then
// split top-down at the highest Morton bit that differs within a range (a linear BVH; the
// index median where all codes are equal), boxes unioned bottom-up. O(F) after the sort.
struct BuildCtx {
  const BigVector<Box>& boxes;
  const BigVector<std::uint64_t>& code;  // sorted, parallel to prim
  const BigVector<std::uint32_t>& prim;
  BigVector<Bvh::Node>& nodes;  // the built nodes, children after parents
};

// Where a range of sorted codes splits: the first index whose code has the highest bit that
// differs within the range set (the index median where all codes are equal).
std::uint32_t split_at(const BigVector<std::uint64_t>& code, std::uint32_t first, std::uint32_t count) {
  const std::uint64_t a = code[first], b = code[first + count - 1];
  if (a == b) return first + count / 2;
  const int bit = 63 - __builtin_clzll(a ^ b);
  const std::uint64_t mask = ~0ULL << bit;
  const std::uint64_t target = (a & mask) | (1ULL << bit);
  return static_cast<std::uint32_t>(std::lower_bound(code.begin() + first, code.begin() + first + count, target) -
                                    code.begin());
}

void build_rec(BuildCtx& c, std::uint32_t node, std::uint32_t first, std::uint32_t count) {
  Bvh::Node& nd = c.nodes[node];
  if (count <= 4) {
    Box box;
    for (std::uint32_t i = first; i < first + count; ++i) box.add(c.boxes[c.prim[i]]);
    nd.box = box;
    nd.first = first;
    nd.count = count;
    return;
  }
  const std::uint32_t split = split_at(c.code, first, count);
  const std::uint32_t left = static_cast<std::uint32_t>(c.nodes.size());
  c.nodes.emplace_back();
  c.nodes.emplace_back();
  c.nodes[node].first = left;
  c.nodes[node].count = 0;
  build_rec(c, left, first, split - first);
  build_rec(c, left + 1, split, first + count - split);
  Box box = c.nodes[left].box;
  box.add(c.nodes[left + 1].box);
  c.nodes[node].box = box;
}

// The tree over prim[first, first + count), its root at 0.
BigVector<Bvh::Node> build_tree(const BigVector<Box>& boxes, const BigVector<std::uint64_t>& code,
                                const BigVector<std::uint32_t>& prim, std::uint32_t first, std::uint32_t count) {
  BigVector<Bvh::Node> nodes;
  nodes.reserve(count + 2);
  nodes.emplace_back();
  BuildCtx c{boxes, code, prim, nodes};
  build_rec(c, 0, first, count);
  return nodes;
}

// Rest vertices of a part and its non-degenerate triangles appended to set, grouped by shell
// (MeshInfo::shell; the part's own info when it is filled in for this mesh, else computed):
// its closed shells first, in shell order, then its open shells, then the triangles the info
// calls degenerate (one open group; the exact test here may keep one). Each non-empty group
// is appended to shells (first_tri in set's numbering) and every triangle's shell index to
// shell_of; closed_tris counts the triangles of the closed shells. tri_index (optional) gets
// the part's triangle index per appended triangle. The vertices, the degeneracy tests and the
// filters are computed in parallel chunks (geometry/parallel.h); the result does not depend on
// their number. Callers reserve the vectors (reserve_set): growing them here would copy.
// Throws ofs::Error on an index out of range.
void append_part(const Part& part, TriSet& set, std::vector<std::uint32_t>* tri_index, std::vector<ShellRec>& shells,
                 BigVector<std::uint32_t>& shell_of, std::uint32_t& closed_tris) {
  const std::size_t nv = part.mesh.vertices.size(), nf = part.mesh.triangles.size();
  for (std::size_t i = 0; i < nf; ++i) {
    const glm::uvec3& tr = part.mesh.triangles[i];
    if (tr.x >= nv || tr.y >= nv || tr.z >= nv)
      throw Error("part '" + part.name + "': triangle " + std::to_string(i) + " indexes a vertex out of range (" +
                  std::to_string(nv) + " vertices)");
  }
  MeshInfo computed;
  const MeshInfo& info = mesh_info_of(part, computed);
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
  set.verts.resize(base + nv);
  glm::dvec3* v = set.verts.data() + base;
  parallel_for(nv, 1u << 15, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) v[i] = part.rest_vertex(i);
  });
  std::vector<char> keep(nf);
  parallel_for(nf, 1u << 14, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      const glm::uvec3& tr = part.mesh.triangles[order[j]];
      keep[j] = !degenerate(v[tr.x], v[tr.y], v[tr.z]);
    }
  });
  closed_tris = 0;
  const std::size_t first = set.tris.size();
  std::uint32_t cur = 0xffffffffu;
  for (std::size_t j = 0; j < nf; ++j) {
    if (!keep[j]) continue;
    const std::uint32_t i = order[j];
    const glm::uvec3& tr = part.mesh.triangles[i];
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
    if (tri_index) tri_index->push_back(i);
  }
  set.flt.resize(set.tris.size());
  parallel_for(set.tris.size() - first, 1u << 14, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t t = first + b; t < first + e; ++t) {
      const glm::uvec3& tr = set.tris[t];
      set.flt[t] = make_tri_filter(set.verts[tr.x], set.verts[tr.y], set.verts[tr.z]);
    }
  });
}

// Room for `tris` more triangles and `verts` more vertices in set and its per-triangle lists.
void reserve_set(TriSet& set, BigVector<std::uint32_t>& shell_of, std::vector<std::uint32_t>* tri_index,
                 std::size_t tris, std::size_t verts) {
  set.verts.reserve(set.verts.size() + verts);
  set.tris.reserve(set.tris.size() + tris);
  set.flt.reserve(set.flt.size() + tris);
  shell_of.reserve(shell_of.size() + tris);
  if (tri_index) tri_index->reserve(tri_index->size() + tris);
}

// Every triangle's box (its rest vertices' exact box, moved by its shell's offset and padded by
// pad; with no offsets and pad 0 it is the exact rest box) into set.boxes, and every shell's
// rest box and box (the union of its triangles'). Shells are contiguous ranges of triangles: a
// chunk of triangles adds to the shells it covers through its own list, merged in chunk order.
void triangle_boxes(TriSet& set, std::vector<ShellRec>& shells, const BigVector<std::uint32_t>& shell_of,
                    const std::vector<glm::dvec3>* shell_offset, double pad) {
  const std::size_t n = set.tris.size();
  set.boxes.resize(n);
  struct Partial {
    std::uint32_t shell;
    Box rest, box;
  };
  constexpr std::size_t kChunk = 1u << 15;
  std::vector<std::vector<Partial>> partial(parallel_chunks(n, kChunk));
  parallel_for(n, kChunk, [&](std::size_t c, std::size_t b, std::size_t e) {
    std::vector<Partial>& out = partial[c];
    for (std::size_t i = b; i < e; ++i) {
      const std::uint32_t t = static_cast<std::uint32_t>(i), k = shell_of[i];
      Box r;
      for (int j = 0; j < 3; ++j) r.add(set.a(t, j));
      const Box w = shell_offset ? shifted(r, (*shell_offset)[k], pad) : r;
      set.boxes[i] = w;
      if (out.empty() || out.back().shell != k) out.push_back({k, Box(), Box()});
      out.back().rest.add(r);
      out.back().box.add(w);
    }
  });
  for (const std::vector<Partial>& list : partial)
    for (const Partial& p : list) shells[p.shell].rest.add(p.rest), shells[p.shell].box.add(p.box);
}

bool part_closed(const Part& part) {
  MeshInfo computed;
  return mesh_info_of(part, computed).closed;
}

}  // namespace

void Bvh::build(const BigVector<Box>& boxes) {
  nodes.clear();
  const std::size_t n = boxes.size();
  prim.resize(n);
  std::iota(prim.begin(), prim.end(), 0u);
  if (boxes.empty()) return;
  Box cb;
  for (const Box& b : boxes) cb.add((b.lo + b.hi) * 0.5);
  const glm::dvec3 scale = morton_scale(cb.hi - cb.lo);
  BigVector<std::uint64_t> code(n), code2(n);
  BigVector<std::uint32_t> prim2(n);
  parallel_for(n, 1u << 15, [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) code[i] = morton_code((boxes[i].lo + boxes[i].hi) * 0.5, cb.lo, scale);
  });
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
  const std::uint32_t count = static_cast<std::uint32_t>(n);
  if (count <= 4 || parallel_chunks(n, 1u << 16) == 1) {
    nodes = build_tree(boxes, code, prim, 0, count);
    return;
  }
  // The two halves on two threads, laid out as the one-thread build lays them: [root, left
  // root, right root, the left subtree's other nodes, the right one's]. The left half is built
  // in place (its root at 1, its nodes appended after the first three); the right one into its
  // own array (its root at 0), moved after the left's. (Both into their own arrays and spliced
  // cost 20 ms more at 1M triangles: a second copy of half the tree to touch and move.)
  const std::uint32_t split = split_at(code, 0, count);
  nodes.reserve(count + 2);
  nodes.resize(3);
  BuildCtx in_place{boxes, code, prim, nodes};
  BigVector<Node> right;
  parallel_pair([&] { build_rec(in_place, 1, 0, split); },
                [&] { right = build_tree(boxes, code, prim, split, count - split); });
  const std::uint32_t rest_at = static_cast<std::uint32_t>(nodes.size());
  nodes.resize(rest_at + right.size() - 1);
  for (std::size_t k = 0; k < right.size(); ++k) {
    Node nd = right[k];
    if (!nd.count) nd.first = nd.first - 1 + rest_at;  // inner: its child pair, moved
    nodes[k == 0 ? 2 : rest_at + k - 1] = nd;
  }
  nodes[0].first = 1;
  nodes[0].count = 0;
  nodes[0].box = nodes[1].box;
  nodes[0].box.add(nodes[2].box);
}

}  // namespace exact

ExactStatic::ExactStatic(const Scene& scene, const std::vector<std::size_t>& parts) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  std::size_t total_tris = 0, total_verts = 0;
  for (std::size_t pi : parts) {
    if (pi >= scene.parts.size())
      throw Error("exact scene: part index " + std::to_string(pi) + " is out of range (scene has " +
                  std::to_string(scene.parts.size()) + " parts)");
    total_tris += scene.parts[pi].mesh.triangles.size();
    total_verts += scene.parts[pi].mesh.vertices.size();
  }
  exact::reserve_set(s.set, s.shell_of, nullptr, total_tris, total_verts);
  s.face_id.reserve(total_tris);
  s.part_of.reserve(total_tris);
  s.tri_of_face.reserve(total_tris);
  for (std::size_t pi : parts) {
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
    for (std::size_t k = 0; k < idx.size(); ++k)
      s.tri_of_face[rec.face_base + idx[k]] = rec.first_tri + static_cast<std::uint32_t>(k);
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
  std::vector<glm::dvec3> shell_offset(s.shells.size());
  for (const Impl::PartRec& p : s.parts) std::fill_n(shell_offset.begin() + p.first_shell, p.shell_count, p.offset);
  exact::triangle_boxes(s.set, s.shells, s.shell_of, &shell_offset, pad);
  for (Impl::PartRec& p : s.parts) {
    for (std::uint32_t k = p.first_shell; k < p.first_shell + p.shell_count; ++k)
      p.rest.add(s.shells[k].rest), p.box.add(s.shells[k].box);
    s.bounds.add(p.box);
  }
  s.set.bvh.build(s.set.boxes);
  {
    std::vector<glm::dvec3> offsets;
    for (const Impl::PartRec& p : s.parts) offsets.push_back(p.offset);
    exact::build_slabs(s.set, &s.part_of, &offsets);
  }
  // Node parts, children after parents in the node array: fill from the back.
  const auto& nodes = s.set.bvh.nodes;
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
  exact::reserve_set(m.set, m.shell_of, &m.tri_index, part.mesh.triangles.size(), part.mesh.vertices.size());
  exact::append_part(part, m.set, &m.tri_index, m.shells, m.shell_of, m.closed_tris);
  m.closed = exact::part_closed(part);
  double scale = 0.0;
  for (const auto& v : m.set.verts) scale = std::max(scale, exact::max_abs(v));
  m.scale = scale;
  exact::triangle_boxes(m.set, m.shells, m.shell_of, nullptr, 0.0);
  for (const exact::ShellRec& sh : m.shells) m.box.add(sh.rest);
  m.set.bvh.build(m.set.boxes);
  exact::build_slabs(m.set, nullptr, nullptr);
}

ExactMover::~ExactMover() = default;
ExactMover::ExactMover(ExactMover&&) noexcept = default;
std::size_t ExactMover::triangle_count() const { return impl_->set.tris.size(); }

void prepare_exact_memory(const Scene& scene) {
  if (scene.parts.empty()) return;
  std::vector<std::size_t> all(scene.parts.size());
  std::size_t largest = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i] = i;
    if (scene.parts[i].mesh.triangles.size() > scene.parts[largest].mesh.triangles.size()) largest = i;
  }
  {
    const ExactStatic everything(scene, all);  // dropped here: its blocks stay cached
  }
  const ExactMover mover(scene.parts[largest]);
}

std::optional<FacePlane> face_plane(const Scene& scene, std::uint32_t face_id) {
  const FaceRef ref = scene.face(face_id);
  const Part& part = scene.parts[ref.part];
  const glm::uvec3 tr = part.mesh.triangles[ref.triangle];
  const std::size_t nv = part.mesh.vertices.size();
  if (tr.x >= nv || tr.y >= nv || tr.z >= nv)
    throw Error("part '" + part.name + "': face " + std::to_string(face_id) + " indexes a vertex out of range");
  const glm::dvec3 a = part.world_vertex(tr.x), b = part.world_vertex(tr.y), c = part.world_vertex(tr.z);
  if (exact::degenerate(part.mesh.vertices[tr.x], part.mesh.vertices[tr.y], part.mesh.vertices[tr.z]) ||
      exact::degenerate(a, b, c))
    return std::nullopt;
  glm::dvec3 n = glm::cross(b - a, c - a);
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  return FacePlane{n / len, a};
}

}  // namespace ofs

// classify: Separate / Contact / Penetrating for the mover at translation t, exactly.
//
// Penetrating when (1) some triangle pair's relative interiors cross with non-parallel planes;
// or, when both the mover and the static part are closed: (2) coplanar faces of the same
// orientation overlap with positive area; (3) a triangle lies on the closed inner side of a
// face's plane and touches that face's open interior (the octahedron sunk to its equator);
// (4) a triangle lies on the inner side of a touching face's plane but touches it only at the
// face's boundary, and its exact centroid is strictly inside the other solid (ray parity);
// (5) for a closed shell S of one side and a closed shell R of the other (a connected
// component of the welded mesh, every edge with two triangles; whether or not the part as a
// whole is closed) that no pair of theirs touches, where R's box holds S's: a vertex of S lies
// strictly inside the other side's solid, the one bounded by all of its closed shells (ray
// parity over them: a shell in a cavity is outside it) (containment, both ways; a vertex on
// that solid's surface proves nothing and the next one is tried). Contact when some pair
// touches and none of these holds.
// Why (5) (geometry/exact/inside.cpp, shell_containment). Sound on its own: around a vertex strictly
// inside the other side's solid lies that solid's open interior, and the vertex's own side's
// solid meets every neighbourhood of it, so the interiors overlap (the untouched condition only
// saves work). Complete where nothing touches: a connected closed shell S that touches none of
// the other side's closed shells lies in one region of their complement, so its vertices are
// all strictly inside that solid or all outside; if inside, the innermost closed shell R around
// it holds it, and R's box holds S's. If S is outside, does not cross and the interiors still
// overlap, some closed shell of the other side lies in S's solid: the reverse test. Touching
// pairs are for rules (1)-(4). Boxes that do not nest cost one comparison per shell.
//
// Pruning (box-separated parts). Let the exact boxes of the mover M (rest vertices + t) and of
// a static part P (rest vertices + its offset) be weakly separated by an axis plane y = c:
// M in {y >= c}, P in {y <= c} (they may touch on the plane). Then no rule can hold for P:
//  (1) a transversal crossing needs a point p interior to a triangle T of M and to one U of P,
//      with non-parallel planes; p.y = c, and a linear function (y) that is >= c on T and
//      equals c at a relative-interior point of T is constant on T: T lies in y = c, and so
//      does U: parallel, a contradiction. (Any mesh, open or closed.)
//  (2)-(5) for closed, outward-oriented solids (the convention rules (2)-(4) rest on) each
//      imply that the interiors overlap, and int M is in {y > c}, int P in {y < c}: disjoint.
//      (For (5): M inside P would put M in {y <= c} n {y >= c}, a flat solid.)
// So such a part contributes Contact or nothing: its pairs are only tested for touching,
// and once any separated part touches (Contact is then the least answer; separated parts can
// add nothing else), no separated part's pairs (and no BVH subtree holding only their
// triangles) are visited again; when no part that is not separated meets the mover's box,
// the traversal stops at that first touch. Before that, only pairs whose triangles both reach the separating plane can
// touch (every common point lies on it), so the others are dropped by double comparisons. This is exact (the box
// comparison is an exact sign of sums of doubles), and it turns the common resting contact (a box on a floor, a cushion
// on a frame) from an enumeration of every touching coplanar pair into a search for the first touching pair.
//
// Search order. While some part that is not separated meets the mover's box, the traversal
// descends first into the node pairs whose boxes interpenetrate most deeply (traverse_pairs'
// deep_first), so that a penetration (it stops at the first certain crossing) is found early:
// a cushion sunk into a frame whose top is a fan of slivers, each sliver's box covering many
// cushion triangles that it does not touch, went from ~240 pairs tested to 1. Only the order
// changes; every pair that could matter is still visited unless the answer is settled.
#include <algorithm>

#include "geometry/exact/internal/certificates.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {
namespace exact {

Relation classify_impl(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s, std::size_t only) {
  ++exact_stats().classify;
  if (m.set.tris.empty() || s.set.tris.empty()) return Relation::Separate;
  const double pad = pad_for(std::max(m.scale + max_abs(t), s.scale));
  const Box mworld = shifted(m.box, t, pad);
  if (!overlap(mworld, s.bounds)) return Relation::Separate;

  bool any_touch = false, pen = false;
  std::uint32_t wit_mt = 0, wit_ut = 0;  // the first touching pair (the witness, for Contact)
  std::vector<char> touched(s.parts.size(), 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> touched_shells;  // (mover, static) shell pairs
  // Parts whose exact box is weakly separated from the mover's (see the header): touch only.
  std::vector<char> sep(s.parts.size(), 0);
  // Every touch of a separated part lies on the separating plane x_k = c: the mover's extreme
  // face of its box (lo_k when it is on the + side) and the part's (hi_k) must both be on it,
  // exactly (else the part is never touched: `done`), and a pair can touch only if both its
  // triangles reach it: the mover triangle's exact box shares the mover's extreme coordinate
  // and a static vertex has the part's (the translations are common to each side, so these
  // are plain double comparisons).
  std::vector<std::int8_t> sep_axis(s.parts.size(), 0), sep_side(s.parts.size(), 0);
  std::vector<char> done(s.parts.size(), 0);  // separated: touched already, or never touching
  for (std::size_t pi = 0; pi < s.parts.size(); ++pi) {
    const ExactStatic::Impl::PartRec& part = s.parts[pi];
    int k = 0, side = 0;
    if (part.ignored || (only != static_cast<std::size_t>(-1) && pi != only)) {
      // Not in the query: treated as a separated part that never touches.
      sep[pi] = done[pi] = 1;
      continue;
    }
    sep[pi] = part.tri_count > 0 && boxes_weakly_separated(m.box, t, part.rest, part.offset, &k, &side);
    sep_axis[pi] = static_cast<std::int8_t>(k);
    sep_side[pi] = static_cast<std::int8_t>(side);
    if (sep[pi])
      done[pi] = (side > 0 ? exact_sum_cmp(m.box.lo[k], t[k], part.rest.hi[k], part.offset[k])
                           : exact_sum_cmp(part.rest.lo[k], part.offset[k], m.box.hi[k], t[k])) != 0;
  }
  // Parts that are not separated and whose world box meets the mover's: the only ones whose
  // pairs can prove Penetrating. Once a separated part touches (any_touch) and none of these
  // exists, the answer is Contact and the traversal stops.
  std::size_t n_open = 0;
  for (std::size_t pi = 0; pi < s.parts.size(); ++pi)
    if (!sep[pi] && s.parts[pi].tri_count > 0 && overlap(mworld, s.parts[pi].box)) ++n_open;
  bool all_sep_done = false;
  auto mover_reaches = [&](const Box& b, std::size_t p) {
    const int k = sep_axis[p];
    return sep_side[p] > 0 ? b.lo[k] == m.box.lo[k] : b.hi[k] == m.box.hi[k];
  };
  // Node pairs: none with no common point (a flat node's slab with the other node's box
  // strictly beyond it: no pair touches); for a separated part, none once it is done, else the
  // mover node must reach the plane and the static node (padded world box) must not be
  // strictly short of the mover's extreme.
  const double cull_err = 1e-13 * (m.scale + max_abs(t) + s.scale);
  auto skip = [&](std::uint32_t i, std::uint32_t j) {
    if (s.certificates && nodes_apart(m.set.slabs[i], m.set.bvh.nodes[i].box, s.set.slabs[j], s.set.bvh.nodes[j].box, t,
                                      glm::dvec3(0.0), 0.0, 0.0, cull_err))
      return true;
    const std::uint32_t p = s.node_part[j];
    if (p == ExactStatic::Impl::kMixed) return false;
    if (!sep[p]) {
      // Once the part (one shell each) has touched, a flat mover node facing a flat static
      // node from outside, within the part's allowance, holds no penetration evidence (the
      // node form of the pair certificate below; geometry/exact/internal/certificates.h).
      if (!s.certificates || !touched[p] || m.shells.size() > 1 || s.parts[p].shell_count > 1) return false;
      const NodeSlab& sb = s.set.slabs[j];
      return flat_nodes_clear(m.set.slabs[i], m.set.bvh.nodes[i].box, sb, glm::dot(sb.n, t), s.parts[p].allowance,
                              cull_err);
    }
    if (done[p] || all_sep_done || !mover_reaches(m.set.bvh.nodes[i].box, p)) return true;
    const int k = sep_axis[p];
    const Box& sb = s.set.bvh.nodes[j].box;
    return sep_side[p] > 0 ? exact_sum_cmp(m.box.lo[k], t[k], sb.hi[k], 0.0) == 1
                           : exact_sum_cmp(sb.lo[k], 0.0, m.box.hi[k], t[k]) == 1;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sample_mover;  // (mover tri, part)
  std::vector<std::uint32_t> sample_static;                           // static tri
  auto mover_box = [&](const Box& b) { return shifted(b, t, pad); };
  traverse_pairs(
      m.set, s.set, mover_box,
      [&](std::uint32_t mt, std::uint32_t ut) {
        ++exact_stats().pairs;
        pair_checkpoint();
        const glm::dvec3 a[3] = {m.set.a(mt, 0), m.set.a(mt, 1), m.set.a(mt, 2)};
        const glm::dvec3 b[3] = {s.set.a(ut, 0), s.set.a(ut, 1), s.set.a(ut, 2)};
        const std::uint32_t pi = s.part_of[ut];
        const ExactStatic::Impl::PartRec& part = s.parts[pi];
        if (sep[pi]) {
          if (done[pi] || all_sep_done || !mover_reaches(m.set.boxes[mt], pi)) return false;
          const int k = sep_axis[pi];
          const double ext =
              sep_side[pi] > 0 ? std::max({b[0][k], b[1][k], b[2][k]}) : std::min({b[0][k], b[1][k], b[2][k]});
          if (ext != (sep_side[pi] > 0 ? part.rest.hi[k] : part.rest.lo[k])) return false;
          PairState st;
          if (!pair_state_fast(a, m.set.flt[mt], t, b, s.set.flt[ut], part.offset, false, st))
            st = pair_state(a, t, b, part.offset);
          if (!st.touch) return false;
          // Any touch settles Contact for every separated part: they contribute nothing else.
          if (!any_touch) wit_mt = mt, wit_ut = ut;
          any_touch = true, touched[pi] = 1, all_sep_done = true;
          return n_open == 0;  // nothing left that could penetrate: stop
        }
        // Once this part (one shell each) or this pair of shells has touched, a pair matters only
        // for penetration evidence: one cheaply certified clear at the part's allowance is skipped
        // (a face resting on a face in a general orientation: many pairs in contact). At allowance
        // 0 the certificate asks each triangle to lie strictly outside the other's plane, which
        // the filter's first face axis below finds as cheaply (a separation): not asked then.
        if (s.certificates && touched[pi] && part.allowance > 0.0 &&
            ((m.shells.size() <= 1 && part.shell_count <= 1) ||
             (!touched_shells.empty() && touched_shells.back() == std::make_pair(m.shell_of[mt], s.shell_of[ut]))) &&
            pair_clear_at(a, m.set.flt[mt], t, b, s.set.flt[ut], part.offset, part.allowance))
          return false;
        // The volume rules (2)-(5) need both parts closed (and are off for a stored containment).
        const bool both_closed = m.closed && part.closed && part.volume_rules;
        // Once the part is touched, coplanar pairs matter only as same-orientation overlaps.
        const int skip = touched[pi] ? (both_closed ? 1 : 0) : -1;
        // With one shell each, a touched part's pair may report its inner side as samples without
        // its own touch decided (no shell pair's touch is recorded then: rule (5) does not ask).
        const bool samples_ok = touched[pi] && m.shells.size() <= 1 && part.shell_count <= 1;
        const PairState st = pair_state_at(a, m.set.flt[mt], t, b, s.set.flt[ut], part.offset, both_closed, skip,
                                           part.allowance, samples_ok);
        if (!st.touch) return false;
        if (!any_touch) wit_mt = mt, wit_ut = ut;
        any_touch = true;
        touched[pi] = 1;
        if ((m.shells.size() > 1 || part.shell_count > 1) &&  // (one shell each: touched[pi] says it)
            (touched_shells.empty() || touched_shells.back() != std::make_pair(m.shell_of[mt], s.shell_of[ut])))
          touched_shells.emplace_back(m.shell_of[mt], s.shell_of[ut]);
        if (st.cross) return pen = true;
        if (!both_closed) return false;
        if (st.coplanar_overlap && st.same_orientation) return pen = true;
        if (st.mover_behind_in_face || st.static_behind_in_face) return pen = true;
        if (st.mover_behind) sample_mover.emplace_back(mt, pi);
        if (st.static_behind) sample_static.push_back(ut);
        return false;
      },
      skip, /*deep_first=*/n_open > 0,
      [&](std::uint32_t i, std::uint32_t j, unsigned dead) {
        const Box& mb = m.set.bvh.nodes[i].box;
        return s.certificates && leaf_planes_worth(mb, s.set.bvh.nodes[j].box)
                   ? leaf_planes_apart(mb, t, glm::dvec3(0.0), 0.0, 0.0, pad, s, j, dead)
                   : dead;
      });
  if (pen) return Relation::Penetrating;

  // (4) boundary-only touches from the inner side: exact centroid tests.
  std::sort(sample_mover.begin(), sample_mover.end());
  sample_mover.erase(std::unique(sample_mover.begin(), sample_mover.end()), sample_mover.end());
  for (const auto& [mt, pi] : sample_mover) {
    const ExactStatic::Impl::PartRec& part = s.parts[pi];
    const glm::dvec3 p[3] = {m.set.a(mt, 0), m.set.a(mt, 1), m.set.a(mt, 2)};
    if (point_in_solid(p, 3, t, s.set, part.first_tri, part.tri_count, part.offset, part.box, glm::dvec3(0.0)) ==
        Inside::In)
      return Relation::Penetrating;
  }
  std::sort(sample_static.begin(), sample_static.end());
  sample_static.erase(std::unique(sample_static.begin(), sample_static.end()), sample_static.end());
  for (std::uint32_t ut : sample_static) {
    const glm::dvec3 p[3] = {s.set.a(ut, 0), s.set.a(ut, 1), s.set.a(ut, 2)};
    if (point_in_solid(p, 3, s.parts[s.part_of[ut]].offset, m.set, 0, static_cast<std::uint32_t>(m.set.tris.size()), t,
                       mworld, t) == Inside::In)
      return Relation::Penetrating;
  }

  // (5) containment, per closed shell, both ways (see the header; geometry/exact/inside.cpp).
  if (m.closed_tris > 0 && shell_containment(m, t, s, sep, touched, touched_shells, mworld, pad))
    return Relation::Penetrating;
  if (any_touch && only == static_cast<std::size_t>(-1) && memo_on())
    s.witness = ExactStatic::Impl::Witness{m.id, s.generation, t, wit_mt, wit_ut, true};
  return any_touch ? Relation::Contact : Relation::Separate;
}

Relation classify_memo(const ExactMover::Impl& m, const glm::dvec3& t, const ExactStatic::Impl& s) {
  if (!memo_on()) return classify_impl(m, t, s);
  for (const ExactStatic::Impl::Memo& e : s.memo)
    if (e.mover == m.id && e.generation == s.generation && e.t == t) {
      if (e.witness.set) s.witness = e.witness;
      return e.relation;
    }
  const Relation r = classify_impl(m, t, s);
  s.memo[s.memo_next++ % 8] = {m.id, s.generation, t, r,
                               s.witness.is(m.id, s.generation, t) ? s.witness : ExactStatic::Impl::Witness{}};
  return r;
}

}  // namespace exact

Relation classify(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene) {
  return exact::classify_memo(exact::Access::of(mover), t, exact::Access::of(scene));
}

}  // namespace ofs

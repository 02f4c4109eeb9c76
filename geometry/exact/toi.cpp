// Directional time of impact. The first contact s along t0 + s*d is the minimum over triangle
// pairs of the exact lower end of the pair's touch interval (or crossing entry); pairs are
// visited best-first by the entry of their swept boxes, decided by the double filter where it
// can (geometry/exact/filter_line.cpp), else in intervals, and the few that can be the minimum are
// compared exactly (fractions of doubles, else Gmpq). The exact pose is then rounded to
// doubles and verified with classify (round_pose, geometry/exact/toi_pose.cpp).
#include <algorithm>
#include <cmath>
#include <queue>

#include "geometry/error.h"
#include "geometry/exact/internal/certificates.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {

using namespace exact;

namespace {

Impact toi_impl(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                const ExactStatic& scene, ImpactUntil until) {
  ++exact_stats().toi;
  Impact none;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t0[i]) || !std::isfinite(d[i]))
      throw Error("time_of_impact: translation and direction must be finite");
  if (d == glm::dvec3(0.0)) throw Error("time_of_impact: direction is the zero vector");
  if (std::isnan(s_min) || std::isnan(s_max) || s_min > s_max)
    throw Error("time_of_impact: empty parameter interval [" + std::to_string(s_min) + ", " + std::to_string(s_max) +
                "]");
  const ToiCtx c{exact::Access::of(mover), exact::Access::of(scene)};
  if (c.m.set.tris.empty() || c.s.set.tris.empty()) return none;
  // Clamp to where the swept mover box can meet the scene's box (finite from here on).
  const double pad0 = pad_for(std::max(c.m.scale + max_abs(t0), c.s.scale));
  double lo_s, hi_s;
  if (!sweep_interval(c.m.box, t0, d, s_min, s_max, c.s.bounds, pad0, lo_s, hi_s)) return none;
  if (!std::isfinite(lo_s) || !std::isfinite(hi_s)) return none;
  const double pad = query_pad(c, t0, d, lo_s, hi_s);
  // FirstPenetration: a static part whose exact box is weakly separated from the mover's by an
  // axis plane at t0, with d not moving the mover toward it (d_k == 0, or away with s >= 0 on
  // the whole interval), stays separated for every s of the query: no transversal crossing
  // and, for closed outward-oriented solids, no interior overlap (the argument of
  // geometry/exact/classify.cpp's header), so none of its pairs can be a candidate. This drops the
  // resting contacts a slide along a floor or a frame starts from.
  std::vector<char> apart(c.s.parts.size(), 0);
  bool any_left = false, any_allowance = false;
  for (std::size_t pi = 0; pi < c.s.parts.size(); ++pi) {
    const ExactStatic::Impl::PartRec& part = c.s.parts[pi];
    if (part.ignored) {
      apart[pi] = 1;
      continue;
    }
    if (until == ImpactUntil::FirstPenetration && part.allowance > 0) any_allowance = true;
    if (until == ImpactUntil::FirstPenetration && part.tri_count > 0) {
      for (int k = 0; k < 3 && !apart[pi]; ++k) {
        const bool keeps = d[k] == 0.0 || s_min >= 0.0;
        if (!keeps) continue;
        const int up = exact_sum_cmp(c.m.box.lo[k], t0[k], part.rest.hi[k], part.offset[k]);
        const int down = exact_sum_cmp(part.rest.lo[k], part.offset[k], c.m.box.hi[k], t0[k]);
        if (((up == 0 || up == 1) && d[k] >= 0.0) || ((down == 0 || down == 1) && d[k] <= 0.0)) apart[pi] = 1;
      }
    }
    if (!apart[pi] && part.tri_count > 0) any_left = true;
  }
  if (!any_left) return none;
  auto apart_node = [&](std::uint32_t j) {
    const std::uint32_t p = c.s.node_part[j];
    return p != ExactStatic::Impl::kMixed && apart[p];
  };

  struct Item {
    double key;
    std::uint32_t i, j;
    unsigned dead = 0;  // static leaf j: its triangles no pair of mover node i touches
    bool operator<(const Item& o) const { return key > o.key; }
  };
  struct Cand {
    IA value;
    std::uint32_t mt, ut;
    Frac frac;  // the exact value, when the filter knows it (nn > 0)
  };
  std::vector<Cand> cands;
  double best_sup = HUGE_VAL;
  std::priority_queue<Item> heap;
  const Bvh& A = c.m.set.bvh;
  const Bvh& B = c.s.set.bvh;
  double e0, e1;
  // The reported pair among exact ties is the one of highest rank (see the selection below).
  // During the search: the smallest exact (point) value so far and the best-ranked pair with
  // it; a pair whose lo is certainly >= that value and whose rank is lower cannot be the
  // minimum nor the reported tie, so its remaining axes are skipped.
  double best_point = HUGE_VAL;
  std::uint32_t win_mt = 0, win_ut = 0;
  double win_score = -HUGE_VAL;
  const glm::dvec3 du = glm::normalize(d);
  auto score_of = [&](std::uint32_t mt, std::uint32_t ut) {
    const glm::dvec3 n = c.s.set.flt[ut].n, na = c.m.set.flt[mt].n;
    const double len = glm::length(n), la = glm::length(na);
    double score = len > 0 ? -glm::dot(n / len, du) : -1.0;
    // Secondary preference (reporting only): face-to-face pairs over vertex or edge contacts.
    if (len > 0 && la > 0 && glm::length(glm::cross(na / la, n / len)) < 1e-12) score += 1e-9;
    return score;
  };
  // Rank order: higher score, then the smaller (mover triangle, static triangle).
  auto ranks_above = [](double sa, std::uint32_t ma, std::uint32_t ua, double sb, std::uint32_t mb, std::uint32_t ub) {
    if (sa != sb) return sa > sb;
    return std::make_pair(ma, ua) < std::make_pair(mb, ub);
  };
  // One pair along the line: a candidate when it touches (or penetrates) no later than best_sup.
  // boxed_to: the pair's swept boxes are known to meet up to that s (skip the test while the
  // bound has not shrunk below it).
  auto eval_pair = [&](std::uint32_t mt, std::uint32_t ut, double boxed_to) {
    if (apart[c.s.part_of[ut]]) return;
    if (boxed_to != std::min(hi_s, best_sup) &&
        !sweep_interval(c.m.set.boxes[mt], t0, d, lo_s, std::min(hi_s, best_sup), c.s.set.boxes[ut], pad, e0, e1))
      return;
    ++exact_stats().pairs;
    pair_checkpoint();
    glm::dvec3 a[3], b[3];
    c.tri(mt, ut, a, b);
    IA v;
    bool touch = false;
    double li = 0, ls = 0;
    double score = 0.0;
    double cut_ties = HUGE_VAL;
    if (best_point < HUGE_VAL) {
      score = score_of(mt, ut);
      if (!ranks_above(score, mt, ut, win_score, win_mt, win_ut)) cut_ties = best_point;
    }
    // The filter decides the pair's touch lo (FirstTouch) or its penetration start (a pair
    // that can only touch is no candidate); "touch" below is the candidate flag of the mode.
    const LineMode mode = until == ImpactUntil::FirstTouch ? LineMode::Touch : LineMode::Penetration;
    // The pair's allowance (erosion radius) for penetration.
    const double r = mode == LineMode::Penetration ? c.r(ut) : 0.0;
    Frac frac;
    if (r > 0) {
      // Where the crossing deeper than r starts: the filter with the erosion first (float32
      // resting contacts cross by ulps, well within r); else not penetrating at r = 0 (the
      // filter, or a start certificate) means not deeper than r either; else exactly.
      // (The filter's cut above best_sup holds for the eroded start too: it is no earlier.)
      frac = Frac();
      if (pair_line_fast(a, c.m.set.flt[mt], t0, d, lo_s, hi_s, b, c.s.set.flt[ut], c.q(ut), touch, li, ls, best_sup,
                         HUGE_VAL, mode, c.closed_both(ut), nullptr, r)) {
        if (!touch) return;
        v = IA(li, ls);
      } else {
        if (pair_line_fast(a, c.m.set.flt[mt], t0, d, lo_s, hi_s, b, c.s.set.flt[ut], c.q(ut), touch, li, ls, best_sup,
                           HUGE_VAL, mode, c.closed_both(ut), nullptr) &&
            !touch)
          return;
        if (pair_cannot_penetrate_after(a, t0, d, lo_s, b, c.q(ut), r)) return;
        const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(ut), c.closed_both(ut), false, kLineAll, r);
        if (!pl.pen) return;
        v = pl.pen_s.iv;
      }
    } else if (pair_line_fast(a, c.m.set.flt[mt], t0, d, lo_s, hi_s, b, c.s.set.flt[ut], c.q(ut), touch, li, ls,
                              best_sup, cut_ties, mode, c.closed_both(ut), &frac)) {
      if (!touch) return;
      // Touching at the start already (lo enclosed by [lo_s, lo_s + rounding]): exactly lo_s?
      if (li == lo_s && ls > li && pair_lo_is_start(a, t0, d, lo_s, b, c.q(ut))) ls = li;
      v = IA(li, ls);
      if (li == ls && li <= best_sup && (li < best_point || (li == best_point && cut_ties == HUGE_VAL))) {
        if (best_point == HUGE_VAL || li < best_point) score = score_of(mt, ut);
        best_point = li;
        win_mt = mt, win_ut = ut, win_score = score;
      }
    } else {
      // Penetration: a pair touching at the start and leaving (an exact resting contact, which
      // the filter's error bounds cannot tell from a crossing) is excluded cheaply.
      if (until == ImpactUntil::FirstPenetration && pair_cannot_penetrate_after(a, t0, d, lo_s, b, c.q(ut))) return;
      const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(ut), c.closed_both(ut), false);
      const bool ok = until == ImpactUntil::FirstTouch ? pl.touch : pl.pen;
      if (!ok) return;
      v = until == ImpactUntil::FirstTouch ? pl.lo.iv : pl.pen_s.iv;
    }
    if (v.inf() > best_sup) return;
    cands.push_back({v, mt, ut, frac});
    best_sup = std::min(best_sup, v.sup());
  };
  // Pair certificates (geometry/exact/internal/certificates.h): node and leaf pairs that hold no candidate.
  const ToiCertificates cert(c, t0, d, lo_s, hi_s, pad, until, apart);
  if (sweep_interval(A.nodes[0].box, t0, d, lo_s, hi_s, B.nodes[0].box, pad, e0, e1)) heap.push({e0, 0, 0});
  std::uint64_t visited = 0;  // (ExactStats::nodes, added once)
  struct Count {
    std::uint64_t& n;
    ~Count() { exact_stats().nodes += n; }
  } count{visited};
  while (!heap.empty()) {
    const Item it = heap.top();
    heap.pop();
    if (it.key > best_sup) break;
    ++visited;
    const Bvh::Node& na = A.nodes[it.i];
    const Bvh::Node& nb = B.nodes[it.j];
    if (apart_node(it.j)) continue;
    if (cert.nodes_clear(it.i, it.j, std::min(hi_s, best_sup))) continue;
    if (cert.nodes_apart(it.i, it.j, std::min(hi_s, best_sup))) continue;
    const unsigned dead = it.dead;
    if (na.count && nb.count) {
      // The pairs whose swept boxes meet first (bit 4 x + y; most pairs of a fine part over
      // large facets fail it), and only if some do, the leaf certificates.
      const double s1 = std::min(hi_s, best_sup);
      if (cert.on() && cert.leaves_apart(it.i, it.j, s1)) continue;
      unsigned live = 0;
      for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
        for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
          const std::uint32_t mt = A.prim[x], ut = B.prim[y];
          if ((dead >> (y - nb.first) & 1u) || apart[c.s.part_of[ut]]) continue;
          if (sweep_interval(c.m.set.boxes[mt], t0, d, lo_s, s1, c.s.set.boxes[ut], pad, e0, e1))
            live |= 1u << (4 * (x - na.first) + (y - nb.first));
        }
      if (!live) continue;
      unsigned mmask = 0, umask = dead;
      if (cert.on()) cert.plane_masks(it.i, it.j, s1, mmask, umask);
      for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
        for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
          if (!(live >> (4 * (x - na.first) + (y - nb.first)) & 1u)) continue;
          if ((mmask >> (x - na.first) & 1u) || (umask >> (y - nb.first) & 1u)) continue;
          eval_pair(A.prim[x], B.prim[y], s1);
        }
      continue;
    }
    const glm::dvec3 ea = na.box.hi - na.box.lo, eb = nb.box.hi - nb.box.lo;
    const bool split_a = !na.count && (nb.count || ea.x + ea.y + ea.z >= eb.x + eb.y + eb.z);
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t i = split_a ? na.first + k : it.i;
      const std::uint32_t j = split_a ? it.j : nb.first + k;
      if (!sweep_interval(A.nodes[i].box, t0, d, lo_s, std::min(hi_s, best_sup), B.nodes[j].box, pad, e0, e1)) continue;
      unsigned child_dead = split_a ? dead : 0u;
      const Bvh::Node& cb = B.nodes[j];
      if (cb.count && cert.on() && leaf_planes_worth(A.nodes[i].box, cb.box)) {
        // A static leaf: its triangles the node cannot touch, and the first s it can touch one
        // (a tighter key: the pairs near the first contact come first, the rest after the bound).
        double entry = e0;
        child_dead = cert.static_planes_apart(i, j, std::min(hi_s, best_sup), child_dead, &entry);
        if (child_dead == (1u << cb.count) - 1u) continue;
        e0 = std::max(e0, entry);
      }
      heap.push({e0, i, j, child_dead});
    }
  }
  if (cands.empty()) return none;

  // Exact minimum among the candidates that can be it (inf <= best_sup). Cheap exact values
  // first: a point interval is its own value, and a filter candidate whose end came from an
  // axis-aligned face normal carries it as a Frac of doubles; these are compared exactly
  // without allocation (the common ties of resting contacts and of coplanar arrivals). The
  // others are redone exactly (Gmpq) only when they can beat that minimum, or tie it and
  // would be preferred as the reported pair.
  auto cheap_value = [&](const Cand& cd, Frac& f) {
    if (cd.frac.nn) {
      f = cd.frac;
      return true;
    }
    const double p = cd.value.inf();
    if (p != cd.value.sup()) return false;
    if (!(p == 0.0 || (std::abs(p) >= 1e-140 && std::abs(p) <= 1e90))) return false;
    f = Frac();
    f.num[0] = p;
    f.nn = 1;
    return true;
  };
  auto frac_q = [](const Frac& f) {
    Q n(0);
    for (int x = 0; x < f.nn; ++x) n += Q(f.num[x]);
    return n / Q(f.den);
  };
  auto point_frac = [](double p) {
    Frac f;
    f.num[0] = p;
    f.nn = 1;
    return f;
  };
  auto exact_value = [&](const Cand& cd, Q& v) {
    glm::dvec3 a[3], b[3];
    c.tri(cd.mt, cd.ut, a, b);
    const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(cd.ut), c.closed_both(cd.ut), true,
                                  until == ImpactUntil::FirstTouch ? kLineLo : kLinePen,
                                  until == ImpactUntil::FirstTouch ? 0.0 : c.r(cd.ut));
    const bool ok = until == ImpactUntil::FirstTouch ? pl.touch : pl.pen;
    if (ok) v = until == ImpactUntil::FirstTouch ? pl.lo.exact : pl.pen_s.exact;
    return ok;
  };
  std::vector<Frac> cheap(cands.size());
  std::vector<char> is_cheap(cands.size(), 0);
  bool have_f = false;
  Frac fmin;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    if (cands[k].value.inf() > best_sup || !cheap_value(cands[k], cheap[k])) continue;
    is_cheap[k] = 1;
    if (!have_f || frac_cmp(cheap[k], fmin) < 0) fmin = cheap[k], have_f = true;
  }
  std::vector<std::pair<Q, std::size_t>> exact_vals;  // the others, exact
  std::vector<std::size_t> deferred;                  // others with inf == fmin: >= it
  Q best;
  bool have = false, best_is_cheap = false;
  for (std::size_t k = 0; k < cands.size(); ++k) {
    const Cand& cd = cands[k];
    if (is_cheap[k] || cd.value.inf() > best_sup) continue;
    if (have_f && std::abs(cd.value.inf()) <= 1e90 && (cd.value.inf() == 0.0 || std::abs(cd.value.inf()) >= 1e-140)) {
      const int c0 = frac_cmp(point_frac(cd.value.inf()), fmin);
      if (c0 > 0) continue;  // surely above the cheap minimum
      if (c0 == 0) {
        deferred.push_back(k);
        continue;
      }
    }
    Q v;
    if (!exact_value(cd, v)) continue;
    exact_vals.emplace_back(v, k);
    if (!have || v < best) best = v, have = true;
  }
  if (have_f) {
    const Q fq = frac_q(fmin);
    if (!have || fq <= best) best = fq, have = true, best_is_cheap = true;
  }
  if (!have) return none;
  // Among exact ties, report the pair whose static face meets d most head-on (score_of), then
  // the smallest (mover triangle, static triangle): independent of the visit order.
  std::size_t win = cands.size();
  double best_score = -HUGE_VAL;
  auto before = [&](std::size_t k, double score) {
    if (win == cands.size()) return true;
    return ranks_above(score, cands[k].mt, cands[k].ut, best_score, cands[win].mt, cands[win].ut);
  };
  auto consider = [&](std::size_t k) {
    const double score = score_of(cands[k].mt, cands[k].ut);
    if (before(k, score)) best_score = score, win = k;
  };
  for (const auto& [v, k] : exact_vals)
    if (v == best) consider(k);
  if (best_is_cheap) {
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (is_cheap[k] && frac_cmp(cheap[k], fmin) == 0) consider(k);
    // Deferred candidates are >= fmin: only an exact tie matters, and only if preferred.
    for (std::size_t k : deferred) {
      const double score = score_of(cands[k].mt, cands[k].ut);
      if (!before(k, score)) continue;
      Q v;
      if (exact_value(cands[k], v) && v == best) best_score = score, win = k;
    }
  }
  Impact imp;
  imp.hit = true;
  nearest_double_q(best, imp.s);
  // Never step back past the query's start (valid for a FirstPenetration query).
  const glm::dvec3 start = t0 + s_min * d;
  const double back_room = std::max(0.0, (imp.s - s_min) * glm::length(d));
  // When t0 + s*d is exactly a double vector and s > s_min, the stored pose IS the exact first
  // contact: Penetrating is an open condition (interiors overlap), so if it held at s it would
  // hold slightly before s too, where nothing touches yet (minimality; for FirstPenetration, s
  // is where the open penetrating interval begins); penetration without touching surfaces is
  // containment, which needs the mover's box inside a closed part's box (or the reverse) at s
  // as well (closed inclusion). Without such a box containment the pose touches and does not
  // penetrate: Contact, without a classify. Otherwise round and verify (round_pose).
  // (With allowances the open set is still open, but the argument's containment step is not
  // made for eroded pairs: those poses are verified.)
  bool exact_pose = !any_allowance && (!std::isfinite(s_min) || best > Q(s_min));
  glm::dvec3 pose(0.0);
  for (int i = 0; i < 3 && exact_pose; ++i) {
    const Q x = Q(t0[i]) + best * Q(d[i]);
    const std::pair<double, double> iv = CGAL::to_interval(x);
    exact_pose = iv.first == iv.second && Q(iv.first) == x;
    pose[i] = iv.first;
  }
  if (exact_pose) {
    // Containment (rule 5) is checked per closed shell: any pair of shells whose boxes nest.
    const double cpad = pad_for(std::max(c.m.scale + max_abs(pose), c.s.scale));
    if (shells_may_nest(c.m, pose, c.s, cpad)) exact_pose = false;
  }
  if (exact_pose) {
    imp.translation = pose;
    imp.relation = Relation::Contact;
  } else {
    imp.translation = round_pose(c.m, c.s, t0, d, best, -d, imp.relation, &start, back_room);
  }
  glm::dvec3 a[3], b[3];
  c.tri(cands[win].mt, cands[win].ut, a, b);
  const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(cands[win].ut), c.closed_both(cands[win].ut), true,
                                0u,  // axes and normals only
                                until == ImpactUntil::FirstTouch ? 0.0 : c.r(cands[win].ut));
  int axis = until == ImpactUntil::FirstTouch ? pl.lo_axis : pl.pen_axis;
  imp.normal = until == ImpactUntil::FirstTouch ? pl.lo_n : pl.pen_n;
  if (axis < 0) axis = pl.raw_axis;
  if (imp.normal == glm::dvec3(0.0)) imp.normal = pl.raw_n;
  fill_feature(c, cands[win].mt, cands[win].ut, axis, imp);
  return imp;
}

}  // namespace

Impact time_of_impact(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                      const ExactStatic& scene, ImpactUntil until) {
  // The memo (ExactStatic::Impl::ToiMemo): the first impact along a line from a start does not
  // depend on how far the query reaches past it. (Arguments toi_impl refuses never match.)
  if (!exact::memo_on()) return toi_impl(mover, t0, d, s_min, s_max, scene, until);
  const ExactStatic::Impl& s = exact::Access::of(scene);
  const std::uint64_t id = exact::Access::of(mover).id;
  for (const ExactStatic::Impl::ToiMemo& e : s.toi_memo) {
    if (e.mover != id || e.until != until || e.generation != s.generation || e.t0 != t0 || e.d != d ||
        e.s_min != s_min || !(s_max >= s_min))
      continue;
    // A hit within the range it was found in lies within any range that contains that one;
    // no hit in a range: none in any range it contains.
    if (e.impact.hit ? s_max >= e.s_max : s_max <= e.s_max) {
      ++exact_stats().toi_memo;
      return e.impact;
    }
  }
  const Impact imp = toi_impl(mover, t0, d, s_min, s_max, scene, until);
  s.toi_memo[s.toi_memo_next++ % 8] = {id, s.generation, t0, d, s_min, s_max, until, imp};
  return imp;
}

}  // namespace ofs

// Directional time of impact, pop and back-out. The first contact s along t0 + s*d is the
// minimum over triangle pairs of the exact lower end of the pair's touch interval (or crossing
// entry); pairs are visited best-first by the entry of their swept boxes, evaluated in
// intervals, and the few that can be the minimum are redone exactly (Gmpq). The exact pose is
// then rounded to doubles and verified with classify (see round_pose).
#include <algorithm>
#include <cmath>
#include <queue>

#include "geometry/error.h"
#include "geometry/exact_kernel.h"

namespace ofs {
namespace exact {
namespace {

// Interval of s in [s0, s1] where box a (rest) + t0 + s*d can overlap box b, widened for
// rounding. False when empty.
bool sweep_interval(const Box& a, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1,
                    const Box& b, double pad, double& e0, double& e1) {
  e0 = s0;
  e1 = s1;
  for (int i = 0; i < 3; ++i) {
    const double c1 = b.hi[i] + pad - a.lo[i] - t0[i];  // s*d_i <= c1
    const double c2 = b.lo[i] - pad - a.hi[i] - t0[i];  // s*d_i >= c2
    if (d[i] == 0.0) {
      if (c2 > 0.0 || c1 < 0.0) return false;
      continue;
    }
    double x = c2 / d[i], y = c1 / d[i];
    if (d[i] < 0.0) std::swap(x, y);
    const double w = 1e-12 * (std::abs(x) + std::abs(y)) + 1e-300;
    e0 = std::max(e0, x - w);
    e1 = std::min(e1, y + w);
    if (!(e0 <= e1)) return false;
  }
  return true;
}

Q nearest_double_q(const Q& x, double& out) {
  const std::pair<double, double> iv = CGAL::to_interval(x);
  if (iv.first == iv.second) {
    out = iv.first;
  } else {
    const Q mid = (Q(iv.first) + Q(iv.second)) / Q(2);
    out = x < mid ? iv.first : iv.second;
  }
  return Q(out);
}

FeatureKind kind_of(int axis) {
  switch (axis) {
    case 0: return FeatureKind::StaticVertexMoverFace;
    case 1: return FeatureKind::MoverVertexStaticFace;
    case 2: return FeatureKind::EdgeEdge;
    case 3: return FeatureKind::FaceFace;
    case 4: return FeatureKind::EdgeEdge;
    default: return FeatureKind::None;
  }
}

struct Ctx {
  const ExactMover::Impl& m;
  const ExactStatic::Impl& s;
  void tri(std::uint32_t mt, std::uint32_t ut, glm::dvec3 a[3], glm::dvec3 b[3]) const {
    for (int k = 0; k < 3; ++k) {
      a[k] = m.set.a(mt, k);
      b[k] = s.set.a(ut, k);
    }
  }
  const glm::dvec3& q(std::uint32_t ut) const { return s.parts[s.part_of[ut]].offset; }
  bool closed_both(std::uint32_t ut) const { return m.closed && s.parts[s.part_of[ut]].closed; }
};

double query_pad(const Ctx& c, const glm::dvec3& t0, const glm::dvec3& d, double s0, double s1) {
  const double sd = std::max(std::abs(s0), std::abs(s1)) * max_abs(d);
  return pad_for(std::max(c.m.scale + max_abs(t0) + sd, c.s.scale));
}

}  // namespace

// The stored pose for the exact parameter s on t0 + s*d. Policy: round each component of the
// exact t0 + s*d to nearest; keep it if it classifies Contact; else try the other neighbouring
// doubles (floor/ceil per component) for a Contact; else step from the nearest pose along
// `away` by 1, 2, 4, ... ulps per component until it does not penetrate. rel: its class.
glm::dvec3 round_pose(const ExactMover::Impl& m, const ExactStatic::Impl& s, const glm::dvec3& t0,
                      const glm::dvec3& d, const Q& sx, const glm::dvec3& away, Relation& rel,
                      const glm::dvec3* fallback = nullptr, double max_back = HUGE_VAL) {
  glm::dvec3 r(0.0), lo(0.0), hi(0.0);
  for (int i = 0; i < 3; ++i) {
    const Q x = Q(t0[i]) + sx * Q(d[i]);
    const std::pair<double, double> iv = CGAL::to_interval(x);
    lo[i] = iv.first;
    hi[i] = iv.second;
    nearest_double_q(x, r[i]);
  }
  rel = classify_impl(m, r, s);
  if (rel == Relation::Contact) return r;
  for (int mask = 0; mask < 8; ++mask) {
    glm::dvec3 c;
    bool differs = false;
    for (int i = 0; i < 3; ++i) {
      c[i] = (mask >> i & 1) ? hi[i] : lo[i];
      if (c[i] != r[i]) differs = true;
    }
    if (!differs) continue;
    if (classify_impl(m, c, s) == Relation::Contact) {
      rel = Relation::Contact;
      return c;
    }
  }
  if (rel != Relation::Penetrating) return r;
  // Step back along `away` (a line, not per component) by 1, 2, 4, ... of the largest
  // component's ulp, never further than max_back (the distance back to the query's start):
  // past that, the start pose itself (`fallback`, valid by the caller's contract) is kept.
  const double away_len = glm::length(away);
  double unit = 4.9e-324;
  for (int i = 0; i < 3; ++i) unit = std::max(unit, std::abs(std::nextafter(r[i], HUGE_VAL) - r[i]));
  for (int k = 0; k < 64 && away_len > 0.0; ++k) {
    const double step = std::ldexp(unit, k);
    if (step > max_back) break;
    const glm::dvec3 c = r + (step / away_len) * away;
    const Relation cr = classify_impl(m, c, s);
    if (cr != Relation::Penetrating) {
      rel = cr;
      return c;
    }
  }
  if (fallback) {
    rel = classify_impl(m, *fallback, s);
    return *fallback;
  }
  return r;  // could not leave penetration (the start pose itself penetrates)
}

// Fills the feature, contact point and faces of an impact from the winning pair.
void fill_feature(const Ctx& c, std::uint32_t mt, std::uint32_t ut, int axis, Impact& imp) {
  imp.kind = kind_of(axis);
  imp.static_face = c.s.face_id[ut];
  imp.mover_face = c.m.tri_index[mt];
  glm::dvec3 a[3], b[3];
  c.tri(mt, ut, a, b);
  for (int k = 0; k < 3; ++k) {
    a[k] += imp.translation;
    b[k] += c.q(ut);
  }
  glm::dvec3 pa, pb;
  tri_tri_distance(a, b, pa, pb);
  imp.point = (pa + pb) * 0.5;
}

}  // namespace exact

using namespace exact;

namespace {

Impact toi_impl(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d, double s_min,
                double s_max, const ExactStatic& scene, ImpactUntil until,
                const Candidates* candidates) {
  Impact none;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t0[i]) || !std::isfinite(d[i]))
      throw Error("time_of_impact: translation and direction must be finite");
  if (d == glm::dvec3(0.0)) throw Error("time_of_impact: direction is the zero vector");
  if (std::isnan(s_min) || std::isnan(s_max) || s_min > s_max)
    throw Error("time_of_impact: empty parameter interval [" + std::to_string(s_min) + ", " +
                std::to_string(s_max) + "]");
  const Ctx c{mover.impl(), scene.impl()};
  if (c.m.set.tris.empty() || c.s.set.tris.empty()) return none;
  // Clamp to where the swept mover box can meet the scene's box (finite from here on).
  const double pad0 = pad_for(std::max(c.m.scale + max_abs(t0), c.s.scale));
  double lo_s, hi_s;
  if (!sweep_interval(c.m.box, t0, d, s_min, s_max, c.s.bounds, pad0, lo_s, hi_s)) return none;
  if (!std::isfinite(lo_s) || !std::isfinite(hi_s)) return none;
  const double pad = query_pad(c, t0, d, lo_s, hi_s);

  struct Item {
    double key;
    std::uint32_t i, j;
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
  auto ranks_above = [](double sa, std::uint32_t ma, std::uint32_t ua, double sb, std::uint32_t mb,
                        std::uint32_t ub) {
    if (sa != sb) return sa > sb;
    return std::make_pair(ma, ua) < std::make_pair(mb, ub);
  };
  // One pair along the line: a candidate when it touches (or penetrates) no later than best_sup.
  auto eval_pair = [&](std::uint32_t mt, std::uint32_t ut) {
    if (!sweep_interval(c.m.set.boxes[mt], t0, d, lo_s, std::min(hi_s, best_sup), c.s.set.boxes[ut],
                        pad, e0, e1))
      return;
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
    Frac frac;
    if (pair_line_fast(a, c.m.set.flt[mt], t0, d, lo_s, hi_s, b, c.s.set.flt[ut], c.q(ut), touch, li,
                       ls, best_sup, cut_ties, mode, c.closed_both(ut), &frac)) {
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
      if (until == ImpactUntil::FirstPenetration &&
          pair_cannot_penetrate_after(a, t0, d, lo_s, b, c.q(ut)))
        return;
      const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(ut), c.closed_both(ut), false);
      const bool ok = until == ImpactUntil::FirstTouch ? pl.touch : pl.pen;
      if (!ok) return;
      v = until == ImpactUntil::FirstTouch ? pl.lo.iv : pl.pen_s.iv;
    }
    if (v.inf() > best_sup) return;
    cands.push_back({v, mt, ut, frac});
    best_sup = std::min(best_sup, v.sup());
  };
  // Raster candidates first: every pair of a candidate static triangle is evaluated (or pruned
  // by the shrinking bound), which gives an early upper bound for the tree search; that search
  // then skips those triangles and proves nothing earlier exists elsewhere.
  std::vector<std::uint32_t> cand_tris;
  if (candidates && !candidates->static_faces.empty()) {
    cand_tris = c.s.tris_of_faces(candidates->static_faces);
    for (std::uint32_t ut : cand_tris) {
      // Mover triangles whose swept box can meet this static triangle's box.
      const Box ub = c.s.set.boxes[ut];
      auto mover_box = [&](const Box& bx) { return swept(bx, t0, d, lo_s, std::min(hi_s, best_sup), pad); };
      traverse_mover(c.m.set, ub, mover_box, [&](std::uint32_t mt) {
        eval_pair(mt, ut);
        return false;
      });
    }
  }
  auto is_cand = [&](std::uint32_t ut) {
    return !cand_tris.empty() && std::binary_search(cand_tris.begin(), cand_tris.end(), ut);
  };
  if (sweep_interval(A.nodes[0].box, t0, d, lo_s, hi_s, B.nodes[0].box, pad, e0, e1))
    heap.push({e0, 0, 0});
  while (!heap.empty()) {
    const Item it = heap.top();
    heap.pop();
    if (it.key > best_sup) break;
    const Bvh::Node& na = A.nodes[it.i];
    const Bvh::Node& nb = B.nodes[it.j];
    if (na.count && nb.count) {
      for (std::uint32_t x = na.first; x < na.first + na.count; ++x)
        for (std::uint32_t y = nb.first; y < nb.first + nb.count; ++y) {
          const std::uint32_t mt = A.prim[x], ut = B.prim[y];
          if (is_cand(ut)) continue;  // done above
          eval_pair(mt, ut);
        }
      continue;
    }
    const glm::dvec3 ea = na.box.hi - na.box.lo, eb = nb.box.hi - nb.box.lo;
    const bool split_a = !na.count && (nb.count || ea.x + ea.y + ea.z >= eb.x + eb.y + eb.z);
    for (int k = 0; k < 2; ++k) {
      const std::uint32_t i = split_a ? na.first + k : it.i;
      const std::uint32_t j = split_a ? it.j : nb.first + k;
      if (sweep_interval(A.nodes[i].box, t0, d, lo_s, std::min(hi_s, best_sup), B.nodes[j].box, pad,
                         e0, e1))
        heap.push({e0, i, j});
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
    const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(cd.ut), c.closed_both(cd.ut), true);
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
    if (have_f && std::abs(cd.value.inf()) <= 1e90 &&
        (cd.value.inf() == 0.0 || std::abs(cd.value.inf()) >= 1e-140)) {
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
  bool exact_pose = !std::isfinite(s_min) || best > Q(s_min);
  glm::dvec3 pose(0.0);
  for (int i = 0; i < 3 && exact_pose; ++i) {
    const Q x = Q(t0[i]) + best * Q(d[i]);
    const std::pair<double, double> iv = CGAL::to_interval(x);
    exact_pose = iv.first == iv.second && Q(iv.first) == x;
    pose[i] = iv.first;
  }
  if (exact_pose && c.m.closed) {
    const double cpad = pad_for(std::max(c.m.scale + max_abs(pose), c.s.scale));
    const Box mworld = shifted(c.m.box, pose, cpad);
    for (const ExactStatic::Impl::PartRec& part : c.s.parts) {
      if (!part.closed || part.tri_count == 0) continue;
      if (contains(shifted(part.box, glm::dvec3(0.0), 2 * cpad), mworld) ||
          contains(shifted(mworld, glm::dvec3(0.0), 2 * cpad), part.box)) {
        exact_pose = false;
        break;
      }
    }
  }
  if (exact_pose) {
    imp.translation = pose;
    imp.relation = Relation::Contact;
  } else {
    imp.translation = round_pose(c.m, c.s, t0, d, best, -d, imp.relation, &start, back_room);
  }
  glm::dvec3 a[3], b[3];
  c.tri(cands[win].mt, cands[win].ut, a, b);
  const PairLine pl = pair_line(a, t0, d, lo_s, hi_s, b, c.q(cands[win].ut),
                                c.closed_both(cands[win].ut), true);
  int axis = until == ImpactUntil::FirstTouch ? pl.lo_axis : pl.pen_axis;
  imp.normal = until == ImpactUntil::FirstTouch ? pl.lo_n : pl.pen_n;
  if (axis < 0) axis = pl.raw_axis;
  if (imp.normal == glm::dvec3(0.0)) imp.normal = pl.raw_n;
  fill_feature(c, cands[win].mt, cands[win].ut, axis, imp);
  return imp;
}

}  // namespace

Impact time_of_impact(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d,
                      double s_min, double s_max, const ExactStatic& scene, ImpactUntil until) {
  return toi_impl(mover, t0, d, s_min, s_max, scene, until, nullptr);
}

Impact time_of_impact(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d,
                      double s_min, double s_max, const ExactStatic& scene,
                      const Candidates& candidates, ImpactUntil until) {
  return toi_impl(mover, t0, d, s_min, s_max, scene, until, &candidates);
}

std::optional<Impact> pop_toward(const ExactMover& mover, const glm::dvec3& t,
                                 const glm::dvec3& toward_viewer, const ExactStatic& scene) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(toward_viewer[i]))
      throw Error("pop_toward: translation and direction must be finite");
  if (toward_viewer == glm::dvec3(0.0)) throw Error("pop_toward: direction is the zero vector");
  const Ctx c{mover.impl(), scene.impl()};
  if (c.m.set.tris.empty() || c.s.set.tris.empty()) return std::nullopt;
  const double pad0 = pad_for(std::max(c.m.scale + max_abs(t), c.s.scale));
  double e0, e1;
  if (!sweep_interval(c.m.box, t, toward_viewer, 0.0, HUGE_VAL, c.s.bounds, pad0, e0, e1))
    return std::nullopt;  // already in front of everything: nothing to pop out of
  const double far = e1 * 1.01 + 1.0;
  Impact imp = time_of_impact(mover, t, -toward_viewer, -far, 0.0, scene, ImpactUntil::FirstTouch);
  if (!imp.hit || imp.relation == Relation::Penetrating) return std::nullopt;
  imp.s = -imp.s;  // reported along toward_viewer
  return imp;
}

std::optional<Impact> back_out(const ExactMover& mover, const glm::dvec3& t, const glm::dvec3& dir,
                               const ExactStatic& scene) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(dir[i]))
      throw Error("back_out: translation and direction must be finite");
  if (dir == glm::dvec3(0.0)) throw Error("back_out: direction is the zero vector");
  const Ctx c{mover.impl(), scene.impl()};
  Impact imp;
  imp.hit = true;
  imp.relation = classify_impl(c.m, t, c.s);
  imp.translation = t;
  if (imp.relation != Relation::Penetrating) return imp;
  const double pad0 = pad_for(std::max(c.m.scale + max_abs(t), c.s.scale));
  double e0, e1;
  if (!sweep_interval(c.m.box, t, dir, 0.0, HUGE_VAL, c.s.bounds, pad0, e0, e1)) return imp;
  const double far = e1 * 1.01 + 1.0;
  const double pad = query_pad(c, t, dir, 0.0, far);
  // Every pair along the segment: touch exits and crossing intervals.
  struct Event {
    IA v;
    std::uint32_t mt, ut;
    bool crossing_exit;
  };
  std::vector<Event> events;
  std::vector<std::pair<IA, IA>> crossings;
  auto box = [&](const Box& b) { return swept(b, t, dir, 0.0, far, pad); };
  traverse_pairs(c.m.set, c.s.set, box, [&](std::uint32_t mt, std::uint32_t ut) {
    glm::dvec3 a[3], b[3];
    c.tri(mt, ut, a, b);
    const PairLine pl = pair_line(a, t, dir, 0.0, far, b, c.q(ut), c.closed_both(ut), false);
    if (!pl.touch) return false;
    events.push_back({pl.hi.iv, mt, ut, false});
    if (pl.pen && pl.has_exit) {
      events.push_back({pl.exit_s.iv, mt, ut, true});
      crossings.emplace_back(pl.pen_s.iv, pl.exit_s.iv);
    }
    return false;
  });
  std::sort(events.begin(), events.end(), [](const Event& x, const Event& y) { return x.v.inf() < y.v.inf(); });
  std::sort(crossings.begin(), crossings.end(),
            [](const std::pair<IA, IA>& x, const std::pair<IA, IA>& y) { return x.first.sup() < y.first.sup(); });
  std::size_t ci = 0;
  double covered_to = -HUGE_VAL;  // max exit.inf over crossings with entry.sup < current event
  int tries = 0;
  for (const Event& ev : events) {
    while (ci < crossings.size() && crossings[ci].first.sup() < ev.v.inf())
      covered_to = std::max(covered_to, crossings[ci++].second.inf());
    if (ev.v.sup() < covered_to) continue;  // surely inside a crossing interval: penetrating
    if (++tries > 256) break;
    glm::dvec3 a[3], b[3];
    c.tri(ev.mt, ev.ut, a, b);
    const PairLine pl = pair_line(a, t, dir, 0.0, far, b, c.q(ev.ut), c.closed_both(ev.ut), true);
    if (!pl.touch) continue;
    const Q sx = ev.crossing_exit ? pl.exit_s.exact : pl.hi.exact;
    if (ev.crossing_exit && !pl.has_exit) continue;
    Relation rel;
    const glm::dvec3 pose = round_pose(c.m, c.s, t, dir, sx, dir, rel);
    if (rel == Relation::Penetrating) continue;
    imp.relation = rel;
    imp.translation = pose;
    nearest_double_q(sx, imp.s);
    fill_feature(c, ev.mt, ev.ut, pl.raw_axis, imp);
    imp.normal = glm::normalize(dir);  // going back along -dir goes deeper again
    return imp;
  }
  // Fall back to the far end of the segment, beyond the scene's box.
  imp.s = far;
  imp.translation = t + far * dir;
  imp.relation = classify_impl(c.m, imp.translation, c.s);
  if (imp.relation == Relation::Penetrating) return std::nullopt;
  imp.kind = FeatureKind::None;
  return imp;
}

}  // namespace ofs

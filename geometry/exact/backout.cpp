// Pop (toward the viewer, onto the foremost surface) and back-out (the smallest s >= 0 that
// leaves penetration) along a line, on top of the time of impact and the pair primitive.
#include <algorithm>
#include <cmath>

#include "geometry/error.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {

using namespace exact;

std::optional<Impact> pop_toward(const ExactMover& mover, const glm::dvec3& t, const glm::dvec3& toward_viewer,
                                 const ExactStatic& scene) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t[i]) || !std::isfinite(toward_viewer[i]))
      throw Error("pop_toward: translation and direction must be finite");
  if (toward_viewer == glm::dvec3(0.0)) throw Error("pop_toward: direction is the zero vector");
  const ToiCtx c{exact::Access::of(mover), exact::Access::of(scene)};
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
  const ToiCtx c{exact::Access::of(mover), exact::Access::of(scene)};
  Impact imp;
  imp.hit = true;
  imp.relation = classify_memo(c.m, t, c.s);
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
    if (c.ignored(ut)) return false;
    c.tri(mt, ut, a, b);
    const PairLine pl = pair_line(a, t, dir, 0.0, far, b, c.q(ut), c.closed_both(ut), false, kLineAll, c.r(ut));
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
    const PairLine pl = pair_line(a, t, dir, 0.0, far, b, c.q(ev.ut), c.closed_both(ev.ut), true, kLineAll, c.r(ev.ut));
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
  imp.relation = classify_memo(c.m, imp.translation, c.s);
  if (imp.relation == Relation::Penetrating) return std::nullopt;
  imp.kind = FeatureKind::None;
  return imp;
}

}  // namespace ofs

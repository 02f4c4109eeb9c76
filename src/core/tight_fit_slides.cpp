// The tight-fit guide's slides (approach, pull, deepen) with their acceptance rules, its
// channels (entering one, following the cursor along it) and its fits (into a fit's channel,
// down a round fit's axis, off a float32 surface's facet).
#include <algorithm>
#include <cmath>

#include "src/core/channel.h"
#include "src/core/drag_tuning.h"
#include "src/core/fit_snap.h"
#include "src/core/guided_slide.h"
#include "src/core/tight_fit_guide.h"

namespace ofs {

using namespace tuning;

// The tight-fit guidance (god-object): slides along blocking contacts, keeping the grab
// point within the slide allowance of the cursor's ray. Approach: from the last valid pose
// toward a goal that would penetrate, accepted when two or more contacts guide it (a fit) or
// it slides on its support. Pull: sideways toward the ray, accepted when a fit guides it
// nearer the cursor. Deepen: on along the ray from a pose the snap left blocked, accepted
// when it gets kDeepenGainPx deeper and ends blocked again (not in free space): came to rest
// in a pocket (converged), ran in a channel (two or more independent contacts: a shaft in its
// hole), or went three times that deep along something other than the surface it moves on. The
// bolt drops in; a part on a floor (or on a face seen at a grazing angle) does not skate.
TightFitGuide::SlideOutcome TightFitGuide::slide(const SlideRequest& rq, const Ray& ray) const {
  SlideOutcome out;
  const glm::dvec3& from = rq.from;
  const glm::dvec3& goal = rq.goal;
  const SlideKind kind = rq.kind;
  const bool continuation = rq.continuation;
  const double pixel = c_.pixel_size_at(from, ray);
  // Slides that could not be accepted are not run. No leg takes the part further from the goal
  // (each projects what remains onto the contacts' cone, which shortens it), so a slide ends
  // within 2 |goal - from| of `from`: a goal nearer than an eighth of a pixel (a push that
  // rounds to nothing) gives less than the quarter pixel a slide needs. A pull needs the grab
  // point a pixel or more off the ray.
  // (A slide going on from where the budget stopped it passed them when it began.)
  const bool goes_on = rq.chain && rq.going_on.legs > 0;
  const SlideProgress before = goes_on ? rq.going_on : SlideProgress{};
  if (!continuation && !goes_on && 2.0 * glm::length(goal - from) < kMinSlidePx * pixel) return out;
  if (!continuation && !goes_on && kind == SlideKind::Pull &&
      glm::length(ray_offset(ray, c_.grab_point(from))) < kPullGainPx * pixel)
    return out;
  // Whether the slide (done, or the part of it run so far: the step's work budget stops it
  // only where this holds) is a move the drag takes.
  auto accepts = [&](const SlideResult& r) {
    // Less than a quarter pixel of motion is no slide (a part pressed flat against a wall).
    if (glm::length(r.translation - from) < kMinSlidePx * pixel) return false;
    // The rest of a cut slide: the part run before was accepted; not a deepening into free space.
    if (continuation) return !(kind == SlideKind::Deepen && r.reached_goal);
    // Every contact the slide met lies along one of the supports (within ~16 deg, kAlongSupportCos: the facets of
    // a chamfer, of a float32 face).
    bool on_support = !r.normals.empty();
    for (const auto& n : r.normals) {
      bool along = false;
      for (const auto& sn : rq.supports) along = along || glm::dot(n, sn) > kAlongSupportCos;
      on_support = on_support && along;
    }
    const double gain = glm::dot(r.translation - from, ray.direction);
    if (kind == SlideKind::Approach) {
      // Approach guides only fits (two or more independent contacts: a chamfer's facets, a
      // shaft's walls); a part pushed into a single wall pops, as in the paper.
      return r.constraints >= 2 || on_support;  // a fit, or still sliding on its support
    }
    if (kind == SlideKind::Pull) {
      // A chamfer into its hole: a pixel or more nearer the cursor, losing at most half that in depth.
      const double w0 = glm::length(ray_offset(ray, c_.grab_point(from)));
      const double w1 = glm::length(ray_offset(ray, c_.grab_point(r.translation)));
      return r.constraints >= 2 && w1 <= w0 - kPullGainPx * pixel && gain >= -0.5 * (w0 - w1);
    }
    // supports: the movement surface's normal. A slide held by that surface alone goes along
    // it, away from the viewer: a skate (a face seen at a grazing angle gains depth fast), not
    // a deepening; the plane move already put the part where the cursor shows it.
    const double min_gain = kDeepenGainPx * pixel;
    return !r.reached_goal && gain > min_gain &&
           (r.converged || r.constraints >= 2 || (gain > 3.0 * min_gain && !on_support));
  };
  SlideCap cap{ray, c_.grab_press - c_.start_translation, kSlideAllowancePx * pixel};
  cap.leave_contacts = kind == SlideKind::Approach;
  cap.known_contacts = rq.known_contacts;
  cap.min_escape = kMinEscapePx * pixel;
  cap.work_until = c_.step_work_until;
  cap.may_stop = accepts;
  if (rq.chain) cap.stop_until = rq.stop_until;
  if (goes_on) cap.known_contacts = before.held;
  SlideResult r = goes_on ? guided_slide(*c_.exact_mover, *c_.exact_static, before.at, before.goal, cap,
                                         std::max(1, kSlideLegs - before.legs))
                          : guided_slide(*c_.exact_mover, *c_.exact_static, from, goal, cap, kSlideLegs);
  if (r.cut && !accepts(r)) {  // (only a chain's: stopped at stop_until, not to be taken yet)
    out.unfinished = SlideProgress{r.translation, goes_on ? before.goal : goal, r.active, before.legs + r.legs};
    return out;
  }
  out.pinned = r.converged && r.constraints >= 3;
  if (!accepts(r)) return out;
  out.cut = r.cut;
  out.met = r.normals;
  out.to = r.translation;
  return out;
}

namespace {

// Whether triangle abc meets the box [lo, hi] (closed), by the separating axis test of
// Akenine-Moeller (2001): the box's axes, the triangle's normal and the nine edge cross
// products. In doubles: a steering question (which faces a slide could reach), padded by the
// caller.
bool triangle_meets_box(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& lo,
                        const glm::dvec3& hi) {
  const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const glm::dvec3 v[3] = {a - centre, b - centre, c - centre};
  auto separated = [&](const glm::dvec3& axis) {
    const double p0 = glm::dot(v[0], axis), p1 = glm::dot(v[1], axis), p2 = glm::dot(v[2], axis);
    const double r = half.x * std::abs(axis.x) + half.y * std::abs(axis.y) + half.z * std::abs(axis.z);
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  for (int i = 0; i < 3; ++i) {
    glm::dvec3 e(0.0);
    e[i] = 1.0;
    if (separated(e)) return false;
  }
  const glm::dvec3 edges[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  if (separated(glm::cross(edges[0], edges[1]))) return false;
  for (const glm::dvec3& ed : edges)
    for (int i = 0; i < 3; ++i) {
      glm::dvec3 e(0.0);
      e[i] = 1.0;
      if (separated(glm::cross(ed, e))) return false;
    }
  return true;
}

}  // namespace

// The region: the part's box at t swept along the ray's projection onto the plane as far as a
// slide capped at the allowance can go (its grab point leaves the ray sideways at |d.n| of the
// speed, and the cap is the allowance or its offset now w0 if more: at most (cap + w0) / |d.n|),
// padded by two tolerances. A deepening
// keeps the contacts it starts from as constraints, so the part does not go below the plane
// (what lies under it, a hole, the ground beyond an edge, is out of its reach); what it meets
// in it, the surface's float32 facets and their edges, make it a skate (guided_slide's rule).
bool TightFitGuide::skate_only(const glm::dvec3& t, const Ray& ray, const FacePlane& surface,
                               const glm::dvec3& up) const {
  const glm::dvec3 n = glm::dot(up, surface.normal) >= 0.0 ? surface.normal : -surface.normal;
  const double dn = glm::dot(ray.direction, n);
  if (!(dn <= -kGrazing)) return false;  // seen edge-on (the skate's reach is unbounded), or from under it
  const glm::dvec3 along = ray.direction - dn * n;
  const double len = glm::length(along);
  if (!(len > 0.0)) return false;
  const double pixel = c_.pixel_size_at(t, ray);
  const double w0 = glm::length(ray_offset(ray, c_.grab_point(t)));
  const double reach = (std::max(kSlideAllowancePx * pixel, w0) + w0) / -dn;
  const glm::dvec3 end = t + (reach / len) * along;
  const double pad = 2.0 * c_.tolerance + 1e-9 * c_.scene_size;
  const glm::dvec3 lo = glm::min(t, end) + c_.rest_box.min - pad, hi = glm::max(t, end) + c_.rest_box.max + pad;
  const double band = kLiftTolerances * c_.tolerance + 1e-9 * c_.scene_size;
  for (std::uint32_t face : c_.exact_static->faces_near(lo, hi)) {
    const FaceRef ref = c_.scene.face(face);
    const Part& part = c_.scene.parts[ref.part];
    const glm::uvec3 tr = part.mesh.triangles[ref.triangle];
    const glm::dvec3 p[3] = {part.world_vertex(tr.x), part.world_vertex(tr.y), part.world_vertex(tr.z)};
    const double high = std::max(
        {glm::dot(p[0] - surface.point, n), glm::dot(p[1] - surface.point, n), glm::dot(p[2] - surface.point, n)});
    if (high > band && triangle_meets_box(p[0], p[1], p[2], lo, hi)) return false;
  }
  return true;
}

// Channel entry. The candidate lines come from the contact normals the slides met (a hole's
// walls) or the last slide's motion (down a hole, exactly along its axis once the contacts
// have centred the shaft); one counts as a channel when the part can move along it and cannot
// move sideways off it by the slide allowance, here and one allowance further along.
void TightFitGuide::maybe_enter_channel(const std::vector<glm::dvec3>& lines, const glm::dvec3& t, const Ray& ray,
                                        bool held_further_in, const std::vector<glm::dvec3>& contacts) {
  if (channel_) return;
  const double pixel = c_.pixel_size_at(t, ray);
  const double reach = kSlideAllowancePx * pixel;
  auto free_along = [&](const glm::dvec3& d) {
    return !time_of_impact(*c_.exact_mover, t, d, 0.0, reach, *c_.exact_static, ImpactUntil::FirstPenetration).hit;
  };
  for (glm::dvec3 u : lines) {
    if (glm::length(u) == 0.0) continue;
    for (int i = 0; i < 3; ++i)
      if (std::abs(u[i]) < 1e-9 * glm::length(u)) u[i] = 0.0;
    u = glm::normalize(u);
    if (!held_further_in && !laterally_confined(*c_.exact_mover, *c_.exact_static, t, u, reach, contacts)) continue;
    // A channel holds on along its line: one allowance further in a free direction the part
    // is still held (a funnel or a chamfer is free outward but holds nothing there). At a
    // chamfered mouth (held_further_in) the walls may begin deeper: two and four allowances in.
    for (const glm::dvec3& d : {u, -u}) {
      if (!free_along(d)) continue;
      for (double k : {1.0, 2.0, 4.0}) {
        if (k > 1.0 && (!held_further_in || time_of_impact(*c_.exact_mover, t, d, 0.0, k * reach, *c_.exact_static,
                                                           ImpactUntil::FirstPenetration)
                                                .hit))
          break;
        if (laterally_confined(*c_.exact_mover, *c_.exact_static, t + k * reach * d, u, reach, contacts)) {
          channel_ = u;
          return;
        }
      }
    }
  }
}

// In a channel the part goes to the point of the channel's line nearest the mouse ray, and on
// deeper while the grab point stays within the slide allowance of the ray (so that a shaft
// pushed in bottoms out although the cursor is a few pixels short, as a part on a surface
// rests on the surface behind it), as far as the contacts let it: no surface choice, no pop.
// Leaves the channel when the part comes out of it or the cursor is kBreakawayPx away from
// it (the user pulls it out: the usual rules take over).
std::optional<glm::dvec3> TightFitGuide::follow_channel(const glm::dvec3& from, const Ray& ray) {
  if (!channel_) return std::nullopt;
  const glm::dvec3 u = *channel_;
  const auto near = nearest_on_line(c_.grab_point(from), u, ray);
  if (!near || near->sin2 < kAlongAxisSin2) return std::nullopt;  // seen along it: the plane rules apply
  const double pixel = c_.pixel_size_at(from, ray);
  if (near->distance > kBreakawayPx * pixel) {
    channel_.reset();
    return std::nullopt;
  }
  const double deeper = glm::dot(u, ray.direction) > 0 ? 1.0 : -1.0;
  const double cap = kSlideAllowancePx * pixel;
  const double s =
      near->s + deeper * std::sqrt(std::max(cap * cap - near->distance * near->distance, 0.0) / near->sin2);
  if (std::abs(s) < kMinSlidePx * pixel) return from;  // stays; the channel holds it
  SlideCap unlimited{ray, c_.grab_press - c_.start_translation, HUGE_VAL};
  const SlideResult r = ofs::guided_slide(*c_.exact_mover, *c_.exact_static, from, from + s * u, unlimited);
  // Out of the hole: nothing touches and nothing holds it sideways any more (a loose fit
  // floats inside its clearance without touching).
  if (c_.relation_at(r.translation) == Relation::Separate &&
      !laterally_confined(*c_.exact_mover, *c_.exact_static, r.translation, u, kSlideAllowancePx * pixel)) {
    channel_.reset();
    return std::nullopt;
  }
  return r.translation;
}

// Centred by flush face pairs (a shaft stuck at its hole's mouth), then on along the fit's
// channel: only when that goes in. The correction may reach twice the slide allowance from
// where the part is, onto a line that passes within the allowance of the cursor's ray (the
// channel then takes it along the line).
std::optional<glm::dvec3> TightFitGuide::fit_into(const glm::dvec3& from, const Ray& ray) {
  const double pixel = c_.pixel_size_at(from, ray);
  auto near_cursor = [&](const FitSnap::Flush& f) {
    auto n = nearest_on_line(c_.grab_point(f.translation), f.axis, ray);
    const double d = n ? n->distance : glm::length(ray_offset(ray, c_.grab_point(f.translation)));
    return d <= kSlideAllowancePx * pixel;
  };
  // A round fit's ring centre may be further (a shaft off its bore's axis by more than the
  // chamfer at a steep view): the fit's line must still pass near the cursor.
  auto flush = c_.fit_snap->flush_pose(*c_.exact_mover, *c_.exact_static, from, 2.0 * kSlideAllowancePx * pixel,
                                       near_cursor, kRingReachPx * pixel);
  if (!flush || flush->translation == from) return std::nullopt;
  // The fit's walls define the line: at a chamfered mouth the part is held only further in.
  maybe_enter_channel({flush->axis}, flush->translation, ray, true);
  if (!channel_) return std::nullopt;
  auto along = follow_channel(flush->translation, ray);
  if (!along) channel_.reset();
  return along;
}

// A round fit seen within 15 degrees of its bore's axis (where channels are not used; from
// steeper angles fit_into centres the part and a channel takes it in): the ring centrings from
// `from` whose centred pose keeps the grab point within kSlideAllowancePx of the cursor (not
// merely on a line through it: seen down a bore, every line along it passes near the ray
// somewhere), each with the bore's axis pointed away from the viewer. The part's own round axes
// (the bore's lie within a few degrees of them) decide before the scene is scanned: this runs on
// every resting step.
std::vector<CentredFit> centrings_down_ray(const DragContext& c, const glm::dvec3& from, const Ray& ray) {
  auto seen_along = [&](const glm::dvec3& a, double sin2_max) {
    const double along = glm::dot(a, ray.direction);
    return 1.0 - along * along < sin2_max;
  };
  std::vector<CentredFit> out;
  bool any = false;
  for (const glm::dvec3& a : c.fit_snap->round_axes()) any = any || seen_along(a, kRoundAxesSin2);
  if (!any) return out;
  const double pixel = c.pixel_size_at(from, ray);
  for (const FitSnap::Correction& k : c.fit_snap->ring_centrings(from, kRingReachPx * pixel)) {
    if (!seen_along(k.axis, kAlongAxisSin2)) continue;
    const glm::dvec3 centred = from + k.d;
    if (glm::length(ray_offset(ray, c.grab_point(centred))) > kSlideAllowancePx * pixel) continue;
    out.push_back({centred, glm::dot(k.axis, ray.direction) > 0.0 ? k.axis : -k.axis});
  }
  return out;
}

// The plain mouth of a round fit: centred by the rings, then down the bore's axis (not the ray:
// a ray a pixel off the axis drifts sideways by more than a tight clearance over the bore's
// depth), kept when that goes kDeepenGainPx deeper.
std::optional<glm::dvec3> TightFitGuide::drop_into(const glm::dvec3& from, const Ray& ray) {
  const double pixel = c_.pixel_size_at(from, ray);
  for (const CentredFit& c : centrings_down_ray(c_, from, ray)) {
    if (c_.relation_at(c.centred) == Relation::Penetrating) continue;
    const Impact imp = time_of_impact(*c_.exact_mover, c.centred, c.down, 0.0, 2.0 * c_.scene_size, *c_.exact_static,
                                      ImpactUntil::FirstPenetration);
    if (!imp.hit) continue;
    if (glm::dot(imp.translation - from, ray.direction) > kDeepenGainPx * pixel) return imp.translation;
  }
  return std::nullopt;
}

// Lifted off along n and set down along -n: on a facet parallel to the surface (its contact
// normal within kOrthogonal of n), within the lift. A rim or a wall met instead (a shaft's edge
// at a hole's mouth) is no facet of the surface: the guidance decides.
std::optional<glm::dvec3> TightFitGuide::lift_off_facets(const glm::dvec3& from, const glm::dvec3& t,
                                                         const glm::dvec3& n) const {
  if (!(c_.tolerance > 0.0)) return std::nullopt;
  const double lift = kLiftTolerances * c_.tolerance;
  const glm::dvec3 up = t + lift * n;
  if (c_.move_blocked(from, up)) return std::nullopt;
  const Impact imp =
      time_of_impact(*c_.exact_mover, up, -n, 0.0, 2.0 * lift, *c_.exact_static, ImpactUntil::FirstPenetration);
  if (!imp.hit || glm::length(glm::cross(imp.normal, n)) > kOrthogonal || glm::dot(imp.normal, n) <= 0.0)
    return std::nullopt;
  return imp.translation;
}

}  // namespace ofs

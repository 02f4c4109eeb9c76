// The OFS step under "stop at clearance C" (issue 15, DragOptions::keep_clearance): the
// paper's surface choice and plane move, with the part held at C above its movement surface
// instead of on it, every move checked continuously against the clearance
// (geometry/exact/exact.h's clearance_impact) and the exact check, and a blocked move sliding on along
// what it met at C (collide and slide), then stopping: no pop, no fit guidance.
#include <algorithm>
#include <cmath>
#include <vector>

#include "src/core/drag_tuning.h"
#include "src/core/guided_slide.h"
#include "src/core/keep_clearance.h"
#include "src/core/plane_move.h"
#include "src/core/step_clock.h"
#include "src/core/tight_fit_guide.h"

namespace ofs {

using namespace tuning;

// How far below C a pair may come: the contact tolerance, plus the rounding of a distance.
double KeepClearance::clearance_slack() const { return c_.tolerance + 1e-9 * c_.scene_size; }

// Collide and slide: each leg goes as far as the clearance and the exact check allow (the
// least of clearance_impact and time_of_impact along it); the rest of the move then slides on,
// projected on the constraints of every obstacle met in this move (project_on_constraints, the
// guided slide's god-object projection: off one, along the crease of two, stopped by three),
// and within the movement plane `on` when given (its normal both ways).
KeepClearance::ClearMove KeepClearance::keep_clear(const glm::dvec3& from, const glm::dvec3& to,
                                                   const std::optional<glm::dvec3>& on, int legs) const {
  const double c = c_.options.keep_clearance, slack = clearance_slack();
  glm::dvec3 t = from, goal = to;
  std::vector<glm::dvec3> met;
  if (on) met = {*on, -*on};
  for (int leg = 0; leg <= legs; ++leg) {
    const glm::dvec3 m = goal - t;
    if (!(glm::length(m) > 1e-12 * c_.scene_size)) break;
    const ClearanceImpact ci = clearance_impact(*c_.exact_mover, t, m, *c_.exact_static, c, slack);
    const Impact ti = time_of_impact(*c_.exact_mover, t, m, 0.0, 1.0, *c_.exact_static, ImpactUntil::FirstPenetration);
    if (!ci.hit && !ti.hit) {
      // (As stop_at_obstacle: the legs' end is checked, a grazing leg may round into a facet.)
      if (c_.relation_at(goal) == Relation::Penetrating) return ClearMove{t, true};
      return ClearMove{goal, goal != to};
    }
    if (ti.hit && (!ci.hit || ti.s < ci.s)) {
      t = ti.translation;
      met.push_back(glm::dot(ti.normal, m) > 0.0 ? -ti.normal : ti.normal);
    } else {
      t = t + ci.s * m;
      met.push_back(ci.normal);
    }
    if (leg == legs) break;
    glm::dvec3 rest = goal - t;
    if (on) rest -= glm::dot(rest, *on) * *on;
    goal = t + project_on_constraints(rest, met);
  }
  return ClearMove{t, true};
}

// The pose C above face `face`'s plane: the plane move (the grab point under the cursor), lifted
// along the mouse ray (along the normal where the ray grazes the plane) until the part's lowest
// point along the normal is C above the plane.
std::optional<glm::dvec3> KeepClearance::at_clearance_over(std::uint32_t face, const Ray& ray) const {
  auto plane = face_plane(c_.scene, face);
  if (!plane) return std::nullopt;
  auto t = c_.move_on_plane(plane->normal, ray);
  if (!t) return std::nullopt;
  const glm::dvec3 n = plane->normal;
  const double rise = glm::dot(n, plane->point) + c_.options.keep_clearance - c_.lowest_along(n, *t);
  return *t + rise_along_ray(n, rise, ray);
}

glm::dvec3 KeepClearance::rise_along_ray(const glm::dvec3& n, double rise, const Ray& ray) const {
  const double nd = glm::dot(n, ray.direction);
  return std::abs(nd) >= kGrazing ? (rise / nd) * ray.direction : rise * n;
}

// Whether the part at t reaches below face `face`'s plane by more than the slack (it went into
// something under the surface: a bore).
bool KeepClearance::below_plane(const glm::dvec3& t, std::uint32_t face) const {
  auto plane = face_plane(c_.scene, face);
  if (!plane) return false;
  return c_.lowest_along(plane->normal, t) < glm::dot(plane->normal, plane->point) - clearance_slack();
}

// Whether the part at t is at least C (within the slack) from every other part.
bool KeepClearance::clear_at(const glm::dvec3& t) const {
  return closest_points(*c_.exact_mover, t, *c_.exact_static).distance >= c_.options.keep_clearance - clearance_slack();
}

// Landing C above face `face` at t (at_clearance_over's pose): settled from just in front along
// the mouse ray, it must be held there, C above the face's plane (within the slack), by what lies
// in that plane under it (not by nothing: the raster may show a face's plane behind a part that
// is not over it), and keep the clearance from everything.
std::optional<glm::dvec3> KeepClearance::land_at_clearance(const glm::dvec3& t, std::uint32_t face,
                                                           const Ray& ray) const {
  auto plane = face_plane(c_.scene, face);
  if (!plane) return std::nullopt;
  const double settle = 1e-7 * c_.scene_size, slack = clearance_slack();
  const glm::dvec3 above = t - settle * ray.direction;
  const ClearMove down = keep_clear(above, t + settle * ray.direction, std::nullopt, 0);
  if (!down.blocked) return std::nullopt;
  const double lowest = c_.lowest_along(plane->normal, down.translation);
  if (std::abs(lowest - glm::dot(plane->normal, plane->point) - c_.options.keep_clearance) > slack) return std::nullopt;
  if (!clear_at(down.translation)) return std::nullopt;
  return down.translation;
}

// Seen down a round fit's axis (centrings_down_ray, as drop_into): centred on the bore's axis by
// the fit snap's ring centring, then down the axis as far as the clearance allows: a shaft
// guided into a bore at C stays centred. Only if that goes kDeepenGainPx deeper.
std::optional<glm::dvec3> KeepClearance::centred_in(const glm::dvec3& from, const Ray& ray) const {
  const double pixel = c_.pixel_size_at(from, ray);
  const glm::dvec3 rect = c_.rest_box.max - c_.rest_box.min;
  for (const CentredFit& c : centrings_down_ray(c_, from, ray)) {
    if (keep_clear(from, c.centred, std::nullopt, 0).blocked) continue;
    const ClearMove in = keep_clear(c.centred, c.centred + glm::dot(glm::abs(c.down), rect) * c.down, std::nullopt, 0);
    if (in.blocked && glm::dot(in.translation - from, ray.direction) > kDeepenGainPx * pixel) return in.translation;
  }
  return std::nullopt;
}

// On along the mouse ray as far as the part goes in, sliding along what guides it: kept only if
// it met something within its own depth (else nothing supports it there), went deeper by more
// than a pixel, and the grab point stays under the cursor (within a pixel: not along the surface
// it is held over).
std::optional<glm::dvec3> KeepClearance::deeper_along(const glm::dvec3& from, const Ray& ray) const {
  const glm::dvec3 rect = c_.rest_box.max - c_.rest_box.min;
  const glm::dvec3 deep = from + glm::dot(glm::abs(ray.direction), rect) * ray.direction;
  const ClearMove straight = keep_clear(from, deep, std::nullopt, 0);
  if (!straight.blocked || straight.translation == from) return std::nullopt;
  const ClearMove in = keep_clear(straight.translation, deep, std::nullopt, kClearanceLegs);
  const double pixel = c_.pixel_size_at(from, ray);
  if (glm::dot(in.translation - from, ray.direction) > kClearanceDeepenPx * pixel &&
      glm::length(ray_offset(ray, c_.grab_point(in.translation))) <= kClearanceDeepenPx * pixel)
    return in.translation;
  return std::nullopt;
}

DragStep KeepClearance::step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  DragStep step;
  const glm::dvec3 t_prev = c_.translation;
  const std::optional<std::uint32_t> prev_face = c_.current_face;
  const PlaneMove mv = plane_move(c_, pop_, ray, pixel, tm);
  glm::dvec3 t1 = mv.translation;
  step.mode = mv.mode;
  step.surface_face = mv.face;
  const auto move_start = Clock::now();
  step.moves = {step.mode == StepMode::Free ? Move::Free : Move::Plane};
  std::optional<glm::dvec3> on;
  if (step.mode == StepMode::Surface) {
    // Gone into something below its surface's plane (a shaft in a bore): held there until the
    // cursor is kBreakawayPx from the grab point, as a part held in a fit; then pulled out.
    if (prev_face && below_plane(t_prev, *prev_face) &&
        glm::length(ray_offset(ray, c_.grab_point(t_prev))) <= kBreakawayPx * c_.pixel_size_at(t_prev, ray)) {
      step.moves.push_back(Move::Held);
      step.surface_face = c_.current_face = prev_face;
      tm.move_ms = ms_since(move_start);
      step.translation = t_prev;
      return step;
    }
    if (auto lifted = at_clearance_over(*step.surface_face, ray))
      t1 = *lifted, on = face_plane(c_.scene, *step.surface_face)->normal;
  }
  // Onto another surface's plane (the raster chose the top of what the part was pushed into, or
  // the floor below a step): there at once if that pose keeps the clearance, as the paper's pop
  // puts the part on the surface in front; else it stays on its own surface and stops at what is
  // in the way. (It never climbs the side of an obstacle in mid-air.)
  if (on && prev_face && *prev_face != *step.surface_face)
    if (auto own = at_clearance_over(*prev_face, ray); own && glm::length(*own - t1) > clearance_slack()) {
      if (auto landed = land_at_clearance(t1, *step.surface_face, ray)) {
        step.moves.push_back(Move::Landed);
        tm.move_ms = ms_since(move_start);
        step.translation = *landed;
        return step;
      }
      t1 = *own;
      on = face_plane(c_.scene, *prev_face)->normal;
      step.surface_face = c_.current_face = prev_face;
    }
  // Pulled out of what it went into: first back up toward the viewer until C above its surface's
  // plane (along the bore, sliding on its walls), then on over the surface.
  glm::dvec3 from = t_prev;
  if (on && prev_face && below_plane(t_prev, *prev_face)) {
    const FacePlane plane = *face_plane(c_.scene, *prev_face);
    const double rise =
        glm::dot(plane.normal, plane.point) + c_.options.keep_clearance - c_.lowest_along(plane.normal, t_prev);
    const ClearMove out =
        keep_clear(t_prev, t_prev + rise_along_ray(plane.normal, rise, ray), std::nullopt, kClearanceLegs);
    from = out.translation;
    step.moves.push_back(Move::Out);
  }
  const ClearMove moved = keep_clear(from, t1, on, kStopLegs);
  glm::dvec3 t2 = moved.translation;
  if (moved.blocked) {
    step.moves.push_back(Move::Stopped);
  } else if (on) {
    if (auto in = centred_in(t2, ray))
      t2 = *in, step.moves.push_back(Move::Fit);
    else if (auto deeper = deeper_along(t2, ray))
      t2 = *deeper, step.moves.push_back(Move::Deepen);
  }
  tm.move_ms = ms_since(move_start);
  step.translation = t2;
  return step;
}

}  // namespace ofs

// The techniques the paper compares OFS with: visible (the foremost surface overlapping the
// part's image, its first alternative), mouse-ray (the surface under the cursor, the
// conventional technique) and the plane techniques (a plane parallel to the view plane, or an
// axis or axis plane: the handles condition, and the viewer's free-space lift).
#include <cmath>

#include "geometry/error.h"

#include "src/core/channel.h"
#include "src/core/drag_mates.h"
#include "src/core/drag_pop.h"
#include "src/core/drag_technique.h"
#include "src/core/ofs_technique.h"
#include "src/core/step_clock.h"
#include "src/core/surface_choice.h"

namespace ofs {

using namespace tuning;

namespace {

class VisibleTechnique final : public DragTechnique {
 public:
  explicit VisibleTechnique(DragContext& c) : c_(c), pop_(c) {}
  DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) override;

 private:
  DragContext& c_;
  PopRules pop_;
};

class MouseRayTechnique final : public DragTechnique {
 public:
  explicit MouseRayTechnique(DragContext& c) : c_(c) {}
  DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) override;

 private:
  DragContext& c_;
};

// View plane, or an axis (one) or axis plane (two): the grab point on it nearest the ray.
class PlaneTechnique final : public DragTechnique {
 public:
  PlaneTechnique(DragContext& c, const Technique& t) : c_(c), technique_(t) {}
  DragStep step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) override;

 private:
  DragContext& c_;
  Technique technique_;
};

}  // namespace

DragStep VisibleTechnique::step(const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  DragStep step;
  auto render_start = Clock::now();
  ItemDepth back = c_.back_image(c_.translation);
  tm.back_render_ms = ms_since(render_start);
  SurfaceChoiceOptions so;
  so.shift_x = static_cast<int>(std::lround(pixel.x - c_.prev_pixel.x));
  so.shift_y = static_cast<int>(std::lround(pixel.y - c_.prev_pixel.y));
  so.current_face = c_.current_face;
  so.max_candidates = 8;
  auto cands = choose_visible_surface(c_.static_front, back, so);
  // Move in the plane of the foremost surface, then land on it from the viewer's side (the
  // part is always in front): on the first surface, foremost first, that it can rest on.
  std::optional<glm::dvec3> t1;
  if (!cands.empty())
    if (auto plane = face_plane(c_.scene, cands[0].face)) t1 = c_.move_on_plane(plane->normal, ray);
  if (t1) {
    if (auto landed = pop_.land_on_surfaces(*t1, cands, ray, int(cands.size()), false)) {
      step.mode = StepMode::Surface;
      step.surface_face = c_.current_face = landed->face;
      step.translation = landed->translation;
      return step;
    }
    if (auto popped = c_.pop_along(*t1, ray)) {
      step.mode = StepMode::Surface;
      step.surface_face = c_.current_face = cands[0].face;
      step.translation = *popped;
      return step;
    }
  }
  step.mode = StepMode::Free;
  c_.current_face.reset();
  t1 = c_.move_on_plane(c_.free_plane_normal(), ray);
  step.translation = t1 ? *t1 : c_.translation;
  // The part stays in front of everything: a free-space move into something (no surface to
  // land on found, a bolt over its hole's mouth) is popped in front of it along the ray, or
  // not made.
  if (t1 && c_.relation_at(*t1) == Relation::Penetrating) {
    auto popped = c_.pop_along(*t1, ray);
    step.translation = popped ? *popped : c_.translation;
  }
  return step;
}

DragStep MouseRayTechnique::step(const Ray& ray, glm::dvec2 pixel, StepTimings&) {
  DragStep step;
  const int px = static_cast<int>(pixel.x), py = static_cast<int>(pixel.y);
  const std::uint32_t item = c_.static_front.item_at(px, py);
  std::optional<FacePlane> plane;
  if (item) plane = face_plane(c_.scene, item - 1);
  std::optional<glm::dvec3> t1;
  if (plane) {
    t1 = c_.move_on_plane(plane->normal, ray);
    if (t1) {
      // Place the part on the plane of the surface under the cursor (no area, no avoidance):
      // along the ray until its lowest point along the normal lies on the plane.
      const double m = c_.lowest_along(plane->normal, *t1);
      const double h = glm::dot(plane->normal, plane->point);
      const double nd = glm::dot(plane->normal, ray.direction);
      if (std::abs(nd) > 1e-12) *t1 += ((h - m) / nd) * ray.direction;
      step.surface_face = item - 1;
      step.mode = StepMode::Surface;
    }
  }
  if (!t1) {
    step.mode = StepMode::Free;
    t1 = c_.move_on_plane(c_.free_plane_normal(), ray);
  }
  step.translation = t1 ? *t1 : c_.translation;
  return step;
}

DragStep PlaneTechnique::step(const Ray& ray, glm::dvec2, StepTimings&) {
  DragStep step;
  step.mode = StepMode::Free;
  const Technique& tq = technique_;
  std::optional<glm::dvec3> t1;
  if (tq.kind == TechniqueKind::ViewPlane) {
    t1 = c_.move_on_plane(c_.camera.forward(), ray);
  } else if (tq.axis_x + tq.axis_y + tq.axis_z == 2) {
    // An axis plane: not where the ray grazes it (near its horizon a pixel is a huge jump).
    const glm::dvec3 n(!tq.axis_x, !tq.axis_y, !tq.axis_z);
    if (std::abs(glm::dot(n, ray.direction)) >= kPlaneEdgeOnCos) t1 = c_.move_on_plane(n, ray);
  } else {
    // One axis: the point of the axis line through the grab point nearest the mouse ray (not
    // where the ray runs along the axis).
    const glm::dvec3 a(tq.axis_x, tq.axis_y, tq.axis_z);
    if (auto near = nearest_on_line(c_.grab_point(c_.translation), a, ray); near && near->sin2 >= kAxisAlongRaySin2)
      t1 = c_.translation + near->s * a;
  }
  step.translation = t1 ? *t1 : c_.translation;
  return step;
}

std::unique_ptr<DragTechnique> make_technique(const Technique& t, DragContext& c, DragMates& mates) {
  switch (t.kind) {
    case TechniqueKind::Ofs: return std::make_unique<OfsTechnique>(c, mates);
    case TechniqueKind::Visible: return std::make_unique<VisibleTechnique>(c);
    case TechniqueKind::MouseRay: return std::make_unique<MouseRayTechnique>(c);
    case TechniqueKind::ViewPlane:
    case TechniqueKind::Axis: return std::make_unique<PlaneTechnique>(c, t);
  }
  throw Error("unknown drag technique '" + t.name() + "'");
}

}  // namespace ofs

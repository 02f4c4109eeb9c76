// The paper's steps 2 to 4: the back-face image, the movement surface, the plane move.
#include "src/core/plane_move.h"

#include <cmath>

#include "src/core/drag_tuning.h"
#include "src/core/step_clock.h"

namespace ofs {

using namespace tuning;

// The back-face image, the movement surface chosen from it (mv.mode
// and mv.face; c.current_face follows), and the move on that surface's plane or on the
// free plane: the translation that puts the grab point under the cursor there (the last pose
// where the ray is parallel to every plane). back and so are left as read, for the pop.
PlaneMove plane_move(DragContext& c, const PopRules& pop, const Ray& ray, glm::dvec2 pixel, StepTimings& tm) {
  PlaneMove mv;
  ItemDepth& back = mv.back;
  SurfaceChoiceOptions& so = mv.so;
  const glm::dvec3 t_prev = c.translation;
  auto render_start = Clock::now();
  // The back-face image. The paper renders it at the previous pose and shifts it by the mouse
  // delta; where the part is on a surface we do better at the same cost: render it where
  // sliding on the current surface would take it (no shift), so that the current surface
  // reads a difference of exactly zero (up to float noise) and others their true depths.
  glm::dvec3 t_image = t_prev;
  bool predicted = false;
  if (c.current_face)
    if (auto plane = face_plane(c.scene, *c.current_face))
      if (auto t = c.move_on_plane(plane->normal, ray)) t_image = *t, predicted = true;
  // Only the part's screen rectangle is rendered and read back.
  back = c.back_image(t_image);
  tm.back_render_ms = ms_since(render_start);
  auto choose_start = Clock::now();
  auto paper_shift = [&] {
    so.shift_x = static_cast<int>(std::lround(pixel.x - c.prev_pixel.x));
    so.shift_y = static_cast<int>(std::lround(pixel.y - c.prev_pixel.y));
  };
  if (!predicted) paper_shift();
  so.current_face = c.current_face;
  so.tie_tolerance = c.tie_tolerance;
  std::vector<SurfaceCandidate> cands = choose_surface(c.static_front, back, so);
  tm.surface_ms = ms_since(choose_start);
  if (cands.empty() && predicted) {
    // Where the slide would take it the part is hidden behind the scene (pushed behind a
    // table): that is not free space. The paper's image, at the last pose shifted by the mouse
    // delta, says what is behind it.
    render_start = Clock::now();
    back = c.back_image(t_prev);
    tm.back_render_ms += ms_since(render_start);
    choose_start = Clock::now();
    paper_shift();
    cands = choose_surface(c.static_front, back, so);
    tm.surface_ms += ms_since(choose_start);
  }
  cands = pop.supported_surfaces(cands, ray);

  std::optional<glm::dvec3> t1;
  if (cands.empty()) {
    mv.mode = StepMode::Free;
    c.current_face.reset();
    t1 = c.move_on_plane(c.free_plane_normal(), ray);
  } else {
    // The raster proposes (best first); the first candidate with an exact plane the mouse
    // ray meets decides the plane of motion. A plane seen within ~6 degrees of edge-on (a
    // hole's wall seen from above) is skipped: the ray meets it arbitrarily far away.
    for (const SurfaceCandidate& cand : cands) {
      auto plane = face_plane(c.scene, cand.face);
      if (!plane || std::abs(glm::dot(plane->normal, ray.direction)) < kGrazing) continue;
      t1 = c.move_on_plane(plane->normal, ray);
      if (!t1) continue;
      mv.mode = StepMode::Surface;
      mv.face = cand.face;
      c.current_face = cand.face;
      break;
    }
    if (!t1) {
      mv.mode = StepMode::Free;
      t1 = c.move_on_plane(c.free_plane_normal(), ray);
    }
  }
  mv.translation = t1 ? *t1 : t_prev;  // the ray is parallel to every plane: stay
  return mv;
}

}  // namespace ofs

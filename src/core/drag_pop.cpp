// The drag's pop (the paper's negative mindiff) and where a popped part lands: on a surface
// that supports it (issue 13), else stopped at the obstacle, else (from free space) in front of
// whatever the mouse ray meets.
#include <algorithm>
#include <cmath>

#include "geometry/tolerance.h"
#include "src/core/drag_pop.h"
#include "src/core/drag_tuning.h"
#include "src/core/side_thread.h"

namespace ofs {

using namespace tuning;

// The pop onto a surface: for each candidate in turn that faces the viewer, place the part
// along the mouse ray (toward the viewer: the grab point stays under the cursor) where it rests
// on that surface's plane, settled exactly by a short time of impact; the first that ends in
// contact on that plane wins. rise_only (the pop): only planes above the part's lowest point.
// A candidate whose placement lies within the contact tolerance of one already tried is skipped
// (a tessellated table top gives the same pose for each of its triangles, a float32 one poses a
// rounding apart, and the settle from there meets the same contact); at most `tries` placements.
std::optional<Landing> PopRules::land_on_surfaces(const glm::dvec3& t, const std::vector<SurfaceCandidate>& cands,
                                                  const Ray& ray, int tries, bool rise_only) const {
  const glm::dvec3 d = ray.direction;
  const double settle = 1e-7 * c_.scene_size;
  const double same_pose = c_.tolerance + 1e-9 * c_.scene_size;
  std::vector<glm::dvec3> tried;  // placements
  for (const SurfaceCandidate& c : cands) {
    if (int(tried.size()) >= tries) break;
    auto plane = face_plane(c_.scene, c.face);
    if (!plane) continue;
    const glm::dvec3 n = plane->normal;
    const double nd = glm::dot(n, d);
    if (nd >= -1e-9) continue;  // faces away from the viewer, or seen edge-on
    const double h = glm::dot(n, plane->point);
    const double lowest = c_.lowest_along(n, t);
    // The pop rises onto a plane, toward the viewer: one at the part's height is the move that
    // failed (the floor it slides on: beyond an obstacle it would land the part on the far side
    // of it), one below it is behind the part (the surface choice's, not the pop's).
    if (rise_only && h - lowest <= std::max(c_.tolerance, 1e-9 * c_.scene_size)) continue;
    const glm::dvec3 placed = t + ((h - lowest) / nd) * d;
    if (std::any_of(tried.begin(), tried.end(),
                    [&](const glm::dvec3& p) { return glm::length(placed - p) <= same_pose; }))
      continue;
    tried.push_back(placed);
    const glm::dvec3 above = placed - settle * d;
    if (c_.relation_at(above) == Relation::Penetrating) continue;
    Impact imp = time_of_impact(*c_.exact_mover, above, d, 0.0, 4.0, *c_.exact_static, ImpactUntil::FirstPenetration);
    if (!imp.hit) continue;
    const double rest = c_.lowest_along(n, imp.translation);
    // On the plane: within the contact tolerance (a part settles up to it into what it rests on).
    if (std::abs(rest - h) <= c_.tolerance + 1e-9 * c_.scene_size) return Landing{imp.translation, c.face};
  }
  return std::nullopt;
}

namespace {

// n turned to the viewer's side (the side a part seen resting on that face is on).
glm::dvec3 viewer_side(const glm::dvec3& n, const Ray& ray) { return glm::dot(n, ray.direction) > 0.0 ? -n : n; }

bool within_support(const glm::dvec3& n, const glm::dvec3& up) {
  return glm::dot(n, up) >= std::cos(glm::radians(kSupportDeg));
}

}  // namespace

// The drag's up where the part was: the scene's up while it rests on a face within
// kSupportDeg of it (a floor, a table top, a ramp), else that face's normal and plane (a wall,
// a ceiling: a picture stays on its wall). No face: the scene's up, from free space.
PopSupport PopRules::pop_support(std::optional<std::uint32_t> was_on, const Ray& ray) const {
  const glm::dvec3 up = glm::normalize(c_.options.up);
  if (!was_on) return PopSupport{up, false, std::nullopt};
  auto plane = face_plane(c_.scene, *was_on);
  if (!plane) return PopSupport{up, false, std::nullopt};
  const glm::dvec3 n = viewer_side(plane->normal, ray);
  if (within_support(n, up)) return PopSupport{up, true, std::nullopt};
  return PopSupport{n, true, FacePlane{n, plane->point}};
}

// Whether every corner of scene face `face` lies within the contact tolerance of `wall`'s plane
// (a max-norm tolerance moves a point up to tolerance * |n|_1 along n), so that a picture on a
// wall lands on that wall, tessellated or float32, and never on a shelf's front in front of it.
bool PopRules::in_plane(std::uint32_t face, const FacePlane& wall) const {
  const FaceRef ref = c_.scene.face(face);
  const Part& part = c_.scene.parts[ref.part];
  const glm::dvec3 n = wall.normal;
  const double slack = tolerance_along(c_.tolerance, n) + 1e-9 * c_.scene_size;
  const glm::uvec3 tr = part.mesh.triangles[ref.triangle];
  for (std::uint32_t v : {tr.x, tr.y, tr.z})
    if (std::abs(glm::dot(part.world_vertex(v) - wall.point, n)) > slack) return false;
  return true;
}

bool PopRules::supports(std::uint32_t face, const PopSupport& support, const Ray& ray) const {
  auto plane = face_plane(c_.scene, face);
  return plane && within_support(viewer_side(plane->normal, ray), support.up) &&
         (!support.wall || in_plane(face, *support.wall));
}

// The pop's candidates in the order they are tried: the faces that support the part (normal
// within kSupportDeg of support.up), best first; then, only for a part coming from free space,
// the others.
std::vector<SurfaceCandidate> PopRules::supporting_first(const std::vector<SurfaceCandidate>& cands,
                                                         const PopSupport& support, const Ray& ray) const {
  std::vector<SurfaceCandidate> supporting, others;
  for (const SurfaceCandidate& c : cands) (supports(c.face, support, ray) ? supporting : others).push_back(c);
  if (!support.on_surface) supporting.insert(supporting.end(), others.begin(), others.end());
  return supporting;
}

// The movement surface of a part on a surface (issue 13): the raster's candidates that support
// it (a floor, a table top; for a part on a wall, faces in that wall's plane), best first. A
// part on the floor next to a wall does not take the wall (it would climb it); where no
// candidate supports it, it stays on the face it is on. From free space: the raster's order.
std::vector<SurfaceCandidate> PopRules::supported_surfaces(const std::vector<SurfaceCandidate>& cands,
                                                           const Ray& ray) const {
  const PopSupport support = pop_support(c_.current_face, ray);
  if (!support.on_surface || cands.empty()) return cands;
  std::vector<SurfaceCandidate> out = supporting_first(cands, support, ray);
  if (out.empty()) out.push_back(SurfaceCandidate{*c_.current_face, 0.0, cands.front().x, cands.front().y});
  return out;
}

// Stopped at the obstacle (SolidWorks' "stop at collision"): from the last valid pose along the
// step's move as far as it goes without penetrating, then on along the obstacle within the
// surface the part rests on (normal `on`): the rest of the move along the line where the two
// meet, a few exact legs (a cushion drawn out diagonally slides along the armrest it touches).
glm::dvec3 PopRules::stop_at_obstacle(const glm::dvec3& from, const glm::dvec3& to, const glm::dvec3& on) const {
  glm::dvec3 t = from, goal = to;
  for (int leg = 0; leg < kStopLegs && goal != t; ++leg) {
    const Impact imp =
        time_of_impact(*c_.exact_mover, t, goal - t, 0.0, 1.0, *c_.exact_static, ImpactUntil::FirstPenetration);
    // Free to the goal; but the impact tests t + (goal - t) exactly, which rounds to `goal` only
    // up to an ulp: a leg grazing a facet can end a rounding inside it, so the goal is checked.
    if (!imp.hit) return c_.relation_at(goal) == Relation::Penetrating ? t : goal;
    t = imp.translation;
    const glm::dvec3 line = glm::cross(on, imp.normal);  // exactly in an axis plane's plane
    const double len = glm::length(line);
    if (!(len > 1e-9)) break;  // the obstacle lies along the surface: nothing to slide along
    const glm::dvec3 u = line / len;
    goal = t + glm::dot(goal - t, u) * u;
  }
  return t;
}

// Where a part whose move `t2` would penetrate goes when no fit guides it: onto the first
// supporting surface in front (the chair pushed into a table leg lands on the table top), from
// the part's image, else along the mouse ray (in front of what it meets, when that face supports
// it); where none is reachable, stopped at the obstacle on the surface it was on; from free
// space, onto any surface in front, else in front of what the ray meets (pop_along), else its
// last valid pose.
PopOutcome PopRules::pop_or_stop(const glm::dvec3& t_prev, const glm::dvec3& t2, const ItemDepth& back,
                                 SurfaceChoiceOptions so, const Ray& ray, std::optional<std::uint32_t> was_on) const {
  const PopSupport support = pop_support(was_on, ray);
  so.allow_negative = true;
  so.max_candidates = kLandingCandidates;
  const std::vector<SurfaceCandidate> cands = supporting_first(choose_surface(c_.static_front, back, so), support, ray);
  if (auto landed = land_on_surfaces(t2, cands, ray, support.on_surface ? kLandingTries : 2 * kLandingTries, true))
    return PopOutcome{PopOutcome::Landed, landed->translation, landed->face};
  if (support.on_surface) {
    // Along the ray: in front of what the ray meets, if it rests on it there (the contact's
    // constraint normal, not just the face's, within kSupportDeg of up: not hanging on an edge).
    if (auto imp = pop_toward(*c_.exact_mover, t2, -ray.direction, *c_.exact_static);
        imp && imp->hit && within_support(imp->normal, support.up) && supports(imp->static_face, support, ray))
      return PopOutcome{PopOutcome::Landed, imp->translation, imp->static_face};
    const glm::dvec3 on = face_plane(c_.scene, *was_on)->normal;  // on_surface: was_on has a plane
    return PopOutcome{PopOutcome::Stopped, stop_at_obstacle(t_prev, t2, on), was_on};
  }
  if (auto popped = c_.pop_along(t2, ray)) return PopOutcome{PopOutcome::Popped, *popped, std::nullopt};
  return PopOutcome{PopOutcome::Kept, t_prev, std::nullopt};
}

PopAhead::PopAhead(const PopRules& rules, SideThread& thread, const glm::dvec3& t_prev, const glm::dvec3& t2,
                   const ItemDepth& back, const SurfaceChoiceOptions& so, const Ray& ray,
                   std::optional<std::uint32_t> was_on) {
  result_ = thread.run([this, &rules, t_prev, t2, &back, so, ray, was_on] {
    const ExactSideQueries side(&dropped_);  // the other thread keeps the memos
    const ExactStats q0 = exact_stats();
    try {
      PopOutcome out = rules.pop_or_stop(t_prev, t2, back, so, ray, was_on);
      return std::make_pair(out, exact_stats() - q0);
    } catch (const ExactAbandoned&) {  // dropped: the answer is not wanted
      return std::make_pair(PopOutcome{PopOutcome::Kept, t_prev, std::nullopt}, ExactStats{});
    }
  });
}

PopAhead::~PopAhead() {
  dropped_ = true;
  if (result_.valid()) result_.wait();  // it reads this object, `back` and the context
}

PopOutcome PopAhead::take() {
  auto [out, work] = result_.get();
  exact_stats() += work;
  return out;
}

}  // namespace ofs

// The drag's shared context: the press (buffers, exact structures, grab point, stored pairs) and
// the plane move, the snap and the checks every technique is built from.
#include "src/core/drag_context.h"

#include <algorithm>
#include <cmath>
#include <future>

#include "geometry/error.h"
#include "geometry/exact/stats.h"
#include "geometry/raycast.h"
#include "geometry/tolerance.h"
#include "src/core/ride_along.h"
#include "src/core/step_clock.h"

namespace ofs {

using namespace tuning;

namespace {

std::string pixel_text(glm::dvec2 p) {
  auto num = [](double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "(" + num(p.x) + "," + num(p.y) + ")";
}

}  // namespace

DragContext::DragContext(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera,
                         const Viewport& viewport, glm::dvec2 press, const DragOptions& options)
    : scene(scene), renderer(renderer), part(part), camera(camera), viewport(viewport), options(options) {
  const auto press_start = Clock::now();
  if (part >= scene.parts.size()) throw Error("part index " + std::to_string(part) + " is out of range");
  camera.validate();
  check_pixel(press);
  start_translation = translation = scene.parts[part].translation;
  if (options.grab) {
    grab_press = *options.grab;
  } else {
    const Ray press_ray = ray_at(press);
    auto hit = raycast_part(scene, part, press_ray, glm::dvec3(0.0), ray_span_kept(press_ray, options.section));
    if (!hit) throw Error("the press at pixel " + pixel_text(press) + " misses part '" + scene.parts[part].name + "'");
    grab_press = hit->point;
  }
  prev_pixel = press;

  tolerance = options.tolerance ? *options.tolerance : default_tolerance(scene);
  if (!(options.keep_clearance >= 0.0) || !std::isfinite(options.keep_clearance))
    throw Error("keep-clearance must be a finite length >= 0, got " + std::to_string(options.keep_clearance));
  check_keep_clearance(options.keep_clearance, options.technique, options.collision);
  // The ride-along group (src/core/ride_along.h): with the exact check only (the framebuffer
  // method checks one part's image).
  if (options.group && options.collision == CollisionCheck::Exact)
    // A hidden part never rides along: the user cannot see it go (it stays, and still collides).
    riders = options.riders ? *options.riders : find_riders(scene, part, options.up, tolerance, options.hidden);
  for (std::size_t r : riders)
    if (r >= scene.parts.size() || r == part) throw Error("rider index " + std::to_string(r) + " is not another part");
  static_parts = scene.other_parts(part, riders);
  // The moving part: the dragged one, or the group as one part (translated by the same delta).
  mover_part = riders.empty() ? scene.parts[part] : group_part(scene, part, riders);
  // The exact structures are built on a second thread while this one renders the static
  // front image (GL stays on the thread that owns the context); the scene is only read.
  // (Building first and rendering after was tried: at 1M static triangles it is faster in a
  // fresh process, 372 vs 535 ms, and slower after other large drags, 690 vs 565 ms, where the
  // build waits on page faults and the kernel's huge-page compaction, which the render overlaps.)
  // The static set first, into its member (which outlives everything here): the fit snap's
  // set-up (O(mover triangles)) needs its object only, and runs here while the mover's
  // structure is built there.
  std::promise<const ExactStatic*> static_built;
  std::future<const ExactStatic*> static_ready = static_built.get_future();
  if (options.mover && options.mover->triangle_count() != mover_part.triangle_count())
    throw Error("drag options: the given mover structure has " + std::to_string(options.mover->triangle_count()) +
                " triangles, the moving part " + std::to_string(mover_part.triangle_count()));
  auto exact_build = std::async(std::launch::async, [this, &scene, &static_built, &options] {
    try {
      exact_static = std::make_unique<ExactStatic>(scene, static_parts);
    } catch (...) {
      static_built.set_exception(std::current_exception());
      throw;
    }
    static_built.set_value(exact_static.get());
    return options.mover ? options.mover : std::shared_ptr<const ExactMover>(std::make_shared<ExactMover>(mover_part));
  });
  std::vector<bool> seen(scene.parts.size(), false);  // the static parts the user can see: the surfaces
  for (std::size_t i : static_parts) seen[i] = !(i < options.hidden.size() && options.hidden[i]);
  // (On a throw here the build's future, destroyed first, waits for it: it writes and reads
  // this context's members and the promise.)
  static_front = renderer.front(scene, camera, viewport, seen, options.section);
  fit_snap = std::make_unique<FitSnap>(scene, part, *static_ready.get(), tolerance);  // rethrows the static's error
  exact_mover = exact_build.get();  // rethrows the mover's error, if any
  // The contact tolerance, and the pairs stored interfering deeper than it: each may stay as
  // deep as it was (pulled apart along its fit, pushed back to exactly this pose), no deeper.
  exact_static->set_tolerance(tolerance);
  for (const PartContact& c : allow_stored_interference(*exact_mover, start_translation, *exact_static, tolerance)) {
    stored.push_back({c.scene_part, c.depth, !exact_static->volume_rules(c.part)});
    stored_k.push_back(c.part);
  }
  checker = make_collision_checker(options.collision, *exact_mover, *exact_static, renderer, scene, part,
                                   camera.forward(), options.framebuffer_resolution);
  rest_vertices = mover_part.world_vertices_at_rest();
  for (const glm::dvec3& v : rest_vertices) rest_box.add(v);
  last_relation = relation_at(start_translation);
  // The framebuffer check cannot tell a stored fit from a new collision: with it, a part
  // pressed while interfering moves without the check until it is clear.
  stuck = options.collision == CollisionCheck::Framebuffer && !stored.empty();
  scene_size = scene.size();
  // Float linear depth of the two passes agrees to a few ulps on a shared surface; a tie
  // within this tolerance keeps the current surface.
  tie_tolerance = 1e-5 * std::max(camera.eye_depth(grab_press), 1e-6);
  begin_ms = ms_since(press_start);
}

DragContext::~DragContext() = default;

std::vector<std::size_t> DragContext::engaged_at(const glm::dvec3& t) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const std::size_t k = stored_k[i];
    const double r = exact_static->allowance(k);
    const bool vol = exact_static->volume_rules(k);
    exact_static->set_allowance(k, tolerance, true);
    const bool deeper = classify_part(*exact_mover, t, *exact_static, k) == Relation::Penetrating;
    exact_static->set_allowance(k, r, vol);
    if (deeper) out.push_back(stored[i].part);
  }
  return out;
}

// Rider r's translation when the part is at t: its own at the press, moved as the part was.
glm::dvec3 DragContext::rider_at(std::size_t r, const glm::dvec3& t) const {
  return scene.parts[r].translation + (t - start_translation);
}

// The back-face image at pose t (step 2), in the moving part's (or group's) screen rectangle.
// (Coverage and depths only: the surface choice reads no face id of the part, and without
// gl_PrimitiveID a software rasterizer keeps its vertex reuse.)
ItemDepth DragContext::back_image(const glm::dvec3& t) const {
  if (riders.empty())
    return renderer.back(scene, part, t, camera, viewport, renderer.screen_rect(part, t, camera, viewport, 1),
                         BackItems::Coverage);
  std::vector<std::size_t> parts{part};
  std::vector<glm::dvec3> at{t};
  PixelRect rect = renderer.screen_rect(part, t, camera, viewport, 1);
  for (std::size_t r : riders) {
    parts.push_back(r);
    at.push_back(rider_at(r, t));
    rect = bounding_union(rect, renderer.screen_rect(r, at.back(), camera, viewport, 1));
  }
  return renderer.back(scene, parts, at, camera, viewport, rect, BackItems::Coverage);
}

void DragContext::check_pixel(glm::dvec2 p) const {
  if (!(p.x >= 0 && p.y >= 0 && p.x < viewport.width && p.y < viewport.height))
    throw Error("pixel " + pixel_text(p) + " is outside the " + std::to_string(viewport.width) + "x" +
                std::to_string(viewport.height) + " viewport");
}

Ray DragContext::ray_at(glm::dvec2 pixel) const { return camera.ray(viewport, pixel + glm::dvec2(0.5)); }

Relation DragContext::relation_at(const glm::dvec3& t) const { return classify(*exact_mover, t, *exact_static); }

double DragContext::lowest_along(const glm::dvec3& n, const glm::dvec3& t) const {
  double lowest = INFINITY;
  for (const glm::dvec3& v : rest_vertices) lowest = std::min(lowest, glm::dot(n, v + t));
  return lowest;
}

glm::dvec3 DragContext::free_plane_normal() const { return ofs::free_plane_normal(camera.forward()); }

std::optional<glm::dvec3> DragContext::move_on_plane(const glm::dvec3& normal, const Ray& ray) const {
  const glm::dvec3 g = grab_point(translation);
  auto s = ray_plane(ray, normal, g);
  if (!s || *s <= 0.0) return std::nullopt;
  glm::dvec3 step = ray.origin + *s * ray.direction - g;
  // Keep the motion in the plane: remove what rounding left along the normal (exactly zero
  // for axis-aligned planes, so a part resting on a floor stays at exactly the same height).
  const glm::dvec3 n = glm::normalize(normal);
  step -= n * glm::dot(n, step);
  for (int k = 0; k < 3; ++k)
    if (n[k] == 1.0 || n[k] == -1.0) step[k] = 0.0;
  return translation + step;
}

std::optional<Impact> DragContext::snap_along(const glm::dvec3& t, const Ray& ray) const {
  Impact imp = time_of_impact(*exact_mover, t, ray.direction, 0.0, 2.0 * scene_size, *exact_static,
                              ImpactUntil::FirstPenetration);
  if (!imp.hit) return std::nullopt;
  return imp;
}

bool DragContext::move_blocked(const glm::dvec3& from, const glm::dvec3& to) const {
  const auto at = [&](const glm::dvec3& t) { return checker->relation(t) == Relation::Penetrating; };
  if (at(to)) return true;
  if (checker->kind() != CollisionCheck::Exact) return false;  // the paper's check, at the end alone
  // A move longer than a quarter of the part's width along it could jump over what lies between:
  // the poses on the way, that far apart (at most kMoveSubsteps of them), are checked too.
  const glm::dvec3 m = to - from;
  const double len = glm::length(m);
  const glm::dvec3 ext = rest_box.max - rest_box.min;
  const double width = glm::dot(glm::abs(m / len), ext);
  if (!(len > kSubstepWidth * width)) return false;
  const int n = std::min(kMoveSubsteps, int(std::ceil(len / (kSubstepWidth * width))));
  for (int k = 1; k < n; ++k)
    if (at(from + (double(k) / n) * m)) return true;
  return false;
}

std::optional<glm::dvec3> DragContext::pop_along(const glm::dvec3& t, const Ray& ray) const {
  auto imp = pop_toward(*exact_mover, t, -ray.direction, *exact_static);
  if (!imp) return std::nullopt;
  return imp->translation;
}

double DragContext::pixel_size_at(const glm::dvec3& t, const Ray& ray) const {
  return camera.pixel_size(viewport, std::max(glm::dot(grab_point(t) - ray.origin, ray.direction), 1e-9));
}

void check_keep_clearance(double keep_clearance, const Technique& t, CollisionCheck c) {
  if (keep_clearance > 0.0 && (t.kind != TechniqueKind::Ofs || c != CollisionCheck::Exact))
    throw Error("keep-clearance needs the ofs technique with the exact check");
}

bool DragContext::over_budget() const { return step_work_until != 0 && exact_stats().work() >= step_work_until; }

}  // namespace ofs

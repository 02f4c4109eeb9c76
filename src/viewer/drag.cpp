// Dragging parts.
#include "src/viewer/drag.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "geometry/error.h"
#include "geometry/raycast.h"
#include "geometry/tolerance.h"
#include "src/core/ride_along.h"
#include "src/viewer/actions.h"
#include "src/viewer/kept_structures.h"
#include "src/viewer/view_aids.h"

namespace ofs::viewer {

namespace {

// A length as the replay CLI reads it back (every digit).
std::string number_text(double v) {
  char t[32];
  std::snprintf(t, sizeof t, "%.17g", v);
  return t;
}

// View pixel for a window pixel, whole pixels (the event's pixel), clamped into the view.
glm::dvec2 view_pixel(const PixelRect& r, glm::dvec2 window_pixel) {
  glm::dvec2 p = glm::floor(window_pixel) - glm::dvec2(r.x0, r.y0);
  p.x = std::clamp(p.x, 0.0, double(r.width - 1));
  p.y = std::clamp(p.y, 0.0, double(r.height - 1));
  return p;
}

Ray drag_ray(const Drag& d, glm::dvec2 p) { return d.camera.ray(d.vp, p + glm::dvec2(0.5)); }

// The technique a drag runs for the panel's technique t: `axis` is its axis choice on the part.
Technique drag_technique(const App& app, const Technique& t) {
  return t.kind == TechniqueKind::Axis ? app.axis_technique : t;
}

// The options of every press: the panel's check and tolerance, the hidden parts, the section.
DragOptions press_options(App& app) {
  DragOptions o;
  o.collision = app.collision;
  o.tolerance = tolerance_of(app);
  o.clearance = true;     // the status line's readout and the line between the closest points
  o.hidden = app.hidden;  // neither surfaces nor picked; still collide
  o.section = section_plane(app);
  if (app.options.step_budget) o.step_work_budget = *app.options.step_budget;  // --step-budget
  return o;
}

// A press on a part (not a handle): with the panel's technique, mates and kept clearance.
DragOptions grab_options(App& app) {
  DragOptions o = press_options(app);
  o.technique = drag_technique(app, app.technique);
  o.mates = app.mates;
  if (o.technique.kind == TechniqueKind::Ofs && o.collision == CollisionCheck::Exact)
    o.keep_clearance = app.keep_clearance;
  return o;
}

// A view pixel of `cam` whose ray hits `part` in the half the section keeps, if one of up to 64
// of its triangles (spread over it) has its centroid in view on it.
std::optional<glm::dvec2> pixel_on_part(const Scene& scene, std::size_t part, const Camera& cam, const Viewport& vp,
                                        const std::optional<SectionPlane>& section) {
  const Part& p = scene.parts[part];
  const std::vector<glm::dvec3> world = p.world_vertices_at_rest();
  const std::size_t n = p.mesh.triangles.size();
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 64); ++k) {
    const glm::uvec3& t = p.mesh.triangles[k * n / std::min<std::size_t>(n, 64)];
    const glm::dvec3 c = (world[t.x] + world[t.y] + world[t.z]) / 3.0 + p.translation;
    const glm::dvec3 q = cam.project(vp, c);
    if (!(q.z > cam.znear) || !(q.x >= 0.0 && q.x < vp.width && q.y >= 0.0 && q.y < vp.height)) continue;
    const glm::dvec2 px = glm::floor(glm::dvec2(q));
    const Ray ray = cam.ray(vp, px + glm::dvec2(0.5));
    if (raycast_part(scene, part, ray, glm::dvec3(0.0), ray_span_kept(ray, section))) return px;
  }
  return std::nullopt;
}

// The ride-along group of a press (App::group; the exact check only), with the pressed part's
// own structure if it is kept at its present pose.
void find_group(App& app, Drag& d) {
  d.riders.clear();
  if (app.group && app.collision == CollisionCheck::Exact) {
    d.riders =
        find_riders(app.scene, d.part, DragOptions{}.up, tolerance_of(app), app.hidden, kept_part_alone(app, d.part));
  }
  d.rider_start.clear();
  for (std::size_t r : d.riders) d.rider_start.push_back(app.scene.parts[r].translation);
}

// The press's drag session at view pixel px (d.part and d.options set): the riders, then the
// session, with a kept moving structure where one was made from the same; keeps its own.
std::unique_ptr<DragSession> open_session(App& app, Drag& d, const Camera& cam, const Viewport& vp, glm::dvec2 px) {
  find_group(app, d);
  if (!d.riders.empty()) d.options.group = true, d.options.riders = d.riders;
  d.options.mover = kept_mover(app, d.part, d.riders);
  auto session = std::make_unique<DragSession>(app.scene, *app.renderer, d.part, cam, vp, px, d.options);
  keep_mover(app, d.part, d.riders, *session);
  return session;
}

// The hidden parts and the section plane of a drag, as `ofs replay` takes them (--hide, --section).
std::string replay_view_text(const App& app, const DragOptions& o) {
  std::string names;
  for (std::size_t i = 0; i < o.hidden.size() && i < app.scene.parts.size(); ++i)
    if (o.hidden[i]) names += (names.empty() ? "" : ",") + app.scene.parts[i].name;
  std::string out = names.empty() ? "" : " hide \"" + names + "\"";
  if (o.section)
    out += " section \"" + number_text(o.section->normal.x) + "," + number_text(o.section->normal.y) + "," +
           number_text(o.section->normal.z) + "," + number_text(o.section->offset) + "\"";
  return out;
}

}  // namespace

double tolerance_of(App& app) {
  if (app.tolerance) return *app.tolerance;
  const std::string key = app.scene.source + "#" + std::to_string(app.scene.face_count());
  if (app.auto_tolerance_key != key) {
    app.auto_tolerance = default_tolerance(app.scene);
    app.auto_tolerance_key = key;
  }
  return app.auto_tolerance;
}

ShowDragPose::ShowDragPose(App& a) : app(a) {
  if (app.drag) {
    const Drag& d = *app.drag;
    saved = app.scene.parts[d.part].translation;
    app.scene.parts[d.part].translation = d.pose();
    for (std::size_t k = 0; k < d.riders.size(); ++k) {
      saved_riders.push_back(app.scene.parts[d.riders[k]].translation);
      app.scene.parts[d.riders[k]].translation = d.rider_start[k] + (d.pose() - d.start.translation);
    }
  }
}

ShowDragPose::~ShowDragPose() {
  if (!app.drag) return;
  app.scene.parts[app.drag->part].translation = saved;
  for (std::size_t k = 0; k < app.drag->riders.size() && k < saved_riders.size(); ++k)
    app.scene.parts[app.drag->riders[k]].translation = saved_riders[k];
}

std::optional<PickedFace> pick_face(const App& app, glm::dvec2 wp) {
  if (!app.has_scene) return std::nullopt;
  const int vi = view_at(app.layout, wp);
  if (vi < 0) return std::nullopt;
  const View& v = app.layout.views[vi];
  const Camera cam = view_camera(v, app.scene);
  const Ray ray = cam.ray(v.viewport(), view_pixel(v.rect, wp) + glm::dvec2(0.5));
  const RaySpan span = ray_span_kept(ray, section_plane(app));
  std::optional<PickedFace> best;
  double bd = INFINITY;
  for (std::size_t i = 0; i < app.scene.parts.size(); ++i) {
    if (is_hidden(app, i)) continue;
    if (auto h = raycast_part(app.scene, i, ray, glm::dvec3(0.0), span); h && h->distance < bd)
      bd = h->distance, best = PickedFace{i, h->triangle, h->point};
  }
  return best;
}

std::optional<std::size_t> pick_part(const App& app, glm::dvec2 wp) {
  if (auto f = pick_face(app, wp)) return f->part;
  return std::nullopt;
}

bool press(App& app, glm::dvec2 wp) {
  if (!app.has_scene || !app.renderer || app.drag) return false;
  const auto t0 = std::chrono::steady_clock::now();
  const int vi = view_at(app.layout, wp);
  if (vi < 0) return false;
  const View& v = app.layout.views[vi];
  Drag d;
  d.serial = ++app.drag_serial;
  d.view = vi;
  d.camera = view_camera(v, app.scene);
  d.vp = v.viewport();
  const glm::dvec2 p = view_pixel(v.rect, wp);
  d.options = press_options(app);
  // A handle of the selected part (axis technique) comes first.
  if (app.technique.kind == TechniqueKind::Axis && app.selected) {
    const std::size_t part = *app.selected;
    const HandleFrame hf = handle_frame(app.scene.part_bounds(part).center(), d.camera, d.vp);
    const Handle h = pick_handle(hf, d.camera, d.vp, p);
    if (h != Handle::None) {
      // The axis technique with the handle's point (on its axis or plane) as the grab point.
      auto g = handle_point(h, hf, drag_ray(d, p));
      if (!g)
        return fail(app, std::string("handle ") + to_string(h) + ": seen edge-on from here; turn the view"), false;
      d.part = part;
      d.start = {app.scene.parts[part].translation, app.scene.parts[part].transform};
      d.handle = h;
      d.options.technique = handle_technique(h);
      d.options.grab = *g;
      d.path = {p};
      d.replayable = false;
      d.mode = "handle";
      try {
        d.session = open_session(app, d, d.camera, d.vp, p);
      } catch (const Error& e) {
        return fail(app, e.what()), false;
      }
      d.last_valid = d.start.translation;
      app.drag = std::move(d);
      return true;
    }
  }
  const auto part = pick_part(app, wp);
  if (part != app.selected)
    say(app, part ? "selected '" + app.scene.parts[*part].name + "'" : std::string("selection cleared"));
  app.selected = part;
  app.dirty_views = true;
  if (!part) return false;
  d.part = *part;
  d.start = {app.scene.parts[*part].translation, app.scene.parts[*part].transform};
  d.options = grab_options(app);
  d.path = {p};
  try {
    d.session = open_session(app, d, d.camera, d.vp, p);
  } catch (const Error& e) {
    fail(app, e.what());
    return false;
  }
  // The panel's grab: the press to the drag ready (the pick, the riders and the session).
  app.last_begin_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  d.mode = "grab";
  app.drag = std::move(d);
  return true;
}

void warm_up_drag(App& app) {
  app.drag_warm = true;
  if (!app.has_scene || !app.renderer || !app.view_renderer || app.drag) return;
  keep_part_structures(app);
  std::optional<std::size_t> largest;
  for (std::size_t i = 0; i < app.scene.parts.size(); ++i)
    if (!is_hidden(app, i) &&
        (!largest || app.scene.parts[i].triangle_count() > app.scene.parts[*largest].triangle_count()))
      largest = i;
  const std::vector<int> views = shown_views(app.layout);
  if (!largest || views.empty() || app.layout.views[views[0]].rect.empty()) return;
  const View& v = app.layout.views[views[0]];
  std::unique_ptr<DragSession> session;  // alive while the drag frames are drawn, as in a drag
  try {
    const Camera cam = view_camera(v, app.scene);
    if (const auto px = pixel_on_part(app.scene, *largest, cam, v.viewport(), section_plane(app))) {
      Drag d;  // as press: the group, then the session
      d.part = *largest;
      d.options = grab_options(app);
      session = open_session(app, d, cam, v.viewport(), *px);  // the largest part's first press takes its mover
    }
  } catch (const std::exception&) {
    // An optimization only: the first grab reports whatever this met.
  }
  try {
    const ViewStyle style = view_style(app);
    for (int i : views) {
      const View& w = app.layout.views[i];
      if (!w.rect.empty())
        app.view_renderer->prepare_drag_frames(i, app.scene, view_camera(w, app.scene), w.viewport(), style, *largest);
    }
  } catch (const std::exception&) {
    // (likewise: the first drag frame reports a GL error)
  }
}

namespace {

// A session step's outcome into the drag (its pose, relation, mode, the step shown).
void take_step(App& app, Drag& d, const DragStep& st) {
  const glm::dvec2 p = st.pixel;
  d.relation = st.relation;
  d.mode = d.lifting ? "free" : d.handle != Handle::None ? "handle" : to_string(st.mode);
  if (st.relation != Relation::Penetrating) d.last_valid = d.pose();
  app.last_step_ms = st.timings.total_ms;
  if (std::getenv("OFS_VIEWER_TRACE"))
    std::printf("ofs-viewer: step %g,%g %s face %d %.17g,%.17g,%.17g%s\n", p.x, p.y, to_string(st.mode),
                st.surface_face ? int(*st.surface_face) : -1, st.translation.x, st.translation.y, st.translation.z,
                st.cut ? " cut" : "");
  d.last = st;
}

// One session step at view pixel p.
void step_at(App& app, Drag& d, glm::dvec2 p) { take_step(app, d, d.session->update(p)); }

}  // namespace

void move(App& app, glm::dvec2 wp) {
  if (!app.drag) return;
  Drag& d = *app.drag;
  const glm::dvec2 p = view_pixel(app.layout.views[d.view].rect, wp);
  if (p == d.path.back()) return;
  try {
    step_at(app, d, p);
    d.path.push_back(p);
    app.dirty_views = true;
  } catch (const Error& e) {
    fail(app, e.what());
  }
}

namespace {

bool cut_last(const Drag& d) { return d.session && d.last && d.last->cut; }

}  // namespace

bool go_on(App& app) {
  if (!app.drag || !cut_last(*app.drag)) return false;
  Drag& d = *app.drag;
  try {
    step_at(app, d, d.path.back());
    d.path.push_back(d.path.back());  // a step at the same pixel: the moved line's path replays it
    app.dirty_views = true;
  } catch (const Error& e) {
    fail(app, e.what());
    d.last.reset();
  }
  return true;
}

void depth_pop(App& app, int steps) {
  if (!app.drag || steps == 0) return;
  Drag& d = *app.drag;
  if (d.handle != Handle::None) return fail(app, "Depth-Pop: not with a handle (it moves along its axis)");
  try {
    const DragSession::DepthPop pop = d.session->depth_pop(steps);
    if (pop.count == 0) return fail(app, "Depth-Pop: no contact position along the mouse ray");
    if (!pop.stop)
      return say(app, std::string("Depth-Pop: no contact ") + (steps > 0 ? "farther" : "nearer") + " along the ray (" +
                          std::to_string(pop.count) + " in all)");
    d.relation = d.session->relation();
    d.last_valid = d.pose();
    d.last.reset();
    d.mode = "depth-pop";
    d.replayable = false;
    app.dirty_views = true;
    char tr[160];
    std::snprintf(tr, sizeof tr, "%.17g,%.17g,%.17g", d.pose().x - d.start.translation.x,
                  d.pose().y - d.start.translation.y, d.pose().z - d.start.translation.z);
    say(app, "Depth-Pop: contact " + std::to_string(*pop.stop + 1) + " of " + std::to_string(pop.count) +
                 " along the ray, translation " + tr + " " + (d.relation ? to_string(*d.relation) : "?"));
  } catch (const Error& e) {
    fail(app, e.what());
  }
}

void lift(App& app, bool on) {
  if (!app.drag || app.drag->handle != Handle::None || app.drag->lifting == on) return;
  Drag& d = *app.drag;
  const Technique t = on ? free_plane_technique(d.camera.forward()) : d.options.technique;
  try {
    d.session->set_technique(t);
  } catch (const Error& e) {
    return fail(app, e.what());
  }
  d.replayable = false;
  d.lifting = on;
  d.mode = on ? "free" : "surface";
  say(app, on ? "lifted onto the free-space plane (" + t.name() + "), mode free"
              : "back on the surfaces (" + d.options.technique.name() + ")");
}

bool switch_technique(App& app, const Technique& panel) {
  if (!app.drag) return true;
  const Technique t = drag_technique(app, panel);
  Drag& d = *app.drag;
  if (d.handle != Handle::None) return fail(app, "technique: not during a handle drag (release it first)"), false;
  try {
    if (!d.lifting) d.session->set_technique(t);  // lifted: taken up at the Shift release
  } catch (const Error& e) {
    return fail(app, e.what()), false;
  }
  d.options.technique = t;
  d.replayable = false;
  return true;
}

void release(App& app) {
  if (!app.drag) return;
  // A part still short of where its cut guidance goes catches up first (DragSession::catch_up),
  // as `ofs replay` does after its path: the release commits where the drag comes to rest.
  if (cut_last(*app.drag)) {
    try {
      for (const DragStep& st : app.drag->session->catch_up()) take_step(app, *app.drag, st);
    } catch (const Error& e) {
      fail(app, e.what());
    }
  }
  Drag d = std::move(*app.drag);
  app.drag.reset();
  app.dirty_views = true;
  // A lift or a handle drag whose last pose penetrates ends at its last free pose.
  if ((d.lifting || d.handle != Handle::None) && d.relation == Relation::Penetrating && d.last_valid) {
    d.session->place(*d.last_valid);
    fail(app, "the last pose penetrated; the part stays at its last free pose");
  }
  const glm::dvec3 final_t = d.session->part_translation();
  if (final_t == d.start.translation) return;
  // The session writes the pose, the riders' and the mate the drag ends in (replacing the part's
  // old ones) into the scene; the edit records them before and after, for undo.
  const std::optional<Mate> ends_in = d.session->mate();
  const Part& p = app.scene.parts[d.part];
  Edit e{d.part, d.start, {final_t, p.transform}, "move", {}, {}};
  for (std::size_t k = 0; k < d.riders.size(); ++k) {
    const Part& r = app.scene.parts[d.riders[k]];
    e.riders.push_back(
        {d.riders[k], {d.rider_start[k], r.transform}, {d.session->rider_translation(d.riders[k]), r.transform}});
  }
  e.mates.changed = true;
  e.mates.before = app.scene.mates;
  d.session->commit(app.scene);
  e.mates.after = app.scene.mates;
  app.history.push(e);
  app.title_dirty = true;
  const glm::dvec3 delta = final_t - d.start.translation;
  std::ostringstream path;
  for (std::size_t i = 0; i < d.path.size(); ++i) path << (i ? " " : "") << d.path[i].x << "," << d.path[i].y;
  char t[160];
  std::snprintf(t, sizeof t, "%.17g,%.17g,%.17g", delta.x, delta.y, delta.z);
  say(app, "moved part \"" + p.name + "\" technique " + d.options.technique.name() + " collision " +
               to_string(d.options.collision) + " view " + to_string(app.layout.views[d.view].kind) + " size " +
               std::to_string(d.vp.width) + "x" + std::to_string(d.vp.height) + " camera \"" + camera_text(d.camera) +
               "\" path \"" + path.str() + "\" replayable " + (d.replayable ? "yes" : "no") + " translation " + t +
               (d.relation ? std::string(" ") + to_string(*d.relation) : "") + " mode " + d.mode +
               (d.riders.empty() ? "" : " riders " + std::to_string(d.riders.size()) + " (replay with --group on)") +
               (d.options.keep_clearance > 0.0 ? " keep-clearance " + number_text(d.options.keep_clearance) : "") +
               (app.options.step_budget
                    ? " step-budget " +
                          (d.options.step_work_budget ? std::to_string(d.options.step_work_budget) : std::string("off"))
                    : "") +
               (ends_in ? std::string(" mate ") + to_string(ends_in->kind) + " with '" + ends_in->other + "'" : "") +
               (d.session->mate_released() ? " (its mate released)" : "") + replay_view_text(app, d.options));
}

void cancel(App& app) {
  if (!app.drag) return;
  app.drag.reset();
  app.dirty_views = true;
  say(app, "drag cancelled; the part is back at its start pose");
}

}  // namespace ofs::viewer

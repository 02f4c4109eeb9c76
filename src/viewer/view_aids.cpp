// Hide / isolate / show, the section plane, X-ray, edges, the measure tool, the view style.
#include "src/viewer/view_aids.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "src/core/clearance.h"
#include "src/viewer/drag.h"

namespace ofs::viewer {

const char* to_string(SectionAxis a) {
  switch (a) {
    case SectionAxis::Off: return "off";
    case SectionAxis::X: return "X";
    case SectionAxis::Y: return "Y";
    case SectionAxis::Z: return "Z";
    case SectionAxis::View: return "view";
  }
  return "?";
}

namespace {

std::string length_text(double v) {
  char t[40];
  std::snprintf(t, sizeof t, "%.9g", v);
  return t;
}

std::size_t hidden_count(const App& app) { return std::size_t(std::count(app.hidden.begin(), app.hidden.end(), true)); }

void say_hidden(App& app) {
  say(app, std::to_string(hidden_count(app)) + " of " + std::to_string(app.scene.parts.size()) +
               " parts hidden (hidden parts still collide)");
}

}  // namespace

bool is_hidden(const App& app, std::size_t part) { return part < app.hidden.size() && app.hidden[part]; }

void set_hidden(App& app, std::size_t part, bool hidden) {
  if (part >= app.scene.parts.size()) return;
  if (app.drag) return fail(app, "hide: finish the drag first");
  app.hidden.resize(app.scene.parts.size(), false);
  app.hidden[part] = hidden;
  if (hidden && app.selected == part) app.selected.reset();
  app.dirty_views = true;
  say(app, std::string(hidden ? "hid" : "showed") + " '" + app.scene.parts[part].name + "'");
}

void hide_selected(App& app) {
  if (!app.selected) return fail(app, "hide: select a part first");
  set_hidden(app, *app.selected, true);
  say_hidden(app);
}

void isolate_selected(App& app) {
  if (!app.selected) return fail(app, "isolate: select a part first");
  if (app.drag) return fail(app, "isolate: finish the drag first");
  app.hidden.assign(app.scene.parts.size(), true);
  app.hidden[*app.selected] = false;
  app.dirty_views = true;
  say(app, "isolated '" + app.scene.parts[*app.selected].name + "'");
  say_hidden(app);
}

void show_all(App& app) {
  if (app.drag) return fail(app, "show all: finish the drag first");
  app.hidden.assign(app.scene.parts.size(), false);
  app.dirty_views = true;
  say_hidden(app);
}

void set_section(App& app, SectionAxis axis) {
  if (app.drag) return fail(app, "section: finish the drag first");
  app.section.axis = axis;
  app.dirty_views = true;
  if (axis == SectionAxis::Off) return say(app, "section off");
  glm::dvec3 n{0.0};
  if (axis == SectionAxis::X)
    n = {1, 0, 0};
  else if (axis == SectionAxis::Y)
    n = {0, 1, 0};
  else if (axis == SectionAxis::Z)
    n = {0, 0, 1};
  else
    n = -glm::normalize(
        app.layout.views[app.layout.four ? 3 : app.layout.single].camera.forward());  // the near half goes
  app.section.plane.normal = n;
  app.section.plane.offset = glm::dot(n, app.scene.bounds().center());
  say(app, std::string("section ") + to_string(axis) + " at " + length_text(app.section.plane.offset) +
               " (the wheel with C held moves it)");
}

void cycle_section(App& app) {
  switch (app.section.axis) {
    case SectionAxis::Off: return set_section(app, SectionAxis::X);
    case SectionAxis::X: return set_section(app, SectionAxis::Y);
    case SectionAxis::Y: return set_section(app, SectionAxis::Z);
    case SectionAxis::Z: return set_section(app, SectionAxis::View);
    case SectionAxis::View: return set_section(app, SectionAxis::Off);
  }
}

void move_section(App& app, double notches) {
  if (app.section.axis == SectionAxis::Off || notches == 0.0) return;
  if (app.drag) return fail(app, "section: finish the drag first");
  app.section.plane.offset += notches * 0.01 * app.scene.size();
  app.dirty_views = true;
  say(app, std::string("section ") + to_string(app.section.axis) + " at " + length_text(app.section.plane.offset));
}

std::optional<SectionPlane> section_plane(const App& app) {
  if (app.section.axis == SectionAxis::Off) return std::nullopt;
  return app.section.plane;
}

void toggle_xray(App& app) {
  app.xray = !app.xray;
  app.dirty_views = true;
  say(app, std::string("X-ray ") + (app.xray ? "on" : "off") +
               (app.xray && !app.selected ? " (select a part to see it through the rest)" : ""));
}

void toggle_edges(App& app) {
  app.edges = !app.edges;
  app.dirty_views = true;
  say(app, std::string("edges ") + (app.edges ? "on" : "off"));
}

void toggle_measure(App& app) {
  const bool on = !app.measure.on;
  app.measure = MeasureAid{};
  app.measure.on = on;
  app.dirty_views = true;
  say(app, app.measure.on ? "measure: click two points (Ctrl+click a second part for the distance between parts)"
                          : "measure off");
}

double measured_distance(const MeasureAid& m) {
  return m.points.size() == 2 ? glm::length(m.points[1].point - m.points[0].point) : 0.0;
}

namespace {

// The hit snapped: the triangle's nearest corner within 8 px, else the nearest point of its
// nearest edge within 6 px, else the hit itself.
MeasurePoint snap(const App& app, const View& v, const PickedFace& f) {
  const Camera cam = view_camera(v, app.scene);
  const Part& p = app.scene.parts[f.part];
  const glm::uvec3 tri = p.mesh.triangles[f.triangle];
  const glm::dvec3 c[3] = {p.world_vertex(tri.x), p.world_vertex(tri.y), p.world_vertex(tri.z)};
  const glm::dvec2 at = glm::dvec2(cam.project(v.viewport(), f.point));
  auto px = [&](const glm::dvec3& w) { return glm::length(glm::dvec2(cam.project(v.viewport(), w)) - at); };
  int corner = 0;
  for (int k = 1; k < 3; ++k)
    if (px(c[k]) < px(c[corner])) corner = k;
  if (px(c[corner]) <= 8.0) return {c[corner], f.part, "vertex"};
  glm::dvec3 best{0.0};
  double best_px = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 a = c[k], b = c[(k + 1) % 3];
    const double len2 = glm::dot(b - a, b - a);
    const double s = len2 > 0.0 ? std::clamp(glm::dot(f.point - a, b - a) / len2, 0.0, 1.0) : 0.0;
    const glm::dvec3 q = a + s * (b - a);
    if (const double d = px(q); d < best_px) best_px = d, best = q;
  }
  if (best_px <= 6.0) return {best, f.part, "edge"};
  return {f.point, f.part, "face"};
}

void measure_parts(App& app) {
  app.measure.part_distance.reset();
  if (!app.selected || !app.measure.other || *app.selected == *app.measure.other) return;
  const std::size_t a = *app.selected, b = *app.measure.other;
  try {
    const double tol = tolerance_of(app);
    ExactStatic statics(app.scene, std::vector<std::size_t>{b});
    statics.set_tolerance(tol);
    ExactMover mover(app.scene.parts[a]);
    const auto c = clearance_at(app.scene, mover, app.scene.parts[a].translation, statics, tol, true);
    if (!c) return;
    app.measure.part_distance = c->distance;
    app.measure.on_a = c->on_moved, app.measure.on_b = c->on_other;
    say(app, "measure: distance '" + app.scene.parts[a].name + "' to '" + app.scene.parts[b].name + "' " +
                 length_text(c->distance) +
                 (c->distance < 0.0    ? " (interfering: depth)"
                  : c->distance == 0.0 ? " (contact)"
                                       : "") +
                 " (exact)");
  } catch (const Error& e) {
    fail(app, e.what());
  }
}

}  // namespace

void measure_click(App& app, glm::dvec2 wp, bool ctrl) {
  const int vi = view_at(app.layout, wp);
  if (vi < 0) return;
  const auto f = pick_face(app, wp);
  if (!f) return fail(app, "measure: the click hits no visible part");
  app.dirty_views = true;
  if (ctrl) {
    if (!app.selected) {
      app.selected = f->part;
      return say(app, "measure: selected '" + app.scene.parts[f->part].name + "'; Ctrl+click a second part");
    }
    if (f->part == *app.selected) return fail(app, "measure: Ctrl+click a part other than the selection");
    app.measure.other = f->part;
    return measure_parts(app);
  }
  if (app.measure.points.size() == 2) app.measure.points.clear();
  app.measure.points.push_back(snap(app, app.layout.views[vi], *f));
  const MeasurePoint& m = app.measure.points.back();
  char t[160];
  std::snprintf(t, sizeof t, "%.9g,%.9g,%.9g", m.point.x, m.point.y, m.point.z);
  if (app.measure.points.size() == 1)
    say(app, "measure: point 1 (" + m.snap + ") " + t + " on '" + app.scene.parts[m.part].name + "'");
  else
    say(app, "measure: point 2 (" + m.snap + ") " + t + " on '" + app.scene.parts[m.part].name + "' distance " +
                 length_text(measured_distance(app.measure)));
}

ViewStyle view_style(const App& app) {
  ViewStyle s;
  ColorOptions& co = s.colors;
  co.hidden = app.hidden;
  if (app.drag) {
    // The dragged part and its riders tinted, the movement surface's face highlighted; the parts
    // that stay drawn once per press and reused (render/view_renderer.h).
    co.highlight_part = app.drag->part;
    for (std::size_t r : app.drag->riders) co.also_highlight.push_back(static_cast<std::uint32_t>(r));
    if (app.drag->last) co.highlight_face = app.drag->last->surface_face;
    s.moving = app.drag->riders;
    s.moving.push_back(app.drag->part);
    s.static_key = app.drag->serial;
    s.defer_static = true;  // the press's frame in one pass; the image at the next idle frame (draw_views)
  } else if (app.selected) {
    co.highlight_part = *app.selected;
  }
  if (!app.drag && app.interference && app.interference_pick) {
    // The pair clicked in the interference panel: both parts.
    const InterferenceReport& rep = *app.interference;
    const std::size_t k = *app.interference_pick;
    const PairReport* r = k < rep.interferences.size() ? &rep.interferences[k]
                          : k - rep.interferences.size() < rep.contacts.size()
                              ? &rep.contacts[k - rep.interferences.size()]
                              : nullptr;
    if (r) co.also_highlight = {static_cast<std::uint32_t>(r->a), static_cast<std::uint32_t>(r->b)};
  }
  s.section = section_plane(app);
  s.edges = app.edges;
  const std::optional<std::size_t> focus = app.drag ? std::optional<std::size_t>(app.drag->part) : app.selected;
  if (app.xray && focus) s.xray = focus;
  if (focus) s.outline = {*focus};
  if (app.drag) s.outline.insert(s.outline.end(), app.drag->riders.begin(), app.drag->riders.end());  // the riders too
  return s;
}

std::string part_state(const App& app, std::size_t part) {
  if (app.interference) {
    for (const PairReport& r : app.interference->interferences)
      if (r.a == part || r.b == part) return "interfering";
  }
  std::string s;
  if (part < app.opened.size() && part < app.scene.parts.size() &&
      (app.scene.parts[part].translation != app.opened[part].translation ||
       app.scene.parts[part].transform != app.opened[part].transform))
    s = "moved";
  if (app.interference)
    for (const PairReport& r : app.interference->contacts)
      if (r.a == part || r.b == part) return s.empty() ? "contact" : s + ", contact";
  return s;
}

}  // namespace ofs::viewer

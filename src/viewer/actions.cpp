// The viewer's commands.
#include "src/viewer/actions.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <GLFW/glfw3.h>

#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "src/core/flush_turn.h"
#include "src/viewer/drag.h"
#include "src/viewer/rotation.h"

namespace ofs::viewer {

namespace fs = std::filesystem;

void say(App& app, const std::string& text) {
  app.message = text;
  app.message_error = false;
  app.message_time = glfwGetTime();
  std::cout << "ofs-viewer: " << text << std::endl;
}

void fail(App& app, const std::string& text) {
  app.message = text;
  app.message_error = true;
  app.message_time = glfwGetTime();
  app.last_error = text;
  std::cerr << "ofs-viewer: " << text << std::endl;
}

namespace {

std::string lower_ext(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool is_gltf(const std::string& p) {
  const std::string e = lower_ext(p);
  return p.rfind("builtin:", 0) != 0 && (e == ".gltf" || e == ".glb");
}

std::string vec_text(const glm::dvec3& v) {
  char b[128];
  std::snprintf(b, sizeof b, "%.17g,%.17g,%.17g", v.x, v.y, v.z);
  return b;
}

std::string riders_text(const Edit& e) {
  return e.riders.empty() ? std::string() : " with " + std::to_string(e.riders.size()) + " riders";
}

void apply_pose(App& app, std::size_t part, const PartPose& pose) {
  Part& p = app.scene.parts[part];
  const bool turned = p.transform != pose.transform;
  p.translation = pose.translation;
  p.transform = pose.transform;
  if (turned) {  // meshes changed
    app.view_renderer.reset();
    app.renderer = std::make_unique<Renderer>(app.scene);  // (its load draws every pass once)
    app.view_renderer = std::make_unique<ViewRenderer>(*app.renderer, app.scene);
    app.drag_warm = false;
  }
  app.dirty_views = true;
  app.title_dirty = true;
}

}  // namespace

std::string window_title(const App& app) {
  std::string t = "ofs-viewer - " + (app.has_scene ? app.source : std::string("(no scene)"));
  if (app.has_scene && !app.save_path.empty() && app.save_path != app.source) t += " -> " + app.save_path;
  if (app.history.dirty()) t += " *";
  return t;
}

void open_scene(App& app, const std::string& path) {
  if (path.empty()) return fail(app, "open: no file name given");
  if (app.drag) return fail(app, "open: finish the drag first");
  if (!app.loader.start(path, app.options.load)) return fail(app, "open: still loading " + app.loader.path());
  app.loading_path = path;
  say(app, "loading " + path);
}

void poll_loader(App& app) {
  auto r = app.loader.poll();
  if (!r) return;
  app.loading_path.clear();
  if (!r->scene) {
    fail(app, r->error + (app.has_scene ? " (keeping " + app.source + ")" : ""));
    return;
  }
  try {
    auto renderer = std::make_unique<Renderer>(*r->scene);  // the drag's passes drawn once now, not at the first grab
    auto view_renderer = std::make_unique<ViewRenderer>(*renderer, *r->scene);
    close_document(app);
    app.view_renderer.reset();
    app.renderer.reset();
    app.scene = std::move(*r->scene);
    app.renderer = std::move(renderer);
    app.view_renderer = std::move(view_renderer);
    app.drag_warm = false;
    app.part_alone.clear();  // another scene's parts
    app.kept_movers.clear();
  } catch (const Error& e) {
    fail(app, r->path + ": cannot draw it (" + e.what() + ")");
    return;
  }
  app.has_scene = true;
  app.last_error.clear();
  app.source = r->path;
  app.save_path = is_gltf(r->path) ? r->path : "";
  app.document = std::move(r->document);
  app.triangles = 0;
  for (const Part& p : app.scene.parts) app.triangles += p.triangle_count();
  app.history.clear();
  app.selected.reset();
  app.opened.clear();
  for (const Part& p : app.scene.parts) app.opened.push_back({p.translation, p.transform});
  app.hidden.assign(app.scene.parts.size(), false);
  app.section = SectionAid{};
  app.xray = false;
  const bool measuring = app.measure.on;  // the tool stays on, its points go
  app.measure = MeasureAid{};
  app.measure.on = measuring;
  app.interference.reset(), app.interference_pick.reset();
  reset_cameras(app.layout, app.scene, app.options.camera, app.options.size);
  app.dirty_views = true;
  app.title_dirty = true;
  say(app, "opened " + r->path + " (" + std::to_string(app.scene.parts.size()) + " parts, " +
               std::to_string(app.triangles) + " triangles) camera \"" + camera_text(app.layout.views[3].camera) +
               "\" size " + std::to_string(app.width) + "x" + std::to_string(app.height));
  for (const View& v : app.layout.views)
    std::cout << "ofs-viewer: view " << to_string(v.kind) << " camera \"" << camera_text(v.camera) << "\"" << std::endl;
}

bool save_as(App& app, const std::string& path) {
  if (!app.has_scene) return fail(app, "save: no scene is open"), false;
  if (app.drag) return fail(app, "save: finish the drag first"), false;
  if (path.empty()) return fail(app, "save: no file name given"), false;
  try {
    // Edits the document as opened (held in memory), so saving over the opened file again
    // and again stays right; moved and turned parts get their full node transforms.
    save_scene(app.scene, path, app.document);
    say(app, "saved " + path);
  } catch (const Error& e) {
    fail(app, e.what());
    return false;
  } catch (const std::exception& e) {
    fail(app, path + ": " + e.what());
    return false;
  }
  app.save_path = path;
  app.last_error.clear();
  app.history.mark_saved();
  app.title_dirty = true;
  return true;
}

void save(App& app) {
  if (!app.has_scene) return fail(app, "save: no scene is open");
  if (app.save_path.empty()) {
    app.save_as_field = fs::path(app.source.rfind("builtin:", 0) == 0 ? app.source.substr(8) : app.source)
                            .replace_extension(".gltf")
                            .string();
    app.modal = Modal::SaveAs;
    app.modal_opened = false;
    return;
  }
  save_as(app, app.save_path);
}

void undo(App& app) {
  if (app.drag) return fail(app, "undo: finish the drag first");
  const Edit* e = app.history.undo();
  if (!e) return say(app, "nothing to undo");
  apply_pose(app, e->part, e->before);
  for (const PartMove& m : e->riders) apply_pose(app, m.part, m.before);
  if (e->mates.changed) app.scene.mates = e->mates.before;
  say(app, "undo " + e->label + " '" + app.scene.parts[e->part].name + "' translation " +
               vec_text(e->before.translation) + riders_text(*e));
}

void redo(App& app) {
  if (app.drag) return fail(app, "redo: finish the drag first");
  const Edit* e = app.history.redo();
  if (!e) return say(app, "nothing to redo");
  apply_pose(app, e->part, e->after);
  for (const PartMove& m : e->riders) apply_pose(app, m.part, m.after);
  if (e->mates.changed) app.scene.mates = e->mates.after;
  say(app, "redo " + e->label + " '" + app.scene.parts[e->part].name + "' translation " +
               vec_text(e->after.translation) + riders_text(*e));
}

void rotate_selected(App& app, int axis, int sign) {
  if (!app.has_scene || !app.selected) return fail(app, "rotate: select a part first");
  if (app.drag) return fail(app, "rotate: finish the drag first");
  const std::size_t part = *app.selected;
  const Part& p = app.scene.parts[part];
  const char* names = "XYZ";
  try {
    const glm::dmat4 m = quarter_turn(app.scene, part, axis, sign);
    if (penetrates_with(app.scene, part, m))
      return fail(app, std::string("rotate: '") + p.name + "' turned about " + names[axis] +
                           " would penetrate its neighbours; not turned");
    Edit e{part, {p.translation, p.transform}, {p.translation, m}, "rotate", {}, {}};
    app.history.push(e);
    apply_pose(app, part, e.after);
    say(app, std::string("rotated '") + p.name + "' 90 degrees " + (sign > 0 ? "+" : "-") + "about " + names[axis]);
  } catch (const Error& ex) {
    fail(app, std::string("rotate: ") + ex.what());
  }
}

void begin_flush_turn(App& app) {
  if (!app.has_scene || !app.selected) return fail(app, "turn: select a part first");
  if (app.drag) return fail(app, "turn: finish the drag first");
  app.turn_pending = !app.turn_pending;
  if (!app.turn_pending) return say(app, "turn cancelled");
  say(app, "turn '" + app.scene.parts[*app.selected].name +
               "': click the face to turn it flush onto (or one of its own faces to put on what it rests on)");
}

void flush_turn_at(App& app, glm::dvec2 wp) {
  app.turn_pending = false;
  if (!app.has_scene || !app.selected) return fail(app, "turn: select a part first");
  const std::size_t part = *app.selected;
  const Part& p = app.scene.parts[part];
  const auto hit = pick_face(app, wp);
  if (!hit) return fail(app, "turn: the click meets no face; not turned");
  try {
    const double tol = tolerance_of(app);
    std::uint32_t face = hit->triangle, onto = 0;
    if (hit->part == part) {
      const auto rest = resting_face(app.scene, part, tol);
      if (!rest) return fail(app, "turn: '" + p.name + "' rests on nothing to turn its face onto; not turned");
      onto = *rest;
    } else {
      onto = app.scene.parts[hit->part].first_face + hit->triangle;
      face = face_to_turn(app.scene, part, onto);
    }
    const FlushTurn t = flush_turn(app.scene, part, face, onto, tol);
    const FaceRef target = app.scene.face(onto);
    Edit e{part, {p.translation, p.transform}, {t.translation, t.transform}, "turn", {}, {}};
    app.history.push(e);
    apply_pose(app, part, e.after);
    char angle[32];
    std::snprintf(angle, sizeof angle, "%.4g", t.angle_deg);
    say(app, "turned '" + p.name + "' face " + std::to_string(face) + " flush onto face " +
                 std::to_string(target.triangle) + " of '" + app.scene.parts[target.part].name + "' (" + angle +
                 " degrees) rotation " + std::to_string(t.rotation.x) + "," + std::to_string(t.rotation.y) + "," +
                 std::to_string(t.rotation.z) + "," + std::to_string(t.rotation.w));
  } catch (const Error& ex) {
    fail(app, ex.what());
  }
}

void frame_selection(App& app) {
  if (!app.has_scene) return;
  const Bounds b = app.selected ? app.scene.part_bounds(*app.selected) : app.scene.bounds();
  const int under = view_at(app.layout, app.cursor);
  for (int i : shown_views(app.layout))
    if (under < 0 || i == under) frame(app.layout.views[i].camera, b, app.layout.views[i].viewport());
  app.dirty_views = true;
}

void set_technique(App& app, const Technique& t) {
  if (app.drag && !switch_technique(app, t)) return;
  app.technique = t;
  say(app, "technique " + (t.kind == TechniqueKind::Axis
                               ? std::string("axis (handles; on the part: ") + app.axis_technique.name() + ")"
                               : t.name()));
}

void request_quit(App& app) {
  if (app.history.dirty()) {
    app.modal = Modal::QuitAsk;
    app.modal_opened = false;
    glfwSetWindowShouldClose(app.window, GLFW_FALSE);
    return;
  }
  app.quit = true;
}

void close_document(App& app) { app.document = SourceDocument{}; }

}  // namespace ofs::viewer

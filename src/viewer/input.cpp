// GLFW input callbacks.
#include "src/viewer/input.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <optional>
#include <set>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include "src/viewer/actions.h"
#include "src/viewer/drag.h"
#include "src/viewer/rotation.h"
#include "src/viewer/view_aids.h"

namespace ofs::viewer {

namespace {

App& app_of(GLFWwindow* w) { return *static_cast<App*>(glfwGetWindowUserPointer(w)); }

bool over_ui(const App& app, glm::dvec2 p) {
  for (const PixelRect& r : app.ui_rects)
    if (p.x >= r.x0 && p.y >= r.y0 && p.x < r.x0 + r.width && p.y < r.y0 + r.height) return true;
  return false;
}

bool text_input_active() { return ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput; }

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  const auto t0 = ViewerTimings::Clock::now();
  App& app = app_of(w);
  flush_move(app);
  if (app.modal != Modal::None) return;
  if (action == GLFW_PRESS) {
    if (over_ui(app, app.cursor) || app.drag || app.camera_drag.view >= 0) return;
    const bool alt = mods & GLFW_MOD_ALT, shift = mods & GLFW_MOD_SHIFT;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE || (button == GLFW_MOUSE_BUTTON_LEFT && alt)) {
      app.camera_drag = {view_at(app.layout, app.cursor), button == GLFW_MOUSE_BUTTON_MIDDLE && shift, app.cursor};
    } else if (button == GLFW_MOUSE_BUTTON_LEFT && app.turn_pending) {
      flush_turn_at(app, app.cursor);
    } else if (button == GLFW_MOUSE_BUTTON_LEFT && app.measure.on) {
      measure_click(app, app.cursor, mods & GLFW_MOD_CONTROL);
    } else if (button == GLFW_MOUSE_BUTTON_LEFT) {
      if (press(app, app.cursor)) app.timings.grabbed(t0, app.scene.parts[app.drag->part].name);
    }
  } else if (action == GLFW_RELEASE) {
    if (button == GLFW_MOUSE_BUTTON_LEFT && app.drag) release(app);
    if (app.camera_drag.view >= 0 && (button == GLFW_MOUSE_BUTTON_MIDDLE || button == GLFW_MOUSE_BUTTON_LEFT))
      app.camera_drag.view = -1;
  }
}

}  // namespace

void flush_move(App& app) {
  if (!app.pending_move) return;
  const glm::dvec2 p = *app.pending_move;
  app.pending_move.reset();
  if (!app.drag) return;
  const std::size_t steps = app.drag->path.size();
  move(app, p);
  if (app.drag && app.drag->path.size() != steps) app.timings.moved(app.pending_since);  // the part was stepped
}

namespace {

void on_cursor(GLFWwindow* w, double x, double y) {
  App& app = app_of(w);
  const glm::dvec2 p(x, y), prev = app.cursor;
  app.cursor = p;
  if (app.drag) {
    if (!app.pending_move) app.pending_since = ViewerTimings::Clock::now();
    app.pending_move = p;  // stepped once this frame (flush_move)
    return;
  }
  if (app.camera_drag.view >= 0) {
    View& v = app.layout.views[app.camera_drag.view];
    const glm::dvec2 d = p - prev;
    if (app.camera_drag.pan)
      pan(v.camera, v.viewport(), d.x, d.y);
    else
      orbit(v.camera, d.x, d.y);
    app.dirty_views = true;
    return;
  }
  // Hover feedback for the handles.
  if (app.has_scene && app.selected && app.technique.kind == TechniqueKind::Axis) {
    const int vi = view_at(app.layout, p);
    Handle h = Handle::None;
    if (vi >= 0) {
      const View& v = app.layout.views[vi];
      const Camera c = view_camera(v, app.scene);
      h = pick_handle(handle_frame(app.scene.part_bounds(*app.selected).center(), c, v.viewport()), c, v.viewport(),
                      glm::floor(p) - glm::dvec2(v.rect.x0, v.rect.y0));
    }
    app.hovered_handle = h;
  }
}

void on_scroll(GLFWwindow* w, double, double dy) {
  App& app = app_of(w);
  flush_move(app);
  if (app.modal != Modal::None || dy == 0.0) return;
  if (app.drag) return depth_pop(app, dy > 0 ? 1 : -1);
  if (over_ui(app, app.cursor)) return;
  if (app.section_hold.held) {  // the wheel with C held moves the section plane
    app.section_hold.used = true;
    return move_section(app, dy > 0 ? 1.0 : -1.0);
  }
  const int vi = view_at(app.layout, app.cursor);
  if (vi < 0) return;
  zoom(app.layout.views[vi].camera, dy);
  app.dirty_views = true;
}

// The technique keys: 1-5 ofs, visible, mouse-ray, view-plane, axis.
std::optional<TechniqueKind> technique_key(int key) {
  switch (key) {
    case GLFW_KEY_1: return TechniqueKind::Ofs;
    case GLFW_KEY_2: return TechniqueKind::Visible;
    case GLFW_KEY_3: return TechniqueKind::MouseRay;
    case GLFW_KEY_4: return TechniqueKind::ViewPlane;
    case GLFW_KEY_5: return TechniqueKind::Axis;
    default: return std::nullopt;
  }
}

void on_key(GLFWwindow* w, int key, int, int action, int mods) {
  App& app = app_of(w);
  flush_move(app);
  if (std::getenv("OFS_VIEWER_TRACE"))
    std::printf("ofs-viewer: key %d action %d mods %d modal %d text %d\n", key, action, mods, int(app.modal),
                int(text_input_active()));
  const bool ctrl = mods & GLFW_MOD_CONTROL, shift = mods & GLFW_MOD_SHIFT, alt = mods & GLFW_MOD_ALT;
  if (key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT) {
    if (app.drag && action != GLFW_REPEAT) lift(app, action == GLFW_PRESS);
    return;
  }
  if (key == GLFW_KEY_C && !ctrl && app.modal == Modal::None && !app.drag && !text_input_active()) {
    // C: a tap turns the section on (or off); held, X / Y / Z / V choose its axis and the wheel moves it.
    if (action == GLFW_PRESS) {
      app.section_hold.held = true;
      app.section_hold.was_on = app.section.axis != SectionAxis::Off;
      app.section_hold.used = false;
      if (app.section.axis == SectionAxis::Off) set_section(app, app.section_hold.last_axis);
    } else if (action == GLFW_RELEASE && app.section_hold.held) {
      if (app.section_hold.was_on && !app.section_hold.used) set_section(app, SectionAxis::Off);
      app.section_hold.held = false;
    }
    return;
  }
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  if (app.section_hold.held && app.modal == Modal::None && !app.drag) {
    const SectionAxis axis = key == GLFW_KEY_X   ? SectionAxis::X
                             : key == GLFW_KEY_Y ? SectionAxis::Y
                             : key == GLFW_KEY_Z ? SectionAxis::Z
                             : key == GLFW_KEY_V ? SectionAxis::View
                                                 : SectionAxis::Off;
    if (axis != SectionAxis::Off) {
      app.section_hold.used = true;
      app.section_hold.last_axis = axis;
      return set_section(app, axis);
    }
  }
  if (key == GLFW_KEY_F12) {
    app.screenshot = true;
    return;
  }
  if (app.modal != Modal::None) {
    if (key == GLFW_KEY_ESCAPE) app.modal = Modal::None;
    return;  // the modal's own keys are read in ui.cpp
  }
  if (app.drag) {
    if (key == GLFW_KEY_ESCAPE) cancel(app);
    // 1-5: the technique the held part goes on with; nothing else while a part is held.
    if (const auto kind = technique_key(key); kind && !ctrl && !alt) {
      Technique t;
      t.kind = *kind;
      set_technique(app, t);
    }
    return;
  }
  if (text_input_active()) return;
  if (ctrl) {
    switch (key) {
      case GLFW_KEY_Z: return shift ? redo(app) : undo(app);
      case GLFW_KEY_Y: return redo(app);
      case GLFW_KEY_S:
        if (shift) {
          app.save_as_field = app.save_path.empty() ? "scene.gltf" : app.save_path;
          app.modal = Modal::SaveAs;
          app.modal_opened = false;
          return;
        }
        return save(app);
      case GLFW_KEY_O:
        app.modal = Modal::Open;
        app.modal_opened = false;
        return;
      case GLFW_KEY_Q: return request_quit(app);
      default: return;
    }
  }
  if (const auto kind = technique_key(key)) {
    Technique t;
    t.kind = *kind;
    return set_technique(app, t);
  }
  switch (key) {
    case GLFW_KEY_TAB:
      app.layout.four = !app.layout.four;
      place_views(app.layout, app.width, app.height);
      app.dirty_views = true;
      return;
    case GLFW_KEY_F: return frame_selection(app);
    case GLFW_KEY_G:
      if (app.drag) return fail(app, "ride-along: the group is fixed for the drag; toggle it before the press");
      app.group = !app.group;
      return say(app, std::string("ride-along ") + (app.group ? "on" : "off"));
    case GLFW_KEY_R: return rotate_selected(app, 1, shift ? -1 : 1);
    case GLFW_KEY_T: return begin_flush_turn(app);
    case GLFW_KEY_H: return alt ? show_all(app) : shift ? isolate_selected(app) : hide_selected(app);
    case GLFW_KEY_X: return toggle_xray(app);
    case GLFW_KEY_P:
      app.show_parts = !app.show_parts;
      return say(app, app.show_parts ? "parts panel shown" : "parts panel hidden");
    case GLFW_KEY_L: return toggle_edges(app);
    case GLFW_KEY_D: return toggle_measure(app);
    case GLFW_KEY_M:
      if (app.drag) return fail(app, "mates: toggle them before the press");
      app.mates = !app.mates;
      return say(app, app.mates ? "mates on" : "mates off (drags ignore them)");
    case GLFW_KEY_E: {
      const int vi = view_at(app.layout, app.cursor);
      const View& v = app.layout.views[vi >= 0 ? vi : app.layout.single];
      return rotate_selected(app, nearest_axis(v.camera.target - v.camera.eye), shift ? -1 : 1);
    }
    case GLFW_KEY_ESCAPE:
      if (app.turn_pending) return app.turn_pending = false, say(app, "turn cancelled");
      app.selected.reset();
      app.dirty_views = true;
      return;
    default: return;
  }
}

struct KeyEvent {
  bool is_char = false;
  int key = 0, scancode = 0, action = 0, mods = 0;
  unsigned codepoint = 0;
};
std::deque<KeyEvent> g_queue;
int g_hold_frames = 0;

void queue_key(GLFWwindow*, int key, int scancode, int action, int mods) {
  g_queue.push_back({false, key, scancode, action, mods, 0});
}
void queue_char(GLFWwindow*, unsigned c) { g_queue.push_back({true, 0, 0, 0, 0, c}); }

void on_drop(GLFWwindow* w, int count, const char** paths) {
  App& app = app_of(w);
  if (count <= 0 || !paths || !paths[0]) return;
  say(app, "dropped " + std::string(paths[0]) +
               (count > 1 ? " (and " + std::to_string(count - 1) + " more, not opened)" : ""));
  open_scene(app, paths[0]);
}

void on_close(GLFWwindow* w) { request_quit(app_of(w)); }

}  // namespace

void install_input(App& app) {
  glfwSetWindowUserPointer(app.window, &app);
  glfwSetMouseButtonCallback(app.window, on_mouse_button);
  glfwSetCursorPosCallback(app.window, on_cursor);
  glfwSetScrollCallback(app.window, on_scroll);
  glfwSetDropCallback(app.window, on_drop);
  glfwSetWindowCloseCallback(app.window, on_close);
}

}  // namespace ofs::viewer

namespace ofs::viewer {

void install_key_queue(App& app) {
  glfwSetKeyCallback(app.window, queue_key);
  glfwSetCharCallback(app.window, queue_char);
}

bool drain_input(App& app) {
  // ImGui's text-input state lags a frame: after a dialog opened or closed, or a field was
  // (de)activated, let two frames pass before the next keys, so they go where they are meant.
  static Modal prev_modal = Modal::None;
  static bool prev_text = false;
  if (app.modal != prev_modal || text_input_active() != prev_text) {
    prev_modal = app.modal;
    prev_text = text_input_active();
    g_hold_frames = std::max(g_hold_frames, 2);
  }
  if (g_hold_frames > 0) {
    --g_hold_frames;
    return !g_queue.empty();
  }
  std::set<int> seen;
  while (!g_queue.empty()) {
    const KeyEvent e = g_queue.front();
    if (e.is_char) {
      ImGui_ImplGlfw_CharCallback(app.window, e.codepoint);
    } else {
      if (!seen.insert(e.key).second) break;  // this key's next event waits for the next frame
      ImGui_ImplGlfw_KeyCallback(app.window, e.key, e.scancode, e.action, e.mods);
      const Modal modal = app.modal;
      on_key(app.window, e.key, e.scancode, e.action, e.mods);
      g_queue.pop_front();
      // A shortcut that moved the keyboard focus (open field, a modal): let ImGui settle
      // before the next keys, which are meant for that field.
      if (app.modal != modal) {
        g_hold_frames = 2;
        break;
      }
      continue;
    }
    g_queue.pop_front();
  }
  return !g_queue.empty();
}

}  // namespace ofs::viewer

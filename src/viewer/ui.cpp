// ImGui panels.
#include "src/viewer/ui.h"

#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "src/viewer/actions.h"
#include "src/viewer/drag.h"

namespace ofs::viewer {

void remember_rect(App& app) {
  const ImVec2 p = ImGui::GetWindowPos(), s = ImGui::GetWindowSize();
  app.ui_rects.push_back(
      {int(std::floor(p.x)), int(std::floor(p.y)), int(std::ceil(s.x)) + 1, int(std::ceil(s.y)) + 1});
}

namespace {

// Runs the interference report on the scene as it stands (on this thread: about a drag
// start per part) and shows it in the Interference panel.
void check_interference_now(App& app) {
  try {
    app.interference = check_interference(app.scene, tolerance_of(app));
    app.interference_pick.reset();
    say(app, "interference check: " + std::to_string(app.interference->interferences.size()) + " interfering pairs, " +
                 std::to_string(app.interference->contacts.size()) + " in contact");
  } catch (const std::exception& e) {
    fail(app, std::string("interference check: ") + e.what());
  }
  app.dirty_views = true;
}

const char* kTechniques[] = {"ofs", "visible", "mouse-ray", "view-plane", "axis"};
const char* kAxes[] = {"axis:X", "axis:Y", "axis:Z", "axis:XY", "axis:YZ", "axis:XZ"};

void main_panel(App& app) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(250, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("OFS", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextUnformatted("Open (Ctrl+O, or drop a file):");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##open", &app.open_field,
                       ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll))
    open_scene(app, app.open_field);
  ImGui::Separator();
  ImGui::TextUnformatted("Technique (keys 1-5)");
  for (int i = 0; i < 5; ++i) {
    if (ImGui::RadioButton(kTechniques[i], int(app.technique.kind) == i)) {
      Technique t;
      t.kind = TechniqueKind(i);
      set_technique(app, t);
    }
    if (i % 2 == 0 && i < 4) ImGui::SameLine(120);
  }
  if (app.technique.kind == TechniqueKind::Axis) {
    int cur = 5;
    for (int i = 0; i < 6; ++i)
      if (app.axis_technique.name() == kAxes[i]) cur = i;
    ImGui::SetNextItemWidth(120);
    if (ImGui::Combo("on the part", &cur, kAxes, 6)) app.axis_technique = parse_technique(kAxes[cur]);
  }
  int coll = app.collision == CollisionCheck::Exact ? 0 : 1;
  ImGui::SetNextItemWidth(120);
  if (ImGui::Combo("collision", &coll, "exact\0framebuffer\0")) {
    app.collision = coll == 0 ? CollisionCheck::Exact : CollisionCheck::Framebuffer;
    say(app, std::string("collision ") + to_string(app.collision));
  }
  ImGui::Separator();
  if (ImGui::Button(app.layout.four ? "1 view [Tab]" : "4 view [Tab]")) {
    app.layout.four = !app.layout.four;
    place_views(app.layout, app.width, app.height);
    app.dirty_views = true;
  }
  ImGui::SameLine();
  if (ImGui::Button("Frame[F]")) frame_selection(app);
  ImGui::SameLine();
  if (ImGui::Button("Parts[P]")) app.show_parts = !app.show_parts;
  if (ImGui::Button("Undo")) undo(app);
  ImGui::SameLine();
  if (ImGui::Button("Redo")) redo(app);
  ImGui::SameLine();
  if (ImGui::Button("Save")) save(app);
  ImGui::SameLine();
  if (ImGui::Button("Save as")) {
    app.save_as_field = app.save_path.empty() ? "scene.gltf" : app.save_path;
    app.modal = Modal::SaveAs;
    app.modal_opened = false;
  }
  if (app.has_scene) {
    // The contact tolerance: auto (from the data) or a length; and the interference check.
    bool automatic = !app.tolerance;
    if (ImGui::Checkbox("auto", &automatic)) {
      app.tolerance.reset();
      if (!automatic) app.tolerance = tolerance_of(app);
    }
    ImGui::SameLine();
    double tol = tolerance_of(app);
    ImGui::SetNextItemWidth(110);
    if (automatic) {
      ImGui::Text("tolerance %.3g m", tol);
    } else if (ImGui::InputDouble("tolerance m", &tol, 0.0, 0.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue)) {
      if (tol >= 0.0 && std::isfinite(tol)) {
        app.tolerance = tol;
        say(app, "contact tolerance " + std::to_string(tol) + " m");
      } else {
        fail(app, "tolerance: must be a finite length >= 0");
      }
    }
    if (ImGui::Button("Check interference")) check_interference_now(app);
    // Ride-along (src/core/ride_along.h), on the same row so the panel keeps its height.
    ImGui::SameLine();
    if (ImGui::Checkbox("group [G]", &app.group)) say(app, std::string("ride-along ") + (app.group ? "on" : "off"));
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "ride-along: parts resting on the dragged part, or held in its fits, move with it "
          "(exact collision only)");
    // Stop at clearance C (DragOptions::keep_clearance).
    double keep = app.keep_clearance;
    ImGui::SetNextItemWidth(55);
    if (ImGui::InputDouble("clearance m", &keep, 0.0, 0.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue)) {
      if (keep >= 0.0 && std::isfinite(keep)) {
        app.keep_clearance = keep;
        say(app,
            keep > 0.0 ? "keep clearance " + std::to_string(keep) + " m" : std::string("keep clearance off (contact)"));
      } else {
        fail(app, "keep clearance: must be a finite length >= 0");
      }
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "keep clearance: OFS drags with exact collision never come closer than this to any other "
          "part; they slide at this distance above surfaces and along what they meet (0: contact)");
    // Mates, on the same row (the panel keeps its height).
    ImGui::SameLine();
    if (ImGui::Checkbox("mates [M]", &app.mates)) say(app, app.mates ? "mates on" : "mates off (drags ignore them)");
    if (ImGui::IsItemHovered()) {
      // The scene's mates, listed.
      std::string list;
      for (std::size_t i = 0; i < app.scene.mates.size() && i < 20; ++i)
        list += "\n  '" + app.scene.mates[i].part + "' " + to_string(app.scene.mates[i].kind) + " with '" +
                app.scene.mates[i].other + "'";
      if (app.scene.mates.size() > 20) list += "\n  ...";
      ImGui::SetTooltip(
          "a drag that ends in a fit records a mate (axial, planar, pocket); the next drag of the part "
          "keeps to it until pulled 40 px off. %zu in the scene:%s",
          app.scene.mates.size(), list.c_str());
    }
  }
  if (app.has_scene && app.selected) {
    // The selection and its mate on one line (the panel keeps its height).
    const std::string& sel = app.scene.parts[*app.selected].name;
    const std::vector<std::size_t> own = mates_of(app.scene.mates, sel);
    if (own.empty()) {
      ImGui::Text("selected: %s", sel.c_str());
    } else {
      const Mate& m = app.scene.mates[own.back()];
      ImGui::Text("selected: %s, %s mate", sel.c_str(), to_string(m.kind));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s mate with '%s'", to_string(m.kind), m.other.c_str());
    }
    if (ImGui::Button("Rotate +Y [R]")) rotate_selected(app, 1, 1);
    ImGui::SameLine();
    if (ImGui::Button("-Y [Shift+R]")) rotate_selected(app, 1, -1);
    if (ImGui::Button(app.turn_pending ? "Flush: click a face... [T]" : "Flush onto a face [T]")) begin_flush_turn(app);
  } else {
    ImGui::TextDisabled("click a part to select it");
  }
  remember_rect(app);
  ImGui::End();
}

// A length for the status line: mm below a metre, else m, 4 significant digits.
std::string length_text(double m) {
  char b[64];
  if (std::abs(m) < 1.0)
    std::snprintf(b, sizeof b, "%.4g mm", m * 1000.0);
  else
    std::snprintf(b, sizeof b, "%.4g m", m);
  return b;
}

// The interference report (geometry/exact/interference.h) as last checked: interfering pairs (with
// depth) then contacts; a click on a pair selects its first part and highlights both.
void interference_panel(App& app) {
  if (!app.interference || !app.has_scene) return;
  const InterferenceReport& rep = *app.interference;
  // Below the main panel (drawn first this frame; its height changes with the selection).
  const float below = app.ui_rects.empty() ? 312.0f : float(app.ui_rects.front().y0 + app.ui_rects.front().height + 4);
  ImGui::SetNextWindowPos(ImVec2(8, below), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  bool open = true;
  ImGui::Begin("Interference", &open,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("%zu interfering, %zu in contact", rep.interferences.size(), rep.contacts.size());
  ImGui::TextDisabled("tolerance %.3g m; click a pair to show it", rep.tolerance);
  const std::size_t n = rep.interferences.size() + rep.contacts.size();
  ImGui::BeginChild("pairs", ImVec2(0, std::min(160.0f, ImGui::GetTextLineHeightWithSpacing() * float(n) + 8.0f)));
  for (std::size_t k = 0; k < n; ++k) {
    const bool inter = k < rep.interferences.size();
    const PairReport& r = inter ? rep.interferences[k] : rep.contacts[k - rep.interferences.size()];
    if (r.a >= app.scene.parts.size() || r.b >= app.scene.parts.size()) continue;
    char label[512];
    if (inter)
      std::snprintf(label, sizeof label, "%s / %s: %.3g m##%zu", app.scene.parts[r.a].name.c_str(),
                    app.scene.parts[r.b].name.c_str(), r.depth, k);
    else
      std::snprintf(label, sizeof label, "%s / %s: contact##%zu", app.scene.parts[r.a].name.c_str(),
                    app.scene.parts[r.b].name.c_str(), k);
    if (inter) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.95f, 0.35f, 0.25f, 1));
    if (ImGui::Selectable(label, app.interference_pick == k)) {
      app.interference_pick = k;
      app.selected = r.a;
      app.dirty_views = true;
      say(app, std::string(inter ? "interference" : "contact") + ": '" + app.scene.parts[r.a].name + "' and '" +
                   app.scene.parts[r.b].name + "'");
    }
    if (inter) ImGui::PopStyleColor();
  }
  ImGui::EndChild();
  remember_rect(app);
  ImGui::End();
  if (!open) app.interference.reset(), app.interference_pick.reset(), app.dirty_views = true;
}

void stats_panel(App& app) {
  ImGui::SetNextWindowPos(ImVec2(float(app.width) - 8, 8), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.75f);
  ImGui::Begin("Stats", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_AlwaysAutoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoCollapse);
  ImGui::Text("%.0f fps", ImGui::GetIO().Framerate);
  ImGui::Text("step %.2f ms  grab %.1f ms", app.last_step_ms, app.last_begin_ms);
  ImGui::Text("draw %.1f ms", app.last_render_ms);
  ImGui::Text("%zu parts, %zu triangles", app.has_scene ? app.scene.parts.size() : 0, app.triangles);
  remember_rect(app);
  ImGui::End();
}

void status_line(App& app) {
  ImGui::SetNextWindowPos(ImVec2(0, float(app.height)), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(float(app.width), 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoScrollbar);
  std::string tech = app.technique.kind == TechniqueKind::Axis ? "axis" : app.technique.name();
  if (app.drag) {
    const Drag& d = *app.drag;
    const char* contact = !d.relation                            ? "-"
                          : *d.relation == Relation::Contact     ? "contact"
                          : *d.relation == Relation::Penetrating ? "PENETRATING"
                                                                 : "separate";
    ImGui::Text("[%s | %s] dragging '%s': %s, %s", d.options.technique.name().c_str(), to_string(app.collision),
                app.scene.parts[d.part].name.c_str(), d.mode.c_str(), contact);
    if (!d.riders.empty()) {
      ImGui::SameLine();
      ImGui::Text("(with %zu riding)", d.riders.size());
    }
    if (d.last && d.last->clearance) {
      // The live clearance (src/core/clearance.h): the gap, 0 in contact, a stored fit's depth negated.
      const Clearance& c = *d.last->clearance;
      ImGui::SameLine();
      ImGui::Text("clearance %s to '%s' (%s-%s)", length_text(c.distance).c_str(), app.scene.parts[c.part].name.c_str(),
                  to_string(c.moved_feature), to_string(c.other_feature));
    }
    if (d.session && !d.session->stored_pairs().empty()) {
      // Pairs stored interfering (a press fit as exported): they may stay as deep, no deeper.
      std::string names;
      for (const StoredPair& sp : d.session->stored_pairs())
        names += (names.empty() ? "'" : ", '") + app.scene.parts[sp.part].name + "'";
      ImGui::SameLine();
      ImGui::Text("(stored fit with %s)", names.c_str());
    }
  } else {
    ImGui::Text("[%s | %s]", tech.c_str(), to_string(app.collision));
  }
  ImGui::SameLine();
  if (!app.message.empty() && app.message != app.last_error) ImGui::TextUnformatted(app.message.c_str());
  if (!app.last_error.empty()) ImGui::TextColored(ImVec4(0.85f, 0.1f, 0.05f, 1), "error: %s", app.last_error.c_str());
  remember_rect(app);
  ImGui::End();
}

void loading_panel(App& app) {
  if (!app.loader.busy()) return;
  ImGui::SetNextWindowPos(ImVec2(float(app.width) * 0.5f, float(app.height) * 0.5f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(360, 0), ImGuiCond_Always);
  ImGui::Begin("Loading", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoCollapse);
  ImGui::TextWrapped("%s", app.loader.path().c_str());
  // load_scene reports no progress, so the bar sweeps while the worker runs.
  const double t = app.loader.elapsed_s();
  const float f = float(std::fmod(t, 1.5) / 1.5);
  char label[64];
  std::snprintf(label, sizeof label, "%.1f s", t);
  ImGui::ProgressBar(f, ImVec2(-1, 0), label);
  remember_rect(app);
  ImGui::End();
}

// The Save-as and Open dialogs: one path field (focused, its text selected), Enter or the
// button acts, Esc or Cancel closes.
void path_modal(App& app, Modal which) {
  if (app.modal != which) return;
  const bool saving = which == Modal::SaveAs;
  const char* title = saving ? "Save as" : "Open";
  std::string& field = saving ? app.save_as_field : app.open_field;
  if (!app.modal_opened) {
    ImGui::OpenPopup(title);
    app.modal_opened = true;
  }
  ImGui::SetNextWindowPos(ImVec2(float(app.width) * 0.5f, float(app.height) * 0.4f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(saving ? "glTF file (.gltf or .glb):"
                                  : "Scene (builtin:NAME, .gltf, .glb, .stl, .obj, .off, .ply):");
    ImGui::SetNextItemWidth(420);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    bool go =
        ImGui::InputText("##path", &field, ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll);
    go |= ImGui::Button(saving ? "Save" : "Open");
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel") || app.modal != which;
    if (go) {
      if (!saving) {
        app.modal = Modal::None;
        open_scene(app, field);
      } else if (save_as(app, field)) {
        app.modal = Modal::None;
        if (app.quit_after_save) app.quit = true;
      }
    }
    if (cancel) app.modal = Modal::None, app.quit_after_save = false;
    if (app.modal != which) ImGui::CloseCurrentPopup();
    remember_rect(app);
    ImGui::EndPopup();
  } else {
    app.modal = Modal::None;
  }
}

void quit_modal(App& app) {
  if (app.modal != Modal::QuitAsk) return;
  if (!app.modal_opened) {
    ImGui::OpenPopup("Unsaved changes");
    app.modal_opened = true;
  }
  ImGui::SetNextWindowPos(ImVec2(float(app.width) * 0.5f, float(app.height) * 0.4f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has unsaved changes.", app.source.c_str());
    const bool s = ImGui::Button("Save and quit [S]") || ImGui::IsKeyPressed(GLFW_KEY_S, false);
    ImGui::SameLine();
    const bool d = ImGui::Button("Quit without saving [D]") || ImGui::IsKeyPressed(GLFW_KEY_D, false);
    ImGui::SameLine();
    const bool c = ImGui::Button("Cancel [Esc]") || app.modal != Modal::QuitAsk;
    if (s) {
      if (app.save_path.empty()) {
        app.modal = Modal::SaveAs;
        app.modal_opened = false;
        app.quit_after_save = true;
        app.save_as_field = "scene.gltf";
      } else if (save_as(app, app.save_path)) {
        app.quit = true;
      }
    } else if (d) {
      app.quit = true;
    } else if (c) {
      app.modal = Modal::None;
    }
    if (app.quit || app.modal != Modal::QuitAsk) {
      if (app.modal == Modal::QuitAsk) app.modal = Modal::None;
      ImGui::CloseCurrentPopup();
    }
    remember_rect(app);
    ImGui::EndPopup();
  } else {
    app.modal = Modal::None;
  }
}

}  // namespace

void draw_ui(App& app) {
  app.ui_rects.clear();
  main_panel(app);
  interference_panel(app);
  stats_panel(app);
  parts_panel(app);
  status_line(app);
  loading_panel(app);
  path_modal(app, Modal::SaveAs);
  path_modal(app, Modal::Open);
  quit_modal(app);
}

}  // namespace ofs::viewer

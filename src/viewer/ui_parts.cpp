// The Parts panel: view aids, the part tree (nested as the file's hierarchy, with triangle
// counts, a state column and per-row visibility; a search field flattens it to the matches),
// the measure readout and the keys.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "src/viewer/actions.h"
#include "src/viewer/drag.h"
#include "src/viewer/ui.h"
#include "src/viewer/view_aids.h"

namespace ofs::viewer {

namespace {

constexpr float kPanelWidth = 360.0f;

// One group of the tree: the groups below it (in order of first appearance) and its parts.
struct TreeNode {
  std::string name;
  std::vector<TreeNode> children;
  std::vector<std::size_t> parts;
  TreeNode& child(const std::string& n) {
    for (TreeNode& c : children)
      if (c.name == n) return c;
    children.push_back(TreeNode{n, {}, {}});
    return children.back();
  }
};

TreeNode build_tree(const Scene& scene) {
  TreeNode root;
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    TreeNode* n = &root;
    for (const std::string& g : scene.parts[i].groups) n = &n->child(g);
    n->parts.push_back(i);
  }
  return root;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// A part's row; its text goes to `rows` (OFS_VIEWER_TREE=1 prints the rows when they change:
// tests read them and click them).
void part_row(App& app, std::size_t i, int depth, std::vector<std::string>& rows) {
  const Part& p = app.scene.parts[i];
  ImGui::TableNextRow();
  ImGui::TableSetColumnIndex(0);
  const bool selected = app.selected == i;
  const std::string label = p.name + "##part" + std::to_string(i);
  const bool hidden = is_hidden(app, i);
  if (hidden) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.55f, 0.55f, 0.55f, 1));
  if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_None)) {
    if (hidden) {
      fail(app, "'" + p.name + "' is hidden; show it to select it");
    } else {
      app.selected = i;
      app.dirty_views = true;
      say(app, "selected '" + p.name + "'");
    }
  }
  const ImVec2 at = ImGui::GetItemRectMin(), size = ImGui::GetItemRectSize();
  if (hidden) ImGui::PopStyleColor();
  ImGui::TableSetColumnIndex(1);
  ImGui::Text("%zu", p.triangle_count());
  ImGui::TableSetColumnIndex(2);
  const std::string state = part_state(app, i);
  if (state.find("interfering") != std::string::npos)
    ImGui::TextColored(ImVec4(0.9f, 0.3f, 0.2f, 1), "%s", state.c_str());
  else
    ImGui::TextUnformatted(state.c_str());
  ImGui::TableSetColumnIndex(3);
  bool visible = !hidden;
  const std::string vis = "##vis" + std::to_string(i);
  if (ImGui::Checkbox(vis.c_str(), &visible)) set_hidden(app, i, !visible);
  const ImVec2 box = ImGui::GetItemRectMin(), box_size = ImGui::GetItemRectSize();
  char line[512];
  std::snprintf(line, sizeof line, "\"%s\" depth %d triangles %zu state \"%s\" visible %d at %d,%d eye %d,%d",
                p.name.c_str(), depth, p.triangle_count(), state.c_str(), visible ? 1 : 0, int(at.x + 6),
                int(at.y + size.y / 2), int(box.x + box_size.x / 2), int(box.y + box_size.y / 2));
  rows.push_back(line);
}

void tree_rows(App& app, const TreeNode& node, int depth, std::vector<std::string>& rows) {
  for (const TreeNode& c : node.children) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    // The tree node indents what is drawn inside it (the rows below it in this column).
    const bool open =
        ImGui::TreeNodeEx(c.name.c_str(), ImGuiTreeNodeFlags_DefaultOpen | ImGuiTreeNodeFlags_SpanFullWidth);
    rows.push_back("group \"" + c.name + "\" depth " + std::to_string(depth));
    if (open) {
      tree_rows(app, c, depth + 1, rows);
      ImGui::TreePop();
    }
  }
  for (std::size_t i : node.parts) part_row(app, i, depth, rows);
}

void aids(App& app) {
  if (ImGui::Checkbox("edges [L]", &app.edges)) app.edges = !app.edges, toggle_edges(app);
  ImGui::SameLine();
  if (ImGui::Checkbox("X-ray [X]", &app.xray)) app.xray = !app.xray, toggle_xray(app);
  ImGui::SameLine();
  if (ImGui::Checkbox("measure [D]", &app.measure.on)) app.measure.on = !app.measure.on, toggle_measure(app);
  int axis = int(app.section.axis);
  ImGui::SetNextItemWidth(70);
  if (ImGui::Combo("section [C]", &axis, "off\0X\0Y\0Z\0view\0")) {
    set_section(app, SectionAxis(axis));
    if (axis != 0) app.section_hold.last_axis = SectionAxis(axis);
  }
  if (app.section.axis != SectionAxis::Off) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    const double span = app.scene.size();
    double offset = app.section.plane.offset;
    if (ImGui::DragScalar("##offset", ImGuiDataType_Double, &offset, float(span / 400.0), nullptr, nullptr, "%.4g")) {
      app.section.plane.offset = offset;
      app.dirty_views = true;
    }
  }
  if (ImGui::Button("Hide [H]")) hide_selected(app);
  ImGui::SameLine();
  if (ImGui::Button("Isolate [Shift+H]")) isolate_selected(app);
  ImGui::SameLine();
  if (ImGui::Button("Show all [Alt+H]")) show_all(app);
  const auto hidden = std::count(app.hidden.begin(), app.hidden.end(), true);
  if (hidden > 0)
    ImGui::TextDisabled("%lld hidden: not drawn, picked or slid on; they still collide", (long long)hidden);
  const MeasureAid& m = app.measure;
  if (m.on) {
    if (m.points.size() == 2)
      ImGui::Text("distance %.6g (%s to %s)", measured_distance(m), m.points[0].snap.c_str(), m.points[1].snap.c_str());
    else
      ImGui::TextDisabled("click two points (%zu picked)", m.points.size());
    if (m.part_distance && app.selected && m.other)
      ImGui::Text("'%s' to '%s': %.6g (exact)", app.scene.parts[*app.selected].name.c_str(),
                  app.scene.parts[*m.other].name.c_str(), *m.part_distance);
    else
      ImGui::TextDisabled("Ctrl+click two parts: their exact distance");
  }
}

void keys_help() {
  if (!ImGui::CollapsingHeader("Keys")) return;
  ImGui::TextUnformatted(
      "drag  move a part (left button)\n"
      "Alt+drag / middle  orbit, Shift+middle pan, wheel zoom\n"
      "wheel while dragging  Depth-Pop; Shift  lift off\n"
      "Esc  cancel the drag / clear the selection\n"
      "1-5  technique: ofs, visible, mouse-ray, view-plane, axis\n"
      "Tab  four views   F  frame the selection   P  this panel\n"
      "G  ride-along   M  mates\n"
      "R / Shift+R  turn 90 deg about Y; E  about the view axis\n"
      "T  then a click: turn flush onto a face\n"
      "H  hide   Shift+H  isolate   Alt+H  show all\n"
      "C  section on/off; hold C: X/Y/Z/V axis, wheel moves it\n"
      "X  X-ray of the selection   L  edges\n"
      "D  measure: two clicks; Ctrl+click a second part\n"
      "Ctrl+Z / Ctrl+Y  undo / redo\n"
      "Ctrl+S  save   Ctrl+Shift+S  save as   Ctrl+O  open\n"
      "Ctrl+Q  quit   F12  screenshot");
}

}  // namespace

void parts_panel(App& app) {
  if (!app.has_scene || !app.show_parts) return;
  const float top = app.ui_rects.empty() ? 90.0f : float(app.ui_rects.back().y0 + app.ui_rects.back().height + 4);
  ImGui::SetNextWindowPos(ImVec2(float(app.width) - 8.0f, top), ImGuiCond_Always, ImVec2(1, 0));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, 0), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("Parts [P]", &app.show_parts,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings);
  aids(app);
  ImGui::SetNextItemWidth(-1);
  ImGui::InputTextWithHint("##filter", "search parts", &app.tree_filter);
  std::vector<std::string> rows;
  const float max_h = std::max(80.0f, float(app.height) - top - 200.0f);
  std::set<std::string> group_paths;  // every group row of the tree, by its path
  for (const Part& p : app.scene.parts) {
    std::string key;
    for (const std::string& g : p.groups) group_paths.insert(key += g + '\n');
  }
  const std::size_t groups = group_paths.size();
  const float want =
      (ImGui::GetTextLineHeightWithSpacing() + 4.0f) * float(app.scene.parts.size() + groups + 1) + 12.0f;
  const ImGuiTableFlags flags = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV;
  if (ImGui::BeginTable("tree", 4, flags, ImVec2(0, std::min(max_h, want)))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("part", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("tris", ImGuiTableColumnFlags_WidthFixed, 48.0f);
    ImGui::TableSetupColumn("state", ImGuiTableColumnFlags_WidthFixed, 62.0f);
    ImGui::TableSetupColumn("eye", ImGuiTableColumnFlags_WidthFixed, 24.0f);
    ImGui::TableHeadersRow();
    if (app.tree_filter.empty()) {
      tree_rows(app, build_tree(app.scene), 0, rows);
    } else {
      const std::string want_text = lower(app.tree_filter);
      for (std::size_t i = 0; i < app.scene.parts.size(); ++i)
        if (lower(app.scene.parts[i].name).find(want_text) != std::string::npos) part_row(app, i, 0, rows);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled(app.interference ? "state: moved since opened; contact / interfering as last checked"
                                       : "state: moved since opened (Check interference adds contact / interfering)");
  keys_help();
  remember_rect(app);
  ImGui::End();
  // The rows drawn, for tests (OFS_VIEWER_TREE=1): printed when they change.
  static std::string last;
  if (std::getenv("OFS_VIEWER_TREE")) {
    std::string all;
    for (const std::string& r : rows) all += "ofs-viewer: tree " + r + "\n";
    all += "ofs-viewer: tree end " + std::to_string(rows.size()) + " rows\n";
    if (all != last) {
      std::cout << all << std::flush;
      last = all;
    }
  }
}

}  // namespace ofs::viewer

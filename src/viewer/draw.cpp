// View drawing and screenshots.
#include "src/viewer/draw.h"

#include <chrono>
#include <cstring>

#include <epoxy/gl.h>
#include <imgui.h>

#include "render/image.h"
#include "src/viewer/drag.h"
#include "src/viewer/kept_structures.h"
#include "src/viewer/view_aids.h"

namespace ofs::viewer {

namespace {

// The measure tool's points, the line between them with its length, and the part-to-part
// distance's closest points.
void draw_measure(ImDrawList* bg, const App& app, const View& v) {
  const MeasureAid& m = app.measure;
  if (!m.on) return;
  const Camera c = view_camera(v, app.scene);
  auto at = [&](const glm::dvec3& w, ImVec2& out) {
    const glm::dvec3 p = c.project(v.viewport(), w);
    out = ImVec2(float(v.rect.x0 + p.x), float(v.rect.y0 + p.y));
    return p.z > c.znear;
  };
  const ImU32 colour = IM_COL32(200, 20, 160, 255);
  ImVec2 a, b;
  for (const MeasurePoint& p : m.points)
    if (at(p.point, a)) bg->AddCircle(a, 5.0f, colour, 0, 2.0f);
  char label[64];
  if (m.points.size() == 2 && at(m.points[0].point, a) && at(m.points[1].point, b)) {
    bg->AddLine(a, b, colour, 2.0f);
    std::snprintf(label, sizeof label, "%.6g", measured_distance(m));
    bg->AddText(ImVec2(0.5f * (a.x + b.x) + 6, 0.5f * (a.y + b.y) - 14), colour, label);
  }
  if (m.part_distance && at(m.on_a, a) && at(m.on_b, b)) {
    bg->AddLine(a, b, IM_COL32(20, 120, 220, 255), 2.0f);
    std::snprintf(label, sizeof label, "%.6g", *m.part_distance);
    bg->AddText(ImVec2(0.5f * (a.x + b.x) + 6, 0.5f * (a.y + b.y) + 2), IM_COL32(20, 120, 220, 255), label);
  }
}

// View i's camera as drawn: during a drag each view's depth range is held (hold_depth_range),
// so that the parts that stay are drawn once per press.
Camera drawn_camera(App& app, int i) {
  Camera cam = view_camera(app.layout.views[i], app.scene);
  if (app.drag && i >= 0 && i < int(app.drag->view_depth.size())) cam = hold_depth_range(app.drag->view_depth[i], cam);
  return cam;
}

}  // namespace

void draw_views(App& app) {
  ImDrawList* bg = ImGui::GetBackgroundDrawList();
  if (!app.has_scene || !app.renderer || !app.view_renderer) return;
  ShowDragPose shown(app);
  const auto views = shown_views(app.layout);
  if (app.dirty_views) {
    if (!app.drag_warm)
      warm_up_drag(app);  // once per renderer (not timed): the first grab then draws as fast as the next
    else if (!app.drag)
      keep_part_structures(app, 1);  // a part a drag moved: its own structure again
    const auto t0 = std::chrono::steady_clock::now();
    const ViewStyle style = view_style(app);
    const std::size_t static_images = app.view_renderer->static_images_drawn();
    for (int i : views) {
      View& v = app.layout.views[i];
      if (v.rect.empty()) continue;
      v.texture = app.view_renderer->draw(i, app.scene, drawn_camera(app, i), v.viewport(), style);
    }
    app.timings.static_images += app.view_renderer->static_images_drawn() - static_images;
    app.dirty_views = false;
    if (app.timings.on) glFinish();  // the views' render finished: scene_ms is its whole cost
    app.last_render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  } else if (app.drag && !app.pending_move) {
    // A drag's idle frame (nothing moved): the image of the parts that stay, which the press's
    // frame left for now (ViewStyle::defer_static), so that the drag frames reuse it.
    const ViewStyle style = view_style(app);
    const std::size_t static_images = app.view_renderer->static_images_drawn();
    for (int i : views) {
      const View& v = app.layout.views[i];
      if (v.rect.empty()) continue;
      app.view_renderer->prepare_static(i, app.scene, drawn_camera(app, i), v.viewport(), style);
    }
    app.timings.static_images += app.view_renderer->static_images_drawn() - static_images;
  }
  for (int i : views) {
    const View& v = app.layout.views[i];
    if (!v.texture || v.rect.empty()) continue;
    const ImVec2 a(float(v.rect.x0), float(v.rect.y0)),
        b(float(v.rect.x0 + v.rect.width), float(v.rect.y0 + v.rect.height));
    if (app.layout.four) {
      bg->AddRect(a, b, IM_COL32(90, 90, 90, 255));
      const char* label = to_string(v.kind);
      bg->AddText(ImVec2(0.5f * (a.x + b.x) - 0.5f * ImGui::CalcTextSize(label).x, a.y + 6), IM_COL32(40, 40, 40, 255),
                  label);
    }
    if (app.drag && app.drag->view == i && app.drag->last && app.drag->last->clearance &&
        app.drag->last->clearance->distance > 0.0) {
      // The live clearance: a line between the two closest points, dots at its ends.
      const Camera c = view_camera(v, app.scene);
      const Clearance& cl = *app.drag->last->clearance;
      const glm::dvec3 p = c.project(v.viewport(), cl.on_moved), q = c.project(v.viewport(), cl.on_other);
      if (p.z > c.znear && q.z > c.znear) {
        const ImVec2 pa(float(v.rect.x0 + p.x), float(v.rect.y0 + p.y)),
            qa(float(v.rect.x0 + q.x), float(v.rect.y0 + q.y));
        bg->AddLine(pa, qa, IM_COL32(20, 120, 220, 255), 2.0f);
        bg->AddCircleFilled(pa, 3.0f, IM_COL32(20, 120, 220, 255));
        bg->AddCircleFilled(qa, 3.0f, IM_COL32(20, 120, 220, 255));
      }
    }
    if (!app.drag && app.selected) {
      // The selection's mates: an axial mate's line, a planar mate's patch, a pocket's ring.
      const Camera c = view_camera(v, app.scene);
      const Part& sp = app.scene.parts[*app.selected];
      const Bounds sb = app.scene.part_bounds(*app.selected);
      const double reach = 0.6 * glm::length(sb.max - sb.min);
      const ImU32 colour = IM_COL32(230, 120, 20, 255);
      auto at = [&](const glm::dvec3& w, ImVec2& out) {
        const glm::dvec3 p = c.project(v.viewport(), w);
        out = ImVec2(float(v.rect.x0 + p.x), float(v.rect.y0 + p.y));
        return p.z > c.znear;
      };
      for (std::size_t k : mates_of(app.scene.mates, sp.name)) {
        const Mate& m = app.scene.mates[k];
        ImVec2 a, b;
        if (m.kind == MateKind::Axial) {
          if (at(m.point - reach * m.axis, a) && at(m.point + reach * m.axis, b)) bg->AddLine(a, b, colour, 2.0f);
        } else if (m.kind == MateKind::Planar) {
          const glm::dvec3 e = std::abs(m.axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
          const glm::dvec3 u = glm::normalize(glm::cross(m.axis, e)) * 0.5 * reach, w = glm::cross(m.axis, u);
          const glm::dvec3 o = sb.center() - glm::dot(sb.center() - m.point, m.axis) * m.axis;
          ImVec2 q[4];
          bool ok = at(o + u + w, q[0]) && at(o - u + w, q[1]) && at(o - u - w, q[2]) && at(o + u - w, q[3]);
          if (ok) bg->AddPolyline(q, 4, colour, ImDrawFlags_Closed, 2.0f);
        } else if (at(m.point, a)) {
          bg->AddCircle(a, 8.0f, colour, 0, 2.0f);
        }
      }
    }
    draw_measure(bg, app, v);
    const bool handles = app.technique.kind == TechniqueKind::Axis &&
                         ((app.drag && app.drag->handle != Handle::None) || (!app.drag && app.selected));
    if (handles) {
      const std::size_t part = app.drag ? app.drag->part : *app.selected;
      const Camera c = view_camera(v, app.scene);
      const HandleFrame hf = handle_frame(app.scene.part_bounds(part).center(), c, v.viewport());
      draw_handles(bg, hf, c, v.viewport(), glm::dvec2(v.rect.x0, v.rect.y0),
                   app.drag ? app.drag->handle : Handle::None, app.hovered_handle);
    }
  }
}

void present_views(const App& app) {
  if (!app.has_scene || !app.view_renderer) return;
  for (int i : shown_views(app.layout)) {
    const View& v = app.layout.views[i];
    if (v.texture && !v.rect.empty()) app.view_renderer->present(i, v.rect.x0, v.rect.y0, app.height);
  }
}

void free_view_textures(App& app) {
  for (View& v : app.layout.views) v.texture = 0;  // the view renderer owns them
}

void write_screenshot(int width, int height, const std::string& path) {
  ImageRGBA img(width, height);
  std::vector<std::uint8_t> raw(std::size_t(width) * height * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  for (int y = 0; y < height; ++y)  // GL rows start at the bottom
    std::memcpy(img.at(0, y), &raw[std::size_t(height - 1 - y) * width * 4], std::size_t(width) * 4);
  for (std::size_t i = 3; i < img.pixels.size(); i += 4) img.pixels[i] = 255;
  write_png(path, img);
}

}  // namespace ofs::viewer

// ofs-viewer: the interactive assembly viewer. A GLFW window with an OpenGL core context
// (libepoxy loads GL for the renderer, ImGui's OpenGL3 backend its own), Dear ImGui panels,
// and the main loop: events, loader, views, panels, screenshot, swap.
// OFS_VIEWER_TRACE=1 prints every drag step and key event on stdout (for debugging tests).
//
// What it prints, one flushed line each (tests follow these; tests/test_viewer*.cpp):
// stdout, notes ("ofs-viewer: " + ...):
//   rendering with RENDERER, OpenGL VERSION       loading PATH
//   opened PATH (N parts, T triangles) camera "CAMERA" size WxH, then per view:
//   view top|front|side|perspective camera "CAMERA"
//   ready | ready (no scene; ...)                 dropped PATH [(and N more, not opened)]
//   selected 'NAME' | selection cleared           technique NAME
//   moved part "NAME" technique T collision C view V size WxH camera "CAMERA" path "X,Y ..."
//     replayable yes|no translation DX,DY,DZ [contact|separate|penetrating] mode MODE
//     (MODE: grab surface free popped depth-pop handle; free also while Shift lifts)
//   Depth-Pop: contact I of N along the ray, translation DX,DY,DZ RELATION
//   Depth-Pop: no contact farther|nearer along the ray (N in all)
//   lifted onto the free-space plane (axis:PLANE), mode free | back on the surfaces (T)
//   saved PATH    undo|redo LABEL 'NAME' translation X,Y,Z    rotated 'NAME' 90 degrees ...
//   screenshot PATH    drag cancelled; the part is back at its start pose
//   timings FILE (at exit, with --timings FILE: src/viewer/timings.h)
// (translations: %.17g doubles, relative to the part's pose at the press).
// stderr, errors: "ofs-viewer: " + one line naming the file or argument and what is wrong.
#include <chrono>
#include <cstdio>
#include <iostream>

// epoxy before any other GL header (it replaces GL/gl.h, which GLFW includes).
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "geometry/error.h"
#include "render/gl_context.h"
#include "src/viewer/actions.h"
#include "src/viewer/app.h"
#include "src/viewer/drag.h"
#include "src/viewer/draw.h"
#include "src/viewer/input.h"
#include "src/viewer/ui.h"

namespace {

// GLFW's errors: kept for the one-line message of a failed start, printed once running.
std::string g_glfw_error;
bool g_running = false;
void glfw_error(int code, const char* text) {
  g_glfw_error = text ? text : "";
  if (g_running) std::fprintf(stderr, "ofs-viewer: GLFW error %d: %s\n", code, g_glfw_error.c_str());
}

// A 4.5 core context where the driver has one (the renderer's reversed-Z path, as the
// headless context of `ofs replay`), else 3.3 core.
GLFWwindow* open_window(int w, int h) {
  const int versions[2][2] = {{4, 5}, {3, 3}};
  for (const auto& v : versions) {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, v[0]);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, v[1]);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    if (GLFWwindow* win = glfwCreateWindow(w, h, "ofs-viewer", nullptr, nullptr)) return win;
  }
  return nullptr;
}

int run(int argc, char** argv) {
  using namespace ofs::viewer;
  App app;
  try {
    app.options = parse_viewer_options(argc, argv);
  } catch (const ofs::Error& e) {
    std::cerr << "ofs-viewer: " << e.what() << "\n";
    return 2;
  }
  if (app.options.help) {
    std::cout << viewer_usage();
    return 0;
  }
  ofs::use_spare_raster_threads();  // before the GL driver loads (render/gl_context.h)
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    std::cerr << "ofs-viewer: cannot open a window (" << g_glfw_error
              << "); without a display use the `ofs` command line (ofs demo, ofs replay)\n";
    return 2;
  }
  app.window = open_window(app.options.size.width, app.options.size.height);
  if (!app.window) {
    std::cerr << "ofs-viewer: cannot create an OpenGL 3.3 core window (" << g_glfw_error << ")\n";
    glfwTerminate();
    return 2;
  }
  glfwMakeContextCurrent(app.window);
  ofs::keep_freed_heap_memory();  // llvmpipe's per-frame bins stay mapped (render/gl_context.h)
  g_running = true;
  glfwSwapInterval(1);
  std::cout << "ofs-viewer: rendering with " << reinterpret_cast<const char*>(glGetString(GL_RENDERER)) << ", OpenGL "
            << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << std::endl;
  app.timings.on = !app.options.timings.empty();
  app.timings.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  app.technique = app.options.technique;
  app.axis_technique = ofs::parse_technique("axis:XZ");
  if (app.technique.kind == ofs::TechniqueKind::Axis) app.axis_technique = app.technique;
  app.collision = app.options.collision;
  app.tolerance = app.options.tolerance;
  app.keep_clearance = app.options.keep_clearance;
  app.mates = app.options.mates;
  app.layout.four = app.options.four_view;

  install_input(app);  // before ImGui's, which chain to these
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(app.window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  install_key_queue(app);

  glfwGetFramebufferSize(app.window, &app.width, &app.height);
  place_views(app.layout, app.width, app.height);
  open_scene(app, app.options.scene);
  bool announced = false;
  std::string title;
  bool keys_pending = false;

  while (!app.quit) {
    if (keys_pending || app.loader.busy() || app.drag || app.modal != Modal::None || !announced)
      glfwPollEvents();
    else
      glfwWaitEventsTimeout(0.1);
    keys_pending = drain_input(app);
    const bool moved = app.pending_move.has_value();
    flush_move(app);
    if (!moved) go_on(app);  // the mouse rests: a step the work budget cut goes on
    if (glfwWindowShouldClose(app.window)) {
      glfwSetWindowShouldClose(app.window, GLFW_FALSE);
      request_quit(app);
    }
    poll_loader(app);
    int w = 0, h = 0;
    glfwGetFramebufferSize(app.window, &w, &h);
    if (w != app.width || h != app.height) {
      app.width = w, app.height = h;
      place_views(app.layout, w, h);
      app.dirty_views = true;
    }
    if (app.title_dirty || title != window_title(app)) {
      title = window_title(app);
      glfwSetWindowTitle(app.window, title.c_str());
      app.title_dirty = false;
    }
    const auto frame_start = ViewerTimings::Clock::now();
    // Timing: every frame outside a drag re-renders the views (a drag re-renders them at each step).
    if (app.timings.on && !app.drag) app.dirty_views = true;
    const bool render_scene = app.dirty_views && app.has_scene && app.renderer;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    draw_views(app);
    draw_ui(app);
    ImGui::Render();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, app.width, app.height);
    glClearColor(0.85f, 0.85f, 0.86f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    present_views(app);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (app.timings.on) glFinish();
    const double draw_ms = std::chrono::duration<double, std::milli>(ViewerTimings::Clock::now() - frame_start).count();
    if (app.screenshot) {
      app.screenshot = false;
      std::string path = app.options.screenshot;
      if (app.screenshot_count++ > 0) {
        const auto dot = path.rfind('.');
        const std::string n = "-" + std::to_string(app.screenshot_count);
        path = dot == std::string::npos ? path + n : path.substr(0, dot) + n + path.substr(dot);
      }
      try {
        write_screenshot(app.width, app.height, path);
        say(app, "screenshot " + path);
      } catch (const ofs::Error& e) {
        fail(app, e.what());
      }
    }
    const auto swap_start = ViewerTimings::Clock::now();
    glfwSwapBuffers(app.window);
    if (app.timings.on) {
      glFinish();
      const double swap_ms =
          std::chrono::duration<double, std::milli>(ViewerTimings::Clock::now() - swap_start).count();
      app.timings.frame_done(draw_ms, app.last_render_ms, swap_ms, render_scene);
    }
    if (!announced && app.has_scene && !app.loader.busy()) {
      announced = true;
      say(app, "ready");
    } else if (!announced && !app.has_scene && !app.loader.busy()) {
      announced = true;
      say(app, "ready (no scene; open one from the panel or drop a file)");
    }
  }
  int status = 0;
  if (app.timings.on) {
    try {
      write_timings(app, app.options.timings);
      std::cout << "ofs-viewer: timings " << app.options.timings << std::endl;
    } catch (const ofs::Error& e) {
      std::cerr << "ofs-viewer: " << e.what() << std::endl;
      status = 2;
    }
  }
  app.loader.wait();
  app.drag.reset();
  close_document(app);
  free_view_textures(app);
  app.view_renderer.reset();
  app.renderer.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(app.window);
  glfwTerminate();
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "ofs-viewer: " << e.what() << "\n";
    return 1;
  }
}

// The viewer's view drawing (render/view_renderer.h) headless, issue 12 item 3 and issue 17
// item 7: one shaded view of a ~110k-triangle real model (the shared ToyCar glTF) at 1200x760
// per iteration, drawn and finished (glFinish), plain, with feature edges, with edges and the
// section plane, and in X-ray; and with the file's own camera (the view the viewer opens with,
// the model filling it) with edges, and with edges and the section; and a drag frame (the glass
// moving over the cached image of the rest). Rows: view/<scene>/<style>, counters frame_median_ms,
// frame_p95_ms, frame_max_ms (wall time of draw + glFinish), triangles, width, height.
#include <benchmark/benchmark.h>

#include <epoxy/gl.h>

#include "bench_common.h"
#include "render/view_renderer.h"

namespace ofs::bench {
namespace {

const Viewport kViewVp{1200, 760};

struct ViewCase {
  Scene scene;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<ViewRenderer> view;
  Camera camera;       // the whole model, a third of the image
  Camera file_camera;  // the file's first camera (the viewer opens with it): the model fills the view
};

ViewCase& toycar() {
  static ViewCase c = [] {
    GlContext::shared_headless();
    ViewCase v;
    v.scene = load_scene(shared_dir() + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
    v.renderer = std::make_unique<Renderer>(v.scene);
    v.view = std::make_unique<ViewRenderer>(*v.renderer, v.scene);
    const Bounds b = v.scene.bounds();
    v.camera.target = b.center();
    v.camera.eye = b.center() + glm::dvec3(0.8, 0.6, 1.0) * (2.2 * b.radius());
    v.camera.up = {0, 1, 0};
    v.camera.fov_deg = 45;
    const double d = glm::length(v.camera.eye - v.camera.target);
    v.camera.znear = std::max(d - 2.0 * b.radius(), d * 1e-3);
    v.camera.zfar = d + 2.0 * b.radius();
    v.file_camera = v.scene.cameras.empty() ? v.camera : v.scene.cameras[0];
    const double fd = glm::length(v.file_camera.eye - b.center());
    v.file_camera.znear = std::max(fd - 2.0 * b.radius(), fd * 1e-3);
    v.file_camera.zfar = fd + 2.0 * b.radius();
    return v;
  }();
  return c;
}

void view_row(benchmark::State& st, const ViewStyle& style, bool file_camera = false) {
  ViewCase& c = toycar();
  const Camera camera = file_camera ? c.file_camera : c.camera;
  std::vector<double> ms;
  c.view->draw(0, c.scene, camera, kViewVp, style);  // warm (shader variants compile on first use)
  glFinish();
  for (auto _ : st) {
    const auto t0 = Clock::now();
    c.view->draw(0, c.scene, camera, kViewVp, style);
    glFinish();
    ms.push_back(ms_since(t0));
  }
  std::size_t tris = 0;
  for (const Part& p : c.scene.parts) tris += p.triangle_count();
  st.counters["frame_median_ms"] = median(ms);
  st.counters["frame_p95_ms"] = quantile(ms, 0.95);
  st.counters["frame_max_ms"] = quantile(ms, 1.0);
  st.counters["triangles"] = double(tris);
  st.counters["width"] = kViewVp.width;
  st.counters["height"] = kViewVp.height;
  st.counters["samples"] = c.view->samples();
}

ViewStyle with(bool edges, bool section, bool xray) {
  ViewStyle s;
  s.edges = edges;
  if (section) s.section = SectionPlane{{1, 0, 0}, toycar().scene.bounds().center().x};
  if (xray) s.xray = 2;  // the glass, inside the body
  s.outline = {0};
  return s;
}

void BM_ViewPlain(benchmark::State& st) { view_row(st, with(false, false, false)); }
void BM_ViewEdges(benchmark::State& st) { view_row(st, with(true, false, false)); }
void BM_ViewEdgesSection(benchmark::State& st) { view_row(st, with(true, true, false)); }
void BM_ViewXray(benchmark::State& st) { view_row(st, with(true, false, true)); }
// A drag frame: the glass (2,494 triangles) moving, the rest from the cached static image
// (ViewStyle::moving, static_key), with edges, the file's camera; the glass moves each frame.
void BM_ViewDragFrame(benchmark::State& st) {
  ViewCase& c = toycar();
  ViewStyle style = with(true, false, false);
  style.outline = {2};
  style.moving = {2};
  style.static_key = 1;
  const glm::dvec3 home = c.scene.parts[2].translation;
  std::vector<double> ms;
  c.view->draw(0, c.scene, c.file_camera, kViewVp, style);  // the static image, once
  glFinish();
  int k = 0;
  for (auto _ : st) {
    c.scene.parts[2].translation = home + glm::dvec3(1e-4 * (++k % 20), 0.0, 0.0);
    const auto t0 = Clock::now();
    c.view->draw(0, c.scene, c.file_camera, kViewVp, style);
    glFinish();
    ms.push_back(ms_since(t0));
  }
  c.scene.parts[2].translation = home;
  st.counters["frame_median_ms"] = median(ms);
  st.counters["frame_p95_ms"] = quantile(ms, 0.95);
  st.counters["frame_max_ms"] = quantile(ms, 1.0);
  st.counters["samples"] = c.view->samples();
}
void BM_ViewFileCamera(benchmark::State& st) { view_row(st, with(true, false, false), true); }
void BM_ViewFileCameraSection(benchmark::State& st) { view_row(st, with(true, true, false), true); }

int iterations() { return quick() ? 3 : 40; }

}  // namespace
}  // namespace ofs::bench

int main(int argc, char** argv) {
  using namespace ofs::bench;
  strip_quick_flag(argc, argv);
  const int n = iterations();
  benchmark::RegisterBenchmark("view/toycar/plain", BM_ViewPlain)->Iterations(n)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/edges", BM_ViewEdges)->Iterations(n)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/edges-section", BM_ViewEdgesSection)
      ->Iterations(n)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/xray", BM_ViewXray)->Iterations(n)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/file-camera/drag-glass", BM_ViewDragFrame)
      ->Iterations(n)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/file-camera/edges", BM_ViewFileCamera)
      ->Iterations(n)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("view/toycar/file-camera/edges-section", BM_ViewFileCameraSection)
      ->Iterations(n)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

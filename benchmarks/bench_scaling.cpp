// Scaling of the OFS drag (technique ofs, exact check, 800x600): per-step latency (median, p95,
// breakdown) and drag-start cost (DragSession::begin_ms) against the static scene's size
// (about 1k triangles: 4 generated tori; 13k: builtin:lounge; 100k: the shared ToyCar model;
// 1M: 100 generated tori) with a 12-triangle cube dragged across the floor into the scene;
// and against the moving part's size (a torus of 1k .. 100k triangles dragged on lounge).
// Goals (issue 5): step <= 4 ms at 13k, <= 16 ms at 1M; drag start <= 0.5 s at 1M.
// Machine references (issue 12: machines differ), measured in the same run so that each time
// goal can also be stated as a ratio: reference/sort-1M (std::sort of 1,000,000 seeded uniform
// floats: ref_sort_ms) and reference/memcpy-1M-tris (one memcpy of 1,000,000 triangles' vertex
// data, 3 double-precision vertices each, 72 MB, into a buffer already touched: ref_memcpy_ms),
// each the median of OFS_BENCH_REF_REPS runs (default 7; quick 3); and on every scaling row the
// same two for that scene (ref_sort_ms: as many floats as its triangles have vertices;
// ref_memcpy_ms: its triangles' vertex data).
// Environment: OFS_BENCH_STEPS (events per drag, default 40; quick 4). Quick mode skips the
// 100k and 1M scenes and the 100k mover.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

// ---- machine references ----

int ref_reps() { return std::max(1, env_int("OFS_BENCH_REF_REPS", quick() ? 3 : 7)); }

// Median ms of std::sort over n seeded uniform floats (a fresh copy each run).
double ref_sort_ms(std::size_t n) {
  std::mt19937 rng(2005);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> src(n), work(n);
  for (float& x : src) x = u(rng);
  std::vector<double> ms;
  for (int r = 0; r < ref_reps(); ++r) {
    std::copy(src.begin(), src.end(), work.begin());
    const auto t0 = Clock::now();
    std::sort(work.begin(), work.end());
    ms.push_back(ms_since(t0));
    benchmark::DoNotOptimize(work.data());
  }
  return median(ms);
}

// Median ms of one memcpy of `triangles` triangles' vertex data (3 glm::dvec3 each).
double ref_memcpy_ms(std::size_t triangles) {
  const std::size_t bytes = triangles * 3 * sizeof(glm::dvec3);
  std::vector<unsigned char> src(bytes, 1), dst(bytes, 0);  // both touched before timing
  std::vector<double> ms;
  for (int r = 0; r < ref_reps(); ++r) {
    src[r % std::max<std::size_t>(bytes, 1)] = static_cast<unsigned char>(r);
    const auto t0 = Clock::now();
    std::memcpy(dst.data(), src.data(), bytes);
    benchmark::ClobberMemory();
    ms.push_back(ms_since(t0));
    benchmark::DoNotOptimize(dst.data());
  }
  return median(ms);
}

void reference_sort(benchmark::State& st) {
  double ms = 0;
  for (auto _ : st) ms = ref_sort_ms(1000000);
  st.counters["ref_sort_ms"] = ms;
  st.counters["floats"] = 1000000;
  st.counters["reps"] = ref_reps();
}
void reference_memcpy(benchmark::State& st) {
  double ms = 0;
  for (auto _ : st) ms = ref_memcpy_ms(1000000);
  st.counters["ref_memcpy_ms"] = ms;
  st.counters["bytes"] = double(1000000) * 3 * sizeof(glm::dvec3);
  st.counters["reps"] = ref_reps();
}

// k x k tori (2 * ms * ns triangles each) lying on y = 0, 1 m apart.
Scene tori_scene(int k, int ms, int ns) {
  Scene s;
  s.source = "generated:tori";
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      Part p;
      p.name = "torus-" + std::to_string(i) + "-" + std::to_string(j);
      p.mesh = translated(make_torus(0.3, 0.1, ms, ns), {i * 1.0, 0.1, j * 1.0});
      p.info = compute_mesh_info(p.mesh);
      s.parts.push_back(std::move(p));
    }
  s.finalize();
  return s;
}

// Adds a floor under the scene and a cube ("mover", edge 8% of the scene's size) resting on it
// beside the scene's -x side (dropped onto what is there if it would start out crossing a
// surface); returns the camera (auto view of the scene and the cube).
Camera add_cube_mover(Scene& s) {
  const Bounds b = s.bounds();
  const double size = 2.0 * b.radius(), e = snap_to_grid(0.08 * size);
  add_floor_under(s);
  Part m;
  m.name = "mover";
  m.mesh = make_box({0, 0, 0}, {e, e, e});
  m.transform[3] = glm::dvec4(b.min.x - 2.0 * e, b.min.y, b.center().z - 0.5 * e, 1.0);
  m.info = compute_mesh_info(m.mesh);
  s.parts.push_back(m);
  s.finalize();
  // A model may reach below its bounds' floor line with open surfaces (ToyCar's): if the cube
  // starts out crossing something, drop it from above onto whatever is there instead.
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i + 1 < s.parts.size(); ++i) others.push_back(i);
  const ExactStatic statics(s, others);
  const ExactMover cube(s.parts.back());
  if (classify(cube, glm::dvec3(0.0), statics) == Relation::Penetrating)
    if (auto landed = pop_toward(cube, glm::dvec3(0.0), {0.0, 1.0, 0.0}, statics))
      s.parts.back().transform[3] += glm::dvec4(landed->translation, 0.0);
  Bounds view = b;
  view.add(s.part_bounds(s.parts.size() - 1));
  return auto_camera(view.center(), view.radius(), kVp);
}

struct Case {
  Scene scene;
  Camera cam;
  std::size_t part = 0;
  std::vector<glm::dvec2> path;
};

// Path: press at the top centre of the part, then straight toward `goal` (world point).
void make_path(Case& c, const glm::dvec3& goal, double press_dx = 0.0) {
  const Bounds pb = c.scene.part_bounds(c.part);
  const glm::dvec3 top{pb.center().x + press_dx, pb.max.y, pb.center().z};
  const glm::dvec2 press = pixel_of(c.cam, kVp, top - glm::dvec3(0, 1e-9, 0));
  const glm::dvec2 end = pixel_of(c.cam, kVp, goal);
  c.path = {press, end};
}

void run_case(benchmark::State& st, Case& c) {
  GlContext::shared_headless();
  Renderer renderer(c.scene);
  prepare_exact_memory(c.scene);  // as the viewer's load does (src/viewer/scene_loader.cpp)
  const int steps = env_int("OFS_BENCH_STEPS", quick() ? 4 : 40);
  DragResult r;
  for (auto _ : st)
    r = run_drag(c.scene, renderer, c.part, c.cam, kVp, c.path, "ofs", CollisionCheck::Exact, steps - 1);
  if (r.refused) {
    st.SkipWithError(r.error.c_str());
    return;
  }
  std::size_t statics = 0, mover = c.scene.parts[c.part].triangle_count();
  for (std::size_t i = 0; i < c.scene.parts.size(); ++i)
    if (i != c.part) statics += c.scene.parts[i].triangle_count();
  st.counters["static_triangles"] = double(statics);
  st.counters["mover_triangles"] = double(mover);
  st.counters["static_parts"] = double(c.scene.parts.size() - 1);
  st.counters["viewport_width"] = kVp.width;
  st.counters["viewport_height"] = kVp.height;
  // This machine's speed on this scene's data, measured beside the drag (see the header).
  st.counters["ref_sort_ms"] = ref_sort_ms(3 * (statics + mover));
  st.counters["ref_memcpy_ms"] = ref_memcpy_ms(statics + mover);
  st.counters["begin_ms"] = r.begin_ms;
  step_counters(st, r.steps);
  int pen = 0;
  for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating;
  st.counters["penetrating_steps"] = pen;
  std::fprintf(stderr, "  scaling: %zu static, %zu moving triangles, begin %.0f ms, %zu steps\n", statics, mover,
               r.begin_ms, r.steps.size());
}

void static_size(benchmark::State& st, const std::string& which) {
  Case c;
  if (which == "1k")
    c.scene = tori_scene(2, 25, 5);
  else if (which == "13k")
    c.scene = make_builtin_scene("lounge");
  else if (which == "100k")
    c.scene = load_scene(shared_dir() + "/data/gltf/ToyCar/glTF/ToyCar.gltf");
  else
    c.scene = tori_scene(10, 100, 50);
  if (which == "13k") {
    // The lounge has its own floor: the cube stands on it beside the sofa.
    Part m;
    m.name = "mover";
    m.mesh = make_box({0, 0, 0}, {0.2, 0.2, 0.2});
    m.transform[3] = glm::dvec4(0.6, 0.0, 0.4, 1.0);
    m.info = compute_mesh_info(m.mesh);
    c.scene.parts.push_back(m);
    c.scene.finalize();
    c.cam = c.scene.cameras.empty() ? auto_camera(c.scene.bounds().center(), c.scene.bounds().radius(), kVp)
                                    : c.scene.cameras[0];
  } else {
    c.cam = add_cube_mover(c.scene);
  }
  c.part = c.scene.part_index("mover");
  Bounds statics;
  for (std::size_t i = 0; i < c.scene.parts.size(); ++i)
    if (i != c.part && c.scene.parts[i].name != "bench-floor" && c.scene.parts[i].name != "floor")
      statics.add(c.scene.part_bounds(i));
  make_path(c, {statics.center().x, c.scene.part_bounds(c.part).max.y, statics.center().z});
  run_case(st, c);
}

void mover_size(benchmark::State& st, int ms, int ns) {
  Case c;
  c.scene = make_builtin_scene("lounge");
  c.cam = c.scene.cameras.at(0);
  Part m;
  m.name = "mover";
  m.mesh = translated(make_torus(0.12, 0.04, ms, ns), {0, 0.04, 0});
  m.transform[3] = glm::dvec4(0.7, 0.0, 0.5, 1.0);
  m.info = compute_mesh_info(m.mesh);
  c.scene.parts.push_back(m);
  c.scene.finalize();
  c.part = c.scene.part_index("mover");
  make_path(c, {0.0, 0.08, 0.5}, 0.12);  // pressed on the ring's top, not its hole
  run_case(st, c);
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  benchmark::RegisterBenchmark("reference/sort-1M", reference_sort)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("reference/memcpy-1M-tris", reference_memcpy)
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  std::vector<std::string> sizes{"1k", "13k"};
  if (!quick()) sizes.insert(sizes.end(), {"100k", "1M"});
  for (const std::string& s : sizes)
    benchmark::RegisterBenchmark(("scaling/static/" + s).c_str(), [s](benchmark::State& st) { static_size(st, s); })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  std::vector<std::pair<int, int>> movers{{25, 20}, {100, 50}};  // 1k, 10k triangles
  if (!quick()) movers.push_back({500, 100});                    // 100k
  for (auto [ms, ns] : movers) {
    const std::string name = "scaling/mover/" + std::to_string(2 * ms * ns);
    benchmark::RegisterBenchmark(name.c_str(), [ms = ms, ns = ns](benchmark::State& st) { mover_size(st, ms, ns); })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

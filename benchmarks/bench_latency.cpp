// The issue-4 latency benchmark: per-step latency (median, p95) of the `ofs` technique on
// builtin:lounge at 800x600 with its default camera, and its breakdown from DragStep::timings
// (back-face render + readback, surface choice, exact move/snap, check), plus the drag-start
// cost (DragSession::begin_ms). Goal: step <= 4 ms (the paper: 31 ms a frame on a GeForce2).
// Two drags: the ottoman across the floor into the sofa (it pops onto it), and the seat cushion
// slid along the frame. Each also with the framebuffer check (512^2), where the session offers
// it (otherwise that entry reports the session's refusal as an error).
// Environment: OFS_BENCH_STEPS (events per drag, default 120; quick 8).
#include <benchmark/benchmark.h>

#include <functional>
#include <optional>
#include <string>

#include "bench_common.h"
#include "geometry/builtin/curved.h"
#include "geometry/builtin/turned.h"
#include "geometry/io/scene_io.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

// The scene in `path`, or nothing with the row skipped (the report counts its goals missed).
std::optional<Scene> load_or_skip(benchmark::State& st, const std::string& path) {
  try {
    return load_scene(path);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
    return std::nullopt;
  }
}

void latency(benchmark::State& st, const std::string& part, glm::dvec3 press_world, glm::dvec3 goal_world,
             CollisionCheck check, const std::string& source = "builtin:lounge") {
  GlContext::shared_headless();
  const std::optional<Scene> loaded = load_or_skip(st, source);
  if (!loaded) return;
  const Scene& scene = *loaded;
  Renderer renderer(scene);
  prepare_exact_memory(scene);  // as the viewer's load does (src/viewer/scene_loader.cpp)
  const Camera cam = scene.cameras.empty() ? auto_camera(scene.bounds().center(), scene.bounds().radius(), kVp)
                                           : scene.cameras.front();
  const int steps = env_int("OFS_BENCH_STEPS", quick() ? 8 : 120);
  const std::vector<glm::dvec2> path{pixel_of(cam, kVp, press_world), pixel_of(cam, kVp, goal_world)};
  DragResult r;
  for (auto _ : st) r = run_drag(scene, renderer, scene.part_index(part), cam, kVp, path, "ofs", check, steps - 1);
  if (r.refused) {
    st.SkipWithError(r.error.c_str());
    return;
  }
  st.counters["begin_ms"] = r.begin_ms;
  step_counters(st, r.steps);
  int pen = 0;
  for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating;
  st.counters["penetrating_steps"] = pen;
  st.counters["catch_up_steps"] = r.catch_up_steps;  // after a cut last step (DragResult::catch_up_steps)
  st.counters["catch_up_max_ms"] = r.catch_up_max_ms;
}

// Drags `part` of a generated scene along `path` (world points, the first pressed), `steps`
// events in all, with the exact check; the latency counters of every drag's steps together
// (several drags: one after the other, each from the scene as generated).
struct DragPlan {
  std::string part;
  std::vector<glm::dvec3> path;  // world points: the press, then the cursor's way
  std::optional<Camera> camera;  // else the scene's default camera
};
void latency_generated(benchmark::State& st, const std::function<Scene()>& make, const std::vector<DragPlan>& plans,
                       bool clearance = false) {
  GlContext::shared_headless();
  const Scene scene = make();
  Renderer renderer(scene);
  prepare_exact_memory(scene);  // as the viewer's load does (src/viewer/scene_loader.cpp)
  const int steps = env_int("OFS_BENCH_STEPS", quick() ? 8 : 120);
  const int per_drag = std::max(1, steps / static_cast<int>(plans.size()));
  std::vector<DragStep> all;
  std::vector<std::size_t> starts;  // where each further drag's steps begin in `all`
  double begin = 0.0, catch_up_max = 0.0;
  int pen = 0, catch_up = 0;
  for (auto _ : st)
    for (const DragPlan& plan : plans) {
      const Camera cam = plan.camera ? *plan.camera : scene.cameras.front();
      std::vector<glm::dvec2> px;
      for (const glm::dvec3& w : plan.path) px.push_back(pixel_of(cam, kVp, w));
      const int between = std::max(0, per_drag / std::max<int>(1, static_cast<int>(px.size()) - 1) - 1);
      DragResult r = run_drag(scene, renderer, scene.part_index(plan.part), cam, kVp, px, "ofs", CollisionCheck::Exact,
                              between, clearance);
      if (r.refused) {
        st.SkipWithError(r.error.c_str());
        return;
      }
      begin = std::max(begin, r.begin_ms);
      catch_up += r.catch_up_steps;
      catch_up_max = std::max(catch_up_max, r.catch_up_max_ms);
      if (!all.empty()) starts.push_back(all.size());
      for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating;
      all.insert(all.end(), r.steps.begin(), r.steps.end());
    }
  std::size_t tris = 0;
  for (const Part& p : scene.parts) tris += p.triangle_count();
  st.counters["begin_ms"] = begin;  // the slowest drag start
  st.counters["triangles"] = double(tris);
  step_counters(st, all, "", starts);
  st.counters["penetrating_steps"] = pen;
  st.counters["catch_up_steps"] = catch_up;  // after a cut last step (DragResult::catch_up_steps)
  st.counters["catch_up_max_ms"] = catch_up_max;
}

// The mover's top (where a user presses it) in the scene as generated.
glm::dvec3 top_of(const Scene& s, const std::string& part) {
  const Bounds b = s.part_bounds(s.part_index(part));
  return {0.5 * (b.min.x + b.max.x), b.max.y, 0.5 * (b.min.z + b.max.z)};
}

// Terrain rows: the mover pressed on its top and slid 1.2 m along +x over the bumps.
// clearance: with the live clearance readout on (issue 15).
void register_terrain(const char* name, int grid, const char* mover, int mover_tris, bool clearance = false) {
  benchmark::RegisterBenchmark(
      name,
      [=](benchmark::State& st) {
        auto make = [=] { return make_terrain_scene(grid, mover, mover_tris); };
        const Scene probe = make();
        const glm::dvec3 press = top_of(probe, "mover");
        latency_generated(st, make, {{"mover", {press, press + glm::dvec3(1.2, 0.0, 0.0)}, std::nullopt}}, clearance);
      })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  for (CollisionCheck c : {CollisionCheck::Exact, CollisionCheck::Framebuffer}) {
    const std::string cs = to_string(c);
    benchmark::RegisterBenchmark(("latency/lounge/ottoman/" + cs).c_str(),
                                 [c](benchmark::State& st) {
                                   latency(st, "ottoman", {0.0, 0.4, 1.2}, {0.0, 0.4, 0.2}, c);
                                 })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("latency/lounge/seat-cushion/" + cs).c_str(),
                                 [c](benchmark::State& st) {
                                   latency(st, "seat-cushion", {0.0, 0.43, 0.3}, {0.15, 0.43, -0.1}, c);
                                 })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  // Float-authored turned data (issue 11): builtin:turned-assembly (13k triangles), pin 2 from
  // beside its block over block 3's hole; and a STEP import (linkrods.step from occt-misc), a
  // part dragged across the others.
  {
    TurnedFitInfo info;
    make_turned_assembly(7, {0.3, 0.2, 0.9}, 20.0, &info);
    const glm::dmat3 R = info.rotation;
    const glm::dvec3 press = R * glm::dvec3(0.1 + 0.025, 0.056, 0.0);  // pin 2's head top
    const glm::dvec3 goal = R * glm::dvec3(0.2, 0.056, 0.0);           // over block 3's hole
    for (CollisionCheck c : {CollisionCheck::Exact, CollisionCheck::Framebuffer})
      benchmark::RegisterBenchmark(
          ("latency/turned-assembly/pin-2/" + std::string(to_string(c))).c_str(),
          [=](benchmark::State& st) { latency(st, "pin-2", press, goal, c, "builtin:turned-assembly"); })
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
  }
  // Curved and large scenes (issue 12): generated, float32 (geometry/builtin/curved.h).
  register_terrain("latency/terrain-13k/ball/exact", 64, "ball", 4500);                  // 8,960 + 4,480 triangles
  register_terrain("latency/terrain-13k/torus/exact", 64, "torus", 4500);                // 8,960 + 4,608
  register_terrain("latency/terrain-13k/ball-clearance/exact", 64, "ball", 4500, true);  // the readout on
  register_terrain("latency/terrain-100k/ball/exact", 221, "ball", 4500);                // 100,334 + 4,480
  register_terrain("latency/terrain-100k/torus/exact", 221, "torus", 4500);
  register_terrain("latency/terrain-1m/ball/exact", 705, "ball", 4500);  // one static part of 1,002,510
  register_terrain("latency/mover-10k/terrain/exact", 64, "ball", 10000);
  register_terrain("latency/mover-100k/terrain/exact", 64, "ball", 100000);
  benchmark::RegisterBenchmark("latency/channel/rounded/exact",
                               [](benchmark::State& st) {
                                 // The ball pressed on its top and led along the channel's centre line (0 to 90 deg).
                                 std::vector<glm::dvec3> path;
                                 for (double a = 0.0; a <= 90.0; a += 7.5)
                                   path.push_back(channel_point(a) + glm::dvec3(0.0, 0.06, 0.0));
                                 latency_generated(st, make_channel_scene, {{"ball", path, std::nullopt}});
                               })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("latency/turned-assembly-100k/pins/exact",
                               [](benchmark::State& st) {
                                 // 54 fits (~100k triangles): pins 2, 27 and 53, each from beside its block over the
                                 // next block's hole, seen from close by (the view a user zooms to).
                                 TurnedFitInfo info;
                                 make_turned_assembly(54, {0.3, 0.2, 0.9}, 20.0, &info);
                                 const glm::dmat3 R = info.rotation;
                                 std::vector<DragPlan> plans;
                                 for (int k : {2, 27, 53}) {
                                   const double x0 = 0.1 * (k - 1);
                                   const glm::dvec3 press = R * glm::dvec3(x0 + 0.025, 0.056, 0.0),
                                                    goal = R * glm::dvec3(x0 + 0.1, 0.056, 0.0);
                                   plans.push_back({"pin-" + std::to_string(k),
                                                    {press, goal},
                                                    auto_camera(R * glm::dvec3(x0 + 0.05, 0.03, 0.0), 0.12, kVp)});
                                 }
                                 latency_generated(
                                     st, [] { return make_turned_assembly(54); }, plans);
                               })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(
      "latency/step-linkrods/part/exact",
      [](benchmark::State& st) {
        const std::string path = "/usr/share/opencascade/data/step/linkrods.step";
        const std::optional<Scene> s = load_or_skip(st, path);
        if (!s) return;
        // The smallest part, pressed where the view sees it, dragged across the scene's centre.
        std::size_t part = 0;
        for (std::size_t i = 1; i < s->parts.size(); ++i)
          if (s->parts[i].triangle_count() < s->parts[part].triangle_count()) part = i;
        const Camera cam =
            s->cameras.empty() ? auto_camera(s->bounds().center(), s->bounds().radius(), kVp) : s->cameras.front();
        const std::optional<glm::dvec3> press =
            seen_point(*s, part, cam, kVp, std::max<std::size_t>(1, s->parts[part].triangle_count() / 64));
        if (!press) {
          st.SkipWithError("no pixel of the part is visible");
          return;
        }
        // To the other side of the scene's centre (a single part: over its own former place).
        const glm::dvec3 goal = 2.0 * s->bounds().center() - *press;
        latency(st, s->parts[part].name, *press, goal, CollisionCheck::Exact, path);
      })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  // A real model made by others (issue 12: real data, not the project's own): the shared
  // ToyCar's glass (2.5k triangles), stored interfering with the body (89k) at its frame,
  // pressed where the file camera sees it and dragged out over the bonnet.
  benchmark::RegisterBenchmark(
      "latency/toycar/glass/exact",
      [](benchmark::State& st) {
        const std::string path = shared_dir() + "/data/gltf/ToyCar/glTF/ToyCar.gltf";
        const std::optional<Scene> s = load_or_skip(st, path);
        if (!s) return;
        const std::optional<glm::dvec3> press = seen_point(*s, s->part_index("Glass"), s->cameras.front(), kVp, 7);
        if (!press) {
          st.SkipWithError("no pixel of the glass is visible");
          return;
        }
        latency(st, "Glass", *press, *press + glm::dvec3(0.0, 0.0, 0.015), CollisionCheck::Exact, path);
      })
      ->Iterations(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// The issue-4 latency benchmark: per-step latency (median, p95) of the `ofs` technique on
// builtin:lounge at 800x600 with its default camera, and its breakdown from DragStep::timings
// (back-face render + readback, surface choice, exact move/snap, check), plus the drag-start
// cost (DragSession::begin_ms). Goal: step <= 4 ms (the paper: 31 ms a frame on a GeForce2).
// Two drags: the ottoman across the floor into the sofa (it pops onto it), and the seat cushion
// slid along the frame. Each also with the framebuffer check (512^2), where the session offers
// it (otherwise that entry reports the session's refusal as an error).
// Environment: OFS_BENCH_STEPS (events per drag, default 120; quick 8).
#include <benchmark/benchmark.h>

#include <string>

#include "bench_common.h"
#include "geometry/builtin_turned.h"
#include "geometry/raycast.h"
#include "geometry/scene_io.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

void latency(benchmark::State& st, const std::string& part, glm::dvec3 press_world, glm::dvec3 goal_world,
             CollisionCheck check, const std::string& source = "builtin:lounge") {
  GlContext::shared_headless();
  Scene scene;
  try {
    scene = load_scene(source);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());  // the report counts the row's goal as missed
    return;
  }
  Renderer renderer(scene);
  const Camera cam = scene.cameras.empty() ? auto_camera(scene.bounds().center(), scene.bounds().radius(), kVp)
                                           : scene.cameras.front();
  const int steps = env_int("OFS_BENCH_STEPS", quick() ? 8 : 120);
  const std::vector<glm::dvec2> path{pixel_of(cam, kVp, press_world), pixel_of(cam, kVp, goal_world)};
  DragResult r;
  for (auto _ : st)
    r = run_drag(scene, renderer, scene.part_index(part), cam, kVp, path, "ofs", check, steps - 1);
  if (r.refused) {
    st.SkipWithError(r.error.c_str());
    return;
  }
  st.counters["begin_ms"] = r.begin_ms;
  step_counters(st, r.steps);
  int pen = 0;
  for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating;
  st.counters["penetrating_steps"] = pen;
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  for (CollisionCheck c : {CollisionCheck::Exact, CollisionCheck::Framebuffer}) {
    const std::string cs = to_string(c);
    benchmark::RegisterBenchmark(("latency/lounge/ottoman/" + cs).c_str(), [c](benchmark::State& st) {
      latency(st, "ottoman", {0.0, 0.4, 1.2}, {0.0, 0.4, 0.2}, c);
    })->Iterations(1)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("latency/lounge/seat-cushion/" + cs).c_str(), [c](benchmark::State& st) {
      latency(st, "seat-cushion", {0.0, 0.43, 0.3}, {0.15, 0.43, -0.1}, c);
    })->Iterations(1)->Unit(benchmark::kMillisecond);
  }
  // Float-authored turned data (issue 11): builtin:turned-assembly (13k triangles), pin 2 from
  // beside its block over block 3's hole; and a STEP import (linkrods.step from occt-misc), a
  // part dragged across the others.
  {
    TurnedFitInfo info;
    make_turned_assembly(7, {0.3, 0.2, 0.9}, 20.0, &info);
    const glm::dmat3 R = info.rotation;
    const glm::dvec3 press = R * glm::dvec3(0.1 + 0.025, 0.056, 0.0);  // pin 2's head top
    const glm::dvec3 goal = R * glm::dvec3(0.2, 0.056, 0.0);          // over block 3's hole
    for (CollisionCheck c : {CollisionCheck::Exact, CollisionCheck::Framebuffer})
      benchmark::RegisterBenchmark(("latency/turned-assembly/pin-2/" + std::string(to_string(c))).c_str(),
                                   [=](benchmark::State& st) {
                                     latency(st, "pin-2", press, goal, c, "builtin:turned-assembly");
                                   })->Iterations(1)->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("latency/step-linkrods/part/exact", [](benchmark::State& st) {
    const std::string path = "/usr/share/opencascade/data/step/linkrods.step";
    Scene s;
    try {
      s = load_scene(path);
    } catch (const std::exception& e) {
      st.SkipWithError(e.what());
      return;
    }
    // The smallest part, pressed where the view's ray through a triangle's centroid hits it,
    // dragged across the scene's centre.
    std::size_t part = 0;
    for (std::size_t i = 1; i < s.parts.size(); ++i)
      if (s.parts[i].triangle_count() < s.parts[part].triangle_count()) part = i;
    const Camera cam = s.cameras.empty() ? auto_camera(s.bounds().center(), s.bounds().radius(), kVp) : s.cameras.front();
    const Part& p = s.parts[part];
    std::optional<glm::dvec3> press;
    for (std::size_t k = 0; k < p.triangle_count() && !press; k += std::max<std::size_t>(1, p.triangle_count() / 64)) {
      const glm::uvec3 t = p.mesh.triangles[k];
      const glm::dvec3 c = (p.world_vertex(t.x) + p.world_vertex(t.y) + p.world_vertex(t.z)) / 3.0;
      const glm::dvec2 px = pixel_of(cam, kVp, c);
      if (auto hit = raycast_part(s, part, cam.ray(kVp, px + glm::dvec2(0.5)))) press = hit->point;
    }
    if (!press) {
      st.SkipWithError("no pixel of the part is visible");
      return;
    }
    // To the other side of the scene's centre (a single part: over its own former place).
    const glm::dvec3 goal = 2.0 * s.bounds().center() - *press;
    latency(st, p.name, *press, goal, CollisionCheck::Exact, path);
  })->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

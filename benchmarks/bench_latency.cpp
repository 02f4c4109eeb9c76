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

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

void latency(benchmark::State& st, const std::string& part, glm::dvec3 press_world, glm::dvec3 goal_world,
             CollisionCheck check) {
  GlContext::shared_headless();
  const Scene scene = make_builtin_scene("lounge");
  Renderer renderer(scene);
  const Camera cam = scene.cameras.at(0);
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
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Task level: the paper's scenarios (Figures 1, 2, 3, 5), the tight-fit bolt from three views
// and the chair-assembly task (Figure 8: the post onto the base's column, then the seat onto
// the post) replayed through DragSession with every technique x collision check, at 800x600.
// For each: completed (1 if the part reached the scenario's target pose, 0 if not), the
// number of steps whose exact classification was Penetrating, and the time per step.
// Only `ofs` consults the collision check; the other techniques give the same poses with either
// check (they are run anyway, so that the table is complete). fb_decided_steps: the steps whose
// collision question the framebuffer check's image answered, "collision" or "free" alike
// (framebuffer_check_tally().by_image over the drag; an ofs step asks the check at most once,
// and a row with more check calls than steps is reported as an error). Not counted: steps that never ask the check
// (exact rows, the other techniques, ofs steps that a channel or fit move ends before the check) and answers of the
// check's CPU box pre-check. A session that refuses the check
// is reported as an error. Environment: OFS_BENCH_BETWEEN (interpolated events between path
// points, default 30; quick 1; quick mode also runs only
// four scenarios with ofs and visible).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <string>

#include "bench_common.h"
#include "src/core/collision_check.h"
#include "src/core/scenarios.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

void run(benchmark::State& st, const Scenario& sc, const std::string& technique, CollisionCheck check) {
  GlContext::shared_headless();
  const Scene scene = sc.scene();
  Renderer renderer(scene);
  const Camera cam = sc.camera(scene);
  const std::vector<glm::dvec2> path = scenario_pixels(sc, scene, cam, kVp);
  const std::size_t part = scene.part_index(sc.part);
  const int between = env_int("OFS_BENCH_BETWEEN", quick() ? 1 : 30);
  DragResult r;
  FramebufferCheckTally fb;  // framebuffer check calls during the (last) drag
  for (auto _ : st) {
    const FramebufferCheckTally before = framebuffer_check_tally();
    r = run_drag(scene, renderer, part, cam, kVp, path, technique, check, between);
    const FramebufferCheckTally after = framebuffer_check_tally();
    fb = {after.queries - before.queries, after.by_image - before.by_image};
  }
  if (r.refused) {
    st.SkipWithError(r.error.c_str());
    return;
  }
  // fb_decided_steps counts image answers; they are steps only while a step asks at most once.
  if (fb.queries > r.steps.size()) {
    st.SkipWithError("the framebuffer check was asked more than once per step: fb_decided_steps would count queries");
    return;
  }
  int pen = 0;
  double sum = 0;
  for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating, sum += s.timings.total_ms;
  const Relation last = r.steps.empty() ? Relation::Separate : r.steps.back().relation;
  st.counters["completed"] = sc.done(scene, part, r.final_translation, last) ? 1 : 0;
  st.counters["penetrating_steps"] = pen;
  st.counters["mean_step_ms"] = r.steps.empty() ? 0 : sum / double(r.steps.size());
  st.counters["fb_decided_steps"] = double(fb.by_image);
  step_counters(st, r.steps);
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  const std::vector<Scenario>& all = paper_scenarios();
  // Quick mode: four scenarios, two techniques (enough to keep the program working in CI).
  const std::vector<std::string> quick_scenarios{"fig2-blocks-slide", "fig5-step", "bolt-35deg",
                                                 "assembly-post-onto-base"};
  std::vector<const char*> techniques{"ofs", "visible", "mouse-ray", "view-plane", "axis:XZ"};
  if (quick()) techniques = {"ofs", "visible"};
  for (const Scenario& sc : all)
    for (const char* tq : techniques)
      for (CollisionCheck c : {CollisionCheck::Exact, CollisionCheck::Framebuffer}) {
        if (quick() && std::find(quick_scenarios.begin(), quick_scenarios.end(), sc.name) == quick_scenarios.end())
          continue;
        const std::string name = "task/" + sc.name + "/" + tq + "/" + to_string(c);
        benchmark::RegisterBenchmark(name.c_str(), [&sc, tq, c](benchmark::State& st) { run(st, sc, tq, c); })
            ->Iterations(1)
            ->Unit(benchmark::kMillisecond);
      }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Speed of the collision checks on the same seeded poses as bench_accuracy (the first
// OFS_BENCH_SPEED_POSES of that set, default 1000; quick 12): every pose is timed with the exact
// classification, the framebuffer test at 256^2 .. 2048^2 and FCL collide() (behind the exact
// check's whole-scene box pre-check, as the exact check is: bench_common.h FclScene), one after
// the other, so that the ratios are computed pose by pose in one run (median of the per-pose
// ratios, not a ratio of medians). Reports median, p95, p99 and max per method, overall and per
// category; the ratios' median and p95 (ratio/exact/fcl: ours / FCL, the "ours <= FCL" goal).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_common.h"
#include "render/framebuffer_collision.h"
#include "render/renderer.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const int kResolutions[] = {256, 512, 1024, 2048};

struct Results {
  std::vector<std::string> methods;                                      // exact, fb256 .. fb2048, fcl
  std::map<std::string, std::map<std::string, std::vector<double>>> ms;  // method -> category -> per-pose ms
  std::map<std::string, std::vector<double>> ratios;                     // "a/b" -> per-pose ratio
  int poses = 0;
  int fcl_precheck_exits = 0;  // FCL queries answered by the box pre-check
};

const Results& results() {
  static const Results r = [] {
    Results out;
    const int n = env_int("OFS_BENCH_SPEED_POSES", quick() ? 12 : 1000);
    const unsigned seed = unsigned(env_int("OFS_BENCH_SEED", 2005));
    std::fprintf(stderr, "bench_framebuffer: generating %d poses (seed %u)\n", n, seed);
    PoseSet ps = make_poses(n, seed);
    out.poses = int(ps.poses.size());
    GlContext::shared_headless();
    std::vector<std::unique_ptr<Renderer>> renderers;
    std::vector<std::vector<std::unique_ptr<FramebufferCollision>>> fbs;
    out.methods.push_back("exact");
    for (int res : kResolutions) out.methods.push_back("fb" + std::to_string(res));
    for (const Scene& s : ps.scenes) {
      renderers.push_back(std::make_unique<Renderer>(s));
      fbs.emplace_back();
      for (int res : kResolutions) {
        fbs.back().push_back(std::make_unique<FramebufferCollision>(*renderers.back(), s, res));
        fbs.back().back()->penetrating(0, glm::dvec3(0.0), {1});  // warm-up: FBO and program
      }
    }
#if OFS_HAVE_FCL
    std::vector<std::unique_ptr<FclScene>> fcl;
    for (const Scene& s : ps.scenes) fcl.push_back(std::make_unique<FclScene>(s));
    std::vector<FclScene::Query> fclq;
    for (const Subject& s : ps.subjects) fclq.push_back(fcl[s.scene]->query(s.part, s.statics));
    out.methods.push_back("fcl");
#endif
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < ps.poses.size(); ++i) {
      const Pose& p = ps.poses[i];
      const Subject& s = ps.subjects[p.subject];
      std::map<std::string, double> t;
      auto tq = Clock::now();
      for (std::size_t k = 0; k < std::size(kResolutions); ++k) {
        FramebufferCollision& fb = *fbs[s.scene][k];
        fb.set_view_direction(p.view);
        tq = Clock::now();
        benchmark::DoNotOptimize(fb.penetrating(s.part, p.t, s.statics));
        t[out.methods[1 + k]] = ms_since(tq);
      }
      // The exact check and FCL back to back, in alternating order (each comes first on every
      // other pose, after the framebuffer's GL work), so that neither always finds the caches
      // the other warmed. The exact classification is asked without classify()'s memo of
      // recent answers (inside an ExactSideQueries scope, which computes every time): the
      // pose set was classified when it was made, and FCL keeps no such memo.
      auto time_exact = [&] {
        const ExactSideQueries no_memo;
        tq = Clock::now();
        benchmark::DoNotOptimize(classify(*s.exact_mover, p.t, *s.exact_static));
        t["exact"] = ms_since(tq);
      };
#if OFS_HAVE_FCL
      auto time_fcl = [&] {
        tq = Clock::now();
        benchmark::DoNotOptimize(fcl[s.scene]->collide(fclq[p.subject], p.t));
        t["fcl"] = ms_since(tq);
      };
      if (i % 2 == 0)
        time_exact(), time_fcl();
      else
        time_fcl(), time_exact();
#else
      time_exact();
#endif
      for (const auto& [m, v] : t) {
        out.ms[m]["all"].push_back(v);
        out.ms[m][p.category].push_back(v);
      }
      const double floor_ms = 1e-6;  // clock resolution guard
      for (const auto& [m, v] : t)
        if (m != "exact") out.ratios[m + "/exact"].push_back(std::max(v, floor_ms) / std::max(t["exact"], floor_ms));
      if (t.count("fcl"))
        out.ratios["exact/fcl"].push_back(std::max(t["exact"], floor_ms) / std::max(t["fcl"], floor_ms));
      if ((i + 1) % 250 == 0)
        std::fprintf(stderr, "  timed %zu / %zu poses (%.0f s)\n", i + 1, ps.poses.size(), ms_since(t0) / 1000);
    }
#if OFS_HAVE_FCL
    for (const auto& f : fcl) out.fcl_precheck_exits += int(f->precheck_exits);
#endif
    return out;
  }();
  return r;
}

void report_speed(benchmark::State& st, const std::string& method, const std::string& cat) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  std::vector<double> v;
  if (r.ms.count(method) && r.ms.at(method).count(cat)) v = r.ms.at(method).at(cat);
  st.counters["poses"] = double(v.size());
  st.counters["median_ms"] = v.empty() ? 0.0 : median(v);
  st.counters["p95_ms"] = v.empty() ? 0.0 : quantile(v, 0.95);
  st.counters["p99_ms"] = v.empty() ? 0.0 : quantile(v, 0.99);
  st.counters["max_ms"] = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  if (method == "fcl" && cat == "all") st.counters["precheck_exits"] = r.fcl_precheck_exits;
}

void report_ratio(benchmark::State& st, const std::string& key) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  const std::vector<double> v = r.ratios.count(key) ? r.ratios.at(key) : std::vector<double>{};
  st.counters["poses"] = double(v.size());
  st.counters["median_ratio"] = v.empty() ? 0.0 : median(v);
  st.counters["p95_ratio"] = v.empty() ? 0.0 : quantile(v, 0.95);
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  std::vector<std::string> methods{"exact"};
  for (int res : kResolutions) methods.push_back("fb" + std::to_string(res));
#if OFS_HAVE_FCL
  methods.push_back("fcl");
#endif
  for (const std::string& m : methods)
    for (const char* c : {"all", "resting", "approach", "bolt-tight", "bolt-loose", "gltf"})
      benchmark::RegisterBenchmark(("speed/" + m + "/" + c).c_str(), [m, c](benchmark::State& st) {
        report_speed(st, m, c);
      })->Iterations(1);
  for (const std::string& m : methods)
    if (m != "exact")
      benchmark::RegisterBenchmark(("ratio/" + m + "/exact").c_str(), [m](benchmark::State& st) {
        report_ratio(st, m + "/exact");
      })->Iterations(1);
#if OFS_HAVE_FCL
  benchmark::RegisterBenchmark("ratio/exact/fcl", [](benchmark::State& st) {
    report_ratio(st, "exact/fcl");
  })->Iterations(1);
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

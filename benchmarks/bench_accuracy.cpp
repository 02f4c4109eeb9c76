// Accuracy of the collision checks against the exact classification, on the seeded pose set
// near contact (benchmarks/bench_common.h): false-positive / false-negative counts and rates
// of the framebuffer test at 256^2 .. 2048^2 and of FCL collide() (behind the exact check's
// whole-scene box pre-check, bench_common.h FclScene), overall and per category;
// and the exact classification itself checked against the brute-force Epeck reference
// (tests/reference/reference.h) on a subsample.
// Positives = poses the exact check calls Penetrating; a false positive is a Separate or Contact
// pose reported as a collision. Environment: OFS_BENCH_POSES (default 5000; quick 24),
// OFS_BENCH_SEED (default 2005), OFS_BENCH_REF (reference subsample size, default 120; quick 3).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench_common.h"
#include "render/framebuffer_collision.h"
#include "render/renderer.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const int kResolutions[] = {256, 512, 1024, 2048};

struct Tally {
  int positives = 0, negatives = 0, fp = 0, fn = 0;
  int contact_poses = 0, contact_fp = 0;  // exact Contact poses and how many were called collisions
};

struct Results {
  std::vector<std::string> methods;                       // fb256 ... fb2048, fcl
  std::map<std::string, std::map<std::string, Tally>> t;  // method -> category ("all" too) -> tally
  std::map<std::string, int> category_poses;
  std::map<std::string, std::map<std::string, int>> exact_counts;  // category -> relation -> count
  int ref_checked = 0, ref_agree = 0, ref_disagree = 0;
  double ref_ms = 0;
  int poses = 0;
  std::map<std::string, double> total_ms;  // method -> time over all poses
  // FCL behind the exact check's box pre-check: poses it answered, and those on which FCL's own
  // answer (asked untimed, without the pre-check) differs (must be 0: the pre-check is sound).
  int fcl_precheck_exits = 0, fcl_precheck_changed = 0;
  // framebuffer methods: separated poses by exact gap in pixels, and those called collisions
  std::map<std::string, std::map<std::string, int>> gap_poses, gap_fp;
};

// The pose's |offset| / part size as a bin name: "offset=0", "offset<1e-5", "offset 1e-5..1e-4", ...
std::string offset_bin(double rel) {
  const double a = std::abs(rel);
  if (a == 0.0) return "offset=0";
  if (a < 1e-5) return "offset<1e-5";
  if (a < 1e-4) return "offset 1e-5..1e-4";
  if (a < 1e-3) return "offset 1e-4..1e-3";
  return "offset>=1e-3";
}

const Results& results() {
  static const Results r = [] {
    Results out;
    const int n = env_int("OFS_BENCH_POSES", quick() ? 24 : 5000);
    const unsigned seed = unsigned(env_int("OFS_BENCH_SEED", 2005));
    std::fprintf(stderr, "bench_accuracy: generating %d poses (seed %u)\n", n, seed);
    const auto tg = Clock::now();
    PoseSet ps = make_poses(n, seed);
    std::fprintf(stderr, "  poses ready in %.1f s\n", ms_since(tg) / 1000);
    out.poses = int(ps.poses.size());
    GlContext::shared_headless();
    std::vector<std::unique_ptr<Renderer>> renderers;
    std::vector<std::vector<std::unique_ptr<FramebufferCollision>>> fbs;  // scene -> resolution
    for (const Scene& s : ps.scenes) {
      renderers.push_back(std::make_unique<Renderer>(s));
      fbs.emplace_back();
      for (int res : kResolutions)
        fbs.back().push_back(std::make_unique<FramebufferCollision>(*renderers.back(), s, res));
    }
    for (int res : kResolutions) out.methods.push_back("fb" + std::to_string(res));
#if OFS_HAVE_FCL
    std::vector<std::unique_ptr<FclScene>> fcl;
    for (const Scene& s : ps.scenes) fcl.push_back(std::make_unique<FclScene>(s));
    std::vector<FclScene::Query> fclq;
    for (const Subject& s : ps.subjects) fclq.push_back(fcl[s.scene]->query(s.part, s.statics));
    out.methods.push_back("fcl");
#endif
    auto count = [&](const std::string& method, const Pose& p, bool collided) {
      for (const std::string& cat : {std::string("all"), p.category, offset_bin(p.offset_rel)}) {
        Tally& t = out.t[method][cat];
        const bool pen = p.exact == Relation::Penetrating;
        (pen ? t.positives : t.negatives)++;
        if (pen && !collided) t.fn++;
        if (!pen && collided) t.fp++;
        if (p.exact == Relation::Contact) {
          t.contact_poses++;
          if (collided) t.contact_fp++;
        }
      }
    };
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < ps.poses.size(); ++i) {
      const Pose& p = ps.poses[i];
      const Subject& s = ps.subjects[p.subject];
      out.category_poses[p.category]++;
      out.category_poses[offset_bin(p.offset_rel)]++;
      out.category_poses["all"]++;
      out.exact_counts[p.category][to_string(p.exact)]++;
      out.exact_counts["all"][to_string(p.exact)]++;
      out.exact_counts[offset_bin(p.offset_rel)][to_string(p.exact)]++;
      // Separated poses: the exact gap, to bin the framebuffer's false positives in pixels.
      const double gap =
          p.exact == Relation::Separate ? closest_points(*s.exact_mover, p.t, *s.exact_static).distance : 0.0;
      for (std::size_t k = 0; k < std::size(kResolutions); ++k) {
        FramebufferCollision& fb = *fbs[s.scene][k];
        fb.set_view_direction(p.view);
        const auto tq = Clock::now();
        const bool hit = fb.penetrating(s.part, p.t, s.statics);
        out.total_ms[out.methods[k]] += ms_since(tq);
        count(out.methods[k], p, hit);
        if (p.exact == Relation::Separate) {
          const double px = fb.last().pixel_size > 0 ? gap / fb.last().pixel_size : 1e9;
          const std::string bin = px < 1 ? "gap<1px" : px < 2 ? "gap 1..2px" : "gap>=2px";
          out.gap_poses[out.methods[k]][bin]++;
          if (hit) out.gap_fp[out.methods[k]][bin]++;
        }
      }
#if OFS_HAVE_FCL
      FclScene& f = *fcl[s.scene];
      const std::size_t exits = f.precheck_exits;
      const auto tq = Clock::now();
      const bool hit = f.collide(fclq[p.subject], p.t);
      out.total_ms["fcl"] += ms_since(tq);
      count("fcl", p, hit);
      if (f.precheck_exits != exits) {
        out.fcl_precheck_exits++;
        if (f.collide(fclq[p.subject], p.t, false) != hit) out.fcl_precheck_changed++;
      }
#endif
      if ((i + 1) % 500 == 0)
        std::fprintf(stderr, "  checked %zu / %zu poses (%.0f s)\n", i + 1, ps.poses.size(), ms_since(t0) / 1000);
    }
    // The exact classification against the brute-force reference, on an evenly spread subsample.
    const int want = env_int("OFS_BENCH_REF", quick() ? 3 : 120);
    const std::size_t step = std::max<std::size_t>(1, ps.poses.size() / std::max(want, 1));
    const auto tr = Clock::now();
    for (std::size_t i = 0; i < ps.poses.size() && out.ref_checked < want; i += step) {
      const Pose& p = ps.poses[i];
      const Subject& s = ps.subjects[p.subject];
      const Relation ref = reference_classify(ps.scene_of(p), s.part, p.t, s.statics);
      out.ref_checked++;
      if (ref == p.exact) {
        out.ref_agree++;
      } else {
        out.ref_disagree++;
        std::fprintf(stderr, "  REFERENCE MISMATCH pose %zu (%s, %s): exact %s, reference %s, t=(%.17g,%.17g,%.17g)\n",
                     i, p.category.c_str(), ps.scene_names[s.scene].c_str(), to_string(p.exact), to_string(ref), p.t.x,
                     p.t.y, p.t.z);
      }
      if (out.ref_checked % 20 == 0) std::fprintf(stderr, "  reference: %d / %d\n", out.ref_checked, want);
    }
    out.ref_ms = ms_since(tr);
    return out;
  }();
  return r;
}

void report_tally(benchmark::State& st, const std::string& method, const std::string& cat) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  auto it = r.t.at(method).find(cat);
  const Tally t = it == r.t.at(method).end() ? Tally{} : it->second;
  st.counters["poses"] = t.positives + t.negatives;
  st.counters["positives"] = t.positives;
  st.counters["negatives"] = t.negatives;
  st.counters["fp"] = t.fp;
  st.counters["fn"] = t.fn;
  st.counters["fp_rate"] = t.negatives ? double(t.fp) / t.negatives : 0.0;
  st.counters["fn_rate"] = t.positives ? double(t.fn) / t.positives : 0.0;
  st.counters["contact_poses"] = t.contact_poses;
  st.counters["contact_fp"] = t.contact_fp;
  if (cat == "all" && r.total_ms.count(method) && r.poses)
    st.counters["mean_ms_per_pose"] = r.total_ms.at(method) / r.poses;
  if (cat == "all" && method == "fcl") {
    st.counters["precheck_exits"] = r.fcl_precheck_exits;
    st.counters["precheck_changed"] = r.fcl_precheck_changed;
  }
}

void report_gap(benchmark::State& st, const std::string& method, const std::string& bin) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  auto get = [&](const std::map<std::string, std::map<std::string, int>>& m) {
    auto a = m.find(method);
    if (a == m.end()) return 0;
    auto b = a->second.find(bin);
    return b == a->second.end() ? 0 : b->second;
  };
  st.counters["separated"] = get(r.gap_poses);
  st.counters["fp"] = get(r.gap_fp);
  st.counters["fp_rate"] = get(r.gap_poses) ? double(get(r.gap_fp)) / get(r.gap_poses) : 0.0;
}

void report_exact(benchmark::State& st, const std::string& cat) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  const auto& c = r.exact_counts.count(cat) ? r.exact_counts.at(cat) : std::map<std::string, int>{};
  for (Relation rel : {Relation::Separate, Relation::Contact, Relation::Penetrating})
    st.counters[to_string(rel)] = c.count(to_string(rel)) ? c.at(to_string(rel)) : 0;
}

void report_reference(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(results());
  const Results& r = results();
  st.counters["checked"] = r.ref_checked;
  st.counters["agree"] = r.ref_agree;
  st.counters["disagree"] = r.ref_disagree;
  st.counters["ms_per_pose"] = r.ref_checked ? r.ref_ms / r.ref_checked : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  std::vector<std::string> methods;
  for (int res : kResolutions) methods.push_back("fb" + std::to_string(res));
#if OFS_HAVE_FCL
  methods.push_back("fcl");
#endif
  const char* cats[] = {"all",      "resting",     "approach",          "bolt-tight",        "bolt-loose",  "gltf",
                        "offset=0", "offset<1e-5", "offset 1e-5..1e-4", "offset 1e-4..1e-3", "offset>=1e-3"};
  for (const char* c : cats)
    benchmark::RegisterBenchmark(("exact_counts/" + std::string(c)).c_str(), [c](benchmark::State& st) {
      report_exact(st, c);
    })->Iterations(1);
  for (const std::string& m : methods)
    for (const char* c : cats)
      benchmark::RegisterBenchmark(("accuracy/" + m + "/" + c).c_str(), [m, c](benchmark::State& st) {
        report_tally(st, m, c);
      })->Iterations(1);
  for (int res : kResolutions)
    for (const char* bin : {"gap<1px", "gap 1..2px", "gap>=2px"}) {
      const std::string m = "fb" + std::to_string(res);
      benchmark::RegisterBenchmark(("separated_by_gap/" + m + "/" + bin).c_str(), [m, bin](benchmark::State& st) {
        report_gap(st, m, bin);
      })->Iterations(1);
    }
  benchmark::RegisterBenchmark("reference/exact_vs_epeck", report_reference)->Iterations(1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Exact core benchmarks.
// Realistic (judged by the report): the seeded pose set near contact that bench_accuracy and
// bench_framebuffer use (bench_common.h make_poses; the first OFS_BENCH_EXACT_POSES, default
// 1000 as bench_framebuffer's, quick 12), each pose timed OFS_BENCH_EXACT_REPS times (default 5,
// quick 2; the per-pose median) with classify and with FCL 0.7 collide() in alternating order:
// realistic/exact/classify, realistic/fcl/collide, realistic/ratio/exact/fcl (the per-pose ratio
// ours / FCL: its median and p95); and realistic/exact/toi, the drag's slide query
// (time_of_impact FirstPenetration from each non-penetrating pose along a seeded horizontal
// direction, up to 5% of the part's size).
// Illustrations (curated, hand-made poses; no goal is judged on them): classify and
// time_of_impact for a ~10k-triangle mover against a ~100k-triangle scene near contact (gap
// 1e-3, gap 0, penetration 1e-3) and for builtin:lounge; the same poses through FCL with its
// misclassification count; and the structure build time at grab for 10k / 100k / 1M triangles.
// Like for like: every FCL call is timed behind the exact check's own whole-scene box pre-check
// (bench_common.h box_precheck_meets), and classify and time_of_impact are timed without their memos
// (inside an ExactSideQueries scope, which computes every time; a benchmark loop asking one
// pose again would otherwise time a table lookup).
// Quick mode (--quick or OFS_BENCH_QUICK=1): 0.01 s per microbenchmark, no 1M build, 12 poses.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <random>

#include "bench_common.h"
#include "geometry/builtin/curved.h"
#include "geometry/builtin/scenes.h"
#include "geometry/exact/exact.h"
#include "geometry/mesh_topology.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

// Box [lo, hi] with each face split into an n x n grid of quads (2 triangles each): closed,
// welded, 12 n^2 triangles.
Mesh grid_box(glm::dvec3 lo, glm::dvec3 hi, int n) {
  Mesh m;
  auto face = [&](glm::dvec3 o, glm::dvec3 u, glm::dvec3 v) {
    const unsigned base = static_cast<unsigned>(m.vertices.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.push_back(o + u * (double(i) / n) + v * (double(j) / n));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const unsigned a = base + j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({a, d, c});
      }
  };
  const glm::dvec3 e = hi - lo;
  const glm::dvec3 X(e.x, 0, 0), Y(0, e.y, 0), Z(0, 0, e.z);
  face(lo, Y, X);      // -z
  face(lo + Z, X, Y);  // +z
  face(lo, X, Z);      // -y
  face(lo + Y, Z, X);  // +y
  face(lo, Z, Y);      // -x
  face(lo + X, Y, Z);  // +x
  return m;
}

Part part(const std::string& name, Mesh m) {
  Part p;
  p.name = name;
  p.mesh = std::move(m);
  p.info = compute_mesh_info(p.mesh);
  return p;
}

struct Near {
  Scene scene;
  std::unique_ptr<ExactStatic> st;
  std::unique_ptr<ExactMover> mv;
};

// Mover: grid box 0.3 wide (n = 29: 10,092 triangles) resting at y = 0 on a floor slab with a
// 91 x 91 grid per face (99,372 triangles) whose top is y = 0.
Near& near_scene() {
  static Near w = [] {
    Near n;
    n.scene.source = "bench";
    n.scene.parts.push_back(part("floor", grid_box({-1, -0.2, -1}, {1, 0, 1}, 91)));
    n.scene.parts.push_back(part("mover", grid_box({-0.15, 0, -0.15}, {0.15, 0.3, 0.15}, 29)));
    n.scene.finalize();
    n.st = std::make_unique<ExactStatic>(n.scene, std::vector<std::size_t>{0});
    n.mv = std::make_unique<ExactMover>(n.scene.parts[1]);
    std::printf("near scene: static %zu triangles (closed %d), mover %zu (closed %d)\n", n.st->triangle_count(),
                int(n.scene.parts[0].info.closed), n.mv->triangle_count(), int(n.scene.parts[1].info.closed));
    return n;
  }();
  return w;
}

const double kPoses[] = {1e-3, 0.0, -1e-3};  // gap, contact, penetration (mover's y offset)
// A lateral offset so the mover's grid does not align with the floor's.
const glm::dvec3 kLateral(0.0123, 0, -0.0071);

void BM_Classify(benchmark::State& state) {
  Near& n = near_scene();
  const glm::dvec3 t = kLateral + glm::dvec3(0, kPoses[state.range(0)], 0);
  Relation r = Relation::Separate;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by classify's memo
  for (auto _ : state) benchmark::DoNotOptimize(r = classify(*n.mv, t, *n.st));
  state.SetLabel(to_string(r));
}

void BM_Toi(benchmark::State& state) {
  Near& n = near_scene();
  const glm::dvec3 t0 = kLateral + glm::dvec3(0, kPoses[state.range(0)], 0);
  Impact imp;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by the memo
  for (auto _ : state) benchmark::DoNotOptimize(imp = time_of_impact(*n.mv, t0, {0, -1, 0}, -0.01, 0.01, *n.st));
  state.SetLabel(std::string(imp.hit ? "hit " : "miss ") + to_string(imp.relation));
}

// The drag's pattern: resting in contact, slide along the floor until something would be
// penetrated (FirstPenetration): every resting pair touches at s = 0 and must be told from a
// crossing. Arg: 0 along +x (nothing met: the box slides off the slab's far edge), 1 obliquely
// down into the slab (penetrates at once: s = 0).
void BM_ToiPenetration(benchmark::State& state) {
  Near& n = near_scene();
  const glm::dvec3 d = state.range(0) == 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(1, -0.25, 0.5);
  Impact imp;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by the memo
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*n.mv, kLateral, d, 0.0, 0.5, *n.st, ImpactUntil::FirstPenetration));
  state.SetLabel(std::string(imp.hit ? "hit s=" + std::to_string(imp.s) + " " : "miss ") + to_string(imp.relation));
}

struct Lounge {
  Scene scene = make_builtin_scene("lounge");
  std::size_t mover = 0;
  std::unique_ptr<ExactStatic> st;
  std::unique_ptr<ExactMover> mv;
};
Lounge& lounge() {
  static Lounge l = [] {
    Lounge x;
    x.mover = x.scene.find_part("seat-cushion").value_or(x.scene.parts.size() - 1);
    std::vector<std::size_t> rest;
    for (std::size_t i = 0; i < x.scene.parts.size(); ++i)
      if (i != x.mover) rest.push_back(i);
    x.st = std::make_unique<ExactStatic>(x.scene, rest);
    x.mv = std::make_unique<ExactMover>(x.scene.parts[x.mover]);
    std::printf("lounge: static %zu triangles, mover '%s' %zu\n", x.st->triangle_count(),
                x.scene.parts[x.mover].name.c_str(), x.mv->triangle_count());
    return x;
  }();
  return l;
}

void BM_LoungeClassify(benchmark::State& state) {
  Lounge& l = lounge();
  const glm::dvec3 t = l.scene.parts[l.mover].translation + glm::dvec3(0, kPoses[state.range(0)], 0);
  Relation r = Relation::Separate;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by classify's memo
  for (auto _ : state) benchmark::DoNotOptimize(r = classify(*l.mv, t, *l.st));
  state.SetLabel(to_string(r));
}

void BM_LoungeToi(benchmark::State& state) {
  Lounge& l = lounge();
  const glm::dvec3 t0 = l.scene.parts[l.mover].translation + glm::dvec3(0, 1e-3, 0);
  Impact imp;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by the memo
  for (auto _ : state) benchmark::DoNotOptimize(imp = time_of_impact(*l.mv, t0, {0, -1, 0}, 0.0, 0.01, *l.st));
  state.SetLabel(std::string(imp.hit ? "hit " : "miss ") + to_string(imp.relation));
}

// The seat cushion resting on the frame, slid along the frame (FirstPenetration, as the
// drag's guided slide; it rests on the frame and touches the backrest's foot and both
// armrest tubes): Arg 0 forward along the armrests (+z), 1 forward and up a little.
void BM_LoungeToiPenetration(benchmark::State& state) {
  Lounge& l = lounge();
  const glm::dvec3 t0 = l.scene.parts[l.mover].translation;
  const glm::dvec3 d = state.range(0) == 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 0.05, 1);
  Impact imp;
  const ExactSideQueries no_memo;  // every iteration computed, not answered by the memo
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*l.mv, t0, d, 0.0, 0.5, *l.st, ImpactUntil::FirstPenetration));
  state.SetLabel(std::string(imp.hit ? "hit s=" + std::to_string(imp.s) + " " : "miss ") + to_string(imp.relation));
}

void BM_BuildStatic(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Scene s;
  s.parts.push_back(part("floor", grid_box({-1, -0.2, -1}, {1, 0, 1}, n)));
  // The mesh facts a loaded scene carries (computed once at load, not at the grab).
  for (Part& p : s.parts) p.info = compute_mesh_info(p.mesh);
  s.finalize();
  for (auto _ : state) {
    ExactStatic st(s, {0});
    benchmark::DoNotOptimize(st.triangle_count());
  }
  state.SetLabel(std::to_string(12 * n * n) + " triangles");
}

// The same build for curved float32 data: the bumpy terrain of the latency rows (one closed
// part, no axis-aligned face; grid 705: 1,002,510 triangles).
void BM_BuildStaticTerrain(benchmark::State& state) {
  const Scene s = make_terrain_scene(static_cast<int>(state.range(0)));
  const std::size_t terrain = s.part_index("terrain");
  for (auto _ : state) {
    ExactStatic st(s, {terrain});
    benchmark::DoNotOptimize(st.triangle_count());
  }
  state.SetLabel(std::to_string(s.parts[terrain].triangle_count()) + " triangles");
}

#if OFS_HAVE_FCL
// FCL for a scene's mover against the rest (bench_common.h FclScene: one collision object per
// part, behind the box pre-check).
struct FclSubject {
  std::unique_ptr<FclScene> scene;
  FclScene::Query q;
};
FclSubject fcl_subject(const Scene& s, std::size_t mover) {
  FclSubject f;
  f.scene = std::make_unique<FclScene>(s);
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (i != mover) rest.push_back(i);
  f.q = f.scene->query(mover, rest);
  return f;
}

void fcl_row(benchmark::State& state, FclSubject& f, const glm::dvec3& t, Relation exact) {
  bool hit = false;
  const std::size_t exits0 = f.scene->precheck_exits;
  for (auto _ : state) benchmark::DoNotOptimize(hit = f.scene->collide(f.q, t));
  // Misclassified: FCL "collision" for a pose that exactly is only Contact or Separate, or no
  // collision for a Penetrating pose.
  const bool wrong = hit != (exact == Relation::Penetrating);
  state.SetLabel(std::string(hit ? "collision" : "free") + " exact=" + to_string(exact) +
                 (wrong ? " MISCLASSIFIED" : ""));
  state.counters["misclassified"] = wrong ? 1 : 0;
  state.counters["precheck_exit"] = f.scene->precheck_exits != exits0 ? 1 : 0;
}

void BM_FclCollide(benchmark::State& state) {
  Near& n = near_scene();
  static FclSubject f = fcl_subject(n.scene, 1);
  const glm::dvec3 t = kLateral + glm::dvec3(0, kPoses[state.range(0)], 0);
  fcl_row(state, f, t, classify(*n.mv, t, *n.st));
}

void BM_FclLoungeCollide(benchmark::State& state) {
  Lounge& l = lounge();
  static FclSubject f = fcl_subject(l.scene, l.mover);
  const glm::dvec3 t = l.scene.parts[l.mover].translation + glm::dvec3(0, kPoses[state.range(0)], 0);
  fcl_row(state, f, t, classify(*l.mv, t, *l.st));
}
#endif

// ---- realistic: the seeded pose set ----

struct Realistic {
  int poses = 0, reps = 0;
  std::vector<double> classify_ms, fcl_ms, ratio, toi_ms;  // per pose (median of the reps)
  int toi_hits = 0;
  int exact_precheck_exits = 0;                          // poses whose exact answer the box pre-check alone could give
  int fcl_precheck_exits = 0, fcl_precheck_changed = 0;  // (changed: must be 0)
};

const Realistic& realistic() {
  static const Realistic r = [] {
    Realistic out;
    const int n = env_int("OFS_BENCH_EXACT_POSES", quick() ? 12 : 1000);
    const unsigned seed = unsigned(env_int("OFS_BENCH_SEED", 2005));
    out.reps = std::max(1, env_int("OFS_BENCH_EXACT_REPS", quick() ? 2 : 5));
    std::fprintf(stderr, "bench_exact: generating %d poses (seed %u)\n", n, seed);
    PoseSet ps = make_poses(n, seed);
    out.poses = int(ps.poses.size());
#if OFS_HAVE_FCL
    std::vector<std::unique_ptr<FclScene>> fcl;
    for (const Scene& s : ps.scenes) fcl.push_back(std::make_unique<FclScene>(s));
    std::vector<FclScene::Query> fclq;
    for (const Subject& s : ps.subjects) fclq.push_back(fcl[s.scene]->query(s.part, s.statics));
#endif
    const double floor_ms = 1e-6;  // clock resolution guard for the ratio
    for (std::size_t i = 0; i < ps.poses.size(); ++i) {
      const Pose& p = ps.poses[i];
      const Subject& s = ps.subjects[p.subject];
      std::vector<double> ce, cf, ct;
      bool fcl_hit = false;
#if OFS_HAVE_FCL
      FclScene& f = *fcl[s.scene];
      const std::size_t exits0 = f.precheck_exits;
#endif
      for (int k = 0; k < out.reps; ++k) {
        auto time_exact = [&] {
          const ExactSideQueries no_memo;  // computed every rep, not answered by classify's memo
          const auto tq = Clock::now();
          benchmark::DoNotOptimize(classify(*s.exact_mover, p.t, *s.exact_static));
          ce.push_back(ms_since(tq));
        };
#if OFS_HAVE_FCL
        auto time_fcl = [&] {
          const auto tq = Clock::now();
          benchmark::DoNotOptimize(fcl_hit = f.collide(fclq[p.subject], p.t));
          cf.push_back(ms_since(tq));
        };
        if ((i + k) % 2 == 0)
          time_exact(), time_fcl();
        else
          time_fcl(), time_exact();
#else
        time_exact();
#endif
      }
      out.classify_ms.push_back(median(ce));
#if OFS_HAVE_FCL
      if (f.precheck_exits != exits0) {
        out.fcl_precheck_exits++;
        if (f.collide(fclq[p.subject], p.t, false) != fcl_hit) out.fcl_precheck_changed++;
      }
      out.fcl_ms.push_back(median(cf));
      out.ratio.push_back(std::max(out.classify_ms.back(), floor_ms) / std::max(out.fcl_ms.back(), floor_ms));
#endif
      {
        Box3 mb, sb;
        for (const glm::dvec3& v : ps.scene_of(p).parts[s.part].world_vertices_at_rest()) mb.add(v);
        for (std::size_t j : s.statics) {
          const Part& q = ps.scene_of(p).parts[j];
          for (const glm::dvec3& v : q.world_vertices_at_rest()) sb.add(v + q.translation);
        }
        if (!box_precheck_meets(mb, mb.scale(), p.t, sb, sb.scale())) out.exact_precheck_exits++;
      }
      if (p.exact != Relation::Penetrating) {
        std::mt19937 rng(seed ^ unsigned(2654435761u * (i + 1)));
        const double a = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
        const glm::dvec3 d(std::cos(a), 0.0, std::sin(a));
        Impact imp;
        for (int k = 0; k < out.reps; ++k) {
          const ExactSideQueries no_memo;  // computed every rep, not answered by the time of impact's memo
          const auto tq = Clock::now();
          benchmark::DoNotOptimize(imp = time_of_impact(*s.exact_mover, p.t, d, 0.0, 0.05 * s.size, *s.exact_static,
                                                        ImpactUntil::FirstPenetration));
          ct.push_back(ms_since(tq));
        }
        out.toi_ms.push_back(median(ct));
        out.toi_hits += imp.hit;
      }
      if ((i + 1) % 250 == 0) std::fprintf(stderr, "  timed %zu / %zu poses\n", i + 1, ps.poses.size());
    }
    return out;
  }();
  return r;
}

void time_counters(benchmark::State& st, const std::vector<double>& v) {
  st.counters["poses"] = double(v.size());
  if (v.empty()) return;  // no times: the report reads the goal as not measured
  st.counters["median_ms"] = median(v);
  st.counters["p95_ms"] = quantile(v, 0.95);
  st.counters["p99_ms"] = quantile(v, 0.99);
  st.counters["max_ms"] = *std::max_element(v.begin(), v.end());
}

void BM_RealisticClassify(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(realistic());
  const Realistic& r = realistic();
  time_counters(st, r.classify_ms);
  st.counters["reps"] = r.reps;
  st.counters["precheck_exits"] = r.exact_precheck_exits;
}
void BM_RealisticToi(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(realistic());
  const Realistic& r = realistic();
  time_counters(st, r.toi_ms);
  st.counters["reps"] = r.reps;
  st.counters["hits"] = r.toi_hits;
}
#if OFS_HAVE_FCL
void BM_RealisticFcl(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(realistic());
  const Realistic& r = realistic();
  time_counters(st, r.fcl_ms);
  st.counters["reps"] = r.reps;
  st.counters["precheck_exits"] = r.fcl_precheck_exits;
  st.counters["precheck_changed"] = r.fcl_precheck_changed;
}
void BM_RealisticRatio(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(realistic());
  const Realistic& r = realistic();
  st.counters["poses"] = double(r.ratio.size());
  if (r.ratio.empty()) return;
  st.counters["median_ratio"] = median(r.ratio);
  st.counters["p95_ratio"] = quantile(r.ratio, 0.95);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  const bool q = quick();
  // Microbenchmarks: Google Benchmark's own iteration count, at least 0.01 s each in quick
  // mode (as a default flag, not MinTime(), which would rename the benchmarks).
  std::vector<char*> args(argv, argv + argc);
  std::string min_time = "--benchmark_min_time=0.01";
  bool has_min_time = false;
  for (int i = 1; i < argc; ++i) has_min_time |= std::string(argv[i]).rfind("--benchmark_min_time", 0) == 0;
  if (q && !has_min_time) args.insert(args.begin() + 1, min_time.data());
  int n_args = int(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n_args, args.data());
  add_context(false);
  auto micro = [](benchmark::internal::Benchmark* b) { b->Unit(benchmark::kMicrosecond); };
  micro(benchmark::RegisterBenchmark("BM_Classify", BM_Classify)->Arg(0)->Arg(1)->Arg(2));
  micro(benchmark::RegisterBenchmark("BM_Toi", BM_Toi)->Arg(0)->Arg(1)->Arg(2));
  micro(benchmark::RegisterBenchmark("BM_ToiPenetration", BM_ToiPenetration)->Arg(0)->Arg(1));
  micro(benchmark::RegisterBenchmark("BM_LoungeClassify", BM_LoungeClassify)->Arg(0)->Arg(1)->Arg(2));
  micro(benchmark::RegisterBenchmark("BM_LoungeToi", BM_LoungeToi));
  micro(benchmark::RegisterBenchmark("BM_LoungeToiPenetration", BM_LoungeToiPenetration)->Arg(0)->Arg(1));
  // 12 n^2 triangles: n = 29 -> 10k, 91 -> 99k, 289 -> 1.0M (not in quick mode).
  auto* build = benchmark::RegisterBenchmark("BM_BuildStatic", BM_BuildStatic)->Arg(29)->Arg(91);
  if (!q) build->Arg(289);
  micro(build);
  build->Unit(benchmark::kMillisecond);
  auto* build_terrain = benchmark::RegisterBenchmark("BM_BuildStaticTerrain", BM_BuildStaticTerrain)->Arg(64);
  if (!q) build_terrain->Arg(705);
  micro(build_terrain);
  build_terrain->Unit(benchmark::kMillisecond);
#if OFS_HAVE_FCL
  micro(benchmark::RegisterBenchmark("BM_FclCollide", BM_FclCollide)->Arg(0)->Arg(1)->Arg(2));
  micro(benchmark::RegisterBenchmark("BM_FclLoungeCollide", BM_FclLoungeCollide)->Arg(0)->Arg(1)->Arg(2));
#endif
  // The realistic rows: computed once, each reported once (not repeated by
  // --benchmark_repetitions: their counters already are per-pose medians).
  auto once = [](benchmark::internal::Benchmark* b) {
    b->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond);
  };
  once(benchmark::RegisterBenchmark("realistic/exact/classify", BM_RealisticClassify));
  once(benchmark::RegisterBenchmark("realistic/exact/toi", BM_RealisticToi));
#if OFS_HAVE_FCL
  once(benchmark::RegisterBenchmark("realistic/fcl/collide", BM_RealisticFcl));
  once(benchmark::RegisterBenchmark("realistic/ratio/exact/fcl", BM_RealisticRatio));
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

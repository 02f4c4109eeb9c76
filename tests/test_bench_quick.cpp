// Keeps the benchmark programs working: runs each in quick mode (tiny sizes), asserts exit 0
// and that its JSON names the expected benchmarks with sane counters; then runs
// benchmarks/report.py on those files and checks REPORT.md and the plots appear.
// The programs are found next to this test binary (the build directory); a missing program is
// a failure that names it (build all targets, e.g. `make build`, before ctest).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace fs = std::filesystem;

namespace {

fs::path build_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

fs::path out_dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("ofs-bench-quick-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

int run(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// Runs program `name` in quick mode; returns its JSON benchmarks keyed by name (without the
// "/iterations:1" suffix).
std::map<std::string, nlohmann::json> run_quick(const std::string& name) {
  const fs::path exe = build_dir() / name;
  EXPECT_TRUE(fs::exists(exe)) << "benchmark program not built: " << exe;
  if (!fs::exists(exe)) return {};
  const fs::path json = out_dir() / (name + ".json");
  // Under `make test-asan`, LeakSanitizer's exit-time scan of these programs can crash in the
  // dynamic TLS of Mesa's dlopen'ed driver ("Tracer caught signal 11", a sanitizer bug that
  // depends on the memory layout); the library code they run is leak-checked by the other
  // tests, so the children run without it (ASAN_OPTIONS is ignored by normal builds).
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0 OFS_BENCH_QUICK=1 '" + exe.string() +
                          "' --quick --benchmark_out_format=json --benchmark_out='" + json.string() +
                          "' > /dev/null 2> '" + (out_dir() / (name + ".log")).string() + "'";
  EXPECT_EQ(run(cmd), 0) << cmd;
  std::ifstream in(json);
  EXPECT_TRUE(in.good()) << "no JSON from " << name;
  if (!in.good()) return {};
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["context"]["quick"], "1");
  std::map<std::string, nlohmann::json> out;
  for (const auto& b : j["benchmarks"]) {
    std::string n = b["name"];
    if (auto k = n.rfind("/iterations:"); k != std::string::npos) n = n.substr(0, k);
    out[n] = b;
  }
  return out;
}

}  // namespace

TEST(BenchQuick, AccuracyReportsEveryResolutionAndTheReferenceAgrees) {
  auto b = run_quick("bench_accuracy");
  for (const char* n : {"accuracy/fb256/all", "accuracy/fb512/all", "accuracy/fb1024/all", "accuracy/fb2048/all",
                        "exact_counts/all", "separated_by_gap/fb512/gap<1px", "reference/exact_vs_epeck"})
    ASSERT_TRUE(b.count(n)) << n;
  const auto& all = b["accuracy/fb512/all"];
  EXPECT_EQ(all["poses"].get<double>(), all["positives"].get<double>() + all["negatives"].get<double>());
  EXPECT_GT(all["poses"].get<double>(), 0);
  EXPECT_GT(b["reference/exact_vs_epeck"]["checked"].get<double>(), 0);
  EXPECT_EQ(b["reference/exact_vs_epeck"]["disagree"].get<double>(), 0);
}

TEST(BenchQuick, SpeedReportsMediansAndPairwiseRatios) {
  auto b = run_quick("bench_framebuffer");
  for (const char* n : {"speed/exact/all", "speed/fb256/all", "speed/fb2048/all", "ratio/fb256/exact"})
    ASSERT_TRUE(b.count(n)) << n;
  EXPECT_GT(b["speed/fb256/all"]["median_ms"].get<double>(), 0);
  EXPECT_GT(b["ratio/fb256/exact"]["poses"].get<double>(), 0);
}

TEST(BenchQuick, ExactRunsItsMicrobenchmarksAndTheRealisticPoses) {
  auto b = run_quick("bench_exact");
  for (const char* n : {"BM_Classify/0", "BM_Classify/2", "BM_Toi/1", "BM_LoungeClassify/1", "BM_BuildStatic/29",
                        "realistic/exact/classify", "realistic/exact/toi"})
    ASSERT_TRUE(b.count(n)) << n;
  EXPECT_FALSE(b.count("BM_BuildStatic/289")) << "quick mode builds no 1M structure";
  const auto& c = b["realistic/exact/classify"];
  EXPECT_GT(c["poses"].get<double>(), 0);
  EXPECT_GT(c["p95_ms"].get<double>(), 0);
  EXPECT_GE(c["p95_ms"].get<double>(), c["median_ms"].get<double>());
  if (b.count("BM_FclCollide/0")) {  // built with FCL
    for (const char* n : {"realistic/fcl/collide", "realistic/ratio/exact/fcl", "BM_FclLoungeCollide/2"})
      ASSERT_TRUE(b.count(n)) << n;
    // The box pre-check in front of FCL never changes FCL's answer.
    EXPECT_EQ(b["realistic/fcl/collide"]["precheck_changed"].get<double>(), 0);
    EXPECT_EQ(b["realistic/ratio/exact/fcl"]["poses"].get<double>(), c["poses"].get<double>());
    EXPECT_GT(b["realistic/ratio/exact/fcl"]["p95_ratio"].get<double>(), 0);
    // The gap pose is answered by the pre-check for FCL as for the exact check.
    EXPECT_EQ(b["BM_FclCollide/0"]["precheck_exit"].get<double>(), 1);
  }
}

TEST(BenchQuick, ScalingLatencyAndTaskRunTheirExactDrags) {
  auto s = run_quick("bench_scaling");
  for (const char* n : {"scaling/static/1k", "scaling/static/13k", "scaling/mover/1000"}) {
    ASSERT_TRUE(s.count(n)) << n;
    EXPECT_FALSE(s[n].value("error_occurred", false)) << n << ": " << s[n].value("error_message", "");
    EXPECT_GT(s[n]["steps"].get<double>(), 0) << n;
  }
  EXPECT_EQ(s["scaling/static/13k"]["static_triangles"].get<double>(), 13212);
  // The machine references beside the absolute times.
  for (const char* n : {"reference/sort-1M", "reference/memcpy-1M-tris"}) ASSERT_TRUE(s.count(n)) << n;
  EXPECT_GT(s["reference/sort-1M"]["ref_sort_ms"].get<double>(), 0);
  EXPECT_GT(s["reference/memcpy-1M-tris"]["ref_memcpy_ms"].get<double>(), 0);
  EXPECT_GT(s["scaling/static/13k"]["ref_sort_ms"].get<double>(), 0);
  EXPECT_GT(s["scaling/static/13k"]["ref_memcpy_ms"].get<double>(), 0);
  auto l = run_quick("bench_latency");
  ASSERT_TRUE(l.count("latency/lounge/ottoman/exact"));
  EXPECT_FALSE(l["latency/lounge/ottoman/exact"].value("error_occurred", false));
  {
    // Moved-only step counters and every step's time (the report's histograms).
    const auto& o = l["latency/lounge/ottoman/exact"];
    ASSERT_TRUE(o.contains("moved_steps"));
    EXPECT_LE(o["moved_steps"].get<double>(), o["steps"].get<double>());
    EXPECT_GT(o["moved_steps"].get<double>(), 0) << "the ottoman's drag moves it";
    EXPECT_TRUE(o.contains("moved_median_ms") && o.contains("moved_p99_ms") && o.contains("moved_max_ms"));
    EXPECT_TRUE(o.contains("step_ms_000") && o.contains("step_moved_000"));
    const int steps = static_cast<int>(o["steps"].get<double>());
    char last[32];
    std::snprintf(last, sizeof last, "step_ms_%03d", steps - 1);
    EXPECT_TRUE(o.contains(last)) << last;
  }
  EXPECT_TRUE(l.count("latency/lounge/ottoman/framebuffer"));
  auto t = run_quick("bench_task");
  for (const char* n :
       {"task/fig5-step/ofs/exact", "task/bolt-35deg/ofs/exact", "task/assembly-post-onto-base/visible/exact"}) {
    ASSERT_TRUE(t.count(n)) << n;
    EXPECT_FALSE(t[n].value("error_occurred", false)) << n << ": " << t[n].value("error_message", "");
  }
  EXPECT_TRUE(t.count("task/fig5-step/ofs/framebuffer"));

  // The report generator on these files. ctest runs each test in its own process (and its own
  // folder), so this one makes the accuracy and speed results itself.
  run_quick("bench_accuracy");
  run_quick("bench_framebuffer");
  run_quick("bench_exact");
  const fs::path report = out_dir() / "REPORT.md";
  const std::string cmd = "python3 '" + std::string(OFS_SOURCE_DIR) + "/benchmarks/report.py' --results '" +
                          out_dir().string() + "' --out '" + report.string() + "' --plots '" + out_dir().string() +
                          "' > /dev/null";
  ASSERT_EQ(run(cmd), 0) << cmd;
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* section : {"## Machine", "## Accuracy", "## Speed on the same poses", "## Drag step latency",
                              "## Scaling", "## Task level", "## Exact core vs FCL", "## Goals"})
    EXPECT_NE(text.find(section), std::string::npos) << section;
  EXPECT_TRUE(fs::exists(out_dir() / "accuracy.png"));
  EXPECT_TRUE(fs::exists(out_dir() / "latency.png"));
  EXPECT_TRUE(fs::exists(out_dir() / "hist" / "latency-lounge-ottoman-exact.png"));
  // Every goal line names its source; a goal without data is missed, never left out (the
  // viewer's goals need benchmarks/results/viewer.json, which this test does not make).
  EXPECT_NE(text.find("ours ≤ FCL"), std::string::npos);
  EXPECT_NE(text.find("realistic/ratio/exact/fcl"), std::string::npos);
  EXPECT_NE(text.find("latency/terrain-1m/ball/exact"), std::string::npos);
  const auto viewer = text.find("viewer.json");
  ASSERT_NE(viewer, std::string::npos);
  EXPECT_NE(text.find("**missed**", viewer), std::string::npos);
}

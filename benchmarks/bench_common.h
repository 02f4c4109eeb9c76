// Shared by the benchmark programs: quick mode, timing and percentiles, the seeded pose set
// near contact (accuracy and speed use the same poses), scenes from the built-ins and from
// the shared glTF models, and FCL glue when FCL is available (OFS_HAVE_FCL).
#pragma once
#include <benchmark/benchmark.h>
#include "src/core/scenarios.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/builtin/params.h"
#include "geometry/builtin/scenes.h"
#include "geometry/exact/exact.h"
#include "geometry/io/scene_io.h"
#include "geometry/mesh_builders.h"
#include "geometry/mesh_topology.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "src/core/drag_session.h"

#if __has_include(<fcl/fcl.h>)
#include <fcl/fcl.h>
#define OFS_HAVE_FCL 1
#else
#define OFS_HAVE_FCL 0
#endif

namespace ofs::bench {

// Quick mode (tiny sizes, for CI): OFS_BENCH_QUICK=1 in the environment, or --quick on the
// command line (strip_quick_flag removes it before Google Benchmark sees the arguments).
inline bool& quick_flag() {
  static bool q = [] {
    const char* e = std::getenv("OFS_BENCH_QUICK");
    return e && *e && std::string(e) != "0";
  }();
  return q;
}
inline bool quick() { return quick_flag(); }
inline void strip_quick_flag(int& argc, char** argv) {
  int w = 1;
  for (int r = 1; r < argc; ++r) {
    if (std::string(argv[r]) == "--quick")
      quick_flag() = true;
    else
      argv[w++] = argv[r];
  }
  argc = w;
}
// An integer from the environment (e.g. OFS_BENCH_POSES), or `fallback`.
inline int env_int(const char* name, int fallback) {
  const char* e = std::getenv(name);
  return e && *e ? std::atoi(e) : fallback;
}
inline std::string shared_dir() { return OFS_SHARED_DIR; }

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
// q-quantile (0..1) by linear interpolation; NaN for an empty sample.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const std::size_t i = std::size_t(pos);
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}
inline double median(const std::vector<double>& v) { return quantile(v, 0.5); }

// Records the GL renderer and FCL availability in the JSON context ("gl_renderer", "fcl").
// gl = false: a program that renders nothing (bench_exact) leaves the GL renderer out.
inline void add_context(bool gl = true) {
  if (gl) benchmark::AddCustomContext("gl_renderer", GlContext::shared_headless().description());
#if OFS_HAVE_FCL && defined(FCL_VERSION)
  benchmark::AddCustomContext("fcl", FCL_VERSION);
#else
  benchmark::AddCustomContext("fcl", OFS_HAVE_FCL ? "0.7" : "absent");
#endif
  benchmark::AddCustomContext("quick", quick() ? "1" : "0");
}

// Adds a closed floor box (x/z margin around the scene, 5% of its size thick) whose top is
// exactly at the scene's lowest y, so that the lowest part rests on it.
inline void add_floor_under(Scene& s) {
  const Bounds b = s.bounds();
  const double size = 2.0 * b.radius(), m = 0.5 * size;
  Part f;
  f.name = "bench-floor";
  f.mesh = make_box({b.min.x - m, b.min.y - 0.05 * size, b.min.z - m}, {b.max.x + m, b.min.y, b.max.z + m});
  f.info = compute_mesh_info(f.mesh);
  s.parts.push_back(f);
  s.finalize();
  s.make_names_unique();
}

// A mover and its static side, with the exact structures built once.
struct Subject {
  std::size_t scene = 0, part = 0;
  std::vector<std::size_t> statics;
  std::unique_ptr<ExactStatic> exact_static;
  std::unique_ptr<ExactMover> exact_mover;
  double size = 1.0;  // bounding-sphere diameter of the part
};

// One pose near contact.
struct Pose {
  std::size_t subject = 0;
  glm::dvec3 t{0.0};        // world translation of the part (Part::translation)
  glm::dvec3 view{0.0};     // view direction for the framebuffer test
  std::string category;     // resting, approach, bolt-tight, bolt-loose, gltf
  double offset_rel = 0.0;  // signed offset / part size (+ toward or into contact), 0 = exact contact
  Relation exact = Relation::Separate;
};

struct PoseSet {
  std::vector<Scene> scenes;
  std::vector<std::string> scene_names;
  std::vector<Subject> subjects;
  std::vector<Pose> poses;
  const Scene& scene_of(const Pose& p) const { return scenes[subjects[p.subject].scene]; }
};

inline std::size_t add_subject(PoseSet& ps, std::size_t scene, const std::string& part) {
  Subject s;
  s.scene = scene;
  const Scene& sc = ps.scenes[scene];
  s.part = sc.part_index(part);
  for (std::size_t i = 0; i < sc.parts.size(); ++i)
    if (i != s.part) s.statics.push_back(i);
  s.exact_static = std::make_unique<ExactStatic>(sc, s.statics);
  s.exact_mover = std::make_unique<ExactMover>(sc.parts[s.part]);
  s.size = 2.0 * sc.part_bounds(s.part).radius();
  ps.subjects.push_back(std::move(s));
  return ps.subjects.size() - 1;
}

inline glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    glm::dvec3 v(n(rng), n(rng), n(rng));
    const double l = glm::length(v);
    if (l > 1e-6) return v / l;
  }
}
// A view direction like a user's camera: looking down at 15..85 degrees, any azimuth.
inline glm::dvec3 random_view(std::mt19937& rng) {
  std::uniform_real_distribution<double> az(0, 2 * M_PI), el(15, 85);
  const double a = az(rng), e = glm::radians(el(rng));
  return {-std::cos(e) * std::cos(a), -std::sin(e), -std::cos(e) * std::sin(a)};
}
// 0 with probability p0, else 10^u with u uniform in [-6, -2].
inline double random_offset(std::mt19937& rng, double p0 = 0.1) {
  std::uniform_real_distribution<double> u(0, 1), e(-6, -2);
  if (u(rng) < p0) return 0.0;
  return std::pow(10.0, e(rng));
}

// The seeded pose set: n poses (at least 1), mixed over the categories (about 25% resting on
// lounge, 30% approach on lounge, 20% tight bolt, 10% loose bolt, 15% glTF models on a floor).
// Every pose carries its exact classification. Prints progress to stderr.
inline PoseSet make_poses(int n, unsigned seed) {
  PoseSet ps;
  ps.scenes.push_back(make_builtin_scene("lounge"));
  ps.scene_names.push_back("lounge");
  ps.scenes.push_back(make_builtin_scene("bolt-plate"));
  ps.scene_names.push_back("bolt-plate");
  ps.scenes.push_back(make_builtin_scene("bolt-plate-loose"));
  ps.scene_names.push_back("bolt-plate-loose");
  for (const char* m : {"Duck/glTF/Duck.gltf", "Box/glTF/Box.gltf"}) {
    Scene s = load_scene(shared_dir() + "/data/gltf/" + m);
    add_floor_under(s);
    ps.scenes.push_back(std::move(s));
    ps.scene_names.push_back(m);
  }
  std::vector<std::size_t> lounge;
  for (const char* p : {"ottoman", "seat-cushion", "leg-1", "backrest", "armrest-left", "frame"})
    lounge.push_back(add_subject(ps, 0, p));
  const std::size_t bolt = add_subject(ps, 1, "bolt"), loose = add_subject(ps, 2, "bolt");
  const std::size_t duck = add_subject(ps, 3, ps.scenes[3].parts[0].name);
  const std::size_t box = add_subject(ps, 4, ps.scenes[4].parts[0].name);

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto finish = [&](Pose p) {
    const Subject& s = ps.subjects[p.subject];
    p.exact = classify(*s.exact_mover, p.t, *s.exact_static);
    ps.poses.push_back(p);
    if (ps.poses.size() % 1000 == 0) std::fprintf(stderr, "  poses: %zu / %d\n", ps.poses.size(), n);
  };
  // Resting: the rest pose (a contact) moved by offset_rel * size along a random direction.
  auto resting = [&](std::size_t subj, const char* cat) {
    const Subject& s = ps.subjects[subj];
    Pose p{subj, {}, random_view(rng), cat, random_offset(rng), Relation::Separate};
    p.t = ps.scenes[s.scene].parts[s.part].translation + p.offset_rel * s.size * random_unit(rng);
    finish(p);
  };
  // Approach: from half a size away along a random direction, the exact first touch back
  // toward the rest pose, then +offset (into) or -offset (away) along that line.
  auto approach = [&](std::size_t subj, const char* cat) {
    const Subject& s = ps.subjects[subj];
    for (int tries = 0; tries < 20; ++tries) {
      const glm::dvec3 d = random_unit(rng);
      const glm::dvec3 t0 = ps.scenes[s.scene].parts[s.part].translation + 0.5 * s.size * d;
      if (classify(*s.exact_mover, t0, *s.exact_static) != Relation::Separate) continue;
      const Impact imp = time_of_impact(*s.exact_mover, t0, -d, 0.0, 0.6 * s.size, *s.exact_static);
      if (!imp.hit) continue;
      const double off = random_offset(rng);
      const double sign = u01(rng) < 0.5 ? 1.0 : -1.0;
      Pose p{subj, imp.translation - sign * off * s.size * d, random_view(rng), cat, sign * off, Relation::Separate};
      finish(p);
      return;
    }
    resting(subj, cat);
  };
  // The bolt on the hole's axis at a depth, with a lateral offset (0 or relative to its size),
  // viewed straight down or 35 / 60 degrees off the axis.
  auto bolt_pose = [&](std::size_t subj, const char* cat, double lateral_max) {
    using namespace builtin;
    const Subject& s = ps.subjects[subj];
    const int k = std::uniform_int_distribution<int>(0, 20)(rng);
    const double dy = k == 0 ? 0.0 : k == 1 ? -kShaftLength : k == 2 ? -2 * kChamfer : -kShaftLength * u01(rng);
    double off = lateral_max > 0 ? lateral_max * u01(rng) : random_offset(rng, 0.4) * s.size;
    const double a = 2 * M_PI * u01(rng);
    const double tilt =
        glm::radians(std::vector<double>{0.0, 35.0, 60.0}[std::uniform_int_distribution<int>(0, 2)(rng)]);
    const double va = 2 * M_PI * u01(rng);
    Pose p{subj,
           {kHoleX - kBoltStartX + off * std::cos(a), dy, kHoleZ - kBoltStartZ + off * std::sin(a)},
           {std::sin(tilt) * std::cos(va), -std::cos(tilt), std::sin(tilt) * std::sin(va)},
           cat,
           off / s.size,
           Relation::Separate};
    finish(p);
  };
  const double clearance = builtin::kLooseHoleRadius - builtin::kBoltRadius;
  for (int i = 0; i < std::max(n, 1); ++i) {
    const double r = u01(rng);
    if (r < 0.25)
      resting(lounge[std::uniform_int_distribution<std::size_t>(0, lounge.size() - 1)(rng)], "resting");
    else if (r < 0.55)
      approach(lounge[std::uniform_int_distribution<std::size_t>(0, lounge.size() - 1)(rng)], "approach");
    else if (r < 0.75)
      bolt_pose(bolt, "bolt-tight", 0.0);
    else if (r < 0.85)
      bolt_pose(loose, "bolt-loose", 1.5 * clearance);
    else if (u01(rng) < 0.5)
      resting(u01(rng) < 0.7 ? duck : box, "gltf");
    else
      approach(u01(rng) < 0.7 ? duck : box, "gltf");
  }
  return ps;
}

// ---- scripted drags (scaling, latency, task benchmarks) ----

// look_at and pixel_of: src/core/scenarios.h.

struct DragResult {
  bool refused = false;  // the session refused to start (error says why)
  std::string error;
  double begin_ms = 0;
  std::vector<DragStep> steps;
  // Where the path's last step was cut by the work budget (DragStep::cut), the steps of its
  // catch-up (DragSession::catch_up), after the path and not in `steps`, and the slowest of them.
  int catch_up_steps = 0;
  double catch_up_max_ms = 0.0;
  glm::dvec3 final_translation{0.0};  // the part's world translation at release (after catching up)
};

// Press at path[0], `between` interpolated events plus one at each further point, release.
// The scene is not changed. Errors at begin are returned (refused), not thrown.
// clearance: with the live clearance readout (DragOptions::clearance).
inline DragResult run_drag(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& cam,
                           const Viewport& vp, const std::vector<glm::dvec2>& path, const std::string& technique,
                           CollisionCheck collision = CollisionCheck::Exact, int between = 0, bool clearance = false) {
  DragResult r;
  DragOptions o;
  o.technique = parse_technique(technique);
  o.collision = collision;
  o.clearance = clearance;
  std::unique_ptr<DragSession> s;
  try {
    s = std::make_unique<DragSession>(scene, renderer, part, cam, vp, path.at(0), o);
  } catch (const std::exception& e) {
    r.refused = true;
    r.error = e.what();
    return r;
  }
  r.begin_ms = s->begin_ms();
  if (env_int("OFS_BENCH_TRACE", 0))
    for (const glm::dvec2& p : path) std::fprintf(stderr, "path pixel %.1f,%.1f\n", p.x, p.y);
  for (std::size_t i = 1; i < path.size(); ++i)
    for (int k = 1; k <= between + 1; ++k) {
      const glm::dvec2 p = glm::round(path[i - 1] + (path[i] - path[i - 1]) * (double(k) / (between + 1)));
      r.steps.push_back(s->update(p));
      // OFS_BENCH_TRACE=1: one line per step on stderr (total ms, mode, moves, the translation since
      // the press, in full): which steps cost, and whether a change kept every step's pose.
      if (env_int("OFS_BENCH_TRACE", 0))
        std::fprintf(stderr,
                     "step %zu: %.3f ms  render %.3f surface %.3f move %.3f check %.3f clearance %.3f (%s %.3g)  "
                     "classify %llu toi %llu pairs %llu slow %llu nodes %llu  [%s]  t %.17g %.17g %.17g\n",
                     r.steps.size(), r.steps.back().timings.total_ms, r.steps.back().timings.back_render_ms,
                     r.steps.back().timings.surface_ms, r.steps.back().timings.move_ms, r.steps.back().timings.check_ms,
                     r.steps.back().timings.clearance_ms, to_string(r.steps.back().relation),
                     r.steps.back().clearance ? r.steps.back().clearance->distance : -1.0,
                     (unsigned long long)r.steps.back().queries.classify,
                     (unsigned long long)r.steps.back().queries.toi, (unsigned long long)r.steps.back().queries.pairs,
                     (unsigned long long)r.steps.back().queries.slow_pairs,
                     (unsigned long long)r.steps.back().queries.nodes, moves_text(r.steps.back().moves).c_str(),
                     r.steps.back().translation.x, r.steps.back().translation.y, r.steps.back().translation.z);
    }
  for (const DragStep& more : s->catch_up()) {
    ++r.catch_up_steps;
    r.catch_up_max_ms = std::max(r.catch_up_max_ms, more.timings.total_ms);
  }
  r.final_translation = s->part_translation();
  if (env_int("OFS_BENCH_TRACE", 0)) {
    const std::vector<std::size_t> others = scene.other_parts(part);
    ExactStatic st(scene, others);
    st.set_tolerance(s->tolerance());
    ExactMover mv(scene.parts[part]);
    for (const PartContact& c : part_contacts(mv, r.final_translation, st))
      std::fprintf(stderr, "final contact: %s %s depth %g\n", scene.parts[c.scene_part].name.c_str(),
                   to_string(c.relation), c.depth);
  }
  return r;
}

// Whether each step moved the part: its translation (since the press) differs from the previous
// step's, the first step's from the press pose (zero). drag_starts: indices into `steps` where a
// further drag begins (steps of several drags in one list), compared with zero too.
inline std::vector<bool> moved_flags(const std::vector<DragStep>& steps,
                                     const std::vector<std::size_t>& drag_starts = {}) {
  std::vector<bool> moved(steps.size(), false);
  glm::dvec3 prev(0.0);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (std::find(drag_starts.begin(), drag_starts.end(), i) != drag_starts.end()) prev = glm::dvec3(0.0);
    moved[i] = steps[i].translation != prev;
    prev = steps[i].translation;
  }
  return moved;
}

// Sets step-latency counters on a benchmark: median / p95 / p99 / max of total_ms and the
// breakdown medians over every step; the same over the steps that moved the part only
// (moved_steps, moved_median_ms, moved_p95_ms, moved_p99_ms, moved_max_ms; the times are left
// out when no step moved, so that a report cannot read a drag that went nowhere as fast); and
// every step's time and whether it moved (step_ms_NNN, step_moved_NNN, NNN = the step's index,
// zero-padded to at least 3 digits), from which the report draws its histograms.
// drag_starts: see moved_flags.
inline void step_counters(benchmark::State& st, const std::vector<DragStep>& steps, const std::string& prefix = "",
                          const std::vector<std::size_t>& drag_starts = {}) {
  std::vector<double> total, back, surf, move, check, clear, moved_total;
  const std::vector<bool> moved = moved_flags(steps, drag_starts);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const DragStep& s = steps[i];
    total.push_back(s.timings.total_ms);
    back.push_back(s.timings.back_render_ms);
    surf.push_back(s.timings.surface_ms);
    move.push_back(s.timings.move_ms);
    check.push_back(s.timings.check_ms);
    clear.push_back(s.timings.clearance_ms);
    if (moved[i]) moved_total.push_back(s.timings.total_ms);
  }
  st.counters[prefix + "steps"] = double(steps.size());
  st.counters[prefix + "step_median_ms"] = steps.empty() ? 0 : median(total);
  st.counters[prefix + "step_p95_ms"] = steps.empty() ? 0 : quantile(total, 0.95);
  st.counters[prefix + "step_p99_ms"] = steps.empty() ? 0 : quantile(total, 0.99);
  st.counters[prefix + "step_max_ms"] = steps.empty() ? 0 : *std::max_element(total.begin(), total.end());
  st.counters[prefix + "back_render_ms"] = steps.empty() ? 0 : median(back);
  st.counters[prefix + "surface_ms"] = steps.empty() ? 0 : median(surf);
  st.counters[prefix + "move_ms"] = steps.empty() ? 0 : median(move);
  st.counters[prefix + "check_ms"] = steps.empty() ? 0 : median(check);
  if (!clear.empty() && *std::max_element(clear.begin(), clear.end()) > 0.0)
    st.counters[prefix + "clearance_ms"] = median(clear);  // the readout's own time (DragOptions::clearance)
  st.counters[prefix + "moved_steps"] = double(moved_total.size());
  // Steps whose guidance the work budget cut (DragOptions::step_work_budget): the part was left
  // short of where the guidance goes, to go on at the next update.
  st.counters[prefix + "cut_steps"] =
      double(std::count_if(steps.begin(), steps.end(), [](const DragStep& s) { return s.cut; }));
  if (!moved_total.empty()) {
    st.counters[prefix + "moved_median_ms"] = median(moved_total);
    st.counters[prefix + "moved_p95_ms"] = quantile(moved_total, 0.95);
    st.counters[prefix + "moved_p99_ms"] = quantile(moved_total, 0.99);
    st.counters[prefix + "moved_max_ms"] = *std::max_element(moved_total.begin(), moved_total.end());
  }
  const std::size_t width = std::max<std::size_t>(3, std::to_string(steps.empty() ? 0 : steps.size() - 1).size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    std::string idx = std::to_string(i);
    idx.insert(0, width - idx.size(), '0');
    st.counters[prefix + "step_ms_" + idx] = steps[i].timings.total_ms;
    st.counters[prefix + "step_moved_" + idx] = moved[i] ? 1 : 0;
  }
}

// The whole-scene box pre-check of the exact check (geometry/exact/classify.cpp: the mover's
// world box, padded by 1e-12 of the coordinates' scale, against the static set's box), for
// timing other checks behind the same test: false when the closed boxes are apart, so that
// nothing can touch. lo/hi: the mover's box at rest (translation not applied); slo/shi: the
// static side's world box.
struct Box3 {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box3& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  Box3 shifted(const glm::dvec3& t) const { return {lo + t, hi + t}; }
  double scale() const {
    return std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x), std::abs(hi.y), std::abs(hi.z)});
  }
};
inline bool box_precheck_meets(const Box3& mover_rest, double mover_scale, const glm::dvec3& t, const Box3& statics,
                               double statics_scale) {
  const double at = std::max({std::abs(t.x), std::abs(t.y), std::abs(t.z)});
  const double pad = 1e-12 * std::max(mover_scale + at, statics_scale) + 1e-300;
  const Box3 m = mover_rest.shifted(t);
  for (int k = 0; k < 3; ++k)
    if (m.lo[k] - pad > statics.hi[k] || statics.lo[k] > m.hi[k] + pad) return false;
  return true;
}

#if OFS_HAVE_FCL
// FCL 0.7 (OBBRSS BVHs) for every part of a scene, each a collision object made once (as the
// exact structures are): statics at their translations, the mover's transform set per query.
// A query collides the mover with each static part in turn (stopping at the first collision):
// on the realistic pose set that layout is FCL's faster one (against one merged BVH over the
// statics, OFS_BENCH_FCL_LAYOUT=merged: slower at the median, the same at p95), so the default
// does not favour the exact check.
struct FclScene {
  std::vector<std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>> models;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> placed;  // part i at its translation
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> moving;  // part i, moved per query
  std::vector<Box3> rest;                                      // part i's vertices at rest (translation not applied)
  std::vector<Box3> world;                                     // ... at its translation
  explicit FclScene(const Scene& s) {
    for (const Part& p : s.parts) {
      parts_.push_back(&p);
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> v;
      Box3 r, w;
      for (const auto& x : p.world_vertices_at_rest()) {
        v.emplace_back(x.x, x.y, x.z);
        r.add(x);
        w.add(x + p.translation);
      }
      std::vector<fcl::Triangle> tr;
      for (const auto& t : p.mesh.triangles) tr.emplace_back(t.x, t.y, t.z);
      m->beginModel(int(tr.size()), int(v.size()));
      m->addSubModel(v, tr);
      m->endModel();
      models.push_back(m);
      fcl::Transform3d ts = fcl::Transform3d::Identity();
      ts.translation() = fcl::Vector3d(p.translation.x, p.translation.y, p.translation.z);
      placed.push_back(std::make_unique<fcl::CollisionObjectd>(m, ts));
      moving.push_back(std::make_unique<fcl::CollisionObjectd>(m, fcl::Transform3d::Identity()));
      rest.push_back(r);
      world.push_back(w);
    }
  }
  // A query's fixed side, prepared once (as ExactStatic is): the statics, their world box, and
  // (OFS_BENCH_FCL_LAYOUT=merged) one BVH over all their triangles at their translations.
  struct Query {
    std::size_t part = 0;
    std::vector<std::size_t> statics;
    Box3 statics_box;
    double mover_scale = 0, statics_scale = 0;
    std::unique_ptr<fcl::CollisionObjectd> merged;
  };
  Query query(std::size_t part, const std::vector<std::size_t>& statics) const {
    Query q;
    q.part = part;
    q.statics = statics;
    for (std::size_t i : statics) q.statics_box.add(world[i]);
    q.mover_scale = rest[part].scale();
    q.statics_scale = q.statics_box.scale();
    const char* layout = std::getenv("OFS_BENCH_FCL_LAYOUT");
    if (layout && std::string(layout) == "merged") {
      auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> v;
      std::vector<fcl::Triangle> tr;
      for (std::size_t i : statics) {
        const Part& p = *parts_[i];
        const std::size_t base = v.size();
        for (const auto& x : p.world_vertices_at_rest()) {
          const glm::dvec3 w = x + p.translation;
          v.emplace_back(w.x, w.y, w.z);
        }
        for (const auto& t : p.mesh.triangles) tr.emplace_back(base + t.x, base + t.y, base + t.z);
      }
      m->beginModel(int(tr.size()), int(v.size()));
      m->addSubModel(v, tr);
      m->endModel();
      q.merged = std::make_unique<fcl::CollisionObjectd>(m, fcl::Transform3d::Identity());
    }
    return q;
  }
  // Counts of the pre-check's early answers (a box apart) over this scene's queries.
  std::size_t precheck_exits = 0;
  // fcl::collide of the mover at t against each static part; with `precheck`, first the exact
  // check's whole-scene box pre-check (box_precheck_meets), so that both are timed alike.
  bool collide(const Query& q, const glm::dvec3& t, bool precheck = true) {
    if (precheck && !box_precheck_meets(rest[q.part], q.mover_scale, t, q.statics_box, q.statics_scale)) {
      ++precheck_exits;
      return false;
    }
    fcl::Transform3d tm = fcl::Transform3d::Identity();
    tm.translation() = fcl::Vector3d(t.x, t.y, t.z);
    fcl::CollisionObjectd& mo = *moving[q.part];
    mo.setTransform(tm);
    mo.computeAABB();
    if (q.merged) {
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      return fcl::collide(&mo, q.merged.get(), req, res) > 0 || res.isCollision();
    }
    for (std::size_t i : q.statics) {
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(&mo, placed[i].get(), req, res) > 0 || res.isCollision()) return true;
    }
    return false;
  }

 private:
  std::vector<const Part*> parts_;
};
#endif

}  // namespace ofs::bench

// Task level: the paper's scenarios (Figures 1, 2, 3, 5), the tight-fit bolt from three views
// and the chair-assembly task (Figure 8: the post onto the base's column, then the seat onto
// the post) replayed through DragSession with every technique x collision check, at 800x600.
// For each: completed (1 if the part reached the scenario's target pose, 0 if not), the
// number of steps whose exact classification was Penetrating, and the time per step.
// Only `ofs` consults the collision check; the other techniques give the same poses with either
// check (they are run anyway, so that the table is complete). A session that refuses the check
// is reported as an error. Environment: OFS_BENCH_BETWEEN (interpolated events between path
// points, default 30; quick 1; quick mode also runs only
// four scenarios with ofs and visible).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <string>

#include "bench_common.h"

using namespace ofs;
using namespace ofs::bench;

namespace {

const Viewport kVp{800, 600};

struct Scenario {
  std::string name;
  std::function<Scene()> scene;
  std::string part;
  std::function<Camera(const Scene&)> camera;
  std::function<std::vector<glm::dvec3>(const Scene&)> path_world;  // press point, then targets for the grab point
  // Did the part (world translation t, last exact relation) reach the target?
  std::function<bool(const Scene&, std::size_t, const glm::dvec3&, Relation)> done;
  double down_px = 0;  // then move the cursor this far down on screen (the oblique bolt views)
};

Bounds bounds_at(const Scene& s, std::size_t part, const glm::dvec3& t) {
  Scene c = s;
  c.parts[part].translation = t;
  return c.part_bounds(part);
}

// The bolt views of tests/test_drag_bolt.cpp: `tilt_deg` off the hole's axis, toward +z.
Camera bolt_camera(double tilt_deg) {
  using namespace builtin;
  const double t = glm::radians(tilt_deg), dist = 0.16;
  Camera c = look({0.0, kPlateThickness + dist * std::cos(t), dist * std::sin(t)}, {0.0, kPlateThickness, 0.0}, 30.0);
  if (tilt_deg == 0.0) c.up = {0, 0, -1};
  return c;
}

std::vector<Scenario> scenarios() {
  using namespace builtin;
  std::vector<Scenario> v;
  const double s04 = snap_to_grid(0.4), s08 = snap_to_grid(0.8);
  v.push_back({"fig1-blocks", [] { return make_builtin_scene("blocks"); }, "P",
               [](const Scene&) { return look({2.4, 6.4, 4.8}, {0.0, 0.6, 0.0}, 25.0); },
               [](const Scene&) { return std::vector<glm::dvec3>{{0.4, 1.0, 0.2}, {-0.45, 1.0, 0.2}}; },
               [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == s04 - s08 && r == Relation::Contact;
               }});
  v.push_back({"fig2-blocks-slide", [] { return make_builtin_scene("blocks"); }, "P",
               [](const Scene&) { return look({0, 3, 3}, {0, 0.6, 0}); },
               [](const Scene&) { return std::vector<glm::dvec3>{{0.4, 1.2, 0.0}, {-0.6, 1.2, 0.0}}; },
               [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == s04 - s08 && r == Relation::Contact;
               }});
  v.push_back({"fig3-chair-under-table", [] { return make_builtin_scene("chair-table"); }, "chair",
               [](const Scene&) { return look({0.0, 3.3, 2.1}, {0.0, 0.35, 0.0}); },
               [](const Scene& s) {
                 const double z = s.parts[s.part_index("chair")].transform[3].z + 0.21;
                 return std::vector<glm::dvec3>{{0.0, 0.6, z}, {0.0, 0.6, z - 0.95}};
               },
               [](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 const Bounds c = bounds_at(s, p, t), tb = s.part_bounds(s.part_index("table"));
                 return t.y == 0.0 && r == Relation::Contact && c.min.x >= tb.min.x && c.max.x <= tb.max.x &&
                        c.min.z >= tb.min.z && c.max.z <= tb.max.z && c.max.y < snap_to_grid(0.72);
               }});
  v.push_back({"fig5-step", [] { return make_builtin_scene("step"); }, "T",
               [](const Scene& s) { return s.cameras.at(0); },
               [](const Scene&) { return std::vector<glm::dvec3>{{-0.8, 0.4, 0.0}, {0.4, 0.4, 0.0}}; },
               [](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                 return t.y == snap_to_grid(0.3) && r == Relation::Contact;
               }});
  for (double tilt : {0.0, 35.0, 60.0}) {
    const glm::dvec3 seated{kHoleX - kBoltStartX, -kShaftLength, kHoleZ - kBoltStartZ};
    const double head_top = kBoltStartY + kShaftLength + kHeadHeight;
    v.push_back({"bolt-" + std::to_string(int(tilt)) + "deg", [] { return make_builtin_scene("bolt-plate"); }, "bolt",
                 [tilt](const Scene&) { return bolt_camera(tilt); },
                 [=](const Scene&) {
                   // Press on the head's top, bring it over the hole, then (oblique) down on screen.
                   return std::vector<glm::dvec3>{{kBoltStartX, head_top, kBoltStartZ}, {kHoleX, head_top, kHoleZ}};
                 },
                 [=](const Scene&, std::size_t, const glm::dvec3& t, Relation r) {
                   return glm::length(t - seated) <= 1e-9 && r == Relation::Contact;
                 },
                 tilt == 0.0 ? 0.0 : 160.0});
  }
  // Chair assembly: the post onto the base's column; then (post placed) the seat onto the post.
  auto post_target = [](const Scene& s) {
    const std::size_t p = s.part_index("post");
    const Bounds pb = s.part_bounds(p), base = s.part_bounds(s.part_index("base"));
    return glm::dvec3(base.center().x - pb.center().x, base.max.y - pb.min.y, base.center().z - pb.center().z);
  };
  auto on_top_of = [](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r, const Bounds& below) {
    const Bounds b = bounds_at(s, p, t);
    const double dx = b.center().x - below.center().x, dz = b.center().z - below.center().z;
    return r == Relation::Contact && b.min.y == below.max.y && std::sqrt(dx * dx + dz * dz) <= 0.005;
  };
  v.push_back({"assembly-post-onto-base", [] { return make_builtin_scene("chair-assembly"); }, "post",
               [](const Scene& s) { return s.cameras.at(0); },
               [=](const Scene& s) {
                 const Bounds pb = s.part_bounds(s.part_index("post"));
                 const glm::dvec3 top{pb.center().x, pb.max.y, pb.center().z};
                 return std::vector<glm::dvec3>{top, top + post_target(s)};
               },
               [=](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 return on_top_of(s, p, t, r, s.part_bounds(s.part_index("base")));
               }});
  v.push_back({"assembly-seat-onto-post",
               [=] {
                 Scene s = make_builtin_scene("chair-assembly");
                 s.parts[s.part_index("post")].translation = post_target(s);
                 return s;
               },
               "seat", [](const Scene& s) { return s.cameras.at(0); },
               [](const Scene& s) {
                 const Bounds sb = s.part_bounds(s.part_index("seat")), pb = s.part_bounds(s.part_index("post"));
                 const glm::dvec3 top{sb.center().x, sb.max.y, sb.center().z};
                 const glm::dvec3 goal{pb.center().x, pb.max.y + (sb.max.y - sb.min.y), pb.center().z};
                 return std::vector<glm::dvec3>{top, goal};
               },
               [=](const Scene& s, std::size_t p, const glm::dvec3& t, Relation r) {
                 return on_top_of(s, p, t, r, s.part_bounds(s.part_index("post")));
               }});
  return v;
}

void run(benchmark::State& st, const Scenario& sc, const std::string& technique, CollisionCheck check) {
  GlContext::shared_headless();
  const Scene scene = sc.scene();
  Renderer renderer(scene);
  const Camera cam = sc.camera(scene);
  std::vector<glm::dvec2> path;
  for (const glm::dvec3& w : sc.path_world(scene)) path.push_back(pixel_of(cam, kVp, w));
  if (sc.down_px > 0) path.push_back(path.back() + glm::dvec2(0, sc.down_px));
  const std::size_t part = scene.part_index(sc.part);
  const int between = env_int("OFS_BENCH_BETWEEN", quick() ? 1 : 30);
  DragResult r;
  for (auto _ : st) r = run_drag(scene, renderer, part, cam, kVp, path, technique, check, between);
  if (r.refused) {
    st.SkipWithError(r.error.c_str());
    return;
  }
  int pen = 0;
  double sum = 0;
  for (const DragStep& s : r.steps) pen += s.relation == Relation::Penetrating, sum += s.timings.total_ms;
  const Relation last = r.steps.empty() ? Relation::Separate : r.steps.back().relation;
  st.counters["completed"] = sc.done(scene, part, r.final_translation, last) ? 1 : 0;
  st.counters["penetrating_steps"] = pen;
  st.counters["mean_step_ms"] = r.steps.empty() ? 0 : sum / double(r.steps.size());
  step_counters(st, r.steps);
}

}  // namespace

int main(int argc, char** argv) {
  strip_quick_flag(argc, argv);
  benchmark::Initialize(&argc, argv);
  add_context();
  static const std::vector<Scenario> all = scenarios();
  // Quick mode: four scenarios, two techniques (enough to keep the program working in CI).
  const std::vector<std::string> quick_scenarios{"fig2-blocks-slide", "fig5-step", "bolt-35deg", "assembly-post-onto-base"};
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

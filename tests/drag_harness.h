// Test helpers for scripted drags through the DragSession API (headless GL, shared context).
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "geometry/builtin/scenes.h"
#include "geometry/exact/exact.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "src/core/drag_session.h"
#include "src/core/scenarios.h"

namespace ofs::testing {

struct DragRun {
  std::vector<DragStep> steps;
  // Where the last step was cut by the work budget (DragStep::cut), its catch-up
  // (DragSession::catch_up), as the viewer runs it before the release. Not in `steps`.
  std::vector<DragStep> catch_up;
  glm::dvec3 final_translation{0.0};  // the part's world pose translation at release
  glm::dvec3 grab{0.0};
};

// Press at path[0], one update per further point (plus `between` interpolated events between
// consecutive points), release; the scene is left unchanged unless `commit`.
// The same with the drag's options given (technique, keep-clearance, ...).
inline DragRun drag_with(Scene& scene, const std::string& part, const Camera& cam, const Viewport& vp,
                         const std::vector<glm::dvec2>& path, const DragOptions& o, int between = 0,
                         bool commit = false) {
  GlContext::shared_headless();
  Renderer renderer(scene);
  const std::string technique = o.technique.name();
  DragSession s(scene, renderer, scene.part_index(part), cam, vp, path.at(0), o);
  DragRun run;
  run.grab = s.grab_point_at_press();
  for (std::size_t i = 1; i < path.size(); ++i)
    for (int k = 1; k <= between + 1; ++k) {
      glm::dvec2 p = glm::round(path[i - 1] + (path[i] - path[i - 1]) * (double(k) / (between + 1)));
      run.steps.push_back(s.update(p));
      if (std::getenv("OFS_TEST_VERBOSE")) {
        const DragStep& st = run.steps.back();
        std::printf("  %s px (%g,%g) t (%.17g,%.17g,%.17g) %s face %d %s [%s] %.2f ms work %llu\n", technique.c_str(),
                    p.x, p.y, st.translation.x, st.translation.y, st.translation.z, to_string(st.mode),
                    st.surface_face ? int(*st.surface_face) : -1, to_string(st.relation), moves_text(st.moves).c_str(),
                    st.timings.total_ms, (unsigned long long)st.queries.work());
      }
    }
  run.catch_up = s.catch_up();
  if (std::getenv("OFS_TEST_VERBOSE"))
    for (const DragStep& st : run.catch_up)
      std::printf("  catch-up t (%.17g,%.17g,%.17g) %s [%s] %.2f ms work %llu\n", st.translation.x, st.translation.y,
                  st.translation.z, to_string(st.relation), moves_text(st.moves).c_str(), st.timings.total_ms,
                  (unsigned long long)st.queries.work());
  run.final_translation = s.part_translation();
  if (commit) s.commit(scene);
  return run;
}

// Every step of a run: the path's, then the catch-up's.
inline std::vector<DragStep> all_steps(const DragRun& run) {
  std::vector<DragStep> v = run.steps;
  v.insert(v.end(), run.catch_up.begin(), run.catch_up.end());
  return v;
}

inline DragRun drag(Scene& scene, const std::string& part, const Camera& cam, const Viewport& vp,
                    const std::vector<glm::dvec2>& path, const std::string& technique = "ofs", int between = 0,
                    bool commit = false) {
  DragOptions o;
  o.technique = parse_technique(technique);
  return drag_with(scene, part, cam, vp, path, o, between, commit);
}

// The exact relation of part `name` at world translation t against all other parts.
inline Relation relation_of(const Scene& scene, const std::string& name, const glm::dvec3& t) {
  const std::size_t i = scene.part_index(name);
  return classify(ExactMover(scene.parts[i]), t, ExactStatic(scene, scene.other_parts(i)));
}

}  // namespace ofs::testing

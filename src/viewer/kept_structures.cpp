// The exact structures the viewer keeps between presses: each part's own, and the moving
// structures of recent presses.
#include "src/viewer/kept_structures.h"

#include <algorithm>

namespace ofs::viewer {

namespace {

// What a press's moving structure is made from (App::KeptMover): the part, the riders, their
// transforms and the riders' offsets from the part.
std::vector<double> mover_key(const App& app, std::size_t part, const std::vector<std::size_t>& riders) {
  const Part& base = app.scene.parts[part];
  std::vector<double> key;
  auto add = [&](std::size_t i) {
    const Part& p = app.scene.parts[i];
    key.push_back(double(i));
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) key.push_back(p.transform[c][r]);
    for (int k = 0; k < 3; ++k) key.push_back(p.translation[k] - base.translation[k]);
  };
  add(part);
  for (std::size_t r : riders) add(r);
  return key;
}

}  // namespace

std::shared_ptr<const ExactMover> kept_mover(const App& app, std::size_t part, const std::vector<std::size_t>& riders) {
  const std::vector<double> key = mover_key(app, part, riders);
  for (const App::KeptMover& k : app.kept_movers)
    if (k.key == key) return k.mover;
  return nullptr;
}

void keep_mover(App& app, std::size_t part, const std::vector<std::size_t>& riders, const DragSession& session) {
  if (app.triangles > App::kKeptPartTriangles || !session.exact_mover()) return;
  std::vector<double> key = mover_key(app, part, riders);
  auto& kept = app.kept_movers;
  kept.erase(std::remove_if(kept.begin(), kept.end(), [&](const App::KeptMover& k) { return k.key == key; }),
             kept.end());
  kept.push_back({std::move(key), session.exact_mover()});
  // At most kKeptMovers, and kKeptPartTriangles in all (the oldest go first).
  auto total = [&] {
    std::size_t n = 0;
    for (const App::KeptMover& k : kept) n += k.mover->triangle_count();
    return n;
  };
  while (kept.size() > App::kKeptMovers || (kept.size() > 1 && total() > App::kKeptPartTriangles))
    kept.erase(kept.begin());
}

ExactStatic* kept_part_alone(App& app, std::size_t part) {
  if (part >= app.part_alone.size()) return nullptr;
  const Part& p = app.scene.parts[part];
  if (!(app.part_alone[part].at == PartPose{p.translation, p.transform})) return nullptr;
  return app.part_alone[part].structure.get();
}

void keep_part_structures(App& app, std::size_t budget) {
  if (!app.has_scene || app.drag) return;
  if (app.triangles > App::kKeptPartTriangles) {
    app.part_alone.clear();
    return;
  }
  app.part_alone.resize(app.scene.parts.size());
  std::size_t made = 0;
  for (std::size_t i = 0; i < app.part_alone.size() && (budget == 0 || made < budget); ++i) {
    const Part& p = app.scene.parts[i];
    App::PartAlone& kept = app.part_alone[i];
    const PartPose now{p.translation, p.transform};
    if (kept.at == now) continue;
    kept.structure.reset();
    kept.at = now;
    if (p.mesh.triangles.empty()) continue;
    try {
      kept.structure = std::make_unique<ExactStatic>(app.scene, std::vector<std::size_t>{i});
      ++made;
    } catch (const std::exception&) {
      // An optimization only: the press builds it (and reports what fails).
    }
  }
}

}  // namespace ofs::viewer

// Exact core benchmarks: classify and time_of_impact (FirstTouch, and FirstPenetration slides
// from a resting contact) for a ~10k-triangle mover against a ~100k-triangle scene near
// contact (gap 1e-3, gap 0, penetration 1e-3) and for builtin:lounge;
// the same poses through FCL 0.7 collide() (OBBRSS) with its misclassification count; and the
// structure build time at grab for 10k / 100k / 1M triangles.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

#include "geometry/builtin_scenes.h"
#include "geometry/exact.h"
#include "geometry/mesh_topology.h"

#if __has_include(<fcl/fcl.h>)
#include <fcl/fcl.h>
#define OFS_FCL 1
#endif

using namespace ofs;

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
  face(lo, Y, X);                  // -z
  face(lo + Z, X, Y);              // +z
  face(lo, X, Z);                  // -y
  face(lo + Y, Z, X);              // +y
  face(lo, Z, Y);                  // -x
  face(lo + X, Y, Z);              // +x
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
    std::printf("near scene: static %zu triangles (closed %d), mover %zu (closed %d)\n",
                n.st->triangle_count(), int(n.scene.parts[0].info.closed), n.mv->triangle_count(),
                int(n.scene.parts[1].info.closed));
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
  for (auto _ : state) benchmark::DoNotOptimize(r = classify(*n.mv, t, *n.st));
  state.SetLabel(to_string(r));
}
BENCHMARK(BM_Classify)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_Toi(benchmark::State& state) {
  Near& n = near_scene();
  const glm::dvec3 t0 = kLateral + glm::dvec3(0, kPoses[state.range(0)], 0);
  Impact imp;
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*n.mv, t0, {0, -1, 0}, -0.01, 0.01, *n.st));
  state.SetLabel(std::string(imp.hit ? "hit " : "miss ") + to_string(imp.relation));
}
BENCHMARK(BM_Toi)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The drag's pattern: resting in contact, slide along the floor until something would be
// penetrated (FirstPenetration): every resting pair touches at s = 0 and must be told from a
// crossing. Arg: 0 along +x (nothing met: the box slides off the slab's far edge), 1 obliquely
// down into the slab (penetrates at once: s = 0).
void BM_ToiPenetration(benchmark::State& state) {
  Near& n = near_scene();
  const glm::dvec3 d = state.range(0) == 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(1, -0.25, 0.5);
  Impact imp;
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*n.mv, kLateral, d, 0.0, 0.5, *n.st,
                                                  ImpactUntil::FirstPenetration));
  state.SetLabel(std::string(imp.hit ? "hit s=" + std::to_string(imp.s) + " " : "miss ") + to_string(imp.relation));
}
BENCHMARK(BM_ToiPenetration)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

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
  for (auto _ : state) benchmark::DoNotOptimize(r = classify(*l.mv, t, *l.st));
  state.SetLabel(to_string(r));
}
BENCHMARK(BM_LoungeClassify)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_LoungeToi(benchmark::State& state) {
  Lounge& l = lounge();
  const glm::dvec3 t0 = l.scene.parts[l.mover].translation + glm::dvec3(0, 1e-3, 0);
  Impact imp;
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*l.mv, t0, {0, -1, 0}, 0.0, 0.01, *l.st));
  state.SetLabel(std::string(imp.hit ? "hit " : "miss ") + to_string(imp.relation));
}
BENCHMARK(BM_LoungeToi)->Unit(benchmark::kMicrosecond);

// The seat cushion resting on the frame, slid along the frame (FirstPenetration, as the
// drag's guided slide; it rests on the frame and touches the backrest's foot and both
// armrest tubes): Arg 0 forward along the armrests (+z), 1 forward and up a little.
void BM_LoungeToiPenetration(benchmark::State& state) {
  Lounge& l = lounge();
  const glm::dvec3 t0 = l.scene.parts[l.mover].translation;
  const glm::dvec3 d = state.range(0) == 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 0.05, 1);
  Impact imp;
  for (auto _ : state)
    benchmark::DoNotOptimize(imp = time_of_impact(*l.mv, t0, d, 0.0, 0.5, *l.st, ImpactUntil::FirstPenetration));
  state.SetLabel(std::string(imp.hit ? "hit s=" + std::to_string(imp.s) + " " : "miss ") + to_string(imp.relation));
}
BENCHMARK(BM_LoungeToiPenetration)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_BuildStatic(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Scene s;
  s.parts.push_back(part("floor", grid_box({-1, -0.2, -1}, {1, 0, 1}, n)));
  s.finalize();
  for (auto _ : state) {
    ExactStatic st(s, {0});
    benchmark::DoNotOptimize(st.triangle_count());
  }
  state.SetLabel(std::to_string(12 * n * n) + " triangles");
}
// 12 n^2 triangles: n = 29 -> 10k, 91 -> 99k, 289 -> 1.0M.
BENCHMARK(BM_BuildStatic)->Arg(29)->Arg(91)->Arg(289)->Unit(benchmark::kMillisecond);

#ifdef OFS_FCL
using FclModel = fcl::BVHModel<fcl::OBBRSSd>;
std::shared_ptr<FclModel> fcl_model(const Part& p) {
  auto m = std::make_shared<FclModel>();
  std::vector<fcl::Vector3d> v;
  for (const auto& x : p.world_vertices_at_rest()) v.emplace_back(x.x, x.y, x.z);
  std::vector<fcl::Triangle> t;
  for (const auto& x : p.mesh.triangles) t.emplace_back(x.x, x.y, x.z);
  m->beginModel();
  m->addSubModel(v, t);
  m->endModel();
  return m;
}

struct FclPair {
  std::unique_ptr<fcl::CollisionObjectd> st, mv;
};
FclPair fcl_pair(const Scene& s, std::size_t mover, const std::vector<std::size_t>& stat) {
  // One static model of the listed parts (all at their translations).
  auto m = std::make_shared<FclModel>();
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  for (std::size_t pi : stat) {
    const Part& p = s.parts[pi];
    const std::size_t base = v.size();
    for (std::size_t i = 0; i < p.mesh.vertices.size(); ++i) {
      const glm::dvec3 x = p.world_vertex(i);
      v.emplace_back(x.x, x.y, x.z);
    }
    for (const auto& x : p.mesh.triangles) t.emplace_back(base + x.x, base + x.y, base + x.z);
  }
  m->beginModel();
  m->addSubModel(v, t);
  m->endModel();
  FclPair f;
  f.st = std::make_unique<fcl::CollisionObjectd>(m, fcl::Transform3d::Identity());
  f.mv = std::make_unique<fcl::CollisionObjectd>(fcl_model(s.parts[mover]), fcl::Transform3d::Identity());
  return f;
}

bool fcl_collides(FclPair& f, const glm::dvec3& t) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(t.x, t.y, t.z);
  f.mv->setTransform(tf);
  f.mv->computeAABB();
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(f.mv.get(), f.st.get(), req, res);
  return res.isCollision();
}

void BM_FclCollide(benchmark::State& state) {
  Near& n = near_scene();
  static FclPair f = fcl_pair(n.scene, 1, {0});
  const glm::dvec3 t = kLateral + glm::dvec3(0, kPoses[state.range(0)], 0);
  bool hit = false;
  for (auto _ : state) benchmark::DoNotOptimize(hit = fcl_collides(f, t));
  // Misclassified: FCL "collision" for a pose that exactly is only Contact or Separate, or no
  // collision for a Penetrating pose.
  const Relation exact = classify(*n.mv, t, *n.st);
  const bool wrong = hit != (exact == Relation::Penetrating);
  state.SetLabel(std::string(hit ? "collision" : "free") + " exact=" + to_string(exact) +
                 (wrong ? " MISCLASSIFIED" : ""));
  state.counters["misclassified"] = wrong ? 1 : 0;
}
BENCHMARK(BM_FclCollide)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_FclLoungeCollide(benchmark::State& state) {
  Lounge& l = lounge();
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < l.scene.parts.size(); ++i)
    if (i != l.mover) rest.push_back(i);
  static FclPair f = fcl_pair(l.scene, l.mover, rest);
  const glm::dvec3 t = l.scene.parts[l.mover].translation + glm::dvec3(0, kPoses[state.range(0)], 0);
  bool hit = false;
  for (auto _ : state) benchmark::DoNotOptimize(hit = fcl_collides(f, t));
  const Relation exact = classify(*l.mv, t, *l.st);
  const bool wrong = hit != (exact == Relation::Penetrating);
  state.SetLabel(std::string(hit ? "collision" : "free") + " exact=" + to_string(exact) +
                 (wrong ? " MISCLASSIFIED" : ""));
  state.counters["misclassified"] = wrong ? 1 : 0;
}
BENCHMARK(BM_FclLoungeCollide)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();

// Containment per closed shell (rule 5 of the exact core, both ways, for every closed connected
// component of either part, whether or not the part is closed as a whole) and the decided
// point-in-solid: the two-shell swallow (a box lowered over a slab with a small cube floating
// above it, in one mesh) by classify and by drags, the reverse roles, a part with an open and a
// closed shell, a hollow part (a cavity shell), parts with many shells against the Epeck
// reference, and ray parity from points whose fixed rays all pass through vertices.
#include <gtest/gtest.h>

#include "geometry/mesh_topology.h"

#include <random>

#include "drag_harness.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/internal/kernel.h"  // white box: point_in_solid (tests only; CGAL headers)
#include "test_exact_meshes.h"
#include "tests/reference/reference.h"

using namespace ofs;
using namespace ofs::test;

namespace {

Mesh merge(const std::vector<Mesh>& meshes) {
  Mesh out;
  for (const Mesh& m : meshes) {
    const unsigned base = static_cast<unsigned>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const glm::uvec3& t : m.triangles) out.triangles.push_back(t + glm::uvec3(base));
  }
  return out;
}

Mesh inverted(Mesh m) {
  for (auto& t : m.triangles) std::swap(t.y, t.z);
  return m;
}

// An open square sheet at height y, facing up.
Mesh sheet(double lo, double hi, double y) {
  Mesh m;
  m.vertices = {{lo, y, lo}, {hi, y, lo}, {hi, y, hi}, {lo, y, hi}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

const Mesh kSlab = box_mesh({-4, -0.5, -4}, {4, 0, 4});
const Mesh kCube = box_mesh({1.75, 0.25, -0.25}, {2.25, 0.75, 0.25});  // floats above the slab
const Mesh kBox = box_mesh({-1, 0, -1}, {1, 2, 1});                    // the mover: 2 x 2 x 2
const glm::dvec3 kOverCube(2, 0, 0);  // kBox at this translation rests on the slab around the cube

// classify and the Epeck reference for mover part `mover` at t against every other part.
struct Both {
  Relation core, ref;
};
Both relations(const Scene& s, std::size_t mover, const glm::dvec3& t) {
  const std::vector<std::size_t> others = all_but(s, mover);
  ExactStatic st(s, others);
  ExactMover mv(s.parts[mover]);
  return {classify(mv, t, st), reference_classify(s, mover, t, others)};
}

#define EXPECT_BOTH(s, mover, t, rel)                                                           \
  do {                                                                                          \
    const Both b_ = relations(s, mover, t);                                                     \
    EXPECT_EQ(b_.core, rel) << "core at (" << (t).x << "," << (t).y << "," << (t).z << ")";     \
    EXPECT_EQ(b_.ref, rel) << "reference at (" << (t).x << "," << (t).y << "," << (t).z << ")"; \
  } while (0)

}  // namespace

TEST(MeshShells, ComponentsAndTheirClosedness) {
  const MeshInfo two = compute_mesh_info(merge({kSlab, kCube}));
  EXPECT_TRUE(two.closed);
  ASSERT_EQ(two.shell_closed.size(), 2u);
  EXPECT_TRUE(two.shell_closed[0] && two.shell_closed[1]);
  ASSERT_EQ(two.shell.size(), 24u);
  for (int f = 0; f < 24; ++f) EXPECT_EQ(two.shell[f], f < 12 ? 0u : 1u);
  // An open sheet and a closed cube: open as a whole, one closed shell.
  const MeshInfo mixed = compute_mesh_info(merge({sheet(-4, 4, 0), kCube}));
  EXPECT_FALSE(mixed.closed);
  ASSERT_EQ(mixed.shell_closed.size(), 2u);
  EXPECT_FALSE(mixed.shell_closed[0]);
  EXPECT_TRUE(mixed.shell_closed[1]);
  // Two cubes sharing only a vertex are two shells; a split-per-face mesh (no shared indices)
  // is welded into one.
  const MeshInfo corner = compute_mesh_info(merge({box_mesh({0, 0, 0}, {1, 1, 1}), box_mesh({1, 1, 1}, {2, 2, 2})}));
  EXPECT_EQ(corner.shell_closed.size(), 2u);
  Mesh split;
  for (const glm::uvec3& t : kCube.triangles) {
    const unsigned b = static_cast<unsigned>(split.vertices.size());
    for (int k = 0; k < 3; ++k) split.vertices.push_back(kCube.vertices[t[k]]);
    split.triangles.push_back({b, b + 1, b + 2});
  }
  const MeshInfo welded = compute_mesh_info(split);
  EXPECT_EQ(welded.shell_closed.size(), 1u);
  EXPECT_TRUE(welded.closed);
  // A degenerate triangle has no shell.
  Mesh deg = kCube;
  deg.vertices.push_back({5, 5, 5});
  deg.triangles.push_back({0, 0, 8});
  const MeshInfo d = compute_mesh_info(deg);
  EXPECT_EQ(d.shell.back(), MeshInfo::kNoShell);
  EXPECT_TRUE(d.closed);
}

// Which side of a shell its other faces hide: a cube's back faces (+1), an inside-out cube's
// front faces (-1, as a cavity's shell is oriented), nothing on an open sheet, a cube with one
// face turned the other way, or a closed shell with no volume (two triangles back to back).
TEST(MeshShells, SolidSidesFollowTheOrientationAndTheVolumesSign) {
  auto sides = [](const Mesh& m) { return shell_solid_sides(m, compute_mesh_info(m)); };
  EXPECT_EQ(sides(kCube), std::vector<int>{1});
  Mesh inverted = kCube;
  for (glm::uvec3& t : inverted.triangles) std::swap(t.y, t.z);
  EXPECT_EQ(sides(inverted), std::vector<int>{-1});
  Mesh inverted_aside = inverted;
  for (glm::dvec3& v : inverted_aside.vertices) v.x += 10.0;
  EXPECT_EQ(sides(merge({sheet(-4, 4, 0), kCube, inverted_aside})), (std::vector<int>{0, 1, -1}));
  Mesh flipped = kCube;
  std::swap(flipped.triangles[3].y, flipped.triangles[3].z);
  const MeshInfo fi = compute_mesh_info(flipped);
  ASSERT_TRUE(fi.shell_closed[0]) << "still closed, only one triangle turned";
  EXPECT_EQ(shell_solid_sides(flipped, fi), std::vector<int>{0});
  Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  const MeshInfo flat_info = compute_mesh_info(flat);
  ASSERT_TRUE(flat_info.shell_closed[0]);
  EXPECT_EQ(shell_solid_sides(flat, flat_info), std::vector<int>{0});
  // Split per face (no shared indices): welded, still the cube's +1; a degenerate triangle
  // has no shell and changes nothing.
  Mesh split;
  for (const glm::uvec3& t : kCube.triangles) {
    const unsigned b = static_cast<unsigned>(split.vertices.size());
    for (int k = 0; k < 3; ++k) split.vertices.push_back(kCube.vertices[t[k]]);
    split.triangles.push_back({b, b + 1, b + 2});
  }
  split.triangles.push_back({0, 0, 1});
  EXPECT_EQ(sides(split), std::vector<int>{1});
  EXPECT_TRUE(shell_solid_sides(kCube, MeshInfo{}).empty()) << "an info of another mesh";
}

// The info of meshes appended one after the other, each welded on its own: the same as the
// appended mesh's own where the parts share no position (every field), and where they do (two
// cubes face to face, sharing a face's four corners), each keeps its own closed shell where
// welding the appended mesh makes one open, non-manifold shell of them.
bool same_info(const MeshInfo& a, const MeshInfo& b) {
  return a.closed == b.closed && a.manifold == b.manifold && a.degenerate_triangles == b.degenerate_triangles &&
         a.degenerate == b.degenerate && a.shell == b.shell && a.shell_closed == b.shell_closed;
}

TEST(MeshShells, ConcatenatedInfoIsEachPartsOwn) {
  Mesh deg = kCube;
  deg.vertices.push_back({5, 5, 5});
  deg.triangles.push_back({0, 0, 8});
  const std::vector<Mesh> parts = {kSlab, sheet(-4, 4, -3), deg, kCube};
  std::vector<MeshInfo> each;
  for (const Mesh& m : parts) each.push_back(compute_mesh_info(m));
  std::vector<const MeshInfo*> ptrs;
  for (const MeshInfo& m : each) ptrs.push_back(&m);
  // kCube and deg share positions: compare the disjoint ones first.
  EXPECT_TRUE(same_info(concatenated_mesh_info({ptrs[0], ptrs[1], ptrs[2]}),
                        compute_mesh_info(merge({kSlab, sheet(-4, 4, -3), deg}))));
  EXPECT_TRUE(same_info(concatenated_mesh_info({ptrs[0], ptrs[3]}), compute_mesh_info(merge({kSlab, kCube}))));
  const MeshInfo all_closed = concatenated_mesh_info({ptrs[0], ptrs[3]});
  EXPECT_TRUE(all_closed.closed && all_closed.manifold);
  EXPECT_FALSE(concatenated_mesh_info({ptrs[0], ptrs[1]}).closed);  // the sheet is open
  EXPECT_FALSE(concatenated_mesh_info({}).closed);
  // Face to face: welded as one mesh, the shared face's edges have four triangles.
  const Mesh a = box_mesh({0, 0, 0}, {1, 1, 1}), b = box_mesh({1, 0, 0}, {2, 1, 1});
  const MeshInfo ia = compute_mesh_info(a), ib = compute_mesh_info(b);
  const MeshInfo welded = compute_mesh_info(merge({a, b}));
  EXPECT_FALSE(welded.closed);
  ASSERT_EQ(welded.shell_closed.size(), 1u);
  const MeshInfo own = concatenated_mesh_info({&ia, &ib});
  EXPECT_TRUE(own.closed);
  ASSERT_EQ(own.shell_closed.size(), 2u);
  for (std::size_t f = 0; f < own.shell.size(); ++f) EXPECT_EQ(own.shell[f], f < a.triangles.size() ? 0u : 1u);
}

TEST(ExactShells, BoxLoweredOverASlabSwallowsTheFloatingCube) {
  Scene s = make_scene({make_part("slab+cube", merge({kSlab, kCube})), make_part("box", kBox)});
  ASSERT_TRUE(s.parts[0].info.closed);
  // Resting on the slab around the cube: touching the slab, the cube inside.
  EXPECT_BOTH(s, 1, kOverCube, Relation::Penetrating);
  // The same box on the slab away from the cube: contact.
  EXPECT_BOTH(s, 1, glm::dvec3(-1.5, 0, 0), Relation::Contact);
  // Floating around the cube, touching nothing.
  EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.125, 0), Relation::Penetrating);
  // Resting on the cube's top: contact; just above it: separate.
  EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.75, 0), Relation::Contact);
  EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.75 + 1.0 / 1024, 0), Relation::Separate);
  // Beside the cube, the box's wall flush with the cube's side: contact.
  EXPECT_BOTH(s, 1, glm::dvec3(2.25 + 1, 0, 0), Relation::Contact);
  // The cube half inside the box through its wall: crossings.
  EXPECT_BOTH(s, 1, glm::dvec3(3.0, 0, 0), Relation::Penetrating);
}

TEST(ExactShells, BoxTopCoplanarWithTheCubeTopIsPenetrating) {
  // A lower box whose top face is at the cube's top height: the cube is inside the box and
  // touches its top face from inside (faces of the same orientation overlapping with area):
  // the solids overlap (the whole cube is in the box), so Penetrating, by rule (2) here.
  const Mesh low = box_mesh({-1, 0, -1}, {1, 0.75, 1});
  Scene s = make_scene({make_part("slab+cube", merge({kSlab, kCube})), make_part("low", low)});
  EXPECT_BOTH(s, 1, kOverCube, Relation::Penetrating);
  // Lifted so that it holds only the cube's upper half: crossings.
  EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.5, 0), Relation::Penetrating);
  // On the cube's top from above: contact.
  EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.75, 0), Relation::Contact);
}

TEST(ExactShells, BothWaysTheMoverHasTwoShells) {
  // The big box is static (at x in [1, 3]); the slab with its cube moves.
  Mesh placed = kBox;
  for (auto& v : placed.vertices) v += kOverCube;
  Scene s = make_scene({make_part("box", placed), make_part("slab+cube", merge({kSlab, kCube}))});
  EXPECT_BOTH(s, 1, glm::dvec3(0.0), Relation::Penetrating);           // cube inside the box
  EXPECT_BOTH(s, 1, glm::dvec3(0, 0, 2), Relation::Contact);           // cube out, slab under the box
  EXPECT_BOTH(s, 1, glm::dvec3(0, -0.125, 0), Relation::Penetrating);  // slab off, cube still inside
  EXPECT_BOTH(s, 1, glm::dvec3(0, -1.0, 0), Relation::Separate);
}

TEST(ExactShells, APartWithAnOpenAndAClosedShell) {
  const Mesh mixed = merge({sheet(-4, 4, 0), kCube});
  ASSERT_FALSE(compute_mesh_info(mixed).closed);
  {
    Scene s = make_scene({make_part("sheet+cube", mixed), make_part("box", kBox)});
    EXPECT_BOTH(s, 1, kOverCube, Relation::Penetrating);  // on the sheet, the cube inside
    EXPECT_BOTH(s, 1, glm::dvec3(-1.5, 0, 0), Relation::Contact);
    EXPECT_BOTH(s, 1, kOverCube + glm::dvec3(0, 0.125, 0), Relation::Penetrating);
  }
  {
    // Reverse: the mixed part moves into a static box.
    Mesh placed = kBox;
    for (auto& v : placed.vertices) v += kOverCube;
    Scene s = make_scene({make_part("box", placed), make_part("sheet+cube", mixed)});
    EXPECT_BOTH(s, 1, glm::dvec3(0.0), Relation::Penetrating);
    EXPECT_BOTH(s, 1, glm::dvec3(0, 0, 2), Relation::Contact);
  }
  {
    // An open shell alone inside a closed box counts only by crossings: separate.
    Scene s = make_scene({make_part("small sheet", sheet(-0.5, 0.5, 1.0)), make_part("box", kBox)});
    EXPECT_BOTH(s, 1, glm::dvec3(0.0), Relation::Separate);
    EXPECT_BOTH(s, 1, glm::dvec3(0, 0.5, 0), Relation::Separate);  // still inside, under the top
    EXPECT_BOTH(s, 1, glm::dvec3(0, -1.0, 0), Relation::Contact);  // the sheet on the box's top
  }
}

TEST(ExactShells, ACavityShellIsOutsideTheSolid) {
  // A hollow block: outer shell outward, inner shell inward (the cavity).
  const Mesh hollow = merge({box_mesh({-2, -2, -2}, {2, 2, 2}), inverted(box_mesh({-1, -1, -1}, {1, 1, 1}))});
  ASSERT_TRUE(compute_mesh_info(hollow).closed);
  const Mesh small = box_mesh({-0.25, -0.25, -0.25}, {0.25, 0.25, 0.25});
  Scene s = make_scene({make_part("hollow", hollow), make_part("small", small)});
  EXPECT_BOTH(s, 1, glm::dvec3(0.0), Relation::Separate);           // in the cavity
  EXPECT_BOTH(s, 1, glm::dvec3(0, -0.75, 0), Relation::Contact);    // on the cavity's floor
  EXPECT_BOTH(s, 1, glm::dvec3(1.5, 0, 0), Relation::Penetrating);  // in the wall
  EXPECT_BOTH(s, 1, glm::dvec3(3.0, 0, 0), Relation::Separate);     // outside
  // Reverse roles: the hollow block moves around the small cube.
  Scene r = make_scene({make_part("small", small), make_part("hollow", hollow)});
  EXPECT_BOTH(r, 1, glm::dvec3(0.0), Relation::Separate);
  EXPECT_BOTH(r, 1, glm::dvec3(-1.5, 0, 0), Relation::Penetrating);
  EXPECT_BOTH(r, 1, glm::dvec3(-3.0, 0, 0), Relation::Separate);
}

TEST(ExactShells, ManyShellsAgreeWithTheReference) {
  // A slab with a 5 x 5 grid of small cubes floating above it (26 shells), and a mover box that
  // can swallow one cube; then the roles reversed (the mover has 26 shells).
  std::vector<Mesh> meshes{box_mesh({-3, -0.5, -3}, {3, 0, 3})};
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      meshes.push_back(box_mesh({i - 0.125, 0.125, j - 0.125}, {i + 0.125, 0.375, j + 0.125}));
  const Mesh grid = merge(meshes);
  ASSERT_EQ(compute_mesh_info(grid).shell_closed.size(), 26u);
  const Mesh cup = box_mesh({-0.375, 0, -0.375}, {0.375, 0.5, 0.375});
  Scene s = make_scene({make_part("grid", grid), make_part("cup", cup)});
  Mesh placed = cup;
  for (auto& v : placed.vertices) v += glm::dvec3(1, 0, -1);
  Scene r = make_scene({make_part("cup", placed), make_part("grid", grid)});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(-2, 2);
  const double offs[] = {0.0, 0.25, 0.3125, 0.5, 0.625};  // inside, flush, crossing, beside
  const double ys[] = {0.0, 0.0625, 0.375, -0.0625};
  int pen = 0, contact = 0;
  for (int k = 0; k < 60; ++k) {
    const glm::dvec3 t(cell(rng) + offs[rng() % 5] * (rng() % 2 ? 1 : -1), ys[rng() % 4],
                       cell(rng) + offs[rng() % 5] * (rng() % 2 ? 1 : -1));
    const Both a = relations(s, 1, t);
    EXPECT_EQ(a.core, a.ref) << "grid static, cup at (" << t.x << "," << t.y << "," << t.z << ")";
    // Reverse: the grid moves by -t + (1, 0, -1) relative to the placed cup.
    const glm::dvec3 u = glm::dvec3(1, 0, -1) - t;
    const Both b = relations(r, 1, u);
    EXPECT_EQ(b.core, b.ref) << "grid moving by (" << u.x << "," << u.y << "," << u.z << ")";
    EXPECT_EQ(a.core, b.core);
    pen += a.ref == Relation::Penetrating;
    contact += a.ref == Relation::Contact;
  }
  EXPECT_GT(pen, 5);
  EXPECT_GT(contact, 5);
  // The swallow with the slab touching, at every cell.
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) EXPECT_BOTH(s, 1, glm::dvec3(i, 0, j), Relation::Penetrating);
}

TEST(ExactShells, ManyStaticPartsWithManyShellsStayCheapAndCorrect) {
  // 64 parts of 4 shells each (a row of cubes); the mover swallows one cube of one part.
  std::vector<Part> parts;
  for (int p = 0; p < 64; ++p) {
    std::vector<Mesh> m;
    for (int c = 0; c < 4; ++c) {
      const double x = 4.0 * (p % 8) + c, z = 4.0 * (p / 8);
      m.push_back(box_mesh({x, 0, z}, {x + 0.5, 0.5, z + 0.5}));
    }
    parts.push_back(make_part("row" + std::to_string(p), merge(m)));
  }
  parts.push_back(make_part("cup", box_mesh({-0.25, -0.25, -0.25}, {0.75, 0.75, 0.75})));
  Scene s = make_scene(parts);
  const std::size_t mover = s.parts.size() - 1;
  EXPECT_BOTH(s, mover, glm::dvec3(4.0 * 3 + 2, 0, 4.0 * 5), Relation::Penetrating);
  EXPECT_BOTH(s, mover, glm::dvec3(4.0 * 3 + 2, 1.0, 4.0 * 5), Relation::Separate);
  EXPECT_BOTH(s, mover, glm::dvec3(4.0 * 3 + 2, 0.75, 4.0 * 5), Relation::Contact);
}

// ---- point_in_solid (white box) ----

namespace {

struct Solid1 {
  Scene scene;
  std::unique_ptr<ExactStatic> st;
  explicit Solid1(Mesh m) : scene(make_scene({make_part("solid", std::move(m))})) {
    st = std::make_unique<ExactStatic>(scene, std::vector<std::size_t>{0});
  }
  exact::Inside at(const glm::dvec3& p) const {
    const ExactStatic::Impl& s = exact::Access::of(*st);
    const ExactStatic::Impl::PartRec& part = s.parts[0];
    return exact::point_in_solid(&p, 1, glm::dvec3(0.0), s.set, part.first_tri, part.tri_count, part.offset, part.box,
                                 glm::dvec3(0.0));
  }
  // The exact centroid of three points.
  exact::Inside centroid(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) const {
    const ExactStatic::Impl& s = exact::Access::of(*st);
    const ExactStatic::Impl::PartRec& part = s.parts[0];
    const glm::dvec3 p[3] = {a, b, c};
    return exact::point_in_solid(p, 3, glm::dvec3(0.0), s.set, part.first_tri, part.tri_count, part.offset, part.box,
                                 glm::dvec3(0.0));
  }
};

}  // namespace

TEST(PointInSolid, RaysThroughEveryFixedDirectionHitVerticesAndAreReShot) {
  // A deformed cube whose eight corners are exactly the eight fixed ray directions of
  // geometry/exact/inside.cpp (one per octant): from the origin every fixed ray passes through a vertex
  // (undecided), so only the further directions decide it.
  const glm::dvec3 dirs[8] = {{0.5773, 0.6124, 0.5401},   {-0.4871, 0.5312, 0.6934},  {0.6601, -0.4333, 0.6131},
                              {0.5137, 0.6789, -0.5249},  {-0.6263, -0.5477, 0.5548}, {0.4409, -0.6997, -0.5622},
                              {-0.5918, 0.4522, -0.6675}, {-0.5501, -0.6015, -0.5790}};
  Mesh m = box_mesh({-1, -1, -1}, {1, 1, 1});
  for (auto& v : m.vertices)
    for (const glm::dvec3& d : dirs)
      if ((d.x > 0) == (v.x > 0) && (d.y > 0) == (v.y > 0) && (d.z > 0) == (v.z > 0)) v = d;
  ASSERT_TRUE(compute_mesh_info(m).closed);
  const Solid1 s(m);
  EXPECT_EQ(s.at({0, 0, 0}), exact::Inside::In);
  for (const glm::dvec3& d : dirs) {
    EXPECT_EQ(s.at(d), exact::Inside::Boundary);   // a vertex
    EXPECT_EQ(s.at(0.5 * d), exact::Inside::In);   // on a fixed ray, inside
    EXPECT_EQ(s.at(2.0 * d), exact::Inside::Out);  // beyond the vertex it passes
  }
  EXPECT_EQ(s.at({0, 0, 5}), exact::Inside::Out);
}

TEST(PointInSolid, PointsOnACubesDiagonalPlanesAndOnItsSurface) {
  const Solid1 s(box_mesh({0, 0, 0}, {1, 1, 1}));
  // On the diagonal planes (x = y, y = z, x = z, where the faces' diagonals and the cube's
  // edges line up with the point): inside; on the main diagonal: inside.
  for (double a : {0.125, 0.25, 0.5, 0.75, 0.875}) {
    EXPECT_EQ(s.at({a, a, a}), exact::Inside::In);
    EXPECT_EQ(s.at({a, a, 0.3}), exact::Inside::In);
    EXPECT_EQ(s.at({0.3, a, a}), exact::Inside::In);
    EXPECT_EQ(s.at({a, 1.0 - a, 0.5}), exact::Inside::In);
  }
  // On the surface: faces, a face diagonal, edges, vertices: Boundary, decided exactly.
  EXPECT_EQ(s.at({0.5, 0.5, 0.0}), exact::Inside::Boundary);
  EXPECT_EQ(s.at({0.25, 0.25, 1.0}), exact::Inside::Boundary);  // on a face's diagonal
  EXPECT_EQ(s.at({0.3, 0.0, 0.0}), exact::Inside::Boundary);    // an edge
  EXPECT_EQ(s.at({1.0, 1.0, 1.0}), exact::Inside::Boundary);    // a vertex
  EXPECT_EQ(s.at({0.0, 0.0, 0.0}), exact::Inside::Boundary);
  EXPECT_EQ(s.centroid({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), exact::Inside::Boundary);  // (1/3, 1/3, 0)
  EXPECT_EQ(s.centroid({0, 0, 0}, {1, 1, 0}, {1, 1, 1}), exact::Inside::In);        // (2/3, 2/3, 1/3)
  // Outside, on the diagonal line and beside faces.
  EXPECT_EQ(s.at({1.5, 1.5, 1.5}), exact::Inside::Out);
  EXPECT_EQ(s.at({-0.5, 0.5, 0.5}), exact::Inside::Out);
  EXPECT_EQ(s.at({0.5, 0.5, std::nextafter(1.0, 2.0)}), exact::Inside::Out);
  EXPECT_EQ(s.at({0.5, 0.5, std::nextafter(1.0, 0.0)}), exact::Inside::In);
}

TEST(PointInSolid, OneShellOfTwo) {
  // The solid of a part's closed shells is a contiguous range: the cube alone, the slab alone.
  const Solid1 s(merge({kSlab, kCube}));
  const ExactStatic::Impl& im = exact::Access::of(*s.st);
  ASSERT_EQ(im.shells.size(), 2u);
  const glm::dvec3 in_cube(2, 0.5, 0), in_slab(0, -0.25, 0);
  auto in_shell = [&](std::size_t k, const glm::dvec3& p) {
    const exact::ShellRec& sh = im.shells[k];
    return exact::point_in_solid(&p, 1, glm::dvec3(0.0), im.set, sh.first_tri, sh.tri_count, glm::dvec3(0.0), sh.box,
                                 glm::dvec3(0.0));
  };
  EXPECT_EQ(in_shell(0, in_slab), exact::Inside::In);
  EXPECT_EQ(in_shell(0, in_cube), exact::Inside::Out);
  EXPECT_EQ(in_shell(1, in_cube), exact::Inside::In);
  EXPECT_EQ(in_shell(1, in_slab), exact::Inside::Out);
  EXPECT_EQ(s.at(in_cube), exact::Inside::In);
  EXPECT_EQ(s.at(in_slab), exact::Inside::In);
}

TEST(ExactShells, TriangleOrderByShellKeepsTheFaceMaps) {
  // Shells interleaved in the mesh (open sheet triangle, cube, sheet, ...): the exact set is
  // grouped by shell, and the reported faces still name the mesh's triangles.
  Mesh m = merge({sheet(-4, 4, 0), kCube});
  std::swap(m.triangles[1], m.triangles[7]);  // a cube triangle first-ish, the sheet's second later
  Scene s = make_scene({make_part("mixed", m), make_part("box", kBox)});
  ExactStatic st(s, {0});
  const ExactStatic::Impl& im = exact::Access::of(st);
  ASSERT_EQ(im.shells.size(), 2u);
  EXPECT_TRUE(im.shells[0].closed);
  EXPECT_EQ(im.shells[0].tri_count, 12u);
  EXPECT_EQ(im.parts[0].closed_tris, 12u);
  for (std::uint32_t k = 0; k < im.set.tris.size(); ++k) {
    const glm::uvec3 tr = s.parts[0].mesh.triangles[im.face_id[k] - s.parts[0].first_face];
    for (int j = 0; j < 3; ++j) EXPECT_EQ(im.set.a(k, j), s.parts[0].mesh.vertices[tr[j]]);
  }
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    const std::vector<std::uint32_t> tris = im.tris_of_faces({s.parts[0].first_face + f});
    ASSERT_EQ(tris.size(), 1u);
    EXPECT_EQ(im.face_id[tris[0]], s.parts[0].first_face + f);
  }
  ExactMover mv(s.parts[0]);
  const ExactMover::Impl& mi = exact::Access::of(mv);
  ASSERT_EQ(mi.shells.size(), 2u);
  EXPECT_EQ(mi.closed_tris, 12u);
  for (std::uint32_t k = 0; k < mi.set.tris.size(); ++k) {
    const glm::uvec3 tr = m.triangles[mi.tri_index[k]];
    for (int j = 0; j < 3; ++j) EXPECT_EQ(mi.set.a(k, j), m.vertices[tr[j]]);
  }
}

TEST(ExactShells, ShellsMayNestIsTheBoxPrefilterOfRuleFive) {
  // The box test a time of impact can use before skipping its verifying classify: per closed
  // shell, not per part (the part's box holds neither the box nor is held by it here).
  Scene s = make_scene({make_part("slab+cube", merge({kSlab, kCube})), make_part("box", kBox)});
  ExactStatic st(s, {0});
  ExactMover mv(s.parts[1]);
  const double pad = exact::pad_for(8.0);
  EXPECT_TRUE(exact::shells_may_nest(exact::Access::of(mv), kOverCube, exact::Access::of(st), pad));
  EXPECT_TRUE(
      exact::shells_may_nest(exact::Access::of(mv), kOverCube + glm::dvec3(0, 0.125, 0), exact::Access::of(st), pad));
  EXPECT_FALSE(exact::shells_may_nest(exact::Access::of(mv), glm::dvec3(-1.5, 0, 0), exact::Access::of(st), pad));
  EXPECT_FALSE(
      exact::shells_may_nest(exact::Access::of(mv), kOverCube + glm::dvec3(0, 3, 0), exact::Access::of(st), pad));
  // A part with only an open shell: nothing can nest.
  Scene o = make_scene({make_part("sheet", sheet(-4, 4, 0)), make_part("box", kBox)});
  ExactStatic so(o, {0});
  EXPECT_FALSE(exact::shells_may_nest(exact::Access::of(mv), glm::dvec3(0.0), exact::Access::of(so), pad));
}

// ---- drags ----

namespace {

// The slab with its floating cube, and the box standing on the slab to the cube's left.
Scene swallow_scene() {
  Mesh box = kBox;
  for (auto& v : box.vertices) v += glm::dvec3(-2, 0, 0);
  return make_scene({make_part("slab+cube", merge({kSlab, kCube})), make_part("box", box)});
}

void expect_never_swallows(const Scene& s, const ofs::testing::DragRun& r, const char* what) {
  ASSERT_FALSE(r.steps.empty()) << what;
  const std::size_t box = s.part_index("box");
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const glm::dvec3 t = r.steps[i].translation;
    EXPECT_NE(r.steps[i].relation, Relation::Penetrating) << what << " step " << i;
    EXPECT_NE(reference_classify(s, box, t, all_but(s, box)), Relation::Penetrating)
        << what << " step " << i << " at (" << t.x << "," << t.y << "," << t.z << ")";
  }
  EXPECT_NE(reference_classify(s, box, r.final_translation, all_but(s, box)), Relation::Penetrating) << what;
}

}  // namespace

TEST(DragShells, ABoxDraggedOverTheFloatingCubeNeverSwallowsIt) {
  Scene s = swallow_scene();
  const Viewport vp{640, 480};
  for (double elev : {35.0, 60.0, 89.0}) {
    const double a = elev * M_PI / 180.0, dist = 14.0;
    const Camera cam = ofs::look_at({0.0, dist * std::sin(a), dist * std::cos(a)}, {0.0, 0.0, 0.0}, 40.0);
    const glm::dvec2 press = ofs::pixel_of(cam, vp, {-2.0, 2.0, 0.0});  // the box's top centre
    const glm::dvec2 over = ofs::pixel_of(cam, vp, {2.0, 2.0, 0.0});    // over the cube
    const glm::dvec2 past = ofs::pixel_of(cam, vp, {3.5, 2.0, 0.0});
    const std::string tag = "elevation " + std::to_string(int(elev));
    // One quick mouse move onto the cube, then a slow drag over it and back.
    expect_never_swallows(s, ofs::testing::drag(s, "box", cam, vp, {press, over}), (tag + " quick").c_str());
    expect_never_swallows(s, ofs::testing::drag(s, "box", cam, vp, {press, over, past, over}, "ofs", 30),
                          (tag + " slow").c_str());
  }
}

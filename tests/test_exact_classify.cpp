// Exact classification: resting contacts, 1e-12 sinks and lifts, edge/vertex contacts,
// containment in closed vs open boxes, degenerate penetrations without transversal crossings
// (octahedron sunk to its equator, flush boxes, a tetrahedron in a corner), a zero-clearance
// shaft through a plate, and degenerate / non-manifold static meshes.
#include <gtest/gtest.h>

#include "geometry/builtin/scenes.h"
#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "test_exact_meshes.h"

using namespace ofs;
using namespace ofs::test;

namespace {
const Mesh kFloor = box_mesh({-2, -1, -2}, {2, 0, 2});
const Mesh kCube = box_mesh({0, 0, 0}, {1, 1, 1});
}  // namespace

TEST(ExactClassify, CubeOnFloor) {
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0, -1e-12, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0, 1e-12, 0}), Relation::Separate);
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0.3, 0, -0.7}), Relation::Contact);
}

TEST(ExactClassify, SinkAndLiftByOneUlpAtNonDyadicHeights) {
  // Vertex 0.3 + t with t the double nearest -0.2: the exact sum decides, not its rounding.
  const Mesh floor2 = box_mesh({-2, -1, -2}, {2, 0.1, 2});
  const Mesh cube2 = box_mesh({0.1, 0.3, 0.7}, {1.1, 1.3, 1.7});
  const double t = -0.2;  // 0.3 + (-0.2) is not exactly 0.1 in rationals
  // Exactly: 0.3 + t vs 0.1 as rationals of the stored doubles.
  const Relation r = classify_meshes(cube2, {floor2}, {0, t, 0});
  EXPECT_NE(r, Relation::Contact);  // the stored doubles do not sum to exactly 0.1
  const Relation up = classify_meshes(cube2, {floor2}, {0, std::nextafter(t, 1.0), 0});
  const Relation down = classify_meshes(cube2, {floor2}, {0, std::nextafter(t, -1.0), 0});
  // Moving up by an ulp never makes it penetrate more; moving down never separates.
  if (r == Relation::Penetrating) {
    EXPECT_NE(down, Relation::Separate);
  } else {
    EXPECT_EQ(r, Relation::Separate);
    EXPECT_NE(up, Relation::Penetrating);
  }
}

TEST(ExactClassify, OverhangWallEdgeVertex) {
  const Mesh table = box_mesh({-2, -1, -2}, {0, 0, 2});
  EXPECT_EQ(classify_meshes(box_mesh({-0.5, 0, 0}, {0.5, 1, 1}), {table}, {0, 0, 0}), Relation::Contact);
  // Edge along edge: cube's edge x=1,y=1 on the wall box's edge.
  const Mesh wall = box_mesh({1, 1, -2}, {2, 3, 2});
  EXPECT_EQ(classify_meshes(kCube, {wall}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {wall}, {1e-12, 1e-12, 0}), Relation::Penetrating);
  // A diamond prism (square turned 45 degrees) touching a wall face with its edge.
  Mesh diamond;
  diamond.vertices = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 1}, {0, 1, 1}, {-1, 0, 1}, {0, -1, 1}};
  diamond.triangles = {{0, 1, 5}, {0, 5, 4}, {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6},
                       {3, 0, 4}, {3, 4, 7}, {0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}};
  ASSERT_TRUE(compute_mesh_info(diamond).closed);
  const Mesh wall2 = box_mesh({1, -3, -1}, {2, 3, 2});
  EXPECT_EQ(classify_meshes(diamond, {wall2}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(diamond, {wall2}, {1e-12, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(diamond, {wall2}, {-1e-12, 0, 0}), Relation::Separate);
  // Two cubes at one vertex.
  EXPECT_EQ(classify_meshes(kCube, {box_mesh({1, 1, 1}, {2, 2, 2})}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {box_mesh({1, 1, 1}, {2, 2, 2})}, {1e-12, 1e-12, 1e-12}), Relation::Penetrating);
}

TEST(ExactClassify, ContainmentClosedVsOpen) {
  const Mesh big = box_mesh({-5, -5, -5}, {5, 5, 5});
  const Mesh small = box_mesh({-1, -1, -1}, {1, 1, 1});
  EXPECT_EQ(classify_meshes(small, {big}, {0, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(big, {small}, {0, 0, 0}), Relation::Penetrating);
  Mesh open = big;
  open.triangles.erase(open.triangles.begin() + 6, open.triangles.begin() + 8);  // +y face
  ASSERT_FALSE(compute_mesh_info(open).closed);
  EXPECT_EQ(classify_meshes(small, {open}, {0, 0, 0}), Relation::Separate);
  // Resting on the open box's inner floor: contact, not penetration.
  EXPECT_EQ(classify_meshes(small, {open}, {0, -4, 0}), Relation::Contact);
  // Resting on the closed box's inner floor from inside: same-orientation coplanar faces.
  EXPECT_EQ(classify_meshes(small, {big}, {0, -4, 0}), Relation::Penetrating);
}

TEST(ExactClassify, OctahedronSunkToItsEquator) {
  const Mesh floor = box_mesh({-3, -3, -3}, {3, 0, 3});
  const Mesh oct = octahedron_mesh({0, 0, 0}, 1);
  EXPECT_EQ(classify_meshes(oct, {floor}, {0, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(oct, {floor}, {0, 1, 0}), Relation::Contact);  // on its tip
  EXPECT_EQ(classify_meshes(oct, {floor}, {0, 1 + 1e-12, 0}), Relation::Separate);
  EXPECT_EQ(classify_meshes(oct, {floor}, {0, 1 - 1e-12, 0}), Relation::Penetrating);
  // The reverse roles: the floor box moves, the octahedron is static.
  EXPECT_EQ(classify_meshes(floor, {oct}, {0, 0, 0}), Relation::Penetrating);
}

TEST(ExactClassify, FlushBoxesAndCorners) {
  const Mesh a = box_mesh({0, 0, 0}, {2, 2, 2});
  EXPECT_EQ(classify_meshes(box_mesh({1, 0, 0}, {3, 2, 2}), {a}, {0, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(box_mesh({2, 0, 0}, {4, 2, 2}), {a}, {0, 0, 0}), Relation::Contact);
  // A tetrahedron inside the box touching only its corner vertex: boundary-only touch.
  const Mesh inner = tetra_mesh({0, 0, 0}, {1, 0.25, 0.25}, {0.25, 1, 0.25}, {0.25, 0.25, 1});
  EXPECT_EQ(classify_meshes(inner, {a}, {0, 0, 0}), Relation::Penetrating);
  const Mesh outer = tetra_mesh({0, 0, 0}, {-1, -0.25, -0.25}, {-0.25, -1, -0.25}, {-0.25, -0.25, -1});
  EXPECT_EQ(classify_meshes(outer, {a}, {0, 0, 0}), Relation::Contact);
  // A tetrahedron inside with one edge along a box edge.
  const Mesh edge_in = tetra_mesh({0, 0, 0}, {1, 0, 0}, {0.5, 0.5, 0.25}, {0.5, 0.25, 0.5});
  EXPECT_EQ(classify_meshes(edge_in, {a}, {0, 0, 0}), Relation::Penetrating);
}

TEST(ExactClassify, ZeroClearanceShaftThroughPlate) {
  const int n = 12;
  const double r = 0.01, R = 0.05, h = 0.02, L = 0.06;
  Scene s = make_scene({make_part("plate", plate_mesh(n, r, R, 0.0, h)), make_part("shaft", shaft_mesh(n, r, 0.0, L))});
  ASSERT_TRUE(s.parts[0].info.closed);
  ASSERT_TRUE(s.parts[1].info.closed);
  ExactStatic st(s, {0});
  ExactMover mv(s.parts[1]);
  // Shaft bottom from -L (top flush with the plate's bottom) to h (bottom on the top).
  int positions = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double y = k == 1000 ? h : -L + (L + h) * k / 1000.0;
    ASSERT_EQ(classify(mv, {0, y, 0}, st), Relation::Contact) << "y=" << y;
    ++positions;
  }
  for (double y : {-L, -L + h, 0.0, h - L, h, -0.5 * L}) {
    EXPECT_EQ(classify(mv, {0, y, 0}, st), Relation::Contact) << y;
    if (y > -L && y < h) {
      EXPECT_EQ(classify(mv, {1e-9 * r, y, 0}, st), Relation::Penetrating) << y;
      EXPECT_EQ(classify(mv, {0, y, -1e-9 * r}, st), Relation::Penetrating) << y;
      EXPECT_EQ(classify(mv, {0.7e-9 * r, y, 0.7e-9 * r}, st), Relation::Penetrating) << y;
    }
  }
  EXPECT_EQ(positions, 1001);
  EXPECT_EQ(classify(mv, {1e-9 * r, h + 1e-12, 0}, st), Relation::Separate);
}

TEST(ExactClassify, DegenerateAndNonManifoldStaticMesh) {
  // Floor quad split into triangles with a duplicate vertex, a zero-area sliver, a repeated
  // triangle and a fin (non-manifold edge) standing up at x = 3.
  Mesh floor = box_mesh({-2, -1, -2}, {2, 0, 2});
  const unsigned dup = static_cast<unsigned>(floor.vertices.size());
  floor.vertices.push_back(floor.vertices[7]);    // duplicate of (-2, 0, 2)
  floor.vertices.push_back({0, 0, 2});            // on the edge 6-7: collinear sliver
  floor.triangles.push_back({7, dup, dup + 1});   // degenerate (all on the line z = 2)
  floor.triangles.push_back({6, 7, dup + 1});     // degenerate (collinear)
  floor.triangles.push_back(floor.triangles[6]);  // repeated top triangle
  floor.vertices.push_back({-1.8, 1, 0});
  floor.triangles.push_back({3, 7, dup + 2});  // fin on an existing top edge
  Scene s = make_scene({make_part("floor", floor), make_part("cube", box_mesh({-0.5, 0, -0.5}, {0.5, 1, 0.5}))});
  EXPECT_GE(s.parts[0].info.degenerate_triangles, 2u);
  ExactStatic st(s, {0});
  ExactMover mv(s.parts[1]);
  EXPECT_EQ(st.triangle_count(), floor.triangles.size() - 2);
  EXPECT_NO_THROW(classify(mv, {0, 0, 0}, st));
  EXPECT_EQ(classify(mv, {0, 1e-9, 0}, st), Relation::Separate);
  EXPECT_EQ(classify(mv, {0, -1e-9, 0}, st), Relation::Penetrating);
  // The fin crosses the cube when the cube moves onto it.
  EXPECT_EQ(classify(mv, {-1.5, 1e-9, 0.0}, st), Relation::Penetrating);
  const Impact imp = time_of_impact(mv, {0, 0.5, 0}, {0, -1, 0}, 0.0, 1.0, st);
  EXPECT_TRUE(imp.hit);
  EXPECT_NE(imp.relation, Relation::Penetrating);
  EXPECT_NO_THROW(closest_points(mv, {0, 0.5, 0}, st));
  // A mover with a degenerate triangle and a duplicate vertex.
  Mesh m2 = box_mesh({0, 0, 0}, {1, 1, 1});
  m2.vertices.push_back(m2.vertices[0]);
  m2.triangles.push_back({0, 8, 1});
  Scene s2 = make_scene({make_part("floor", kFloor), make_part("m", m2)});
  ExactStatic st2(s2, {0});
  ExactMover mv2(s2.parts[1]);
  EXPECT_EQ(classify(mv2, {0, 0, 0}, st2), Relation::Contact);
  EXPECT_EQ(classify(mv2, {0, -1e-12, 0}, st2), Relation::Penetrating);
}

TEST(ExactClassify, BadInputsThrow) {
  Scene s = make_scene({make_part("floor", kFloor)});
  EXPECT_THROW(ExactStatic(s, {3}), Error);
  Mesh bad = kCube;
  bad.triangles.push_back({0, 1, 99});
  Part p;
  p.name = "bad";
  p.mesh = bad;
  EXPECT_THROW(ExactMover{p}, Error);
}

TEST(ExactClassify, FacePlane) {
  Scene s = make_scene({make_part("floor", kFloor)});
  s.parts[0].translation = {0, 0.5, 0};
  // Triangle 6 is the +y face.
  const auto fp = face_plane(s, 6);
  ASSERT_TRUE(fp.has_value());
  EXPECT_EQ(fp->normal, glm::dvec3(0, 1, 0));
  EXPECT_EQ(fp->point.y, 0.5);
  Mesh deg = kCube;
  deg.vertices.push_back({0.5, 0, 0});
  deg.triangles.push_back({0, 8, 1});
  Scene s2 = make_scene({make_part("d", deg)});
  EXPECT_FALSE(face_plane(s2, 12).has_value());
  EXPECT_THROW(face_plane(s2, 13), Error);
}

TEST(ExactClassify, StaticPartTranslationIsExact) {
  // A static part moved by a translation keeps exact contact with a mover resting on it.
  Scene s = make_scene(
      {make_part("floor", box_mesh({-2, -1, -2}, {2, 0.1, 2})), make_part("cube", box_mesh({0, 0.3, 0}, {1, 1.3, 1}))});
  s.parts[0].translation = {0, 0.2, 0};  // floor top at 0.1 + 0.2 (exact rational sum)
  ExactStatic st(s, {0});
  ExactMover mv(s.parts[1]);
  // As rationals 0.1 + 0.2 > 0.3 (the doubles): the cube's bottom is below the floor's top.
  EXPECT_EQ(classify(mv, {0, 0.0, 0}, st), Relation::Penetrating);
  // Raised to fl(0.1 + 0.2): a rounded sum would call it contact; exactly it floats above.
  EXPECT_EQ(classify(mv, {0, (0.1 + 0.2) - 0.3, 0}, st), Relation::Separate);
}

TEST(ExactClassify, AFloorAndAWallTellRestingSunkAndPushedApart) {
  // Floor (part 0), a wall box (part 1), the cube moves (part 2).
  const Mesh wall = box_mesh({1, 0, -2}, {2, 3, 2});
  Scene s = make_scene({make_part("floor", kFloor), make_part("wall", wall), make_part("m", kCube)});
  ExactStatic st(s, {0, 1});
  ExactMover mv(s.parts[2]);
  struct Pose {
    glm::dvec3 t;
    Relation want;
  };
  const Pose poses[] = {
      {{0, 0, 0}, Relation::Contact},            // resting on the floor, touching the wall's face
      {{0, -1e-12, 0}, Relation::Penetrating},   // sunk: only the floor is crossed
      {{1e-12, 0.5, 0}, Relation::Penetrating},  // into the wall only
      {{-0.5, 1e-12, 0}, Relation::Separate},   {{-0.5, 0, 0}, Relation::Contact},
  };
  for (const Pose& p : poses) EXPECT_EQ(classify(mv, p.t, st), p.want) << p.t.x << " " << p.t.y;
}

// The box-separation pruning (geometry/exact/classify.cpp header): a part whose exact box is weakly
// separated from the mover's by an axis plane can only touch. The cases next to it must stay
// Penetrating: a face coplanar with a same-orientation face, a box touching the bottom of a
// closed box from inside, and a penetration of another part while resting on a separated one.
TEST(ExactClassify, BoxSeparatedPartsOnlyTouch) {
  // Resting on the floor: boxes separated by y = 0 (touching), Contact; also with a grid mover
  // whose many coplanar pairs the pruning skips after the first touch.
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0.25, 0, 0.5}), Relation::Contact);
  // Sunk so its top face is coplanar with the floor's top face (same orientation, +y): the
  // boxes overlap (not separated) and the mover is inside the floor: Penetrating.
  EXPECT_EQ(classify_meshes(kCube, {kFloor}, {0, -1, 0}), Relation::Penetrating);
  // A cube inside a closed box, resting on its bottom from inside (bottom faces coplanar,
  // both -y; the side faces touch the bottom's interior from its inner side): Penetrating.
  const Mesh hollow = box_mesh({-2, 0, -2}, {2, 3, 2});
  EXPECT_EQ(classify_meshes(kCube, {hollow}, {0, 0, 0}), Relation::Penetrating);
  // Touching the outside of that box's bottom (the cube below it): Contact.
  EXPECT_EQ(classify_meshes(kCube, {hollow}, {0, -1, 0}), Relation::Contact);
  // Resting on a separated floor and penetrating a wall by 1e-12: Penetrating; touching the
  // wall instead: Contact.
  const Mesh wall = box_mesh({1, -1, -2}, {2, 3, 2});
  EXPECT_EQ(classify_meshes(kCube, {kFloor, wall}, {1e-12, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(kCube, {kFloor, wall}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {wall, kFloor}, {-1e-12, 1e-12, 0}), Relation::Separate);
  // Separated along x only at a touching plane while overlapping in y and z: Contact.
  EXPECT_EQ(classify_meshes(kCube, {wall}, {0, 0.5, 0.5}), Relation::Contact);
  // An open static mesh (the floor's top face only) crossed by the cube: not separated once
  // sunk; Contact when resting on it.
  Mesh top;
  top.vertices = {{-2, 0, -2}, {2, 0, -2}, {2, 0, 2}, {-2, 0, 2}};
  top.triangles = {{0, 2, 1}, {0, 3, 2}};
  EXPECT_EQ(classify_meshes(kCube, {top}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {top}, {0, -0.5, 0}), Relation::Penetrating);
}

// Once any box-separated part touches, Contact is settled for every separated part and the
// traversal stops unless a part that is not separated (and meets the mover's box) remains:
// such a part must still be searched in full (crossings, containment), in either order.
TEST(ExactClassify, AnyTouchSettlesSeparatedPartsOnly) {
  const Mesh wall = box_mesh({1, -1, -2}, {2, 3, 2});              // touches the cube's +x face
  const Mesh back = box_mesh({-2, -1, -3}, {2, 3, 0});             // touches its -z face
  const Mesh far_post = box_mesh({-1.5, 0, 1.5}, {-1.2, 2, 1.8});  // separated, not touching
  // Only separated parts, several touching, one not: Contact in every order.
  EXPECT_EQ(classify_meshes(kCube, {kFloor, wall, back, far_post}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {far_post, back, wall, kFloor}, {0, 0, 0}), Relation::Contact);
  // Separated touches plus a part that is not separated and is crossed by 1e-12: Penetrating.
  const Mesh post = box_mesh({0.4, 0.5, 0.4}, {0.6, 3, 0.6});  // through the cube's top
  EXPECT_EQ(classify_meshes(kCube, {kFloor, wall, back, post}, {0, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(kCube, {post, back, wall, kFloor}, {0, 0, 0}), Relation::Penetrating);
  const Mesh above = box_mesh({0.4, 1 + 1e-12, 0.4}, {0.6, 3, 0.6});  // separated: not crossed
  EXPECT_EQ(classify_meshes(kCube, {kFloor, wall, above}, {0, 0, 0}), Relation::Contact);
  // A part that is not separated, overlaps the cube's box but does not touch it (an
  // octahedron whose box corner dips into the cube's): still Contact.
  const Mesh octa = octahedron_mesh({1.45, 1.45, 0.5}, 0.6);
  EXPECT_EQ(classify_meshes(kCube, {kFloor, octa}, {0, 0, 0}), Relation::Contact);
  EXPECT_EQ(classify_meshes(kCube, {octa, kFloor}, {0, 0, 0}), Relation::Contact);
  // Resting on a separated floor inside a closed shell that nothing touches (rule 5,
  // containment): Penetrating, although the floor's touch comes first.
  const Mesh shell = box_mesh({-1.9, -0.5, -1.9}, {1.9, 2.5, 1.9});
  EXPECT_EQ(classify_meshes(kCube, {kFloor, shell}, {0, 0, 0}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(kCube, {shell, kFloor}, {0, 0, 0}), Relation::Penetrating);
}

// The deep-first traversal order (used while a part that is not box-separated remains) only
// reorders the search: a small cube over the slivers of a fan-triangulated top face (near its
// corners, where every sliver's box covers the cube) is Contact resting on it, Separate lifted
// by 1e-12, Penetrating sunk by 1e-12 or 1e-3, also while touching a separated wall.
TEST(ExactClassify, FanTopSliversEveryOrder) {
  const Mesh slab = fan_slab_mesh(0.8, 0.6, -0.1, 0.0, 12);
  ASSERT_TRUE(compute_mesh_info(slab).closed);
  const Mesh cube = box_mesh({0, 0, 0}, {0.05, 0.05, 0.05});
  const Mesh wall = box_mesh({0.8, -0.5, -1}, {1, 0.5, 1});  // its -x face at the slab's rim
  int n = 0;
  for (double x : {-0.8, -0.61, -0.3, 0.0, 0.37, 0.75})
    for (double z : {-0.6, -0.43, 0.0, 0.21, 0.55}) {
      SCOPED_TRACE("x=" + std::to_string(x) + " z=" + std::to_string(z));
      EXPECT_EQ(classify_meshes(cube, {slab}, {x, 0, z}), Relation::Contact);
      EXPECT_EQ(classify_meshes(cube, {slab}, {x, 1e-12, z}), Relation::Separate);
      EXPECT_EQ(classify_meshes(cube, {slab}, {x, -1e-12, z}), Relation::Penetrating);
      EXPECT_EQ(classify_meshes(cube, {slab}, {x, -1e-3, z}), Relation::Penetrating);
      ++n;
    }
  EXPECT_EQ(n, 30);
  // Against the wall (box-separated, touching) and sunk into the slab, in both orders.
  EXPECT_EQ(classify_meshes(cube, {wall, slab}, {0.75, -1e-12, 0.55}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(cube, {slab, wall}, {0.75, -1e-12, -0.6}), Relation::Penetrating);
  EXPECT_EQ(classify_meshes(cube, {slab, wall}, {0.75, 0, 0.21}), Relation::Contact);
}

// builtin:lounge, the benchmark's poses (bench_exact BM_LoungeClassify): the seat cushion
// resting on the frame (and against the backrest's foot and both armrest tubes) is Contact,
// also lifted by 1e-12 or 1e-3 (the side contacts remain); sunk by 1e-12 or 1e-3 into the
// frame (not box-separated: the deep-first search): Penetrating.
TEST(ExactClassify, LoungeCushionPoses) {
  const Scene scene = make_builtin_scene("lounge");
  const std::size_t mover = scene.find_part("seat-cushion").value();
  ExactStatic st(scene, all_but(scene, mover));
  ExactMover mv(scene.parts[mover]);
  const glm::dvec3 t = scene.parts[mover].translation;
  EXPECT_EQ(classify(mv, t, st), Relation::Contact);
  EXPECT_EQ(classify(mv, t + glm::dvec3(0, 1e-12, 0), st), Relation::Contact);
  EXPECT_EQ(classify(mv, t + glm::dvec3(0, 1e-3, 0), st), Relation::Contact);
  EXPECT_EQ(classify(mv, t + glm::dvec3(0, -1e-12, 0), st), Relation::Penetrating);
  EXPECT_EQ(classify(mv, t + glm::dvec3(0, -1e-3, 0), st), Relation::Penetrating);
}

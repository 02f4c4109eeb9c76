// The exact structures built on several threads (geometry/parallel.h) are the one-thread build,
// field by field: vertices, triangles, filters, boxes, shells, the BVH's nodes and order, the
// flat-node slabs and the node parts, for a float32 curved terrain large enough to be cut into
// chunks, several parts with several shells, and an odd number of chunks; and queries answer
// the same. Also parallel_for's chunks and its exceptions, and the huge-page allocator.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "geometry/builtin/curved.h"
#include "geometry/builtin/turned.h"
#include "geometry/exact/exact.h"
#include "geometry/exact/internal/kernel.h"  // white box: the built arrays (tests only; CGAL headers)
#include "geometry/parallel.h"

using namespace ofs;

namespace {

// Restores the core count when a test ends.
struct Cores {
  std::size_t saved = parallel_cores();
  explicit Cores(std::size_t n) { parallel_cores() = n; }
  ~Cores() { parallel_cores() = saved; }
};

template <class T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_box(const exact::Box& a, const exact::Box& b) { return a.lo == b.lo && a.hi == b.hi; }

bool same_filter(const exact::TriFilter& a, const exact::TriFilter& b) {
  return a.n == b.n && a.en == b.en && a.axis == b.axis && a.ok == b.ok && a.nx_ok == b.nx_ok && a.nx == b.nx &&
         std::memcmp(a.epar, b.epar, sizeof a.epar) == 0 && a.eexact == b.eexact;
}

void expect_same_set(const exact::TriSet& a, const exact::TriSet& b) {
  ASSERT_EQ(a.verts.size(), b.verts.size());
  for (std::size_t i = 0; i < a.verts.size(); ++i) ASSERT_EQ(a.verts[i], b.verts[i]) << "vertex " << i;
  ASSERT_EQ(a.tris.size(), b.tris.size());
  for (std::size_t i = 0; i < a.tris.size(); ++i) {
    ASSERT_EQ(a.tris[i], b.tris[i]) << "triangle " << i;
    ASSERT_TRUE(same_box(a.boxes[i], b.boxes[i])) << "box " << i;
    ASSERT_TRUE(same_filter(a.flt[i], b.flt[i])) << "filter " << i;
  }
  ASSERT_EQ(a.bvh.prim, b.bvh.prim);
  ASSERT_EQ(a.bvh.nodes.size(), b.bvh.nodes.size());
  for (std::size_t i = 0; i < a.bvh.nodes.size(); ++i) {
    const exact::Bvh::Node &x = a.bvh.nodes[i], &y = b.bvh.nodes[i];
    ASSERT_TRUE(x.first == y.first && x.count == y.count && same_box(x.box, y.box)) << "node " << i;
    const exact::NodeSlab &p = a.slabs[i], &q = b.slabs[i];
    ASSERT_TRUE(p.n == q.n && same_bytes(p.lo, q.lo) && same_bytes(p.hi, q.hi) && same_bytes(p.dev, q.dev))
        << "slab " << i;
  }
}

void expect_same_shells(const std::vector<exact::ShellRec>& a, const std::vector<exact::ShellRec>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].first_tri, b[k].first_tri);
    EXPECT_EQ(a[k].tri_count, b[k].tri_count);
    EXPECT_EQ(a[k].closed, b[k].closed);
    EXPECT_TRUE(same_box(a[k].rest, b[k].rest) && same_box(a[k].box, b[k].box)) << "shell " << k;
  }
}

// A 200k-triangle float32 terrain (one static part cut into chunks) with the turned
// assembly's parts beside it (many parts, closed and open shells).
Scene big_scene() {
  Scene s = make_terrain_scene(320, "ball", 4500);
  const Scene t = make_turned_assembly(3);
  for (const Part& p : t.parts) {
    Part q = p;
    q.translation += glm::dvec3(3.0, 0.0, 0.0);
    s.parts.push_back(q);
  }
  s.finalize();
  return s;
}

std::vector<std::size_t> all_parts(const Scene& s) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (s.parts[i].name != "mover") out.push_back(i);
  return out;
}

}  // namespace

TEST(ParallelBuild, StaticStructuresEqualTheOneThreadBuild) {
  const Scene s = big_scene();
  ASSERT_GT(s.parts[0].triangle_count(), 200000u);
  std::unique_ptr<ExactStatic> one;
  {
    Cores c(1);
    one = std::make_unique<ExactStatic>(s, all_parts(s));
  }
  for (std::size_t cores : {2u, 3u}) {
    SCOPED_TRACE(cores);
    Cores c(cores);
    const ExactStatic many(s, all_parts(s));
    const ExactStatic::Impl &a = exact::Access::of(*one), &b = exact::Access::of(many);
    expect_same_set(a.set, b.set);
    expect_same_shells(a.shells, b.shells);
    EXPECT_EQ(a.shell_of, b.shell_of);
    EXPECT_EQ(a.face_id, b.face_id);
    EXPECT_EQ(a.part_of, b.part_of);
    EXPECT_EQ(a.tri_of_face, b.tri_of_face);
    EXPECT_EQ(a.node_part, b.node_part);
    ASSERT_EQ(a.parts.size(), b.parts.size());
    for (std::size_t i = 0; i < a.parts.size(); ++i) {
      EXPECT_TRUE(same_box(a.parts[i].box, b.parts[i].box) && same_box(a.parts[i].rest, b.parts[i].rest)) << i;
      EXPECT_EQ(a.parts[i].closed_tris, b.parts[i].closed_tris);
    }
    EXPECT_TRUE(same_box(a.bounds, b.bounds));
    EXPECT_EQ(a.scale, b.scale);
  }
}

TEST(ParallelBuild, MoverStructuresAndQueriesEqualTheOneThreadBuild) {
  const Scene s = big_scene();
  const std::size_t terrain = 0, ball = s.part_index("mover");
  // The terrain as the mover (200k triangles: cut into chunks) above the ball.
  std::unique_ptr<ExactMover> one;
  {
    Cores c(1);
    one = std::make_unique<ExactMover>(s.parts[terrain]);
  }
  Cores c(2);
  const ExactMover many(s.parts[terrain]);
  expect_same_set(exact::Access::of(*one).set, exact::Access::of(many).set);
  expect_same_shells(exact::Access::of(*one).shells, exact::Access::of(many).shells);
  EXPECT_EQ(exact::Access::of(*one).tri_index, exact::Access::of(many).tri_index);
  EXPECT_TRUE(same_box(exact::Access::of(*one).box, exact::Access::of(many).box));
  // The same answers: the ball against the terrain at its place and pushed into it.
  const ExactStatic st(s, {terrain});
  const ExactMover mv(s.parts[ball]);
  const glm::dvec3 t = s.parts[ball].translation;
  EXPECT_EQ(classify(mv, t, st), Relation::Separate);
  EXPECT_EQ(classify(mv, t - glm::dvec3(0, 0.05, 0), st), Relation::Penetrating);
}

TEST(ParallelFor, ChunksCoverTheRangeInOrderAndRethrow) {
  Cores c(3);
  std::vector<int> hit(100000, 0);
  std::vector<std::pair<std::size_t, std::size_t>> ranges(parallel_chunks(hit.size(), 1000));
  ASSERT_EQ(ranges.size(), 3u);
  parallel_for(hit.size(), 1000, [&](std::size_t chunk, std::size_t b, std::size_t e) {
    ranges[chunk] = {b, e};
    for (std::size_t i = b; i < e; ++i) ++hit[i];
  });
  EXPECT_EQ(ranges.front().first, 0u);
  EXPECT_EQ(ranges.back().second, hit.size());
  for (std::size_t k = 1; k < ranges.size(); ++k) EXPECT_EQ(ranges[k].first, ranges[k - 1].second);
  for (int h : hit) ASSERT_EQ(h, 1);
  EXPECT_EQ(parallel_chunks(10, 1000), 1u);  // small loops stay on the calling thread
  EXPECT_THROW(parallel_for(hit.size(), 1000,
                            [&](std::size_t chunk, std::size_t, std::size_t) {
                              if (chunk == 0) throw std::runtime_error("chunk 0 failed");
                            }),
               std::runtime_error);
}

TEST(HugePageAllocator, LargeAndSmallBlocksHoldTheirValues) {
  BigVector<double> big(std::size_t(1) << 20, 1.5), small(10, 2.5);  // 8 MiB and 80 bytes
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::size_t(2) << 20), 0u);
  big.push_back(3.0);  // grows: a new block, the values copied
  EXPECT_EQ(big.front(), 1.5);
  EXPECT_EQ(big.back(), 3.0);
  EXPECT_EQ(small[9], 2.5);
}

// Freed big blocks are kept and handed to the next request they hold (at most twice its size);
// a request they do not fit gets a new block. Under AddressSanitizer nothing is kept.
TEST(BlockCache, AFreedBlockIsReusedByTheNextRequestItHolds) {
  if (kAddressSanitizer) GTEST_SKIP() << "the cache keeps nothing under AddressSanitizer";
  BlockCache& c = BlockCache::instance();
  const std::size_t mib = std::size_t(1) << 20;
  void* a = c.take(64 * mib);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % (2 * mib), 0u);
  static_cast<char*>(a)[64 * mib - 1] = 7;  // the whole block is usable
  const std::size_t before = c.cached_bytes();
  c.give(a);
  EXPECT_EQ(c.cached_bytes(), before + 64 * mib);
  void* smaller = c.take(40 * mib);  // held by the 64 MiB block, within twice its size
  EXPECT_EQ(smaller, a);
  EXPECT_EQ(c.cached_bytes(), before);
  c.give(smaller);
  void* tiny = c.take(8 * mib);  // the 64 MiB block is more than twice that: a new block
  EXPECT_NE(tiny, a);
  c.give(tiny);
  void* again = c.take(64 * mib);
  EXPECT_EQ(again, a);
  c.give(again);
}

// prepare_exact_memory builds and drops a drag's structures: their blocks stay cached, and the
// structures built from them afterwards are the same as built from fresh memory.
TEST(BlockCache, PreparedMemoryIsReusedAndBuildsTheSameStructures) {
  Scene s = make_terrain_scene(180, "ball", 4500);  // ~65k static triangles: blocks of 4 MiB and more
  std::vector<std::size_t> statics;
  for (std::size_t i = 0; i < s.parts.size(); ++i)
    if (s.parts[i].name != "mover") statics.push_back(i);
  const ExactStatic fresh(s, statics);
  prepare_exact_memory(s);
  if (!kAddressSanitizer) {
    EXPECT_GT(BlockCache::instance().cached_bytes(), std::size_t(4) << 20);
  }
  const ExactStatic reused(s, statics);
  expect_same_set(exact::Access::of(fresh).set, exact::Access::of(reused).set);
  const ExactMover mover(s.parts[s.part_index("mover")]);
  for (const glm::dvec3& t : {glm::dvec3(0.0), glm::dvec3(0.0, -0.01, 0.0), glm::dvec3(0.3, -0.05, 0.0)})
    EXPECT_EQ(classify(mover, t, fresh), classify(mover, t, reused));
}

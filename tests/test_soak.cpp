// Soak: seeded random drags (random part, random camera around the scene, random mouse paths,
// mostly toward other parts) with the OFS technique and the exact check, on the built-in scenes
// (the float-authored turned ones included), the real models SheenChair, GlamVelvetSofa, ToyCar
// and OrientationTest, and two CAD assemblies imported from occt-misc's BREP files. After every
// step the moved part's pose is checked twice:
//  - with the exact core: classify(ExactMover, t, ExactStatic) is not Penetrating (and equals
//    the relation the step reports);
//  - with an independent brute force: tests/reference/reference.h (CGAL Epeck on every
//    box-overlapping triangle pair, ray-parity containment; no code shared with the
//    accelerated core), run on the triangles that can matter, chosen by plain loops over all
//    triangles (no BVH): static triangles whose boxes overlap the moved part's box. Parts of
//    up to kWholePartTriangles triangles go whole, with their closedness (crossings,
//    same-orientation coplanar overlap and containment are all checked); larger ones are cut
//    down and checked for transversal crossings only, in chunks of 64 moved triangles against
//    the static triangles overlapping each chunk's box (containment needs the whole solid; the
//    large parts of the real models are open meshes, which have no inside anyway).
// The real models are split by material into parts that interpenetrate at rest, and the
// float-authored turned scenes store a press fit: they are dragged as stored. Each drag uses
// the session's contact tolerance and stored pairs (src/core/drag_session.h); the reference
// gets the same tolerance and, for each stored pair, its own brute-force depth at the press
// (tests/reference/reference.h's reference_depth; the core's where that would take too long),
// so "never penetrates" reads: no interference deeper than the tolerance that was not stored,
// and none deeper than stored. Drags end committed, so the scenes drift into new
// configurations. Memory: resident set size after the
// first round of drags (every scene loaded, every structure built once) and at the end must
// differ by less than kRssSlackMb (not under ASan, whose quarantine holds freed memory; there
// LeakSanitizer checks for leaks at exit instead).
// Environment: OFS_SOAK_STEPS (default 1000, the CI run, ~1 min; 200 under ASan, at least one drag
// per scene; `make soak`
// runs 10000),
// OFS_SOAK_SEED (default 20240607), OFS_SOAK_TRACE=1 (each drag and step on stderr, for a
// crash), OFS_SOAK_SEPARATE=1 (the real models lifted apart first, drags only from clean starts).
// A failure prints seed, scene, part, camera and step, translations as hex floats.
#include <gtest/gtest.h>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "drag_harness.h"
#include "geometry/error.h"
#include "geometry/io/scene_io.h"
#include "geometry/sanitizer.h"
#include "geometry/scene_merge.h"
#include "tests/reference/reference.h"

using namespace ofs;

namespace {

constexpr bool kSanitized = kAddressSanitizer;     // ASan keeps freed memory in quarantine: RSS is not flat
constexpr std::size_t kWholePartTriangles = 3000;  // reference gets the whole part (closed or not)
constexpr std::size_t kMaxMoverTriangles = 100000;
// Under ASan (~5x slower) shorter drags and fewer steps, so that every scene still gets drags.
constexpr int kStepsPerDrag = kSanitized ? 12 : 25;
constexpr double kRssSlackMb = 48.0;
const Viewport kVp{320, 240};

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

// Resident set size, after handing free heap pages back to the system (so that it measures
// live memory, not what the allocator keeps cached after a large drag).
double rss_mb() {
  ::malloc_trim(0);
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return double(pages_resident) * double(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

std::string hex(const glm::dvec3& v) {
  char b[160];
  std::snprintf(b, sizeof b, "(%a, %a, %a)", v.x, v.y, v.z);
  return b;
}

struct Box {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  void add(const Box& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
  bool overlaps(const Box& b) const {
    return lo.x <= b.hi.x && b.lo.x <= hi.x && lo.y <= b.hi.y && b.lo.y <= hi.y && lo.z <= b.hi.z && b.lo.z <= hi.z;
  }
  // Widened by a relative 1e-9 so that boxes of rounded sums v + t never miss an exact touch.
  Box padded() const {
    Box b = *this;
    const glm::dvec3 pad = (glm::abs(lo) + glm::abs(hi)) * 1e-9 + 1e-300;
    b.lo -= pad, b.hi += pad;
    return b;
  }
};

Box tri_box(const std::vector<glm::dvec3>& v, const glm::uvec3& t, const glm::dvec3& off) {
  Box b;
  b.add(v[t.x] + off), b.add(v[t.y] + off), b.add(v[t.z] + off);
  return b.padded();
}

// A part holding some triangles of `src` (world coordinates at rest, identity transform, the
// given translation; only the vertices they use), open unless `closed`.
Part cut_part(const Part& src, const std::vector<glm::dvec3>& world, const std::vector<std::size_t>& keep,
              const glm::dvec3& translation, bool closed) {
  Part p;
  p.name = src.name;
  std::vector<std::uint32_t> remap(world.size(), 0xffffffffu);
  for (std::size_t i : keep) {
    glm::uvec3 t = src.mesh.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (remap[t[k]] == 0xffffffffu)
        remap[t[k]] = std::uint32_t(p.mesh.vertices.size()), p.mesh.vertices.push_back(world[t[k]]);
      t[k] = remap[t[k]];
    }
    p.mesh.triangles.push_back(t);
  }
  p.translation = translation;
  p.info.closed = closed;
  return p;
}

// Triangles of one part near the mover, with their boxes.
struct Near {
  const Part* part;
  std::size_t index = 0;  // in the scene (cut parts)
  std::vector<glm::dvec3> world;
  std::vector<std::size_t> tris;
  std::vector<Box> boxes;
  glm::dvec3 translation;
};

Relation worse(Relation a, Relation b) { return int(a) > int(b) ? a : b; }

// What the reference allows each static part (by scene part index): the drag's tolerance, or
// for a pair stored interfering at the press its depth there (measured by the reference) plus
// the tolerance, with the volume rules off for a stored containment.
struct Allowances {
  std::vector<double> r;
  std::vector<bool> skip_volume;
};

// mini.parts[0] is the mover; source[k] the scene part of mini.parts[k].
Relation reference(Scene& mini, const std::vector<std::size_t>& source, const Allowances* allow) {
  mini.finalize();
  std::vector<std::size_t> others;
  std::vector<double> r;
  std::vector<bool> skip;
  for (std::size_t i = 1; i < mini.parts.size(); ++i) {
    others.push_back(i);
    r.push_back(allow ? allow->r[source[i]] : 0.0);
    skip.push_back(allow ? bool(allow->skip_volume[source[i]]) : false);
  }
  return reference_classify(mini, 0, mini.parts[0].translation, others, r, skip);
}

// The independent check: exact_reference on the triangles a plain loop finds near the mover.
// Small parts (<= kWholePartTriangles) go whole, with their closedness, in one call with a
// small mover; everything else is cut down and checked for crossings in chunks of 64 moved
// triangles (in centroid order along the longest axis) against the static triangles whose
// boxes overlap the chunk's box.
Relation brute_force(const Scene& scene, std::size_t mover, const glm::dvec3& t,
                     std::size_t whole_part_triangles = kWholePartTriangles, const Allowances* allow = nullptr) {
  const Part& m = scene.parts[mover];
  const std::vector<glm::dvec3> mw = m.world_vertices_at_rest();
  const bool mover_whole = m.triangle_count() <= whole_part_triangles;
  std::vector<Box> mboxes;
  Box mbox;
  for (const auto& tr : m.mesh.triangles) mboxes.push_back(tri_box(mw, tr, t)), mbox.add(mboxes.back());
  Relation result = Relation::Separate;
  Scene whole;
  whole.parts.push_back(Part());  // the mover, filled in below when there is a whole static part
  std::vector<std::size_t> whole_source{mover};
  std::vector<Near> cut;
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    if (i == mover) continue;
    const Part& s = scene.parts[i];
    Near n{&s, i, s.world_vertices_at_rest(), {}, {}, s.translation};
    for (std::size_t k = 0; k < s.mesh.triangles.size(); ++k) {
      const Box b = tri_box(n.world, s.mesh.triangles[k], s.translation);
      if (b.overlaps(mbox)) n.tris.push_back(k), n.boxes.push_back(b);
    }
    if (n.tris.empty()) continue;
    if (mover_whole && s.triangle_count() <= whole_part_triangles) {
      std::vector<std::size_t> all(s.triangle_count());
      for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
      whole.parts.push_back(cut_part(s, n.world, all, s.translation, s.info.closed));
      whole_source.push_back(i);
    } else {
      n.index = i;
      cut.push_back(std::move(n));
    }
  }
  std::vector<std::size_t> mall(m.triangle_count());
  for (std::size_t k = 0; k < mall.size(); ++k) mall[k] = k;
  if (whole.parts.size() > 1) {
    whole.parts[0] = cut_part(m, mw, mall, t, m.info.closed);
    result = worse(result, reference(whole, whole_source, allow));
    if (result == Relation::Penetrating) return result;
  }
  if (cut.empty()) return result;
  const glm::dvec3 ext = mbox.hi - mbox.lo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
  std::sort(mall.begin(), mall.end(), [&](std::size_t a, std::size_t b) {
    return mboxes[a].lo[axis] + mboxes[a].hi[axis] < mboxes[b].lo[axis] + mboxes[b].hi[axis];
  });
  for (std::size_t at = 0; at < mall.size(); at += 64) {
    const std::vector<std::size_t> chunk(mall.begin() + at, mall.begin() + std::min(mall.size(), at + 64));
    Box cbox;
    for (std::size_t k : chunk) cbox.add(mboxes[k]);
    Scene mini;
    mini.parts.push_back(cut_part(m, mw, chunk, t, false));
    std::vector<std::size_t> source{mover};
    for (const Near& n : cut) {
      std::vector<std::size_t> keep;
      for (std::size_t j = 0; j < n.tris.size(); ++j)
        if (n.boxes[j].overlaps(cbox)) keep.push_back(n.tris[j]);
      if (!keep.empty())
        mini.parts.push_back(cut_part(*n.part, n.world, keep, n.translation, false)), source.push_back(n.index);
    }
    if (mini.parts.size() < 2) continue;
    result = worse(result, reference(mini, source, allow));
    if (result == Relation::Penetrating) return result;
  }
  return result;
}

struct SoakScene {
  std::string name;
  Scene scene;
  std::unique_ptr<Renderer> renderer;
  std::vector<std::size_t> movers;  // parts small enough for the brute force
};

Camera random_camera(std::mt19937_64& rng, const Scene& scene) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Bounds b = scene.bounds();
  const double r = std::max(b.radius(), 1e-6);
  const double az = u(rng) * 2.0 * M_PI, el = (-15.0 + 80.0 * u(rng)) * M_PI / 180.0;
  const glm::dvec3 dir(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
  Camera c;
  c.fov_deg = 35.0 + 20.0 * u(rng);
  c.target = b.center() + (glm::dvec3(u(rng), u(rng), u(rng)) - 0.5) * (0.3 * r);
  c.eye = c.target + dir * (r * (1.6 + 1.4 * u(rng)) / std::tan(c.fov_deg * M_PI / 360.0) * 0.6);
  c.up = {0.0, 1.0, 0.0};
  const double d = glm::length(c.eye - c.target);
  c.znear = std::max(d - 2.5 * r, d * 0.01);
  c.zfar = d + 2.5 * r;
  return c;
}

glm::dvec2 clamp_px(glm::dvec2 p) {
  return {std::clamp(std::round(p.x), 0.0, double(kVp.width - 1)),
          std::clamp(std::round(p.y), 0.0, double(kVp.height - 1))};
}

struct Stats {
  long steps = 0, drags = 0, contacts = 0, popped = 0, surface = 0, skipped_start = 0, misses = 0;
  long brute_checks = 0, stored_pairs = 0;
};

// OFS_SOAK_SEPARATE=1: lift the real models' interfering parts apart first (the drags then
// start clean) instead of dragging them as stored, with their stored interference.
bool separated_models() { return env_long("OFS_SOAK_SEPARATE", 0) != 0; }

Relation classify_now(const Scene& scene, std::size_t part, const glm::dvec3& t) {
  const std::vector<std::size_t> others = scene.other_parts(part);
  return classify(ExactMover(scene.parts[part]), t, ExactStatic(scene, others));
}

// The real models are split by material into parts that interpenetrate where they meet (every
// part of ToyCar, most of SheenChair). Lift each part that penetrates the ones placed before
// it straight up (+Y) until it clears the stack, so every part starts clean; the geometry,
// and so every triangle a drag can meet, stays as stored.
void separate_parts(Scene& scene) {
  std::vector<std::size_t> placed;
  double top = -1e300;
  for (std::size_t i = 0; i < scene.parts.size(); ++i) {
    if (!placed.empty()) {
      const Relation r = classify(ExactMover(scene.parts[i]), scene.parts[i].translation, ExactStatic(scene, placed));
      if (r == Relation::Penetrating) {
        const Bounds b = scene.part_bounds(i);
        scene.parts[i].translation.y += top - b.min.y + 0.05 * (b.max.y - b.min.y);
      }
    }
    placed.push_back(i);
    top = std::max(top, scene.part_bounds(i).max.y);
  }
}

// One random drag on `s`; returns the steps done (0 if no press hit a part).
int random_drag(SoakScene& s, std::mt19937_64& rng, long seed, int steps, Stats& st) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene& scene = s.scene;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const std::size_t part = s.movers[rng() % s.movers.size()];
    const Part& p = scene.parts[part];
    const Camera cam = random_camera(rng, scene);
    const auto& tri = p.mesh.triangles[rng() % p.mesh.triangles.size()];
    const glm::dvec3 c = (p.world_vertex(tri.x) + p.world_vertex(tri.y) + p.world_vertex(tri.z)) / 3.0;
    const glm::dvec3 px = cam.project(kVp, c);
    if (!(px.x >= 0 && px.y >= 0 && px.x < kVp.width && px.y < kVp.height && px.z > cam.znear)) continue;
    if (separated_models() && classify_now(scene, part, p.translation) == Relation::Penetrating) {
      ++st.skipped_start;
      continue;
    }
    DragOptions o;
    o.technique = parse_technique("ofs");
    std::unique_ptr<DragSession> session;
    const glm::dvec2 press(std::floor(px.x), std::floor(px.y));
    try {
      session = std::make_unique<DragSession>(scene, *s.renderer, part, cam, kVp, press, o);
    } catch (const Error&) {
      ++st.misses;  // the centroid is hidden behind another part
      continue;
    }
    const std::vector<std::size_t> others = scene.other_parts(part);
    const ExactMover mover(p);
    ExactStatic statics(scene, others);
    // The session's tolerance and stored pairs (as stored: models are not separated), and the
    // reference's own measure of each stored pair's depth at the press.
    const double tol = session->tolerance();
    statics.set_tolerance(tol);
    allow_stored_interference(mover, p.translation, statics, tol);
    Allowances allow{std::vector<double>(scene.parts.size(), tol), std::vector<bool>(scene.parts.size(), false)};
    for (const StoredPair& sp : session->stored_pairs()) {
      const Part& o = scene.parts[sp.part];
      // The reference's brute-force depth where it is affordable; past that the core's (stated).
      const bool small = double(p.triangle_count()) * double(o.triangle_count()) <= 4e6;
      // (The bisected depth is a lower bound within ~1e-12 of the pair's size: a relative slack
      // of 1e-9 keeps a part slid to exactly its allowance from reading deeper than stored.)
      allow.r[sp.part] = (small ? reference_depth(scene, part, p.translation, sp.part) * (1 + 1e-9) : sp.depth) + tol;
      allow.skip_volume[sp.part] = sp.volume;
      ++st.stored_pairs;
    }
    // The mouse path: a random walk through a few waypoints, in pixel steps of 1..12.
    glm::dvec2 at = press;
    std::vector<glm::dvec2> path;
    while (int(path.size()) < steps) {
      // Mostly toward a random point of another part (to slide over and into things), else anywhere.
      glm::dvec2 goal = at + glm::dvec2(u(rng) - 0.5, u(rng) - 0.5) * double(kVp.width) * 0.6;
      if (u(rng) < 0.7 && scene.parts.size() > 1) {
        const Part& o = scene.parts[others[rng() % others.size()]];
        const glm::uvec3 ot = o.mesh.triangles[rng() % o.mesh.triangles.size()];
        const glm::dvec3 q =
            cam.project(kVp, (o.world_vertex(ot.x) + o.world_vertex(ot.y) + o.world_vertex(ot.z)) / 3.0);
        if (q.z > cam.znear) goal = glm::dvec2(q.x, q.y);
      }
      goal = clamp_px(goal);
      const int n = 2 + int(rng() % 10);
      for (int k = 1; k <= n && int(path.size()) < steps; ++k)
        path.push_back(clamp_px(at + (goal - at) * (double(k) / n)));
      at = goal;
    }
    const bool trace = env_long("OFS_SOAK_TRACE", 0) != 0;
    if (trace)
      std::fprintf(stderr, "soak trace: scene %s part '%s' drag %ld press (%d,%d) eye %s target %s fov %.17g\n",
                   s.name.c_str(), p.name.c_str(), st.drags, int(press.x), int(press.y), hex(cam.eye).c_str(),
                   hex(cam.target).c_str(), cam.fov_deg);
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (trace)
        std::fprintf(stderr, "soak trace:   step %zu pixel (%d,%d) from t %s\n", i, int(path[i].x), int(path[i].y),
                     hex(session->part_translation()).c_str());
      const DragStep step = session->update(path[i]);
      const glm::dvec3 t = session->part_translation();
      if (trace) std::fprintf(stderr, "soak trace:     to t %s [%s]\n", hex(t).c_str(), moves_text(step.moves).c_str());
      const Relation exact = classify(mover, t, statics);
      const Relation brute = brute_force(scene, part, t, kWholePartTriangles, &allow);
      ++st.steps, ++st.brute_checks;
      st.contacts += exact == Relation::Contact;
      st.popped += step.mode == StepMode::Popped;
      st.surface += step.mode == StepMode::Surface;
      const std::string where = "seed " + std::to_string(seed) + " scene " + s.name + " part '" + p.name + "' drag " +
                                std::to_string(st.drags) + " step " + std::to_string(i) + " pixel (" +
                                std::to_string(int(path[i].x)) + "," + std::to_string(int(path[i].y)) + ") press (" +
                                std::to_string(int(press.x)) + "," + std::to_string(int(press.y)) + ") camera eye " +
                                hex(cam.eye) + " target " + hex(cam.target) + " fov " + std::to_string(cam.fov_deg) +
                                " t " + hex(t) + " mode " + to_string(step.mode);
      EXPECT_NE(exact, Relation::Penetrating) << "exact core: penetration at " << where;
      EXPECT_NE(brute, Relation::Penetrating) << "brute force: penetration at " << where;
      EXPECT_EQ(step.relation, exact) << "step reports " << to_string(step.relation) << ", classify says "
                                      << to_string(exact) << " at " << where;
      if (exact == Relation::Penetrating || brute == Relation::Penetrating) return int(i + 1);
    }
    session->commit(scene);
    ++st.drags;
    return steps;
  }
  return 0;
}

std::vector<SoakScene> load_scenes() {
  std::vector<SoakScene> out;
  const std::string m = std::string(OFS_SHARED_DIR) + "/data/gltf/";
  std::vector<std::pair<std::string, std::string>> sources;
  // (builtin:turned-assembly is the latency benchmark's scene: its 13k float-authored
  // triangles overlap in box so much that the brute force takes seconds a step; its fits are
  // those of turned-pin and turned-pin-stored, which are soaked.)
  for (const std::string& n : builtin_scene_names())
    if (n != "turned-assembly") sources.push_back({n, "builtin:" + n});
  sources.push_back({"SheenChair", m + "SheenChair/glTF/SheenChair.gltf"});
  sources.push_back({"GlamVelvetSofa", m + "GlamVelvetSofa/glTF-Binary/GlamVelvetSofa.glb"});
  sources.push_back({"ToyCar", m + "ToyCar/glTF/ToyCar.gltf"});
  sources.push_back({"OrientationTest", m + "OrientationTest/glTF/OrientationTest.gltf"});
  // Real CAD assemblies imported through OpenCASCADE (occt-misc), merged from their files, as
  // stored (the mal screw, nut and rod interfere at their fits).
  const std::string occ = "/usr/share/opencascade/data/occ/";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cad{
      {"occ-mal", {"mal_vis.brep", "mal_ecrou.brep", "mal_tige.brep"}},
      {"occ-pump", {"Pump_Nut.brep", "Pump_TopCover.brep"}}};
  for (const auto& [name, files] : cad) {
    std::vector<Scene> parts;
    for (const std::string& f : files)
      if (std::filesystem::exists(occ + f)) parts.push_back(load_scene(occ + f));
    if (parts.size() != files.size()) continue;  // occt-misc missing: the count check below says so
    SoakScene s;
    s.name = name;
    s.scene = merge_scenes(std::move(parts), occ + files.front());
    for (std::size_t i = 0; i < s.scene.parts.size(); ++i) s.movers.push_back(i);
    out.push_back(std::move(s));
  }
  for (const auto& [name, path] : sources) {
    SoakScene s;
    s.name = name;
    s.scene = load_scene(path);
    if (path.rfind("builtin:", 0) != 0 && separated_models()) separate_parts(s.scene);
    for (std::size_t i = 0; i < s.scene.parts.size(); ++i)
      if (s.scene.parts[i].triangle_count() <= kMaxMoverTriangles && s.scene.parts[i].triangle_count() > 0)
        s.movers.push_back(i);
    if (s.movers.empty()) continue;
    out.push_back(std::move(s));
  }
  return out;
}

// The independent check itself sees what it must: P resting on the background block of
// builtin:blocks is Contact, lifted is Separate, pushed 0.1 down is Penetrating, both with
// whole parts and with every part cut into chunks (crossings only); and it agrees with the
// exact core on those poses.
TEST(Soak, BruteForceSeesContactSeparationAndPenetration) {
  const Scene s = make_builtin_scene("blocks");
  const std::size_t p = s.part_index("P");
  for (std::size_t whole : {kWholePartTriangles, std::size_t(0)}) {
    EXPECT_EQ(brute_force(s, p, {0.0, 0.0, 0.0}, whole), Relation::Contact) << whole;
    EXPECT_EQ(brute_force(s, p, {0.0, 0.1, 0.0}, whole), Relation::Separate) << whole;
    EXPECT_EQ(brute_force(s, p, {0.0, -0.1, 0.0}, whole), Relation::Penetrating) << whole;
    EXPECT_EQ(brute_force(s, p, {-0.3, -0.1, 0.0}, whole), Relation::Penetrating) << whole;
  }
  EXPECT_EQ(classify_now(s, p, {0.0, 0.0, 0.0}), Relation::Contact);
  EXPECT_EQ(classify_now(s, p, {0.0, -0.1, 0.0}), Relation::Penetrating);
}

TEST(Soak, RandomDragsNeverPenetrateAndMemoryStaysFlat) {
  GlContext::shared_headless();
  std::vector<SoakScene> scenes = load_scenes();
  ASSERT_EQ(scenes.size(), builtin_scene_names().size() - 1 + 4 + 2) << "every scene loads (occt-misc installed?)";
  // Under ASan (make test-asan) the brute force runs ~5x slower: 200 steps there by default, and
  // never fewer than one full drag per scene (a new scene must not push the last ones out).
  const long one_round = long(scenes.size()) * kStepsPerDrag;
  const long total = env_long("OFS_SOAK_STEPS", std::max<long>(kSanitized ? 200 : 1000, one_round));
  const long seed = env_long("OFS_SOAK_SEED", 20240607);
  ASSERT_GT(total, 0);
  for (SoakScene& s : scenes) s.renderer = std::make_unique<Renderer>(s.scene);
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  Stats st;
  std::vector<long> per_scene(scenes.size(), 0);
  std::vector<double> per_scene_s(scenes.size(), 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  double rss_after_first_round = 0.0;
  std::size_t round_robin = 0;
  int idle = 0;
  while (st.steps < total && !::testing::Test::HasFailure()) {
    const std::size_t k = round_robin++ % scenes.size();
    const auto d0 = std::chrono::steady_clock::now();
    const int n = random_drag(scenes[k], rng, seed, int(std::min<long>(kStepsPerDrag, total - st.steps)), st);
    per_scene_s[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - d0).count();
    per_scene[k] += n;
    idle = n > 0 ? 0 : idle + 1;
    ASSERT_LT(idle, 5 * int(scenes.size())) << "no press hits a part any more (seed " << seed << ")";
    if (round_robin == scenes.size()) rss_after_first_round = rss_mb();
  }
  const double rss_end = rss_mb();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "soak: seed %ld, %ld steps in %ld drags (%.1f s; %ld contacts, %ld surface, %ld popped steps; %ld presses "
      "missed, %ld starts skipped as penetrating, %ld stored pairs); RSS %.1f MB after round 1, %.1f MB at "
      "the end\n",
      seed, st.steps, st.drags, secs, st.contacts, st.surface, st.popped, st.misses, st.skipped_start, st.stored_pairs,
      rss_after_first_round, rss_end);
  for (std::size_t k = 0; k < scenes.size(); ++k)
    std::printf("  %-18s %ld steps, %.1f s\n", scenes[k].name.c_str(), per_scene[k], per_scene_s[k]);
  EXPECT_GE(st.steps, total);
  for (std::size_t k = 0; k < scenes.size(); ++k)
    EXPECT_GT(per_scene[k], 0) << scenes[k].name << " got no drag steps (seed " << seed << ")";
  // Under ASan the allocator's quarantine grows RSS by design; LeakSanitizer checks leaks there.
  if (rss_after_first_round > 0.0 && !kSanitized) {
    EXPECT_LT(rss_end - rss_after_first_round, kRssSlackMb) << "memory grew over the soak";
  }
}

}  // namespace

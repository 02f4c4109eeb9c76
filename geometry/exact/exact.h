// The exact geometry core's public face: contact vs penetration, directional time of impact,
// pop, closest points and exact face planes, for a moving part that only translates against a
// static set of parts. Plain types here; CGAL lives behind this header in geometry/exact/*.cpp.
//
// Exactness contract: every decision (side, touching or crossing, inside or out) is made with
// exact predicates on the vertices as stored (doubles) plus the translation as given (doubles),
// with v + t evaluated exactly. Contact (touching surfaces, coplanar resting faces, a
// zero-clearance shaft in its hole) is never Penetrating. Open meshes have no inside.
//
// Contact tolerance (geometry/tolerance.h). Each static part carries an allowance r >= 0 (the
// scene's tolerance eps, or for a pair stored interfering its measured depth + eps). A triangle
// pair (T of the mover at x, U static) penetrates at r when no translation y in the cube
// [-r, r]^3 separates their relative interiors: x lies in the interior of P = U (+) (-T) shrunk
// by that cube, i.e. every facet gap g of P exceeds r |n|_1 (|n|_1 = |n_x| + |n_y| + |n_z|
// of the facet's normal n), which stays a rational test decided exactly. The closed-solid rules
// take the same margin: a coplanar same-orientation overlap must be deeper than r in the plane,
// and an inner-side triangle must reach deeper than r |n|_1 behind the face it touches. Rule 5
// (containment) needs no touch and is unchanged. Touching (Contact) does not depend on r; r = 0
// is exact contact. Time of impact (FirstPenetration), back-out and every query built on them
// use the same allowances, so a part resting on a float32 face tilted off every axis is in
// Contact, slides on it, and stays within r of it.
//
// What holds for every function below unless it says otherwise:
// - Inputs: ExactStatic and ExactMover copy what they use (rest vertices, each static part's
//   translation at construction); the Scene may change or go away afterwards (a static part moved
//   later needs a new set). Vertices, transforms and static translations must be finite (the
//   loaders check; not checked here: a non-finite vertex gives meaningless answers). A query's
//   translation t is checked only where a function says it throws; elsewhere a non-finite t
//   finds nothing (Separate, no hit, no contact; closest_points says what it costs then).
// - Empty input: a mover or static set with no non-degenerate triangle touches nothing (no
//   throw; nor does a set whose parts are all ignored, see ignore_part); each function says
//   what it returns then.
// - Cost: n, N = the mover's and the static set's triangles. The trees are bounding-volume
//   hierarchies over padded triangle boxes; queries walk pairs of their nodes.
// - Threads: queries on one ExactStatic write its memos (even const ones), so they must not run
//   concurrently, except one thread inside an ExactSideQueries scope beside one other thread.
//   An ExactMover keeps no query state.
// - Throws: ofs::Error where stated; ExactAbandoned inside an abandoned ExactSideQueries scope;
//   std::bad_alloc.
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// The exact core's own way to the structures behind ExactStatic and ExactMover (defined in
// geometry/exact/internal/kernel.h, which compiles only inside the core and its white-box tests).
namespace exact {
struct Access;
}

enum class Relation { Separate, Contact, Penetrating };
// "separate", "contact", "penetrating" (a static string).
const char* to_string(Relation r);

// The static side of a drag: the world-space triangles of some parts of a scene (at their
// current translations), with acceleration structures built once (at grab time).
// Degenerate triangles (exactly collinear vertices) are skipped. Face ids reported are the
// scene's global face ids (Part::first_face + triangle index: pass a finalized scene).
// Move-only; a moved-from set may only be destroyed.
class ExactStatic {
 public:
  // parts: indices into scene.parts, in any order (part k of the set is parts[k]; an empty list
  // gives an empty set). Allowances start at 0, no part ignored, certificates on.
  // Cost: O(N) (per-triangle filter data, a Morton-ordered linear BVH by radix sort, in parallel
  // chunks, geometry/parallel.h): about 0.2-0.3 s CPU and ~240 bytes a triangle at 1M; plus
  // compute_mesh_info (O(F log F)) for a part whose Part::info is not filled for its mesh.
  // Throws ofs::Error for an index out of range or a triangle indexing a vertex out of range.
  ExactStatic(const Scene& scene, const std::vector<std::size_t>& parts);
  ~ExactStatic();
  ExactStatic(ExactStatic&&) noexcept;
  // The non-degenerate triangles kept (ignored parts included). O(1).
  std::size_t triangle_count() const;

  // The parts of the set: k indexes the `parts` list given at construction. scene_part(k) is
  // parts[k]; it throws ofs::Error for k >= part_count(). O(1).
  std::size_t part_count() const;
  std::size_t scene_part(std::size_t k) const;
  // The setters below change what queries answer, so each one also invalidates the memos of
  // classify and time_of_impact. O(parts) or O(1).
  // The contact tolerance eps >= 0 (header above): every part's allowance becomes eps and its
  // volume rules are on (undoing set_allowance). Default 0. Throws ofs::Error for a negative or
  // non-finite eps.
  void set_tolerance(double eps);
  // Part k's allowance r >= 0 (a stored interference: its depth + eps) and whether the
  // closed-solid volume rules (2)-(5) apply to it (off for a stored containment, which no
  // depth measures). Throws ofs::Error for k out of range or a negative or non-finite r.
  void set_allowance(std::size_t k, double r, bool volume_rules = true);
  // Part k's current allowance and volume-rule switch. Throw ofs::Error for k out of range.
  double allowance(std::size_t k) const;
  bool volume_rules(std::size_t k) const;
  // Leaves part k out of classify, classify_part, time_of_impact, pop_toward, back_out,
  // part_contacts and faces_near (as if it were not in the set), or brings it back. Not yet
  // out of closest_points' and clearance_impact's distance searches, which still measure to it.
  // Throws ofs::Error for k out of range.
  void ignore_part(std::size_t k, bool ignored = true);
  // The cheap certificates that let time of impact and classify skip triangle pairs (a
  // triangle's plane with the other side's vertices beyond it, or within the allowance of it;
  // flat-node slabs; geometry/exact/toi.cpp, geometry/exact/classify.cpp). On by default; every answer is the
  // same without them (tests compare), only slower.
  void set_pair_certificates(bool on);
  // Global face ids of the set's (non-degenerate, not ignored) triangles whose world boxes
  // (padded outward by ~1e-12 x the coordinates' magnitude) meet the closed box [lo, hi], in no
  // particular order, each once. A box with lo > hi on some axis, or NaN, meets nothing (empty).
  // Cost: one walk of the tree's nodes that meet the box (the near-field queries of the drag's
  // fit snap).
  std::vector<std::uint32_t> faces_near(const glm::dvec3& lo, const glm::dvec3& hi) const;

  struct Impl;  // (geometry/exact/internal/kernel.h)

 private:
  friend struct exact::Access;
  std::unique_ptr<Impl> impl_;
};

// A scope for queries run beside another thread's on the same static sets (a drag's pop worked
// out ahead, src/core/drag_pop.cpp). While one lives on a thread, that thread's queries neither
// read nor write the sets' memos (classify's, time of impact's, and classify's contact witness),
// so they may run beside one other thread's queries on the same set (which otherwise must not
// run concurrently); and once *abandon (if given) is true, its queries stop by throwing
// ExactAbandoned (looked at every 32 triangle pairs that classify or time_of_impact evaluate,
// also inside the other queries; their own traversals, such as the distance searches of
// closest_points and clearance_impact, do not look). The answers are otherwise the same; only
// the memos' savings are lost. (closest_points with a known Contact still reads the contact
// witness: not for use in the scope.) Scopes nest (the innermost non-null abandon flag
// applies); *abandon must outlive the scope. O(1); never throws.
struct ExactAbandoned : std::exception {
  const char* what() const noexcept override { return "exact query abandoned"; }
};
class ExactSideQueries {
 public:
  explicit ExactSideQueries(const std::atomic<bool>* abandon = nullptr);
  ~ExactSideQueries();
  ExactSideQueries(const ExactSideQueries&) = delete;
  ExactSideQueries& operator=(const ExactSideQueries&) = delete;

 private:
  const std::atomic<bool>* outer_;
};

// Builds and drops the structures a drag of `scene` builds at its press (an ExactStatic of
// every part, an ExactMover of the largest), so that their memory is touched once, at load,
// and reused by the presses (geometry/huge_pages.h BlockCache): the first press then pays no
// page faults (a 1M-triangle static set: ~400 -> ~210 ms here). Cost: one build; keeps up to
// that memory (about 240 bytes a triangle) in the process. An empty scene does nothing.
// Throws as the two constructors do.
void prepare_exact_memory(const Scene& scene);

// The moving side: one part's triangles at its rest pose (transform applied, translation not);
// queries place it at a translation t (the part's own translation is not used). Degenerate
// triangles are skipped, as for ExactStatic. Each mover gets an id unique in the process (the
// memos' key), so a rebuilt mover never meets an old memo entry. Move-only; a moved-from mover
// may only be destroyed.
class ExactMover {
 public:
  // Cost: O(n), as for ExactStatic, plus compute_mesh_info when Part::info is not filled.
  // Throws ofs::Error for a triangle indexing a vertex out of range.
  explicit ExactMover(const Part& part);
  ~ExactMover();
  ExactMover(ExactMover&&) noexcept;
  // The non-degenerate triangles kept. O(1).
  std::size_t triangle_count() const;
  struct Impl;  // (geometry/exact/internal/kernel.h)

 private:
  friend struct exact::Access;
  std::unique_ptr<Impl> impl_;
};

// Separate, Contact or Penetrating for the mover at translation t, against the set's parts
// that are not ignored, each at its allowance. Empty mover or set, or a non-finite t: Separate.
// Cost: a tree-vs-tree traversal (stopping at the first certain penetration; when every part
// whose box meets the mover's only touches it box to box, at the first touch); near contact
// most triangle pairs are decided by a certified double-precision filter, the rest in
// intervals and, for undecided signs only, exactly; closed shells whose boxes nest add a ray
// cast each (rule 5). The set's memo of its last 8 answers (this mover, this exact t, no setter
// called since) answers again in O(1). Never throws ofs::Error.
Relation classify(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene);

enum class FeatureKind { None, MoverVertexStaticFace, StaticVertexMoverFace, EdgeEdge, FaceFace };

// A first contact along a direction. When !hit every other field keeps its default.
struct Impact {
  bool hit = false;
  double s = 0.0;  // parameter along d (the exact value rounded, see translation)
  // t0 + s*d as stored: the exact pose rounded to a Contact pose where a neighbouring double
  // pose is one, else stepped back toward the start until it does not penetrate. Penetrating
  // only when the start pose is (relation below); it may then be the start pose itself, while
  // s stays where the surfaces first meet (a contained start).
  glm::dvec3 translation{0.0};
  FeatureKind kind = FeatureKind::None;
  std::uint32_t static_face = 0;  // global face id of the static triangle involved
  std::uint32_t mover_face = 0;   // triangle index within the mover's part
  glm::dvec3 point{0.0};          // contact point (world, rounded)
  // Unit normal of the contact constraint (rounded from the exact facet normal of the
  // Minkowski difference that gave the bound): from `translation`, moving the mover by a small
  // delta with dot(normal, delta) < 0 makes this pair touch more deeply / penetrate. Used by
  // the drag to slide along blocking contacts (god-object projection). Zero when !hit.
  glm::dvec3 normal{0.0};
  // classify(translation): Contact; Separate when no double pose on the line touches exactly
  // (the exact contact is not representable); Penetrating only if the start pose penetrates.
  Relation relation = Relation::Separate;
};

enum class ImpactUntil {
  FirstTouch,        // smallest s where the surfaces first touch
  FirstPenetration,  // largest s such that no s' in [s_min, s] penetrates (slides along contacts)
};

// Directional time of impact: the smallest s in [s_min, s_max] at which the mover at t0 + s*d
// first touches (or first would penetrate, per `until`) the static scene. d need not be unit
// (s is in units of d). s_min = s_max asks about one pose; either end may be infinite (the
// search is clipped to where the swept boxes meet). A start pose t0 + s_min*d already touching
// gives s = s_min (FirstTouch); one that penetrates gives hit with relation Penetrating (s = s_min
// where surfaces cross there). Among exact ties the pair reported is the one whose static face
// meets d most head-on (face-to-face pairs first), then the smallest triangle indices.
// Returns hit=false if nothing is met in the interval (and for an empty mover or scene, or
// every part ignored).
// Cost: best-first over pairs of tree nodes by swept-box entry, stopping at the best bound found;
// exact ties of resting contacts (many coplanar pairs) are resolved in doubles where exact; then
// a classify or a few to verify the rounded pose (none when the exact pose is a double one and
// no shells nest). The set's memo of its last 8 queries answers the same line (mover, t0, d,
// s_min, until, no setter called since) in O(1) while the new s_max keeps the answer valid.
// Throws ofs::Error for a non-finite t0 or d, a zero d, or an empty or NaN [s_min, s_max].
Impact time_of_impact(const ExactMover& mover, const glm::dvec3& t0, const glm::dvec3& d, double s_min, double s_max,
                      const ExactStatic& scene, ImpactUntil until = ImpactUntil::FirstTouch);

// Pop (the paper's negative mindiff): from a pose t that penetrates, the pose along
// `toward_viewer` (a direction pointing from the scene to the eye; need not be unit) where the
// mover rests in contact on the foremost surface: start far enough along the direction that
// nothing is in front, then time_of_impact back. t need not penetrate: a Contact pose with
// nothing in front gives s = 0, a Separate pose behind a surface lands in front of it.
// Output: s >= 0 along toward_viewer (to the translation), relation Contact (Separate when the
// exact contact is not representable), normal and features as time_of_impact's (computed
// along -toward_viewer). Nothing when either side is empty, when nothing lies between t and
// beyond the static set's box along the line (already in front), or when the time of impact's
// pose penetrates. Cost: one time_of_impact (FirstTouch, memo included) over that segment. Throws
// ofs::Error for a non-finite t or direction, or a zero direction.
std::optional<Impact> pop_toward(const ExactMover& mover, const glm::dvec3& t, const glm::dvec3& toward_viewer,
                                 const ExactStatic& scene);
// Backing out: the smallest s >= 0 at which the mover at t + s*dir stops penetrating (dir need
// not be unit). t not penetrating (an empty side included): hit, s = 0, translation t,
// relation classify(t), kind None. Otherwise the candidate exits along the line (a pair's
// touch-interval end or crossing exit), in order, at most 256, each rounded and classified:
// the first that does not penetrate, relation Contact or Separate, normal = dir normalized (not
// a contact normal); past 256 tries, the far end beyond the static set's box (kind None).
// Nothing when that far end penetrates too. Known defect (reported under issue 14): an exit
// whose rounded pose still penetrates is not skipped; the rounding (round_pose, toi_pose.cpp)
// steps on along dir by doubling ulps until free, so translation can lie past the first exit
// and disagree with s (a pair's touch ending exactly at s = 0: s = 0, pose at 8, exit at 5).
// Cost: one classify; when penetrating, one traversal of every pair whose boxes meet along the
// whole segment (no early exit), then an exact pair solve and a classify or more per exit
// tried. No memo of its own. Throws ofs::Error for a non-finite t or dir, or a zero dir.
std::optional<Impact> back_out(const ExactMover& mover, const glm::dvec3& t, const glm::dvec3& dir,
                               const ExactStatic& scene);

// Closest points between the mover at t and the static scene (or one static face).
// The feature of its triangle each closest point lies on: a vertex, an edge, or the interior.
enum class ClosestFeature { Vertex, Edge, Face };
// "vertex", "edge", "face" (a static string).
const char* to_string(ClosestFeature f);
struct ClosestPoints {
  double distance = 0.0;  // 0 when touching or penetrating; +infinity when a side is empty
  glm::dvec3 on_mover{0.0}, on_static{0.0};
  std::uint32_t static_face = 0, mover_face = 0;
  // Which features realise it (within 1e-9 of the coordinates' scale: a point that close to a
  // vertex or an edge is on it): where the distance is realised over an area or a segment
  // (parallel faces straight across, parallel edges side by side), Face-Face or Edge-Edge;
  // otherwise where the two points lie. Meaningful when distance > 0.
  ClosestFeature mover_feature = ClosestFeature::Face, static_feature = ClosestFeature::Face;
};
// Cost: a depth-first branch-and-bound over the two trees by box distance (doubles; the
// distance is exact to the rounding of a triangle-triangle distance), then one classify to make
// a touch exactly 0: about one classify plus the triangle pairs within the distance found.
// Diagnostics and display, not a decision. Ignored parts are still measured (ExactStatic::
// ignore_part). only_static_face: that face alone (a global id); its distance is made exactly
// 0 when some mover triangle touches it exactly (tested only when the double distance is below
// 1e-6 x (1 + the coordinates' scale): O(n) exact pair tests then), no classify.
// Throws ofs::Error when only_static_face is not a non-degenerate face of the set.
// t must be finite: a non-finite t defeats the box pruning (every pair visited, O(n N)) and
// gives distance +infinity.
ClosestPoints closest_points(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene,
                             std::optional<std::uint32_t> only_static_face = std::nullopt);
// The same over the whole static scene when classify(mover, t, scene) is already known (the drag
// has it for every step): no classify again; `known` is trusted (anything but Separate gives
// distance 0). Contact, when the last classify of that pose on this set found it: the touching
// pair it met, O(1) (a part resting on a surface). Otherwise the search stops at the first pair
// closer than `stop_within` >= 0 (0: the least; Contact or Penetrating: the distance is 0
// anyway; Separate: the distance found is then within stop_within of the least). Never throws
// ofs::Error.
ClosestPoints closest_points(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene, Relation known,
                             double stop_within);

// Keep-clearance motion (issue 15): how far the mover at `from` can go along `move` (the
// fraction s in [0, 1]) without coming closer than `clearance` to any static triangle, by the
// Euclidean triangle-triangle distance (exact to its rounding), within `slack`: a triangle pair
// blocks where its distance would drop below its level - slack, and the move stops where it
// first reaches its level. A pair's level is `clearance`, or its distance at `from` where that
// is less (a part pressed while resting on the floor, a stored fit): it may not come closer.
// Per pair the distance along a translation is convex in s (the distance from a segment to a
// convex Minkowski difference), so the first crossing is found by a convex bracket search and
// bisection, and no move tunnels through anything, however long. normal: unit, from the
// blocking static feature toward the mover at the stop (the static face's, turned against the
// move, where the two touch). A part already within `slack` of the mover at `from` is left to
// time_of_impact (it cannot block here). Inputs: clearance > 0, slack >= 0 (1e-3 x slack is
// the bisection's precision, at most 80 halvings); ignored parts are still measured
// (ExactStatic::ignore_part). Output: hit=false, s = 1 when nothing blocks, and for an empty
// side, clearance <= 0 or NaN, a zero move, a non-finite from or move, or a move ~1e60 times
// longer than the clearance (past the bracket search's 200 halvings). Never throws ofs::Error.
// Cost: every triangle pair whose boxes come within clearance + slack of each other somewhere
// on the move (a triangle distance each at `from`), and for those not already within slack a
// convex bracket search and bisection of a few dozen triangle-triangle distances.
struct ClearanceImpact {
  bool hit = false;
  double s = 1.0;
  glm::dvec3 normal{0.0};
  std::uint32_t static_face = 0;
};
ClearanceImpact clearance_impact(const ExactMover& mover, const glm::dvec3& from, const glm::dvec3& move,
                                 const ExactStatic& scene, double clearance, double slack);

// classify against static part k alone (the others left out), at its allowance; an ignored
// part k (or an empty side) gives Separate. No memo (neither read nor written). Cost:
// classify's, over part k's subtrees. Throws ofs::Error for k out of range.
Relation classify_part(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene, std::size_t k);

// One static part's contact with the mover, for interference reports and stored pairs.
struct PartContact {
  std::size_t part = 0;                    // k: index into the static set's parts
  std::size_t scene_part = 0;              // index into scene.parts
  Relation relation = Relation::Separate;  // the part alone, at its allowance
  // How deep the deepest triangle pair penetrates (the largest r at which it still would: the
  // max-norm depth of the header above), an upper bound in doubles; 0 when no pair does (a
  // containment without crossing surfaces). Measured at r = 0: a part in Contact within its
  // allowance still reports its depth.
  double depth = 0.0;
  // The witness: a point where that pair meets (rounded), the static face (global id) and the
  // mover face (triangle index in its part); for a contact without depth, a touching pair; for
  // a containment with no touching pair, the mover's first vertex, the part's first face, 0.
  glm::dvec3 point{0.0};
  std::uint32_t static_face = 0, mover_face = 0;
};
// Every static part that the mover at t touches or penetrates (containment included), in
// part order; ignored parts left out. Empty for an empty side or a non-finite t. Cost: one full
// traversal of the overlapping pairs (no early exit), the depth of each penetrating pair, and
// one classify_part per part whose box meets the mover's. Never throws ofs::Error.
std::vector<PartContact> part_contacts(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene);
// Stored interference: every part that penetrates the mover at t at its allowance (the scene's
// tolerance eps, set before) gets the allowance depth + eps, and if the volume rules still
// make it penetrate, they are turned off for it; so the mover at t is not Penetrating, may be
// pulled apart along the fit and pushed back to exactly t, but no pair may go deeper than it
// was stored (+ eps). A part's allowance never shrinks (max of its allowance and depth + eps).
// Returns those parts' contacts as measured (relation Penetrating); changes the set as the
// setters do (memos invalidated). Cost: part_contacts plus one classify_part per part stored.
// Throws ofs::Error for a negative or non-finite eps.
std::vector<PartContact> allow_stored_interference(const ExactMover& mover, const glm::dvec3& t, ExactStatic& scene,
                                                   double eps);

// The supporting plane of a scene face through its stored vertices: unit normal (outward for
// CCW faces) and a point on it. Nothing for a degenerate (zero-area) face, decided exactly.
// face_id: a global face id of the (finalized) scene; the plane is at the part's current
// translation (Part::world_vertex), normal rounded from the double cross product, point = the
// first vertex. A face whose own or world vertices are degenerate, or that has a non-finite
// vertex, gives nothing. Cost: O(1). Throws ofs::Error for a face id out of range or a
// triangle indexing a vertex out of range.
struct FacePlane {
  glm::dvec3 normal{0.0};
  glm::dvec3 point{0.0};
};
std::optional<FacePlane> face_plane(const Scene& scene, std::uint32_t face_id);

}  // namespace ofs

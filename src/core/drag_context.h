// DragContext: what every drag technique shares for one drag of one part, made at the press:
// the camera and viewport, the static scene's item/depth buffers, the exact structures (the
// static set, the moving part or group, the collision check, the fit snap's face cache), the
// grab point, the stored interferences and the part's pose now, with the plane move, the snap
// and the checks every technique is built from. DragSession owns it and a technique
// (src/core/drag_technique.h) moves the part through it, one step at a time.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/camera.h"
#include "geometry/exact/exact.h"
#include "geometry/scene.h"
#include "render/renderer.h"
#include "src/core/collision_check.h"
#include "src/core/drag_types.h"
#include "src/core/fit_snap.h"

namespace ofs {

// DragOptions::keep_clearance > 0 needs the OFS technique with the exact check: throws
// ofs::Error saying so otherwise.
void check_keep_clearance(double keep_clearance, const Technique& t, CollisionCheck c);

struct DragContext {
  // The press (DragSession's constructor): renders the static front image, builds the exact
  // structures (on a second thread meanwhile), finds the grab point and the stored pairs.
  // Throws ofs::Error if the part index is out of range, the press is outside the viewport or
  // misses the part, or an option is invalid (DragOptions says which). `scene` and `renderer`
  // must outlive the context.
  DragContext(const Scene& scene, Renderer& renderer, std::size_t part, const Camera& camera, const Viewport& viewport,
              glm::dvec2 press, const DragOptions& options);
  ~DragContext();
  DragContext(const DragContext&) = delete;
  DragContext& operator=(const DragContext&) = delete;

  // ---- what the press made (read by the techniques; the scene is never written) ----
  const Scene& scene;
  Renderer& renderer;
  std::size_t part;
  Camera camera;
  Viewport viewport;
  DragOptions options;
  ItemDepth static_front;  // the static scene's front faces (the surfaces the user can see)
  std::unique_ptr<ExactStatic> exact_static;
  std::shared_ptr<const ExactMover> exact_mover;
  // Flush-face corrections into fits, built here (its set-up overlaps the mover's build); the
  // tight-fit guide's, and keep-clearance's centring in a bore.
  std::unique_ptr<FitSnap> fit_snap;
  // The technique's interpenetration check (exact or framebuffer); DragStep::relation is
  // always the exact classification, so that a framebuffer run reports what really happened.
  std::unique_ptr<CollisionChecker> checker;
  std::vector<std::size_t> riders;        // the ride-along group's other parts (scene indices)
  std::vector<std::size_t> static_parts;  // exact_static's parts (scene indices), in its order
  Part mover_part;                        // the dragged part, or its group as one part (ride_along.h)
  std::vector<glm::dvec3> rest_vertices;  // its world vertices at rest
  Bounds rest_box;                        // their box
  glm::dvec3 start_translation{0.0};      // the part's translation at the press
  glm::dvec3 grab_press{0.0};             // the grab point at the press (world)
  double tolerance = 0.0;                 // the contact tolerance
  std::vector<StoredPair> stored;         // pairs interfering at the press
  std::vector<std::size_t> stored_k;      // their indices in exact_static
  double scene_size = 1.0;                // bounding-sphere diameter: bounds for snaps and pops
  double tie_tolerance = 0.0;             // raster depth tolerance
  double begin_ms = 0.0;

  // ---- the drag's state, carried from step to step ----
  glm::dvec3 translation{0.0};                  // the part's world translation now (all poses are world translations)
  glm::dvec2 prev_pixel{0.0};                   // the last step's pixel (the press's before the first)
  std::optional<std::uint32_t> current_face;    // the movement surface the part is on
  Relation last_relation = Relation::Separate;  // of the last step's pose
  // Framebuffer check only (it cannot measure a stored interference): pressed while
  // interpenetrating, the part moves without the check until clear.
  bool stuck = false;
  // The step's work budget: this thread's exact work count (ExactStats::work) at which its
  // guidance stops (0: none; DragOptions::step_work_budget).
  std::uint64_t step_work_until = 0;
  bool over_budget() const;

  // ---- what every technique is built from ----
  Ray ray_at(glm::dvec2 pixel) const;        // through the pixel's centre
  void check_pixel(glm::dvec2 pixel) const;  // throws ofs::Error outside the viewport
  glm::dvec3 grab_point(const glm::dvec3& t) const { return grab_press + (t - start_translation); }
  // Rider r's translation when the part is at t: its own at the press, moved as the part was.
  glm::dvec3 rider_at(std::size_t rider, const glm::dvec3& t) const;
  // The back-face image at pose t (the paper's step 2), in the moving part's (or group's)
  // screen rectangle.
  ItemDepth back_image(const glm::dvec3& t) const;
  Relation relation_at(const glm::dvec3& t) const;  // exact classification against the static set
  // The stored pairs (scene part indices) interfering deeper than the tolerance at t.
  std::vector<std::size_t> engaged_at(const glm::dvec3& t) const;
  // The free-space plane's normal: the world axis most parallel to the view direction.
  glm::dvec3 free_plane_normal() const;
  // The translation that puts the grab point on the ray in the plane through it with this
  // normal (exactly in the plane: an axis plane's coordinate is kept bit for bit). Nothing where
  // the ray misses the plane in front of the eye.
  std::optional<glm::dvec3> move_on_plane(const glm::dvec3& normal, const Ray& ray) const;
  // The part's lowest point along unit normal n at translation t (min over its vertices of n.x).
  double lowest_along(const glm::dvec3& n, const glm::dvec3& t) const;
  // The snap: on along the ray from t until the part would penetrate (its contact then holds it).
  std::optional<Impact> snap_along(const glm::dvec3& t, const Ray& ray) const;
  // The paper's step 5, the check of a move: whether `to` penetrates; with the exact check, a
  // move longer than tuning::kSubstepWidth of the part's width along it is also checked at poses
  // on the way (a quick mouse jump does not carry the part through a table).
  bool move_blocked(const glm::dvec3& from, const glm::dvec3& to) const;
  // In front of what the ray meets from t (toward the viewer), or nothing.
  std::optional<glm::dvec3> pop_along(const glm::dvec3& t, const Ray& ray) const;
  // The size of a pixel (world units) at the depth of the grab point of pose t.
  double pixel_size_at(const glm::dvec3& t, const Ray& ray) const;
};

}  // namespace ofs

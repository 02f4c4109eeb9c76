// Fit snap: the small sideways correction that makes faces of the moving part flush with
// antiparallel faces of the scene (a shaft's facets on its hole's walls, a key in its slot),
// found by voting, so that a part stuck at the mouth of a zero-clearance fit, off its axis by
// less than a pixel or two, can be centred and go in. The exact core checks every proposal.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "geometry/exact/exact.h"
#include "geometry/huge_pages.h"
#include "geometry/scene.h"

namespace ofs {

class FitSnap {
 public:
  // Precomputes the moving part's face planes at rest (unit normals, offsets). Degenerate
  // triangles are skipped. `others` holds the static parts (every part but this one, as the
  // drag's exact check has them): its tree finds the static faces near the part. `tolerance`:
  // the contact tolerance eps (geometry/tolerance.h); face pairs within it are one plane.
  // Cost: O(mover triangles). Scene and others must outlive the FitSnap, and the static parts
  // stay where they are meanwhile (their faces are cached, as a drag's are).
  FitSnap(const Scene& scene, std::size_t part, const ExactStatic& others, double tolerance = 0.0);

  // Corrections d with |d| <= reach, best first: first the equal-clearance centrings for the
  // axes most face pairs run along (a hole's walls); then each correction that makes two face
  // pairs (a static face near the part and a mover face with the opposite normal, within
  // 1e-9; pairs whose planes agree within eps count once) coplanar, ranked by how many pairs it makes coplanar, then by
  // how many run along its axis, then by |d|. Cost: one tree query for the static faces within reach of the part's box
  // at t (each face's plane and its antiparallel mover faces are found once, on its first use, and cached), plus O(P^3)
  // over the P flush pairs within reach (at most 64 kept, the nearest, for the voting).
  struct Correction {
    glm::dvec3 d{0.0};     // the sideways correction
    glm::dvec3 axis{0.0};  // unit line along which the two proposing face pairs stay flush
    int support = 0;       // face pairs made coplanar
    int prism = 0;         // face pairs whose normals are orthogonal to the axis (a fit's walls)
  };
  std::vector<Correction> corrections(const glm::dvec3& t, double reach) const;

  // Round fits tessellated separately (a 41-gon pin in a 48-gon bore: no face pairs are flush).
  // For each of the part's own round axes (its walls surround it: a shaft's, found once at
  // construction), the static faces near the part within ~3 deg of running along it refine the
  // axis (the direction their normals are most orthogonal to), those within ~1 deg of it form
  // the static ring when they surround it, and the part's faces along it its ring; the
  // correction orthogonal to the axis puts the part's ring centre (area-weighted centroid) on
  // the static ring's. One correction per axis (support = prism = the static walls), at most
  // two. Cost: one tree query for the static faces near the part, O(those + mover triangles);
  // where a ring is round, the faces within the part's box grown by half its size too, from a
  // superset kept while the next boxes lie inside it (wide_faces).
  std::vector<Correction> ring_centrings(const glm::dvec3& t, double reach) const;
  // The part's own round axes (unit, at most two; empty for a part with none), the seeds of
  // ring_centrings: a caller can skip the scan when none suits it.
  const std::vector<glm::dvec3>& round_axes() const { return mover_axes_; }

  // The first correction with three or more face pairs along its axis (a fit, not a floor and
  // a wall) whose pose t + d (snapped onto the nearest dyadic grid point where one is within
  // 1e-6 reach, see snap_to_dyadic) does not penetrate (exact classification), among the best 8.
  struct Flush {
    glm::dvec3 translation{0.0};
    glm::dvec3 axis{0.0};  // the correction's axis (a hole's), components below 1e-9 dropped
  };
  // `wanted`, when given, must also accept the pose and its axis (the drag: the fit's line
  // passes near the cursor's ray).
  // ring_reach: how far the ring centrings (ring_centrings) may reach, when more than `reach`.
  std::optional<Flush> flush_pose(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t, double reach,
                                  const std::function<bool(const Flush&)>& wanted = {}, double ring_reach = 0.0) const;

 private:
  struct Plane {
    glm::dvec3 n;  // unit normal
    double h;      // n . x on the plane (mover: at rest)
  };
  // A static face's world data, cached on first use, and its flush partners, on the first use
  // that needs them (the ring centrings scan many more faces than the flush pairs: around a part
  // inside a large one, a car's glass in its body, 91k faces, most never paired).
  struct StaticTri {
    Bounds box;         // world box
    glm::dvec3 n{0.0};  // unit normal
    double h = 0.0;
    glm::dvec3 centroid{0.0};
    double area = 0.0;
    std::uint32_t first_partner = 0, partner_count = 0;  // mover faces antiparallel to it (in partners_)
    bool ok = false;                                     // not degenerate
    bool paired = false;                                 // first_partner and partner_count are set
  };
  static std::int64_t cell_key(std::int64_t qx, std::int64_t qy, std::int64_t qz);  // 1e-3 grid cell
  void find_mover_axes();
  // A static face's corners in the world; *degenerate: marked so in its part's MeshInfo.
  std::array<glm::dvec3, 3> world_corners(std::uint32_t face, bool* degenerate = nullptr) const;
  const StaticTri& static_tri(std::uint32_t face) const;
  const StaticTri& static_tri_paired(std::uint32_t face) const;  // with its partners
  // The static faces whose boxes come within `pad` of the part's box at t, by face id.
  std::vector<std::uint32_t> faces_near(const glm::dvec3& t, double pad) const;
  // A superset of the faces within `grow` of mover_box whose normals lie within kWideAlong
  // (fit_snap.cpp) of orthogonal to one of the part's round axes, by face id, each cached
  // (static_tri): those of a box a quarter larger each way, kept while the drag's next boxes
  // lie inside it (the ring centrings' wide scan: around a part inside a large one, the whole
  // of that).
  const std::vector<std::uint32_t>& wide_faces(const Bounds& mover_box, double grow) const;

  const Scene& scene_;
  std::size_t part_;
  const ExactStatic& others_;
  double tolerance_ = 0.0;
  double size_ = 1.0;  // the diagonal of the part's box
  std::vector<Plane> mover_planes_;
  // Mover faces by normal cell: cell key << kFaceBits | face, sorted (by key, then face),
  // looked up by range (a key is below 2^36, a face below 2^28).
  static constexpr int kFaceBits = 28;
  std::vector<std::uint64_t> by_normal_;
  std::vector<glm::dvec3> rest_;
  Bounds rest_box_;                         // the part's box at rest
  std::vector<glm::dvec3> mover_axes_;      // the part's round axes (find_mover_axes), best first
  mutable std::vector<std::int32_t> slot_;  // per global face id: index into tris_, or -1
  // (Big blocks, reused by the next presses: around a part inside a large one, a car's glass
  // in its body, the wide scan caches ~30k faces of the 97k in its box, 4 MB.)
  mutable BigVector<StaticTri> tris_;
  mutable std::vector<std::uint32_t> partners_;
  mutable Bounds wide_box_;  // wide_faces' query box
  mutable std::vector<std::uint32_t> wide_faces_;
};

}  // namespace ofs

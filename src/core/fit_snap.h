// Fit snap: the small sideways correction that makes faces of the moving part flush with
// antiparallel faces of the scene (a shaft's facets on its hole's walls, a key in its slot),
// found by voting, so that a part stuck at the mouth of a zero-clearance fit, off its axis by
// less than a pixel or two, can be centred and go in. The exact core checks every proposal.
#pragma once
#include <functional>
#include <optional>
#include <vector>

#include "geometry/exact.h"
#include "geometry/scene.h"

namespace ofs {

class FitSnap {
 public:
  // Precomputes the moving part's face planes at rest (unit normals, offsets). Degenerate
  // triangles are skipped. Cost: O(mover triangles).
  FitSnap(const Scene& scene, std::size_t part);

  // Corrections d with |d| <= reach, best first: each makes two face pairs (a static face
  // near the part and a mover face with the opposite normal, within 1e-9) coplanar; ranked
  // by how many pairs it makes coplanar (a zero-clearance hole's walls all agree on its
  // centre), then by how many run along its axis (the walls of a hole), then by |d|.
  // Cost: O(static triangles) to find the faces near the part at t (box test), plus O(P^3)
  // over the P planar pairs within reach (at most 64 kept, the nearest).
  struct Correction {
    glm::dvec3 d{0.0};     // the sideways correction
    glm::dvec3 axis{0.0};  // unit line along which the two proposing face pairs stay flush
    int support = 0;       // face pairs made coplanar
    int prism = 0;         // face pairs whose normals are orthogonal to the axis (a fit's walls)
  };
  std::vector<Correction> corrections(const glm::dvec3& t, double reach) const;

  // The first correction whose pose t + d (snapped onto the nearest dyadic grid point where
  // one is within 1e-6 reach, see snap_to_dyadic) does not penetrate (exact classification).
  struct Flush {
    glm::dvec3 translation{0.0};
    glm::dvec3 axis{0.0};  // the correction's axis (a hole's), components below 1e-9 dropped
  };
  // `wanted`, when given, must also accept the pose and its axis (the drag: the fit's line
  // passes near the cursor's ray).
  std::optional<Flush> flush_pose(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t,
                                  double reach, const std::function<bool(const Flush&)>& wanted = {}) const;

 private:
  struct Plane {
    glm::dvec3 n;  // unit normal
    double h;      // n . x on the plane (mover: at rest)
  };
  const Scene& scene_;
  std::size_t part_;
  std::vector<Plane> mover_planes_;
  std::vector<glm::dvec3> rest_;
};

}  // namespace ofs

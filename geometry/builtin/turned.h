// Float-authored turned fits: scenes of the kind a CAD export writes (every part turned off
// every axis, float32 world coordinates, the fitting surfaces tessellated separately), made in
// code so that tests and benchmarks can hold the exact core to the data users load.
#pragma once
#include <glm/glm.hpp>

#include "geometry/scene.h"

namespace ofs {

// A pin and a block with a through hole, turned and rounded to float32 as a whole.
struct TurnedFitParams {
  double clearance = 0.003;             // radial clearance / pin radius (0.003: 0.3%); < 0: interference
  int hole_segments = 48;               // polygon of the hole
  int pin_segments = 41;                // polygon of the pin (another count: tessellated separately)
  bool chamfer = true;                  // 45 deg chamfers on the hole's mouth and the pin's tip
  glm::dvec3 turn_axis{0.3, 0.2, 0.9};  // the turn applied to the whole scene (any direction)
  double turn_deg = 20.0;               // angle of that turn: the hole's axis leaves vertical by ~this
  bool seated = false;                  // the pin starts in the hole, seated (else beside it, on the block's top)
  bool wall = false;                    // add "wall": a block standing on the top beside the hole
};

// What a test needs to know of the scene, in world coordinates (doubles, before rounding).
struct TurnedFitInfo {
  glm::dvec3 hole_top{0.0};          // where the hole's axis meets the block's top face
  glm::dvec3 axis{0.0, 1.0, 0.0};    // the hole's axis, unit, pointing out of the top
  glm::dvec3 pin_tip{0.0};           // the pin's tip centre at translation 0
  glm::dvec3 seat_translation{0.0};  // the translation that seats the pin on the hole's axis
  double pin_radius = 0.0, hole_radius = 0.0, shaft_length = 0.0;
  glm::dmat3 rotation{1.0};  // the turn
};

// Parts: "block" (0.08 x 0.02 x 0.08, hole of radius r (1 + clearance) on its local y axis),
// "pin" (shaft radius r = 0.005, length 0.03, head radius 0.008 and 0.006 high), optionally
// "wall" (0.02 x 0.03 x 0.06 standing on the top at 0.028 from the axis, on the side away from
// the pin). Every vertex is a world coordinate rounded to float32 (transforms are identity),
// and scene.float32_data is set. Throws ofs::Error for a clearance <= -0.5 or >= 0.5, fewer than
// 8 segments, or a zero turn axis.
Scene make_turned_fit(const TurnedFitParams& params, TurnedFitInfo* info = nullptr);

// A float-authored turned assembly for benchmarks and soaks: `fits` blocks in a row along the
// turned x axis (0.1 apart) above a "floor" plate (its top 1 mm below the seated pin's tip;
// the blocks hover, as parts placed in a CAD assembly do), each with a chamfered hole (96-gon, clearance
// 0.3%) and its pin (89-gon) beside it; the first pin is stored seated with a 0.2% press fit
// (interfering, as CAD exports store them). Parts "floor", "block-K", "pin-K" (K = 1..fits).
// About 1,850 triangles a fit (7 fits: ~13k). The same turn and float32 rounding as
// make_turned_fit; info (optional) describes fit 1 (its pin seated). Throws ofs::Error for
// fits < 1.
Scene make_turned_assembly(int fits, const glm::dvec3& turn_axis = {0.3, 0.2, 0.9}, double turn_deg = 20.0,
                           TurnedFitInfo* info = nullptr);

}  // namespace ofs

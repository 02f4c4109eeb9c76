// Dimensions of the built-in scenes (metres) that tests and benchmarks need, mostly of
// `bolt-plate` and `bolt-plate-loose` (to place the bolt on the hole's axis) and the tables' top.
// Every value is on the 2^-32 m grid (snap_to_grid), so sums of them are exact doubles.
// The scenes themselves are documented in geometry/builtin/scenes.cpp.
#pragma once
#include "geometry/mesh_builders.h"

namespace ofs::builtin {

// The tables' top (chair-table, chair-backrest, tray-cups): y in [0.72, kTableTop].
constexpr double kTableTop = snap_to_grid(0.75);

// Polygonisation shared by the hole and the shaft: unit_circle(kBoltSegments, kBoltPhase).
// 48 segments put a vertex at every multiple of 7.5 deg, so the plate's square outline
// (corners at 45 deg + k 90 deg) and the hex head (corners at k 60 deg) hit it exactly.
constexpr int kBoltSegments = 48;
constexpr double kBoltPhase = 0.0;

constexpr double kBoltRadius = snap_to_grid(0.005);         // r: shaft radius = tight hole radius
constexpr double kLooseHoleRadius = snap_to_grid(0.00505);  // 1.01 r (bolt-plate-loose)
constexpr double kChamfer = snap_to_grid(0.001);            // 45 deg: hole entry and bolt tip

// The plate: a square slab centred on the hole's axis, which is vertical through (x, z) =
// (kHoleX, kHoleZ); bottom at y = 0, top at y = kPlateThickness. The part's frame is the world.
constexpr double kPlateHalfWidth = snap_to_grid(0.04);
constexpr double kPlateThickness = snap_to_grid(0.01);
constexpr double kHoleX = 0.0;
constexpr double kHoleZ = 0.0;

// The bolt, in its own frame: axis along y through x = z = 0, tip at y = 0, shaft (radius r,
// chamfered tip: radius r - kChamfer at y = 0, r from y = kChamfer) up to the head's underside
// at y = kShaftLength, hex head (corners at k 60 deg) up to y = kShaftLength + kHeadHeight.
constexpr double kShaftLength = snap_to_grid(0.02);
constexpr double kHeadAcrossFlats = snap_to_grid(0.016);
constexpr double kHeadHeight = snap_to_grid(0.0065);
// Where the bolt starts: its frame's origin (tip centre) in the world, standing on the plate's
// top beside the hole. Translating it by (kHoleX - kBoltStartX, dy, kHoleZ - kBoltStartZ) puts it
// on the hole's axis: dy = 0 has the tip at the plate's top (entering the hole), dy = -kShaftLength
// has it seated (head underside on the plate's top, tip kShaftLength - kPlateThickness below the
// plate). For bolt-plate, dy in (-2 kChamfer, 0] is Separate (only the chamfered tip is in the
// hole's chamfered mouth) and every dy in [-kShaftLength, -2 kChamfer] is a zero-clearance Contact
// (the shaft's wall lies in the hole's wall); any lateral offset there penetrates.
constexpr double kBoltStartX = snap_to_grid(0.025);
constexpr double kBoltStartY = kPlateThickness;
constexpr double kBoltStartZ = 0.0;

}  // namespace ofs::builtin

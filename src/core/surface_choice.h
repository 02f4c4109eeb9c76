// Choosing the movement surface from the raster (the paper's Figure 4), on CPU arrays:
// over the pixels the moving part's back faces cover, shifted by the mouse delta, compare
// with the static scene's front faces and keep the smallest depth difference.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "render/renderer.h"

namespace ofs {

struct SurfaceCandidate {
  std::uint32_t face = 0;  // global face id of the static face
  double diff = 0.0;       // static front depth - moving back depth (>= 0: behind the part)
  int x = 0, y = 0;        // viewport pixel (top-left origin) of the static surface
};

struct SurfaceChoiceOptions {
  int shift_x = 0, shift_y = 0;               // mouse delta since the back-face image was rendered
  bool allow_negative = false;                // the pop: also surfaces in front of the back faces
  std::optional<std::uint32_t> current_face;  // the bias: a tie keeps the current surface
  double tie_tolerance = 0.0;                 // depth differences within this count as equal/zero
  std::size_t max_candidates = 4;             // distinct faces returned, best first
};

// The paper's pseudo-code (Figure 4) with the depth difference measured as "how far behind
// the part's back face the static surface lies": diff = f[j] - b[i] in linear eye depth, for
// each covered back pixel i and its shifted static pixel j = i + shift. (The paper writes
// b - f in its depth buffer's convention; the quantity is the same.) Differences down to
// -tie_tolerance count as 0 (resting contact rasterised with float noise). Returns the
// candidates, best first: smallest non-negative diff (or smallest diff overall when
// allow_negative), ties within tie_tolerance won by current_face; at most one entry per face.
// Empty: no static surface behind the part (free space).
// Cost: O(pixels of `back`), no allocation beyond the result.
std::vector<SurfaceCandidate> choose_surface(const ItemDepth& static_front, const ItemDepth& back,
                                             const SurfaceChoiceOptions& options);

// The foremost static surface overlapping the part's (shifted) image, regardless of depth:
// the paper's first alternative ("visible"). Candidates ordered by front depth.
std::vector<SurfaceCandidate> choose_visible_surface(const ItemDepth& static_front, const ItemDepth& back,
                                                     const SurfaceChoiceOptions& options);

}  // namespace ofs

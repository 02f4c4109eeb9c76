// Movement-surface choice on CPU item/depth arrays (the paper's Figure 4).
#include "src/core/surface_choice.h"

#include <algorithm>
#include <unordered_map>

namespace ofs {

namespace {

// Scans the covered pixels, keeps each face's best (lowest-score) pixel, and returns the
// faces ordered best first; ties within the tolerance go to the current face (the bias).
template <class Score>
std::vector<SurfaceCandidate> scan(const ItemDepth& front, const ItemDepth& back, const SurfaceChoiceOptions& o,
                                   Score score) {
  std::unordered_map<std::uint32_t, SurfaceCandidate> per_face;
  // Buffers may cover only rectangles of the viewport (x0, y0): compare in viewport pixels.
  for (int y = 0; y < back.height; ++y) {
    const int fy = y + back.y0 + o.shift_y - front.y0;
    if (fy < 0 || fy >= front.height) continue;
    for (int x = 0; x < back.width; ++x) {
      if (back.item_at(x, y) == 0) continue;
      const int fx = x + back.x0 + o.shift_x - front.x0;
      if (fx < 0 || fx >= front.width) continue;
      const std::uint32_t item = front.item_at(fx, fy);
      if (item == 0) continue;
      double value;
      if (!score(front.depth_at(fx, fy), back.depth_at(x, y), value)) continue;
      const SurfaceCandidate c{item - 1, value, fx + front.x0, fy + front.y0};
      auto [it, inserted] = per_face.try_emplace(c.face, c);
      if (!inserted && value < it->second.diff) it->second = c;
    }
  }
  std::vector<SurfaceCandidate> out;
  out.reserve(per_face.size());
  for (auto& kv : per_face) out.push_back(kv.second);
  std::sort(out.begin(), out.end(), [](const SurfaceCandidate& a, const SurfaceCandidate& b) {
    return a.diff != b.diff ? a.diff < b.diff : a.face < b.face;  // deterministic order
  });
  // The bias: if the current face is within the tolerance of the best, it goes first.
  if (!out.empty() && o.current_face) {
    for (std::size_t i = 1; i < out.size() && out[i].diff <= out[0].diff + o.tie_tolerance; ++i) {
      if (out[i].face == *o.current_face) {
        std::rotate(out.begin(), out.begin() + i, out.begin() + i + 1);
        break;
      }
    }
  }
  if (out.size() > std::max<std::size_t>(o.max_candidates, 1)) out.resize(std::max<std::size_t>(o.max_candidates, 1));
  return out;
}

}  // namespace

std::vector<SurfaceCandidate> choose_surface(const ItemDepth& front, const ItemDepth& back,
                                             const SurfaceChoiceOptions& o) {
  return scan(front, back, o, [&](float f, float b, double& out) {
    double diff = double(f) - double(b);
    if (!o.allow_negative) {
      if (diff < -o.tie_tolerance) return false;
      diff = std::max(diff, 0.0);
    }
    out = diff;
    return true;
  });
}

std::vector<SurfaceCandidate> choose_visible_surface(const ItemDepth& front, const ItemDepth& back,
                                                     const SurfaceChoiceOptions& o) {
  return scan(front, back, o, [](float f, float, double& out) {
    out = f;
    return true;
  });
}

}  // namespace ofs

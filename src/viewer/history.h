// Undo / redo for the viewer: every move and rotation of a part is one Edit holding the part's
// pose before and after (exact doubles), so undo restores the start pose bit for bit.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/mate.h"

namespace ofs::viewer {

// A part's pose as the scene stores it: world = translation + transform * v.
struct PartPose {
  glm::dvec3 translation{0.0};
  glm::dmat4 transform{1.0};
  bool operator==(const PartPose& o) const { return translation == o.translation && transform == o.transform; }
  bool operator!=(const PartPose& o) const { return !(*this == o); }
};

struct PartMove {
  std::size_t part = 0;
  PartPose before, after;
};

struct Edit {
  std::size_t part = 0;
  PartPose before, after;
  std::string label;             // "move", "rotate", ...
  std::vector<PartMove> riders;  // parts that rode along (a ride-along group): undone and redone with it
  // The scene's mates before and after (a drag records the mate it ends in): restored with it.
  struct Mates {
    bool changed = false;
    std::vector<Mate> before, after;
  } mates;
};

// A linear history with a cursor; pushing after an undo drops the redo tail. Tracks which
// position was last saved, so dirty() says whether the scene differs from the saved file.
class History {
 public:
  void push(Edit e);
  // The edit to revert (apply its `before`), moving the cursor back; nullptr if none.
  const Edit* undo();
  // The edit to reapply (apply its `after`), moving the cursor forward; nullptr if none.
  const Edit* redo();
  bool can_undo() const { return pos_ > 0; }
  bool can_redo() const { return pos_ < edits_.size(); }
  std::size_t size() const { return edits_.size(); }
  std::size_t position() const { return pos_; }
  void mark_saved() { saved_ = pos_; }
  bool dirty() const { return saved_ != pos_; }
  void clear() { edits_.clear(), pos_ = 0, saved_ = 0; }

 private:
  std::vector<Edit> edits_;
  std::size_t pos_ = 0;
  std::size_t saved_ = 0;  // npos when the saved state was dropped from the redo tail
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();
};

}  // namespace ofs::viewer

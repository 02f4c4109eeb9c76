// Undo / redo history.
#include "src/viewer/history.h"

namespace ofs::viewer {

void History::push(Edit e) {
  if (saved_ != npos && saved_ > pos_) saved_ = npos;  // the saved state is in the dropped tail
  edits_.resize(pos_);
  edits_.push_back(std::move(e));
  pos_ = edits_.size();
}

const Edit* History::undo() {
  if (!can_undo()) return nullptr;
  return &edits_[--pos_];
}

const Edit* History::redo() {
  if (!can_redo()) return nullptr;
  return &edits_[pos_++];
}

}  // namespace ofs::viewer

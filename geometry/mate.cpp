// Mates (geometry/mate.h).
#include "geometry/mate.h"

#include <algorithm>

namespace ofs {

const char* to_string(MateKind k) {
  switch (k) {
    case MateKind::Axial: return "axial";
    case MateKind::Planar: return "planar";
    case MateKind::Pocket: return "pocket";
  }
  return "?";
}

std::vector<std::size_t> mates_of(const std::vector<Mate>& mates, const std::string& name) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < mates.size(); ++i)
    if (mates[i].part == name) out.push_back(i);
  return out;
}

void replace_mates(std::vector<Mate>& mates, const std::string& name, const std::optional<Mate>& ends_in) {
  mates.erase(std::remove_if(mates.begin(), mates.end(), [&](const Mate& m) { return m.part == name; }), mates.end());
  if (ends_in) mates.push_back(*ends_in);
}

}  // namespace ofs

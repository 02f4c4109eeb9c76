// Mates (issue 16): the relations between two parts that a drag's exact contact found when it
// ended (a shaft held in its bore, a face resting on a face, a part seated in a pocket), kept
// with the scene by part name so that the next drag of the part keeps to the mate's freedom.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace ofs {

enum class MateKind { Axial, Planar, Pocket };
const char* to_string(MateKind k);

struct Mate {
  MateKind kind = MateKind::Axial;
  std::string part, other;  // the mated part and the part it is mated to (names)
  // Axial: the fit's line (unit) through `point`; planar: the plane's unit normal (from `other`
  // toward `part`) and a point on it; pocket: the point where the part is held.
  glm::dvec3 axis{0.0}, point{0.0};
  double clearance = 0.0;                       // the gap to `other` when recorded (0: contact)
  std::uint32_t part_face = 0, other_face = 0;  // planar: the two faces (triangle indices in their parts)
};

// The mates of part `name` in `mates` (indices), in order.
std::vector<std::size_t> mates_of(const std::vector<Mate>& mates, const std::string& name);

// Part `name` moved: its mates are dropped and `ends_in` (the mate its move ended in, if any)
// is recorded.
void replace_mates(std::vector<Mate>& mates, const std::string& name, const std::optional<Mate>& ends_in);

}  // namespace ofs

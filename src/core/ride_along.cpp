// Ride-along groups (src/core/ride_along.h).
#include "src/core/ride_along.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "geometry/error.h"
#include "geometry/exact/exact.h"
#include "geometry/mesh_topology.h"

namespace ofs {
namespace {

// Whether the boxes come within `pad` of each other.
bool boxes_meet(const Bounds& a, const Bounds& b, double pad) {
  for (int k = 0; k < 3; ++k)
    if (a.max[k] + pad < b.min[k] || b.max[k] + pad < a.min[k]) return false;
  return !a.empty && !b.empty;
}

// Blocked within `reach` along unit direction d: the exact first penetration comes that soon.
bool blocked(const ExactMover& m, const glm::dvec3& t, const glm::dvec3& d, double reach, const ExactStatic& group) {
  const Impact imp = time_of_impact(m, t, d, 0.0, reach, group, ImpactUntil::FirstPenetration);
  return imp.hit;
}

// Two unit directions across `up`.
std::pair<glm::dvec3, glm::dvec3> across(const glm::dvec3& up) {
  const glm::dvec3 a = std::abs(up.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
  const glm::dvec3 u = glm::normalize(glm::cross(up, a));
  return {u, glm::normalize(glm::cross(up, u))};
}

}  // namespace

std::vector<std::size_t> find_riders(const Scene& scene, std::size_t part, const glm::dvec3& up_in, double tolerance,
                                     const std::vector<bool>& hidden, ExactStatic* alone) {
  if (part >= scene.parts.size()) throw Error("part index " + std::to_string(part) + " is out of range");
  if (alone && (alone->part_count() != 1 || alone->scene_part(0) != part))
    throw Error("ride-along: the structure given is not part " + std::to_string(part) + "'s alone");
  const glm::dvec3 up = glm::normalize(up_in);
  const auto [u, v] = across(up);
  std::vector<Bounds> box(scene.parts.size());  // each part's world box, once
  for (std::size_t i = 0; i < box.size(); ++i) box[i] = scene.part_bounds(i);
  std::vector<std::size_t> group{part}, riders;
  std::vector<bool> in(scene.parts.size(), false);
  in[part] = true;
  for (std::size_t done = 0; done < group.size();) {
    // One round: every part touching the group found so far, against that group.
    const std::size_t round_end = group.size();
    // The group's structure, built on the round's first candidate near it (none: no build); the
    // caller's for the part alone in the first round.
    std::optional<ExactStatic> built;
    ExactStatic* statics = nullptr;
    Bounds group_box;
    for (std::size_t g : group) group_box.add(box[g]);
    const double group_size = 2.0 * group_box.radius();  // its box's diagonal
    std::vector<std::size_t> found;
    for (std::size_t p = 0; p < scene.parts.size(); ++p) {
      if (in[p] || scene.parts[p].mesh.triangles.empty()) continue;
      const double reach = tolerance + 1e-9 * std::max(2.0 * box[p].radius(), 1e-12);
      bool near = false;
      for (std::size_t g = done; g < round_end && !near; ++g) near = boxes_meet(box[p], box[group[g]], 2.0 * reach);
      // (A part tried in an earlier round is tried again only near the parts that joined since.)
      if (!near) continue;
      if (!statics) {
        statics = group.size() == 1 && alone ? alone : &built.emplace(scene, group);
        statics->set_tolerance(tolerance);
      }
      const ExactMover m(scene.parts[p]);
      const glm::dvec3 t = scene.parts[p].translation;
      // It rests on the group when moving it down would penetrate the group; it is in a fit
      // with it when it is blocked in all four directions across `up` as well. In a fit each
      // blocks the other (a bolt and its plate, a turned pin and its block, blocked even
      // downward by the pin's tilt): the smaller one is the one held, so a plate carries its
      // bolt but a dragged bolt leaves its plate. What merely rests rides whatever its size.
      // A part already interfering with the group (stored so: a press fit, a pin contained in
      // a closed housing) is blocked every way: any move starts penetrating.
      const ExactStatic& g = *statics;
      const Relation rel = classify(m, t, g);
      const bool into = rel == Relation::Penetrating;
      const bool down = into || blocked(m, t, -up, reach, g);
      const bool touching = down || rel != Relation::Separate;
      const bool fitted = into || (touching && blocked(m, t, u, reach, g) && blocked(m, t, -u, reach, g) &&
                                   blocked(m, t, v, reach, g) && blocked(m, t, -v, reach, g));
      const bool rests = down && !fitted;
      const bool held = fitted && 2.0 * box[p].radius() < group_size;
      if (rests || held) found.push_back(p);
    }
    done = round_end;
    for (std::size_t p : found) {
      in[p] = true;
      group.push_back(p);
      riders.push_back(p);
    }
  }
  riders.erase(
      std::remove_if(riders.begin(), riders.end(), [&](std::size_t r) { return r < hidden.size() && hidden[r]; }),
      riders.end());
  return riders;
}

Part group_part(const Scene& scene, std::size_t part, const std::vector<std::size_t>& riders) {
  const Part& base = scene.parts.at(part);
  Part g;
  g.name = base.name;
  g.transform = glm::dmat4(1.0);
  g.translation = base.translation;
  g.first_face = base.first_face;
  auto add = [&](const Part& p) {
    const std::uint32_t off = static_cast<std::uint32_t>(g.mesh.vertices.size());
    const glm::dvec3 d = p.translation - base.translation;
    for (const glm::dvec3& w : p.world_vertices_at_rest()) g.mesh.vertices.push_back(w + d);
    for (const auto& tri : p.mesh.triangles) g.mesh.triangles.emplace_back(tri.x + off, tri.y + off, tri.z + off);
  };
  add(base);
  for (std::size_t r : riders) add(scene.parts.at(r));
  // Each part's topology as loaded, each welded on its own (a rider's shells stay its own
  // solids; the 88k-triangle ToyCar body's info took 65 ms a press to compute again).
  std::vector<MeshInfo> scratch(riders.size() + 1);  // for a part whose info was never computed
  std::vector<const MeshInfo*> infos{&mesh_info_of(base, scratch[0])};
  for (std::size_t k = 0; k < riders.size(); ++k)
    infos.push_back(&mesh_info_of(scene.parts.at(riders[k]), scratch[k + 1]));
  g.info = concatenated_mesh_info(infos);
  return g;
}

}  // namespace ofs

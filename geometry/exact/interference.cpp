// check_interference (geometry/exact/interference.h): each part as the mover against all the others.
#include "geometry/exact/interference.h"

#include "geometry/exact/exact.h"

namespace ofs {

InterferenceReport check_interference(const Scene& scene, double tolerance) {
  InterferenceReport rep;
  rep.tolerance = tolerance;
  std::vector<std::size_t> all(scene.parts.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  ExactStatic statics(scene, all);
  statics.set_tolerance(tolerance);
  for (std::size_t i = 0; i + 1 < scene.parts.size(); ++i) {
    // Only the parts after i: each pair once. Parts whose boxes do not meet i's cost nothing.
    for (std::size_t k = 0; k < all.size(); ++k) statics.ignore_part(k, k <= i);
    const ExactMover mover(scene.parts[i]);
    for (const PartContact& c : part_contacts(mover, scene.parts[i].translation, statics)) {
      PairReport r;
      r.a = i;
      r.b = c.scene_part;
      r.interferes = c.relation == Relation::Penetrating;
      r.depth = r.interferes ? c.depth : 0.0;
      r.point = c.point;
      r.face_a = scene.parts[i].first_face + c.mover_face;
      r.face_b = c.static_face;
      (r.interferes ? rep.interferences : rep.contacts).push_back(r);
    }
  }
  return rep;
}

}  // namespace ofs

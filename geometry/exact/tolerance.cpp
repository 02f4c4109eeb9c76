// The contact tolerance on the static set (allowances, ignored parts), the per-part contact
// report (depth and witness per part), and stored interference (geometry/exact/exact.h).
#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/error.h"
#include "geometry/exact/internal/kernel.h"

namespace ofs {

using namespace exact;

namespace {

void check_radius(double r, const char* what) {
  if (!(r >= 0.0) || !std::isfinite(r))
    throw Error(std::string(what) + " must be a finite length >= 0 (got " + std::to_string(r) + ")");
}

}  // namespace

std::size_t ExactStatic::part_count() const { return impl_->parts.size(); }

std::size_t ExactStatic::scene_part(std::size_t k) const {
  if (k >= impl_->parts.size()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  return impl_->parts[k].scene_part;
}

void ExactStatic::set_tolerance(double eps) {
  check_radius(eps, "tolerance");
  for (Impl::PartRec& p : impl_->parts) {
    p.allowance = eps;
    p.volume_rules = true;
  }
  ++impl_->generation;
}

void ExactStatic::set_allowance(std::size_t k, double r, bool volume_rules) {
  if (k >= impl_->parts.size()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  check_radius(r, "allowance");
  impl_->parts[k].allowance = r;
  impl_->parts[k].volume_rules = volume_rules;
  ++impl_->generation;
}

double ExactStatic::allowance(std::size_t k) const {
  if (k >= impl_->parts.size()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  return impl_->parts[k].allowance;
}

bool ExactStatic::volume_rules(std::size_t k) const {
  if (k >= impl_->parts.size()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  return impl_->parts[k].volume_rules;
}

void ExactStatic::set_pair_certificates(bool on) {
  impl_->certificates = on;
  ++impl_->generation;
}

void ExactStatic::ignore_part(std::size_t k, bool ignored) {
  if (k >= impl_->parts.size()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  impl_->parts[k].ignored = ignored;
  ++impl_->generation;
}

Relation classify_part(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene, std::size_t k) {
  if (k >= scene.part_count()) throw Error("exact static set: part " + std::to_string(k) + " out of range");
  return classify_impl(exact::Access::of(mover), t, exact::Access::of(scene), k);
}

std::vector<PartContact> part_contacts(const ExactMover& mover, const glm::dvec3& t, const ExactStatic& scene) {
  const ExactMover::Impl& m = exact::Access::of(mover);
  const ExactStatic::Impl& s = exact::Access::of(scene);
  std::vector<PartContact> out;
  if (m.set.tris.empty() || s.set.tris.empty()) return out;
  const double pad = pad_for(std::max(m.scale + max_abs(t), s.scale));
  const Box mworld = shifted(m.box, t, pad);
  if (!overlap(mworld, s.bounds)) return out;
  struct Acc {
    bool touched = false, witnessed = false;
    double depth = 0.0;
    std::uint32_t mt = 0, ut = 0;
  };
  std::vector<Acc> acc(s.parts.size());
  auto mover_box = [&](const Box& b) { return shifted(b, t, pad); };
  traverse_pairs(m.set, s.set, mover_box, [&](std::uint32_t mt, std::uint32_t ut) {
    const std::uint32_t pi = s.part_of[ut];
    const ExactStatic::Impl::PartRec& part = s.parts[pi];
    if (part.ignored) return false;
    const glm::dvec3 a[3] = {m.set.a(mt, 0), m.set.a(mt, 1), m.set.a(mt, 2)};
    const glm::dvec3 b[3] = {s.set.a(ut, 0), s.set.a(ut, 1), s.set.a(ut, 2)};
    const bool both_closed = m.closed && part.closed && part.volume_rules;
    const PairState st = pair_state_at(a, m.set.flt[mt], t, b, s.set.flt[ut], part.offset, both_closed, -1, 0.0);
    if (!st.touch) return false;
    Acc& x = acc[pi];
    const bool evidence = st.cross || (both_closed && ((st.coplanar_overlap && st.same_orientation) ||
                                                       st.mover_behind_in_face || st.static_behind_in_face));
    const double dep = evidence ? pair_depth(a, t, b, part.offset, both_closed) : 0.0;
    if (!x.witnessed || dep > x.depth) {
      x.depth = std::max(x.depth, dep);
      x.mt = mt, x.ut = ut;
      x.witnessed = true;
    }
    x.touched = true;
    return false;
  });
  for (std::size_t pi = 0; pi < s.parts.size(); ++pi) {
    const ExactStatic::Impl::PartRec& part = s.parts[pi];
    if (part.ignored || part.tri_count == 0 || !overlap(mworld, part.box)) continue;
    const Relation rel = classify_impl(m, t, s, pi);
    if (rel == Relation::Separate) continue;
    PartContact c;
    c.part = pi;
    c.scene_part = part.scene_part;
    c.relation = rel;
    c.depth = acc[pi].depth;
    if (acc[pi].witnessed) {
      glm::dvec3 a[3], b[3];
      for (int k = 0; k < 3; ++k) {
        a[k] = m.set.a(acc[pi].mt, k) + t;
        b[k] = s.set.a(acc[pi].ut, k) + part.offset;
      }
      glm::dvec3 pa, pb;
      tri_tri_distance(a, b, pa, pb);
      c.point = 0.5 * (pa + pb);
      c.static_face = s.face_id[acc[pi].ut];
      c.mover_face = m.tri_index[acc[pi].mt];
    } else {
      // Containment without any touching pair: a mover vertex stands in as the witness.
      c.point = m.set.verts.empty() ? t : m.set.verts[0] + t;
      c.static_face = part.first_face;
    }
    out.push_back(c);
  }
  return out;
}

std::vector<PartContact> allow_stored_interference(const ExactMover& mover, const glm::dvec3& t, ExactStatic& scene,
                                                   double eps) {
  check_radius(eps, "tolerance");
  std::vector<PartContact> stored;
  for (const PartContact& c : part_contacts(mover, t, scene)) {
    if (c.relation != Relation::Penetrating) continue;
    // depth is an upper bound of every pair's exact depth and the erosion test is exact and
    // strict (gap > r |n|_1), so at the stored pose no pair crosses deeper than r.
    const double r = std::max(scene.allowance(c.part), c.depth + eps);
    scene.set_allowance(c.part, r, true);
    if (classify_impl(exact::Access::of(mover), t, exact::Access::of(scene), c.part) == Relation::Penetrating)
      scene.set_allowance(c.part, scene.allowance(c.part), false);
    stored.push_back(c);
  }
  return stored;
}

}  // namespace ofs

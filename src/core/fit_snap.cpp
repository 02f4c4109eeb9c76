// Fit snap: voting over flush face pairs for the sideways correction into a fit.
#include "src/core/fit_snap.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/error.h"
#include "src/core/drag_tuning.h"
#include "src/core/guided_slide.h"

namespace ofs {

namespace {

// Whether two boxes come within `pad` of each other (never for an empty one).
bool near(const Bounds& a, const Bounds& b, double pad) {
  if (a.empty || b.empty) return false;
  for (int k = 0; k < 3; ++k)
    if (a.min[k] > b.max[k] + pad || b.min[k] > a.max[k] + pad) return false;
  return true;
}

// Unit normal of a triangle, or nothing when it is (numerically) degenerate.
std::optional<glm::dvec3> unit_normal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double len = glm::length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  return n / len;
}

struct Constraint {
  glm::dvec3 n;  // static face's unit normal
  double e;      // required n . d for the pair to be coplanar
};

// The equal-clearance correction orthogonal to `axis` over the constraints that run along
// it (three or more, spanning every side), or nothing.
std::optional<FitSnap::Correction> centre_on(const std::vector<Constraint>& cons, const glm::dvec3& axis,
                                             double reach) {
  const glm::dvec3 helper = std::abs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 p = glm::normalize(glm::cross(axis, helper)), q = glm::cross(axis, p);
  glm::dmat3 ata(0.0);
  glm::dvec3 atb(0.0);
  int walls = 0;
  glm::dvec2 sum(0.0);
  for (const Constraint& k : cons) {
    if (std::abs(glm::dot(k.n, axis)) > tuning::kOrthogonal) continue;
    const glm::dvec3 row(glm::dot(k.n, p), glm::dot(k.n, q), -1.0);
    ata += glm::outerProduct(row, row);
    atb += row * k.e;
    sum += glm::dvec2(row.x, row.y);
    ++walls;
  }
  // Walls on all sides: their normals' mean is well inside the unit disc.
  if (walls < 3 || glm::length(sum) > 0.5 * walls) return std::nullopt;
  if (std::abs(glm::determinant(ata)) < 1e-9 * std::pow(walls, 3)) return std::nullopt;
  const glm::dvec3 x = glm::inverse(ata) * atb;
  FitSnap::Correction c;
  c.d = x.x * p + x.y * q;
  c.axis = axis;
  c.prism = c.support = walls;
  if (!(glm::length(c.d) <= reach) || x.z < -1e-9 * reach) return std::nullopt;
  return c;
}

}  // namespace

FitSnap::FitSnap(const Scene& scene, std::size_t part, const ExactStatic& others, double tolerance)
    : scene_(scene), part_(part), others_(others), tolerance_(tolerance) {
  const Part& p = scene.parts[part];
  rest_ = p.world_vertices_at_rest();
  for (const glm::dvec3& v : rest_) rest_box_.add(v);
  size_ = std::max(glm::length(rest_box_.max - rest_box_.min), 1e-300);
  if (p.mesh.triangles.size() >= (std::size_t(1) << kFaceBits))
    throw Error("fit snap: part '" + p.name + "' has more than 2^28 triangles");
  mover_planes_.resize(p.mesh.triangles.size(), Plane{glm::dvec3(0.0), 0.0});
  for (std::size_t i = 0; i < p.mesh.triangles.size(); ++i) {
    const glm::uvec3 tri = p.mesh.triangles[i];
    if (i < p.info.degenerate.size() && p.info.degenerate[i]) continue;
    if (auto n = unit_normal(rest_[tri.x], rest_[tri.y], rest_[tri.z])) {
      mover_planes_[i] = Plane{*n, glm::dot(*n, rest_[tri.x])};
      auto q = [](double v) { return static_cast<std::int64_t>(std::floor(v * 1e3)); };
      by_normal_.push_back(std::uint64_t(cell_key(q(n->x), q(n->y), q(n->z))) << kFaceBits | std::uint64_t(i));
    }
  }
  std::sort(by_normal_.begin(), by_normal_.end());
  slot_.assign(scene.face_count(), -1);
  find_mover_axes();
}

// The part's own round axes (a shaft's): among its 48 largest faces, the cross products of
// pairs of normals, by the area of those faces orthogonal to them (within tuning::kOrthogonal);
// the best two distinct ones whose faces surround them (normals' mean inside the disc).
void FitSnap::find_mover_axes() {
  const Part& p = scene_.parts[part_];
  std::vector<std::pair<double, std::size_t>> by_area;
  for (std::size_t i = 0; i < p.mesh.triangles.size(); ++i) {
    if (mover_planes_[i].n == glm::dvec3(0.0)) continue;
    const glm::uvec3 tri = p.mesh.triangles[i];
    by_area.emplace_back(0.5 * glm::length(glm::cross(rest_[tri.y] - rest_[tri.x], rest_[tri.z] - rest_[tri.x])), i);
  }
  // The 48 largest, largest first (the same ones a full sort gives: ties broken by index).
  auto larger = [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  };
  const std::size_t keep = std::min<std::size_t>(48, by_area.size());
  std::partial_sort(by_area.begin(), by_area.begin() + std::ptrdiff_t(keep), by_area.end(), larger);
  by_area.resize(keep);
  std::vector<std::pair<double, glm::dvec3>> cands;
  for (std::size_t i = 0; i < by_area.size(); ++i)
    for (std::size_t j = i + 1; j < by_area.size(); ++j) {
      const glm::dvec3 c = glm::cross(mover_planes_[by_area[i].second].n, mover_planes_[by_area[j].second].n);
      const double len = glm::length(c);
      if (len < 0.05) continue;
      const glm::dvec3 u = c / len;
      bool seen = false;
      for (const auto& a : cands) seen = seen || std::abs(glm::dot(a.second, u)) > 1.0 - 1e-3;
      if (seen) continue;
      double support = 0.0;
      glm::dvec3 nsum(0.0);
      for (const auto& [area, k] : by_area)
        if (std::abs(glm::dot(mover_planes_[k].n, u)) <= tuning::kOrthogonal)
          support += area, nsum += area * mover_planes_[k].n;
      if (support > 0.0 && glm::length(nsum) <= 0.5 * support) cands.emplace_back(support, u);
    }
  std::stable_sort(cands.begin(), cands.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  for (std::size_t k = 0; k < cands.size() && k < 2; ++k) mover_axes_.push_back(cands[k].second);
}

std::int64_t FitSnap::cell_key(std::int64_t qx, std::int64_t qy, std::int64_t qz) {
  return ((qx + 2000) * 4001 + (qy + 2000)) * 4001 + (qz + 2000);
}

std::array<glm::dvec3, 3> FitSnap::world_corners(std::uint32_t face, bool* degenerate) const {
  const FaceRef ref = scene_.face(face);
  const Part& p = scene_.parts[ref.part];
  const glm::uvec3 tri = p.mesh.triangles[ref.triangle];
  if (degenerate) *degenerate = ref.triangle < p.info.degenerate.size() && p.info.degenerate[ref.triangle];
  return {p.world_vertex(tri.x), p.world_vertex(tri.y), p.world_vertex(tri.z)};
}

const FitSnap::StaticTri& FitSnap::static_tri(std::uint32_t face) const {
  if (slot_[face] >= 0) return tris_[static_cast<std::size_t>(slot_[face])];
  slot_[face] = static_cast<std::int32_t>(tris_.size());
  StaticTri st;
  bool degenerate = false;
  const auto [a, b, c] = world_corners(face, &degenerate);
  st.box.add(a), st.box.add(b), st.box.add(c);
  st.centroid = (a + b + c) / 3.0;
  st.area = 0.5 * glm::length(glm::cross(b - a, c - a));
  if (auto n = unit_normal(a, b, c); n && !degenerate) st.n = *n, st.h = glm::dot(*n, a), st.ok = true;
  tris_.push_back(st);
  return tris_.back();
}

const FitSnap::StaticTri& FitSnap::static_tri_paired(std::uint32_t face) const {
  static_tri(face);
  StaticTri& st = tris_[static_cast<std::size_t>(slot_[face])];
  if (st.paired || !st.ok) return st;
  st.paired = true;
  // Mover faces with the opposite normal (within 1e-9 in the dot product: |n + m| < 4.5e-5):
  // the 1e-3 cell of -n, and its neighbours along each axis where -n lies within 1e-4 of the
  // cell's side.
  const glm::dvec3 m = -st.n;
  std::int64_t lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    const double f = m[k] * 1e3, q = std::floor(f);
    lo[k] = hi[k] = static_cast<std::int64_t>(q);
    if (f - q < 0.1) --lo[k];
    if (f - q > 0.9) ++hi[k];
  }
  st.first_partner = static_cast<std::uint32_t>(partners_.size());
  for (std::int64_t x = lo[0]; x <= hi[0]; ++x)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
        const std::uint64_t key = std::uint64_t(cell_key(x, y, z));
        auto it = std::lower_bound(by_normal_.begin(), by_normal_.end(), key << kFaceBits);
        for (; it != by_normal_.end() && (*it >> kFaceBits) == key; ++it) {
          const std::uint32_t f = std::uint32_t(*it & ((std::uint64_t(1) << kFaceBits) - 1));
          if (glm::dot(mover_planes_[f].n, st.n) <= -1.0 + 1e-9) partners_.push_back(f);
        }
      }
  std::sort(partners_.begin() + st.first_partner, partners_.end());
  st.partner_count = static_cast<std::uint32_t>(partners_.size()) - st.first_partner;
  return st;
}

std::vector<std::uint32_t> FitSnap::faces_near(const glm::dvec3& t, double pad) const {
  std::vector<std::uint32_t> faces = others_.faces_near(rest_box_.min + t - pad, rest_box_.max + t + pad);
  std::sort(faces.begin(), faces.end());  // face order: the results do not depend on the tree
  return faces;
}

std::vector<FitSnap::Correction> FitSnap::corrections(const glm::dvec3& t, double reach) const {
  Bounds mover_box = rest_box_;
  mover_box.min += t, mover_box.max += t;

  // Flush pairs: a static face near the part and a mover face with the opposite normal whose
  // planes are within reach of each other; one constraint per distinct (normal, offset).
  std::vector<Constraint> raw;
  for (std::uint32_t face : faces_near(t, reach)) {
    const StaticTri& st = static_tri_paired(face);
    if (!st.ok || !st.partner_count || !near(st.box, mover_box, reach)) continue;
    for (std::uint32_t x = st.first_partner; x < st.first_partner + st.partner_count; ++x) {
      const std::uint32_t j = partners_[x];
      const Plane& mpl = mover_planes_[j];
      // The mover face's plane at t is  mpl.n . x = mpl.h + mpl.n . t, i.e. (n = -mpl.n)
      // n . x = -(mpl.h + mpl.n . t); coplanar with the static face when n . d = need.
      const double need = st.h + (mpl.h + glm::dot(mpl.n, t));
      if (std::abs(need) > reach) continue;
      // (Its box at t: translation is monotonic in rounding, so the same as its rest box + t.)
      const glm::uvec3& tri = scene_.parts[part_].mesh.triangles[j];
      Bounds tb;
      for (int k = 0; k < 3; ++k) tb.add(rest_[tri[k]] + t);
      if (near(st.box, tb, reach)) raw.push_back({st.n, need});
    }
  }
  // One constraint per plane: pairs whose offsets agree within the contact tolerance (and
  // 1e-9 of the reach) and whose normals within that tolerance over the part's size are one
  // (a flat face tessellated into many triangles, its float32 normals a few ulps apart).
  // Swept in offset order, each compared with the kept ones of nearly the same offset.
  const double same = std::max(1e-9 * reach, tolerance_);
  const double same_n = std::max(1e-9, tolerance_ / size_);
  std::sort(raw.begin(), raw.end(), [](const Constraint& x, const Constraint& y) { return x.e < y.e; });
  std::vector<Constraint> cons;
  for (const Constraint& r : raw) {
    bool known = false;
    for (std::size_t k = cons.size(); k-- > 0 && cons[k].e >= r.e - same && !known;)
      known = glm::length(cons[k].n - r.n) < same_n;
    if (!known) cons.push_back(r);
  }
  std::stable_sort(cons.begin(), cons.end(),
                   [](const Constraint& x, const Constraint& y) { return std::abs(x.e) < std::abs(y.e); });
  const std::vector<Constraint> all = cons;  // centring weighs every wall
  if (cons.size() > 64) cons.resize(64);

  // Each independent pair of constraints proposes the correction in their span; the others vote.
  std::vector<Correction> props;
  const double tol = std::max(1e-7 * reach, tolerance_);
  // Proposals by their tol-wide cell: a duplicate (within tol) lies in one of the 27 around.
  struct CellHash {
    std::size_t operator()(const glm::i64vec3& q) const {
      return std::hash<std::int64_t>()(q.x * 73856093 ^ q.y * 19349663 ^ q.z * 83492791);
    }
  };
  std::unordered_map<glm::i64vec3, std::vector<std::uint32_t>, CellHash> by_cell;
  auto cell = [&](const glm::dvec3& d) { return glm::i64vec3(glm::floor(d / tol)); };
  for (std::size_t i = 0; i < cons.size(); ++i)
    for (std::size_t j = i + 1; j < cons.size(); ++j) {
      const double c = glm::dot(cons[i].n, cons[j].n);
      const double det = 1.0 - c * c;
      if (det < 0.04) continue;  // within ~11.5 degrees of parallel
      const double a = (cons[i].e - c * cons[j].e) / det, b = (cons[j].e - c * cons[i].e) / det;
      const glm::dvec3 d = a * cons[i].n + b * cons[j].n;
      if (glm::length(d) > reach) continue;
      const glm::i64vec3 q = cell(d);
      bool dup = false;
      for (int dx = -1; dx <= 1 && !dup; ++dx)
        for (int dy = -1; dy <= 1 && !dup; ++dy)
          for (int dz = -1; dz <= 1 && !dup; ++dz) {
            auto it = by_cell.find(q + glm::i64vec3(dx, dy, dz));
            if (it == by_cell.end()) continue;
            for (std::uint32_t k : it->second) dup = dup || glm::length(props[k].d - d) <= tol;
          }
      if (dup) continue;
      by_cell[q].push_back(static_cast<std::uint32_t>(props.size()));
      const glm::dvec3 axis = glm::normalize(glm::cross(cons[i].n, cons[j].n));
      int support = 0, prism = 0;
      for (const Constraint& k : cons) {
        support += std::abs(glm::dot(k.n, d) - k.e) <= tol;
        prism += std::abs(glm::dot(k.n, axis)) <= tuning::kOrthogonal;
      }
      props.push_back({d, axis, support, prism});
    }
  // Proposals that make the most pairs flush come first (a zero-clearance fit: all of its
  // walls), then those whose axis the most pairs run along (a fit's walls form a prism around
  // it: a loose hole's facets, a slot's sides), then the smallest.
  std::sort(props.begin(), props.end(), [](const Correction& x, const Correction& y) {
    if (x.support != y.support) return x.support > y.support;
    if (x.prism != y.prism) return x.prism > y.prism;
    return glm::length(x.d) < glm::length(y.d);
  });
  // Centring: for the axes proposed, the correction that leaves every wall along that axis
  // the same clearance (least squares in d and the clearance c >= 0: n_k . d - c = e_k), first in
  // line: a shaft in its hole's middle, on the axis itself when the fit has no clearance.
  // The axes along which the most walls run are tried (a hole's axis, not a chamfer's facet line).
  std::vector<std::pair<int, glm::dvec3>> axes;
  for (const Correction& p : props) {
    bool seen = false;
    for (const auto& a : axes) seen = seen || std::abs(glm::dot(a.second, p.axis)) > 1.0 - 1e-12;
    if (seen) continue;
    int walls = 0;
    for (const Constraint& k : all) walls += std::abs(glm::dot(k.n, p.axis)) <= tuning::kOrthogonal;
    axes.emplace_back(walls, p.axis);
  }
  std::stable_sort(axes.begin(), axes.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<Correction> centred;
  for (std::size_t k = 0; k < axes.size() && k < 4; ++k)
    if (auto c = centre_on(all, axes[k].second, reach)) centred.push_back(*c);
  props.insert(props.begin(), centred.begin(), centred.end());
  return props;
}

namespace {
// The ring centrings' faces near an axis: |cos| of a face's normal to it (kSeed: near a seed, one
// of the part's own axes; kRing: on the ring of the refined axis). The wide scan keeps only the
// faces within kWideAlong of a seed: a face with |n . a| <= kRing has |n . seed| <= kRing +
// |a - seed| (unit n), so every ring whose refined axis lies within kWideAlong - kRing of its
// seed finds all its faces there; another ring scans every face of the wide box.
constexpr double kSeed = 0.05, kRing = 0.02, kWideAlong = 0.2;
}  // namespace

std::vector<FitSnap::Correction> FitSnap::ring_centrings(const glm::dvec3& t, double reach) const {
  std::vector<Correction> out;
  if (mover_axes_.empty()) return out;
  const Part& mp = scene_.parts[part_];
  Bounds mover_box = rest_box_;
  mover_box.min += t, mover_box.max += t;
  // Per seed axis, the static faces within reach of the part's box running roughly along it:
  // their count and sum area n n^T, whose smallest eigenvector refines the axis (below). An axis
  // needs three such faces: when no seed has them, the wider scan is not made (a ball over a
  // terrain: no walls around it).
  struct SeedFit {
    glm::dmat3 m{0.0};
    int rough = 0;
  };
  std::vector<SeedFit> fits(mover_axes_.size());
  bool any = false;
  for (std::uint32_t face : faces_near(t, reach)) {
    const StaticTri& st = static_tri(face);
    if (!st.ok || !near(st.box, mover_box, reach)) continue;
    for (std::size_t k = 0; k < mover_axes_.size(); ++k)
      if (std::abs(glm::dot(st.n, mover_axes_[k])) <= kSeed)
        fits[k].m += st.area * glm::outerProduct(st.n, st.n), any = any || ++fits[k].rough >= 3;
  }
  if (!any) return out;
  // Per seed axis, refined, the part's ring along it: the wide scan below is made only where
  // one is round.
  struct Ring {
    glm::dvec3 a{0.0}, cm{0.0};
    double radius = 0.0, lo = 0.0, hi = 0.0;
  };
  std::vector<Ring> rings;
  bool along_seeds = true;  // every ring's axis within kWideAlong - kRing of its seed
  for (std::size_t k = 0; k < mover_axes_.size(); ++k) {
    // Refine the axis on the static faces near the part running roughly along its axis: the
    // direction their normals are most orthogonal to (the smallest eigenvector of
    // sum area n n^T, by inverse iteration from the part's axis).
    const glm::dvec3& seed = mover_axes_[k];
    const glm::dmat3& m = fits[k].m;
    if (fits[k].rough < 3) continue;
    const double tr = m[0][0] + m[1][1] + m[2][2];
    if (!(tr > 0.0)) continue;
    const glm::dmat3 shifted_inv = glm::inverse(m + glm::dmat3(1e-9 * tr));
    glm::dvec3 a = seed;
    for (int it = 0; it < 6; ++it) {
      const glm::dvec3 next = shifted_inv * a;
      if (!(glm::length(next) > 0.0) || !std::isfinite(glm::length(next))) break;
      a = glm::normalize(next);
    }
    if (glm::dot(a, seed) < 0.0) a = -a;
    auto flat = [&](const glm::dvec3& v) { return v - glm::dot(v, a) * a; };
    // The part's ring: its faces along the axis, their area-weighted centre, the largest
    // distance of their vertices from the line through it, and their extent along it.
    glm::dvec3 cm(0.0), msum(0.0);
    double area_m = 0.0, lo = HUGE_VAL, hi = -HUGE_VAL;
    std::vector<glm::dvec3> ring_pts;
    for (std::size_t i = 0; i < mp.mesh.triangles.size(); ++i) {
      const Plane& pl = mover_planes_[i];
      if (pl.n == glm::dvec3(0.0) || std::abs(glm::dot(pl.n, a)) > kRing) continue;
      const glm::uvec3 tri = mp.mesh.triangles[i];
      const glm::dvec3 p0 = rest_[tri.x] + t, p1 = rest_[tri.y] + t, p2 = rest_[tri.z] + t;
      const double ar = 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
      cm += ar * (p0 + p1 + p2) / 3.0;
      area_m += ar;
      msum += ar * pl.n;
      for (const glm::dvec3& q : {p0, p1, p2}) {
        ring_pts.push_back(q);
        lo = std::min(lo, glm::dot(q, a)), hi = std::max(hi, glm::dot(q, a));
      }
    }
    if (!(area_m > 0.0) || glm::length(msum) > 0.5 * area_m) continue;  // not round along a
    cm /= area_m;
    double radius = 0.0;
    for (const glm::dvec3& q : ring_pts) radius = std::max(radius, glm::length(flat(q - cm)));
    rings.push_back({a, cm, radius, lo, hi});
    along_seeds = along_seeds && glm::length(a - seed) <= kWideAlong - kRing;
  }
  if (rings.empty()) return out;
  // Static triangles within the box grown by the part's size (a bore's far wall, when the part
  // sits off its axis at the mouth): those near the seeds, unless a ring's axis is far from its.
  const double grow = glm::length(mover_box.max - mover_box.min) * 0.5 + reach;
  std::vector<const StaticTri*> tris_near;
  std::vector<std::uint32_t> every;
  if (!along_seeds) {
    every = faces_near(t, grow);
    tris_.reserve(tris_.size() + every.size());  // (cached first: tris_ stops growing)
    for (std::uint32_t face : every) static_tri(face);
  }
  for (std::uint32_t face : along_seeds ? wide_faces(mover_box, grow) : every) {
    const StaticTri& st = static_tri(face);
    if (st.ok && near(st.box, mover_box, grow)) tris_near.push_back(&st);
  }
  for (const Ring& r : rings) {
    const glm::dvec3& a = r.a;
    auto flat = [&](const glm::dvec3& v) { return v - glm::dot(v, a) * a; };
    // The static ring: faces along the axis around the part's ring (within its radius and the
    // reach of it, within a ring length of its extent along the axis), surrounding it (their normals'
    // area-weighted mean well inside the unit disc), and its area-weighted centre.
    glm::dvec3 cs(0.0), nsum(0.0);
    double area_s = 0.0;
    int walls = 0;
    for (const StaticTri* tri : tris_near) {
      const StaticTri& nt = *tri;
      if (std::abs(glm::dot(nt.n, a)) > kRing) continue;
      if (glm::length(flat(nt.centroid - r.cm)) > r.radius + 2.0 * reach) continue;
      double tlo = HUGE_VAL, thi = -HUGE_VAL;
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner{c & 1 ? nt.box.max.x : nt.box.min.x, c & 2 ? nt.box.max.y : nt.box.min.y,
                                c & 4 ? nt.box.max.z : nt.box.min.z};
        tlo = std::min(tlo, glm::dot(corner, a)), thi = std::max(thi, glm::dot(corner, a));
      }
      // (A ring length either way: a shaft resting on a bore's mouth is centred before it enters.)
      if (thi < r.lo - (r.hi - r.lo) - reach || tlo > r.hi + (r.hi - r.lo) + reach) continue;
      cs += nt.area * nt.centroid;
      nsum += nt.area * nt.n;
      area_s += nt.area;
      ++walls;
    }
    if (walls < 3 || !(area_s > 0.0) || glm::length(nsum) > 0.5 * area_s) continue;
    Correction c;
    c.d = flat(cs / area_s - r.cm);
    c.axis = a;
    c.support = c.prism = walls;
    if (glm::length(c.d) <= reach) out.push_back(c);
  }
  return out;
}

const std::vector<std::uint32_t>& FitSnap::wide_faces(const Bounds& mover_box, double grow) const {
  Bounds need = mover_box;
  need.min -= glm::dvec3(grow), need.max += glm::dvec3(grow);
  const bool inside = !wide_box_.empty && glm::all(glm::greaterThanEqual(need.min, wide_box_.min)) &&
                      glm::all(glm::lessThanEqual(need.max, wide_box_.max));
  if (!inside) {
    // A quarter of the box's size more on each side: the next steps of the drag read it again.
    const glm::dvec3 margin = 0.25 * (need.max - need.min);
    wide_box_ = need;
    wide_box_.min -= margin, wide_box_.max += margin;
    // Only the faces near a seed axis are kept and cached (their normals found here, not
    // stored: around a car's glass, 97k faces of the body meet the box, a fifth of them near).
    std::vector<std::uint32_t> faces = others_.faces_near(wide_box_.min, wide_box_.max);
    wide_faces_.clear();
    for (std::uint32_t face : faces) {
      const auto [a, b, c] = world_corners(face);
      const std::optional<glm::dvec3> n = unit_normal(a, b, c);
      if (!n) continue;  // (degenerate: never a wall)
      bool near_seed = false;
      for (const glm::dvec3& a : mover_axes_) near_seed = near_seed || std::abs(glm::dot(*n, a)) <= kWideAlong;
      if (near_seed) wide_faces_.push_back(face);
    }
    std::sort(wide_faces_.begin(), wide_faces_.end());  // face order: the results do not depend on the tree
    tris_.reserve(tris_.size() + wide_faces_.size());
    for (std::uint32_t face : wide_faces_) static_tri(face);  // cached first: tris_ stops growing
  }
  return wide_faces_;
}

std::optional<FitSnap::Flush> FitSnap::flush_pose(const ExactMover& mover, const ExactStatic& scene,
                                                  const glm::dvec3& t, double reach,
                                                  const std::function<bool(const Flush&)>& wanted,
                                                  double ring_reach) const {
  std::vector<Correction> cs = corrections(t, reach);
  // Round fits whose faces are not flush (tessellated separately) come after those that are.
  const std::vector<Correction> rings = ring_centrings(t, std::max(reach, ring_reach));
  std::size_t flush_count = 0;
  for (const Correction& c : cs) flush_count += c.support >= 3 ? 1 : 0;
  cs.insert(cs.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(flush_count, 8)), rings.begin(),
            rings.end());
  for (std::size_t k = 0; k < cs.size() && k < 8 + rings.size(); ++k) {
    // A fit holds the part on every side: three or more face pairs run along its axis. The
    // others (a part against a floor and a wall) are not tried: no exact query is spent.
    if (cs[k].prism < 3) continue;
    Flush f;
    f.axis = cs[k].axis;
    for (int i = 0; i < 3; ++i)
      if (std::abs(f.axis[i]) < 1e-9) f.axis[i] = 0.0;
    f.axis = glm::normalize(f.axis);
    // The centre of a fit is where the scene's coordinates live (a dyadic grid) rather than
    // the rounded solution: a shaft 1e-18 off its hole's axis cannot go in.
    f.translation = t + cs[k].d;
    if (wanted && !wanted(f)) continue;
    if (auto s = snap_to_dyadic(mover, scene, f.translation, 1e-6 * reach)) {
      f.translation = *s;
      return f;
    }
    if (classify(mover, f.translation, scene) != Relation::Penetrating) return f;
  }
  return std::nullopt;
}

}  // namespace ofs

// Fit snap: voting over flush face pairs for the sideways correction into a fit.
#include "src/core/fit_snap.h"

#include <algorithm>
#include <cmath>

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
    if (std::abs(glm::dot(k.n, axis)) > 1e-6) continue;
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

FitSnap::FitSnap(const Scene& scene, std::size_t part) : scene_(scene), part_(part) {
  const Part& p = scene.parts[part];
  rest_ = p.world_vertices_at_rest();
  mover_planes_.resize(p.mesh.triangles.size(), Plane{glm::dvec3(0.0), 0.0});
  for (std::size_t i = 0; i < p.mesh.triangles.size(); ++i) {
    if (i < p.info.degenerate.size() && p.info.degenerate[i]) continue;
    const glm::uvec3 tri = p.mesh.triangles[i];
    if (auto n = unit_normal(rest_[tri.x], rest_[tri.y], rest_[tri.z])) {
      mover_planes_[i] = Plane{*n, glm::dot(*n, rest_[tri.x])};
      by_normal_[cell_of(*n)].push_back(static_cast<std::uint32_t>(i));
    }
  }
  static_parts_.resize(scene.parts.size());
  for (std::size_t i = 0; i < scene.parts.size(); ++i)
    if (i != part) static_parts_[i].bounds = scene.part_bounds(i);
}

std::int64_t FitSnap::cell_of(const glm::dvec3& n) {
  auto q = [](double v) { return static_cast<std::int64_t>(std::floor(v * 1e4)) + 20000; };
  return (q(n.x) * 40001 + q(n.y)) * 40001 + q(n.z);
}

const std::vector<FitSnap::StaticTri>& FitSnap::static_tris(std::size_t pi) const {
  StaticPart& sp = static_parts_[pi];
  if (sp.ready) return sp.tris;
  const Part& p = scene_.parts[pi];
  sp.tris.resize(p.mesh.triangles.size());
  for (std::size_t i = 0; i < p.mesh.triangles.size(); ++i) {
    StaticTri& st = sp.tris[i];
    if (i < p.info.degenerate.size() && p.info.degenerate[i]) continue;
    const glm::uvec3 tri = p.mesh.triangles[i];
    const glm::dvec3 a = p.world_vertex(tri.x), b = p.world_vertex(tri.y), c = p.world_vertex(tri.z);
    st.box.add(a), st.box.add(b), st.box.add(c);
    if (auto n = unit_normal(a, b, c)) st.n = *n, st.h = glm::dot(*n, a), st.ok = true;
  }
  sp.ready = true;
  return sp.tris;
}

std::vector<FitSnap::Correction> FitSnap::corrections(const glm::dvec3& t, double reach) const {
  const Part& mp = scene_.parts[part_];
  Bounds mover_box;
  for (const auto& v : rest_) mover_box.add(v + t);
  std::vector<Bounds> mover_tri_boxes(mp.mesh.triangles.size());
  for (std::size_t i = 0; i < mp.mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) mover_tri_boxes[i].add(rest_[mp.mesh.triangles[i][k]] + t);

  // Flush pairs: a static face near the part and a mover face with the opposite normal whose
  // planes are within reach of each other; one constraint per distinct (normal, offset).
  std::vector<Constraint> cons;
  const double same = 1e-9 * reach;
  for (std::size_t pi = 0; pi < scene_.parts.size(); ++pi) {
    if (pi == part_) continue;
    if (!near(static_parts_[pi].bounds, mover_box, reach)) continue;
    for (const StaticTri& st : static_tris(pi)) {
      if (!st.ok || !near(st.box, mover_box, reach)) continue;
      // Mover faces with the opposite normal: the cells around -n (1e-4 wide, the tolerance
      // of 1e-9 in the dot product is ~4.5e-5 in angle).
      const glm::dvec3 m = -st.n;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = by_normal_.find(cell_of(m + 1e-4 * glm::dvec3(dx, dy, dz)));
            if (it == by_normal_.end()) continue;
            for (std::uint32_t j : it->second) {
              const Plane& mpl = mover_planes_[j];
              if (glm::dot(mpl.n, st.n) > -1.0 + 1e-9) continue;  // not antiparallel
              // The mover face's plane at t is  mpl.n . x = mpl.h + mpl.n . t, i.e. (n = -mpl.n)
              // n . x = -(mpl.h + mpl.n . t); coplanar with the static face when n . d = need.
              const double need = st.h + (mpl.h + glm::dot(mpl.n, t));
              if (std::abs(need) > reach || !near(st.box, mover_tri_boxes[j], reach)) continue;
              bool known = false;
              for (const Constraint& k : cons)
                if (glm::length(k.n - st.n) < 1e-9 && std::abs(k.e - need) <= same) known = true;
              if (!known) cons.push_back({st.n, need});
            }
          }
    }
  }
  std::sort(cons.begin(), cons.end(), [](const Constraint& x, const Constraint& y) { return std::abs(x.e) < std::abs(y.e); });
  const std::vector<Constraint> all = cons;  // centring weighs every wall
  if (cons.size() > 64) cons.resize(64);

  // Each independent pair of constraints proposes the correction in their span; the others vote.
  std::vector<Correction> props;
  const double tol = 1e-7 * reach;
  for (std::size_t i = 0; i < cons.size(); ++i)
    for (std::size_t j = i + 1; j < cons.size(); ++j) {
      const double c = glm::dot(cons[i].n, cons[j].n);
      const double det = 1.0 - c * c;
      if (det < 0.04) continue;  // within ~11.5 degrees of parallel
      const double a = (cons[i].e - c * cons[j].e) / det, b = (cons[j].e - c * cons[i].e) / det;
      const glm::dvec3 d = a * cons[i].n + b * cons[j].n;
      if (glm::length(d) > reach) continue;
      bool dup = false;
      for (const Correction& p : props)
        if (glm::length(p.d - d) <= tol) dup = true;
      if (dup) continue;
      const glm::dvec3 axis = glm::normalize(glm::cross(cons[i].n, cons[j].n));
      int support = 0, prism = 0;
      for (const Constraint& k : cons) {
        support += std::abs(glm::dot(k.n, d) - k.e) <= tol;
        prism += std::abs(glm::dot(k.n, axis)) <= 1e-6;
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
    for (const Constraint& k : all) walls += std::abs(glm::dot(k.n, p.axis)) <= 1e-6;
    axes.emplace_back(walls, p.axis);
  }
  std::stable_sort(axes.begin(), axes.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<Correction> centred;
  for (std::size_t k = 0; k < axes.size() && k < 4; ++k)
    if (auto c = centre_on(all, axes[k].second, reach)) centred.push_back(*c);
  props.insert(props.begin(), centred.begin(), centred.end());
  return props;
}

std::optional<FitSnap::Flush> FitSnap::flush_pose(const ExactMover& mover, const ExactStatic& scene,
                                                  const glm::dvec3& t, double reach,
                                                  const std::function<bool(const Flush&)>& wanted) const {
  const std::vector<Correction> cs = corrections(t, reach);
  for (std::size_t k = 0; k < cs.size() && k < 8; ++k) {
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

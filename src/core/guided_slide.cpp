// Guided slide: contact-constrained projection with exact legs.
#include "src/core/guided_slide.h"

#include "geometry/exact/stats.h"
#include "src/core/drag_tuning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace ofs {

namespace {

// Solves the 1..3 normals equality projection x = v - sum(l_i n_i), dot(n_i, x) = 0. For the
// inequality problem (dot(n_i, x) >= 0) the multipliers of active constraints are -l_i >= 0.
bool project_equalities(const glm::dvec3& v, const glm::dvec3* n, int k, glm::dvec3& x, double* lambda) {
  if (k == 1) {
    double nn = glm::dot(n[0], n[0]);
    if (nn == 0.0) return false;
    lambda[0] = glm::dot(n[0], v) / nn;
    x = v - lambda[0] * n[0];
    return true;
  }
  if (k == 2) {
    double a = glm::dot(n[0], n[0]), b = glm::dot(n[0], n[1]), c = glm::dot(n[1], n[1]);
    double det = a * c - b * b;
    if (std::abs(det) < 1e-12 * a * c) return false;
    double r0 = glm::dot(n[0], v), r1 = glm::dot(n[1], v);
    lambda[0] = (c * r0 - b * r1) / det;
    lambda[1] = (a * r1 - b * r0) / det;
    x = v - lambda[0] * n[0] - lambda[1] * n[1];
    return true;
  }
  // Three independent normals: x = 0 with v = sum(l_i n_i).
  glm::dmat3 m(n[0], n[1], n[2]);
  double det = glm::determinant(m);
  if (std::abs(det) < 1e-12) return false;
  glm::dvec3 l = glm::inverse(m) * v;
  lambda[0] = l.x, lambda[1] = l.y, lambda[2] = l.z;
  x = glm::dvec3(0.0);
  return true;
}

int independent_count(const std::vector<glm::dvec3>& normals) {
  if (normals.empty()) return 0;
  int rank = 1;
  glm::dvec3 a = normals[0];
  glm::dvec3 plane(0.0);
  for (std::size_t i = 1; i < normals.size(); ++i) {
    if (rank == 1) {
      glm::dvec3 c = glm::cross(a, normals[i]);
      if (glm::length(c) > tuning::kOrthogonal * glm::length(a) * glm::length(normals[i])) plane = c, rank = 2;
    } else if (rank == 2 && std::abs(glm::dot(plane, normals[i])) >
                                tuning::kOrthogonal * glm::length(plane) * glm::length(normals[i])) {
      return 3;
    }
  }
  return rank;
}

// Largest s in [0, s_max] keeping |w0 + s*wv| <= max(cap, |w0|) (w: the grab point's offset
// from the ray): a leg may always bring the grab point back toward the cursor.
double cap_limit(const glm::dvec3& w0, const glm::dvec3& wv, double cap, double s_max) {
  cap = std::max(cap, glm::length(w0)) * (1.0 + 1e-9);  // motion along the ray keeps |w|
  // f(s) = |w0 + s wv|^2 - cap^2 = a s^2 + b s + c, with c <= 0: allowed where f <= 0.
  const double a = glm::dot(wv, wv), b = 2.0 * glm::dot(w0, wv);
  const double c = std::min(glm::dot(w0, w0) - cap * cap, 0.0);
  if (a * s_max * s_max + b * s_max + c <= 0.0) return s_max;  // the whole leg stays inside
  const double root_disc = std::sqrt(std::max(0.0, b * b - 4.0 * a * c));
  // The positive root, in the form that does not cancel.
  const double root = b > 0.0 ? (2.0 * c) / (-b - root_disc) : (-b + root_disc) / (2.0 * a);
  return std::clamp(root, 0.0, s_max);
}

}  // namespace

std::optional<glm::dvec3> snap_to_dyadic(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& t,
                                         double tolerance) {
  for (int k = 32; k <= 48; k += 4) {
    const double scale = std::ldexp(1.0, k);
    glm::dvec3 c;
    for (int i = 0; i < 3; ++i) c[i] = std::nearbyint(t[i] * scale) / scale;
    if (c == t || glm::length(c - t) > tolerance) continue;
    if (classify(mover, c, scene) != Relation::Penetrating) return c;
  }
  return std::nullopt;
}

glm::dvec3 ray_offset(const Ray& ray, const glm::dvec3& p) {
  glm::dvec3 q = p - ray.origin;
  return q - glm::dot(q, ray.direction) * ray.direction;
}

glm::dvec3 project_on_constraints(const glm::dvec3& v, const std::vector<glm::dvec3>& normals) {
  auto feasible = [&](const glm::dvec3& x) {
    for (const auto& n : normals)
      if (glm::dot(n, x) < -1e-12 * glm::length(v)) return false;
    return true;
  };
  if (feasible(v)) return v;
  glm::dvec3 best(0.0);
  double best_dist = glm::dot(v, v);  // x = 0 is always feasible
  const int m = static_cast<int>(normals.size());
  glm::dvec3 sel[3];
  double lambda[3];
  for (int i = 0; i < m; ++i) {
    sel[0] = normals[i];
    glm::dvec3 x;
    if (project_equalities(v, sel, 1, x, lambda) && lambda[0] <= 0 && feasible(x) && glm::dot(x - v, x - v) < best_dist)
      best = x, best_dist = glm::dot(x - v, x - v);
    for (int j = i + 1; j < m; ++j) {
      sel[1] = normals[j];
      if (project_equalities(v, sel, 2, x, lambda) && lambda[0] <= 0 && lambda[1] <= 0 && feasible(x) &&
          glm::dot(x - v, x - v) < best_dist)
        best = x, best_dist = glm::dot(x - v, x - v);
    }
  }
  return best;
}

namespace {

// The slide's legs; may_resnap: out of legs near a pinned pose, it may snap and go on once (the
// continuation after that snap may not).
SlideResult slide_legs(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& from,
                       const glm::dvec3& goal, const SlideCap& cap, int max_legs, bool may_resnap) {
  SlideResult r;
  r.translation = from;
  std::vector<glm::dvec3> normals = cap.known_contacts;
  r.normals = cap.known_contacts;
  const double scale = std::max(glm::length(goal - from), 1e-300);
  // Once per slide, a pinned pose is snapped onto the exact point the contacts define.
  int leg = 0;
  bool snapped = false;
  auto try_snap = [&]() {
    if (snapped || independent_count(normals) < 2) return false;
    snapped = true;
    auto c = snap_to_dyadic(mover, scene, r.translation, 1e-6 * scale);
    if (!c) return false;
    r.translation = *c;
    r.converged = false;
    normals.clear();
    leg = 0;  // a fresh start from the pinned pose
    return true;
  };
  // A contact normal is one facet of a pair's (non-convex) free region: as a half-space it
  // can block directions in which the pair in fact slides past (a shaft's wall vertex at the
  // bottom edge of a chamfer). When the cone of normals leaves nothing, try the axis
  // directions and the single-normal projections toward the goal, each with an exact leg,
  // and take the one that gets furthest toward the goal.
  int escapes = 0;
  auto try_escape = [&]() {
    if (escapes >= 4) return false;
    const glm::dvec3 rem = goal - r.translation;
    const double rem_len = glm::length(rem);
    if (rem_len < cap.min_escape) return false;  // (no direction makes more progress than this)
    ++escapes;
    std::vector<glm::dvec3> dirs;
    for (int i = 0; i < 3; ++i) {
      glm::dvec3 e(0.0);
      e[i] = rem[i];
      if (e[i] != 0.0) dirs.push_back(e);
    }
    for (const auto& n : normals) dirs.push_back(project_on_constraints(rem, {n}));
    // Tried in order of the progress each could make at most (its whole capped leg: every
    // direction has u . rem >= 0), a direction that cannot reach the best so far is not tried:
    // the same one wins as trying them all in order (the first with the most progress).
    struct Dir {
      glm::dvec3 u;
      double s_max, bound;
      std::size_t order;
    };
    std::vector<Dir> ways;
    const glm::dvec3 w0 = ray_offset(cap.ray, r.translation + cap.grab_minus_translation);
    const glm::dvec3 at = glm::abs(r.translation);
    const double slack = 1e-12 * (std::max({at.x, at.y, at.z}) + scale);
    for (std::size_t k = 0; k < dirs.size(); ++k) {
      const glm::dvec3& u = dirs[k];
      if (glm::length(u) <= 1e-12 * scale) continue;
      const glm::dvec3 wu = u - glm::dot(u, cap.ray.direction) * cap.ray.direction;
      const double s_max = cap_limit(w0, wu, cap.max_distance, 1.0);
      if (s_max <= 1e-12) continue;
      ways.push_back({u, s_max, s_max * glm::dot(u, rem) / rem_len + slack, k});
    }
    std::stable_sort(ways.begin(), ways.end(), [](const Dir& a, const Dir& b) { return a.bound > b.bound; });
    double best_progress = 1e-9 * scale;
    std::size_t best_order = dirs.size();
    std::optional<glm::dvec3> best;
    for (const Dir& w : ways) {
      if (w.bound < best_progress) break;  // sorted: none further can reach it either
      Impact imp = time_of_impact(mover, r.translation, w.u, 0.0, w.s_max, scene, ImpactUntil::FirstPenetration);
      glm::dvec3 to = imp.hit ? imp.translation : r.translation + w.s_max * w.u;
      if (!imp.hit && classify(mover, to, scene) == Relation::Penetrating) continue;
      const double progress = glm::dot(to - r.translation, rem) / rem_len;
      if (progress > best_progress || (best && progress == best_progress && w.order < best_order))
        best_progress = progress, best = to, best_order = w.order;
    }
    if (!best) return false;
    r.translation = *best;
    r.converged = false;
    normals.clear();
    return true;
  };
  // Stagnation: legs that together went nowhere (a part pushed into a float32 wall, cycling
  // between facet contacts a rounding apart) stop the slide as converged.
  glm::dvec3 mark = r.translation;
  int legs_run = 0;  // (leg restarts at a snap)
  // At the work budget, after a first leg: whether the slide stops here (where may_stop takes
  // it; or anywhere past stop_until).
  auto past_stop_until = [&] { return cap.stop_until != 0 && legs_run > 0 && exact_stats().work() >= cap.stop_until; };
  auto budget_stops = [&] {
    if (past_stop_until()) return true;
    if (cap.work_until == 0 || legs_run == 0 || exact_stats().work() < cap.work_until) return false;
    SlideResult so_far = r;
    so_far.constraints = independent_count(normals);
    return !cap.may_stop || cap.may_stop(so_far);
  };
  // Past stop_until, also before a snap or an escape (each costs many exact queries): a later
  // call, going on from here, meets the same contacts and tries them then.
  auto converged_stops = [&] {
    if (!past_stop_until()) return false;
    r.converged = false;
    r.cut = true;
    return true;
  };
  for (; leg < max_legs; ++leg, ++legs_run) {
    if (budget_stops()) {
      r.cut = true;
      break;
    }
    if (leg > 0 && leg % 8 == 0) {
      if (glm::length(r.translation - mark) <= 1e-4 * cap.max_distance) {
        r.converged = true;
        break;
      }
      mark = r.translation;
    }
    glm::dvec3 rem = goal - r.translation;
    if (glm::length(rem) <= 1e-12 * scale) {
      r.reached_goal = true;
      break;
    }
    glm::dvec3 v = project_on_constraints(rem, normals);
    // Components left by rounding the projection (a shaft pinned in an axis-aligned hole
    // can move only exactly along the axis) are dropped.
    for (int i = 0; i < 3; ++i)
      if (std::abs(v[i]) < 1e-9 * glm::length(v)) v[i] = 0.0;
    if (glm::length(v) <= 1e-12 * scale) {
      r.converged = true;
      if (converged_stops()) break;
      if (try_snap() || try_escape()) continue;
      break;
    }
    glm::dvec3 w0 = ray_offset(cap.ray, r.translation + cap.grab_minus_translation);
    glm::dvec3 wv = v - glm::dot(v, cap.ray.direction) * cap.ray.direction;
    double s_max = cap_limit(w0, wv, cap.max_distance, 1.0);
    if (s_max <= 1e-12) {
      r.capped = true;
      break;
    }
    Impact imp = time_of_impact(mover, r.translation, v, 0.0, s_max, scene, ImpactUntil::FirstPenetration);
    // Contacts the leg moves away from (v leaves their half-space's boundary) are left behind
    // once it has moved: only the ones it slides along stay active (a ball over a bumpy, finely
    // tessellated surface meets a new facet every leg; the old ones no longer hold it).
    auto leave_behind = [&] {
      if (!cap.leave_contacts) return;
      const double vl = glm::length(v);
      normals.erase(std::remove_if(normals.begin(), normals.end(),
                                   [&](const glm::dvec3& n) {
                                     return glm::dot(n, v) > tuning::kOrthogonal * glm::length(n) * vl;
                                   }),
                    normals.end());
    };
    if (imp.hit) {
      if (imp.s > 0.0) leave_behind();
      r.translation = imp.translation;
      bool known = false;
      for (const auto& n : normals) known = known || glm::length(n - imp.normal) < 1e-12;
      if (known && imp.s <= 0.0) {
        r.converged = true;  // the same contact blocks again: nothing left to slide along
        if (converged_stops()) break;
        if (try_snap() || try_escape()) continue;
        break;
      }
      if (!known) normals.push_back(imp.normal);
      r.normals.push_back(imp.normal);
      if (normals.size() > 6) normals.erase(normals.begin());
      continue;
    }
    glm::dvec3 next = r.translation + s_max * v;
    if (classify(mover, next, scene) == Relation::Penetrating) {
      r.converged = true;  // rounding of the leg's end would penetrate: stay
      break;
    }
    leave_behind();
    r.translation = next;
    if (s_max < 1.0) {
      r.capped = true;
      break;
    }
  }
  // Out of legs near a pinned pose (many tiny legs across the facets of a polygonal chamfer):
  // snap it and go on from there once.
  if (may_resnap && leg >= max_legs && !r.converged && !r.capped && !r.reached_goal && !r.cut && try_snap()) {
    SlideResult rest = slide_legs(mover, scene, r.translation, goal, cap, max_legs, false);  // once: no more re-snaps
    rest.normals.insert(rest.normals.begin(), r.normals.begin(), r.normals.end());
    rest.legs += legs_run;
    return rest;
  }
  r.constraints = independent_count(normals);
  r.active = normals;
  r.legs = legs_run;
  return r;
}

}  // namespace

SlideResult guided_slide(const ExactMover& mover, const ExactStatic& scene, const glm::dvec3& from,
                         const glm::dvec3& goal, const SlideCap& cap, int max_legs) {
  return slide_legs(mover, scene, from, goal, cap, std::max(max_legs, 0), max_legs > 0);
}

}  // namespace ofs

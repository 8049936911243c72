#include "policy/orca_linear_program.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace utm::policy {
namespace {

constexpr double kEps = 1e-9;

// How far v lies on the wrong side of plane p [m/s] (> 0: violated).
double violation(const OrcaPlane& p, const Vec3& v) { return p.normal.dot(p.point - v); }

// What the programs optimise: the point closest to `target`, or (along = true) the point farthest
// in the unit direction `target`.
struct Objective {
  Vec3 target;
  bool along = false;
};

// 1-D program on the line point + t * dir (dir unit) inside the ball of radius r, subject to
// planes[0, count): writes the optimum to *out; false when the feasible interval is empty.
bool solveOnLine(std::span<const OrcaPlane> planes, std::size_t count, const Vec3& point,
                 const Vec3& dir, double r, const Objective& obj, Vec3* out) {
  const double b = point.dot(dir);
  const double disc = b * b + r * r - point.squaredNorm();
  if (disc < 0.0) return false;  // the line misses the ball
  const double root = std::sqrt(disc);
  double lo = -b - root, hi = -b + root;
  for (std::size_t k = 0; k < count; ++k) {
    // planes[k] on the line: t * (n . dir) >= n . (q - point).
    const double rate = planes[k].normal.dot(dir);
    const double need = planes[k].normal.dot(planes[k].point - point);
    if (std::abs(rate) <= kEps) {
      if (need > kEps) return false;  // parallel and on the wrong side
      continue;
    }
    const double t = need / rate;
    if (rate > 0.0) {
      lo = std::max(lo, t);
    } else {
      hi = std::min(hi, t);
    }
    if (lo > hi) return false;
  }
  double t;
  if (obj.along) {
    t = obj.target.dot(dir) > 0.0 ? hi : lo;
  } else {
    t = std::clamp(dir.dot(obj.target - point), lo, hi);
  }
  *out = point + t * dir;
  return true;
}

// 2-D program on the boundary of planes[index] inside the ball, subject to planes[0, index):
// writes the optimum to *out; false when infeasible (then *out is unspecified).
bool solveOnPlane(std::span<const OrcaPlane> planes, std::size_t index, double r,
                  const Objective& obj, Vec3* out) {
  const OrcaPlane& plane = planes[index];
  const double offset = plane.point.dot(plane.normal);  // signed distance of the plane from 0
  const double disc_r2 = r * r - offset * offset;       // squared radius of the cut disc
  if (disc_r2 < 0.0) return false;                      // the plane misses the ball
  const Vec3 centre = offset * plane.normal;
  Vec3 v;
  if (obj.along) {
    const Vec3 in_plane = obj.target - obj.target.dot(plane.normal) * plane.normal;
    const double len2 = in_plane.squaredNorm();
    v = len2 <= kEps ? centre : Vec3(centre + std::sqrt(disc_r2 / len2) * in_plane);
  } else {
    v = obj.target + (plane.point - obj.target).dot(plane.normal) * plane.normal;
    if (v.squaredNorm() > r * r) {
      const Vec3 radial = v - centre;
      v = centre + std::sqrt(disc_r2 / radial.squaredNorm()) * radial;
    }
  }
  for (std::size_t k = 0; k < index; ++k) {
    if (violation(planes[k], v) <= 0.0) continue;
    // The optimum moves onto the line where planes[k] meets this plane.
    const Vec3 cross = planes[k].normal.cross(plane.normal);
    if (cross.squaredNorm() <= kEps) return false;  // parallel: this plane is infeasible
    const Vec3 dir = cross.normalized();
    const Vec3 across = dir.cross(plane.normal);  // in this plane, perpendicular to the line
    const Vec3 on_line = plane.point + ((planes[k].point - plane.point).dot(planes[k].normal) /
                                        across.dot(planes[k].normal)) *
                                           across;
    if (!solveOnLine(planes, k, on_line, dir, r, obj, &v)) return false;
  }
  *out = v;
  return true;
}

// 3-D program: the optimum of obj inside the ball subject to all planes, built incrementally.
// Returns planes.size() on success, else the index of the first plane that made it infeasible;
// *v then holds the optimum over the planes before it.
std::size_t solveInBall(std::span<const OrcaPlane> planes, double r, const Objective& obj,
                        Vec3* v) {
  if (obj.along) {
    *v = obj.target * r;
  } else if (obj.target.squaredNorm() > r * r) {
    *v = obj.target.normalized() * r;
  } else {
    *v = obj.target;
  }
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (violation(planes[k], *v) <= 0.0) continue;
    Vec3 next;
    if (!solveOnPlane(planes, k, r, obj, &next)) return k;
    *v = next;
  }
  return planes.size();
}

// Least-violation fallback from plane `first` on (the planes before it are satisfied by *v):
// for each plane violated more than the current worst, minimise its violation subject to "no
// earlier plane violated more", i.e. the bisector half-spaces, and keep the result.
void leastViolation(std::span<const OrcaPlane> planes, std::size_t first, double r, Vec3* v) {
  double worst = 0.0;
  std::vector<OrcaPlane> bisectors;
  for (std::size_t i = first; i < planes.size(); ++i) {
    if (violation(planes[i], *v) <= worst) continue;
    const OrcaPlane& pi = planes[i];
    bisectors.clear();
    for (std::size_t j = 0; j < i; ++j) {
      const OrcaPlane& pj = planes[j];
      OrcaPlane b;
      const Vec3 cross = pj.normal.cross(pi.normal);
      if (cross.squaredNorm() <= kEps) {
        if (pi.normal.dot(pj.normal) > 0.0) continue;  // same direction: implied by plane i
        b.point = 0.5 * (pi.point + pj.point);         // opposite: the mid plane
      } else {
        const Vec3 across = cross.cross(pi.normal);  // in plane i, toward plane j's line
        b.point =
            pi.point + ((pj.point - pi.point).dot(pj.normal) / across.dot(pj.normal)) * across;
      }
      b.normal = (pj.normal - pi.normal).normalized();
      bisectors.push_back(b);
    }
    Vec3 candidate;
    // Always feasible in exact arithmetic (the bisectors meet on plane i's normal line); on a
    // rounding failure the previous velocity is kept.
    if (solveInBall(bisectors, r, {pi.normal, true}, &candidate) == bisectors.size()) {
      *v = candidate;
    }
    worst = violation(pi, *v);
  }
}

}  // namespace

OrcaSolution solveOrcaProgram(std::span<const OrcaPlane> planes, double max_speed,
                              const Vec3& preferred) {
  OrcaSolution s;
  const std::size_t failed = solveInBall(planes, max_speed, {preferred, false}, &s.velocity);
  s.feasible = failed == planes.size();
  if (!s.feasible) leastViolation(planes, failed, max_speed, &s.velocity);
  s.max_violation = planes.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
  for (const OrcaPlane& p : planes)
    s.max_violation = std::max(s.max_violation, violation(p, s.velocity));
  return s;
}

}  // namespace utm::policy

#include "utm/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace utm {

bool Aabb::contains(const Vec3& p, double margin) const {
  return (p.array() >= lo.array() - margin).all() && (p.array() <= hi.array() + margin).all();
}

double Aabb::distance(const Vec3& p) const {
  const Vec3 d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.norm();
}

double Aabb::exitDistance(const Vec3& p, const Vec3& d) const {
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0.0) {
      t = std::min(t, (hi[i] - p[i]) / d[i]);
    } else if (d[i] < 0.0) {
      t = std::min(t, (lo[i] - p[i]) / d[i]);
    }
  }
  return std::max(0.0, t);
}

bool Aabb::intersectsSegment(const Vec3& a, const Vec3& b) const {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool Obstacle::contains(const Vec3& p, double margin) const {
  if (shape == Shape::kBox) return box.contains(p, margin);
  if (p.z() < base.z() - margin || p.z() > base.z() + height + margin) return false;
  const double r = std::hypot(p.x() - base.x(), p.y() - base.y());
  return r <= radius + margin;
}

double Obstacle::distance(const Vec3& p) const {
  if (shape == Shape::kBox) return box.distance(p);
  const double r = std::hypot(p.x() - base.x(), p.y() - base.y());
  const double dr = std::max(0.0, r - radius);
  const double dz = std::max({0.0, base.z() - p.z(), p.z() - (base.z() + height)});
  return std::hypot(dr, dz);
}

bool Obstacle::intersectsSegment(const Vec3& a, const Vec3& b) const {
  if (shape == Shape::kBox) return box.intersectsSegment(a, b);
  // Vertical cylinder: the parameter interval inside the height band, intersected with the
  // interval where the horizontal distance to the axis is <= radius (a quadratic in t).
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  const double z_lo = base.z(), z_hi = base.z() + height;
  if (d.z() == 0.0) {
    if (a.z() < z_lo || a.z() > z_hi) return false;
  } else {
    double ta = (z_lo - a.z()) / d.z(), tb = (z_hi - a.z()) / d.z();
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  const double px = a.x() - base.x(), py = a.y() - base.y();
  const double qa = d.x() * d.x() + d.y() * d.y();
  const double qb = 2.0 * (px * d.x() + py * d.y());
  const double qc = px * px + py * py - radius * radius;
  if (qa == 0.0) return qc <= 0.0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  const double r0 = (-qb - root) / (2.0 * qa), r1 = (-qb + root) / (2.0 * qa);
  return std::max(t0, r0) <= std::min(t1, r1);
}

Aabb Obstacle::bounds() const {
  if (shape == Shape::kBox) return box;
  return Aabb{base - Vec3(radius, radius, 0.0), base + Vec3(radius, radius, height)};
}

}  // namespace utm

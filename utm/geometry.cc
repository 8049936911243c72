#include "utm/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

Aabb Obstacle::bounds() const {
  if (shape == Shape::kBox) return box;
  return Aabb{base - Vec3(radius, radius, 0.0), base + Vec3(radius, radius, height)};
}

}  // namespace utm

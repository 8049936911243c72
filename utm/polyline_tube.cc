#include "utm/polyline_tube.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace utm {
namespace {

// Distance from q to segment [a, b] and the closest point.
double segmentDistance(const Vec2& q, const Vec2& a, const Vec2& b, Vec2* closest = nullptr) {
  const Vec2 ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  const Vec2 c = a + t * ab;
  if (closest != nullptr) *closest = c;
  return (q - c).norm();
}

}  // namespace

PolylineTube::PolylineTube(std::vector<Vec2> centreline, double width, double floor, double ceiling)
    : centreline_(std::move(centreline)),
      half_width_(0.5 * width),
      floor_(floor),
      ceiling_(ceiling) {
  if (centreline_.size() < 2) {
    throw std::invalid_argument("PolylineTube: needs >= 2 centreline points, got " +
                                std::to_string(centreline_.size()));
  }
  for (std::size_t k = 0; k < centreline_.size(); ++k) {
    if (!centreline_[k].allFinite()) {
      throw std::invalid_argument("PolylineTube: centreline point " + std::to_string(k) +
                                  " is not finite");
    }
    if (k > 0 && centreline_[k] == centreline_[k - 1]) {
      throw std::invalid_argument("PolylineTube: centreline point " + std::to_string(k) +
                                  " repeats the previous one");
    }
  }
  if (!std::isfinite(width) || !(width > 0.0)) {
    throw std::invalid_argument("PolylineTube: width must be > 0, got " + std::to_string(width));
  }
  if (!std::isfinite(floor) || !std::isfinite(ceiling) || !(floor < ceiling)) {
    throw std::invalid_argument("PolylineTube: floor " + std::to_string(floor) +
                                " must be < ceiling " + std::to_string(ceiling));
  }
}

PolylineTube::Nearest PolylineTube::nearest(const Vec3& p) const {
  const Vec2 q = p.head<2>();
  Nearest best;
  best.distance = -1.0;
  for (std::size_t k = 0; k + 1 < centreline_.size(); ++k) {
    Vec2 c;
    const double d = segmentDistance(q, centreline_[k], centreline_[k + 1], &c);
    if (best.distance < 0.0 || d < best.distance) best = {c, static_cast<int>(k), d};
  }
  return best;
}

bool PolylineTube::contains(const Vec3& p) const {
  return p.z() >= floor_ && p.z() <= ceiling_ && distance(p) <= half_width_;
}

bool PolylineTube::containsSegment(const Vec3& a, const Vec3& b) const {
  if (!contains(a) || !contains(b)) return false;
  // Exact when both ends lie in one capsule (a convex set): z is linear along the segment, so
  // both ends inside the altitude band suffice for the whole segment.
  for (std::size_t k = 0; k + 1 < centreline_.size(); ++k) {
    const Vec2 p = centreline_[k], q = centreline_[k + 1];
    if (segmentDistance(a.head<2>(), p, q) <= half_width_ &&
        segmentDistance(b.head<2>(), p, q) <= half_width_) {
      return true;
    }
  }
  const double length = (b - a).head<2>().norm();
  const int n = static_cast<int>(
      std::clamp(std::ceil(length / kSegmentCheckStep), 1.0, double(kMaxSegmentSamples)));
  const double slack = 0.5 * length / n;  // every point is within this of a sample
  for (int k = 0; k <= n; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
    if (distance(p) > half_width_ - slack) return false;
  }
  return true;
}

Aabb PolylineTube::bounds() const {
  Vec2 lo = centreline_.front(), hi = centreline_.front();
  for (const Vec2& c : centreline_) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo.array() -= half_width_;
  hi.array() += half_width_;
  return Aabb{Vec3(lo.x(), lo.y(), floor_), Vec3(hi.x(), hi.y(), ceiling_)};
}

}  // namespace utm

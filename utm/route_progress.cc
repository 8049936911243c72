#include "utm/route_progress.h"

#include <algorithm>

namespace utm {

double distanceToSegment(const Vec3& a, const Vec3& b, const Vec3& q) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}

double remainingRouteLength(const AgentSpec& spec, int next, const Vec3& pos) {
  double length = 0.0;
  Vec3 prev = pos;
  for (int k = next; k < static_cast<int>(spec.route.size()); ++k) {
    length += (spec.route[k] - prev).norm();
    prev = spec.route[k];
  }
  return length;
}

Vec3 pointAlongRemainingRoute(const AgentSpec& spec, int next, const Vec3& pos, double fraction) {
  double left = std::clamp(fraction, 0.0, 1.0) * remainingRouteLength(spec, next, pos);
  Vec3 prev = pos;
  for (int k = next; k < static_cast<int>(spec.route.size()); ++k) {
    const double seg = (spec.route[k] - prev).norm();
    if (seg > 0.0 && left <= seg) return prev + (left / seg) * (spec.route[k] - prev);
    left -= seg;
    prev = spec.route[k];
  }
  return prev;
}

double distanceToRemainingRoute(const AgentSpec& spec, int next, const Vec3& pos, const Vec3& q) {
  double best = (q - pos).norm();
  Vec3 prev = pos;
  for (int k = next; k < static_cast<int>(spec.route.size()); ++k) {
    best = std::min(best, distanceToSegment(prev, spec.route[k], q));
    prev = spec.route[k];
  }
  return best;
}

int advanceWaypoint(const AgentSpec& spec, int next, const Vec3& pos, double tolerance) {
  const int last = static_cast<int>(spec.route.size()) - 1;
  Vec3 leg_start = next > 0 ? spec.route[next - 1] : spec.start;
  while (next < last) {
    const Vec3& w = spec.route[next];
    const Vec3 leg = w - leg_start;
    const bool reached = (pos - w).norm() <= tolerance;
    const bool passed = leg.squaredNorm() > 0.0 && (pos - w).dot(leg) >= 0.0;
    if (!reached && !passed) break;
    leg_start = w;
    ++next;
  }
  return next;
}

}  // namespace utm

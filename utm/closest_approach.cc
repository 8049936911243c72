#include "utm/closest_approach.h"

#include <algorithm>

namespace utm {

Approach closestApproach(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1) {
  const Vec3 d0 = b0 - a0;
  const Vec3 dv = (b1 - b0) - (a1 - a0);
  const double vv = dv.squaredNorm();
  double tau = 0.0;
  if (vv > 0.0) tau = std::clamp(-d0.dot(dv) / vv, 0.0, 1.0);
  return {(d0 + tau * dv).norm(), tau};
}

}  // namespace utm

#include "utm/velocity_command.h"

#include <algorithm>
#include <cmath>

namespace utm {

Vec3 boundedVelocity(const VelocityLimits& limits, const Vec3& current, const Vec3& command,
                     double dt_s) {
  Vec3 v = command.allFinite() ? command : Vec3::Zero();
  const double horizontal = std::hypot(v.x(), v.y());
  if (horizontal > limits.max_speed) {
    const double k = limits.max_speed / horizontal;
    v.x() *= k;
    v.y() *= k;
  }
  v.z() = std::clamp(v.z(), -limits.max_climb_rate, limits.max_climb_rate);
  const Vec3 change = v - current;
  const double max_change = limits.max_accel * dt_s;
  const double n = change.norm();
  if (n > max_change) v = current + change * (max_change / n);
  return v;
}

}  // namespace utm

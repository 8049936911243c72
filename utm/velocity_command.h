// The continuous action: a commanded 3-D velocity, bounded like a multirotor's flight envelope.
// The drone flies the bounded velocity for the whole step (displacement = v * dt), so a
// geometric resolver (MVP, ORCA) can steer exactly instead of rounding to the paper's six moves.
#pragma once

#include "utm/geometry.h"

namespace utm {

/// Flight envelope of velocity-commanded drones (SimParams::velocity).
struct VelocityLimits {
  double max_speed = 7.5;       ///< horizontal speed bound [m/s], > 0 (the paper's 0.75 m / 0.1 s)
  double max_climb_rate = 5.3;  ///< vertical speed bound, up and down [m/s], > 0 (a 45 deg move)
  double max_accel = 10.0;      ///< bound on |v_new - v_old| / dt [m/s^2], > 0
};

/// Velocity [m/s] a drone flying `current` [m/s] reaches in one step of `dt_s` [s] > 0 when
/// commanded `command` [m/s]: the command is first clipped to the envelope (horizontal speed to
/// max_speed, vertical speed to +-max_climb_rate; the clipping keeps the direction of the
/// horizontal part), then the change from `current` is shortened to max_accel * dt. When
/// `current` lies inside the envelope the result does too (the envelope is convex). A
/// non-finite command counts as zero (hover).
Vec3 boundedVelocity(const VelocityLimits& limits, const Vec3& current, const Vec3& command,
                     double dt_s);

}  // namespace utm

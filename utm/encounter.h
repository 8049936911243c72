// Pairwise encounter geometry under constant velocities: time to collision, closest point of
// approach and the risk score used in the observations.
#pragma once

#include "utm/geometry.h"

namespace utm {

/// Encounter of an intruder relative to an ownship, both at constant velocity.
struct Encounter {
  double distance = 0.0;       ///< current centre distance |r| [m]
  double ttc = 0.0;            ///< time to collision [s], in [0, cap]
  double t_cpa = 0.0;          ///< time of closest approach [s], in [0, cap]
  double d_cpa = 0.0;          ///< distance at closest approach [m]
  double closing_speed = 0.0;  ///< -d|r|/dt [m/s], > 0 when closing
  double risk = 0.0;           ///< risk score in [0, 1]
};

/// Evaluates an encounter. `rel_pos` = intruder - own [m], `rel_vel` = intruder - own [m/s].
///
/// TTC: smallest t >= 0 with |rel_pos + rel_vel t| = collision_radius; 0 when already closer
/// than the radius; `cap` when the straight-line motions never come that close (or the
/// relative speed is below 1e-9 m/s); results above `cap` are capped.
/// CPA: t_cpa = clamp(-(r.v)/|v|^2, 0, cap), d_cpa = |r + v t_cpa|.
/// Risk: max(0, 1 - d_cpa / risk_range) * (1 - t_cpa / cap): 1 for an intruder on a collision
/// course that is about to arrive, 0 when the closest approach stays beyond `risk_range` or
/// lies a full `cap` ahead.
/// Ranges: collision_radius > 0 [m], cap > 0 [s], risk_range > 0 [m].
Encounter evaluateEncounter(const Vec3& rel_pos, const Vec3& rel_vel, double collision_radius,
                            double cap, double risk_range);

}  // namespace utm

// Rule-based baselines for corridor runs: Modified Voltage Potential (MVP) conflict resolution,
// as in BlueSky's MVP resolver (Hoekstra et al.), flown either at full strength on velocity
// commands (drones with utm::ActionMode::kVelocity) or mapped onto the six discrete actions,
// and the "none" controller (route follower without avoidance).
//
// MVP, per drone i and per conflict pair (i, j) reported by the ConflictDetector (the drone's
// formation partner excluded): with d = p_j - p_i, v = v_j - v_i, the horizontal time of
// closest approach t = -(d_xy . v_xy) / |v_xy|^2 (clamped to >= min_tcpa_s) and the CPA vector
// c = d + v t, the ownship's velocity change pushes the CPA out of the protected zone along -c:
//   dv_xy = -(R' - |c_xy|) c_xy / (t |c_xy|),  R' = R_pz * resolution_factor,
// with BlueSky's two refinements: when the intruder is still outside the zone (R' < |d|) the
// numerator uses R' / cos(asin(R' / |d|) - asin(|c_xy| / |d|)) so that the new relative track
// is tangent to the zone instead of grazing it; and for (near) head-on geometry (|c_xy| < 1e-3
// R') c_xy is replaced by the right-hand perpendicular of d (so both drones of a head-on pair
// sidestep to their left and pass each other). Vertical (when enabled): the ownship moves away
// from the intruder's altitude, dv_z = -sign(d_z) (H' - |d_z|) / t, where H' = H_pz *
// resolution_factor (no vertical resolution for d_z = 0). Velocity changes of all conflicts add.
// Formation partners (Hero + Friend, flying 3 m apart inside each other's protected zone) resolve
// as one: each takes the mean of the two partners' summed changes over those in conflict, so
// their manoeuvres are parallel (resolving them independently pushed partners into each other).
//
// Velocity-commanded drones (full strength): the command is the route-following velocity plus
// the summed dv, flown as it is (the engine bounds it by the scenario's speed, climb-rate and
// acceleration limits, utm/velocity_command.h). Route-following velocity: toward the next
// waypoint at SimParams::velocity.max_speed, slowed to reach the waypoint in one step when it
// is closer.
//
// Mapping onto the discrete actions: the commanded velocity is the route-following velocity
// (toward the next waypoint at the move speed) plus the summed dv; its displacement per step,
// D = v_cmd dt capped at move_delta, is realised by error diffusion: each step picks the action
// whose displacement is closest to E + D, where E (per drone, capped at move_delta) accumulates
// what previous steps left undone, so the average motion tracks the MVP command. Without a
// conflict the drone follows its route (closest action to the next waypoint) and E is reset.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "utm/conflict_detector.h"
#include "utm/geometry.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm::policy {

/// MVP tuning.
struct MvpOptions {
  double resolution_factor = 1.1;  ///< zone scale R', H' = factor * (R_pz, H_pz), >= 1
  double min_tcpa_s = 1.0;         ///< lower clamp of t in the formulas [s], > 0
  bool vertical = true;            ///< add the vertical component
};

/// MVP velocity change [m/s] of the ownship for one conflict: rel_pos = intruder - own [m],
/// rel_vel = intruder - own [m/s] (see the file comment). Pure function.
Vec3 mvpResolution(const ConflictParams& params, const MvpOptions& options, const Vec3& rel_pos,
                   const Vec3& rel_vel);

/// Action of drone `self` that follows its route (closest action to the next waypoint).
int routeFollowAction(const World& world, const SimState& state, int self);

/// Velocity [m/s] of drone `self` that follows its route: toward its next waypoint at
/// world.sim.velocity.max_speed, or slower when the waypoint is less than one step away.
Vec3 routeFollowVelocity(const World& world, const SimState& state, int self);

/// MVP over a fleet. Keeps the per-drone error-diffusion state between steps: use one resolver
/// per run (and per thread).
class MvpController {
 public:
  explicit MvpController(const ConflictParams& params, const MvpOptions& options = {});

  /// Writes the command of every flying drone i with apply[i] != 0, from the conflicts in
  /// `encounters` (detector output for the current state, sorted by (i, j)); pairs with
  /// partner[i] == j are ignored: velocities[i] [m/s] for drones with ActionMode::kVelocity
  /// (velocities must then have world.size() entries), actions[i] for the others. Spans have
  /// world.size() entries (partner may be empty; velocities may be empty without velocity
  /// drones).
  void decide(const World& world, const SimState& state, std::span<const PairEncounter> encounters,
              std::span<const std::uint8_t> apply, std::span<const int> partner,
              std::span<int> actions, std::span<Vec3> velocities = {});

  /// Summed velocity change of the last decide() for drone i [m/s] (0 without conflicts).
  const Vec3& lastResolution(int i) const { return dv_[i]; }

 private:
  ConflictParams params_;
  MvpOptions options_;
  std::vector<Vec3> dv_;
  std::vector<Vec3> error_;
  std::vector<std::uint8_t> in_conflict_;
};

/// "none": every flying drone with apply[i] != 0 follows its route.
void routeFollowAll(const World& world, const SimState& state, std::span<const std::uint8_t> apply,
                    std::span<int> actions);

}  // namespace utm::policy

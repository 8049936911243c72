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
// from the intruder's altitude, dv_z = sense (H' - |d_z|) / t, where H' = H_pz * resolution_factor
// and sense = -sign(d_z); for a level pair (d_z = 0) sense = -sign(v_z) (away from where the
// intruder is heading); for a level pair without relative climb (d_z = v_z = 0, e.g. two drones
// on one cruise layer) the caller's tie-break: the lower drone index climbs, the higher
// descends, so the two always take opposite senses (BlueSky's 2026 fix; before it, and before
// this version here, such a pair got the same sense or no vertical resolution at all).
// Velocity changes of all conflicts add (every conflict pair the detector reports, both drones).
// Formation partners (Hero + Friend, flying 3 m apart inside each other's protected zone) resolve
// as one: each takes the mean of the two partners' summed changes over those in conflict, so
// their manoeuvres are parallel (resolving them independently pushed partners into each other);
// on velocity commands both also hold while either does.
//
// Velocity-commanded drones (full strength, with BlueSky's resume-navigation rule):
// * in conflict: command = route-following velocity + the summed dv (vertical included: the
//   climb or descent ends by itself when the vertical intrusion is resolved, our counterpart of
//   BlueSky's altitude target);
// * not in conflict but resolving: a pair stays under resolution from its first conflict until
//   it is past its closest point of approach (horizontally diverging, d_xy . v_xy >= 0) and out
//   of LoS (|d_xy| >= R_pz or |d_z| >= H_pz; BlueSky asks for no horizontal LoS, which would
//   keep a pair flying the same legs on two layers, vertically clear, resolving past the
//   route's bends); meanwhile its drones keep the horizontal change of their last conflict step
//   (turning back to the plain route would recreate the conflict) and get no vertical change:
//   no vertical command without a conflict (BlueSky's 2026 fix of the altitude target
//   vs * 1e9 it used to set for drones not in conflict). BlueSky holds the whole velocity
//   instead; holding it here (first version) flew resolving drones straight into the corridor
//   walls, where the clamp stopped one formation partner and not the other;
// * otherwise: the route-following velocity.
// The command is flown as it is (the engine bounds it by the scenario's speed, climb-rate and
// acceleration limits, utm/velocity_command.h). Route-following velocity: toward the next
// waypoint at SimParams::velocity.max_speed, slowed to reach the waypoint in one step when it is
// closer.
//
// Mapping onto the discrete actions: the commanded velocity is the route-following velocity
// (toward the next waypoint at the move speed) plus the summed dv; its displacement per step,
// D = v_cmd dt capped at move_delta, is realised by error diffusion: each step picks the action
// whose displacement is closest to E + D, where E (per drone, capped at move_delta) accumulates
// what previous steps left undone, so the average motion tracks the MVP command. Without a
// conflict the drone follows its route (closest action to the next waypoint) and E is reset.
// The six-move variant is the earlier MVP of this project (route velocity + dv, no hold until
// past CPA); it shares the resolution formula, and hence the vertical tie-break.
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
/// rel_vel = intruder - own [m/s]; tie_sense (+1 climb, -1 descend) is the vertical sense when
/// rel_pos.z = rel_vel.z = 0 (the two drones of a pair must pass opposite values). See the file
/// comment. Pure function.
Vec3 mvpResolution(const ConflictParams& params, const MvpOptions& options, const Vec3& rel_pos,
                   const Vec3& rel_vel, int tie_sense);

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
  /// Pairs under resolution after the last decide() (sorted by (i, j)): this step's conflicts
  /// and earlier ones not yet past their closest point of approach (see the file comment).
  std::span<const IndexPair> resolvingPairs() const { return resolving_; }

 private:
  ConflictParams params_;
  MvpOptions options_;
  std::vector<Vec3> dv_;
  std::vector<Vec3> error_;
  std::vector<std::uint8_t> in_conflict_;
  std::vector<std::uint8_t> holding_;  // in a pair under resolution this step
  std::vector<Vec3> held_;             // horizontal change of the drone's last conflict step
  std::vector<IndexPair> current_;     // this step's conflict pairs
  std::vector<IndexPair> resolving_;   // pairs under resolution, kept between steps
  std::vector<IndexPair> merged_;      // scratch
};

/// "none": every flying drone with apply[i] != 0 follows its route.
void routeFollowAll(const World& world, const SimState& state, std::span<const std::uint8_t> apply,
                    std::span<int> actions);

}  // namespace utm::policy

// Per-drone rewards of the fleet phase (`utm train --phase fleet`, docs/fleet-policy.md): every
// cooperative drone of a corridor fleet is a learner, rewarded each step for progress along its
// route and penalised for loss of separation (by its severity), NMAC, collision, geofence
// violations and drifting off its route.
//
// Per step, for a drone flying at the start of the step (our choice of terms and constants; the
// paper has no fleet phase):
//   r = progress_per_m * (remaining route before - after)
//     - step_penalty
//     - los_weight * (los_base + severity)      while in LoS with a non-partner drone
//     - nmac_weight                             while in NMAC with a non-partner drone
//     - geofence                                when the step's move was clamped or ends outside
//                                               the corridor
//     - drift_weight * min(1, (d - drift_tolerance_m) / drift_tolerance_m)
//                                               for a cross-track distance d > drift_tolerance_m
//     + goal                                    when it lands at its goal (terminal)
//     + collision                               when it crashes (terminal, negative)
// LoS, NMAC and severity are those of the fleet's conflict detector at the end of the step
// (utm::PairEncounter); the formation partner is excluded from LoS and NMAC, as in the metrics.
#pragma once

#include <span>
#include <vector>

#include "utm/fleet_step.h"

namespace utm::training {

/// Reward constants (defaults: our choice, see the file comment).
struct FleetRewards {
  double progress_per_m = 0.1;     ///< per metre of route flown [1/m], >= 0
  double step_penalty = 0.01;      ///< per step, >= 0
  double los_weight = 0.5;         ///< per LoS step, >= 0
  double los_base = 0.5;           ///< LoS penalty at severity 0, >= 0
  double nmac_weight = 1.0;        ///< per NMAC step, >= 0
  double geofence = 0.5;           ///< per violating step, >= 0
  double drift_weight = 0.05;      ///< per step at the full drift penalty, >= 0
  double drift_tolerance_m = 5.0;  ///< cross-track distance without penalty [m], > 0
  double goal = 10.0;              ///< landing at the goal, >= 0
  double collision = -20.0;        ///< crash (drone or building), <= 0

  /// Throws std::invalid_argument naming the first out-of-range field.
  void validate() const;
};

/// What one step did to each drone: fill before() before FleetSim::advance and after() after
/// the following FleetSim::sense().
class FleetRewardTracker {
 public:
  FleetRewardTracker(const Fleet& fleet, FleetRewards rewards);

  /// Records the remaining route and geofence counters of the flying drones of `sim`.
  void before(const FleetSim& sim);
  /// Rewards of the step for every slot (0 for drones that were not flying at before()),
  /// from the state and encounters of `sim` after advance() and sense().
  void after(const FleetSim& sim, std::span<float> rewards);

  /// Cross-track distance [m] of flying drone i from its current route leg.
  static double crossTrack(const Fleet& fleet, const SimState& state, int i);

 private:
  const Fleet& fleet_;
  FleetRewards rewards_;
  std::vector<double> remaining_;
  std::vector<int> geofence_hits_;
  std::vector<std::uint8_t> flying_;
  std::vector<double> los_;  // per slot: worst LoS severity + los_base this step (0: none)
  std::vector<std::uint8_t> nmac_;
};

}  // namespace utm::training

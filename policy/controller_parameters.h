// The parameters each cooperative controller flies with in a fleet, by name, for publication
// next to its results (utm sweep writes them to sweep.json and sweep_parameters.csv), so that the
// baselines' terms can be compared: sensing range, zones, look-ahead, dynamics.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "policy/fleet_controller.h"

namespace utm::policy {

/// One named parameter: name (with its unit as suffix, e.g. "sensing_range_m") and value.
using NamedParameter = std::pair<std::string, double>;

/// The parameters of `mode` on `fleet` (its world, separation thresholds and envelope), in a
/// fixed order. Every mode lists the common terms: action mode (1 = velocity commands, 0 = the
/// six moves), control step dt_s, collision_radius_m, protected_radius_m,
/// protected_half_height_m, lookahead_s, and the envelope (max_speed_mps, max_climb_rate_mps,
/// max_accel_mps2 for velocity modes; move_delta_m for move modes); then per mode:
/// * hero: sensing_range_m (camera range: the intruder slot's candidates);
/// * mvp, mvp-moves: sensing_range_m (the detector's reach for max_speed: the conflicts MVP sees),
///   resolution_factor, min_tcpa_s, vertical (0/1);
/// * orca: the OrcaParameters (sensing_range_m, time_horizon_s, zone_radius_m,
///   zone_half_height_m, partner_radius_m, max_neighbors, control_step_s) and radius_factor;
/// * fleet, hybrid: sensing_range_m, max_intruders (K of `fleet_obs`, the policy's), horizon_s,
///   and the collision guard's (policy/collision_guard.h) guard_keep_out_m, guard_reach_m;
///   hybrid also shield_time_to_loss_s and the shield MVP's shield_resolution_factor;
/// * guard: guard_keep_out_m, guard_reach_m;
/// * none: nothing more.
/// Throws std::invalid_argument as orcaParameters does (kOrca).
std::vector<NamedParameter> controllerParameters(const Fleet& fleet, AvoidanceMode mode,
                                                 const MvpOptions& mvp = {},
                                                 const OrcaOptions& orca = {},
                                                 const IntruderObservationParams& fleet_obs = {},
                                                 const FleetShield& shield = {});

}  // namespace utm::policy

// ORCA-3D baseline for corridor runs: optimal reciprocal collision avoidance (van den Berg et al.
// 2011), the algorithm of RVO2-3D, flown on velocity commands (utm::ActionMode::kVelocity).
//
// Per drone i with apply[i] != 0, every step, from the pre-step state:
//   1. Neighbours: the flying drones within OrcaParameters::sensing_range_m (3-D, true positions;
//      the formation partner excluded), the max_neighbors nearest (ties: lower index), found
//      with a utm::SpatialGrid.
//   2. One ORCA half-space per neighbour j, computed in a vertically scaled space (z multiplied
//      by s = R_pz / H_pz, the detector's protected radius over its half-height), where the
//      protected cylinder becomes round: the pair's zone is the sphere of radius
//      R = radius_factor * R_pz there, i.e. the ellipsoid of semi-axes R, R, R / s in metres
//      (11 m, 11 m, 5.5 m by default: MVP's zone R' = 1.1 R_pz, H' = 1.1 H_pz along each axis).
//      With d = s(p_j - p_i), w0 = s(v_i - v_j) and time horizon tau (the detector's
//      look-ahead, MVP's): when |d| > R, the velocity obstacle is the cone toward the disc of
//      radius R around d, truncated by the sphere of radius R / tau around d / tau; otherwise (the
//      zone is already entered) the sphere of radius R / dt around d / dt, dt = the control step.
//      u = the smallest change of w0 that leaves the obstacle (outward normal n = u / |u|); the
//      half-space is {v : n . (v - (v_i + f u)) >= 0}, f = 1/2 when j also runs ORCA (reciprocal:
//      each drone takes half), f = 1 when j does not reciprocate (non-cooperative drones,
//      interceptors and drones not in `apply` keep their own course, so i takes all of it).
//      The plane is mapped back to metres (point and normal through the scaling; a linear map
//      keeps half-spaces half-spaces).
//      Degenerate geometry (w = 0: an exactly collinear head-on pair, where the nearest boundary
//      point is not unique): the normal is the horizontal left of d (the lower index climbs
//      when j is straight above or below); the pair's two normals agree in relative velocity
//      space, so the half-spaces stay reciprocal.
//   3. New velocity = solveOrcaProgram(planes, max_speed, preferred) (policy/
//      orca_linear_program.h): the velocity closest to the preferred one in the speed sphere
//      |v| <= SimParams::velocity.max_speed satisfying every half-space, or the least-violation
//      velocity when none does. Preferred = routeFollowVelocity (policy/mvp_controller.h), the
//      route-following velocity MVP adds its changes to, turned 15 deg to the left (about z)
//      while a neighbour closes head-on (horizontally converging within 15 deg of the line of
//      sight, horizontal closest approach of the straight-line motion inside R). Without that
//      turn a head-on pair only slows down (ORCA's smallest change against a head-on neighbour
//      beyond the horizon's reach is braking, and the half-space is then perpendicular to the
//      preferred velocity, so nothing favours a side): against a non-cooperative drone the
//      ownship backed off in front of it to the end of its route. This is our deterministic
//      counterpart of the random perturbation of the preferred velocity in RVO2's examples,
//      and the same convention as MVP's head-on rule (both sidestep left). The engine then
//      applies the scenario's envelope (climb-rate clip, acceleration bound:
//      utm/velocity_command.h), as for MVP.
//   4. Formation partners (3 m apart, inside each other's zone by design) are not among each
//      other's neighbours; each adds one more half-space for its partner, in metres, with the
//      zone radius_factor * collision_radius_m (a sphere, 1.65 m by default): partners keep
//      clear of each other as hard obstacles. (A first version made partners take the mean of
//      their two changes, as MVP does; their velocities still drifted apart and most of its
//      corridor collisions were partners flying into each other.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "policy/orca_linear_program.h"
#include "utm/conflict_detector.h"
#include "utm/sim_state.h"
#include "utm/spatial_grid.h"
#include "utm/world.h"

namespace utm::policy {

/// ORCA tuning.
struct OrcaOptions {
  int max_neighbors = 10;      ///< nearest neighbours per drone, >= 1 (RVO2-3D's maxNeighbors)
  double radius_factor = 1.1;  ///< zone scale, >= 1: R = factor * R_pz (as MVP's factor)
};

/// The numbers an OrcaController flies with, derived from the scenario (published by the sweep).
struct OrcaParameters {
  /// Neighbour search radius [m]: ConflictDetector::ReachFor(max_speed_mps), the radius within
  /// which the detector finds every pair that can lose separation inside the look-ahead, i.e.
  /// the conflicts MVP resolves.
  double sensing_range_m = 0.0;
  double time_horizon_s = 0.0;      ///< tau = ConflictParams::lookahead_s [s], > 0
  double zone_radius_m = 0.0;       ///< R = radius_factor * protected_radius_m [m]
  double zone_half_height_m = 0.0;  ///< radius_factor * protected_half_height_m [m]
  double partner_radius_m = 0.0;    ///< formation partner sphere = factor * collision radius [m]
  double max_speed_mps = 0.0;       ///< speed sphere radius = VelocityLimits::max_speed [m/s]
  double control_step_s = 0.0;      ///< dt of the "zone entered" case = SimParams::dt [s]
  int max_neighbors = 0;            ///< OrcaOptions::max_neighbors
};

/// Parameters for `world` with separation thresholds `conflict` (validated; throws
/// std::invalid_argument as ConflictParams::Validate does, or for max_neighbors < 1,
/// radius_factor < 1 or a look-ahead of 0).
OrcaParameters orcaParameters(const World& world, const ConflictParams& conflict,
                              const OrcaOptions& options = {});

/// ORCA over a fleet. Holds buffers between steps; one controller per run and thread.
class OrcaController {
 public:
  /// Throws std::invalid_argument as orcaParameters does.
  OrcaController(const World& world, const ConflictParams& conflict,
                 const OrcaOptions& options = {});

  /// Writes velocities[i] [m/s] for every flying drone i with apply[i] != 0 (which must be
  /// velocity-commanded). Spans have world.size() entries; `partner` may be empty (no formation
  /// pairs). Depends only on the state: same input -> same output.
  void decide(const World& world, const SimState& state, std::span<const std::uint8_t> apply,
              std::span<const int> partner, std::span<Vec3> velocities);

  const OrcaParameters& parameters() const { return params_; }
  /// Neighbours used for drone i at the last decide() (ascending distance; empty when i was
  /// not decided).
  std::span<const std::int32_t> lastNeighbours(int i) const;

 private:
  OrcaParameters params_;
  double scale_ = 1.0;  // s = R_pz / H_pz
  SpatialGrid grid_;
  std::vector<std::uint8_t> flying_;
  std::vector<std::int32_t> found_;
  std::vector<std::int32_t> neighbours_;  // max_neighbors per drone
  std::vector<std::int32_t> neighbour_count_;
  std::vector<OrcaPlane> planes_;
};

}  // namespace utm::policy

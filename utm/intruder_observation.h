// The multi-intruder observation of a fleet drone (dense-traffic policy, docs/fleet-policy.md):
// the drone's own state, route and clearances, then its K most threatening neighbours, each as
// ego-centric features, padded and masked.
//
// Frame: every vector is expressed in the drone's action frame (utm/actions.h: forward f, left
// l, up z, built from the reference direction toward the next route waypoint), so the features
// describe the encounter as the drone's actions act on it and do not depend on where the
// corridor lies or how it is oriented.
//
// Threat order: the neighbours within sensing range (3-D, true positions; the formation partner
// is observed in its own block, not as an intruder) are ranked by time to loss of separation
// (utm::EvaluatePair with the fleet's protected zone: 0 while in LoS, the horizon when no LoS is
// predicted), then by distance, then by index; the first K fill slots 0..K-1 in that order, the
// rest are padded (all features 0, mask 0).
//
// Layout of one observation (kFleetOwnDim + K * kFleetIntruderDim floats): the own block, then
// slot k at kFleetOwnDim + k * kFleetIntruderDim. The mask (K floats, 1 = real intruder) is
// written separately: the network's pooling reads it, the normaliser never sees it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "utm/conflict_detector.h"
#include "utm/feature_schema.h"
#include "utm/sim_state.h"
#include "utm/spatial_grid.h"
#include "utm/world.h"

namespace utm {

// clang-format off
/// Own block (25 features).
enum FleetOwnFeature : int {
  kFoVelF = 0, kFoVelL, kFoVelU,            // own velocity in the frame [m/s]
  kFoLegSlope,                              // sin(elevation) of the reference direction [1]
  kFoWaypointF, kFoWaypointL, kFoWaypointU,  // next waypoint minus own, length capped [m]
  kFoRouteRemaining,                        // remaining route length, capped [m]
  kFoCrossTrackL, kFoCrossTrackU,           // closest point of the current leg minus own [m]
  kFoClForward, kFoClBack, kFoClLeft, kFoClRight, kFoClUp, kFoClDown,  // clearances [m]
  kFoAltitude,                              // height above the airspace floor [m]
  kFoNeighbours,                            // drones within sensing range, capped [1]
  kFoPartnerPresent,                        // formation partner flying (0/1)
  kFoPartnerRelF, kFoPartnerRelL, kFoPartnerRelU,           // partner minus own [m]
  kFoPartnerRelVelF, kFoPartnerRelVelL, kFoPartnerRelVelU,  // [m/s]
  kFleetOwnDim                              // = 25
};

/// One intruder slot (17 features); relative quantities are intruder minus own.
enum FleetIntruderFeature : int {
  kFiRelF = 0, kFiRelL, kFiRelU,            // relative position [m]
  kFiRelVelF, kFiRelVelL, kFiRelVelU,       // relative velocity [m/s]
  kFiDistance,                              // 3-D distance [m]
  kFiProtectedMargin,                       // distance to the protected-zone boundary [m], < 0 inside
  kFiNmacMargin,                            // distance to the NMAC-zone boundary [m], < 0 inside
  kFiBearingSin, kFiBearingCos,             // horizontal bearing in the frame (0 = ahead, + left)
  kFiTcpa,                                  // time of the horizontal CPA [s], in [-horizon, horizon]
  kFiDcpaHorizontal, kFiDcpaVertical,       // miss distances at the CPA [m], capped
  kFiTimeToLoss,                            // time to loss of separation [s], in [0, horizon]
  kFiLoss,                                  // in loss of separation now (0/1)
  kFiCooperative,                           // the intruder is a cooperative drone (0/1)
  kFleetIntruderDim                         // = 17
};
// clang-format on

/// What the observation sees. Defaults: the corridor stock files' values.
struct IntruderObservationParams {
  int max_intruders = 8;          ///< K, slots per observation, in [1, 64]
  double sensing_range_m = 50.0;  ///< neighbour range (3-D) [m], > 0
  double horizon_s = 20.0;        ///< cap of tCPA and time to LoS [s], > 0
  double waypoint_cap_m = 50.0;   ///< cap of the waypoint vector's length [m], > 0
  double route_cap_m = 200.0;     ///< cap of the remaining route length [m], > 0
  int neighbour_cap = 32;         ///< cap of kFoNeighbours, >= 1
  ConflictParams zones;           ///< protected zone and NMAC zone (valid)

  /// Throws std::invalid_argument naming the first out-of-range field.
  void validate() const;
  /// Observation size: kFleetOwnDim + max_intruders * kFleetIntruderDim.
  int dim() const { return kFleetOwnDim + max_intruders * kFleetIntruderDim; }
};

/// Feature schema (dim() entries: own block, then "i<k>_<name>" per slot) with bounds for
/// `world`.
std::vector<Feature> intruderFeatureSchema(const World& world,
                                           const IntruderObservationParams& params);

/// Buffers of one caller (one per thread); after a call, `ranked` holds the drone indices
/// written into slots 0.. in order (so a slot's attention weight can be traced to a drone).
struct IntruderScratch {
  std::vector<std::int32_t> neighbours;  ///< grid query result
  std::vector<std::int32_t> ranked;      ///< slot k -> drone index, at most K entries
  std::vector<double> time_to_loss;      ///< slot k -> its time to loss [s] (the ranking key)
  std::vector<std::uint8_t> loss;        ///< slot k -> 1 when in LoS
};

/// Fills `out` (size params.dim()) and `mask` (size params.max_intruders) for flying drone
/// `self` (true positions and velocities, as the rule-based baselines see them). `partner`: its
/// formation partner or -1; `cooperative`: per slot, nonzero for cooperative drones (size
/// world.size()); `grid` indexes the flying drones (any cell size; a cell of about
/// sensing_range_m is fastest). Allocation-free once `scratch` has grown.
void buildIntruderObservation(const World& world, const SimState& state, const SpatialGrid& grid,
                              std::span<const std::uint8_t> cooperative, int self, int partner,
                              const IntruderObservationParams& params, std::span<float> out,
                              std::span<float> mask, IntruderScratch& scratch);

/// The mask of an observation from its features alone: slot k is real iff its distance feature
/// is > 0 (a padded slot is all zero; a real intruder is never at distance 0, it would have
/// collided). `obs` has kFleetOwnDim + K * kFleetIntruderDim floats, `mask` K.
void intruderMaskOf(std::span<const float> obs, std::span<float> mask);

/// The slot order of buildIntruderObservation into scratch.ranked (see the file comment).
void rankIntruders(const SimState& state, const SpatialGrid& grid, int self, int partner,
                   const IntruderObservationParams& params, IntruderScratch& scratch);

}  // namespace utm

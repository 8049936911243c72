// The ego-centric observation (ObservationLayout::kEgo): every feature is relative to the
// drone and expressed in its action frame (utm/actions.h: forward f, left l, up z, built from
// the drone's reference direction), so the policy sees the encounter exactly as its actions act
// on it. No absolute world position appears: a mission rotated or translated in the world gives
// the same vector. The time left before the episode's step limit is observed, so a timeout
// penalty is part of a Markov state (training/rewards.h).
//
// Sensor models are those of utm/observation.h (GPS own position; camera up to camera_range,
// dropping out with probability SensorParams::camera_dropout per step; V2V friend; LiDAR
// clearances), with the clearances taken along the frame's forward/left axes instead of the
// heading. An unseen intruder reads: visible 0, relative position and velocity 0, distance
// camera_range, TTC ttc_cap, risk 0, closing speed 0, miss distance camera_range.
#pragma once

#include <span>
#include <vector>

#include "utm/feature_schema.h"
#include "utm/sim_state.h"
#include "utm/world.h"

namespace utm {

// clang-format off
/// Ego Hero layout (39 features).
enum EgoHeroFeature : int {
  kEgoVelF = 0, kEgoVelL, kEgoVelU,           // own velocity in the frame [m/s]
  kEgoLegSlope,                               // sin(elevation) of the reference direction [1]
  kEgoWaypointF, kEgoWaypointL, kEgoWaypointU,  // next route waypoint minus own (GPS) [m]
  kEgoGoalF, kEgoGoalL, kEgoGoalU,            // goal minus own (GPS) [m]
  kEgoRouteRemaining,                         // remaining route length [m]
  kEgoTimeToGo,                               // time left before the step limit [s]
  kEgoAdvVisible,                             // intruder seen this step (0/1)
  kEgoAdvRelF, kEgoAdvRelL, kEgoAdvRelU,      // intruder minus own [m]
  kEgoAdvRelVelF, kEgoAdvRelVelL, kEgoAdvRelVelU,  // intruder velocity minus own [m/s]
  kEgoAdvDistance,                            // [m]
  kEgoAdvTtc,                                 // time to collision [s], capped
  kEgoAdvRisk,                                // risk score [0, 1]
  kEgoAdvClosingSpeed,                        // rate of distance decrease [m/s]
  kEgoAdvMissDistance,                        // distance at the closest approach [m]
  kEgoThreatInRange,                          // intruder within the evasion range (0/1)
  kEgoThreatOnPath,                           // intruder on the remaining route (0/1)
  kEgoFriendRelF, kEgoFriendRelL, kEgoFriendRelU,  // friend minus own (V2V) [m]
  kEgoFriendRelVelF, kEgoFriendRelVelL, kEgoFriendRelVelU,  // [m/s]
  kEgoClForward, kEgoClBack, kEgoClLeft, kEgoClRight, kEgoClUp, kEgoClDown,  // clearances [m]
  kEgoAltitude,                               // height above the airspace floor [m]
  kEgoHeroFeatureCount                        // = 39
};

/// Ego Adversary layout (20 features): the frame's forward axis points at the target.
enum EgoAdversaryFeature : int {
  kEgoAVelF = 0, kEgoAVelL, kEgoAVelU,        // own velocity [m/s]
  kEgoATimeToGo,                              // [s]
  kEgoAPassesLeft,                            // passes before the rules deactivate it [1]
  kEgoAHeroVisible,                           // target seen (0/1)
  kEgoAHeroRelF, kEgoAHeroRelU,               // target minus own (left is 0 by construction) [m]
  kEgoAHeroRelVelF, kEgoAHeroRelVelL, kEgoAHeroRelVelU,  // [m/s]
  kEgoAHeroDistance,                          // [m]
  kEgoAHeroClosingSpeed,                      // [m/s]
  kEgoAHeroTtc,                               // [s], capped
  kEgoAHeroMissDistance,                      // [m]
  kEgoAHeroInCruiseZone,                      // target within 1.5 m of the cruise altitude (0/1)
  kEgoAHeroWaypointF, kEgoAHeroWaypointL, kEgoAHeroWaypointU,  // target's next waypoint minus
                                                               // the target [m]
  kEgoAAltitude,                              // height above the airspace floor [m]
  kEgoAdversaryFeatureCount                   // = 20
};
// clang-format on

inline constexpr int kEgoHeroObsDim = kEgoHeroFeatureCount;
inline constexpr int kEgoAdversaryObsDim = kEgoAdversaryFeatureCount;

/// The ego Hero features with bounds for `world`.
std::vector<Feature> egoHeroFeatureSchema(const World& world);
/// The ego Adversary features with bounds for `world`.
std::vector<Feature> egoAdversaryFeatureSchema(const World& world);

/// Fills `out` (size kEgoHeroObsDim) for drone `self`; `intruder` / `partner` -1 for none.
void buildEgoHeroObservation(const World& world, const SimState& state, int self, int intruder,
                             int partner, std::span<float> out) noexcept;
/// Fills `out` (size kEgoAdversaryObsDim) for adversary `self` chasing `target` (-1: none).
void buildEgoAdversaryObservation(const World& world, const SimState& state, int self,
                                  int target, std::span<float> out) noexcept;

/// True when drone `self` sees `other` this step: both flying, within camera range and no
/// camera dropout (SensorParams::camera_dropout, drawn from self's noise stream per step).
bool cameraSees(const World& world, const SimState& state, int self, int other) noexcept;

}  // namespace utm

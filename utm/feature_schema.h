// The feature schema: name, group, unit and bounds of every observation feature, the single
// source of truth read by the sensors, training (checkpoints) and explainability output.
#pragma once

#include <string>
#include <vector>

#include "utm/world.h"

namespace utm {

/// One observation feature.
struct Feature {
  std::string name;   ///< unique, snake_case, e.g. "adv_ttc"
  std::string group;  ///< own | adversary | friend | goal | clearance | threat | hero
  std::string unit;   ///< "m", "m/s", "s", "1" (dimensionless) ...
  double lo = 0.0;    ///< lower bound of the value in the world it was built for
  double hi = 0.0;    ///< upper bound
};

// clang-format off
/// Hero observation layout (36 features), indices into the observation vector.
enum HeroFeature : int {
  kOwnX = 0, kOwnY, kOwnZ,              // own position (GPS, noisy) [m]
  kOwnVx, kOwnVy, kOwnVz,               // own velocity [m/s]
  kHeadingSin, kHeadingCos,             // own horizontal heading (angle from +x, CCW)
  kAdvRelX, kAdvRelY, kAdvRelZ,         // adversary position minus own [m]
  kAdvRelVx, kAdvRelVy, kAdvRelVz,      // adversary velocity minus own [m/s]
  kAdvDistance,                         // [m]; camera range when unseen
  kAdvBearingSin, kAdvBearingCos,       // bearing in the heading frame; both 0 when unseen
  kAdvTtc,                              // time to collision [s], capped
  kAdvRisk,                             // risk score [0, 1]
  kFriendRelX, kFriendRelY, kFriendRelZ,     // friend position minus own (V2V) [m]
  kFriendRelVx, kFriendRelVy, kFriendRelVz,  // friend velocity minus own [m/s]
  kWaypointRelX, kWaypointRelY, kWaypointRelZ,  // next route waypoint minus own [m]
  kClForward, kClBack, kClLeft, kClRight, kClUp, kClDown,  // clearances [m]
  kThreatInRange,                       // adversary within evasion range (0/1)
  kThreatOnPath,                        // adversary on the Hero's remaining route (0/1)
  kHeroFeatureCount                     // = 36
};

// clang-format on

/// Size of the Hero observation.
inline constexpr int kHeroObsDim = kHeroFeatureCount;

// clang-format off
/// Adversary observation layout (18 features).
enum AdversaryFeature : int {
  kAdvOwnX = 0, kAdvOwnY, kAdvOwnZ,         // own position [m]
  kAdvOwnVx, kAdvOwnVy, kAdvOwnVz,          // own velocity [m/s]
  kHeroRelX, kHeroRelY, kHeroRelZ,          // Hero position minus own [m]
  kHeroRelVx, kHeroRelVy, kHeroRelVz,       // Hero velocity minus own [m/s]
  kHeroDistance,                            // [m]; camera range when unseen
  kHeroBearingSin, kHeroBearingCos,         // bearing in own heading frame; 0, 0 when unseen
  kHeroClosingSpeed,                        // rate of distance decrease [m/s]
  kHeroTtc,                                 // time to collision [s], capped
  kHeroInCruiseZone,                        // Hero within 1.5 m of the cruise altitude (0/1)
  kAdversaryFeatureCount                    // = 18
};

// clang-format on

/// Size of the Adversary observation.
inline constexpr int kAdversaryObsDim = kAdversaryFeatureCount;

/// Half-height [m] of the band around the cruise altitude that counts as the cruise zone.
inline constexpr double kCruiseZoneHalfHeight = 1.5;

/// The 36 Hero features with bounds for `world`.
std::vector<Feature> heroFeatureSchema(const World& world);

/// The 18 Adversary features with bounds for `world`.
std::vector<Feature> adversaryFeatureSchema(const World& world);

}  // namespace utm

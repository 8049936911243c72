// The mutable SimState: everything that changes while an episode runs, as a structure of
// arrays (one array per field, indexed by drone) so that large fleets step as tight loops.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "utm/geometry.h"
#include "utm/rng.h"
#include "utm/world.h"

namespace utm {

/// Status of one drone.
enum class AgentStatus : std::uint8_t {
  kFlying,     ///< active, moves every step
  kLanded,     ///< reached its goal (Friend); stays at its goal, no longer collides
  kCrashed,    ///< collided with a drone or an obstacle; removed from the air
  kInactive,   ///< deactivated adversary (passes used up); removed from the air
  kScheduled,  ///< not departed yet (fleet runs with staggered departures); not in the air
};

/// Outcome of an episode, decided by the Hero.
enum class EpisodeStatus : std::uint8_t {
  kRunning,      ///< not finished
  kGoalReached,  ///< the Hero is within goal radius of its goal
  kCollision,    ///< the Hero came within collision radius of a drone or hit an obstacle
  kTimeout,      ///< max_steps elapsed
};

/// What the Hero collided with (kCollision only).
enum class CollisionKind : std::uint8_t { kNone, kAdversary, kFriend, kObstacle };

/// Human-readable name of an outcome ("goal", "collision", "timeout", "running").
const char* episodeStatusName(EpisodeStatus s);

/// Mutable state of one episode. Arrays have World::size() entries.
struct SimState {
  int step = 0;       ///< completed steps
  double time = 0.0;  ///< simulated time [s] = step * dt

  std::vector<Vec3> pos;        ///< true position [m]
  std::vector<Vec3> vel;        ///< velocity over the last step [m/s]
  std::vector<Vec3> heading;    ///< horizontal unit heading (z = 0)
  std::vector<Vec3> gps_error;  ///< current own-position GPS error [m]
  std::vector<AgentStatus> status;
  std::vector<int> waypoint;          ///< index into AgentSpec::route of the next waypoint
  std::vector<double> flown;          ///< path length flown [m]
  std::vector<int> geofence_hits;     ///< steps whose move was clamped at the airspace boundary
  std::vector<int> passes;            ///< adversary: completed passes
  std::vector<std::uint8_t> in_pass;  ///< adversary: currently inside the pass radius (0/1)

  EpisodeStatus outcome = EpisodeStatus::kRunning;
  CollisionKind collision = CollisionKind::kNone;
  int collision_step = -1;  ///< step at which the Hero collided, -1 if none
  /// Smallest Hero-Adversary / Hero-Friend centre distance seen so far [m] (inf if none).
  double min_sep_adversary = std::numeric_limits<double>::infinity();
  double min_sep_friend = std::numeric_limits<double>::infinity();
  bool engaged = false;  ///< the adversary came within the evasion range of the Hero

  Rng rng;  ///< the episode's random stream (GPS noise)

  /// True while the drone takes part in the simulation (flying).
  bool flying(int i) const { return status[i] == AgentStatus::kFlying; }
};

/// Starts an episode: places every drone at its start (plus the world's start jitter), points
/// headings at the goal (Hero/Friend) or the drone it chases (Adversary:
/// World::adversaryTarget, the Hero in the template), draws the first GPS errors.
/// Equal `seed`s give identical states.
SimState resetState(const World& world, std::uint64_t seed);

}  // namespace utm

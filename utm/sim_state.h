// The mutable SimState: everything that changes while an episode runs, as a structure of
// arrays (one array per field, indexed by drone) so that large fleets step as tight loops.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "utm/geometry.h"
#include "utm/rng.h"
#include "utm/spatial_grid.h"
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

/// A collision between two drones found by the swept test of one step.
struct Contact {
  int i = 0;                ///< smaller drone index
  int j = 0;                ///< larger drone index
  double distance_m = 0.0;  ///< closest approach within the step [m], < collision radius
  double fraction = 0.0;    ///< where in the step it happened, in [0, 1]
};

/// Mutable state of one episode. Arrays have World::size() entries.
struct SimState {
  int step = 0;       ///< completed steps
  double time = 0.0;  ///< simulated time [s] = step * dt

  std::vector<Vec3> pos;        ///< true position [m]
  std::vector<Vec3> prev_pos;   ///< position at the start of the last step [m] (= pos at reset)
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

  /// Drone collisions of the last step, sorted by (i, j) (the swept test of utm::step).
  std::vector<Contact> contacts;
  /// Per-drone key of the counter-based noise streams (start jitter, GPS): derived from the
  /// episode seed and the drone's id, so a drone's noise does not depend on its index or on
  /// the other drones (drones with equal ids draw equal noise).
  std::vector<std::uint64_t> noise_key;

  /// Scratch of utm::step (planned end-of-step positions, swept-pair candidates); no meaning
  /// between steps.
  std::vector<Vec3> planned;
  std::vector<std::uint8_t> moving;  ///< 1 for drones flying at the start of the step
  SpatialGrid grid;
  std::vector<IndexPair> candidates;

  /// True while the drone takes part in the simulation (flying).
  bool flying(int i) const { return status[i] == AgentStatus::kFlying; }
};

/// Starts an episode: places every drone at its start (plus the world's start jitter), points
/// headings at the goal (Hero/Friend) or the drone it chases (Adversary:
/// World::adversaryTarget, the Hero in the template), draws the first GPS errors; drones with
/// AgentSpec::depart_step > 0 are kScheduled. Equal `seed`s give identical states; every draw
/// comes from the drone's own stream (noise_key), so the order of the drones changes nothing.
SimState resetState(const World& world, std::uint64_t seed);

/// Draws the GPS errors of every flying drone for the current step (state.step) from the
/// drones' own streams; no-op when world.sensors.gps_sigma == 0. Called by resetState and at
/// the end of every utm::step.
void drawGpsErrors(const World& world, SimState& state);

/// Largest magnitude [m] of one component of a GPS error drawGpsErrors gives in `world`:
/// kCounterNormalMax x world.sensors.gps_sigma (0 without noise). Observation schemas widen the
/// bounds of features built from the noisy own position by it, so the bounds hold.
double gpsErrorBound(const World& world);

}  // namespace utm

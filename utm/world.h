// The immutable World: everything about a scenario that does not change while it runs
// (airspace, obstacles, clearance map, nominal routes, constants). Compiled once from a
// scenario file by scenarios/world_builder; shared read-only by every episode and thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "utm/clearance_map.h"
#include "utm/geometry.h"
#include "utm/velocity_command.h"

namespace utm {

/// Role of a drone in the three-agent template.
enum class Role : std::uint8_t { kHero, kFriend, kAdversary };

/// Adversary pass rules (paper III.C).
enum class AdversaryMode : std::uint8_t {
  kUnlimited,     ///< Phases 1-2: attacks until the episode ends
  kSingleAttack,  ///< Scenario 1: deactivates after one pass inside the pass radius
  kPersistent,    ///< Scenario 2: up to max_passes passes, repositioning between them
};

/// Which pairs of drones can collide with each other.
enum class CollisionScope : std::uint8_t {
  kHeroPairs,  ///< only pairs that include a Hero (the paper's three-agent rule)
  kAllPairs,   ///< every pair of flying drones (corridor fleets)
};

/// Simulation constants (defaults are the paper's).
struct SimParams {
  double dt = 0.1;                   ///< control step [s], > 0
  double move_delta = 0.75;          ///< distance one action moves a drone [m], > 0
  double collision_radius = 1.5;     ///< centre distance counted as a collision [m], > 0
  int max_steps = 200;               ///< episode step limit, >= 1
  double evasion_range = 25.0;       ///< threat flag / evasion detection range [m]
  double goal_radius = 1.0;          ///< goal reached within this distance [m]
  double separation_shaping = 10.0;  ///< separation shaping range (Phase 3 rewards) [m]
  double cruise_altitude = 10.5;     ///< Hero/Friend cruise altitude [m]
  CollisionScope collision_scope = CollisionScope::kHeroPairs;  ///< pairs that can collide
  VelocityLimits velocity;  ///< envelope of drones with ActionMode::kVelocity
  /// Wind gusts: std-dev per axis of a random displacement added to every move [m per step],
  /// >= 0, drawn from each drone's own counter stream (0: calm, the paper).
  double gust_sigma = 0.0;
};

/// How a drone is commanded each step.
enum class ActionMode : std::uint8_t {
  kDiscrete,  ///< one of the paper's six moves of exactly SimParams::move_delta (utm/actions.h)
  kVelocity,  ///< a commanded 3-D velocity within SimParams::velocity (utm/velocity_command.h)
};

/// Sensor models.
struct SensorParams {
  double camera_range = 50.0;  ///< 360 deg camera: intruders beyond are unseen [m]
  double lidar_range = 100.0;  ///< clearance values are capped here [m]
  double gps_sigma = 0.0;      ///< std-dev of own-position noise per axis [m], >= 0
  bool v2v = true;             ///< Friend state shared with the Hero by V2V
  double ttc_cap = 10.0;       ///< TTC reported when not on a collision course [s], > 0
  /// Probability per step and drone that the camera misses every intruder, in [0, 1).
  double camera_dropout = 0.0;
};

/// Adversary rules.
struct AdversaryParams {
  AdversaryMode mode = AdversaryMode::kUnlimited;
  int max_passes = 3;                   ///< kPersistent: passes before deactivation, >= 1
  double pass_radius = 4.0;             ///< a pass is a dip inside this distance [m]
  double reposition_fraction = 0.6;     ///< kPersistent: along Hero-to-goal path, (0, 1)
  Vec3 target_zone = Vec3(10, 10, 10);  ///< encounter zone the adversary aims at [m]
};

/// One drone as declared by the scenario, with its planned nominal route.
struct AgentSpec {
  std::string id;  ///< unique name (FCD vehicle id)
  Role role = Role::kHero;
  Vec3 start = Vec3::Zero();  ///< start position [m]
  Vec3 goal = Vec3::Zero();   ///< landing point (Hero/Friend) [m]
  /// Nominal route waypoints after the start: takeoff top, cruise turns, cruise end, goal [m].
  /// Empty for the adversary.
  std::vector<Vec3> route;
  double nominal_length = 0.0;  ///< length of start + route polyline [m]
  /// Adversary only: index of the drone it chases (its action frame and observation face it),
  /// -1 = World::hero (the three-agent template). Fleet interceptors set their target here.
  int target = -1;
  /// Step at which the drone takes off [steps], >= 0; before it the drone is kScheduled (not in
  /// the air). 0 = flying from the start (the three-agent template); a drone with 0 that a
  /// driver holds back (kScheduled, e.g. the co-simulation's launch queue) stays until the
  /// driver sets it flying.
  int depart_step = 0;
  /// Adversaries: step at which the drone gives up and deactivates [steps]; -1 = never.
  int expire_step = -1;
  ActionMode action_mode = ActionMode::kDiscrete;  ///< how utm::step reads its command
};

/// The compiled, immutable scenario.
struct World {
  std::string name;                 ///< scenario name
  Aabb airspace;                    ///< flyable volume [m]; leaving it is clamped and counted
  std::vector<Obstacle> obstacles;  ///< declared obstacles (also inside `clearance`)
  std::shared_ptr<const ClearanceMap> clearance;  ///< OctoMap of obstacles, never null
  bool octomap_obstacles = false;  ///< the map also holds cells of a .bt file (not in obstacles)
  SimParams sim;
  SensorParams sensors;
  AdversaryParams rules;          ///< adversary pass rules
  double start_jitter = 0.0;      ///< per-episode uniform start jitter on x, y [m]
  std::uint64_t seed = 1;         ///< scenario seed
  std::vector<AgentSpec> agents;  ///< all drones, index = drone index in SimState
  /// Index of the first Hero, -1 if none. When >= 0 the Hero decides the episode outcome (goal,
  /// collision, timeout: the three-agent template); fleets set -1 and run to their step limit.
  int hero = -1;
  int friend_ = -1;    ///< index of the first Friend, -1 if none
  int adversary = -1;  ///< index of the first Adversary, -1 if none

  /// Number of drones.
  int size() const { return static_cast<int>(agents.size()); }
  /// Drone that adversary `i` chases: agents[i].target when set (>= 0), else `hero` (the
  /// template); -1 when there is none.
  int adversaryTarget(int i) const {
    const int t = agents[i].target;
    return t >= 0 ? t : hero;
  }
};

}  // namespace utm

// Nominal route planning (paper: takeoff - cruise - landing) with OMPL around the scenario's
// obstacles. Definitions and measured figures are in docs/clearance-and-routes.md.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "utm/geometry.h"

namespace utm {

/// What to plan. All coordinates in the world frame [m].
struct RouteRequest {
  Vec3 start = Vec3::Zero();        ///< takeoff point, inside `airspace`
  Vec3 goal = Vec3::Zero();         ///< landing point, inside `airspace`
  double cruise_altitude_m = 10.5;  ///< cruise z [m], inside the airspace z range
  Aabb airspace;                    ///< flyable volume [m], lo < hi on every axis
  /// Obstacles to avoid (not owned, must outlive the call); nullptr means none.
  const std::vector<Obstacle>* obstacles = nullptr;
  /// Minimum distance [m] between the final route polyline and every obstacle surface, > 0.
  /// The planner's discrete motion-check step is a quarter of it (see planNominalRoute).
  double clearance_margin_m = 1.5;
  /// Deterministic budget of the sampling planner per planning problem: evaluations of its
  /// termination condition (RRTConnect checks it about once per extension), >= 1. Exhausting
  /// it reports kNoPath; no result depends on wall-clock time.
  long max_evaluations = 20000;
  /// Deterministic work budget of the call [obstacle checks]: one per obstacle per sampled state
  /// tested by the planner and per segment tested (takeoff, landing, straight cruise, shortcut,
  /// final verification; an obstacle rejected by its bounding box included), >= 1. Exhausting it
  /// reports kOverBudget. The default is unlimited; loaders pass what is left of a file's budget
  /// (scenarios/input_limits.h).
  std::int64_t max_obstacle_checks = std::numeric_limits<std::int64_t>::max();
  std::uint64_t seed = 1;  ///< planner seed: same request and seed -> identical waypoints
};

/// Outcome of planNominalRoute.
struct RouteResult {
  enum class Status {
    kOk,            ///< waypoints hold the route
    kStartBlocked,  ///< the vertical takeoff column start -> (start.x, start.y, cruise) is
                    ///< closer than the margin to an obstacle
    kGoalBlocked,   ///< the vertical landing column (goal.x, goal.y, cruise) -> goal is blocked
    kNoPath,        ///< no collision-free cruise found within the budget
    kOverBudget,    ///< RouteRequest::max_obstacle_checks ran out before a route was found
  };
  Status status = Status::kNoPath;
  /// Obstacle checks the call made (RouteRequest::max_obstacle_checks; the last sampling step
  /// may overshoot the budget by one motion's checks).
  std::int64_t obstacle_checks = 0;
  /// Route points after the start: takeoff top (start.x, start.y, cruise), intermediate cruise
  /// waypoints, cruise end (goal.x, goal.y, cruise), goal [m]. Empty unless kOk.
  std::vector<Vec3> waypoints;
  std::string message;  ///< human-readable reason (empty for kOk on the straight route)
};

/// Plans the takeoff-cruise-landing route.
///
/// The straight cruise segment (start.x, start.y, cruise) -> (goal.x, goal.y, cruise) is used
/// when it keeps the margin (exact segment/obstacle distance); the result is then exactly
/// [(sx, sy, cruise), (gx, gy, cruise), goal]. Otherwise OMPL RRTConnect plans the cruise, first
/// in the horizontal plane at the cruise altitude and, only if that layer is walled off, in 3D
/// (the cruise may then climb over or dip under obstacles), inside the airspace shrunk by the
/// margin, against obstacles inflated by margin + motion-check step. The path is shortcut
/// greedily and every final segment is verified analytically to keep >= margin.
///
/// Deterministic: the planner's sampler is seeded from `seed` on every call (independent of
/// OMPL's process-global RNG) and planning stops on an iteration budget, not on time. Calls are
/// serialised by a process-wide mutex (OMPL has global state); OMPL console output is silenced.
///
/// @throws std::invalid_argument (with the offending value) for a non-positive or non-finite
///         margin, a budget < 1, an invalid airspace, non-finite points, a start, goal or cruise
///         altitude outside the airspace.
RouteResult planNominalRoute(const RouteRequest& request);

/// Exact Euclidean distance [m] between segment [a, b] and the obstacle surface (0 when they
/// intersect). Used to verify routes; exposed for tests and other checks.
double segmentObstacleDistance(const Vec3& a, const Vec3& b, const Obstacle& obstacle);

/// True when segment [a, b] [m] keeps at least `clearance` [m] (>= 0) from every obstacle, by
/// segmentObstacleDistance. Obstacles whose bounding box is at least `clearance` from the
/// segment's bounding box are rejected first, without the exact distance, so a check against
/// many distant obstacles costs a few nanoseconds per obstacle.
bool segmentClear(const Vec3& a, const Vec3& b, const std::vector<Obstacle>& obstacles,
                  double clearance);

}  // namespace utm

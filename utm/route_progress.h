// Geometry of a drone's progress along its nominal route: the remaining route polyline from
// the drone's position, points along it and distances to it.
#pragma once

#include "utm/geometry.h"
#include "utm/world.h"

namespace utm {

/// Length [m] of the remaining route: from `pos` through route[next..] to the goal.
double remainingRouteLength(const AgentSpec& spec, int next, const Vec3& pos);

/// Point at `fraction` (in [0, 1]) of the remaining route length from `pos`.
Vec3 pointAlongRemainingRoute(const AgentSpec& spec, int next, const Vec3& pos, double fraction);

/// Distance [m] from `q` to the remaining route polyline starting at `pos`.
double distanceToRemainingRoute(const AgentSpec& spec, int next, const Vec3& pos, const Vec3& q);

/// Distance [m] from `q` to the segment [a, b].
double distanceToSegment(const Vec3& a, const Vec3& b, const Vec3& q);

/// Advances `next` past waypoints the drone at `pos` has reached: within `tolerance` [m], or
/// beyond the plane through the waypoint perpendicular to the leg that ends at it (the first
/// leg starts at spec.start). Never moves past the last waypoint (the goal). Returns the new
/// index.
int advanceWaypoint(const AgentSpec& spec, int next, const Vec3& pos, double tolerance);

}  // namespace utm

// Closest approach of two drones that move at the same time: the swept collision test of a
// step. Both drones move along straight segments at constant speed over the same interval, so
// their separation at fraction tau in [0, 1] of the step is |(b0 - a0) + tau ((b1 - b0) -
// (a1 - a0))|, a convex function of tau minimised in closed form.
#pragma once

#include "utm/geometry.h"

namespace utm {

/// Smallest separation of two simultaneously moving points within one step.
struct Approach {
  double distance_m = 0.0;  ///< smallest centre distance over the step [m], >= 0
  double fraction = 0.0;    ///< where in the step it occurs, in [0, 1] (0 = start)
};

/// Closest approach of a point moving from a0 to a1 and a point moving from b0 to b1 over the
/// same step [m]. A stationary drone has a0 == a1. Ties (constant separation) report the
/// start (fraction 0). Pure function; non-finite input gives a non-finite distance.
Approach closestApproach(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1);

}  // namespace utm

// The 3-D linear program of ORCA (van den Berg, Guy, Lin, Manocha, "Reciprocal n-body collision
// avoidance", 2011; the algorithm of the RVO2-3D library, written anew here): find the velocity
// closest to a preferred velocity inside a speed sphere that lies in every ORCA half-space.
//
// The half-spaces are added one at a time (incremental, Seidel-style): while the current optimum
// satisfies the next plane it is kept; otherwise the new optimum lies on that plane, found by a
// 2-D program on the plane (the earlier planes cut it along lines) whose sub-problems are 1-D
// programs on those lines (an interval of the line inside the sphere, clipped by the planes).
// When the planes have no common velocity inside the sphere, the fallback returns the velocity
// that minimises the largest violation (signed distance to the wrong side) over all planes: one
// dimension up, this is a program whose constraints are the bisector planes between the most
// violated plane and each earlier one, solved by the same 3-D routine with the objective "as far
// as possible along the violated plane's normal".
#pragma once

#include <span>

#include "utm/geometry.h"

namespace utm::policy {

/// A half-space of velocities {v : normal . (v - point) >= 0}.
struct OrcaPlane {
  Vec3 point = Vec3::Zero();    ///< a velocity on the boundary plane [m/s]
  Vec3 normal = Vec3::UnitX();  ///< unit normal pointing into the permitted side
};

/// Outcome of solveOrcaProgram.
struct OrcaSolution {
  Vec3 velocity = Vec3::Zero();  ///< chosen velocity [m/s], |velocity| <= max_speed (+ rounding)
  bool feasible = true;          ///< all planes satisfied (else least-violation fallback)
  /// Largest violation max_k normal_k . (point_k - velocity) over the planes [m/s], <= 0 up to
  /// rounding when feasible.
  double max_violation = 0.0;
};

/// Velocity inside the ball |v| <= max_speed [m/s] (> 0) satisfying every plane and closest to
/// `preferred` [m/s] (any vector; outside the ball its radial projection is the unconstrained
/// optimum). When no velocity of the ball satisfies all planes: the velocity of the ball with
/// the smallest largest violation (feasible = false). Planes with non-unit normals are not
/// supported. Deterministic: the result depends only on the inputs and the plane order.
OrcaSolution solveOrcaProgram(std::span<const OrcaPlane> planes, double max_speed,
                              const Vec3& preferred);

}  // namespace utm::policy

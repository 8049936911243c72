// Conversion of scenario obstacles (Protobuf messages) into the simulator's geometric shapes.
#pragma once

#include <vector>

#include "scenarios/scenario.pb.h"
#include "utm/geometry.h"

namespace utm::scenario {

/// Converts one scenario obstacle to a utm::Obstacle [m].
///
/// A box maps to Shape::kBox with box.lo = min and box.hi = max; a cylinder maps to
/// Shape::kCylinder with base, radius and height copied. Missing coordinates read as 0 (the
/// Protobuf default), so call this on validated scenarios (see loadScenario) unless zeros are
/// what you want. Throws std::invalid_argument when the obstacle has no shape.
utm::Obstacle toObstacle(const Obstacle& obstacle);

/// Converts every obstacle of the scenario, in file order (see toObstacle).
std::vector<utm::Obstacle> toObstacles(const Scenario& scenario);

/// Converts a scenario point to a world-frame vector [m]; unset coordinates are 0.
utm::Vec3 toVec3(const Vec3& v);

}  // namespace utm::scenario

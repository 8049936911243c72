// Validation of a pose a TraCI client asks for (moveToXY, utm.z), shared by the backends.
#pragma once

#include <string>
#include <string_view>

#include "utm/geometry.h"
#include "utm/world.h"

namespace utm::traci {

/// True when `p` [m] is a place vehicle `id` may be put: finite, inside world.airspace and
/// outside every obstacle (declared boxes/cylinders and, with World::octomap_obstacles, occupied
/// map cells). Otherwise returns false and, when `error` is not null, explains it in one line
/// naming the vehicle.
bool CheckPose(const World& world, std::string_view id, const Vec3& p, std::string* error);

/// Horizontal unit heading of a SUMO angle [deg] (0 = north, 90 = east, clockwise).
Vec3 HeadingOfSumoAngle(double angle_deg);

}  // namespace utm::traci

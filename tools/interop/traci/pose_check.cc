#include "tools/interop/traci/pose_check.h"

#include <cmath>
#include <numbers>

#include "utm/clearance_map.h"

namespace utm::traci {

bool CheckPose(const World& world, std::string_view id, const Vec3& p, std::string* error) {
  if (!p.allFinite() || !world.airspace.contains(p)) {
    if (error) {
      *error = "Vehicle '" + std::string(id) + "': position (" + std::to_string(p.x()) + ", " +
               std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") is outside the airspace.";
    }
    return false;
  }
  bool inside = world.octomap_obstacles && world.clearance && world.clearance->occupied(p);
  for (const Obstacle& o : world.obstacles) inside = inside || o.contains(p);
  if (inside) {
    if (error) *error = "Vehicle '" + std::string(id) + "': position is inside an obstacle.";
    return false;
  }
  return true;
}

Vec3 HeadingOfSumoAngle(double angle_deg) {
  const double rad = angle_deg * std::numbers::pi / 180.0;
  return {std::sin(rad), std::cos(rad), 0.0};
}

}  // namespace utm::traci

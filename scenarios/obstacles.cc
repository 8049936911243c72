#include "scenarios/obstacles.h"

#include <stdexcept>

namespace utm::scenario {

utm::Vec3 toVec3(const Vec3& v) { return utm::Vec3(v.x(), v.y(), v.z()); }

utm::Obstacle toObstacle(const Obstacle& obstacle) {
  utm::Obstacle out;
  out.id = obstacle.id();
  switch (obstacle.shape_case()) {
    case Obstacle::kBox:
      out.shape = utm::Obstacle::Shape::kBox;
      out.box.lo = toVec3(obstacle.box().min());
      out.box.hi = toVec3(obstacle.box().max());
      break;
    case Obstacle::kCylinder:
      out.shape = utm::Obstacle::Shape::kCylinder;
      out.base = toVec3(obstacle.cylinder().base());
      out.radius = obstacle.cylinder().radius();
      out.height = obstacle.cylinder().height();
      break;
    case Obstacle::SHAPE_NOT_SET:
      throw std::invalid_argument("obstacle \"" + obstacle.id() + "\" has no shape");
  }
  return out;
}

std::vector<utm::Obstacle> toObstacles(const Scenario& scenario) {
  std::vector<utm::Obstacle> out;
  out.reserve(scenario.obstacle_size());
  for (const Obstacle& o : scenario.obstacle()) out.push_back(toObstacle(o));
  return out;
}

}  // namespace utm::scenario

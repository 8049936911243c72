#include "scenarios/build_helpers.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "scenarios/scenario_error.h"

namespace utm::scenario {

double polylineLength(const utm::Vec3& start, const std::vector<utm::Vec3>& route) {
  double length = 0.0;
  utm::Vec3 prev = start;
  for (const utm::Vec3& w : route) {
    length += (w - prev).norm();
    prev = w;
  }
  return length;
}

void applySimulation(const Simulation& sim, const Sensors& sensors, utm::World& world) {
  world.sim.dt = sim.dt_s();
  world.sim.move_delta = sim.move_delta_m();
  world.sim.collision_radius = sim.collision_radius_m();
  world.sim.max_steps = sim.max_steps();
  world.sim.evasion_range = sim.evasion_range_m();
  world.sim.goal_radius = sim.goal_radius_m();
  world.sim.separation_shaping = sim.separation_shaping_m();
  world.sim.cruise_altitude = sim.cruise_altitude_m();
  world.sim.velocity.max_speed = sim.max_speed_mps();
  world.sim.velocity.max_climb_rate = sim.max_climb_rate_mps();
  world.sim.velocity.max_accel = sim.max_accel_mps2();
  world.sim.gust_sigma = sim.gust_sigma_m();
  world.sensors.camera_range = sensors.camera_range_m();
  world.sensors.lidar_range = sensors.lidar_range_m();
  world.sensors.gps_sigma = sensors.gps_noise_sigma_m();
  world.sensors.v2v = sensors.v2v();
  world.sensors.ttc_cap = sensors.ttc_cap_s();
  world.sensors.camera_dropout = sensors.camera_dropout();
}

utm::AdversaryMode toAdversaryMode(AdversaryRules::Mode mode) {
  switch (mode) {
    case AdversaryRules::SINGLE_ATTACK:
      return utm::AdversaryMode::kSingleAttack;
    case AdversaryRules::PERSISTENT:
      return utm::AdversaryMode::kPersistent;
    default:
      return utm::AdversaryMode::kUnlimited;
  }
}

double layerAltitude(const CorridorScenario& c, int layer) {
  const int layers = c.altitude_layers();
  return layers == 1 ? 0.5 * (c.altitude_min_m() + c.altitude_max_m())
                     : c.altitude_min_m() +
                           (c.altitude_max_m() - c.altitude_min_m()) * layer / (layers - 1);
}

utm::PolylineTube toTube(const CorridorScenario& c) {
  std::vector<utm::Vec2> centreline;
  for (const Point2& p : c.tube().centreline()) centreline.emplace_back(p.x(), p.y());
  return utm::PolylineTube(std::move(centreline), c.tube().width_m(), 0.0,
                           c.altitude_max_m() + c.tube().headroom_m());
}

PlanningBudget::PlanningBudget(std::string display_name, std::string whose, std::size_t obstacles)
    : display_name_(std::move(display_name)), whose_(std::move(whose)), obstacles_(obstacles) {}

utm::RouteResult PlanningBudget::plan(utm::RouteRequest request) {
  request.max_obstacle_checks = std::max<std::int64_t>(left_, 1);
  utm::RouteResult r = utm::planNominalRoute(request);
  left_ -= r.obstacle_checks;
  if (r.status == utm::RouteResult::Status::kOverBudget || left_ < 0) exhausted();
  return r;
}

void PlanningBudget::charge(std::int64_t checks) {
  left_ -= checks;
  if (left_ < 0) exhausted();
}

void PlanningBudget::exhausted() const {
  throw ScenarioError(
      display_name_, 0, 0, "planning",
      fmt::format("planning: {} need more than {:.0e} obstacle checks "
                  "(scenarios/input_limits.h; {} obstacles): use fewer obstacles "
                  "or routes, or a larger clearance margin",
                  whose_, static_cast<double>(kMaxRouteObstacleChecks), obstacles_));
}

}  // namespace utm::scenario

#include "scenarios/world_builder.h"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "scenarios/build_helpers.h"
#include "scenarios/obstacles.h"
#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "utm/rng.h"
#include "utm/route_planner.h"

namespace utm::scenario {

utm::Role toRole(scenario::Role role) {
  switch (role) {
    case FRIEND:
      return utm::Role::kFriend;
    case ADVERSARY:
      return utm::Role::kAdversary;
    default:
      return utm::Role::kHero;
  }
}

namespace {

// The field of a scenario that a clearance-map failure is about.
std::string clearanceField(const ClearanceMapError& e, const char* airspace) {
  switch (e.cause()) {
    case ClearanceMapError::Cause::kResolution:
      return "planning.octree_resolution_m";
    case ClearanceMapError::Cause::kAirspace:
      return airspace;
    case ClearanceMapError::Cause::kObstacle:
      return fmt::format("obstacle[{}]", e.obstacle());
    case ClearanceMapError::Cause::kOctomapFile:
      break;
  }
  return "octomap_file";
}

// A start or goal inside an occupied leaf of the OctoMap file (declared obstacles are checked
// exactly by the loader; the map's voxels of them are conservative, so only the .bt leaves
// count here: `bt_only` is the map of the file alone, built on first use).
void checkOutsideOctomap(const Scenario& s, const World& w, const std::string& display_name) {
  if (s.octomap_file().empty() || !w.clearance->hasObstacles()) return;
  std::unique_ptr<const ClearanceMap> bt_only;
  for (int i = 0; i < s.agent_size(); ++i) {
    const Agent& a = s.agent(i);
    for (const char* which : {"start", "goal"}) {
      const bool start = which[0] == 's';
      if (!(start ? a.has_start() : a.has_goal())) continue;
      const utm::Vec3 p = toVec3(start ? a.start() : a.goal());
      if (!w.clearance->occupied(p)) continue;
      if (!bt_only) {
        bt_only = std::make_unique<const ClearanceMap>(w.airspace, std::vector<utm::Obstacle>{},
                                                       s.planning().octree_resolution_m(),
                                                       s.octomap_file());
      }
      if (!bt_only->occupied(p)) continue;
      const std::string path = fmt::format("agent[{}].{}", i, which);
      throw ScenarioError(display_name, 0, 0, path,
                          fmt::format("{} = {}: inside an occupied voxel of octomap_file {}", path,
                                      formatPoint(p), quoteText(s.octomap_file())));
    }
  }
}

World buildUnlocated(const Scenario& s, const std::string& display_name) {
  World w;
  w.name = s.name();
  w.airspace = Aabb{toVec3(s.airspace().min()), toVec3(s.airspace().max())};
  w.obstacles = toObstacles(s);

  applySimulation(s.simulation(), s.sensors(), w);
  w.sim.collision_scope = s.simulation().collision_scope() == Simulation::ALL_PAIRS
                              ? utm::CollisionScope::kAllPairs
                              : utm::CollisionScope::kHeroPairs;

  const AdversaryRules& rules = s.adversary();
  w.rules.mode = toAdversaryMode(rules.mode());
  w.rules.max_passes = rules.max_passes();
  w.rules.pass_radius = rules.pass_radius_m();
  w.rules.reposition_fraction = rules.reposition_fraction();
  if (rules.has_target_zone()) w.rules.target_zone = toVec3(rules.target_zone());

  w.start_jitter = s.randomization().start_jitter_m();
  w.seed = s.seed();

  try {
    w.clearance = std::make_shared<const ClearanceMap>(
        w.airspace, w.obstacles, s.planning().octree_resolution_m(), s.octomap_file());
    checkOutsideOctomap(s, w, display_name);
  } catch (const ClearanceMapError& e) {
    const std::string field = clearanceField(e, "airspace");
    throw ScenarioError(display_name, 0, 0, field, field + ": " + e.what());
  }
  w.octomap_obstacles = !s.octomap_file().empty();

  PlanningBudget budget(display_name, "the agents' routes", w.obstacles.size());
  for (int i = 0; i < s.agent_size(); ++i) {
    const Agent& a = s.agent(i);
    AgentSpec spec;
    spec.id = a.id();
    spec.role = toRole(a.role());
    spec.start = toVec3(a.start());
    spec.goal = toVec3(a.goal());
    // Generated encounters draw their straight routes per episode (encounter_generator.h).
    if (spec.role != utm::Role::kAdversary && !s.has_encounters()) {
      RouteRequest req;
      req.start = spec.start;
      req.goal = spec.goal;
      req.cruise_altitude_m = w.sim.cruise_altitude;
      req.airspace = w.airspace;
      req.obstacles = &w.obstacles;
      req.clearance_margin_m = s.planning().clearance_margin_m();
      req.max_evaluations = s.planning().max_evaluations();
      req.seed = deriveSeed(w.seed, static_cast<std::uint64_t>(i));
      RouteResult route;
      try {
        route = budget.plan(req);
      } catch (const std::invalid_argument& e) {
        throw ScenarioError(
            display_name, 0, 0, fmt::format("agent[{}]", i),
            fmt::format("agent[{}] '{}': cannot plan a route: {}", i, spec.id, e.what()));
      }
      if (route.status != RouteResult::Status::kOk) {
        throw ScenarioError(
            display_name, 0, 0, fmt::format("agent[{}]", i),
            fmt::format("agent[{}] '{}': no nominal route: {}", i, spec.id, route.message));
      }
      spec.route = std::move(route.waypoints);
      spec.nominal_length = polylineLength(spec.start, spec.route);
    }
    const int index = static_cast<int>(w.agents.size());
    if (spec.role == utm::Role::kHero && w.hero < 0) w.hero = index;
    if (spec.role == utm::Role::kFriend && w.friend_ < 0) w.friend_ = index;
    if (spec.role == utm::Role::kAdversary && w.adversary < 0) w.adversary = index;
    w.agents.push_back(std::move(spec));
  }
  return w;
}

}  // namespace

World buildWorld(const Scenario& s, const std::string& display_name) {
  try {
    return buildUnlocated(s, display_name);
  } catch (const ScenarioError& e) {
    throw locateBuildError(e, Scenario::descriptor());
  }
}

}  // namespace utm::scenario

#include "scenarios/world_builder.h"

#include <fmt/format.h>

#include <stdexcept>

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
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(display_name, 0, 0, "octomap_file", e.what());
  }
  w.octomap_obstacles = !s.octomap_file().empty();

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
        route = planNominalRoute(req);
      } catch (const std::invalid_argument& e) {
        throw ScenarioError(display_name, 0, 0, fmt::format("agent[{}]", i),
                            fmt::format("agent '{}': cannot plan a route: {}", spec.id, e.what()));
      }
      if (route.status != RouteResult::Status::kOk) {
        throw ScenarioError(
            display_name, 0, 0, fmt::format("agent[{}]", i),
            fmt::format("agent '{}': no nominal route: {}", spec.id, route.message));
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

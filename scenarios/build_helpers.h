// Internal helpers shared by the scenario builders (world_builder.cc, corridor_builder.cc) and
// the corridor loader, so that each conversion is written once. Not part of the public facade.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/corridor.pb.h"
#include "scenarios/input_limits.h"
#include "scenarios/scenario.pb.h"
#include "utm/polyline_tube.h"
#include "utm/route_planner.h"
#include "utm/world.h"

namespace utm::scenario {

/// Length [m] of the polyline start -> route[0] -> ... -> route.back() (0 for an empty route).
double polylineLength(const utm::Vec3& start, const std::vector<utm::Vec3>& route);

/// Copies the simulation constants (every Simulation field) and the sensor models into `world`.
void applySimulation(const Simulation& sim, const Sensors& sensors, utm::World& world);

/// The simulator's adversary rule of a schema mode (UNLIMITED when unspecified).
utm::AdversaryMode toAdversaryMode(AdversaryRules::Mode mode);

/// Altitude [m] of cruise level `layer` in [0, altitude_layers): evenly spread from
/// altitude_min_m to altitude_max_m; the band's middle when there is one layer.
double layerAltitude(const CorridorScenario& corridor, int layer);

/// The polyline tube of a corridor with a `tube` (floor z = 0, ceiling altitude_max_m +
/// tube.headroom_m). Throws std::invalid_argument (utm::PolylineTube) on an invalid tube; call
/// it on validated files or after checking the tube's fields (the loader does).
utm::PolylineTube toTube(const CorridorScenario& corridor);

/// One file's route-planning work: every plan and route check of a build draws on
/// kMaxRouteObstacleChecks (scenarios/input_limits.h) together. Running out throws
/// ScenarioError at the file's `planning` block, naming `whose` work it was (e.g. "the agents'
/// routes") and the file's `obstacles` count.
class PlanningBudget {
 public:
  PlanningBudget(std::string display_name, std::string whose, std::size_t obstacles);

  /// utm::planNominalRoute(request) with what is left of the budget; results other than
  /// kOverBudget are returned as they are.
  utm::RouteResult plan(utm::RouteRequest request);
  /// Draws `checks` (>= 0) obstacle checks made by the caller (e.g. a route check).
  void charge(std::int64_t checks);

 private:
  [[noreturn]] void exhausted() const;

  std::string display_name_;
  std::string whose_;
  std::size_t obstacles_;
  std::int64_t left_ = kMaxRouteObstacleChecks;
};

}  // namespace utm::scenario

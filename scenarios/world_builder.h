// Compiles a validated scenario into the immutable World: converts units and shapes, builds the
// OctoMap clearance map and plans every Hero/Friend nominal route with OMPL.
#pragma once

#include <string>

#include "scenarios/scenario.pb.h"
#include "utm/world.h"

namespace utm::scenario {

/// Builds the World of a scenario returned by loadScenario/parseScenario (so already
/// validated). `display_name` (the scenario file) prefixes error messages.
/// Throws ScenarioError when a route cannot be planned (blocked takeoff/landing column, no
/// path) or the OctoMap file cannot be read.
World buildWorld(const Scenario& scenario, const std::string& display_name);

/// Maps a scenario role to the simulator's role (HERO when unspecified).
utm::Role toRole(scenario::Role role);

}  // namespace utm::scenario

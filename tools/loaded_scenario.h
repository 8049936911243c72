// A three-agent scenario file made ready to simulate, shared by `utm run` and `utm serve`.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/scenario.pb.h"
#include "utm/world.h"

namespace utm::tools {

/// The parsed file, the World built from it and one controller per agent (index = agent).
struct LoadedScenario {
  scenario::Scenario file;
  World world;
  std::vector<std::unique_ptr<policy::Controller>> controllers;
  /// Set when the file generates its encounters: episode k then flies
  /// encounters->generate(episode seed) instead of `world`.
  std::shared_ptr<const scenario::EncounterGenerator> encounters;
};

/// Loads, validates and builds `path` as `utm run` does before simulating: the World (routes,
/// clearance map, OctoMap file), every policy checkpoint (loaded and checked against the role of
/// its agent), the controllers and the encounter generator. Throws scenario::ScenarioError for
/// bad input, located at the field that caused it (a checkpoint at
/// agent[i].controller.policy.checkpoint); std::exception for other failures.
LoadedScenario loadScenarioForSimulation(const std::string& path);

/// loadScenarioForSimulation, reporting instead of throwing. On failure prints the error to stderr
/// (`file:line:col: error: ...` for scenario errors, with the commands to use for a file of another
/// kind, see tools/kind_hint.h; `path: error: ...` otherwise, e.g. an unreadable checkpoint) and
/// returns nullopt; the caller then exits with kExitBadInput.
std::optional<LoadedScenario> loadForSimulation(const std::string& path);

}  // namespace utm::tools

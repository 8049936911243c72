#include "tools/loaded_scenario.h"

#include <exception>
#include <iostream>

#include "policy/controller_factory.h"
#include "scenarios/loader.h"
#include "scenarios/scenario_error.h"
#include "scenarios/world_builder.h"
#include "tools/kind_hint.h"

namespace utm::tools {

std::optional<LoadedScenario> loadForSimulation(const std::string& path) {
  try {
    LoadedScenario l;
    l.file = scenario::loadScenario(path);
    l.world = scenario::buildWorld(l.file, path);
    l.controllers = policy::makeControllers(l.file, l.world);
    if (l.file.has_encounters()) {
      l.encounters = std::make_shared<const scenario::EncounterGenerator>(l.file, l.world, path);
    }
    return l;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << loadErrorMessage(e) << "\n";
  } catch (const std::exception& e) {
    std::cerr << path << ": error: " << e.what() << "\n";
  }
  return std::nullopt;
}

}  // namespace utm::tools

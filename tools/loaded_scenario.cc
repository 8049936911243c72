#include "tools/loaded_scenario.h"

#include <fmt/format.h>

#include <exception>
#include <iostream>
#include <map>

#include "policy/checkpoint.h"
#include "policy/controller_factory.h"
#include "scenarios/loader.h"
#include "scenarios/scenario_error.h"
#include "scenarios/text_diagnostics.h"
#include "scenarios/world_builder.h"
#include "tools/kind_hint.h"

namespace utm::tools {
namespace {

// Loads every policy checkpoint the agents name, as makeControllers will, and throws a
// ScenarioError at the agent's checkpoint field for the first that cannot fly its agent
// (unreadable, invalid, a set network, or trained for the other role).
void checkCheckpoints(const scenario::Scenario& s, const World& world, const std::string& file) {
  std::map<std::string, policy::Checkpoint> cache;
  for (int i = 0; i < s.agent_size(); ++i) {
    const scenario::Controller& c = s.agent(i).controller();
    if (!c.has_policy()) continue;
    const std::string& path = c.policy().checkpoint();
    const std::string field = fmt::format("agent[{}].controller.policy.checkpoint", i);
    try {
      auto it = cache.find(path);
      if (it == cache.end()) it = cache.emplace(path, policy::loadCheckpoint(path)).first;
      policy::requireMlpPolicy(it->second, path);
      const bool adversary = world.agents[i].role == Role::kAdversary;
      if (it->second.role !=
          (adversary ? policy::PolicyRole::kAdversary : policy::PolicyRole::kHero)) {
        throw std::invalid_argument(fmt::format("{} policy cannot fly this {} agent",
                                                adversary ? "a hero" : "an adversary",
                                                adversary ? "ADVERSARY" : "HERO or FRIEND"));
      }
    } catch (const std::exception& e) {
      throw scenario::locateBuildError(
          scenario::ScenarioError(file, 0, 0, field,
                                  field + " = " + scenario::quoteText(path) + ": " + e.what()),
          scenario::Scenario::descriptor());
    }
  }
}

}  // namespace

LoadedScenario loadScenarioForSimulation(const std::string& path) {
  LoadedScenario l;
  l.file = scenario::loadScenario(path);
  l.world = scenario::buildWorld(l.file, path);
  checkCheckpoints(l.file, l.world, path);
  l.controllers = policy::makeControllers(l.file, l.world);
  if (l.file.has_encounters()) {
    l.encounters = std::make_shared<const scenario::EncounterGenerator>(l.file, l.world, path);
  }
  return l;
}

std::optional<LoadedScenario> loadForSimulation(const std::string& path) {
  try {
    return loadScenarioForSimulation(path);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << loadErrorMessage(e) << "\n";
  } catch (const std::exception& e) {
    std::cerr << path << ": error: " << e.what() << "\n";
  }
  return std::nullopt;
}

}  // namespace utm::tools

#include "tools/loaded_corridor.h"

#include <exception>
#include <iostream>

#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "scenarios/file_kind.h"
#include "scenarios/scenario_error.h"
#include "tools/experiments/role_checkpoint.h"
#include "tools/kind_hint.h"
#include "utm/rng.h"

namespace utm::tools {

bool isCorridorFile(const std::string& path) {
  try {
    return scenario::decideFileKindOfFile(path).kind == scenario::FileKind::kCorridor;
  } catch (const scenario::ScenarioError&) {
    return false;
  }
}

std::optional<LoadedCorridor> loadCorridorForFlight(const std::string& path,
                                                    const CorridorFlightOptions& options) {
  try {
    const scenario::CorridorScenario corridor = scenario::loadCorridor(path);
    const std::uint64_t seed = options.seed.value_or(corridor.seed());
    LoadedCorridor l;
    l.fleet = scenario::buildCorridorFleet(corridor, seed, {}, path);
    l.run_seed = deriveSeed(seed, 0);
    if (options.mode == policy::AvoidanceMode::kHero) {
      const policy::Checkpoint ck =
          experiments::loadRoleCheckpoint(options.hero_policy, policy::PolicyRole::kHero, "Hero",
                                          "pass --policy FILE or --controller mvp|none");
      l.hero = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
    }
    if (options.interceptors == policy::InterceptorMode::kPolicy) {
      const policy::Checkpoint ck = experiments::loadRoleCheckpoint(
          options.adversary_policy, policy::PolicyRole::kAdversary, "Adversary",
          "pass --adversary-policy FILE or --interceptor pursuit");
      l.adversary = std::make_unique<policy::Actor>(ck.policy, ck.normalizer);
    }
    return l;
  } catch (const scenario::ScenarioError& e) {
    std::cerr << loadErrorMessage(e) << "\n";
  } catch (const std::exception& e) {
    std::cerr << path << ": error: " << e.what() << "\n";
  }
  return std::nullopt;
}

std::unique_ptr<traci::FleetBackend> makeFleetBackend(const LoadedCorridor& loaded,
                                                      const CorridorFlightOptions& options) {
  traci::FleetBackendOptions fo;
  fo.mode = options.mode;
  fo.hero = loaded.hero.get();
  fo.interceptors = options.interceptors;
  fo.adversary = loaded.adversary.get();
  fo.seed = loaded.run_seed;
  return std::make_unique<traci::FleetBackend>(loaded.fleet, fo);
}

}  // namespace utm::tools

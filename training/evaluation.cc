#include "training/evaluation.h"

#include <memory>
#include <stdexcept>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/clairvoyant_planner.h"
#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "policy/reference_evader.h"
#include "policy/scripted_controllers.h"
#include "scenarios/encounter_generator.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/rng.h"

namespace utm::training {

policy::EpisodeStats evaluate(const EvalSpec& spec) {
  if (spec.episodes < 1) throw std::invalid_argument("evaluation needs at least one episode");
  const scenario::Scenario s = scenario::loadScenario(spec.scenario_file);
  const World world = scenario::buildWorld(s, spec.scenario_file);
  std::vector<std::unique_ptr<policy::Controller>> controllers = policy::makeControllers(s, world);
  const policy::Checkpoint hero = policy::loadCheckpoint(spec.hero_checkpoint);
  std::unique_ptr<policy::Checkpoint> adversary;
  if (!spec.adversary_checkpoint.empty()) {
    adversary =
        std::make_unique<policy::Checkpoint>(policy::loadCheckpoint(spec.adversary_checkpoint));
  }
  for (int i = 0; i < world.size(); ++i) {
    if (spec.hero_stand_in == HeroStandIn::kReferenceEvader && i == world.hero) {
      controllers[i] = std::make_unique<policy::ReferenceEvader>();
    } else if (world.agents[i].role != Role::kAdversary) {
      controllers[i] = std::make_unique<policy::PolicyController>(hero, spec.greedy);
    } else if (adversary) {
      controllers[i] = std::make_unique<policy::PolicyController>(*adversary, spec.greedy);
    } else if (spec.pursuit_lead_s) {
      controllers[i] = std::make_unique<policy::PursuitInterceptor>(*spec.pursuit_lead_s);
    }
  }
  std::unique_ptr<scenario::EncounterGenerator> encounters;
  if (s.has_encounters()) {
    encounters = std::make_unique<scenario::EncounterGenerator>(s, world, spec.scenario_file);
  }
  auto raw = policy::rawPointers(controllers);
  if (spec.hero_stand_in == HeroStandIn::kClairvoyant && world.hero >= 0) {
    // The planner's base policy is the Hero's checkpoint controller, kept alive beside it.
    controllers.push_back(std::make_unique<policy::ClairvoyantPlanner>(raw));
    raw[world.hero] = controllers.back().get();
  }
  if (spec.hero_controller != nullptr) raw[world.hero] = spec.hero_controller;
  policy::EpisodeStats stats;
  for (int k = 0; k < spec.episodes; ++k) {
    const std::uint64_t seed = deriveSeed(spec.seed, static_cast<std::uint64_t>(k));
    if (spec.on_episode) spec.on_episode(k);
    if (encounters) {
      stats.add(policy::runEpisode(*encounters->generate(seed), raw, seed));
    } else {
      stats.add(policy::runEpisode(world, raw, seed));
    }
  }
  return stats;
}

}  // namespace utm::training

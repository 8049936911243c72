#include "training/utm_env.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/episode_runner.h"
#include "policy/policy_controller.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "training/world_mix.h"
#include "utm/ego_observation.h"

namespace utm::training {
namespace {

std::shared_ptr<const World> stockWorld(const std::string& name, int max_steps) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  World w = scenario::buildWorld(scenario::loadScenario(file), file);
  w.sim.max_steps = max_steps;
  return std::make_shared<const World>(std::move(w));
}

// Runs `steps` hover-free moves (backward: never reaches the goal) and returns the last result.
StepResult runToLimit(UtmEnv& env, int steps, float& last_reward) {
  std::vector<float> obs(env.obsDim());
  env.reset(7, obs);
  StepResult r;
  for (int k = 0; k < steps; ++k) r = env.step(5, obs);
  last_reward = r.reward;
  return r;
}

TEST(UtmEnvTest, TimeoutIsTerminalAndPenalisedOnlyWhenTimeIsObserved) {
  const auto world = stockWorld("phase1", 4);
  UtmEnv paper(world, Phase::kPhase1, {}, ObservationLayout::kPaper);
  UtmEnv ego(world, Phase::kPhase1, {}, ObservationLayout::kEgo);
  float paper_reward = 0, ego_reward = 0;
  const StepResult p = runToLimit(paper, 4, paper_reward);
  const StepResult e = runToLimit(ego, 4, ego_reward);
  EXPECT_TRUE(p.truncated);
  EXPECT_FALSE(p.terminated);
  EXPECT_TRUE(e.terminated);
  EXPECT_FALSE(e.truncated);
  // Same moves, same states: the only difference is the Phase 1 timeout penalty.
  EXPECT_NEAR(ego_reward - paper_reward, RewardConfig{}.p1_timeout, 1e-4);
  EXPECT_EQ(ego.obsDim(), kEgoHeroObsDim);
  EXPECT_EQ(paper.obsDim(), kHeroObsDim);
}

TEST(UtmEnvTest, PopulationOpponentIsDrawnPerEpisodeFromTheSeed) {
  const auto world = stockWorld("scenario1", 50);
  UtmEnv env(world, Phase::kScenario1, {}, ObservationLayout::kEgo);
  env.setAdversaryPopulation({Opponent{std::nullopt, 0.0}, Opponent{std::nullopt, 1.0}});
  std::vector<float> obs(env.obsDim());
  int first = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    env.reset(seed, obs);
    env.step(1, obs);
    const int o = static_cast<int>(env.episodeInfo().values.at("opponent"));
    ASSERT_TRUE(o == 0 || o == 1);
    first += o == 0 ? 1 : 0;
    env.reset(seed, obs);
    EXPECT_EQ(static_cast<int>(env.episodeInfo().values.at("opponent")), o);
  }
  EXPECT_GT(first, 70);
  EXPECT_LT(first, 130);
}

// Fixed encounters mixed into the episodes draw their opponent from their own population, and
// fly it exactly as an environment of that encounter and that population alone would.
TEST(UtmEnvTest, FixedEncountersDrawFromTheirOwnPopulation) {
  const auto main_world = stockWorld("scenario1", 40);
  const auto fixed_world = stockWorld("scenario2", 40);
  UtmEnv env(main_world, Phase::kScenario2, {}, ObservationLayout::kEgo);
  env.setWorldSampler(
      mixedSampler({fixed_world}, 0.5, [main_world](std::uint64_t) { return main_world; }));
  env.setAdversaryPopulation({Opponent{std::nullopt, 0.0}, Opponent{std::nullopt, 0.5}});
  env.setFixedEncounterPopulation({fixed_world}, {Opponent{std::nullopt, 2.0}});
  UtmEnv alone(fixed_world, Phase::kScenario2, {}, ObservationLayout::kEgo);
  alone.setAdversaryPopulation({Opponent{std::nullopt, 2.0}});
  std::vector<float> obs(env.obsDim());
  std::vector<float> obs_alone(alone.obsDim());
  int fixed = 0;
  int main_opponent_one = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    env.reset(seed, obs);
    const auto info = env.episodeInfo();
    if (info.values.at("fixed_encounter") == 0.0) {
      EXPECT_EQ(&env.world(), main_world.get());
      main_opponent_one += static_cast<int>(info.values.at("opponent"));
      continue;
    }
    ++fixed;
    ASSERT_EQ(&env.world(), fixed_world.get());
    EXPECT_EQ(info.values.at("opponent"), 0.0);
    alone.reset(seed, obs_alone);
    for (int k = 0; k < 30; ++k) {
      env.step(k % 3, obs);
      alone.step(k % 3, obs_alone);
    }
    const int adv = fixed_world->adversary;
    EXPECT_TRUE(env.state().pos[adv] == alone.state().pos[adv]) << "seed " << seed;
  }
  EXPECT_GT(fixed, 30);
  EXPECT_LT(fixed, 70);
  EXPECT_GT(main_opponent_one, 10);  // the main population still has both pursuers
  EXPECT_THROW(env.setFixedEncounterPopulation({fixed_world}, {}), std::invalid_argument);
}

// The frozen Hero an Adversary learns against flies its checkpoint's predictive shield exactly
// as the checkpoint flies it elsewhere (PolicyController), and the shield changes its flight.
TEST(UtmEnvTest, FliesTheFrozenHerosPredictiveShield) {
  const auto world = stockWorld("phase2", 150);
  policy::Checkpoint ckpt =
      policy::loadCheckpoint(std::string(UTM_SOURCE_DIR) + "/policy/hero_robust.ckpt");
  ckpt.predictive_shield = policy::PredictiveShieldParams{};
  const FrozenPolicy shielded{policy::Actor(ckpt.policy, ckpt.normalizer), ckpt.layout,
                              std::nullopt, ckpt.predictive_shield};
  FrozenPolicy bare = shielded;
  bare.predictive_shield.reset();
  // The learner flies the pure pursuit, computed from its own environment's state.
  policy::PursuitInterceptor pursuit(0.0);
  Rng rng(3);
  const auto fly = [&](const FrozenPolicy& hero) {
    UtmEnv env(world, Phase::kPhase2, {}, ObservationLayout::kEgo);
    env.setHeroPolicy(hero);
    std::vector<float> obs(env.obsDim());
    env.reset(11, obs);
    for (StepResult r; !r.terminated && !r.truncated;) {
      r = env.step(pursuit.act(*world, env.state(), world->adversary, rng), obs);
    }
    return policy::summarizeEpisode(*world, env.state());
  };
  const policy::EpisodeSummary trained_against = fly(shielded);
  policy::PolicyController hero(ckpt, true);
  std::vector<policy::Controller*> c(world->size(), &hero);
  c[world->adversary] = &pursuit;
  const policy::EpisodeSummary flown = policy::runEpisode(*world, c, 11);
  EXPECT_EQ(trained_against.outcome, flown.outcome);
  EXPECT_EQ(trained_against.steps, flown.steps);
  EXPECT_EQ(trained_against.hero_flown, flown.hero_flown);
  const policy::EpisodeSummary unshielded = fly(bare);
  EXPECT_TRUE(unshielded.steps != flown.steps || unshielded.hero_flown != flown.hero_flown);
}

}  // namespace
}  // namespace utm::training

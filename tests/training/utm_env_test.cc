#include "training/utm_env.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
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

}  // namespace
}  // namespace utm::training

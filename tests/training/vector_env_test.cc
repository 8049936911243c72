#include "training/vector_env.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "tests/utm/test_worlds.h"
#include "utm/actions.h"
#include "utm/observation.h"
#include "utm/step.h"

namespace utm::training {
namespace {

// The template with the Scenario 1 rules, GPS noise and start jitter (so that seeds matter) and
// a short step limit (so that episodes end and environments reset within a short run).
std::shared_ptr<const World> shortTemplate(int max_steps = 40) {
  World w = testing::templateWorld(
      testing::TemplateOptions().adversaryMode(AdversaryMode::kSingleAttack));
  w.sim.max_steps = max_steps;
  w.sensors.gps_sigma = 0.05;
  w.start_jitter = 0.3;
  return std::make_shared<const World>(std::move(w));
}

// Counter-based random actions of step t for every drone of every environment.
std::vector<int> randomActions(std::uint64_t key, int t, int count) {
  std::vector<int> a(count);
  for (int j = 0; j < count; ++j) {
    a[j] =
        static_cast<int>(deriveSeed(key, static_cast<std::uint64_t>(t) * count + j) % kNumActions);
  }
  return a;
}

bool sameBits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

std::vector<float> heroObservation(const World& w, const SimState& s) {
  std::vector<float> obs(kHeroObsDim);
  buildHeroObservation(w, s, w.hero, obs);
  return obs;
}

TEST(VectorEnvTest, EpisodeSeedNestsDeriveSeed) {
  EXPECT_EQ(episodeSeed(7, 2, 3), deriveSeed(deriveSeed(7, 2), 3));
  EXPECT_NE(episodeSeed(7, 2, 3), episodeSeed(7, 3, 2));
  EXPECT_NE(episodeSeed(7, 0, 0), episodeSeed(8, 0, 0));
}

// Environment k of a batch equals one SimState replayed with episodeSeed(base, k, e) and the
// same actions, bit for bit, across automatic resets.
TEST(VectorEnvTest, EnvironmentEqualsSingleReplayAcrossResets) {
  const auto world = shortTemplate();
  const World& w = *world;
  VectorEnvConfig cfg;
  cfg.num_envs = 4;
  cfg.base_seed = 7;
  VectorEnv batch(world, cfg);
  const auto per_env = static_cast<std::size_t>(batch.actionsPerEnv());
  ASSERT_EQ(per_env, 3u);

  std::vector<SimState> ref;
  ref.reserve(cfg.num_envs);
  std::vector<int> ref_episode(cfg.num_envs, 0);
  for (int k = 0; k < cfg.num_envs; ++k) ref.push_back(resetState(w, episodeSeed(7, k, 0)));
  for (int k = 0; k < cfg.num_envs; ++k) {
    ASSERT_TRUE(sameBits(batch.observation(k), heroObservation(w, ref[k]))) << "env " << k;
  }
  int resets = 0;
  for (int t = 0; t < 130; ++t) {
    const std::vector<int> actions = randomActions(99, t, cfg.num_envs * batch.actionsPerEnv());
    batch.step(actions);
    for (int k = 0; k < cfg.num_envs; ++k) {
      SimState& s = ref[k];
      const RewardMemo before = rewardMemo(w, s);
      utm::step(w, s, std::span<const int>(actions).subspan(k * per_env, per_env));
      const auto reward = static_cast<float>(stepReward(cfg.phase, cfg.rewards, w, before, s));
      ASSERT_TRUE(sameBits(std::span<const float>(&batch.rewards()[k], 1),
                           std::span<const float>(&reward, 1)))
          << "env " << k << " step " << t;
      const bool terminated =
          s.outcome == EpisodeStatus::kGoalReached || s.outcome == EpisodeStatus::kCollision;
      ASSERT_EQ(batch.terminated()[k] != 0, terminated) << "env " << k << " step " << t;
      ASSERT_EQ(batch.truncated()[k] != 0, s.outcome == EpisodeStatus::kTimeout);
      if (s.outcome != EpisodeStatus::kRunning) {
        const std::span<const float> final_row = batch.finalObservations().subspan(
            static_cast<std::size_t>(k) * kHeroObsDim, kHeroObsDim);
        ASSERT_TRUE(sameBits(final_row, heroObservation(w, s))) << "env " << k << " step " << t;
        s = resetState(w, episodeSeed(7, k, ++ref_episode[k]));
        ++resets;
      }
      ASSERT_EQ(batch.episode(k), ref_episode[k]);
      ASSERT_TRUE(sameBits(batch.observation(k), heroObservation(w, s)))
          << "env " << k << " step " << t;
    }
  }
  // 130 steps with a 40-step limit: every environment reset at least three times.
  EXPECT_GE(resets, 3 * cfg.num_envs);
}

TEST(VectorEnvTest, BatchRunIsDeterministicAndSeedDependent) {
  const auto world = shortTemplate();
  auto run = [&](std::uint64_t base_seed) {
    VectorEnvConfig cfg;
    cfg.num_envs = 8;
    cfg.base_seed = base_seed;
    VectorEnv batch(world, cfg);
    std::vector<float> trace;
    for (int t = 0; t < 90; ++t) {
      batch.step(randomActions(5, t, cfg.num_envs * batch.actionsPerEnv()));
      trace.insert(trace.end(), batch.observations().begin(), batch.observations().end());
      trace.insert(trace.end(), batch.rewards().begin(), batch.rewards().end());
      for (int k = 0; k < cfg.num_envs; ++k) {
        trace.push_back(batch.terminated()[k]);
        trace.push_back(batch.truncated()[k]);
      }
    }
    return trace;
  };
  const std::vector<float> a = run(11);
  const std::vector<float> b = run(11);
  EXPECT_TRUE(sameBits(a, b));
  EXPECT_FALSE(sameBits(a, run(12)));
}

TEST(VectorEnvTest, ObservationRowsAreTheHeroObservationOfEachState) {
  const auto world = shortTemplate(300);
  const World& w = *world;
  VectorEnvConfig cfg;
  cfg.num_envs = 3;
  VectorEnv batch(world, cfg);
  ASSERT_EQ(batch.observations().size(), 3u * kHeroObsDim);
  for (int t = 0; t < 20; ++t) batch.step(randomActions(3, t, 3 * batch.actionsPerEnv()));
  for (int k = 0; k < cfg.num_envs; ++k) {
    std::vector<float> expected(kHeroObsDim);
    buildHeroObservation(w, batch.state(k), w.hero, w.adversary, w.friend_, expected);
    EXPECT_TRUE(sameBits(batch.observation(k), expected)) << "env " << k;
    EXPECT_TRUE(sameBits(
        batch.observations().subspan(static_cast<std::size_t>(k) * kHeroObsDim, kHeroObsDim),
        expected));
  }
  // The environments saw different seeds and actions, so the rows differ.
  EXPECT_FALSE(sameBits(batch.observation(0), batch.observation(1)));
}

TEST(VectorEnvTest, StepCountsTheDronesFlyingAtItsStart) {
  const auto world = shortTemplate();
  VectorEnvConfig cfg;
  cfg.num_envs = 5;
  VectorEnv batch(world, cfg);
  std::vector<int> actions(5 * static_cast<std::size_t>(batch.actionsPerEnv()), 1);
  std::int64_t expected = 0;
  for (int k = 0; k < cfg.num_envs; ++k) {
    for (int i = 0; i < batch.world().size(); ++i) expected += batch.state(k).flying(i) ? 1 : 0;
  }
  EXPECT_EQ(expected, 15);
  EXPECT_EQ(batch.step(actions), expected);
}

TEST(VectorEnvTest, RejectsMisconfiguration) {
  const auto world = shortTemplate();
  VectorEnvConfig cfg;
  cfg.num_envs = 0;
  EXPECT_THROW(VectorEnv(world, cfg), std::invalid_argument);
  cfg.num_envs = 2;
  cfg.phase = Phase::kPhase2;
  EXPECT_THROW(VectorEnv(world, cfg), std::invalid_argument);
  cfg.phase = Phase::kScenario1;
  auto no_adversary = std::make_shared<const World>(
      testing::templateWorld(testing::TemplateOptions().noAdversary()));
  EXPECT_THROW(VectorEnv(no_adversary, cfg), std::invalid_argument);
  VectorEnv batch(world, cfg);
  const SimState before = batch.state(0);
  EXPECT_THROW(batch.step(std::vector<int>(5, 0)), std::invalid_argument);
  EXPECT_EQ(batch.state(0).step, before.step);
}

}  // namespace
}  // namespace utm::training

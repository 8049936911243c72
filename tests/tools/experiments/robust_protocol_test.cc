#include "tools/experiments/robust_protocol.h"

#include <gtest/gtest.h>

#include <string>

#include "training/evaluation.h"

namespace utm::experiments {
namespace {

// The paper's Scenario 2 Hero on generated encounters (any Hero checkpoint works: the protocol
// builds the observation of the checkpoint's own layout).
RobustConfig smallConfig() {
  const std::string root = UTM_SOURCE_DIR;
  RobustConfig c;
  c.scenario = root + "/scenarios/stock/robust.pbtxt";
  c.hero = root + "/policy/paper/hero_scenario2.ckpt";
  c.adversaries = {root + "/policy/adversary_phase2.ckpt"};
  c.pursuit_leads = {0.0, 1.0};
  c.episodes = 12;
  c.reference = false;
  return c;
}

TEST(RobustProtocolTest, RowsPerOpponentAndModeThenPooled) {
  const RobustConfig c = smallConfig();
  int calls = 0;
  const auto rows = runRobustProtocol(c, [&](int done, int total) {
    EXPECT_EQ(total, 6);
    EXPECT_EQ(done, ++calls);
  });
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_EQ(rows[0].key, "pursuit_0s");
  EXPECT_EQ(rows[2].key, "adversary_phase2");
  EXPECT_EQ(rows[3].key, "pursuit_0s_sampled");
  EXPECT_EQ(rows[6].key, "pooled");
  EXPECT_EQ(rows[6].episodes, 36);
  long goals = 0;
  for (int k = 0; k < 3; ++k) goals += std::lround(rows[k].goal.rate * rows[k].episodes);
  EXPECT_EQ(std::lround(rows[6].goal.rate * 36), goals);
  for (const RobustRow& r : rows) {
    EXPECT_LE(r.goal.lo, r.goal.rate);
    EXPECT_GE(r.goal.hi, r.goal.rate);
    EXPECT_NEAR(r.goal.rate + r.collision.rate + r.timeout.rate, 1.0, 1e-12) << r.key;
  }
}

TEST(RobustProtocolTest, AGreedyRowIsTrainingEvaluateOnTheSameSeeds) {
  const RobustConfig c = smallConfig();
  training::EvalSpec spec;
  spec.scenario_file = c.scenario;
  spec.hero_checkpoint = c.hero;
  spec.pursuit_lead_s = 1.0;
  spec.episodes = c.episodes;
  spec.seed = c.seed;
  const policy::EpisodeStats s = training::evaluate(spec);
  const auto rows = runRobustProtocol(c);
  EXPECT_EQ(rows[1].key, "pursuit_1s");
  EXPECT_DOUBLE_EQ(rows[1].collision.rate, s.collisionRate());
}

TEST(RobustProtocolTest, ReferenceEvaderHasItsOwnRows) {
  RobustConfig c = smallConfig();
  c.sampled = false;
  c.reference = true;
  c.pursuit_leads = {0.5};
  c.adversaries.clear();
  c.episodes = 6;
  const auto rows = runRobustProtocol(c);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].key, "reference_pursuit_0.5s");
  EXPECT_EQ(rows[3].key, "reference_pooled");
  EXPECT_EQ(rows[3].episodes, 6);
}

}  // namespace
}  // namespace utm::experiments

#include "tools/experiments/explain_robust.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace utm::experiments {
namespace {

// The shipped robust Hero on a few generated encounters against one scripted pursuer and one
// trained adversary, with few draws and splits: fast, and enough to check the structure.
RobustExplainConfig smallConfig() {
  const std::string root = UTM_SOURCE_DIR;
  RobustExplainConfig c;
  c.protocol.scenario = root + "/scenarios/stock/robust.pbtxt";
  c.protocol.hero = root + "/policy/hero_robust.ckpt";
  c.protocol.adversaries = {root + "/policy/robust/adversary_r1.ckpt"};
  c.protocol.pursuit_leads = {0.5};
  c.protocol.episodes = 4;
  c.draws = 6;
  c.splits = 5;
  c.max_decisions = 300;
  return c;
}

TEST(ExplainRobustTest, SmallRunHasTheStructureAndTheHeroDiffersFromTheControl) {
  const RobustExplainConfig c = smallConfig();
  int calls = 0;
  const RobustExplainResult r = runRobustExplain(c, [&](int started, int total) {
    EXPECT_EQ(total, 8);
    EXPECT_EQ(started, ++calls);
  });
  EXPECT_EQ(calls, 8);
  ASSERT_EQ(r.opponents.size(), 2u);
  ASSERT_EQ(r.outcomes.size(), 2u);
  EXPECT_EQ(r.outcomes[0].episodes + r.outcomes[1].episodes, 8);
  EXPECT_GT(r.decisions, 8);
  EXPECT_EQ(r.features.size(), r.hero.mean_saliency.size());
  EXPECT_EQ(r.hero.consistency.groups, 4);  // encounters, not episodes
  EXPECT_EQ(r.hero.consistency.spearman.size(), 5u);
  EXPECT_EQ(r.hero.randomisation.draws, 6);
  EXPECT_EQ(r.hero.randomisation.decisions, 300);
  // The positive control fails the same check: every draw reproduces its ranking.
  EXPECT_EQ(r.positive_control.agreeing, 6);
  EXPECT_DOUBLE_EQ(r.positive_control.p_value, 1.0);
  EXPECT_FALSE(r.positive_control.pass);
  // The trained Hero's saliency is judged by the same code and is not a random network's.
  EXPECT_LT(r.hero.randomisation.agreeing, 6);
  EXPECT_LT(r.hero_control_spearman, 0.9);
  EXPECT_GT(r.hero.transparency - r.random_control.transparency, 0.05);

  const nlohmann::ordered_json j = robustExplainJson(r);
  for (const char* key :
       {"/robust/table3/hero/consistency_rho", "/robust/table3/hero/transparency",
        "/robust/table3/random_control/consistency_rho",
        "/robust/table3/random_control/confident_ratio", "/robust/randomisation/p_value",
        "/robust/positive_control/p_value", "/robust/feature_std_saliency/p_value",
        "/robust/protocol/decisions", "/robust/outcomes/pursuit_0.5s"}) {
    EXPECT_TRUE(j.contains(nlohmann::ordered_json::json_pointer(key))) << key;
  }
  EXPECT_TRUE(j["robust"]["positive_control"]["fails_as_required"].get<bool>());

  const std::string dir = ::testing::TempDir() + "/explain_robust";
  writeRobustExplain(r, dir);
  for (const char* f : {"metrics.json", "table3.csv", "randomisation.csv", "consistency_splits.csv",
                        "saliency.csv", "outcomes.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
}

TEST(ExplainRobustTest, SameSeedGivesIdenticalFigures) {
  RobustExplainConfig c = smallConfig();
  c.protocol.episodes = 2;
  c.protocol.adversaries.clear();
  c.policy_dir = std::string(UTM_SOURCE_DIR) + "/policy/none";  // no trained adversaries
  c.draws = 2;
  c.splits = 3;
  c.max_decisions = 100;
  const std::string a = robustExplainJson(runRobustExplain(c)).dump();
  const std::string b = robustExplainJson(runRobustExplain(c)).dump();
  EXPECT_EQ(a, b);
  c.xai_seed = 2;
  EXPECT_NE(a, robustExplainJson(runRobustExplain(c)).dump());
}

TEST(ExplainRobustTest, RejectsConfigsOutsideTheRanges) {
  RobustExplainConfig c = smallConfig();
  c.protocol.episodes = 1;
  EXPECT_THROW(runRobustExplain(c), std::invalid_argument);
  c = smallConfig();
  c.draws = 0;
  EXPECT_THROW(runRobustExplain(c), std::invalid_argument);
  c = smallConfig();
  c.splits = 0;
  EXPECT_THROW(runRobustExplain(c), std::invalid_argument);
}

}  // namespace
}  // namespace utm::experiments

#include "tools/experiments/explain_run.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace utm::experiments {
namespace {

TEST(ExplainRunTest, FiveEpisodesGiveAReportOfTheScenarioOneHero) {
  ExplainRunConfig c;
  c.scenario = 1;
  c.episodes = 5;
  int calls = 0;
  const xai::ExplainReport r = runExplain(c, [&](int done) { EXPECT_EQ(done, ++calls); });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(r.policy_name, "hero_scenario1");
  EXPECT_EQ(r.scenario, 1);
  EXPECT_EQ(r.episodes, 5);
  EXPECT_GT(r.decisions, 0);
  int outcomes = 0;
  for (const auto& [name, n] : r.outcomes) outcomes += n;
  EXPECT_EQ(outcomes, 5);
  EXPECT_FALSE(r.trajectory.empty());
  EXPECT_EQ(r.action_names.size(), 6u);
  EXPECT_EQ(r.action_names[0].find('-'), std::string::npos);
  EXPECT_TRUE(r.kl.has_value());
  EXPECT_TRUE(r.randomisation.has_value());
}

TEST(ExplainRunTest, RejectsConfigsOutsideTheRanges) {
  ExplainRunConfig c;
  c.scenario = 3;
  EXPECT_THROW(runExplain(c), std::invalid_argument);
  c.scenario = 2;
  c.episodes = 4;
  EXPECT_THROW(runExplain(c), std::invalid_argument);
}

}  // namespace
}  // namespace utm::experiments

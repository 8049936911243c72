#include "tools/experiments/table1.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "training/evaluation.h"

namespace utm::experiments {
namespace {

TEST(Table1Test, SettingsAreThePapersFourRowsInOrder) {
  const auto s = table1Settings();
  ASSERT_EQ(s.size(), 4u);
  EXPECT_STREQ(s[0].key, "phase1");
  EXPECT_STREQ(s[1].key, "phase2");
  EXPECT_STREQ(s[2].key, "scenario1");
  EXPECT_STREQ(s[3].key, "scenario2");
  EXPECT_LT(s[0].paper_collision, 0);  // not reported
  EXPECT_STREQ(s[0].adversary, "");
  EXPECT_DOUBLE_EQ(s[2].paper_goal, 0.906);
  EXPECT_STREQ(s[3].hero, "paper/hero_scenario2");
  const auto f = finalHeroSettings();
  ASSERT_EQ(f.size(), 2u);
  EXPECT_STREQ(f[0].scenario, "scenario1");
  EXPECT_STREQ(f[1].scenario, "scenario2");
  EXPECT_STREQ(f[1].hero, "hero_robust_shielded");
  EXPECT_STREQ(f[1].adversary, s[3].adversary);
}

TEST(Table1Test, RowsEqualTrainingEvaluateOnEachSetting) {
  Table1Config c;
  c.episodes = 3;
  c.seed = 7;
  std::size_t calls = 0;
  const std::vector<Table1Row> rows = runTable1(c, [&](std::size_t done) {
    ++calls;
    EXPECT_EQ(done, calls);
  });
  EXPECT_EQ(calls, 6u);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Table1Setting& s = *rows[i].setting;
    EXPECT_EQ(rows[i].final_hero, i >= 4);
    EXPECT_EQ(&s, i < 4 ? &table1Settings()[i] : &finalHeroSettings()[i - 4]);
    training::EvalSpec spec;
    spec.scenario_file = "scenarios/stock/" + std::string(s.scenario) + ".pbtxt";
    spec.hero_checkpoint = "policy/" + std::string(s.hero) + ".ckpt";
    if (*s.adversary) spec.adversary_checkpoint = "policy/" + std::string(s.adversary) + ".ckpt";
    spec.episodes = 3;
    spec.seed = 7;
    const policy::EpisodeStats want = training::evaluate(spec);
    const policy::EpisodeStats& got = rows[i].stats;
    EXPECT_EQ(got.episodes, 3) << s.key;
    EXPECT_DOUBLE_EQ(got.goalRate(), want.goalRate()) << s.key;
    EXPECT_DOUBLE_EQ(got.collisionRate(), want.collisionRate()) << s.key;
    EXPECT_DOUBLE_EQ(got.timeoutRate(), want.timeoutRate()) << s.key;
    EXPECT_DOUBLE_EQ(got.meanSteps(), want.meanSteps()) << s.key;
  }
}

TEST(Table1Test, NamesTheSettingThatFails) {
  Table1Config c;
  c.episodes = 1;
  c.policy_dir = "/nonexistent";
  try {
    runTable1(c);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("phase1: ", 0), 0u) << e.what();
  }
  c.policy_dir = "policy";
  c.episodes = 0;
  EXPECT_THROW(runTable1(c), std::runtime_error);
}

}  // namespace
}  // namespace utm::experiments

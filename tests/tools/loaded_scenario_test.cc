#include "tools/loaded_scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/scenarios/bad_files.h"

namespace utm::tools {
namespace {

const std::string kSource = UTM_SOURCE_DIR;

TEST(LoadedScenarioTest, StockScenarioGetsAWorldAndOneControllerPerAgent) {
  const auto l = loadForSimulation(kSource + "/scenarios/stock/scenario1.pbtxt");
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->world.size(), 3);
  ASSERT_EQ(l->controllers.size(), 3u);
  for (const auto& c : l->controllers) EXPECT_NE(c, nullptr);
  EXPECT_EQ(l->file.agent_size(), 3);
}

TEST(LoadedScenarioTest, BadFileReportsItsPositionAndGivesNothing) {
  const std::string bad = kSource + "/tests/data/scenarios/bad/negative_dt.pbtxt";
  ::testing::internal::CaptureStderr();
  const auto l = loadForSimulation(bad);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(l.has_value());
  EXPECT_EQ(err.rfind(bad + ":", 0), 0u) << err;
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(loadForSimulation(kSource + "/no/such/file.pbtxt").has_value());
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("file.pbtxt"), std::string::npos);
}

// Files that load but cannot be flown (their checkpoints): every file in
// tests/data/scenarios/bad_run has one row here.
using scenario::testing::BadCase;

const BadCase kBadRunCases[] = {
    {"checkpoint_garbage", 12, 14, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint = \""},
    {"checkpoint_wrong_role", 12, 14, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint = \""},
    {"checkpoint_set_network", 12, 14, "agent[0].controller.policy.checkpoint",
     "agent[0].controller.policy.checkpoint = \""},
};

const std::filesystem::path kBadRun =
    std::filesystem::path(UTM_TEST_DATA) / "scenarios" / "bad_run";

class BadRunTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadRunTest, ReportsLocatedError) {
  scenario::testing::expectLocatedError(kBadRun, GetParam(), [](const std::filesystem::path& f) {
    loadScenarioForSimulation(f.string());
  });
}

INSTANTIATE_TEST_SUITE_P(Files, BadRunTest, ::testing::ValuesIn(kBadRunCases),
                         scenario::testing::badCaseName);

TEST(BadRunFiles, EveryFileHasAnExpectationAndTheReason) {
  EXPECT_EQ(scenario::testing::expectOneRowPerFile(kBadRun, kBadRunCases), 3u);
  const auto why = [](const char* name) {
    try {
      loadScenarioForSimulation((kBadRun / (std::string(name) + ".pbtxt")).string());
    } catch (const scenario::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(why("checkpoint_garbage").find("not a readable checkpoint"), std::string::npos);
  EXPECT_NE(why("checkpoint_wrong_role").find("an adversary policy cannot fly this HERO or FRIEND"),
            std::string::npos);
  EXPECT_NE(why("checkpoint_set_network").find("set-network (fleet) policy"), std::string::npos);
}

}  // namespace
}  // namespace utm::tools

#include "tools/loaded_scenario.h"

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace utm::tools

// Per-decision FCD explanation attributes: ranking, and the real `utm run --fcd-explain`.
#include "tools/fcd_explainer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace utm::tools {
namespace {

TEST(FcdExplainerTest, TopThreeTakesTheLargestWithLowIndicesWinningTies) {
  EXPECT_EQ(topThree({0.1, 0.9, 0.3, 0.9, 0.5}), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(topThree({2.0, 1.0}), (std::vector<int>{0, 1}));
  EXPECT_EQ(topThree({0, 0, 0, 0}), (std::vector<int>{0, 1, 2}));
}

std::string runToFcd(const std::string& extra, const std::string& fcd) {
  const std::string cmd = std::string(UTM_BINARY) + " run " + UTM_SOURCE_DIR +
                          "/scenarios/stock/scenario2.pbtxt --fcd-output " + fcd + " " + extra +
                          " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(fcd);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count(const std::string& text, const std::regex& re) {
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

TEST(FcdExplainerTest, RunWritesDecisionAttributesOnlyWhenAsked) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string plain = runToFcd("", (dir / "utm_plain.fcd.xml").string());
  const std::string explained = runToFcd("--fcd-explain", (dir / "utm_explained.fcd.xml").string());
  EXPECT_EQ(plain.find("xai_"), std::string::npos);
  const int vehicles = count(explained, std::regex("<vehicle "));
  const int first_step = 3;  // hero, friend, adversary at t = 0 have made no decision yet
  const int attributed = count(
      explained, std::regex("xai_action=\"[a-z-]+\" xai_top1=\"[a-z_]+\" xai_top2=\"[a-z_]+\" "
                            "xai_top3=\"[a-z_]+\"/>"));
  EXPECT_GT(attributed, 0);
  // Every record after the first step belongs to a policy-flown drone and carries attributes,
  // except the final records of drones that just landed or crashed (they made that decision).
  EXPECT_EQ(attributed, vehicles - first_step);
  // Stripping the attributes gives back the plain run: explaining does not change the episode.
  EXPECT_EQ(std::regex_replace(explained, std::regex(" xai_[a-z0-9]+=\"[^\"]*\""), ""), plain);
}

}  // namespace
}  // namespace utm::tools

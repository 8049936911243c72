#include "xai/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace utm::xai {
namespace {

TEST(TrajectoryTest, CsvRoundTripAndClosestApproach) {
  const std::vector<TrajectoryPoint> pts{
      {0, 0, "Hero", 0, 0, 0},      {0, 0, "Adversary", 20, 0, 10}, {0, 1, "Hero", 1, 1, 1},
      {0, 1, "Adversary", 4, 5, 1}, {0, 2, "Friend", 3, 0, 0},      {1, 0, "Hero", 0, 0, 0},
      {1, 0, "Adversary", 0, 0, 1}};
  const auto path = (std::filesystem::temp_directory_path() / "xai_traj.csv").string();
  writeTrajectoryCsv(path, pts);
  const auto back = readTrajectoryCsv(path);
  ASSERT_EQ(back.size(), pts.size());
  EXPECT_EQ(back[3].agent, "Adversary");
  EXPECT_DOUBLE_EQ(back[3].y, 5.0);
  EXPECT_DOUBLE_EQ(closestApproach(back, 0, "Hero", "Adversary"), 5.0);
  EXPECT_DOUBLE_EQ(closestApproach(back, 1, "Hero", "Adversary"), 1.0);
  EXPECT_TRUE(std::isinf(closestApproach(back, 0, "Hero", "Friend")));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace utm::xai

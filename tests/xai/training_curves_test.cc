#include "xai/training_curves.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace utm::xai {
namespace {

TEST(TrainingCurvesTest, RollingMean) {
  EXPECT_EQ(rollingMean({1, 2, 3, 4}, 2), (std::vector<double>{1, 1.5, 2.5, 3.5}));
  EXPECT_EQ(rollingMean({4, 0}, 10), (std::vector<double>{4, 2}));
  EXPECT_THROW(rollingMean({1}, 0), std::invalid_argument);
}

TEST(TrainingCurvesTest, SummaryOfASyntheticLog) {
  std::vector<TrainingEpisode> log;
  for (int e = 0; e < 300; ++e) {
    TrainingEpisode t;
    t.episode = e;
    t.scenario = "s1";
    t.goal = e >= 150;  // learns at episode 150
    t.collision = !t.goal;
    t.evasion = e % 2 == 0;
    t.reward = e;
    t.closest_approach = e < 10 ? 1.0 : 3.0;
    log.push_back(t);
  }
  const auto c = analyseTrainingCurves(log, 100);
  EXPECT_DOUBLE_EQ(c.final_goal_rate, 1.0);
  EXPECT_DOUBLE_EQ(c.final_collision_rate, 0.0);
  EXPECT_DOUBLE_EQ(c.final_evasion_rate, 0.5);
  EXPECT_DOUBLE_EQ(c.final_mean_reward, 249.5);
  EXPECT_DOUBLE_EQ(c.min_closest_approach, 1.0);
  EXPECT_NEAR(c.fraction_above_radius, 290.0 / 300.0, 1e-12);
  EXPECT_EQ(c.episodes_to_goal_threshold, 219);  // 70 goals in the window 120..219
  EXPECT_THROW(analyseTrainingCurves({}, 100), std::invalid_argument);
}

TEST(TrainingCurvesTest, CsvRoundTripAndScenarioSplit) {
  const auto path = (std::filesystem::temp_directory_path() / "xai_training_log.csv").string();
  std::vector<TrainingEpisode> log{{0, "scenario1", true, false, true, 12.5, 4.25},
                                   {1, "scenario1", false, true, false, -3.0, 0.5},
                                   {0, "scenario2", true, false, false, 7.0, 9.0}};
  writeTrainingLogCsv(path, log);
  const auto back = readTrainingLogCsv(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].scenario, "scenario1");
  EXPECT_FALSE(back[1].goal);
  EXPECT_TRUE(back[1].collision);
  EXPECT_DOUBLE_EQ(back[0].reward, 12.5);
  EXPECT_DOUBLE_EQ(back[0].closest_approach, 4.25);
  const auto curves = analyseTrainingLog(back, 100);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[1].scenario, "scenario2");
  {
    std::ofstream bad(path);
    bad << "episode,scenario,goal\n0,s,1\n";
  }
  EXPECT_THROW(readTrainingLogCsv(path), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace utm::xai

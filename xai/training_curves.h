// Method (6): training-curve analysis (the four panels of the paper's Fig. 1).
//
// Input: one record per training episode (the training-log CSV, see docs/xai.md). Curves are
// trailing moving averages over `window` episodes (default 100; the first window-1 points
// average over the episodes so far): goal rate, collision rate, evasion rate, mean reward and
// mean closest approach. The summary gives the values of the last window, the first episode at
// which the rolling goal rate reaches `goal_threshold` (default 0.7, the paper's target) and the
// fraction of episodes whose closest approach stayed above `collision_radius` (1.5 m).
#pragma once

#include <string>
#include <vector>

namespace utm::xai {

/// One training episode.
struct TrainingEpisode {
  int episode = 0;                ///< episode index (>= 0), ascending in a log
  std::string scenario;           ///< label, e.g. "scenario1"; one log may hold several
  bool goal = false;              ///< Hero reached its goal
  bool collision = false;         ///< Hero collided (with anything)
  bool evasion = false;           ///< Hero survived an adversary pass inside the evasion range
  double reward = 0.0;            ///< cumulative Hero reward of the episode
  double closest_approach = 0.0;  ///< min Hero-Adversary distance in the episode, m (>= 0)
};

struct TrainingCurves {
  std::string scenario;
  int window = 100;
  std::vector<int> episode;
  std::vector<double> goal_rate, collision_rate, evasion_rate, mean_reward, closest_approach;
  // Summary.
  double final_goal_rate = 0.0, final_collision_rate = 0.0, final_evasion_rate = 0.0;
  double final_mean_reward = 0.0, final_closest_approach = 0.0;
  double min_closest_approach = 0.0;    ///< m, over all episodes
  double fraction_above_radius = 0.0;   ///< episodes with closest_approach > radius
  int episodes_to_goal_threshold = -1;  ///< first episode index reaching it, -1 if never
};

/// Trailing moving average of `v` over `window` (>= 1) values.
std::vector<double> rollingMean(const std::vector<double>& v, int window);

/// Curves of one scenario's episodes (in order). Throws std::invalid_argument when empty or
/// window < 1.
TrainingCurves analyseTrainingCurves(const std::vector<TrainingEpisode>& episodes, int window = 100,
                                     double goal_threshold = 0.7, double collision_radius = 1.5);

/// Splits a log by TrainingEpisode::scenario (first-appearance order) and analyses each.
std::vector<TrainingCurves> analyseTrainingLog(const std::vector<TrainingEpisode>& episodes,
                                               int window = 100, double goal_threshold = 0.7,
                                               double collision_radius = 1.5);

/// Header of the training-log CSV.
inline constexpr const char* kTrainingLogHeader =
    "episode,scenario,goal,collision,evasion,reward,closest_approach";

/// Writes the training-log CSV (header + one row per episode). Throws std::runtime_error when
/// the file cannot be written.
void writeTrainingLogCsv(const std::string& path, const std::vector<TrainingEpisode>& episodes);

/// Reads a training-log CSV written by writeTrainingLogCsv() (or by training). Throws
/// std::invalid_argument naming file:line on a malformed row or a missing column.
std::vector<TrainingEpisode> readTrainingLogCsv(const std::string& path);

}  // namespace utm::xai

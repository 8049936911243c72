// Method (5): 3D trajectories of Hero, Friend and Adversary (data side; the figure is drawn by
// tools/plot_xai.py from trajectory.csv).
#pragma once

#include <string>
#include <vector>

namespace utm::xai {

/// One agent position at one step of one episode.
struct TrajectoryPoint {
  int episode = 0;
  int step = 0;
  std::string agent;  ///< "Hero", "Friend" or "Adversary" (any label without commas)
  double x = 0.0;     ///< m, world frame (x east)
  double y = 0.0;     ///< m (y north)
  double z = 0.0;     ///< m (z up)
};

/// Header of trajectory.csv.
inline constexpr const char* kTrajectoryHeader = "episode,step,agent,x,y,z";

/// Writes trajectory.csv. Throws std::runtime_error if the file cannot be written.
void writeTrajectoryCsv(const std::string& path, const std::vector<TrajectoryPoint>& points);

/// Reads a trajectory CSV; throws std::invalid_argument with file:line on malformed data.
std::vector<TrajectoryPoint> readTrajectoryCsv(const std::string& path);

/// Minimum distance between agents `a` and `b` over the steps of `episode` at which both have a
/// point, m; +inf if they never share a step.
double closestApproach(const std::vector<TrajectoryPoint>& points, int episode,
                       const std::string& a, const std::string& b);

}  // namespace utm::xai

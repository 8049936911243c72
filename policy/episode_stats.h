// Aggregates episode summaries into the rates of the paper's Table I and separation figures.
#pragma once

#include <limits>

#include "policy/episode_runner.h"

namespace utm::policy {

/// Running totals over episodes.
struct EpisodeStats {
  int episodes = 0;
  int goals = 0;
  int collisions = 0;
  int timeouts = 0;
  int adversary_collisions = 0;  ///< collisions with the adversary
  int friend_collisions = 0;     ///< collisions with the friend
  int obstacle_collisions = 0;   ///< collisions with an obstacle
  int evasions = 0;  ///< engaged episodes (adversary within evasion range) without collision
  int engaged = 0;   ///< episodes in which the adversary came within evasion range
  long total_steps = 0;
  long geofence_hits = 0;
  long passes = 0;
  /// Smallest Hero-Adversary / Hero-Friend distance over all episodes [m] (inf: none seen).
  double min_sep_adversary = std::numeric_limits<double>::infinity();
  double min_sep_friend = std::numeric_limits<double>::infinity();
  /// Sum over episodes of each episode's closest Hero-Adversary approach (finite ones) [m].
  double sum_closest_adversary = 0.0;
  int closest_adversary_count = 0;

  /// Adds one episode.
  void add(const EpisodeSummary& e);
  /// Adds every episode of `other` (totals summed, minima combined).
  void merge(const EpisodeStats& other);
  double goalRate() const { return rate(goals); }
  double collisionRate() const { return rate(collisions); }
  double timeoutRate() const { return rate(timeouts); }
  /// Fraction of engaged episodes that ended without collision (0 when none engaged).
  double evasionRate() const { return engaged > 0 ? static_cast<double>(evasions) / engaged : 0.0; }
  double meanSteps() const {
    return episodes > 0 ? static_cast<double>(total_steps) / episodes : 0.0;
  }
  /// min(min_sep_adversary, min_sep_friend) [m].
  double minSeparation() const;

 private:
  double rate(int n) const { return episodes > 0 ? static_cast<double>(n) / episodes : 0.0; }
};

}  // namespace utm::policy

#include "policy/episode_stats.h"

#include <algorithm>
#include <cmath>

namespace utm::policy {

void EpisodeStats::add(const EpisodeSummary& e) {
  ++episodes;
  total_steps += e.steps;
  geofence_hits += e.geofence_hits;
  passes += e.passes;
  switch (e.outcome) {
    case EpisodeStatus::kGoalReached:
      ++goals;
      break;
    case EpisodeStatus::kCollision:
      ++collisions;
      if (e.collision == CollisionKind::kAdversary) ++adversary_collisions;
      if (e.collision == CollisionKind::kFriend) ++friend_collisions;
      if (e.collision == CollisionKind::kObstacle) ++obstacle_collisions;
      break;
    case EpisodeStatus::kTimeout:
    case EpisodeStatus::kRunning:
      ++timeouts;
      break;
  }
  if (e.engaged) {
    ++engaged;
    if (e.outcome != EpisodeStatus::kCollision) ++evasions;
  }
  min_sep_adversary = std::min(min_sep_adversary, e.min_sep_adversary);
  min_sep_friend = std::min(min_sep_friend, e.min_sep_friend);
  if (std::isfinite(e.min_sep_adversary)) {
    sum_closest_adversary += e.min_sep_adversary;
    ++closest_adversary_count;
  }
}

void EpisodeStats::merge(const EpisodeStats& o) {
  episodes += o.episodes;
  goals += o.goals;
  collisions += o.collisions;
  timeouts += o.timeouts;
  adversary_collisions += o.adversary_collisions;
  friend_collisions += o.friend_collisions;
  obstacle_collisions += o.obstacle_collisions;
  evasions += o.evasions;
  engaged += o.engaged;
  total_steps += o.total_steps;
  geofence_hits += o.geofence_hits;
  passes += o.passes;
  min_sep_adversary = std::min(min_sep_adversary, o.min_sep_adversary);
  min_sep_friend = std::min(min_sep_friend, o.min_sep_friend);
  sum_closest_adversary += o.sum_closest_adversary;
  closest_adversary_count += o.closest_adversary_count;
}

double EpisodeStats::minSeparation() const { return std::min(min_sep_adversary, min_sep_friend); }

}  // namespace utm::policy

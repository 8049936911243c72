#include "policy/episode_stats.h"

#include <gtest/gtest.h>

#include <limits>

namespace utm::policy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

EpisodeSummary episode(EpisodeStatus outcome, CollisionKind kind, int steps, double sep_adv,
                       double sep_friend, bool engaged = false, int geofence = 0, int passes = 0) {
  EpisodeSummary e;
  e.outcome = outcome;
  e.collision = kind;
  e.steps = steps;
  e.min_sep_adversary = sep_adv;
  e.min_sep_friend = sep_friend;
  e.engaged = engaged;
  e.geofence_hits = geofence;
  e.passes = passes;
  return e;
}

TEST(EpisodeStatsTest, EmptyStatsAreZero) {
  const EpisodeStats s;
  EXPECT_EQ(s.episodes, 0);
  EXPECT_EQ(s.goalRate(), 0.0);
  EXPECT_EQ(s.collisionRate(), 0.0);
  EXPECT_EQ(s.timeoutRate(), 0.0);
  EXPECT_EQ(s.evasionRate(), 0.0);
  EXPECT_EQ(s.meanSteps(), 0.0);
  EXPECT_EQ(s.minSeparation(), kInf);
}

TEST(EpisodeStatsTest, RatesCountsAndSeparations) {
  EpisodeStats s;
  s.add(episode(EpisodeStatus::kGoalReached, CollisionKind::kNone, 63, 6.0, 3.0, true, 1, 1));
  s.add(episode(EpisodeStatus::kCollision, CollisionKind::kAdversary, 40, 1.2, 3.1, true, 0, 0));
  s.add(episode(EpisodeStatus::kCollision, CollisionKind::kFriend, 30, 9.0, 1.4, false));
  s.add(episode(EpisodeStatus::kCollision, CollisionKind::kObstacle, 20, kInf, 2.5, false, 2));
  s.add(episode(EpisodeStatus::kTimeout, CollisionKind::kNone, 300, 4.5, kInf, true, 0, 3));
  EXPECT_EQ(s.episodes, 5);
  EXPECT_EQ(s.goals, 1);
  EXPECT_EQ(s.collisions, 3);
  EXPECT_EQ(s.timeouts, 1);
  EXPECT_EQ(s.adversary_collisions, 1);
  EXPECT_EQ(s.friend_collisions, 1);
  EXPECT_EQ(s.obstacle_collisions, 1);
  EXPECT_DOUBLE_EQ(s.goalRate(), 0.2);
  EXPECT_DOUBLE_EQ(s.collisionRate(), 0.6);
  EXPECT_DOUBLE_EQ(s.timeoutRate(), 0.2);
  // Engaged: episodes 1, 2, 5; without collision: 1 and 5.
  EXPECT_EQ(s.engaged, 3);
  EXPECT_EQ(s.evasions, 2);
  EXPECT_DOUBLE_EQ(s.evasionRate(), 2.0 / 3.0);
  EXPECT_EQ(s.total_steps, 63 + 40 + 30 + 20 + 300);
  EXPECT_DOUBLE_EQ(s.meanSteps(), 453.0 / 5.0);
  EXPECT_EQ(s.geofence_hits, 3);
  EXPECT_EQ(s.passes, 4);
  EXPECT_EQ(s.min_sep_adversary, 1.2);
  EXPECT_EQ(s.min_sep_friend, 1.4);
  EXPECT_EQ(s.minSeparation(), 1.2);
  // Mean closest approach over the four episodes with an adversary distance.
  EXPECT_EQ(s.closest_adversary_count, 4);
  EXPECT_DOUBLE_EQ(s.sum_closest_adversary, 6.0 + 1.2 + 9.0 + 4.5);
}

TEST(EpisodeStatsTest, MergeEqualsAddingEveryEpisodeToOne) {
  const EpisodeSummary eps[] = {
      episode(EpisodeStatus::kGoalReached, CollisionKind::kNone, 63, 6.0, 3.0, true, 1, 1),
      episode(EpisodeStatus::kCollision, CollisionKind::kAdversary, 40, 1.2, 3.1, true),
      episode(EpisodeStatus::kCollision, CollisionKind::kFriend, 30, 9.0, 1.4),
      episode(EpisodeStatus::kTimeout, CollisionKind::kNone, 300, kInf, kInf, true, 2, 3)};
  EpisodeStats all, first, second;
  for (int k = 0; k < 4; ++k) {
    all.add(eps[k]);
    (k < 2 ? first : second).add(eps[k]);
  }
  first.merge(second);
  EXPECT_EQ(first.episodes, all.episodes);
  EXPECT_EQ(first.goals, all.goals);
  EXPECT_EQ(first.collisions, all.collisions);
  EXPECT_EQ(first.timeouts, all.timeouts);
  EXPECT_EQ(first.adversary_collisions, all.adversary_collisions);
  EXPECT_EQ(first.friend_collisions, all.friend_collisions);
  EXPECT_EQ(first.engaged, all.engaged);
  EXPECT_EQ(first.evasions, all.evasions);
  EXPECT_EQ(first.total_steps, all.total_steps);
  EXPECT_EQ(first.geofence_hits, all.geofence_hits);
  EXPECT_EQ(first.passes, all.passes);
  EXPECT_EQ(first.min_sep_adversary, all.min_sep_adversary);
  EXPECT_EQ(first.min_sep_friend, all.min_sep_friend);
  EXPECT_EQ(first.sum_closest_adversary, all.sum_closest_adversary);
  EXPECT_EQ(first.closest_adversary_count, all.closest_adversary_count);
}

TEST(EpisodeStatsTest, WithoutAdversaryTheSeparationIsTheFriends) {
  EpisodeStats s;
  s.add(episode(EpisodeStatus::kGoalReached, CollisionKind::kNone, 65, kInf, 3.0));
  s.add(episode(EpisodeStatus::kGoalReached, CollisionKind::kNone, 65, kInf, 2.9));
  EXPECT_EQ(s.min_sep_adversary, kInf);
  EXPECT_EQ(s.minSeparation(), 2.9);
  EXPECT_EQ(s.closest_adversary_count, 0);
  EXPECT_DOUBLE_EQ(s.goalRate(), 1.0);
  EXPECT_EQ(s.evasionRate(), 0.0);
}

}  // namespace
}  // namespace utm::policy

#include "tools/experiments/invariants.h"

#include <gtest/gtest.h>

namespace utm::experiments {
namespace {

policy::EpisodeSummary episode(EpisodeStatus outcome, int steps) {
  policy::EpisodeSummary e;
  e.outcome = outcome;
  e.steps = steps;
  return e;
}

TEST(InvariantsTest, Phase1LandingAcceptsOnly63To67StepsAtTheGoal) {
  EXPECT_TRUE(checkPhase1Landing(episode(EpisodeStatus::kGoalReached, 65)).pass);
  EXPECT_TRUE(checkPhase1Landing(episode(EpisodeStatus::kGoalReached, 63)).pass);
  EXPECT_TRUE(checkPhase1Landing(episode(EpisodeStatus::kGoalReached, 67)).pass);
  EXPECT_FALSE(checkPhase1Landing(episode(EpisodeStatus::kGoalReached, 62)).pass);
  EXPECT_FALSE(checkPhase1Landing(episode(EpisodeStatus::kGoalReached, 68)).pass);
  const InvariantCheck c = checkPhase1Landing(episode(EpisodeStatus::kTimeout, 65));
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(c.name, "phase1_landing");
  EXPECT_NE(c.detail.find("goal not reached"), std::string::npos);
}

TEST(InvariantsTest, PartnersClearFailsOnAnyPartnerCollision) {
  EXPECT_TRUE(checkPartnersClear({}).pass);
  const InvariantCheck c = checkPartnersClear({{"mvp", 120, 4, 5}, {"none", 7, 0, 1}});
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(c.name, "partners_clear");
  EXPECT_NE(c.detail.find("2 partner collision(s)"), std::string::npos);
  EXPECT_NE(c.detail.find("mvp slots 4 and 5 at step 120"), std::string::npos);
}

TEST(InvariantsTest, MvpNotWorseFailsWhenMvpCollidesMore) {
  EXPECT_TRUE(checkMvpNotWorse(0, 0).pass);
  EXPECT_TRUE(checkMvpNotWorse(2, 3).pass);
  const InvariantCheck c = checkMvpNotWorse(4, 3);
  EXPECT_FALSE(c.pass);
  EXPECT_EQ(c.name, "mvp_not_worse");
  EXPECT_EQ(c.detail, "collisions: mvp 4 > none 3");
}

}  // namespace
}  // namespace utm::experiments

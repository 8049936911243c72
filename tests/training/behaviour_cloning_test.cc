#include "training/behaviour_cloning.h"

#include <gtest/gtest.h>

#include <string>

#include "policy/checkpoint.h"
#include "utm/ego_observation.h"

namespace utm::training {
namespace {

CloneSpec smallSpec() {
  CloneSpec s;
  s.scenario_file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/robust.pbtxt";
  s.episodes = 6;
  s.epochs = 30;
  s.hidden = {64, 32};
  return s;
}

TEST(BehaviourCloningTest, StudentImitatesTheTeacherAndIsAValidHeroCheckpoint) {
  const CloneResult r = cloneReferenceEvader(smallSpec());
  EXPECT_GT(r.decisions, 100);
  // A small network fitted 30 epochs on its own data agrees with most teacher decisions
  // (chance level is about 1/6; the teacher mostly flies forward, so require well above that).
  EXPECT_GT(r.accuracy, 0.8);
  EXPECT_NO_THROW(policy::validateCheckpoint(r.checkpoint));
  EXPECT_EQ(r.checkpoint.layout, ObservationLayout::kEgo);
  EXPECT_EQ(r.checkpoint.obsDim(), kEgoHeroObsDim);
  EXPECT_EQ(r.checkpoint.features.size(), static_cast<std::size_t>(kEgoHeroObsDim));
  EXPECT_TRUE(r.checkpoint.normalizer.frozen());
}

TEST(BehaviourCloningTest, SameSeedSameWeightsOtherSeedOtherData) {
  const CloneResult a = cloneReferenceEvader(smallSpec());
  const CloneResult b = cloneReferenceEvader(smallSpec());
  EXPECT_EQ(a.decisions, b.decisions);
  EXPECT_TRUE(std::equal(a.checkpoint.policy.params().begin(), a.checkpoint.policy.params().end(),
                         b.checkpoint.policy.params().begin()));
  CloneSpec other = smallSpec();
  other.seed = 2;
  EXPECT_NE(cloneReferenceEvader(other).decisions, a.decisions);
}

TEST(BehaviourCloningTest, RejectsEmptyBudgets) {
  CloneSpec s = smallSpec();
  s.episodes = 0;
  EXPECT_THROW(cloneReferenceEvader(s), std::invalid_argument);
}

}  // namespace
}  // namespace utm::training

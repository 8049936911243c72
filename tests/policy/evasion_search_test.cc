#include "policy/evasion_search.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "policy/reference_evader.h"
#include "tests/policy/head_on_state.h"
#include "tests/utm/test_worlds.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

using utm::policy::testing::headOnState;
using utm::testing::TemplateOptions;
using utm::testing::templateWorld;

int count(const std::array<bool, kNumActions>& keep) {
  int n = 0;
  for (const bool k : keep) n += k;
  return n;
}

TEST(EvasionSearchTest, RejectsParametersOutOfRange) {
  EXPECT_THROW(checkEvasionParams({.depth = 0}), std::invalid_argument);
  EXPECT_THROW(checkEvasionParams({.safety_margin_m = -1.0}), std::invalid_argument);
  EXPECT_NO_THROW(checkEvasionParams({}));
}

TEST(EvasionSearchTest, NearestThreatIsTheFlyingAdversary) {
  const World w = templateWorld(TemplateOptions().noFriend());
  SimState s = headOnState(w);
  EXPECT_EQ(nearestThreat(w, s, 0), 1);
  const World calm = templateWorld(TemplateOptions().noFriend().noAdversary());
  EXPECT_EQ(nearestThreat(calm, resetState(calm, 1), 0), -1);
}

// The set grows with the slack, always holds the best action, and at a slack below a forced
// loss's value it drops the move straight into the attacker.
TEST(EvasionSearchTest, NearBestGrowsWithTheSlackAndKeepsTheBest) {
  const World w = templateWorld(TemplateOptions().noFriend());
  const SimState s = headOnState(w);
  const ReferenceEvaderParams params;
  const int best = EvasionSearch(w, s, 0, 1, params).bestAction();
  std::array<bool, kNumActions> previous{};
  for (const double slack : {0.0, 0.5, 2.0, 10.0, 1e5}) {
    const auto keep = EvasionSearch(w, s, 0, 1, params).nearBest(slack);
    EXPECT_TRUE(keep[best]) << "slack " << slack;
    for (int a = 0; a < kNumActions; ++a) {
      if (previous[a]) EXPECT_TRUE(keep[a]) << "slack " << slack << " action " << a;
    }
    previous = keep;
  }
  EXPECT_FALSE(previous[static_cast<int>(Action::kForwardLevel)]);
  EXPECT_GE(count(previous), 2);
  // Without slack only the actions of the best value remain: fewer than with slack 1e5.
  EXPECT_LT(count(EvasionSearch(w, s, 0, 1, params).nearBest(0.0)), count(previous));
}

// The reference evader flies the search's best action.
TEST(EvasionSearchTest, TheReferenceEvaderFliesTheBestAction) {
  const World w = templateWorld(TemplateOptions().noFriend());
  const SimState s = headOnState(w);
  ReferenceEvader evader;
  Rng rng(1);
  EXPECT_EQ(evader.act(w, s, 0, rng), EvasionSearch(w, s, 0, 1, evader.params()).bestAction());
}

}  // namespace
}  // namespace utm::policy

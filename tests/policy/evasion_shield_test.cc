#include "policy/evasion_shield.h"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <stdexcept>

#include "tests/policy/head_on_state.h"
#include "tests/utm/test_worlds.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

using utm::policy::testing::headOnState;
using utm::testing::TemplateOptions;
using utm::testing::templateWorld;

constexpr int kForward = static_cast<int>(Action::kForwardLevel);

// Logits preferring `first`, then the other actions in index order.
std::array<float, kNumActions> preferring(int first) {
  std::array<float, kNumActions> l{};
  for (int a = 0; a < kNumActions; ++a) l[a] = -static_cast<float>(a);
  l[first] = 10.0f;
  return l;
}

TEST(EvasionShieldTest, RejectsASlackOutOfRange) {
  EXPECT_THROW(checkShieldParams({.slack = -1.0}), std::invalid_argument);
  EXPECT_THROW(checkShieldParams({.slack = std::numeric_limits<double>::quiet_NaN()}),
               std::invalid_argument);
  EXPECT_THROW(checkShieldParams({.search = {.depth = 0}}), std::invalid_argument);
  EXPECT_NO_THROW(checkShieldParams({}));
}

TEST(EvasionShieldTest, WithoutAThreatThePolicyFliesUnchanged) {
  const World w = templateWorld(TemplateOptions().noFriend().noAdversary());
  const SimState s = resetState(w, 1);
  Rng rng(1);
  for (int a = 0; a < kNumActions; ++a) {
    EXPECT_EQ(shieldedAction(w, s, 0, preferring(a), {}, true, rng), a);
  }
}

// Head-on, a policy flying straight into the attacker is overruled by its next preference the
// search keeps; a policy that already leaves the line keeps its action.
TEST(EvasionShieldTest, VetoesTheMoveIntoTheAttackerOnly) {
  const World w = templateWorld(TemplateOptions().noFriend());
  const SimState s = headOnState(w);
  const EvasionShieldParams params{.slack = 2.0};
  const auto keep = EvasionSearch(w, s, 0, 1, params.search).nearBest(params.slack);
  ASSERT_FALSE(keep[kForward]);
  Rng rng(1);
  const int shielded = shieldedAction(w, s, 0, preferring(kForward), params, true, rng);
  EXPECT_NE(shielded, kForward);
  EXPECT_TRUE(keep[shielded]);
  for (int a = 0; a < shielded; ++a) {
    if (a != kForward) EXPECT_FALSE(keep[a]) << "a kept action of higher logit: " << a;
  }
  for (int a = 0; a < kNumActions; ++a) {
    if (keep[a]) EXPECT_EQ(shieldedAction(w, s, 0, preferring(a), params, true, rng), a);
  }
}

// Sampled: only kept actions are ever drawn, and the same stream draws the same actions.
TEST(EvasionShieldTest, SamplesOnlyKeptActionsDeterministically) {
  const World w = templateWorld(TemplateOptions().noFriend());
  const SimState s = headOnState(w);
  const EvasionShieldParams params{.slack = 2.0};
  const auto keep = EvasionSearch(w, s, 0, 1, params.search).nearBest(params.slack);
  const std::array<float, kNumActions> flat{};
  Rng a(5), b(5);
  int distinct = 0;
  std::array<bool, kNumActions> seen{};
  for (int k = 0; k < 200; ++k) {
    const int x = shieldedAction(w, s, 0, flat, params, false, a);
    EXPECT_TRUE(keep[x]) << x;
    EXPECT_EQ(x, shieldedAction(w, s, 0, flat, params, false, b));
    if (!seen[x]) ++distinct;
    seen[x] = true;
  }
  EXPECT_GE(distinct, 2);
}

}  // namespace
}  // namespace utm::policy

#include "policy/clairvoyant_planner.h"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/episode_runner.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "utm/sim_state.h"

namespace utm::policy {
namespace {

World stockWorld(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return scenario::buildWorld(scenario::loadScenario(file), file);
}

// Controllers for the template roles: `hero` for the Hero, the route follower for the Friend,
// `adversary` for the Adversary.
std::vector<Controller*> roles(const World& w, Controller* hero, Controller& friend_flyer,
                               Controller& adversary) {
  std::vector<Controller*> c;
  for (const AgentSpec& a : w.agents) {
    c.push_back(a.role == Role::kHero     ? hero
                : a.role == Role::kFriend ? &friend_flyer
                                          : &adversary);
  }
  return c;
}

// Goal > timeout > collision.
int rank(EpisodeStatus s) {
  return s == EpisodeStatus::kGoalReached ? 2 : s == EpisodeStatus::kTimeout ? 1 : 0;
}

TEST(ClairvoyantPlannerTest, RejectsParametersOutOfRange) {
  EXPECT_THROW(ClairvoyantPlanner(std::vector<Controller*>{}, {.depth = 0}), std::invalid_argument);
  EXPECT_THROW(ClairvoyantPlanner(std::vector<Controller*>{}, {.depth = 4}), std::invalid_argument);
  EXPECT_THROW(ClairvoyantPlanner(std::vector<Controller*>{}, {.macro_steps = 0}),
               std::invalid_argument);
  EXPECT_THROW(ClairvoyantPlanner(std::vector<Controller*>{}, {.macro_steps = 51}),
               std::invalid_argument);
  EXPECT_NO_THROW(ClairvoyantPlanner(std::vector<Controller*>{}, {.depth = 3, .macro_steps = 50}));
  EXPECT_THROW(ClairvoyantPlanner(std::vector<std::vector<Controller*>>{}), std::invalid_argument);
}

// Without an adversary the base policy (the route follower) reaches the goal by itself, so the
// planner flies it action for action.
TEST(ClairvoyantPlannerTest, FliesTheBasePolicyWhereItAlreadyWins) {
  const World w = stockWorld("phase1");
  ASSERT_LT(w.adversary, 0);
  RouteFollower follower;
  ClairvoyantPlanner planner(std::vector<Controller*>(w.size(), &follower));
  std::vector<Controller*> c(w.size(), &follower);
  c[w.hero] = &planner;
  const EpisodeSummary planned = runEpisode(w, c, 3);
  const EpisodeSummary followed = runEpisode(w, std::vector<Controller*>(w.size(), &follower), 3);
  EXPECT_EQ(planned.outcome, EpisodeStatus::kGoalReached);
  EXPECT_EQ(planned.steps, followed.steps);
  EXPECT_EQ(planned.hero_flown, followed.hero_flown);
}

// The rollout property: against the deterministic pursuit, in the paper's Scenario 1, the
// route follower collides in every episode; the planner on the route follower never ends an
// episode worse than its base policy and wins most of them.
TEST(ClairvoyantPlannerTest, NeverEndsWorseThanItsBasePolicyAndBeatsThePursuit) {
  const World w = stockWorld("scenario1");
  ASSERT_GE(w.adversary, 0);
  RouteFollower follower;
  PursuitInterceptor pursuit(0.5);
  const std::vector<Controller*> base = roles(w, &follower, follower, pursuit);
  ClairvoyantPlanner planner(base);
  const std::vector<Controller*> planned = roles(w, &planner, follower, pursuit);
  int goals = 0;
  const int episodes = 6;
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t seed = 100 + k;
    const EpisodeSummary b = runEpisode(w, base, seed);
    const EpisodeSummary p = runEpisode(w, planned, seed);
    EXPECT_EQ(b.outcome, EpisodeStatus::kCollision) << "seed " << seed;
    EXPECT_GE(rank(p.outcome), rank(b.outcome)) << "seed " << seed;
    goals += p.outcome == EpisodeStatus::kGoalReached;
  }
  EXPECT_GE(goals, episodes - 1);
}

// A plan's value is the weighted mean over the models: weight 1 on one model and 0 on the other
// gives exactly that model's values; bad weights are refused.
TEST(ClairvoyantPlannerTest, WeightsSelectTheModelsAPlanIsValuedAgainst) {
  const World w = stockWorld("scenario1");
  ASSERT_GE(w.adversary, 0);
  RouteFollower follower;
  PursuitInterceptor near(0.0), lead(0.5);  // both catch the route follower here
  const std::vector<Controller*> a = roles(w, &follower, follower, near);
  const std::vector<Controller*> b = roles(w, &follower, follower, lead);
  const SimState s = resetState(w, 100);
  Rng rng(7);
  const auto values = [&](std::vector<std::vector<Controller*>> models,
                          std::vector<double> weights) {
    ClairvoyantPlanner p(std::move(models), {}, std::move(weights));
    Rng copy = rng;
    return p.firstActionValues(w, s, w.hero, copy);
  };
  const auto only_a = values({a}, {});
  const auto only_b = values({b}, {});
  ASSERT_TRUE(only_a.searched);
  ASSERT_TRUE(only_b.searched);
  ASSERT_NE(only_a.values, only_b.values);  // else the weights could not show
  EXPECT_EQ(values({a, b}, {1.0, 0.0}).values, only_a.values);
  EXPECT_EQ(values({a, b}, {0.0, 3.0}).values, only_b.values);
  const auto both = values({a, b}, {}).values;
  for (int k = 0; k < kNumActions; ++k) {
    EXPECT_DOUBLE_EQ(both[k], 0.5 * (only_a.values[k] + only_b.values[k])) << k;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& bad :
       {std::vector<double>{1.0}, {1.0, -1.0}, {0.0, 0.0}, {nan, 1.0}}) {
    EXPECT_THROW(ClairvoyantPlanner({a, b}, {}, bad), std::invalid_argument);
  }
}

}  // namespace
}  // namespace utm::policy

#include "policy/reference_evader.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "policy/controller_factory.h"
#include "policy/episode_runner.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tests/utm/test_worlds.h"
#include "utm/actions.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

using utm::testing::TemplateOptions;
using utm::testing::templateWorld;

std::string stockFile(const std::string& name) {
  return std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
}

World stockWorld(const std::string& name) {
  const std::string file = stockFile(name);
  return scenario::buildWorld(scenario::loadScenario(file), file);
}

// Controllers for the template roles: `hero` for the Hero, the route follower for the Friend,
// `adversary` for the Adversary.
std::vector<Controller*> roles(const World& w, Controller& hero, Controller& friend_flyer,
                               Controller& adversary) {
  std::vector<Controller*> c;
  for (const AgentSpec& a : w.agents) {
    c.push_back(a.role == Role::kHero     ? &hero
                : a.role == Role::kFriend ? &friend_flyer
                                          : &adversary);
  }
  return c;
}

TEST(ReferenceEvaderTest, RejectsParametersOutOfRange) {
  EXPECT_THROW(ReferenceEvader({.depth = 0}), std::invalid_argument);
  EXPECT_THROW(ReferenceEvader({.depth = ReferenceEvaderParams::kMaxDepth + 1}),
               std::invalid_argument);
  EXPECT_THROW(ReferenceEvader({.safety_margin_m = 0.0}), std::invalid_argument);
  EXPECT_THROW(ReferenceEvader({.separation_weight = -1.0}), std::invalid_argument);
  EXPECT_NO_THROW(ReferenceEvader({.depth = ReferenceEvaderParams::kMaxDepth}));
}

// (a) Without an adversary it is the route follower: the same action in every state of a whole
// episode (Friend included), and the goal.
TEST(ReferenceEvaderTest, WithoutAdversaryFliesExactlyAsTheRouteFollower) {
  const World w = stockWorld("phase1");
  ASSERT_LT(w.adversary, 0);
  ReferenceEvader evader;
  RouteFollower follower;
  Rng rng(1);
  int states = 0;
  const auto check = [&](const SimState& s) {
    if (s.outcome != EpisodeStatus::kRunning) return;
    ++states;
    for (int i = 0; i < w.size(); ++i) {
      if (!s.flying(i)) continue;
      EXPECT_EQ(evader.act(w, s, i, rng), follower.act(w, s, i, rng)) << "step " << s.step;
    }
  };
  std::vector<Controller*> c(w.size(), &evader);
  const EpisodeSummary e = runEpisode(w, c, 7, check);
  EXPECT_EQ(e.outcome, EpisodeStatus::kGoalReached);
  EXPECT_GT(states, 50);
  std::vector<Controller*> f(w.size(), &follower);
  const EpisodeSummary r = runEpisode(w, f, 7);
  EXPECT_EQ(e.steps, r.steps);
  EXPECT_EQ(e.hero_flown, r.hero_flown);
}

// A state with the Adversary dead ahead on the cruise leg: the evader leaves the line of attack
// instead of flying into it, and never picks a move that ends inside an obstacle.
TEST(ReferenceEvaderTest, LeavesTheLineOfAHeadOnAttack) {
  const World w = templateWorld(TemplateOptions().noFriend());
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(5, 5, 10.5);
  s.waypoint[0] = 1;
  s.heading[0] = Vec3(1, 1, 0).normalized();
  s.pos[1] = Vec3(7.5, 7.5, 10.5);  // 3.5 m ahead on the route
  ReferenceEvader evader;
  Rng rng(1);
  const int a = evader.act(w, s, 0, rng);
  EXPECT_NE(a, static_cast<int>(Action::kForwardLevel));
}

TEST(ReferenceEvaderTest, NeverFliesIntoAnObstacle) {
  // A wall right ahead of the Hero on its cruise leg, the Adversary behind it.
  const World w = templateWorld(TemplateOptions().noFriend().obstacle(
      utm::testing::boxObstacle("wall", Vec3(5.5, 5.0, 0), Vec3(6.5, 6.0, 20))));
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(5, 5.5, 10.5);
  s.waypoint[0] = 1;
  s.heading[0] = Vec3(1, 0, 0);
  s.pos[1] = Vec3(2, 5.5, 10.5);
  ReferenceEvader evader;
  Rng rng(1);
  const int a = evader.act(w, s, 0, rng);
  const ActionFrame frame = makeActionFrame(referenceDirection(w, s, 0), s.heading[0]);
  const Vec3 end = s.pos[0] + actionDisplacement(static_cast<Action>(a), frame, w.sim.move_delta);
  EXPECT_FALSE(segmentHitsObstacle(w, s.pos[0], end)) << "action " << a;
}

// (c) Determinism: the same state gives the same action, the same seed the same episode.
TEST(ReferenceEvaderTest, IsDeterministic) {
  const World w = stockWorld("scenario1");
  ReferenceEvader evader;
  RouteFollower follower;
  PursuitInterceptor pursuit;
  const auto c = roles(w, evader, follower, pursuit);
  std::vector<int> first;
  std::vector<int> second;
  Rng rng(1);
  const auto record = [&](std::vector<int>& out) {
    return [&, &out = out](const SimState& s) {
      if (s.outcome == EpisodeStatus::kRunning) out.push_back(evader.act(w, s, w.hero, rng));
    };
  };
  const EpisodeSummary a = runEpisode(w, c, 11, record(first));
  const EpisodeSummary b = runEpisode(w, c, 11, record(second));
  EXPECT_EQ(first, second);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.min_sep_adversary, b.min_sep_adversary);
  EXPECT_FALSE(first.empty());
}

struct Tally {
  int follower_collisions = 0;  // episodes in which the route follower collides
  int evaded = 0;               // of those, episodes the evader ends without a collision
  int passed = 0;               // of those, episodes in which the evader outlives a first pass
  int evader_goals = 0;
};

// Episodes of `name` (seeds as `utm run --episodes`) against the pursuit interceptor, the Hero
// on the route follower and on the reference evader (the Friend on the route follower).
Tally againstPursuit(const std::string& name, int episodes) {
  const World w = stockWorld(name);
  ReferenceEvader evader;
  RouteFollower follower;
  PursuitInterceptor pursuit;
  const auto with_follower = roles(w, follower, follower, pursuit);
  const auto with_evader = roles(w, evader, follower, pursuit);
  Tally t;
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t seed = deriveSeed(w.seed, k);
    const EpisodeSummary r = runEpisode(w, with_follower, seed);
    const EpisodeSummary e = runEpisode(w, with_evader, seed);
    t.evader_goals += e.outcome == EpisodeStatus::kGoalReached;
    if (r.outcome != EpisodeStatus::kCollision) continue;
    ++t.follower_collisions;
    t.evaded += e.outcome != EpisodeStatus::kCollision;
    t.passed += e.passes >= 1;
  }
  return t;
}

// (b) Against the scripted pursuit on the stock geometry. Scenario 1 (single attack): the evader
// avoids the collision in a clear majority of the episodes in which the route follower collides
// (measured: the follower collides in 50 of 50, the evader in 0 of them, all 50 reach the goal).
// Scenario 2 (persistent): the follower dies in the first encounter, the evader outlives the
// first pass, but the repositioned adversary later catches it in a tail chase (measured: 50 of
// 50 first passes survived, 0 of 50 episodes without a collision; docs/reference-evader.md).
TEST(ReferenceEvaderTest, OutlivesThePursuitWhereTheRouteFollowerCollides) {
  const Tally s1 = againstPursuit("scenario1", 50);
  RecordProperty("scenario1_follower_collisions", s1.follower_collisions);
  RecordProperty("scenario1_evaded", s1.evaded);
  ASSERT_GE(s1.follower_collisions, 25);  // the pursuit does threaten the route
  EXPECT_GE(s1.evaded, 0.8 * s1.follower_collisions);
  EXPECT_GE(s1.evader_goals, 40);

  const Tally s2 = againstPursuit("scenario2", 50);
  RecordProperty("scenario2_follower_collisions", s2.follower_collisions);
  RecordProperty("scenario2_passed", s2.passed);
  RecordProperty("scenario2_evaded", s2.evaded);
  ASSERT_GE(s2.follower_collisions, 25);
  EXPECT_GE(s2.passed, 0.8 * s2.follower_collisions);
}

// (d) The factory refuses the evader on an Adversary (the loader reports it located first).
TEST(ReferenceEvaderTest, FactoryRejectsItOnAnAdversary) {
  scenario::Scenario s = scenario::loadScenario(stockFile("scenario1"));
  const World w = scenario::buildWorld(s, "scenario1");
  s.mutable_agent(w.adversary)->mutable_controller()->mutable_reference_evader();
  try {
    makeControllers(s, w);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'adversary'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("HERO and FRIEND"), std::string::npos) << e.what();
  }
}

TEST(ReferenceEvaderTest, FactoryBuildsItWithTheFileParameters) {
  scenario::Scenario s = scenario::loadScenario(stockFile("scenario1"));
  const World w = scenario::buildWorld(s, "scenario1");
  scenario::ReferenceEvader* e =
      s.mutable_agent(w.hero)->mutable_controller()->mutable_reference_evader();
  e->set_depth(2);
  e->set_safety_margin_m(3.0);
  const auto owned = makeControllers(s, w);
  const auto* evader = dynamic_cast<const ReferenceEvader*>(owned[w.hero].get());
  ASSERT_NE(evader, nullptr);
  EXPECT_EQ(evader->params().depth, 2);
  EXPECT_EQ(evader->params().safety_margin_m, 3.0);
  EXPECT_EQ(evader->params().separation_weight, 0.5);  // the schema default
  e->set_depth(9);
  EXPECT_THROW(makeControllers(s, w), std::runtime_error);
}

}  // namespace
}  // namespace utm::policy

#include "training/corridor_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "policy/checkpoint.h"
#include "policy/mvp_controller.h"
#include "scenarios/corridor_builder.h"
#include "scenarios/corridor_loader.h"
#include "tests/utm/fleet_worlds.h"
#include "utm/feature_schema.h"

namespace utm::training {
namespace {

using utm::testing::addCruiser;
using utm::testing::emptyFleet;

policy::Actor shippedHero() {
  const policy::Checkpoint ck =
      policy::loadCheckpoint(std::string(UTM_SOURCE_DIR) + "/policy/paper/hero_scenario2.ckpt");
  return policy::Actor(ck.policy, ck.normalizer);
}

std::shared_ptr<const std::vector<Fleet>> pool(Fleet f) {
  f.validate();
  return std::make_shared<const std::vector<Fleet>>(std::vector<Fleet>{std::move(f)});
}

struct Episode {
  double total_reward = 0.0;
  std::vector<float> rewards;
  EpisodeInfo info;
  int steps = 0;
};

// Flies the learner with the route follower (the "none" controller's action).
Episode flyRouteFollower(CorridorEnv& env, std::uint64_t seed) {
  Episode e;
  std::vector<float> obs(kHeroObsDim);
  env.reset(seed, obs);
  for (int k = 0; k < 5000; ++k) {
    const int a =
        policy::routeFollowAction(env.sim().fleet().world, env.sim().state(), env.learner());
    const StepResult r = env.step(a, obs);
    e.total_reward += r.reward;
    e.rewards.push_back(r.reward);
    ++e.steps;
    if (r.terminated || r.truncated) break;
  }
  e.info = env.episodeInfo();
  return e;
}

// Alone in the corridor: the rewards telescope to the route length + the goal bonus - the step
// penalties.
TEST(CorridorEnvTest, LandingPaysRouteLengthPlusGoalMinusStepPenalties) {
  Fleet f = emptyFleet();
  addCruiser(f, "solo", FlightKind::kCooperative, Vec3(-60, 0, 20), Vec3(60, 0, 20));
  CorridorEnv env(pool(f), shippedHero());
  const Episode e = flyRouteFollower(env, 3);
  EXPECT_EQ(env.learner(), 0);
  ASSERT_EQ(e.info.outcome, static_cast<int>(EpisodeStatus::kGoalReached));
  const CorridorRewards r;
  EXPECT_NEAR(e.total_reward, 120.0 * r.progress_per_m + r.goal - r.step_penalty * e.steps, 1e-3);
  EXPECT_EQ(e.info.values.at("engaged"), 0.0);
  EXPECT_EQ(e.info.values.at("steps"), e.steps);
}

// Head-on with a non-cooperative drone at the same level: the route follower collides; the
// last step carries the collision penalty and the shaping was paid on the way in.
TEST(CorridorEnvTest, CrashEndsTheEpisodeWithTheCollisionPenalty) {
  Fleet f = emptyFleet();
  addCruiser(f, "learner", FlightKind::kCooperative, Vec3(-40, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "intruder", FlightKind::kNonCooperative, Vec3(40, 0, 20), Vec3(-100, 0, 20));
  CorridorEnv env(pool(f), shippedHero());
  const Episode e = flyRouteFollower(env, 1);
  ASSERT_EQ(e.info.outcome, static_cast<int>(EpisodeStatus::kCollision));
  const CorridorRewards r;
  EXPECT_LT(e.rewards.back(), r.collision + 1.0);
  EXPECT_LT(e.info.values.at("min_sep_adversary"), f.world.sim.collision_radius);
  EXPECT_EQ(e.info.values.at("engaged"), 1.0);
  // Shaping: the step before the crash, the intruder was within the shaping range.
  ASSERT_GE(e.rewards.size(), 2u);
  EXPECT_LT(e.rewards[e.rewards.size() - 2], r.progress_per_m * f.world.sim.move_delta);
}

// A generated corridor pool: the seed fixes the fleet, the learner and every step.
TEST(CorridorEnvTest, SameSeedSameEpisodeAndSeedsSpreadOverLearners) {
  const std::string file =
      std::string(UTM_SOURCE_DIR) + "/scenarios/regression/corridor_04_f8.corridor.pbtxt";
  const scenario::CorridorScenario c = scenario::loadCorridor(file);
  scenario::CorridorOptions o;
  o.flights = 8;
  auto fleets = std::make_shared<const std::vector<Fleet>>(
      std::vector<Fleet>{scenario::buildCorridorFleet(c, 1, o, file)});
  const policy::Actor hero = shippedHero();
  CorridorEnv a(fleets, hero), b(fleets, hero);
  policy::Actor actor = hero;
  for (const std::uint64_t seed : {5u, 6u}) {
    std::vector<float> oa(kHeroObsDim), ob(kHeroObsDim);
    a.reset(seed, oa);
    b.reset(seed, ob);
    ASSERT_EQ(a.learner(), b.learner());
    ASSERT_EQ(fleets->front().kind[a.learner()], FlightKind::kCooperative);
    for (int k = 0; k < 300; ++k) {
      ASSERT_EQ(oa, ob) << k;
      for (const float x : oa) ASSERT_TRUE(std::isfinite(x));
      const int act = actor.greedy(oa);
      const StepResult ra = a.step(act, oa), rb = b.step(act, ob);
      ASSERT_EQ(ra.reward, rb.reward);
      ASSERT_EQ(ra.terminated, rb.terminated);
      if (ra.terminated || ra.truncated) break;
    }
  }
  std::set<int> learners;
  std::vector<float> obs(kHeroObsDim);
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    a.reset(seed, obs);
    learners.insert(a.learner());
  }
  EXPECT_GE(learners.size(), 3u);
}

// A cooperative flight that departs into another drone crashes before its first decision: it
// is never the learner.
TEST(CorridorEnvTest, RedrawsALearnerThatCrashesAtTakeOff) {
  Fleet f = emptyFleet();
  addCruiser(f, "doomed", FlightKind::kCooperative, Vec3(0, 0, 20), Vec3(-100, 0, 20));
  addCruiser(f, "blocker", FlightKind::kNonCooperative, Vec3(0, 0, 20), Vec3(100, 0, 20));
  addCruiser(f, "fine", FlightKind::kCooperative, Vec3(0, 60, 20), Vec3(100, 60, 20));
  CorridorEnv env(pool(f), shippedHero());
  std::vector<float> obs(kHeroObsDim);
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    env.reset(seed, obs);
    EXPECT_EQ(env.learner(), 2) << seed;
    EXPECT_TRUE(env.sim().state().flying(2));
  }
}

TEST(CorridorEnvTest, RejectsPoolsWithoutCooperativeFlights) {
  EXPECT_THROW(CorridorEnv(std::make_shared<const std::vector<Fleet>>(), shippedHero()),
               std::invalid_argument);
  Fleet f = emptyFleet();
  addCruiser(f, "nc", FlightKind::kNonCooperative, Vec3(-60, 0, 20), Vec3(60, 0, 20));
  EXPECT_THROW(CorridorEnv(pool(f), shippedHero()), std::invalid_argument);
}

}  // namespace
}  // namespace utm::training

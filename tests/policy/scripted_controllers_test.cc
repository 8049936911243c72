#include "policy/scripted_controllers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "policy/episode_runner.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tests/utm/test_worlds.h"
#include "utm/step.h"

namespace utm::policy {
namespace {

using utm::testing::TemplateOptions;
using utm::testing::templateWorld;

World stockWorld(const std::string& name) {
  const std::string file = std::string(UTM_SOURCE_DIR) + "/scenarios/stock/" + name + ".pbtxt";
  return scenario::buildWorld(scenario::loadScenario(file), file);
}

struct Trace {
  std::vector<SimState> states;  // after reset, then after every step
};

Trace fly(const World& w, std::vector<Controller*> controllers, std::uint64_t seed,
          EpisodeSummary* summary = nullptr) {
  Trace t;
  const EpisodeSummary s =
      runEpisode(w, controllers, seed, [&](const SimState& st) { t.states.push_back(st); });
  if (summary != nullptr) *summary = s;
  return t;
}

TEST(ClosestActionTest, PicksTheMoveEndingNearestTheTarget) {
  const World w = templateWorld(TemplateOptions().noFriend().noAdversary());
  SimState s = resetState(w, 1);
  // On the takeoff leg (reference straight up): the takeoff top is reached by climbing.
  EXPECT_EQ(closestAction(w, s, 0, Vec3(0, 0, 10.5)), 0);
  // Cruise along the diagonal: ahead -> level, behind -> backward, to the left -> strafe-left.
  s.pos[0] = Vec3(5, 5, 10.5);
  s.waypoint[0] = 1;
  EXPECT_EQ(closestAction(w, s, 0, Vec3(20.3, 20.3, 10.5)), 1);
  EXPECT_EQ(closestAction(w, s, 0, Vec3(0, 0, 10.5)), 5);
  EXPECT_EQ(closestAction(w, s, 0, Vec3(0, 10, 10.5)), 3);
  EXPECT_EQ(closestAction(w, s, 0, Vec3(10, 0, 10.5)), 4);
  EXPECT_EQ(closestAction(w, s, 0, Vec3(10, 10, 20)), 0);
  EXPECT_EQ(closestAction(w, s, 0, Vec3(10, 10, 0)), 2);
}

TEST(ClosestActionTest, TiesGoToTheLowestIndex) {
  const World w = templateWorld(TemplateOptions().noFriend().noAdversary());
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(5, 5, 10.5);
  s.waypoint[0] = 1;
  // The current position: every move ends exactly delta away.
  EXPECT_EQ(closestAction(w, s, 0, s.pos[0]), 0);
}

TEST(RouteFollowerTest, TemplateClimbsVerticallyInFourteenSteps) {
  const World w = templateWorld(TemplateOptions().noAdversary());
  RouteFollower follower;
  std::vector<Controller*> c = {&follower, &follower};
  const Trace t = fly(w, c, 1);
  ASSERT_GT(t.states.size(), 15u);
  for (int k = 1; k <= 14; ++k) {
    const SimState& s = t.states[k];
    EXPECT_NEAR(s.pos[0].x(), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(s.pos[0].y(), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(s.pos[0].z(), 0.75 * k, 1e-9) << "step " << k;
  }
  EXPECT_EQ(t.states[14].waypoint[0], 1);
  // Step 15 is the first cruise step: level along the diagonal.
  EXPECT_NEAR(t.states[15].pos[0].z(), 10.5, 1e-9);
  EXPECT_NEAR(t.states[15].pos[0].x(), 0.75 / std::sqrt(2.0), 1e-9);
}

// The stock phase 1 scenario without its start jitter: the paper's exact template flight.
TEST(RouteFollowerTest, StockPhase1WithoutJitterFliesThePapersRoute) {
  World w = stockWorld("phase1");
  ASSERT_EQ(w.size(), 2);
  ASSERT_EQ(w.hero, 0);
  ASSERT_EQ(w.friend_, 1);
  w.start_jitter = 0.0;
  RouteFollower follower;
  EpisodeSummary sum;
  const Trace t = fly(w, {&follower, &follower}, w.seed, &sum);
  EXPECT_EQ(sum.outcome, EpisodeStatus::kGoalReached);
  // Paper: about 63 steps (climb 1-14, cruise, land 51-63). Hand count: 14 climbs, 38 level
  // steps of 0.75 m over the 28.71 m diagonal (the last 0.21 m is within delta/2), then 13
  // descents until 0.75 m above the goal: 65.
  EXPECT_EQ(sum.steps, 65);
  EXPECT_EQ(sum.geofence_hits, 0);
  // Vertical climb to the 10.5 m cruise altitude in the first 14 steps.
  for (int k = 1; k <= 14; ++k) {
    EXPECT_NEAR(t.states[k].pos[0].head<2>().norm(), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(t.states[k].pos[0].z(), 0.75 * k, 1e-9) << "step " << k;
  }
  // The Friend flies the same route 3 m to the side, in lockstep.
  for (const SimState& s : t.states) {
    if (s.flying(0) && s.flying(1)) {
      EXPECT_NEAR((s.pos[1] - s.pos[0]).norm(), 3.0, 1e-9);
    }
  }
  EXPECT_NEAR(sum.min_sep_friend, 3.0, 1e-9);
  // Flown: 14 + 38 + 13 moves of 0.75 m.
  EXPECT_NEAR(sum.hero_flown, 65 * 0.75, 1e-9);
}

// The stock phase 1 scenario as shipped (its start jitter, if any, included).
TEST(RouteFollowerTest, StockPhase1HeroReachesItsGoal) {
  const World w = stockWorld("phase1");
  ASSERT_EQ(w.size(), 2);
  RouteFollower follower;
  EpisodeSummary sum;
  const Trace t = fly(w, {&follower, &follower}, w.seed, &sum);
  EXPECT_EQ(sum.outcome, EpisodeStatus::kGoalReached);
  EXPECT_GE(sum.steps, 60);
  EXPECT_LE(sum.steps, 70);
  EXPECT_EQ(sum.geofence_hits, 0);
  EXPECT_EQ(sum.hero_geofence_hits, 0);
  // Climb: from the (possibly jittered) start p0 straight along the leg to the takeoff top T
  // (elevation > 45 deg, so forward-climb follows the leg): p_k = p0 + 0.75 k (T - p0)/|T - p0|,
  // reaching T within delta/2 at step 14.
  const Vec3 p0 = t.states[0].pos[0];
  const Vec3 top = w.agents[0].route[0];
  EXPECT_NEAR(top.z(), 10.5, 1e-12);
  EXPECT_LE((p0 - w.agents[0].start).head<2>().cwiseAbs().maxCoeff(), w.start_jitter + 1e-12);
  const Vec3 dir = (top - p0).normalized();
  for (int k = 1; k <= 14; ++k) {
    const Vec3 want = p0 + 0.75 * k * dir;
    EXPECT_NEAR((t.states[k].pos[0] - want).norm(), 0.0, 1e-9) << "step " << k;
  }
  EXPECT_LE((t.states[14].pos[0] - top).norm(), 0.375);
  EXPECT_EQ(t.states[14].waypoint[0], 1);
  // Never leaves the airspace; the Friend stays about 3 m away.
  for (const SimState& s : t.states) {
    EXPECT_TRUE(w.airspace.contains(s.pos[0]));
    EXPECT_EQ(s.geofence_hits[0], 0);
  }
  const double jitter_slack = 2.0 * std::sqrt(2.0) * w.start_jitter + 1e-9;
  EXPECT_NEAR(sum.min_sep_friend, 3.0, jitter_slack);
  EXPECT_GT(sum.min_sep_friend, w.sim.collision_radius);
  EXPECT_EQ(t.states.back().status[0], AgentStatus::kLanded);
  EXPECT_LE((t.states.back().pos[0] - w.agents[0].goal).norm(), w.sim.goal_radius);
}

TEST(PursuitInterceptorTest, StockPhase2InterceptorHitsTheHero) {
  const World w = stockWorld("phase2");
  ASSERT_EQ(w.adversary, 2);
  RouteFollower follower;
  PursuitInterceptor pursuit(0.5);
  EpisodeSummary sum;
  const Trace t = fly(w, {&follower, &follower, &pursuit}, w.seed, &sum);
  EXPECT_EQ(sum.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(sum.collision, CollisionKind::kAdversary);
  EXPECT_LT(sum.min_sep_adversary, w.sim.collision_radius);
  EXPECT_TRUE(sum.engaged);
  EXPECT_LT(sum.steps, 60);
}

TEST(PursuitInterceptorTest, LeadTimeAimsAhead) {
  World w = templateWorld(TemplateOptions().noFriend());
  ASSERT_EQ(w.adversary, 1);
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(0, 0, 10.5);
  s.vel[0] = Vec3(0, 75, 0);  // exaggerated so the lead point is far to the side
  s.pos[1] = Vec3(10, 0, 10.5);
  Rng rng(1);
  // Reference -x; left = -y. Pure pursuit: target (0,0,10.5) -> level.
  PursuitInterceptor pure(0.0);
  EXPECT_EQ(pure.act(w, s, 1, rng), 1);
  // Lead 1 s: target (0, 75, 10.5): strafe-right (+y) ends 74.9 m away, level 75.6 m.
  PursuitInterceptor lead(1.0);
  EXPECT_EQ(lead.act(w, s, 1, rng), 4);
}

TEST(PursuitInterceptorTest, HeadsForTheTargetZoneWithoutAHero) {
  const World w = templateWorld(TemplateOptions().noFriend());
  SimState s = resetState(w, 1);
  s.status[0] = AgentStatus::kCrashed;
  Rng rng(1);
  PursuitInterceptor pursuit;
  // From (20, 0, 10) the zone (10, 10, 10) is straight ahead of the zone reference.
  EXPECT_EQ(pursuit.act(w, s, 1, rng), 1);
  s.pos[1] = Vec3(10, 10, 18);  // above the zone: reference straight down
  const int a = pursuit.act(w, s, 1, rng);
  EXPECT_EQ(a, 2) << "forward-descend is straight down on a vertical reference";
}

}  // namespace
}  // namespace utm::policy

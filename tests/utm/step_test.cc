#include "utm/step.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "tests/utm/test_worlds.h"
#include "utm/actions.h"
#include "utm/rng.h"

namespace utm {
namespace {

using testing::adversaryAgent;
using testing::boxObstacle;
using testing::straightRouteAgent;
using testing::templateWorld;
using testing::worldWith;

constexpr double kTol = 1e-12;
constexpr double kInvSqrt2 = 1.0 / std::numbers::sqrt2;

void expectVec(const Vec3& got, const Vec3& want, double tol = kTol) {
  EXPECT_NEAR((got - want).norm(), 0.0, tol) << got.transpose() << " vs " << want.transpose();
}

// Hero along +x: (0,0,0) -> (0,0,10.5) -> (20,0,10.5) -> (20,0,0). With kWithFriend a Friend
// on the same route shifted to y = friend_y; with kWithAdversary an Adversary at (20, 0, 10).
// Indices: Hero 0, then Friend, then Adversary.
constexpr int kWithFriend = 1;
constexpr int kWithAdversary = 2;

World lineWorld(int extras = 0, double friend_y = 3.0, std::vector<Obstacle> obstacles = {}) {
  std::vector<AgentSpec> agents;
  agents.push_back(straightRouteAgent("hero", Role::kHero, Vec3(0, 0, 0), Vec3(20, 0, 0)));
  if (extras & kWithFriend) {
    agents.push_back(
        straightRouteAgent("friend", Role::kFriend, Vec3(0, friend_y, 0), Vec3(20, friend_y, 0)));
  }
  if (extras & kWithAdversary) agents.push_back(adversaryAgent("adversary", Vec3(20, 0, 10)));
  return worldWith(std::move(agents), std::move(obstacles));
}

// Puts drone i at p on its cruise leg (waypoint 1), heading +x, at rest.
void cruiseAt(SimState& s, int i, const Vec3& p) {
  s.pos[i] = p;
  s.vel[i] = Vec3::Zero();
  s.heading[i] = Vec3::UnitX();
  s.waypoint[i] = 1;
}

StepEvents stepWith(const World& w, SimState& s, std::vector<int> actions) {
  return step(w, s, actions);
}

// ---------------------------------------------------------------- reference directions

TEST(StepTest, ReferenceDirections) {
  World w = lineWorld(kWithFriend | kWithAdversary);
  SimState s = resetState(w, 1);
  // Hero/Friend: toward the next waypoint.
  expectVec(referenceDirection(w, s, 0), Vec3(0, 0, 10.5));
  s.pos[1] = Vec3(5, 3, 10.5);
  s.waypoint[1] = 1;
  expectVec(referenceDirection(w, s, 1), Vec3(15, 0, 0));
  // Adversary: toward the Hero, and toward the target zone once the Hero is gone.
  expectVec(referenceDirection(w, s, 2), Vec3(-20, 0, -10));
  s.status[0] = AgentStatus::kCrashed;
  expectVec(referenceDirection(w, s, 2), Vec3(10, 10, 10) - Vec3(20, 0, 10));
}

TEST(StepTest, AnAdversaryWithATargetFacesItsTargetNotTheHero) {
  World w = lineWorld(kWithFriend | kWithAdversary);
  EXPECT_EQ(w.adversaryTarget(2), w.hero);  // template: no target set -> the Hero
  w.agents[2].target = 1;                   // chase the Friend instead
  EXPECT_EQ(w.adversaryTarget(2), 1);
  SimState s = resetState(w, 1);
  expectVec(s.heading[2], Vec3(-20, 3, 0).normalized());  // reset heading faces the target
  expectVec(referenceDirection(w, s, 2), Vec3(-20, 3, -10));
  // Its target gone: an adversary with a route faces its next route point, else the zone.
  s.status[1] = AgentStatus::kLanded;
  expectVec(referenceDirection(w, s, 2), Vec3(10, 10, 10) - Vec3(20, 0, 10));
  w.agents[2].route = {Vec3(20, 10, 10)};
  expectVec(referenceDirection(w, s, 2), Vec3(0, 10, 0));
}

// ---------------------------------------------------------------- moves and geofence

TEST(StepTest, MoveUpdatesVelocityFlownHeadingAndTime) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  const StepEvents ev = stepWith(w, s, {3});  // strafe-left: +y
  expectVec(s.pos[0], Vec3(5, 0.75, 10.5));
  expectVec(s.vel[0], Vec3(0, 7.5, 0));  // 0.75 m / 0.1 s
  EXPECT_NEAR(s.flown[0], 0.75, kTol);
  expectVec(s.heading[0], Vec3(0, 1, 0));
  EXPECT_EQ(s.step, 1);
  EXPECT_DOUBLE_EQ(s.time, 0.1);
  EXPECT_EQ(ev.geofence_hits, 0);
  EXPECT_EQ(s.geofence_hits[0], 0);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
}

// moveDisplacements gives the moves step() makes: every action lands where it says.
TEST(StepTest, MoveDisplacementsAreTheMovesStepMakes) {
  const World w = lineWorld();
  for (int a = 0; a < kNumActions; ++a) {
    SimState s = resetState(w, 1);
    cruiseAt(s, 0, Vec3(5, 0, 10.5));
    const Vec3 expected = s.pos[0] + moveDisplacements(w, s, 0)[a];
    stepWith(w, s, {a});
    expectVec(s.pos[0], expected);
  }
}

TEST(StepTest, ClimbOnlyKeepsTheHeading) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  s.heading[0] = Vec3(0, -1, 0);
  stepWith(w, s, {0});  // straight up on the takeoff leg
  expectVec(s.pos[0], Vec3(0, 0, 0.75));
  expectVec(s.heading[0], Vec3(0, -1, 0));
}

TEST(StepTest, DescendingIntoTheGroundIsClampedAndCounted) {
  // Template Hero at (0,0,0) on the takeoff leg: forward-descend = 45 deg down along the
  // diagonal heading, (0.375, 0.375, -0.5303); the ground clamps z to 0.
  World w = templateWorld(testing::TemplateOptions().noFriend().noAdversary());
  SimState s = resetState(w, 1);
  const StepEvents ev = stepWith(w, s, {2});
  expectVec(s.pos[0], Vec3(0.375, 0.375, 0));
  EXPECT_EQ(s.geofence_hits[0], 1);
  EXPECT_EQ(ev.geofence_hits, 1);
  expectVec(s.vel[0], Vec3(3.75, 3.75, 0));
  EXPECT_NEAR(s.flown[0], 0.375 * std::numbers::sqrt2, kTol);
  EXPECT_TRUE(w.airspace.contains(s.pos[0]));
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning) << "leaving is clamped, not terminal";
  EXPECT_TRUE(s.flying(0));
}

TEST(StepTest, BoundaryClampKeepsTheDroneInsideAndCountsEveryClampedStep) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(29.6, 0, 10.5));  // past waypoint (20,0,10.5): reference is -x
  s.waypoint[0] = 1;
  stepWith(w, s, {5});  // backward = +x: 30.35 -> clamped to 30
  expectVec(s.pos[0], Vec3(30, 0, 10.5));
  expectVec(s.vel[0], Vec3(4, 0, 0));
  EXPECT_NEAR(s.flown[0], 0.4, 1e-12);
  EXPECT_EQ(s.geofence_hits[0], 1);
  stepWith(w, s, {5});  // pushes against the wall again: no motion, another hit
  expectVec(s.pos[0], Vec3(30, 0, 10.5));
  expectVec(s.vel[0], Vec3::Zero());
  EXPECT_EQ(s.geofence_hits[0], 2);
  stepWith(w, s, {1});  // forward (-x) is free
  expectVec(s.pos[0], Vec3(29.25, 0, 10.5));
  EXPECT_EQ(s.geofence_hits[0], 2);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
}

TEST(StepTest, OutOfRangeActionsCountAsForwardLevel) {
  World w = lineWorld(kWithFriend | kWithAdversary);
  SimState ref = resetState(w, 1);
  cruiseAt(ref, 0, Vec3(5, 0, 10.5));
  SimState a = ref, b = ref, c = ref;
  stepWith(w, ref, {1, 1, 1});
  stepWith(w, a, {7, -1, 6});
  stepWith(w, b, {});  // missing entries too
  stepWith(w, c, {1});
  for (int i = 0; i < w.size(); ++i) {
    EXPECT_EQ(a.pos[i], ref.pos[i]) << i;
    EXPECT_EQ(b.pos[i], ref.pos[i]) << i;
    EXPECT_EQ(c.pos[i], ref.pos[i]) << i;
  }
  expectVec(ref.pos[0], Vec3(5.75, 0, 10.5));
}

// ---------------------------------------------------------------- obstacles

TEST(StepTest, EnteringABoxCrashesTheHero) {
  World w = lineWorld(0, 0, {boxObstacle("b", Vec3(2, -1, 0), Vec3(4, 1, 15))});
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(1.5, 0, 10.5));
  stepWith(w, s, {1});  // -> (2.25, 0, 10.5), inside the box
  EXPECT_EQ(s.status[0], AgentStatus::kCrashed);
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision, CollisionKind::kObstacle);
  EXPECT_EQ(s.collision_step, 1);
}

TEST(StepTest, FlyingOverABoxIsFine) {
  World w = lineWorld(0, 0, {boxObstacle("b", Vec3(2, -1, 0), Vec3(4, 1, 10))});
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(1.5, 0, 10.5));
  for (int k = 0; k < 4; ++k) stepWith(w, s, {1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  expectVec(s.pos[0], Vec3(4.5, 0, 10.5));
}

TEST(StepTest, AnAdversaryEnteringABoxCrashesButTheEpisodeGoesOn) {
  World w = lineWorld(kWithAdversary, 0, {boxObstacle("b", Vec3(8, -1, 0), Vec3(9.6, 1, 15))});
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(1, 0, 10.5));
  s.pos[1] = Vec3(10, 0, 10.5);
  stepWith(w, s, {1, 1});  // adversary toward the Hero (-x) -> (9.25, 0, 10.5): inside
  EXPECT_EQ(s.status[1], AgentStatus::kCrashed);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  EXPECT_TRUE(s.flying(0));
  const Vec3 wreck = s.pos[1];
  stepWith(w, s, {1, 1});
  EXPECT_EQ(s.pos[1], wreck) << "crashed drones do not move";
}

// ---------------------------------------------------------------- drone collisions

TEST(StepTest, HeroAdversaryInsideTheRadiusCollide) {
  World w = lineWorld(kWithAdversary);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(7, 0, 10.5);
  stepWith(w, s, {1, 1});  // Hero -> 5.75; adversary toward the moved Hero -> 6.25
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision, CollisionKind::kAdversary);
  EXPECT_EQ(s.collision_step, 1);
  EXPECT_EQ(s.status[0], AgentStatus::kCrashed);
  EXPECT_EQ(s.status[1], AgentStatus::kCrashed);
  EXPECT_NEAR(s.min_sep_adversary, 0.5, kTol);
}

TEST(StepTest, HeroAdversaryExactlyAtTheRadiusDoNotCollide) {
  World w = lineWorld(kWithAdversary);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(6.5, 0, 10.5);
  stepWith(w, s, {1, 5});  // Hero -> 5.75; adversary backward (+x) -> 7.25: exactly 1.5 m
  EXPECT_EQ((s.pos[1] - s.pos[0]).norm(), 1.5);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  EXPECT_EQ(s.min_sep_adversary, 1.5);
  // 1 cm closer is a collision.
  SimState t = resetState(w, 1);
  cruiseAt(t, 0, Vec3(5, 0, 10.5));
  t.pos[1] = Vec3(6.49, 0, 10.5);
  stepWith(w, t, {1, 5});
  EXPECT_EQ(t.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(t.collision, CollisionKind::kAdversary);
}

TEST(StepTest, HeroFriendInsideTheRadiusCollide) {
  World w = lineWorld(kWithFriend, 1.0);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  cruiseAt(s, 1, Vec3(5, 1, 10.5));
  stepWith(w, s, {1, 1});  // side by side 1 m apart
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision, CollisionKind::kFriend);
  EXPECT_EQ(s.collision_step, 1);
  EXPECT_EQ(s.status[1], AgentStatus::kCrashed);
  EXPECT_NEAR(s.min_sep_friend, 1.0, kTol);
}

TEST(StepTest, HeroFriendExactlyAtTheRadiusDoNotCollide) {
  World w = lineWorld(kWithFriend, 1.5);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  cruiseAt(s, 1, Vec3(5, 1.5, 10.5));
  stepWith(w, s, {1, 1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  EXPECT_EQ(s.min_sep_friend, 1.5);
  EXPECT_EQ(s.min_sep_adversary, std::numeric_limits<double>::infinity());
}

TEST(StepTest, CollisionIsDetectedAfterTheCollisionStep) {
  // The collision step counter is 1-based like SimState::step after the step.
  World w = lineWorld(kWithAdversary);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(11, 0, 10.5);  // 6 m: closes 1.5 m per step -> 4.5, 3, 1.5, 0
  for (int k = 0; k < 3; ++k) stepWith(w, s, {1, 1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  EXPECT_NEAR(s.min_sep_adversary, 1.5, 1e-9);
  stepWith(w, s, {1, 1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision_step, 4);
  EXPECT_EQ(s.step, 4);
}

// ---------------------------------------------------------------- goal, timeout, no-op

TEST(StepTest, GoalReachedWithinTheGoalRadius) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(20, 0, 1.2);
  s.waypoint[0] = 2;
  stepWith(w, s, {2});  // landing leg: straight down -> z = 0.45, 0.45 m from the goal
  expectVec(s.pos[0], Vec3(20, 0, 0.45));
  EXPECT_EQ(s.outcome, EpisodeStatus::kGoalReached);
  EXPECT_EQ(s.status[0], AgentStatus::kLanded);
  EXPECT_EQ(s.collision, CollisionKind::kNone);
}

TEST(StepTest, GoalNotReachedOutsideTheGoalRadius) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(20, 0, 1.8);
  s.waypoint[0] = 2;
  stepWith(w, s, {2});  // z = 1.05 > 1 m
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  stepWith(w, s, {2});  // z = 0.3
  EXPECT_EQ(s.outcome, EpisodeStatus::kGoalReached);
  EXPECT_EQ(s.step, 2);
}

TEST(StepTest, TimeoutAtMaxSteps) {
  World w = lineWorld();
  w.sim.max_steps = 3;
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  stepWith(w, s, {1});
  stepWith(w, s, {1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  stepWith(w, s, {1});
  EXPECT_EQ(s.outcome, EpisodeStatus::kTimeout);
  EXPECT_EQ(s.step, 3);
  EXPECT_DOUBLE_EQ(s.time, 3 * 0.1);
  EXPECT_TRUE(s.flying(0));
}

TEST(StepTest, GoalOnTheLastAllowedStepBeatsTheTimeout) {
  World w = lineWorld();
  w.sim.max_steps = 1;
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(20, 0, 1.2);
  s.waypoint[0] = 2;
  stepWith(w, s, {2});
  EXPECT_EQ(s.outcome, EpisodeStatus::kGoalReached);
}

TEST(StepTest, NothingHappensAfterTheEpisodeEnded) {
  World w = lineWorld(kWithAdversary);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(7, 0, 10.5);
  stepWith(w, s, {1, 1});
  ASSERT_EQ(s.outcome, EpisodeStatus::kCollision);
  const SimState before = s;
  const StepEvents ev = stepWith(w, s, {1, 1});
  EXPECT_EQ(s.step, before.step);
  EXPECT_EQ(s.time, before.time);
  EXPECT_EQ(s.pos, before.pos);
  EXPECT_EQ(s.vel, before.vel);
  EXPECT_EQ(s.status, before.status);
  EXPECT_EQ(s.outcome, before.outcome);
  EXPECT_EQ(s.collision_step, before.collision_step);
  EXPECT_FALSE(ev.pass_completed || ev.adversary_repositioned || ev.adversary_deactivated);
  EXPECT_EQ(ev.geofence_hits, 0);
}

// ---------------------------------------------------------------- waypoints and landing

TEST(StepTest, WaypointAdvancesWithinHalfADelta) {
  World w = lineWorld();
  SimState s = resetState(w, 1);
  s.pos[0] = Vec3(0.6, 0, 10.3);  // reference (-0.6, 0, 0.2): forward = -x
  stepWith(w, s, {1});            // -> (-0.15, 0, 10.3): 0.25 m from (0,0,10.5), below it
  expectVec(s.pos[0], Vec3(-0.15, 0, 10.3));
  EXPECT_EQ(s.waypoint[0], 1);

  SimState t = resetState(w, 1);
  t.pos[0] = Vec3(1.5, 0, 10.0);  // -> (0.75, 0, 10): 0.90 m away, below the plane
  stepWith(w, t, {1});
  EXPECT_EQ(t.waypoint[0], 0);
}

TEST(StepTest, WaypointAdvancesPastTheLegsPlane) {
  // At (19.9, 3, 10.5) on the cruise leg the reference is (0.1, -3, 0); strafe-left moves
  // 0.75 * (3, 0.1)/sqrt(9.01) -> x = 20.65 > 20: past the plane x = 20, 3 m from the waypoint.
  World w = lineWorld();
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(19.9, 3, 10.5));
  stepWith(w, s, {3});
  EXPECT_NEAR(s.pos[0].x(), 19.9 + 0.75 * 3.0 / std::sqrt(9.01), 1e-12);
  EXPECT_EQ(s.waypoint[0], 2);

  SimState t = resetState(w, 1);
  cruiseAt(t, 0, Vec3(19.9, 3, 10.5));
  stepWith(w, t, {4});  // strafe-right: x = 19.15, before the plane
  EXPECT_EQ(t.waypoint[0], 1);
}

TEST(StepTest, FourteenClimbsReachTheCruiseAltitude) {
  World w = templateWorld(testing::TemplateOptions().noFriend().noAdversary());
  SimState s = resetState(w, 1);
  for (int k = 1; k <= 14; ++k) {
    stepWith(w, s, {0});
    expectVec(s.pos[0], Vec3(0, 0, 0.75 * k));
    EXPECT_EQ(s.waypoint[0], k < 14 ? 0 : 1) << "step " << k;
  }
}

TEST(StepTest, FriendLandsAndStopsColliding) {
  World w = lineWorld(kWithFriend, 3.0);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(20, 3, 1.2);
  s.waypoint[1] = 2;
  stepWith(w, s, {1, 2});  // Friend straight down to z = 0.45, within 1 m of its goal
  expectVec(s.pos[1], Vec3(20, 3, 0.45));
  EXPECT_EQ(s.status[1], AgentStatus::kLanded);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning) << "only the Hero decides the outcome";
  const double flown = s.flown[1];
  stepWith(w, s, {1, 0});
  expectVec(s.pos[1], Vec3(20, 3, 0.45));
  EXPECT_EQ(s.flown[1], flown);

  // The Hero passing within 1.5 m of the landed Friend is no collision: reference from
  // (20, 3, 1.6) to the Hero's goal is (0, -3, -1.6), strafe-left = +x -> (20.75, 3, 1.6).
  s.pos[0] = Vec3(20, 3, 1.6);
  s.waypoint[0] = 2;
  stepWith(w, s, {3, 0});
  expectVec(s.pos[0], Vec3(20.75, 3, 1.6));
  EXPECT_LT((s.pos[0] - s.pos[1]).norm(), 1.5);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
}

// ---------------------------------------------------------------- adversary passes

// Drives one pass of the adversary (index 1 in the line world): from 5.25 m ahead of the Hero
// at (5,0,10.5) both fly forward (distance 3.75 m < 4 m: inside), then both back off
// (5.25 m: outside, the pass ends).
void setUpPass(SimState& s) {
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(10.25, 0, 10.5);
  s.vel[1] = Vec3::Zero();
}

StepEvents dipIn(const World& w, SimState& s) { return stepWith(w, s, {1, 1}); }
StepEvents dipOut(const World& w, SimState& s) { return stepWith(w, s, {5, 5}); }

TEST(StepTest, SingleAttackDeactivatesAfterTheFirstPass) {
  World w = lineWorld(kWithAdversary);
  w.rules.mode = AdversaryMode::kSingleAttack;
  w.sim.max_steps = 1000;
  SimState s = resetState(w, 1);
  setUpPass(s);
  StepEvents ev = dipIn(w, s);
  EXPECT_NEAR((s.pos[1] - s.pos[0]).norm(), 3.75, kTol);
  EXPECT_EQ(s.in_pass[1], 1);
  EXPECT_EQ(s.passes[1], 0);
  EXPECT_FALSE(ev.pass_completed);
  EXPECT_TRUE(s.engaged);
  ev = dipOut(w, s);
  EXPECT_NEAR((s.pos[1] - s.pos[0]).norm(), 5.25, kTol);
  EXPECT_TRUE(ev.pass_completed);
  EXPECT_TRUE(ev.adversary_deactivated);
  EXPECT_FALSE(ev.adversary_repositioned);
  EXPECT_EQ(s.passes[1], 1);
  EXPECT_EQ(s.in_pass[1], 0);
  EXPECT_EQ(s.status[1], AgentStatus::kInactive);
  EXPECT_EQ(s.vel[1], Vec3::Zero());
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  const Vec3 parked = s.pos[1];
  stepWith(w, s, {1, 1});
  EXPECT_EQ(s.pos[1], parked);
}

TEST(StepTest, StayingInsideThePassRadiusIsNoPass) {
  World w = lineWorld(kWithAdversary);
  w.rules.mode = AdversaryMode::kSingleAttack;
  SimState s = resetState(w, 1);
  setUpPass(s);
  dipIn(w, s);
  for (int k = 0; k < 5; ++k) {
    // The Hero backs off (-x), the adversary follows (-x): the distance stays 3.75 m.
    const StepEvents ev = stepWith(w, s, {5, 1});
    EXPECT_NEAR((s.pos[1] - s.pos[0]).norm(), 3.75, 1e-9);
    EXPECT_FALSE(ev.pass_completed);
  }
  EXPECT_EQ(s.passes[1], 0);
  EXPECT_TRUE(s.flying(1));
}

TEST(StepTest, PersistentRepositionsToSixtyPercentOfTheRemainingRoute) {
  World w = lineWorld(kWithAdversary);
  w.rules.mode = AdversaryMode::kPersistent;
  w.rules.max_passes = 3;
  w.sim.max_steps = 1000;
  SimState s = resetState(w, 1);
  for (int pass = 1; pass <= 3; ++pass) {
    setUpPass(s);
    dipIn(w, s);
    const StepEvents ev = dipOut(w, s);
    EXPECT_TRUE(ev.pass_completed);
    EXPECT_EQ(s.passes[1], pass);
    expectVec(s.pos[0], Vec3(5, 0, 10.5));
    if (pass < 3) {
      // Remaining route from (5,0,10.5): 15 m cruise + 10.5 m landing = 25.5 m; 60% = 15.3 m,
      // i.e. 0.3 m down the landing leg.
      EXPECT_TRUE(ev.adversary_repositioned);
      EXPECT_FALSE(ev.adversary_deactivated);
      EXPECT_TRUE(s.flying(1));
      expectVec(s.pos[1], Vec3(20, 0, 10.2), 1e-12);
      EXPECT_EQ(s.vel[1], Vec3::Zero());
      expectVec(s.heading[1], Vec3(-1, 0, 0));
    } else {
      EXPECT_FALSE(ev.adversary_repositioned);
      EXPECT_TRUE(ev.adversary_deactivated);
      EXPECT_EQ(s.status[1], AgentStatus::kInactive);
    }
  }
}

TEST(StepTest, PersistentRepositionOnTheTemplateDiagonal) {
  // Template Hero at (9, 9, 10.5) on the cruise leg: remaining L = 11.3 sqrt2 + 10.5 m;
  // 0.6 L = 15.889 m < 11.3 sqrt2 = 15.981 m, so the point is on the cruise leg at
  // 9 + 0.6 L / sqrt2 on x and y.
  World w = templateWorld(
      testing::TemplateOptions().noFriend().adversaryMode(AdversaryMode::kPersistent));
  ASSERT_EQ(w.adversary, 1);
  SimState s = resetState(w, 1);
  const Vec3 diag(kInvSqrt2, kInvSqrt2, 0);
  s.pos[0] = Vec3(9, 9, 10.5);
  s.waypoint[0] = 1;
  s.heading[0] = diag;
  s.pos[1] = s.pos[0] + 5.25 * diag;
  stepWith(w, s, {1, 1});
  const StepEvents ev = stepWith(w, s, {5, 5});
  ASSERT_TRUE(ev.adversary_repositioned);
  const double along = 0.6 * (11.3 * std::numbers::sqrt2 + 10.5);
  const double xy = 9 + along / std::numbers::sqrt2;
  expectVec(s.pos[1], Vec3(xy, xy, 10.5), 1e-9);
  expectVec(s.heading[1], -diag, 1e-12);
}

TEST(StepTest, PersistentDeactivatesWhenTheRepositionPointIsOnTopOfTheHero) {
  World w = lineWorld(kWithAdversary);
  w.rules.mode = AdversaryMode::kPersistent;
  w.rules.max_passes = 3;
  w.sim.max_steps = 1000;
  SimState s = resetState(w, 1);
  // Hero on the landing leg 3 m above its goal (20, 0, 0); the adversary just left a pass.
  s.pos[0] = Vec3(20, 0, 3);
  s.waypoint[0] = 2;
  s.heading[0] = Vec3(1, 0, 0);
  s.pos[1] = Vec3(20, 4.5, 3);
  s.heading[1] = Vec3(0, -1, 0);
  s.in_pass[1] = 1;
  // Hero descends straight down to z = 2.25: remaining route 2.25 m, 60% of it is 1.35 m away,
  // inside the 4 m pass radius -> no room for another pass.
  const StepEvents ev = stepWith(w, s, {2, 5});
  expectVec(s.pos[0], Vec3(20, 0, 2.25), 1e-12);
  EXPECT_TRUE(ev.pass_completed);
  EXPECT_EQ(s.passes[1], 1);
  EXPECT_FALSE(ev.adversary_repositioned);
  EXPECT_TRUE(ev.adversary_deactivated);
  EXPECT_EQ(s.status[1], AgentStatus::kInactive);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
}

TEST(StepTest, UnlimitedNeverDeactivates) {
  World w = lineWorld(kWithAdversary);
  w.rules.mode = AdversaryMode::kUnlimited;
  w.sim.max_steps = 1000;
  SimState s = resetState(w, 1);
  for (int pass = 1; pass <= 6; ++pass) {
    setUpPass(s);
    dipIn(w, s);
    const StepEvents ev = dipOut(w, s);
    EXPECT_TRUE(ev.pass_completed);
    EXPECT_FALSE(ev.adversary_repositioned);
    EXPECT_FALSE(ev.adversary_deactivated);
    EXPECT_EQ(s.passes[1], pass);
    EXPECT_TRUE(s.flying(1));
    expectVec(s.pos[1], Vec3(10.25, 0, 10.5));
  }
}

TEST(StepTest, GpsNoiseIsRedrawnEveryStep) {
  World w = lineWorld();
  w.sensors.gps_sigma = 0.1;
  SimState s = resetState(w, 9);
  const Vec3 first = s.gps_error[0];
  stepWith(w, s, {0});
  EXPECT_NE(s.gps_error[0], first);
  SimState t = resetState(w, 9);
  stepWith(w, t, {0});
  EXPECT_EQ(s.gps_error[0], t.gps_error[0]);
}

}  // namespace
}  // namespace utm

// ---------------------------------------------------------------- one engine: step semantics

namespace utm {
namespace {

using testing::TemplateOptions;

// Hero cruising +x at (-0.4, 0, 10.5) and a Friend cruising -x at (0.4, 1.4, 10.5), both with
// 0.8 m moves: 1.61 m apart before and after the step, 1.4 m apart half-way through it.
World passingWorld() {
  std::vector<AgentSpec> agents;
  agents.push_back(straightRouteAgent("hero", Role::kHero, Vec3(-5, 0, 0), Vec3(20, 0, 0)));
  agents.push_back(straightRouteAgent("friend", Role::kFriend, Vec3(20, 1.4, 0), Vec3(-5, 1.4, 0)));
  World w = worldWith(std::move(agents));
  w.sim.move_delta = 0.8;
  return w;
}

TEST(StepSemanticsTest, SegmentsPassingWithinTheRadiusCollideThoughTheEndsAreApart) {
  const World w = passingWorld();
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(-0.4, 0, 10.5));
  cruiseAt(s, 1, Vec3(0.4, 1.4, 10.5));
  ASSERT_GE((s.pos[1] - s.pos[0]).norm(), 1.6);
  const StepEvents ev = stepWith(w, s, {1, 1});
  EXPECT_GE((s.pos[1] - s.pos[0]).norm(), 1.6) << "end-of-step positions are 1.6 m apart";
  EXPECT_EQ(ev.collisions, 1);
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision, CollisionKind::kFriend);
  EXPECT_NEAR(s.min_sep_friend, 1.4, 1e-12);
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_NEAR(s.contacts[0].fraction, 0.5, 1e-12);
}

TEST(StepSemanticsTest, ActionFramesReadThePreStepState) {
  // The Hero strafes left (+y) while the Adversary flies forward toward it: the Adversary aims
  // at where the Hero was at the start of the step, straight along -x.
  World w = lineWorld(kWithAdversary);
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  s.pos[1] = Vec3(9, 0, 10.5);
  stepWith(w, s, {static_cast<int>(Action::kStrafeLeft), static_cast<int>(Action::kForwardLevel)});
  expectVec(s.pos[0], Vec3(5, 0.75, 10.5));
  expectVec(s.pos[1], Vec3(8.25, 0, 10.5));
}

TEST(StepSemanticsTest, AMoveThroughAThinWallCrashesEvenIfItEndsBeyondIt) {
  World w = lineWorld(0, 3.0, {boxObstacle("wall", Vec3(5.3, -5, 0), Vec3(5.5, 5, 20))});
  SimState s = resetState(w, 1);
  cruiseAt(s, 0, Vec3(5, 0, 10.5));
  stepWith(w, s, {1});  // 5 -> 5.75 passes through x in [5.3, 5.5]
  EXPECT_EQ(s.outcome, EpisodeStatus::kCollision);
  EXPECT_EQ(s.collision, CollisionKind::kObstacle);
}

// Runs 150 steps of a template with GPS noise and start jitter; actions come from a fixed
// per-id pattern, so a permuted World gets the same actions per drone.
std::vector<std::vector<Vec3>> runById(const World& w, const std::vector<std::string>& ids) {
  SimState s = resetState(w, 77);
  std::vector<std::vector<Vec3>> trace(ids.size());
  std::vector<int> actions(w.size());
  for (int k = 0; k < 150 && s.outcome == EpisodeStatus::kRunning; ++k) {
    for (int i = 0; i < w.size(); ++i) {
      const std::string& id = w.agents[i].id;
      actions[i] = static_cast<int>((hashName(id) + static_cast<std::uint64_t>(k)) % 3 == 0
                                        ? Action::kStrafeLeft
                                        : Action::kForwardLevel);
    }
    step(w, s, actions);
    for (std::size_t r = 0; r < ids.size(); ++r) {
      for (int i = 0; i < w.size(); ++i) {
        if (w.agents[i].id == ids[r]) trace[r].push_back(s.pos[i] + s.gps_error[i]);
      }
    }
  }
  trace.push_back({Vec3(static_cast<double>(s.outcome), static_cast<double>(s.collision),
                        static_cast<double>(s.step)),
                   Vec3(s.min_sep_adversary, s.min_sep_friend, s.engaged ? 1.0 : 0.0)});
  return trace;
}

TEST(StepSemanticsTest, TheOrderOfTheDronesChangesNothing) {
  World a = templateWorld(TemplateOptions().adversaryMode(AdversaryMode::kPersistent));
  a.sensors.gps_sigma = 0.05;
  a.start_jitter = 0.3;
  World b = a;
  std::reverse(b.agents.begin(), b.agents.end());
  testing::indexRoles(b);
  ASSERT_NE(a.agents[0].id, b.agents[0].id);
  const std::vector<std::string> ids = {"hero", "friend", "adversary"};
  const auto ta = runById(a, ids), tb = runById(b, ids);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t r = 0; r < ta.size(); ++r) {
    ASSERT_EQ(ta[r].size(), tb[r].size()) << r;
    for (std::size_t k = 0; k < ta[r].size(); ++k) {
      EXPECT_EQ(ta[r][k], tb[r][k]) << "record " << r << " step " << k;  // bit-identical
    }
  }
}

}  // namespace
}  // namespace utm

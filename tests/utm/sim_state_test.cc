#include "utm/sim_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tests/utm/test_worlds.h"

namespace utm {
namespace {

using testing::templateWorld;

constexpr double kInvSqrt2 = 0.70710678118654752;

TEST(SimStateTest, StatusNames) {
  EXPECT_STREQ(episodeStatusName(EpisodeStatus::kRunning), "running");
  EXPECT_STREQ(episodeStatusName(EpisodeStatus::kGoalReached), "goal");
  EXPECT_STREQ(episodeStatusName(EpisodeStatus::kCollision), "collision");
  EXPECT_STREQ(episodeStatusName(EpisodeStatus::kTimeout), "timeout");
}

TEST(SimStateTest, ResetPlacesTheTemplate) {
  const World w = templateWorld();
  ASSERT_EQ(w.size(), 3);
  const SimState s = resetState(w, 1);
  EXPECT_EQ(s.step, 0);
  EXPECT_EQ(s.time, 0.0);
  EXPECT_EQ(s.outcome, EpisodeStatus::kRunning);
  EXPECT_EQ(s.collision, CollisionKind::kNone);
  EXPECT_EQ(s.collision_step, -1);
  EXPECT_FALSE(s.engaged);
  EXPECT_EQ(s.min_sep_adversary, std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.min_sep_friend, std::numeric_limits<double>::infinity());
  for (const auto* arr : {&s.pos, &s.vel, &s.heading, &s.gps_error}) {
    EXPECT_EQ(arr->size(), 3u);
  }
  EXPECT_EQ(s.status.size(), 3u);
  EXPECT_EQ(s.waypoint.size(), 3u);
  EXPECT_EQ(s.flown.size(), 3u);
  EXPECT_EQ(s.geofence_hits.size(), 3u);
  EXPECT_EQ(s.passes.size(), 3u);
  EXPECT_EQ(s.in_pass.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.pos[i], w.agents[i].start);
    EXPECT_EQ(s.vel[i], Vec3::Zero());
    EXPECT_EQ(s.gps_error[i], Vec3::Zero()) << "gps_sigma = 0";
    EXPECT_EQ(s.status[i], AgentStatus::kFlying);
    EXPECT_TRUE(s.flying(i));
    EXPECT_EQ(s.waypoint[i], 0);
    EXPECT_EQ(s.flown[i], 0.0);
    EXPECT_EQ(s.geofence_hits[i], 0);
    EXPECT_EQ(s.passes[i], 0);
    EXPECT_EQ(s.in_pass[i], 0);
  }
  // Hero and Friend head for their goals (diagonal), the Adversary at (20,0,10) for the Hero at
  // the origin (-x); headings are horizontal.
  EXPECT_NEAR((s.heading[0] - Vec3(kInvSqrt2, kInvSqrt2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.heading[1] - Vec3(kInvSqrt2, kInvSqrt2, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.heading[2] - Vec3(-1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(SimStateTest, GpsNoiseIsSeeded) {
  World w = templateWorld();
  w.sensors.gps_sigma = 0.05;
  const SimState a = resetState(w, 7), b = resetState(w, 7), c = resetState(w, 8);
  EXPECT_EQ(a.gps_error, b.gps_error);
  EXPECT_NE(a.gps_error, c.gps_error);
  for (int i = 0; i < w.size(); ++i) {
    EXPECT_NE(a.gps_error[i], Vec3::Zero());
    EXPECT_LT(a.gps_error[i].cwiseAbs().maxCoeff(), 6 * 0.05);  // 6 sigma
    EXPECT_EQ(a.pos[i], w.agents[i].start) << "noise affects the GPS reading, not the truth";
  }
}

TEST(SimStateTest, GpsNoiseHasTheConfiguredSpread) {
  World w = templateWorld();
  w.sensors.gps_sigma = 0.2;
  double sum2 = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const SimState s = resetState(w, seed);
    for (const Vec3& e : s.gps_error) {
      sum2 += e.squaredNorm();
      n += 3;
    }
  }
  // Per-axis standard deviation estimate (18000 draws, relative s.e. ~0.5%).
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.01);
}

TEST(SimStateTest, StartJitterIsBoundedSeededAndHorizontal) {
  World w = templateWorld();
  w.start_jitter = 2.0;
  const SimState a = resetState(w, 3), b = resetState(w, 3), c = resetState(w, 4);
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_NE(a.pos, c.pos);
  for (int i = 0; i < w.size(); ++i) {
    const Vec3 d = a.pos[i] - w.agents[i].start;
    EXPECT_LE(std::abs(d.x()), 2.0);
    EXPECT_LE(std::abs(d.y()), 2.0);
    EXPECT_EQ(d.z(), 0.0);
    EXPECT_TRUE(w.airspace.contains(a.pos[i]));
  }
  // The adversary heads for the jittered Hero.
  const Vec3 to_hero = a.pos[0] - a.pos[2];
  const Vec3 want = Vec3(to_hero.x(), to_hero.y(), 0).normalized();
  EXPECT_NEAR((a.heading[2] - want).norm(), 0.0, 1e-12);
}

TEST(SimStateTest, JitterNearTheBoundaryIsClamped) {
  World w = templateWorld(testing::TemplateOptions().noFriend().noAdversary());
  w.agents[0].start = Vec3(-10, -10, 0);  // the airspace corner
  w.start_jitter = 5.0;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const SimState s = resetState(w, seed);
    EXPECT_TRUE(w.airspace.contains(s.pos[0])) << s.pos[0].transpose();
  }
}

TEST(SimStateTest, HeadingStaysAHorizontalUnitVectorWhenTheGoalIsOverhead) {
  World w = templateWorld(testing::TemplateOptions().noFriend().noAdversary());
  w.agents[0].goal = Vec3(0, 0, 15);
  const SimState s = resetState(w, 1);
  EXPECT_EQ(s.heading[0].z(), 0.0);
  EXPECT_NEAR(s.heading[0].norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace utm

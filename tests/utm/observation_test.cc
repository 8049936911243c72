#include "utm/observation.h"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "tests/utm/test_worlds.h"

namespace utm {
namespace {

using testing::boxObstacle;
using testing::templateWorld;

// Observations are float: compare with a float-sized tolerance.
constexpr double kTol = 2e-5;

using HeroObs = std::array<float, kHeroObsDim>;
using AdvObs = std::array<float, kAdversaryObsDim>;

// Template indices: Hero 0, Friend 1, Adversary 2.
constexpr int kHero = 0, kFriend = 1, kAdv = 2;

HeroObs heroObs(const World& w, const SimState& s) {
  HeroObs o;
  o.fill(-999.0f);  // every slot must be written
  buildHeroObservation(w, s, kHero, o);
  return o;
}

AdvObs advObs(const World& w, const SimState& s, int target = kHero) {
  AdvObs o;
  o.fill(-999.0f);
  buildAdversaryObservation(w, s, kAdv, target, o);
  return o;
}

// The hand-built encounter of the file comment below.
//   Hero      pos (5, 4, 10.5), vel (3, 4, 0), heading (0.6, 0.8, 0), GPS error (0.1, -0.2,
//             0.05), next waypoint = cruise end (20.3, 20.3, 10.5)
//   Adversary pos (13, 10, 10.5), vel (-1, 1, 0), heading (-0.8, -0.6, 0), GPS error (0.2,0,0)
//   Friend    pos (5, 7, 10.5), vel (3, 4, 0)
// Relative adversary r = (8, 6, 0) (10 m), v = (-4, -3, 0) (5 m/s, straight at the Hero).
SimState handBuilt(const World& w) {
  SimState s = resetState(w, 1);
  s.pos[kHero] = Vec3(5, 4, 10.5);
  s.vel[kHero] = Vec3(3, 4, 0);
  s.heading[kHero] = Vec3(0.6, 0.8, 0);
  s.gps_error[kHero] = Vec3(0.1, -0.2, 0.05);
  s.waypoint[kHero] = 1;
  s.pos[kAdv] = Vec3(13, 10, 10.5);
  s.vel[kAdv] = Vec3(-1, 1, 0);
  s.heading[kAdv] = Vec3(-0.8, -0.6, 0);
  s.gps_error[kAdv] = Vec3(0.2, 0, 0);
  s.pos[kFriend] = Vec3(5, 7, 10.5);
  s.vel[kFriend] = Vec3(3, 4, 0);
  s.waypoint[kFriend] = 1;
  return s;
}

void expectSlots(const float* got, int at, const Vec3& want, const char* what) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[at + k], want[k], kTol) << what << " axis " << k;
}

TEST(ObservationTest, HeroVectorForAHandBuiltState) {
  const World w = templateWorld();
  const SimState s = handBuilt(w);
  const HeroObs o = heroObs(w, s);
  // Own: GPS position = truth + error; velocity; heading angle from +x: sin 0.8, cos 0.6.
  expectSlots(o.data(), kOwnX, Vec3(5.1, 3.8, 10.55), "own pos");
  expectSlots(o.data(), kOwnVx, Vec3(3, 4, 0), "own vel");
  EXPECT_NEAR(o[kHeadingSin], 0.8, kTol);
  EXPECT_NEAR(o[kHeadingCos], 0.6, kTol);
  // Adversary (camera, true relative state).
  expectSlots(o.data(), kAdvRelX, Vec3(8, 6, 0), "adv rel pos");
  expectSlots(o.data(), kAdvRelVx, Vec3(-4, -3, 0), "adv rel vel");
  EXPECT_NEAR(o[kAdvDistance], 10.0, kTol);
  // Bearing in the heading frame: forward 8*0.6 + 6*0.8 = 9.6, left -8*0.8 + 6*0.6 = -2.8.
  EXPECT_NEAR(o[kAdvBearingSin], -0.28, kTol);
  EXPECT_NEAR(o[kAdvBearingCos], 0.96, kTol);
  // TTC (10 - 1.5) / 5 = 1.7 s; CPA at 50/25 = 2 s with d_cpa 0: risk = 1 * (1 - 2/10).
  EXPECT_NEAR(o[kAdvTtc], 1.7, kTol);
  EXPECT_NEAR(o[kAdvRisk], 0.8, kTol);
  // Friend by V2V.
  expectSlots(o.data(), kFriendRelX, Vec3(0, 3, 0), "friend rel pos");
  expectSlots(o.data(), kFriendRelVx, Vec3(0, 0, 0), "friend rel vel");
  // Next waypoint relative to the GPS position.
  expectSlots(o.data(), kWaypointRelX, Vec3(20.3 - 5.1, 20.3 - 3.8, 10.5 - 10.55), "waypoint");
  // Open airspace: the six clearances are the boundary distances from the true position
  // (5, 4, 10.5) with heading h = (0.6, 0.8): forward min(25/0.6, 26/0.8) = 32.5,
  // back min(15/0.6, 14/0.8) = 17.5, left (-0.8, 0.6): min(15/0.8, 26/0.6) = 18.75,
  // right (0.8, -0.6): min(25/0.8, 14/0.6) = 23.333, up 9.5, down 10.5.
  EXPECT_NEAR(o[kClForward], 32.5, 1e-4);
  EXPECT_NEAR(o[kClBack], 17.5, 1e-4);
  EXPECT_NEAR(o[kClLeft], 18.75, 1e-4);
  EXPECT_NEAR(o[kClRight], 14.0 / 0.6, 1e-4);
  EXPECT_NEAR(o[kClUp], 9.5, 1e-4);
  EXPECT_NEAR(o[kClDown], 10.5, 1e-4);
  // Threat flags: 10 m <= 25 m evasion range; the adversary is 1.727 m from the cruise leg
  // (5,4)->(20.3,20.3) (cross product 38.6 / 22.356), inside the 4 m pass radius.
  EXPECT_EQ(o[kThreatInRange], 1.0f);
  EXPECT_EQ(o[kThreatOnPath], 1.0f);
}

TEST(ObservationTest, TemplateOverloadUsesTheWorldsSlots) {
  const World w = templateWorld();
  const SimState s = handBuilt(w);
  HeroObs a, b;
  buildHeroObservation(w, s, kHero, a);
  buildHeroObservation(w, s, kHero, kAdv, kFriend, b);
  EXPECT_EQ(a, b);
}

TEST(ObservationTest, DivergingIntruderOffThePath) {
  const World w = templateWorld();
  SimState s = handBuilt(w);
  s.pos[kAdv] = Vec3(11, -4, 10.5);  // r = (6, -8, 0): 10 m, behind-right
  s.vel[kAdv] = Vec3::Zero();        // v = (-3, -4, 0): r.v = 14 > 0, diverging
  const HeroObs o = heroObs(w, s);
  EXPECT_NEAR(o[kAdvDistance], 10.0, kTol);
  // forward 6*0.6 - 8*0.8 = -2.8, left -6*0.8 - 8*0.6 = -9.6.
  EXPECT_NEAR(o[kAdvBearingSin], -0.96, kTol);
  EXPECT_NEAR(o[kAdvBearingCos], -0.28, kTol);
  EXPECT_NEAR(o[kAdvTtc], 10.0, kTol);  // cap
  EXPECT_NEAR(o[kAdvRisk], 0.0, kTol);  // CPA now at 10 m = risk range
  EXPECT_EQ(o[kThreatInRange], 1.0f);
  EXPECT_EQ(o[kThreatOnPath], 0.0f);  // 10 m from the remaining route (closest: the Hero)
}

TEST(ObservationTest, IntruderBeyondCameraRangeIsUnseen) {
  const World w = templateWorld();
  SimState s = handBuilt(w);
  s.pos[kHero] = Vec3(-9, -9, 1);
  s.pos[kAdv] = Vec3(29, 29, 19);  // 56.67 m > 50 m
  const HeroObs o = heroObs(w, s);
  for (int k = kAdvRelX; k <= kAdvRelVz; ++k) EXPECT_EQ(o[k], 0.0f) << k;
  EXPECT_EQ(o[kAdvDistance], 50.0f);
  EXPECT_EQ(o[kAdvBearingSin], 0.0f);
  EXPECT_EQ(o[kAdvBearingCos], 0.0f);
  EXPECT_EQ(o[kAdvTtc], 10.0f);
  EXPECT_EQ(o[kAdvRisk], 0.0f);
  EXPECT_EQ(o[kThreatInRange], 0.0f);
  EXPECT_EQ(o[kThreatOnPath], 0.0f);
}

TEST(ObservationTest, CameraRangeIsInclusive) {
  World w = templateWorld();
  w.sensors.camera_range = 10.0;  // the hand-built adversary is exactly 10 m away
  SimState s = handBuilt(w);
  EXPECT_NEAR(heroObs(w, s)[kAdvDistance], 10.0, kTol);
  EXPECT_NEAR(heroObs(w, s)[kAdvBearingCos], 0.96, kTol);
  w.sensors.camera_range = 9.99;
  const HeroObs o = heroObs(w, s);
  EXPECT_NEAR(o[kAdvDistance], 9.99, kTol);
  EXPECT_EQ(o[kAdvBearingSin], 0.0f);
  EXPECT_EQ(o[kAdvBearingCos], 0.0f);
  EXPECT_EQ(o[kAdvRelX], 0.0f);
}

TEST(ObservationTest, InactiveOrMissingIntruderIsUnseen) {
  const World w = templateWorld();
  SimState s = handBuilt(w);
  s.status[kAdv] = AgentStatus::kInactive;
  HeroObs o = heroObs(w, s);
  EXPECT_EQ(o[kAdvDistance], 50.0f);
  EXPECT_EQ(o[kAdvRelX], 0.0f);
  EXPECT_EQ(o[kAdvBearingCos], 0.0f);
  EXPECT_EQ(o[kAdvTtc], 10.0f);
  s.status[kAdv] = AgentStatus::kFlying;
  buildHeroObservation(w, s, kHero, -1, kFriend, o);
  EXPECT_EQ(o[kAdvDistance], 50.0f);
  EXPECT_EQ(o[kAdvRisk], 0.0f);
}

TEST(ObservationTest, FriendSlotsNeedV2VAndAFlyingFriend) {
  World w = templateWorld();
  SimState s = handBuilt(w);
  s.pos[kFriend] = Vec3(-5, 29, 19);  // far beyond the camera: V2V is not range-limited
  s.vel[kFriend] = Vec3(0, 0, 7.5);
  HeroObs o = heroObs(w, s);
  expectSlots(o.data(), kFriendRelX, Vec3(-10, 25, 8.5), "friend rel pos");
  expectSlots(o.data(), kFriendRelVx, Vec3(-3, -4, 7.5), "friend rel vel");
  s.status[kFriend] = AgentStatus::kLanded;
  o = heroObs(w, s);
  for (int k = kFriendRelX; k <= kFriendRelVz; ++k) EXPECT_EQ(o[k], 0.0f) << k;
  s.status[kFriend] = AgentStatus::kFlying;
  w.sensors.v2v = false;
  o = heroObs(w, s);
  for (int k = kFriendRelX; k <= kFriendRelVz; ++k) EXPECT_EQ(o[k], 0.0f) << k;
}

TEST(ObservationTest, ClearanceNextToABuildingIsWithinTheResolutionBound) {
  // Box face at x = 8.1 (not on the 0.25 m voxel grid); Hero at (5, 0, 10.5) heading +x.
  // True forward clearance 3.1 m; documented: true - resolution < reported <= true.
  const World w = templateWorld(testing::TemplateOptions()
                                    .obstacle(boxObstacle("b", Vec3(8.1, -5, 0), Vec3(12, 5, 15)))
                                    .voxel(0.25));
  SimState s = resetState(w, 1);
  s.pos[kHero] = Vec3(5, 0, 10.5);
  s.heading[kHero] = Vec3::UnitX();
  s.gps_error[kHero] = Vec3(0.3, 0.3, 0.3);  // clearances use the true position
  const HeroObs o = heroObs(w, s);
  EXPECT_LE(o[kClForward], 3.1 + 1e-5);
  EXPECT_GT(o[kClForward], 3.1 - 0.25);
  // The other sectors see the boundary only.
  EXPECT_NEAR(o[kClBack], 15.0, 1e-4);
  EXPECT_NEAR(o[kClLeft], 30.0, 1e-4);
  EXPECT_NEAR(o[kClRight], 10.0, 1e-4);
  EXPECT_NEAR(o[kClUp], 9.5, 1e-4);
  EXPECT_NEAR(o[kClDown], 10.5, 1e-4);
}

TEST(ObservationTest, ClearanceToAGridAlignedFaceIsExact) {
  const World w = templateWorld(
      testing::TemplateOptions().obstacle(boxObstacle("b", Vec3(8, -5, 0), Vec3(12, 5, 15))));
  SimState s = resetState(w, 1);
  s.pos[kHero] = Vec3(5, 0, 10.5);
  s.heading[kHero] = Vec3::UnitX();
  EXPECT_NEAR(heroObs(w, s)[kClForward], 3.0, 1e-4);
  // Above the roof (z = 15): down = 2 m; heading -y, back (+y) is 30 m to the boundary.
  s.pos[kHero] = Vec3(10, 0, 17);
  s.heading[kHero] = Vec3(0, -1, 0);
  const HeroObs o = heroObs(w, s);
  EXPECT_NEAR(o[kClDown], 2.0, 1e-4);
  EXPECT_NEAR(o[kClUp], 3.0, 1e-4);
  EXPECT_NEAR(o[kClForward], 10.0, 1e-4);
  EXPECT_NEAR(o[kClBack], 30.0, 1e-4);
  EXPECT_NEAR(o[kClLeft], 20.0, 1e-4);   // left of -y is +x: x = 30
  EXPECT_NEAR(o[kClRight], 20.0, 1e-4);  // x = -10
}

TEST(ObservationTest, ClearanceAtTheAirspaceBoundary) {
  const World w = templateWorld();
  SimState s = resetState(w, 1);
  s.heading[kHero] = Vec3::UnitX();
  s.pos[kHero] = Vec3(29.5, 0, 10.5);
  EXPECT_NEAR(heroObs(w, s)[kClForward], 0.5, 1e-4);
  s.pos[kHero] = Vec3(30, 0, 20);  // on the east wall and the ceiling
  const HeroObs o = heroObs(w, s);
  EXPECT_NEAR(o[kClForward], 0.0, 1e-5);
  EXPECT_NEAR(o[kClUp], 0.0, 1e-5);
  EXPECT_NEAR(o[kClBack], 40.0, 1e-4);
  EXPECT_NEAR(o[kClDown], 20.0, 1e-4);
  s.pos[kHero] = Vec3(0, 0, 0);  // on the ground
  EXPECT_NEAR(heroObs(w, s)[kClDown], 0.0, 1e-5);
}

TEST(ObservationTest, ClearanceIsCappedAtLidarRange) {
  World w = templateWorld();
  w.sensors.lidar_range = 5.0;
  SimState s = resetState(w, 1);
  s.pos[kHero] = Vec3(5, 0, 10.5);
  s.heading[kHero] = Vec3::UnitX();
  const HeroObs o = heroObs(w, s);
  EXPECT_NEAR(o[kClForward], 5.0, 1e-5);  // 25 m to the wall
  EXPECT_NEAR(o[kClBack], 5.0, 1e-5);
  EXPECT_NEAR(o[kClUp], 5.0, 1e-5);  // 9.5 m
}

TEST(ObservationTest, WaypointSlotFollowsTheRoute) {
  const World w = templateWorld();
  SimState s = resetState(w, 1);  // at the start, next waypoint = takeoff top (0, 0, 10.5)
  HeroObs o = heroObs(w, s);
  expectSlots(o.data(), kWaypointRelX, Vec3(0, 0, 10.5), "takeoff");
  s.waypoint[kHero] = 2;
  s.pos[kHero] = Vec3(20.3, 20.3, 6);
  o = heroObs(w, s);
  expectSlots(o.data(), kWaypointRelX, Vec3(0, 0, -6), "landing");
}

TEST(ObservationTest, AdversaryVector) {
  const World w = templateWorld();
  const SimState s = handBuilt(w);
  const AdvObs o = advObs(w, s);
  expectSlots(o.data(), kAdvOwnX, Vec3(13.2, 10, 10.5), "own pos (GPS)");
  expectSlots(o.data(), kAdvOwnVx, Vec3(-1, 1, 0), "own vel");
  expectSlots(o.data(), kHeroRelX, Vec3(-8, -6, 0), "hero rel pos");
  expectSlots(o.data(), kHeroRelVx, Vec3(4, 3, 0), "hero rel vel");
  EXPECT_NEAR(o[kHeroDistance], 10.0, kTol);
  // Heading (-0.8, -0.6): the Hero is dead ahead (forward 10, left 0).
  EXPECT_NEAR(o[kHeroBearingSin], 0.0, kTol);
  EXPECT_NEAR(o[kHeroBearingCos], 1.0, kTol);
  // Closing speed -(r.v)/|r| = -(-32 - 18)/10 = 5 m/s; TTC (10 - 1.5)/5.
  EXPECT_NEAR(o[kHeroClosingSpeed], 5.0, kTol);
  EXPECT_NEAR(o[kHeroTtc], 1.7, kTol);
  EXPECT_EQ(o[kHeroInCruiseZone], 1.0f);
}

TEST(ObservationTest, AdversaryCruiseZoneFlagAndClosingSign) {
  const World w = templateWorld();
  SimState s = handBuilt(w);
  s.pos[kHero].z() = 12.0;  // 1.5 m above 10.5: still inside the band
  EXPECT_EQ(advObs(w, s)[kHeroInCruiseZone], 1.0f);
  s.pos[kHero].z() = 12.1;
  EXPECT_EQ(advObs(w, s)[kHeroInCruiseZone], 0.0f);
  s.pos[kHero].z() = 9.0;
  EXPECT_EQ(advObs(w, s)[kHeroInCruiseZone], 1.0f);
  s.pos[kHero].z() = 0.0;
  EXPECT_EQ(advObs(w, s)[kHeroInCruiseZone], 0.0f);
  // Opening: Hero flies away from the adversary at 5 m/s relative.
  s = handBuilt(w);
  s.vel[kHero] = Vec3(-1, 1, 0) + Vec3(-4, -3, 0);
  const AdvObs o = advObs(w, s);
  EXPECT_NEAR(o[kHeroClosingSpeed], -5.0, kTol);
  EXPECT_NEAR(o[kHeroTtc], 10.0, kTol);
}

TEST(ObservationTest, AdversaryWithoutTarget) {
  const World w = templateWorld();
  SimState s = handBuilt(w);
  s.status[kHero] = AgentStatus::kCrashed;
  const AdvObs o = advObs(w, s);
  expectSlots(o.data(), kAdvOwnX, Vec3(13.2, 10, 10.5), "own pos");
  for (int k = kHeroRelX; k <= kHeroRelVz; ++k) EXPECT_EQ(o[k], 0.0f) << k;
  EXPECT_EQ(o[kHeroDistance], 50.0f);
  EXPECT_EQ(o[kHeroBearingSin], 0.0f);
  EXPECT_EQ(o[kHeroBearingCos], 0.0f);
  EXPECT_EQ(o[kHeroClosingSpeed], 0.0f);
  EXPECT_EQ(o[kHeroTtc], 10.0f);
  EXPECT_EQ(o[kHeroInCruiseZone], 0.0f);
  s.status[kHero] = AgentStatus::kFlying;
  AdvObs none;
  buildAdversaryObservation(w, s, kAdv, -1, none);
  EXPECT_EQ(none[kHeroDistance], 50.0f);
}

TEST(ObservationTest, OnRemainingRoute) {
  const World w = templateWorld();
  SimState s = handBuilt(w);  // Hero at (5, 4, 10.5) heading for (20.3, 20.3, 10.5)
  EXPECT_TRUE(onRemainingRoute(w, s, kHero, Vec3(13, 10, 10.5)));    // 1.73 m off
  EXPECT_TRUE(onRemainingRoute(w, s, kHero, Vec3(20.3, 24.29, 5)));  // 3.99 m from the landing leg
  EXPECT_FALSE(onRemainingRoute(w, s, kHero, Vec3(20.3, 24.4, 5)));
  EXPECT_FALSE(onRemainingRoute(w, s, kHero, Vec3(0, 0, 5)));  // the flown takeoff leg
}

}  // namespace
}  // namespace utm

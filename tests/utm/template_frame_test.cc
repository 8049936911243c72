#include "utm/template_frame.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tests/utm/test_worlds.h"
#include "utm/feature_schema.h"
#include "utm/observation.h"

namespace utm {
namespace {

using testing::place;
using testing::straightRouteAgent;
using testing::templateWorld;
using Obs = std::array<float, kHeroObsDim>;

constexpr int kHero = 0;

Obs observe(const World& w, const SimState& s, int intruder) {
  Obs o;
  buildHeroObservation(w, s, kHero, intruder, -1, o);
  return o;
}

// In the template itself the frame changes nothing: the route already runs along the template
// diagonal, at the template altitude, inside the template airspace.
TEST(TemplateFrameTest, IsTheIdentityInTheTemplate) {
  const World w = templateWorld();
  SimState s = resetState(w, 1);
  for (int i = 0; i < w.size(); ++i) s.gps_error[i] = Vec3::Zero();
  const Vec3 diag = Vec3(1, 1, 0).normalized();
  place(s, 2, Vec3(14, 6, 10.5), Vec3(-2, 3, 0));  // adversary in camera range
  for (const double along : {0.0, 5.0, 14.0, 28.0}) {
    const Vec3 p = Vec3(0, 0, 10.5) + along * diag;
    place(s, kHero, p, 7.5 * diag);
    s.heading[kHero] = diag;
    s.waypoint[kHero] = 1;
    const Obs raw = observe(w, s, 2);
    Obs mapped = raw;
    toTemplateFrame(w, s, kHero, TemplateGeometry{}, mapped);
    for (int k = 0; k < kHeroObsDim; ++k) {
      EXPECT_NEAR(mapped[k], raw[k], 2e-4) << "feature " << k << " at " << along << " m";
    }
  }
}

// A westbound corridor flight cruising at 30 m, 300 m from its goal: it sees itself at the
// template start, flying the template diagonal at the template altitude, goal 28.7 m ahead.
TEST(TemplateFrameTest, MapsALongWestboundCruiseOntoTheTemplateStart) {
  World w = testing::worldWith(
      {straightRouteAgent("hero", Role::kHero, Vec3(700, 100, 0), Vec3(300, 100, 0), 30.0),
       straightRouteAgent("other", Role::kHero, Vec3(0, 0, 0), Vec3(1, 1, 0), 30.0)});
  w.airspace = Aabb{Vec3(0, 0, 0), Vec3(800, 240, 60)};
  testing::rebuildClearance(w, 1.0);
  SimState s = resetState(w, 1);
  for (int i = 0; i < w.size(); ++i) s.gps_error[i] = Vec3::Zero();
  place(s, kHero, Vec3(600, 100, 30), Vec3(-7.5, 0, 0));
  s.heading[kHero] = Vec3(-1, 0, 0);
  s.waypoint[kHero] = 1;
  place(s, 1, Vec3(590, 104, 31), Vec3(0, -2, 0));  // intruder ahead, slightly right (north)
  s.status[1] = AgentStatus::kFlying;
  Obs o = observe(w, s, 1);
  const float dist = o[kAdvDistance], ttc = o[kAdvTtc], risk = o[kAdvRisk];
  const float bs = o[kAdvBearingSin], bc = o[kAdvBearingCos];
  toTemplateFrame(w, s, kHero, TemplateGeometry{}, o);
  const double c = std::sqrt(0.5);
  EXPECT_NEAR(o[kOwnX], 0.0, 1e-4);
  EXPECT_NEAR(o[kOwnY], 0.0, 1e-4);
  EXPECT_NEAR(o[kOwnZ], 10.5, 1e-4);  // 30 m x 10.5 / 30
  EXPECT_NEAR(o[kOwnVx], 7.5 * c, 1e-4);
  EXPECT_NEAR(o[kOwnVy], 7.5 * c, 1e-4);
  EXPECT_NEAR(o[kHeadingCos], c, 1e-5);
  EXPECT_NEAR(o[kHeadingSin], c, 1e-5);
  // The next waypoint (300 m west) is capped at the template's 28.7 m along the diagonal.
  EXPECT_NEAR(o[kWaypointRelX], 20.3, 1e-3);
  EXPECT_NEAR(o[kWaypointRelY], 20.3, 1e-3);
  EXPECT_NEAR(o[kWaypointRelZ], 0.0, 1e-4);
  // Intruder offset (-10, 4, 1) rotated by the west -> diagonal yaw (-135 deg), true metres.
  EXPECT_NEAR(o[kAdvRelX], c * (10 + 4), 1e-4);
  EXPECT_NEAR(o[kAdvRelY], c * (10 - 4), 1e-4);
  EXPECT_NEAR(o[kAdvRelZ], 1.0, 1e-4);
  // Frame-invariant features are untouched.
  EXPECT_EQ(o[kAdvDistance], dist);
  EXPECT_EQ(o[kAdvTtc], ttc);
  EXPECT_EQ(o[kAdvRisk], risk);
  EXPECT_EQ(o[kAdvBearingSin], bs);
  EXPECT_EQ(o[kAdvBearingCos], bc);
  // Clearances are the template boundary's from (0, 0, 10.5) along the diagonal frame: the
  // corridor is open for 100 m, so the template walls are nearer.
  EXPECT_NEAR(o[kClForward], 30.0 / c, 1e-3);
  EXPECT_NEAR(o[kClBack], 10.0 / c, 1e-3);
  EXPECT_NEAR(o[kClUp], 9.5, 1e-4);
  EXPECT_NEAR(o[kClDown], 10.5, 1e-4);
}

// Over the last stretch the drone moves along the template's final approach, and a building
// nearer than the template wall still shows in its sector.
TEST(TemplateFrameTest, FinalApproachAndRealObstacles) {
  World w = testing::worldWith(
      {straightRouteAgent("hero", Role::kHero, Vec3(700, 100, 0), Vec3(300, 100, 0), 30.0)},
      {testing::boxObstacle("wall", Vec3(280, 80, 0), Vec3(300, 120, 60))});
  w.airspace = Aabb{Vec3(0, 0, 0), Vec3(800, 240, 60)};
  testing::rebuildClearance(w, 0.5);
  SimState s = resetState(w, 1);
  s.gps_error[kHero] = Vec3::Zero();
  place(s, kHero, Vec3(310, 100, 30), Vec3(-7.5, 0, 0));  // 10 m to go
  s.heading[kHero] = Vec3(-1, 0, 0);
  s.waypoint[kHero] = 1;
  Obs o = observe(w, s, -1);
  ASSERT_NEAR(o[kClForward], 10.0, 0.6);  // the wall, 10 m ahead
  toTemplateFrame(w, s, kHero, TemplateGeometry{}, o);
  const double c = std::sqrt(0.5);
  EXPECT_NEAR(o[kOwnX], 20.3 - 10 * c, 1e-3);
  EXPECT_NEAR(o[kOwnY], 20.3 - 10 * c, 1e-3);
  EXPECT_NEAR(o[kWaypointRelX], 10 * c, 1e-3);  // the cruise end, 10 m ahead
  EXPECT_NEAR(o[kClForward], 10.0, 0.6);        // the wall is nearer than the template edge
}

}  // namespace
}  // namespace utm

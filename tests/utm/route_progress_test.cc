#include "utm/route_progress.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/utm/test_worlds.h"

namespace utm {
namespace {

using testing::straightRouteAgent;

// Straight route along +x: (0,0,0) -> (0,0,10.5) -> (20,0,10.5) -> (20,0,0); leg lengths
// 10.5, 20, 10.5.
AgentSpec lineRoute() {
  return straightRouteAgent("hero", Role::kHero, Vec3(0, 0, 0), Vec3(20, 0, 0));
}

constexpr double kTol = 1e-12;
constexpr double kHalfDelta = 0.375;  // delta / 2 with the paper's 0.75 m

void expectVec(const Vec3& got, const Vec3& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, kTol) << got.transpose() << " vs " << want.transpose();
}

TEST(RouteProgressTest, DistanceToSegment) {
  const Vec3 a(0, 0, 0), b(10, 0, 0);
  EXPECT_NEAR(distanceToSegment(a, b, Vec3(5, 3, 0)), 3.0, kTol);   // interior
  EXPECT_NEAR(distanceToSegment(a, b, Vec3(-4, 3, 0)), 5.0, kTol);  // before a
  EXPECT_NEAR(distanceToSegment(a, b, Vec3(13, 0, 4)), 5.0, kTol);  // beyond b
  EXPECT_NEAR(distanceToSegment(a, b, Vec3(7, 0, 0)), 0.0, kTol);   // on it
  EXPECT_NEAR(distanceToSegment(a, a, Vec3(3, 4, 0)), 5.0, kTol);   // degenerate
}

TEST(RouteProgressTest, RemainingRouteLength) {
  const AgentSpec s = lineRoute();
  EXPECT_NEAR(s.nominal_length, 41.0, kTol);
  EXPECT_NEAR(remainingRouteLength(s, 0, Vec3(0, 0, 0)), 41.0, kTol);
  EXPECT_NEAR(remainingRouteLength(s, 1, Vec3(5, 0, 10.5)), 15.0 + 10.5, kTol);
  EXPECT_NEAR(remainingRouteLength(s, 2, Vec3(20, 0, 5)), 5.0, kTol);
  // Off the route: first the straight line to the next waypoint.
  EXPECT_NEAR(remainingRouteLength(s, 1, Vec3(5, 3, 10.5)), std::sqrt(15.0 * 15 + 9) + 10.5, kTol);
}

TEST(RouteProgressTest, PointAlongRemainingRoute) {
  const AgentSpec s = lineRoute();
  const Vec3 p(5, 0, 10.5);
  // Remaining 25.5 m: 60% = 15.3 m = the 15 m cruise rest + 0.3 m down the landing leg.
  expectVec(pointAlongRemainingRoute(s, 1, p, 0.6), Vec3(20, 0, 10.2));
  expectVec(pointAlongRemainingRoute(s, 1, p, 0.5), Vec3(17.75, 0, 10.5));
  expectVec(pointAlongRemainingRoute(s, 1, p, 0.0), p);
  expectVec(pointAlongRemainingRoute(s, 1, p, 1.0), Vec3(20, 0, 0));
  // Fractions are clamped to [0, 1].
  expectVec(pointAlongRemainingRoute(s, 1, p, 1.5), Vec3(20, 0, 0));
  expectVec(pointAlongRemainingRoute(s, 1, p, -0.2), p);
  // From the start of the template-like route: 41 * 0.25 = 10.25 m, on the takeoff leg.
  expectVec(pointAlongRemainingRoute(s, 0, Vec3(0, 0, 0), 0.25), Vec3(0, 0, 10.25));
}

TEST(RouteProgressTest, DistanceToRemainingRouteStartsAtThePosition) {
  const AgentSpec s = lineRoute();
  const Vec3 p(5, 0, 10.5);
  EXPECT_NEAR(distanceToRemainingRoute(s, 1, p, Vec3(20, 3, 5)), 3.0, kTol);      // landing leg
  EXPECT_NEAR(distanceToRemainingRoute(s, 1, p, Vec3(10, -2, 10.5)), 2.0, kTol);  // cruise
  EXPECT_NEAR(distanceToRemainingRoute(s, 1, p, Vec3(2, 0, 10.5)), 3.0, kTol);    // behind p
  // A point on the already flown takeoff leg is measured to p, not to that leg.
  EXPECT_NEAR(distanceToRemainingRoute(s, 1, p, Vec3(0, 0, 5)), std::sqrt(25 + 30.25), kTol);
}

TEST(RouteProgressTest, AdvanceWithinTolerance) {
  const AgentSpec s = lineRoute();
  // |(0.3, 0, -0.2)| = 0.3606 <= 0.375 and not past the plane z = 10.5: reached.
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(0.3, 0, 10.3), kHalfDelta), 1);
  // |(0.4, 0, -0.2)| = 0.447 > 0.375 and not past: stays.
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(0.4, 0, 10.2), kHalfDelta), 0);
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(0, 0, 0), kHalfDelta), 0);
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(0, 0, 9.75), kHalfDelta), 0);
}

TEST(RouteProgressTest, AdvancePastThePlane) {
  const AgentSpec s = lineRoute();
  // Far from the waypoint (0,0,10.5) but above its plane (leg is +z).
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(3, 3, 10.6), kHalfDelta), 1);
  // Past x = 20 on the cruise leg, 3 m off to the side.
  EXPECT_EQ(advanceWaypoint(s, 1, Vec3(20.5, 3, 10.5), kHalfDelta), 2);
  EXPECT_EQ(advanceWaypoint(s, 1, Vec3(19.5, 3, 10.5), kHalfDelta), 1);
  // Exactly on the plane counts as passed.
  EXPECT_EQ(advanceWaypoint(s, 1, Vec3(20, 5, 10.5), kHalfDelta), 2);
}

TEST(RouteProgressTest, AdvancesSeveralWaypointsButNeverPastTheGoal) {
  const AgentSpec s = lineRoute();
  EXPECT_EQ(advanceWaypoint(s, 0, Vec3(25, 0, 30), kHalfDelta), 2);
  EXPECT_EQ(advanceWaypoint(s, 2, Vec3(20, 0, -5), kHalfDelta), 2);
  EXPECT_EQ(advanceWaypoint(s, 2, Vec3(20, 0, 0), kHalfDelta), 2);
}

}  // namespace
}  // namespace utm

#include "utm/route_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace utm {
namespace {

Obstacle box(const std::string& id, const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.id = id;
  o.shape = Obstacle::Shape::kBox;
  o.box = Aabb{lo, hi};
  return o;
}

Obstacle cylinder(const std::string& id, const Vec3& base, double radius, double height) {
  Obstacle o;
  o.id = id;
  o.shape = Obstacle::Shape::kCylinder;
  o.base = base;
  o.radius = radius;
  o.height = height;
  return o;
}

// The paper's Hero flight in the template airspace.
RouteRequest paperRequest(const std::vector<Obstacle>* obstacles) {
  RouteRequest r;
  r.start = Vec3(0, 0, 0);
  r.goal = Vec3(20.3, 20.3, 0);
  r.cruise_altitude_m = 10.5;
  r.airspace = Aabb{Vec3(-10, -10, 0), Vec3(30, 30, 20)};
  r.obstacles = obstacles;
  r.clearance_margin_m = 1.5;
  r.seed = 7;
  return r;
}

// Smallest distance from the route polyline (start + waypoints) to any obstacle, sampled every
// `step` metres (independent of the planner's own analytic check).
double sampledClearance(const Vec3& start, const std::vector<Vec3>& wps,
                        const std::vector<Obstacle>& obstacles, double step) {
  double best = std::numeric_limits<double>::infinity();
  Vec3 prev = start;
  for (const Vec3& p : wps) {
    const int n = std::max(1, static_cast<int>(std::ceil((p - prev).norm() / step)));
    for (int k = 0; k <= n; ++k) {
      const Vec3 q = prev + (p - prev) * (static_cast<double>(k) / n);
      for (const Obstacle& ob : obstacles) best = std::min(best, ob.distance(q));
    }
    prev = p;
  }
  return best;
}

void expectRouteShape(const RouteRequest& r, const RouteResult& res) {
  ASSERT_EQ(res.status, RouteResult::Status::kOk) << res.message;
  ASSERT_GE(res.waypoints.size(), 3u);
  EXPECT_EQ(res.waypoints.front(), Vec3(r.start.x(), r.start.y(), r.cruise_altitude_m));
  EXPECT_EQ(res.waypoints[res.waypoints.size() - 2],
            Vec3(r.goal.x(), r.goal.y(), r.cruise_altitude_m));
  EXPECT_EQ(res.waypoints.back(), r.goal);
  for (const Vec3& p : res.waypoints) EXPECT_TRUE(r.airspace.contains(p)) << p.transpose();
}

TEST(RoutePlannerTest, NoObstaclesGivesThePapersStraightRoute) {
  const std::vector<Obstacle> none;
  for (const std::vector<Obstacle>* obs :
       {&none, static_cast<const std::vector<Obstacle>*>(nullptr)}) {
    const RouteResult res = planNominalRoute(paperRequest(obs));
    ASSERT_EQ(res.status, RouteResult::Status::kOk) << res.message;
    const std::vector<Vec3> expected = {Vec3(0, 0, 10.5), Vec3(20.3, 20.3, 10.5),
                                        Vec3(20.3, 20.3, 0)};
    EXPECT_EQ(res.waypoints, expected);
  }
  // Obstacles off the route do not change it.
  const std::vector<Obstacle> aside = {box("far", Vec3(20, -8, 0), Vec3(28, -2, 18)),
                                       cylinder("tower", Vec3(0, 20, 0), 2, 19)};
  const RouteResult res = planNominalRoute(paperRequest(&aside));
  ASSERT_EQ(res.status, RouteResult::Status::kOk);
  EXPECT_EQ(res.waypoints.size(), 3u);
}

TEST(RoutePlannerTest, AvoidsBuildingWithMarginOnFinalPath) {
  // A tower on the diagonal, taller than the cruise altitude.
  const std::vector<Obstacle> obs = {box("tower", Vec3(7, 7, 0), Vec3(13, 13, 18))};
  const RouteRequest r = paperRequest(&obs);
  const RouteResult res = planNominalRoute(r);
  expectRouteShape(r, res);
  EXPECT_GT(res.waypoints.size(), 3u);  // it turned
  // The layer at cruise altitude is open around the tower: the cruise stays level.
  for (const Vec3& p : res.waypoints) {
    if (p != r.goal) {
      EXPECT_EQ(p.z(), r.cruise_altitude_m);
    }
  }
  EXPECT_GE(sampledClearance(r.start, res.waypoints, obs, 0.01), r.clearance_margin_m);
  for (std::size_t i = 1; i < res.waypoints.size(); ++i) {
    EXPECT_GE(segmentObstacleDistance(res.waypoints[i - 1], res.waypoints[i], obs[0]),
              r.clearance_margin_m);
  }
  // Shortcut: not much longer than the taut path around the tower's corner.
  double length = (res.waypoints[0] - r.start).norm();
  for (std::size_t i = 1; i < res.waypoints.size(); ++i) {
    length += (res.waypoints[i] - res.waypoints[i - 1]).norm();
  }
  const double straight = 10.5 + 20.3 * std::sqrt(2.0) + 10.5;
  EXPECT_LT(length, straight + 4.0) << "route length " << length;
}

TEST(RoutePlannerTest, ClimbsOverAWallThatClosesTheCruiseLayer) {
  // A wall across the whole airspace up to 15 m: the cruise layer is closed, 3D planning goes
  // over it (15 + 1.5 <= 20 - 1.5).
  const std::vector<Obstacle> obs = {box("wall", Vec3(-10, 9, 0), Vec3(30, 11, 15))};
  const RouteRequest r = paperRequest(&obs);
  const RouteResult res = planNominalRoute(r);
  expectRouteShape(r, res);
  double top = 0;
  for (const Vec3& p : res.waypoints) top = std::max(top, p.z());
  EXPECT_GE(top, 15.0 + r.clearance_margin_m);
  EXPECT_LE(top, 20.0 - r.clearance_margin_m + 1e-9);
  EXPECT_GE(sampledClearance(r.start, res.waypoints, obs, 0.01), r.clearance_margin_m);
}

TEST(RoutePlannerTest, AvoidsCylindersAndSeveralBuildings) {
  const std::vector<Obstacle> obs = {cylinder("c1", Vec3(6, 6, 0), 2.5, 16),
                                     box("b1", Vec3(11, 13, 0), Vec3(16, 17, 14)),
                                     cylinder("c2", Vec3(15, 9, 0), 1.5, 19)};
  const RouteRequest r = paperRequest(&obs);
  const RouteResult res = planNominalRoute(r);
  expectRouteShape(r, res);
  EXPECT_GE(sampledClearance(r.start, res.waypoints, obs, 0.01), r.clearance_margin_m);
}

TEST(RoutePlannerTest, DeterministicForTheSameSeedInOneProcess) {
  const std::vector<Obstacle> obs = {box("tower", Vec3(7, 7, 0), Vec3(13, 13, 18)),
                                     cylinder("c", Vec3(16, 4, 0), 2, 19)};
  RouteRequest r = paperRequest(&obs);
  const RouteResult a = planNominalRoute(r);
  r.seed = 12345;
  const RouteResult other = planNominalRoute(r);
  r.seed = 7;
  const RouteResult b = planNominalRoute(r);
  const RouteResult c = planNominalRoute(r);
  ASSERT_EQ(a.status, RouteResult::Status::kOk);
  ASSERT_EQ(other.status, RouteResult::Status::kOk);
  EXPECT_EQ(a.waypoints, b.waypoints);  // exact, bit for bit
  EXPECT_EQ(a.waypoints, c.waypoints);
  EXPECT_GE(sampledClearance(r.start, other.waypoints, obs, 0.01), r.clearance_margin_m);
}

TEST(RoutePlannerTest, BlockedColumns) {
  const std::vector<Obstacle> over_goal = {box("roof", Vec3(18, 18, 5), Vec3(22, 22, 8))};
  RouteResult res = planNominalRoute(paperRequest(&over_goal));
  EXPECT_EQ(res.status, RouteResult::Status::kGoalBlocked);
  EXPECT_NE(res.message.find("roof"), std::string::npos) << res.message;
  EXPECT_TRUE(res.waypoints.empty());
  // Within the margin of the landing column, not on it.
  const std::vector<Obstacle> near_goal = {cylinder("pole", Vec3(21.5, 20.3, 0), 0.5, 20)};
  EXPECT_EQ(planNominalRoute(paperRequest(&near_goal)).status, RouteResult::Status::kGoalBlocked);
  const std::vector<Obstacle> over_start = {box("canopy", Vec3(-1, -1, 3), Vec3(1, 1, 4))};
  res = planNominalRoute(paperRequest(&over_start));
  EXPECT_EQ(res.status, RouteResult::Status::kStartBlocked);
  EXPECT_NE(res.message.find("canopy"), std::string::npos) << res.message;
}

TEST(RoutePlannerTest, ABudgetTooSmallForTheDetourIsNoPathAndSaysSo) {
  // The tower needs a sampled detour; one evaluation cannot find it, every time.
  const std::vector<Obstacle> obs = {box("tower", Vec3(7, 7, 0), Vec3(13, 13, 18))};
  RouteRequest r = paperRequest(&obs);
  r.max_evaluations = 1;
  for (int k = 0; k < 3; ++k) {
    const RouteResult res = planNominalRoute(r);
    EXPECT_EQ(res.status, RouteResult::Status::kNoPath);
    EXPECT_NE(res.message.find("budget of 1 evaluations exhausted"), std::string::npos)
        << res.message;
  }
  r.max_evaluations = 20000;
  EXPECT_EQ(planNominalRoute(r).status, RouteResult::Status::kOk);
}

TEST(RoutePlannerTest, CountsItsObstacleChecksAndStopsAtTheWorkBudget) {
  const std::vector<Obstacle> obs = {box("tower", Vec3(7, 7, 0), Vec3(13, 13, 18)),
                                     cylinder("mast", Vec3(-5, 20, 0), 1, 19)};
  RouteRequest r = paperRequest(&obs);
  const RouteResult free_run = planNominalRoute(r);
  ASSERT_EQ(free_run.status, RouteResult::Status::kOk) << free_run.message;
  ASSERT_GT(free_run.obstacle_checks, 0);
  EXPECT_EQ(free_run.obstacle_checks % 2, 0);  // two obstacles per check
  // Exactly the checks it needs: the same route.
  r.max_obstacle_checks = free_run.obstacle_checks;
  const RouteResult exact = planNominalRoute(r);
  EXPECT_EQ(exact.status, RouteResult::Status::kOk);
  EXPECT_EQ(exact.waypoints, free_run.waypoints);
  EXPECT_EQ(exact.obstacle_checks, free_run.obstacle_checks);
  // Fewer: over budget, deterministically, and it stops there.
  r.max_obstacle_checks = free_run.obstacle_checks / 3;
  for (int k = 0; k < 2; ++k) {
    const RouteResult res = planNominalRoute(r);
    EXPECT_EQ(res.status, RouteResult::Status::kOverBudget);
    EXPECT_TRUE(res.waypoints.empty());
    EXPECT_NE(res.message.find("obstacle checks"), std::string::npos) << res.message;
    EXPECT_GT(res.obstacle_checks, r.max_obstacle_checks);
    EXPECT_LT(res.obstacle_checks, free_run.obstacle_checks);
  }
  // A straight route needs none.
  r = paperRequest(nullptr);
  r.max_obstacle_checks = 1;
  EXPECT_EQ(planNominalRoute(r).status, RouteResult::Status::kOk);
  r.max_obstacle_checks = 0;
  EXPECT_THROW(planNominalRoute(r), std::invalid_argument);
}

TEST(RoutePlannerTest, NoPathWhenWalledOff) {
  // A full-height wall across the airspace.
  const std::vector<Obstacle> obs = {box("wall", Vec3(-10, 9, 0), Vec3(30, 11, 20))};
  const RouteResult res = planNominalRoute(paperRequest(&obs));
  EXPECT_EQ(res.status, RouteResult::Status::kNoPath);
  EXPECT_TRUE(res.waypoints.empty());
  EXPECT_FALSE(res.message.empty());
}

TEST(RoutePlannerTest, RejectsInvalidRequests) {
  RouteRequest r = paperRequest(nullptr);
  r.clearance_margin_m = 0;
  EXPECT_THROW(planNominalRoute(r), std::invalid_argument);
  r = paperRequest(nullptr);
  r.max_evaluations = 0;
  EXPECT_THROW(planNominalRoute(r), std::invalid_argument);
  r = paperRequest(nullptr);
  r.goal = Vec3(40, 0, 0);
  try {
    planNominalRoute(r);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal (40, 0, 0)"), std::string::npos) << e.what();
  }
  r = paperRequest(nullptr);
  r.cruise_altitude_m = 25;
  EXPECT_THROW(planNominalRoute(r), std::invalid_argument);
  r = paperRequest(nullptr);
  r.start = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(planNominalRoute(r), std::invalid_argument);
}

TEST(RoutePlannerTest, SegmentObstacleDistanceIsExact) {
  const Obstacle b = box("b", Vec3(0, 0, 0), Vec3(2, 2, 2));
  EXPECT_NEAR(segmentObstacleDistance(Vec3(-3, 1, 1), Vec3(-1, 1, 1), b), 1.0, 1e-12);
  EXPECT_EQ(segmentObstacleDistance(Vec3(-3, 1, 1), Vec3(5, 1, 1), b), 0.0);  // passes through
  // Diagonal past the corner (2, 2): line x + y = 5 is 1/sqrt2 from it.
  EXPECT_NEAR(segmentObstacleDistance(Vec3(5, 0, 1), Vec3(0, 5, 1), b), std::sqrt(0.5), 1e-9);
  const Obstacle c = cylinder("c", Vec3(0, 0, 0), 1, 3);
  EXPECT_NEAR(segmentObstacleDistance(Vec3(-5, 2, 1), Vec3(5, 2, 1), c), 1.0, 1e-9);
  EXPECT_NEAR(segmentObstacleDistance(Vec3(-5, 0, 4), Vec3(5, 0, 4), c), 1.0, 1e-9);
  // Rising over the top disc: nearest to its rim (-1, 0, 3); the line z = 4.4 + 0.1 (x + 1)
  // passes 1.4 / sqrt(1.01) from it.
  EXPECT_NEAR(segmentObstacleDistance(Vec3(-5, 0, 4), Vec3(5, 0, 5), c), 1.4 / std::sqrt(1.01),
              1e-9);
}

TEST(RoutePlannerTest, SegmentClearAgreesWithTheExactDistance) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Obstacle> obstacles;
  for (int k = 0; k < 20; ++k) {
    const Vec3 c(u(gen), u(gen), 0.0);
    obstacles.push_back(k % 2 ? box("b", c, c + Vec3(2, 3, 10)) : cylinder("c", c, 1.5, 10));
  }
  int blocked = 0;
  for (int n = 0; n < 500; ++n) {
    const Vec3 a(u(gen), u(gen), 5.0), b(u(gen), u(gen), 5.0);
    const double margin = 0.5 + 0.01 * n;
    bool exact = true;
    for (const Obstacle& o : obstacles) exact = exact && segmentObstacleDistance(a, b, o) >= margin;
    EXPECT_EQ(segmentClear(a, b, obstacles, margin), exact) << n;
    blocked += exact ? 0 : 1;
  }
  EXPECT_GT(blocked, 50);  // both outcomes occur
  EXPECT_LT(blocked, 450);
}

}  // namespace
}  // namespace utm

#include "policy/orca_linear_program.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace utm::policy {
namespace {

OrcaPlane plane(const Vec3& point, const Vec3& normal) { return {point, normal.normalized()}; }

TEST(OrcaLinearProgramTest, WithoutPlanesReturnsThePreferredVelocityInsideTheSphere) {
  const OrcaSolution in = solveOrcaProgram({}, 5.0, Vec3(1, 2, 3));
  EXPECT_TRUE(in.feasible);
  EXPECT_EQ(in.velocity, Vec3(1, 2, 3));
  // Outside the sphere: its radial projection.
  const OrcaSolution out = solveOrcaProgram({}, 5.0, Vec3(0, 10, 0));
  EXPECT_LT((out.velocity - Vec3(0, 5, 0)).norm(), 1e-12);
}

TEST(OrcaLinearProgramTest, ProjectsOntoTheActivePlanes) {
  const std::vector<OrcaPlane> one = {plane(Vec3(1, 0, 0), Vec3(1, 0, 0))};  // v_x >= 1
  const OrcaSolution a = solveOrcaProgram(one, 10.0, Vec3(0, 2, 0));
  EXPECT_TRUE(a.feasible);
  EXPECT_LT((a.velocity - Vec3(1, 2, 0)).norm(), 1e-12);
  std::vector<OrcaPlane> three = one;
  three.push_back(plane(Vec3(0, 1, 0), Vec3(0, 1, 0)));  // v_y >= 1
  three.push_back(plane(Vec3(0, 0, 1), Vec3(0, 0, 1)));  // v_z >= 1
  const OrcaSolution b = solveOrcaProgram(three, 10.0, Vec3::Zero());
  EXPECT_TRUE(b.feasible);
  EXPECT_LT((b.velocity - Vec3(1, 1, 1)).norm(), 1e-12);
  EXPECT_LE(b.max_violation, 1e-12);
  // A slanted plane: v_x + v_y >= 2 from 0 -> (1, 1, 0).
  const OrcaSolution c = solveOrcaProgram(
      std::vector<OrcaPlane>{plane(Vec3(1, 1, 0), Vec3(1, 1, 0))}, 10.0, Vec3::Zero());
  EXPECT_LT((c.velocity - Vec3(1, 1, 0)).norm(), 1e-12);
}

TEST(OrcaLinearProgramTest, RespectsTheSpeedSphere) {
  // v_x >= 3 inside |v| <= 5, preferring far north: the point (3, 4, 0) of the cut circle.
  const std::vector<OrcaPlane> p = {plane(Vec3(3, 0, 0), Vec3(1, 0, 0))};
  const OrcaSolution s = solveOrcaProgram(p, 5.0, Vec3(0, 10, 0));
  EXPECT_TRUE(s.feasible);
  EXPECT_LT((s.velocity - Vec3(3, 4, 0)).norm(), 1e-9);
  // Two planes meeting on a line that leaves the sphere: x >= 3, y >= 3, prefer (0, 0, 10):
  // on the line x = y = 3, z = sqrt(25 - 18).
  const std::vector<OrcaPlane> q = {plane(Vec3(3, 0, 0), Vec3(1, 0, 0)),
                                    plane(Vec3(0, 3, 0), Vec3(0, 1, 0))};
  const OrcaSolution t = solveOrcaProgram(q, 5.0, Vec3(0, 0, 10));
  EXPECT_TRUE(t.feasible);
  EXPECT_LT((t.velocity - Vec3(3, 3, std::sqrt(7.0))).norm(), 1e-9);
}

TEST(OrcaLinearProgramTest, InfeasibleProgramFallsBackToLeastViolation) {
  // v_x >= 1 and v_x <= -1: no common velocity; least violation is v_x = 0 (1 m/s each).
  const std::vector<OrcaPlane> p = {plane(Vec3(1, 0, 0), Vec3(1, 0, 0)),
                                    plane(Vec3(-1, 0, 0), Vec3(-1, 0, 0))};
  const OrcaSolution s = solveOrcaProgram(p, 5.0, Vec3(0, 2, 0));
  EXPECT_FALSE(s.feasible);
  EXPECT_NEAR(s.velocity.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.max_violation, 1.0, 1e-9);
  EXPECT_LE(s.velocity.norm(), 5.0 + 1e-9);
  // A plane beyond the sphere: the closest the sphere gets, (5, 0, 0), violation 5.
  const OrcaSolution far = solveOrcaProgram(
      std::vector<OrcaPlane>{plane(Vec3(10, 0, 0), Vec3(1, 0, 0))}, 5.0, Vec3(0, 1, 0));
  EXPECT_FALSE(far.feasible);
  EXPECT_LT((far.velocity - Vec3(5, 0, 0)).norm(), 1e-9);
  EXPECT_NEAR(far.max_violation, 5.0, 1e-9);
  // Three planes of a triangle's outside (x >= 1, x + sqrt(3) y <= -2, x - sqrt(3) y <= -2):
  // the equal-violation point is on the x axis where all three are violated by the same amount.
  const double r3 = std::sqrt(3.0);
  const std::vector<OrcaPlane> tri = {plane(Vec3(1, 0, 0), Vec3(1, 0, 0)),
                                      plane(Vec3(-2, 0, 0), Vec3(-1, -r3, 0)),
                                      plane(Vec3(-2, 0, 0), Vec3(-1, r3, 0))};
  const OrcaSolution e = solveOrcaProgram(tri, 10.0, Vec3::Zero());
  EXPECT_FALSE(e.feasible);
  // violations: 1 - x and (x + 2) / 2 -> equal at x = 0, violation 1.
  EXPECT_NEAR(e.velocity.x(), 0.0, 1e-9);
  EXPECT_NEAR(e.velocity.y(), 0.0, 1e-9);
  EXPECT_NEAR(e.max_violation, 1.0, 1e-9);
}

// Random feasible programs: the solution satisfies every plane and the sphere, and no sampled
// velocity that does is closer to the preferred one.
TEST(OrcaLinearProgramTest, FeasibleSolutionIsTheClosestFeasibleVelocity) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double r = 5.0;
  for (int trial = 0; trial < 30; ++trial) {
    // Planes that all admit a known velocity `inside` (so the program is feasible).
    const Vec3 inside(u(rng) * 2, u(rng) * 2, u(rng) * 2);
    std::vector<OrcaPlane> planes;
    for (int k = 0; k < 5; ++k) {
      const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
      planes.push_back({inside - (0.1 + 2.0 * (u(rng) + 1.0)) * n, n});
    }
    const Vec3 pref(u(rng) * 8, u(rng) * 8, u(rng) * 8);
    const OrcaSolution s = solveOrcaProgram(planes, r, pref);
    ASSERT_TRUE(s.feasible) << trial;
    EXPECT_LE(s.velocity.norm(), r + 1e-9) << trial;
    for (const OrcaPlane& p : planes) EXPECT_GE(p.normal.dot(s.velocity - p.point), -1e-9);
    const double best = (s.velocity - pref).norm();
    for (int k = 0; k < 4000; ++k) {
      const Vec3 v(u(rng) * r, u(rng) * r, u(rng) * r);
      if (v.norm() > r) continue;
      bool ok = true;
      for (const OrcaPlane& p : planes) ok = ok && p.normal.dot(v - p.point) >= 0.0;
      if (ok) {
        EXPECT_GE((v - pref).norm(), best - 1e-9) << trial;
      }
    }
  }
}

}  // namespace
}  // namespace utm::policy

#include "utm/closest_approach.h"

#include <gtest/gtest.h>

#include <cmath>

namespace utm {
namespace {

TEST(ClosestApproachTest, HeadOnPassWithAnOffsetMeetsAtMidStep) {
  // Opposite 0.8 m moves 1.4 m apart laterally: 1.61 m apart at both ends, 1.4 m at tau 0.5.
  const Approach a =
      closestApproach(Vec3(-0.4, 0, 10), Vec3(0.4, 0, 10), Vec3(0.4, 1.4, 10), Vec3(-0.4, 1.4, 10));
  EXPECT_NEAR(a.distance_m, 1.4, 1e-12);
  EXPECT_NEAR(a.fraction, 0.5, 1e-12);
}

TEST(ClosestApproachTest, DivergingPairIsClosestAtTheStart) {
  const Approach a = closestApproach(Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(2, 0, 0), Vec3(3, 0, 0));
  EXPECT_DOUBLE_EQ(a.distance_m, 2.0);
  EXPECT_EQ(a.fraction, 0.0);
}

TEST(ClosestApproachTest, ClosingPairStillApartIsClosestAtTheEnd) {
  const Approach a = closestApproach(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0), Vec3(4, 0, 0));
  EXPECT_DOUBLE_EQ(a.distance_m, 3.0);
  EXPECT_EQ(a.fraction, 1.0);
}

TEST(ClosestApproachTest, ParallelMovesKeepTheirDistance) {
  const Approach a = closestApproach(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 2, 0), Vec3(1, 2, 0));
  EXPECT_DOUBLE_EQ(a.distance_m, 2.0);
  EXPECT_EQ(a.fraction, 0.0);
}

TEST(ClosestApproachTest, CrossingPathsAreTimedNotJustSegments) {
  // The segments touch at the origin, but the drones are there at different times.
  const Approach a = closestApproach(Vec3(-1, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0));
  // d(tau) = (1 - tau, tau, 0): minimum at tau 0.5, |(0.5, 0.5)|.
  EXPECT_NEAR(a.distance_m, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(a.fraction, 0.5, 1e-12);
}

TEST(ClosestApproachTest, IsSymmetricInTheTwoDrones) {
  const Vec3 a0(1, 2, 3), a1(1.5, 2.2, 3.1), b0(2, 1, 3.5), b1(1.2, 1.9, 3.0);
  const Approach x = closestApproach(a0, a1, b0, b1);
  const Approach y = closestApproach(b0, b1, a0, a1);
  EXPECT_DOUBLE_EQ(x.distance_m, y.distance_m);
  EXPECT_DOUBLE_EQ(x.fraction, y.fraction);
}

}  // namespace
}  // namespace utm

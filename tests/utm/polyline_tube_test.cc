#include "utm/polyline_tube.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace utm {
namespace {

// L-shaped tube: 100 m east, then 100 m north; 20 m wide, z in [0, 50].
PolylineTube lTube() {
  return PolylineTube({Vec2(0, 0), Vec2(100, 0), Vec2(100, 100)}, 20.0, 0, 50);
}

TEST(PolylineTubeTest, DistanceIsHorizontalToTheNearestSegment) {
  const PolylineTube t = lTube();
  EXPECT_DOUBLE_EQ(t.halfWidth(), 10.0);
  EXPECT_DOUBLE_EQ(t.distance(Vec3(50, 7, 30)), 7.0);   // z ignored
  EXPECT_DOUBLE_EQ(t.distance(Vec3(-3, 4, 0)), 5.0);    // round end cap
  EXPECT_DOUBLE_EQ(t.distance(Vec3(90, 60, 0)), 10.0);  // second leg
  const PolylineTube::Nearest n = t.nearest(Vec3(104, 30, 0));
  EXPECT_EQ(n.segment, 1);
  EXPECT_TRUE(n.point.isApprox(Vec2(100, 30)));
  EXPECT_DOUBLE_EQ(n.distance, 4.0);
}

TEST(PolylineTubeTest, ContainsChecksWidthAndAltitude) {
  const PolylineTube t = lTube();
  EXPECT_TRUE(t.contains(Vec3(50, 10, 0)));  // on the wall
  EXPECT_FALSE(t.contains(Vec3(50, 10.01, 20)));
  EXPECT_FALSE(t.contains(Vec3(50, 0, 50.01)));
  EXPECT_FALSE(t.contains(Vec3(50, 0, -0.01)));
  EXPECT_TRUE(t.contains(Vec3(107, -7, 10)));  // outer corner is rounded: sqrt(98) < 10
  EXPECT_FALSE(t.contains(Vec3(108, -8, 10)));
}

TEST(PolylineTubeTest, SegmentsCuttingTheInnerCornerAreRejected) {
  const PolylineTube t = lTube();
  // Inside one capsule: exact.
  EXPECT_TRUE(t.containsSegment(Vec3(0, 10, 20), Vec3(100, -10, 20)));
  // Across the bend, staying near the centreline.
  EXPECT_TRUE(t.containsSegment(Vec3(95, 0, 20), Vec3(100, 5, 20)));
  // Diagonal from the first leg to the second: its middle (around (75, 25)) is outside.
  EXPECT_FALSE(t.containsSegment(Vec3(50, 0, 20), Vec3(100, 50, 20)));
  // An end outside.
  EXPECT_FALSE(t.containsSegment(Vec3(50, 0, 20), Vec3(50, 11, 20)));
}

TEST(PolylineTubeTest, LongSegmentsAcrossCapsulesAreSampledWithinTheBound) {
  // Two collinear 10 km legs: a segment between them spans both capsules (no single capsule
  // holds both ends), so it is sampled: 20 km would be 40,000 samples at 0.5 m, capped at
  // kMaxSegmentSamples with a 4.9 m spacing that is still inside the 20 m half-width.
  const PolylineTube t({Vec2(0, 0), Vec2(10000, 0), Vec2(20000, 0)}, 40.0, 0, 50);
  EXPECT_TRUE(t.containsSegment(Vec3(0, 0, 20), Vec3(20000, 0, 20)));
  EXPECT_TRUE(t.containsSegment(Vec3(0, 15, 20), Vec3(20000, -15, 20)));
  EXPECT_FALSE(t.containsSegment(Vec3(0, 18, 20), Vec3(20000, 18, 20)));  // too near the wall
  EXPECT_FALSE(t.containsSegment(Vec3(0, 0, 20), Vec3(20000, 25, 20)));   // leaves the tube
}

TEST(PolylineTubeTest, BoundsCoverTheCapsules) {
  const Aabb b = lTube().bounds();
  EXPECT_TRUE(b.lo.isApprox(Vec3(-10, -10, 0)));
  EXPECT_TRUE(b.hi.isApprox(Vec3(110, 110, 50)));
}

TEST(PolylineTubeTest, RejectsInvalidGeometry) {
  EXPECT_THROW(PolylineTube({Vec2(0, 0)}, 10, 0, 1), std::invalid_argument);
  EXPECT_THROW(PolylineTube({Vec2(0, 0), Vec2(0, 0)}, 10, 0, 1), std::invalid_argument);
  EXPECT_THROW(PolylineTube({Vec2(0, 0), Vec2(1, 0)}, 0, 0, 1), std::invalid_argument);
  EXPECT_THROW(PolylineTube({Vec2(0, 0), Vec2(1, 0)}, 10, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace utm

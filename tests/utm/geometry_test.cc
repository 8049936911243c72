#include "utm/geometry.h"

#include <gtest/gtest.h>

namespace utm {
namespace {

Obstacle box(const Vec3& lo, const Vec3& hi) {
  Obstacle o;
  o.shape = Obstacle::Shape::kBox;
  o.box = Aabb{lo, hi};
  return o;
}

Obstacle cylinder(const Vec3& base, double radius, double height) {
  Obstacle o;
  o.shape = Obstacle::Shape::kCylinder;
  o.base = base;
  o.radius = radius;
  o.height = height;
  return o;
}

TEST(GeometryTest, SegmentThroughAThinWallHitsItThoughBothEndsAreOutside) {
  const Obstacle wall = box(Vec3(0, -5, 0), Vec3(0.2, 5, 10));
  const Vec3 a(-0.3, 0, 5), b(0.45, 0, 5);
  EXPECT_FALSE(wall.contains(a));
  EXPECT_FALSE(wall.contains(b));
  EXPECT_TRUE(wall.intersectsSegment(a, b));
  EXPECT_FALSE(wall.intersectsSegment(Vec3(-0.3, 0, 11), Vec3(0.45, 0, 11)));  // over it
  EXPECT_FALSE(wall.intersectsSegment(Vec3(-1, 0, 5), Vec3(-0.25, 0, 5)));     // short of it
}

TEST(GeometryTest, SegmentBoxTestAgreesWithThePointTestAtTheEnds) {
  const Obstacle b = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  EXPECT_TRUE(b.intersectsSegment(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)));
  EXPECT_TRUE(b.intersectsSegment(Vec3(1, 1, 1), Vec3(2, 2, 2)));  // touches the corner
  EXPECT_FALSE(b.intersectsSegment(Vec3(1.01, 0, 0), Vec3(1.01, 1, 1)));
  EXPECT_FALSE(b.intersectsSegment(Vec3(2, 2, 2), Vec3(2, 2, 2)));
}

TEST(GeometryTest, SegmentPastACylinderMissesAndThroughItHits) {
  const Obstacle c = cylinder(Vec3(0, 0, 0), 0.3, 10);
  EXPECT_TRUE(c.intersectsSegment(Vec3(-0.5, 0, 5), Vec3(0.5, 0, 5)));
  EXPECT_FALSE(c.intersectsSegment(Vec3(-0.5, 0.31, 5), Vec3(0.5, 0.31, 5)));
  EXPECT_FALSE(c.intersectsSegment(Vec3(-0.5, 0, 10.1), Vec3(0.5, 0, 10.1)));
  // Descending onto the top disc, and a vertical segment beside the axis.
  EXPECT_TRUE(c.intersectsSegment(Vec3(0.1, 0, 10.5), Vec3(0.1, 0, 9.9)));
  EXPECT_FALSE(c.intersectsSegment(Vec3(0.4, 0, 12), Vec3(0.4, 0, 1)));
  // Diagonal entering through the side below the top.
  EXPECT_TRUE(c.intersectsSegment(Vec3(-1, 0, 11), Vec3(0, 0, 9)));
}

}  // namespace
}  // namespace utm

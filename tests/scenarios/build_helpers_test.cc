#include "scenarios/build_helpers.h"

#include <gtest/gtest.h>

namespace utm::scenario {
namespace {

TEST(BuildHelpersTest, PolylineLengthStartsAtTheStart) {
  EXPECT_DOUBLE_EQ(polylineLength(utm::Vec3(0, 0, 0), {}), 0.0);
  EXPECT_DOUBLE_EQ(polylineLength(utm::Vec3(0, 0, 0), {utm::Vec3(0, 0, 10), utm::Vec3(30, 40, 10)}),
                   60.0);
}

TEST(BuildHelpersTest, LayersSpreadEvenlyOrSitInTheMiddle) {
  CorridorScenario c;
  c.set_altitude_min_m(20);
  c.set_altitude_max_m(40);
  c.set_altitude_layers(3);
  EXPECT_DOUBLE_EQ(layerAltitude(c, 0), 20.0);
  EXPECT_DOUBLE_EQ(layerAltitude(c, 1), 30.0);
  EXPECT_DOUBLE_EQ(layerAltitude(c, 2), 40.0);
  c.set_altitude_layers(1);
  EXPECT_DOUBLE_EQ(layerAltitude(c, 0), 30.0);
}

TEST(BuildHelpersTest, TubeSpansGroundToBandTopPlusHeadroom) {
  CorridorScenario c;
  c.set_altitude_max_m(40);
  Point2* p = c.mutable_tube()->add_centreline();
  p->set_x(0);
  p->set_y(0);
  p = c.mutable_tube()->add_centreline();
  p->set_x(10);
  p->set_y(0);
  c.mutable_tube()->set_width_m(8);
  const utm::PolylineTube t = toTube(c);
  EXPECT_DOUBLE_EQ(t.floor(), 0.0);
  EXPECT_DOUBLE_EQ(t.ceiling(), 50.0);
  EXPECT_DOUBLE_EQ(t.halfWidth(), 4.0);
}

}  // namespace
}  // namespace utm::scenario

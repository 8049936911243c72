#include "tools/experiments/wilson.h"

#include <gtest/gtest.h>

namespace utm::experiments {
namespace {

// Reference values: Wilson score interval, z = 1.959964 (e.g. Newcombe 1998, Table I).
TEST(WilsonTest, MatchesPublishedIntervals) {
  const RateInterval a = wilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(a.rate, 0.0);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_NEAR(a.hi, 0.2775, 5e-5);
  const RateInterval b = wilsonInterval(5, 10);
  EXPECT_NEAR(b.lo, 0.2366, 5e-5);
  EXPECT_NEAR(b.hi, 0.7634, 5e-5);
  const RateInterval c = wilsonInterval(81, 263);
  EXPECT_NEAR(c.lo, 0.2553, 5e-5);
  EXPECT_NEAR(c.hi, 0.3662, 5e-5);
}

TEST(WilsonTest, StaysInsideTheUnitIntervalAndNarrowsWithTrials) {
  const RateInterval all = wilsonInterval(1000, 1000);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  EXPECT_LT(all.lo, 1.0);
  EXPECT_GT(all.lo, 0.99);
  EXPECT_LT(wilsonInterval(500, 1000).hi - wilsonInterval(500, 1000).lo,
            wilsonInterval(50, 100).hi - wilsonInterval(50, 100).lo);
  const RateInterval none = wilsonInterval(0, 0);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_DOUBLE_EQ(none.hi, 1.0);
}

}  // namespace
}  // namespace utm::experiments

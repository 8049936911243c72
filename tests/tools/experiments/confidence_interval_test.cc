#include "tools/experiments/confidence_interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace utm::experiments {
namespace {

TEST(ConfidenceIntervalTest, StudentTQuantilesMatchTables) {
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.975, 2), 4.3027, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.975, 9), 2.2622, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.975, 29), 2.0452, 1e-4);
  EXPECT_NEAR(studentTQuantile(0.975, 1000), 1.9623, 1e-4);
  EXPECT_THROW(studentTQuantile(0.975, 0), std::invalid_argument);
  EXPECT_THROW(studentTQuantile(1.0, 3), std::invalid_argument);
}

TEST(ConfidenceIntervalTest, ThreeSamplesWithUnitDeviation) {
  // mean 0, s = 1, n = 3: half width t_{0.975,2} / sqrt(3) = 4.3027 / 1.7321 = 2.4841.
  const std::vector<double> v = {-1.0, 0.0, 1.0};
  const MeanInterval m = meanInterval(v);
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(m.mean, 0.0);
  EXPECT_NEAR(m.hi, 2.4841, 1e-4);
  EXPECT_NEAR(m.lo, -2.4841, 1e-4);
  // Shifted and scaled: mean 10, s = 2, n = 4 -> 10 +- 3.1824 * 2 / 2.
  const std::vector<double> w = {8.0, 10.0, 10.0, 12.0};  // s^2 = (4 + 0 + 0 + 4) / 3
  const MeanInterval k = meanInterval(w);
  EXPECT_DOUBLE_EQ(k.mean, 10.0);
  EXPECT_NEAR(k.hi - k.mean, 3.1824 * std::sqrt(8.0 / 3.0) / 2.0, 1e-4);
}

TEST(ConfidenceIntervalTest, UndefinedWithOneSampleOrANonFiniteOne) {
  const std::vector<double> one = {3.5};
  const MeanInterval a = meanInterval(one);
  EXPECT_DOUBLE_EQ(a.mean, 3.5);
  EXPECT_TRUE(std::isnan(a.lo));
  EXPECT_TRUE(std::isnan(a.hi));
  const std::vector<double> bad = {1.0, NAN, 2.0};
  const MeanInterval b = meanInterval(bad);
  EXPECT_TRUE(std::isnan(b.mean));
  EXPECT_TRUE(std::isnan(b.lo));
  EXPECT_TRUE(std::isnan(meanInterval(std::vector<double>{}).mean));
  // Equal samples: a zero-width interval.
  const MeanInterval c = meanInterval(std::vector<double>{2.0, 2.0});
  EXPECT_DOUBLE_EQ(c.lo, 2.0);
  EXPECT_DOUBLE_EQ(c.hi, 2.0);
}

}  // namespace
}  // namespace utm::experiments

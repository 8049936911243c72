#include "xai/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace utm::xai {
namespace {

TEST(StatsTest, AverageRanksWithTies) {
  const std::vector<double> v{10, 20, 20, 30, 5};
  const auto r = averageRanks(v);
  EXPECT_EQ(r, (std::vector<double>{2, 3.5, 3.5, 5, 1}));
  const std::vector<double> all{7, 7, 7};
  EXPECT_EQ(averageRanks(all), (std::vector<double>{2, 2, 2}));
}

TEST(StatsTest, SpearmanHandComputedWithTies) {
  // ranks x = {1, 2.5, 2.5, 4}, ranks y = {1, 3, 2, 4} -> 4.5 / sqrt(4.5 * 5) = 3 / sqrt(10).
  const std::vector<double> x{1, 2, 2, 3}, y{1, 3, 2, 4};
  EXPECT_NEAR(spearman(x, y), 3.0 / std::sqrt(10.0), 1e-12);
  // ranks x = {1.5, 1.5, 3, 4}, ranks y = {3, 1.5, 1.5, 4} -> 2.25 / 4.5 = 0.5.
  const std::vector<double> x2{1, 1, 2, 3}, y2{2, 1, 1, 3};
  EXPECT_NEAR(spearman(x2, y2), 0.5, 1e-12);
}

TEST(StatsTest, SpearmanPerfectAndReversedAndConstant) {
  const std::vector<double> x{1, 5, 3, 9}, y{2, 50, 7, 1000}, z{9, 1, 4, 0};
  EXPECT_DOUBLE_EQ(spearman(x, y), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, z), -1.0);
  const std::vector<double> c{2, 2, 2, 2};
  EXPECT_TRUE(std::isnan(spearman(x, c)));
  EXPECT_THROW(spearman(std::vector<double>{1}, std::vector<double>{2}), std::invalid_argument);
  EXPECT_THROW(spearman(x, std::vector<double>{1, 2}), std::invalid_argument);
}

TEST(StatsTest, KendallTauBHandComputedWithTies) {
  // C = 5, D = 0, one pair tied in x: 5 / sqrt(5 * 6).
  const std::vector<double> x{1, 2, 2, 3}, y{1, 3, 2, 4};
  EXPECT_NEAR(kendallTauB(x, y), 5.0 / std::sqrt(30.0), 1e-12);
  // C = 3, D = 1, one tie in x, one in y: 2 / sqrt(5 * 5) = 0.4.
  const std::vector<double> x2{1, 1, 2, 3}, y2{2, 1, 1, 3};
  EXPECT_NEAR(kendallTauB(x2, y2), 0.4, 1e-12);
  // No ties: tau-b = tau-a; {1,2,3} vs {1,3,2}: C = 2, D = 1 -> 1/3.
  EXPECT_NEAR(kendallTauB(std::vector<double>{1, 2, 3}, std::vector<double>{1, 3, 2}), 1.0 / 3.0,
              1e-12);
  EXPECT_TRUE(std::isnan(kendallTauB(x, std::vector<double>{1, 1, 1, 1})));
}

TEST(StatsTest, MeanStdPercentileAndArea) {
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};
  const MeanStd ms = meanStd(v);
  EXPECT_DOUBLE_EQ(ms.mean, 5.0);
  EXPECT_NEAR(ms.std, std::sqrt(32.0 / 7.0), 1e-12);
  EXPECT_EQ(ms.n, 8);
  EXPECT_DOUBLE_EQ(meanStd(std::vector<double>{3}).std, 0.0);
  const std::vector<double> p{10, 0, 30, 20};  // sorted 0 10 20 30
  EXPECT_DOUBLE_EQ(percentile(p, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(percentile(p, 1.0), 30.0);
  EXPECT_DOUBLE_EQ(percentile(p, 0.5), 15.0);
  EXPECT_NEAR(percentile(p, 0.05), 1.5, 1e-12);
  EXPECT_THROW(percentile(p, 1.5), std::invalid_argument);
  EXPECT_THROW(percentile(std::vector<double>{}, 0.5), std::invalid_argument);
  const std::vector<double> x{0, 0.5, 1}, y{1, 1, 0};
  EXPECT_DOUBLE_EQ(trapezoidArea(x, y), 0.75);
  EXPECT_EQ(descendingOrder(std::vector<double>{1, 3, 3, 2}), (std::vector<int>{1, 2, 3, 0}));
}

}  // namespace
}  // namespace utm::xai

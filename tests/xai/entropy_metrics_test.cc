#include "xai/entropy_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace utm::xai {
namespace {

Decision withProbs(std::vector<double> p, int step = 0) {
  Decision d;
  d.step = step;
  d.probs = std::move(p);
  return d;
}

TEST(EntropyMetricsTest, EntropyOfUniformAndOneHot) {
  EXPECT_NEAR(entropy(std::vector<double>(6, 1.0 / 6)), std::log(6.0), 1e-12);
  EXPECT_DOUBLE_EQ(entropy(std::vector<double>{0, 1, 0, 0, 0, 0}), 0.0);
  EXPECT_NEAR(entropy(std::vector<double>{0.5, 0.5}), std::log(2.0), 1e-12);
}

TEST(EntropyMetricsTest, TransparencyOfUniformIsZeroAndOfOneHotIsOne) {
  std::vector<Decision> uniform(10, withProbs(std::vector<double>(6, 1.0 / 6)));
  EXPECT_NEAR(decisionTransparency(uniform, 6), 0.0, 1e-12);
  std::vector<Decision> onehot;
  for (int i = 0; i < 6; ++i) {
    std::vector<double> p(6, 0.0);
    p[i] = 1.0;
    onehot.push_back(withProbs(p));
  }
  EXPECT_DOUBLE_EQ(decisionTransparency(onehot, 6), 1.0);
  // Half uniform, half one-hot: 1 - 0.5.
  std::vector<Decision> mixed{uniform[0], onehot[0]};
  EXPECT_NEAR(decisionTransparency(mixed, 6), 0.5, 1e-12);
  EXPECT_THROW(decisionTransparency(mixed, 1), std::invalid_argument);
  EXPECT_TRUE(std::isnan(decisionTransparency(std::vector<Decision>{}, 6)));
}

TEST(EntropyMetricsTest, ConfidentRatioOnHandMadeSet) {
  const std::vector<Decision> d{withProbs({0.95, 0.05}), withProbs({0.15, 0.85}),
                                withProbs({0.5, 0.5}), withProbs({1.0, 0.0})};
  EXPECT_DOUBLE_EQ(confidentRatio(d, 0.9), 0.5);
  EXPECT_DOUBLE_EQ(confidentRatio(d, 0.85), 0.75);
  EXPECT_DOUBLE_EQ(confidentRatio(d, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(confidentRatio(d, 1.0), 0.25);
  EXPECT_THROW(confidentRatio(d, 0.0), std::invalid_argument);
  EXPECT_THROW(confidentRatio(d, 1.1), std::invalid_argument);
  const auto curve = confidentRatioCurve(d, defaultConfidenceThresholds());
  ASSERT_EQ(curve.size(), defaultConfidenceThresholds().size());
  for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_LE(curve[i].ratio, curve[i - 1].ratio);
}

TEST(EntropyMetricsTest, EntropyOverEpisodeGroupsBySteps) {
  const std::vector<Decision> d{withProbs({0.5, 0.5}, 1), withProbs({1.0, 0.0}, 0),
                                withProbs({1.0, 0.0}, 1), withProbs({0.5, 0.5}, 0)};
  const auto e = entropyOverEpisode(d);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].step, 0);
  EXPECT_EQ(e[0].count, 2);
  EXPECT_NEAR(e[0].mean_entropy, 0.5 * std::log(2.0), 1e-12);
  EXPECT_NEAR(e[0].mean_max_prob, 0.75, 1e-12);
  EXPECT_NEAR(e[1].std_entropy, std::sqrt(2.0) * 0.5 * std::log(2.0), 1e-12);
}

}  // namespace
}  // namespace utm::xai

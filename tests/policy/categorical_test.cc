#include "policy/categorical.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "utm/rng.h"

namespace utm::policy {
namespace {

TEST(CategoricalTest, SoftmaxKnownValues) {
  const std::vector<double> z{1.0, 2.0, 3.0};
  std::vector<double> p(3);
  softmax<double>(z, p);
  EXPECT_NEAR(p[0], 0.0900305731703805, 1e-12);
  EXPECT_NEAR(p[1], 0.2447284710547976, 1e-12);
  EXPECT_NEAR(p[2], 0.6652409557748219, 1e-12);
  std::vector<double> lp(3);
  logSoftmax<double>(z, lp);
  EXPECT_NEAR(lp[2], std::log(0.6652409557748219), 1e-12);
  EXPECT_NEAR(logProb<double>(z, 0), -2.4076059644443806, 1e-12);
}

TEST(CategoricalTest, EntropyKnownValues) {
  const std::vector<double> uniform(6, 0.7);
  EXPECT_NEAR(entropy<double>(uniform), std::log(6.0), 1e-12);
  const std::vector<double> z{1.0, 2.0, 3.0};
  EXPECT_NEAR(entropy<double>(z), 0.8323955818399389, 1e-12);
  const std::vector<float> peaked{0.0f, 100.0f, 0.0f};
  EXPECT_NEAR(entropy<float>(peaked), 0.0f, 1e-6f);
}

TEST(CategoricalTest, StableForLargeLogits) {
  const std::vector<float> z{1000.0f, 0.0f, -1000.0f};
  std::vector<float> p(3);
  softmax<float>(z, p);
  EXPECT_FLOAT_EQ(p[0], 1.0f);
  EXPECT_FLOAT_EQ(p[2], 0.0f);
  EXPECT_TRUE(std::isfinite(logProb<float>(z, 2)));
  EXPECT_NEAR(logProb<float>(z, 2), -2000.0f, 1e-2f);
}

TEST(CategoricalTest, ArgmaxTakesFirstOfTies) {
  const std::vector<float> z{0.5f, 2.0f, 2.0f, -1.0f};
  EXPECT_EQ(argmax<float>(z), 1);
}

TEST(CategoricalTest, SampleInvertsTheCdf) {
  const std::vector<double> z{std::log(0.2), std::log(0.5), std::log(0.3)};
  EXPECT_EQ(sample<double>(z, 0.0), 0);
  EXPECT_EQ(sample<double>(z, 0.1999), 0);
  EXPECT_EQ(sample<double>(z, 0.2001), 1);
  EXPECT_EQ(sample<double>(z, 0.6999), 1);
  EXPECT_EQ(sample<double>(z, 0.7001), 2);
  EXPECT_EQ(sample<double>(z, 0.9999999999), 2);
}

TEST(CategoricalTest, SampleFrequenciesMatchProbabilities) {
  const std::vector<float> z{0.0f, 1.0f, -1.0f, 0.5f};
  std::vector<float> p(4);
  softmax<float>(z, p);
  utm::Rng rng(99);
  std::vector<int> counts(4, 0);
  const int n = 200000;
  for (int i = 0; i < n; ++i) ++counts[sample<float>(z, rng)];
  for (int k = 0; k < 4; ++k) {
    const double sd = std::sqrt(p[k] * (1 - p[k]) / n);
    EXPECT_NEAR(counts[k] / static_cast<double>(n), p[k], 5 * sd) << k;
  }
}

}  // namespace
}  // namespace utm::policy

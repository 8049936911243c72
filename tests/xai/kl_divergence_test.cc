#include "xai/kl_divergence.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

TEST(KlDivergenceTest, IdenticalDistributionsAndPoliciesGiveZero) {
  const std::vector<double> p{0.2, 0.3, 0.5};
  EXPECT_DOUBLE_EQ(klDivergence(p, p), 0.0);
  const testing::TanhMlp m(4, 6, 3, 5);
  const auto decisions = testing::syntheticDecisions(m, 3, 10, 4);
  const auto r = policyDivergence(m, m, decisions, {});
  EXPECT_EQ(r.states, 30);
  EXPECT_NEAR(r.mean, 0.0, 1e-12);
  EXPECT_NEAR(r.max, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.greedy_disagreement, 0.0);
}

TEST(KlDivergenceTest, HandComputedCase) {
  // 0.5 ln(0.5/0.25) + 0.5 ln(0.5/0.75).
  const double expect = 0.5 * std::log(2.0) + 0.5 * std::log(0.5 / 0.75);
  EXPECT_NEAR(klDivergence(std::vector<double>{0.5, 0.5}, std::vector<double>{0.25, 0.75}), expect,
              1e-12);
  // Same distributions as logits: softmax(0,0) = (0.5,0.5); softmax(0, ln 3) = (0.25, 0.75).
  const std::vector<float> zp{0.0f, 0.0f}, zq{0.0f, static_cast<float>(std::log(3.0))};
  EXPECT_NEAR(klFromLogits(zp, zq), expect, 1e-7);
  EXPECT_TRUE(
      std::isinf(klDivergence(std::vector<double>{0.5, 0.5}, std::vector<double>{1.0, 0.0})));
  EXPECT_DOUBLE_EQ(klDivergence(std::vector<double>{1.0, 0.0}, std::vector<double>{0.5, 0.5}),
                   std::log(2.0));
}

TEST(KlDivergenceTest, PolicyDivergenceOfDifferentModelsAndDistanceBins) {
  // P: logits (x0, 0); B: logits (0, 0) -> KL = KL(softmax(x0,0) || uniform).
  const testing::LinearModel p(1, 2, {1.0, 0.0});
  const testing::LinearModel b(1, 2, {0.0, 0.0});
  std::vector<Decision> d(2);
  d[0].obs = {0.0f};
  d[0].adversary_distance = 3.0;
  d[1].obs = {-2.0f};  // softmax(-2, 0): same KL as (2, 0), argmax 1 vs 0
  d[1].adversary_distance = 12.0;
  const std::vector<double> edges{0.0, 5.0, 10.0, 15.0};
  const auto r = policyDivergence(p, b, d, edges);
  const double p1 = 1.0 / (1.0 + std::exp(-2.0));
  const double kl1 = p1 * std::log(2 * p1) + (1 - p1) * std::log(2 * (1 - p1));
  EXPECT_NEAR(r.per_state[0], 0.0, 1e-12);
  EXPECT_NEAR(r.per_state[1], kl1, 1e-6);
  EXPECT_NEAR(r.mean, kl1 / 2, 1e-6);
  EXPECT_DOUBLE_EQ(r.greedy_disagreement, 0.5);
  ASSERT_EQ(r.by_distance.size(), 3u);
  EXPECT_NEAR(r.by_distance[0], 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.by_distance[1]));
  EXPECT_NEAR(r.by_distance[2], kl1, 1e-6);
  const testing::LinearModel wrong(2, 2, {0, 0, 0, 0});
  EXPECT_THROW(policyDivergence(p, wrong, d, edges), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai

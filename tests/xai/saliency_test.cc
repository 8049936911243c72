#include "xai/saliency.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"
#include "xai/grouped_saliency.h"

namespace utm::xai {
namespace {

using testing::LinearModel;
using testing::TanhMlp;

TEST(SaliencyTest, LinearModelSaliencyEqualsAbsoluteWeights) {
  const LinearModel m(3, 2, {0.5, -2.0, 0.0, 1.5, 0.25, -3.0});
  const std::vector<float> obs{1.0f, -4.0f, 2.0f};
  std::vector<double> s(3);
  saliency(m, obs, 0, AttributionTarget::kChosenLogit, s);
  EXPECT_DOUBLE_EQ(s[0], 0.5);
  EXPECT_DOUBLE_EQ(s[1], 2.0);
  EXPECT_DOUBLE_EQ(s[2], 0.0);
  saliency(m, obs, 1, AttributionTarget::kChosenLogit, s);
  EXPECT_DOUBLE_EQ(s[0], 1.5);
  EXPECT_DOUBLE_EQ(s[1], 0.25);
  EXPECT_DOUBLE_EQ(s[2], 3.0);
}

TEST(SaliencyTest, LogProbTargetOfLinearModel) {
  // d log pi_a / dx = w_a - sum_b pi_b w_b.
  const LinearModel m(2, 2, {1.0, 0.0, 0.0, 1.0});
  const std::vector<float> obs{0.3f, -0.2f};
  const auto pi = actionProbabilities(m, obs);
  std::vector<double> g(2);
  targetGradient(m, obs, 0, AttributionTarget::kLogProb, g);
  EXPECT_NEAR(g[0], 1.0 - pi[0], 1e-6);
  EXPECT_NEAR(g[1], -pi[1], 1e-6);
  EXPECT_NEAR(targetValue(m, obs, 0, AttributionTarget::kLogProb), std::log(pi[0]), 1e-6);
  EXPECT_NEAR(targetValue(m, obs, 1, AttributionTarget::kChosenLogit), -0.2, 1e-6);
}

TEST(SaliencyTest, MlpGradientMatchesFiniteDifference) {
  const TanhMlp m(5, 8, 3, 42);
  std::vector<float> obs{0.1f, -0.3f, 0.7f, 0.2f, -1.1f};
  for (auto target : {AttributionTarget::kChosenLogit, AttributionTarget::kLogProb}) {
    std::vector<double> g(5);
    targetGradient(m, obs, 2, target, g);
    for (int j = 0; j < 5; ++j) {
      auto xp = obs, xm = obs;
      xp[j] += 1e-2f;
      xm[j] -= 1e-2f;
      const double fd =
          (targetValue(m, xp, 2, target) - targetValue(m, xm, 2, target)) / (xp[j] - xm[j]);
      EXPECT_NEAR(g[j], fd, 2e-3) << "feature " << j << " target " << targetName(target);
    }
  }
}

TEST(SaliencyTest, MatrixAndSummaryAverageOverDecisions) {
  const LinearModel m(3, 2, {1.0, -2.0, 0.5, 3.0, 0.0, -1.0});
  const auto decisions = testing::syntheticDecisions(m, 2, 5, 1);
  const auto mat = saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit);
  ASSERT_EQ(mat.rows, 10);
  ASSERT_EQ(mat.cols, 3);
  std::vector<double> expect(3, 0.0);
  for (const auto& d : decisions) {
    for (int j = 0; j < 3; ++j) expect[j] += std::abs(m.weight(d.action, j)) / 10.0;
  }
  const auto s = summariseSaliency(mat);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.mean_abs[j], expect[j], 1e-12);
  EXPECT_EQ(s.rank[s.order[0]], 1);
  EXPECT_GE(s.mean_abs[s.order[0]], s.mean_abs[s.order[1]]);
}

TEST(GroupedSaliencyTest, SumMeanAndShare) {
  const std::vector<FeatureInfo> f{{"a", "own"}, {"b", "adv"}, {"c", "own"}, {"d", "goal"}};
  const std::vector<double> s{1.0, 2.0, 3.0, 4.0};
  const auto g = groupSaliency(f, s);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].group, "own");
  EXPECT_EQ(g[0].num_features, 2);
  EXPECT_DOUBLE_EQ(g[0].sum, 4.0);
  EXPECT_DOUBLE_EQ(g[0].mean, 2.0);
  EXPECT_DOUBLE_EQ(g[0].share, 0.4);
  EXPECT_EQ(g[1].group, "adv");
  EXPECT_EQ(g[2].group, "goal");
  EXPECT_DOUBLE_EQ(g[2].share, 0.4);
  EXPECT_THROW(groupSaliency(f, std::vector<double>{1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai

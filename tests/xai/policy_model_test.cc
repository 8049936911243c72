#include "xai/policy_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"
#include "xai/decision.h"

namespace utm::xai {
namespace {

TEST(PolicyModelTest, SoftmaxAndLogSoftmaxAreStable) {
  const std::vector<float> z{1000.0f, 1000.0f, -1000.0f};
  std::vector<double> p(3), lp(3);
  softmax(z, p);
  logSoftmax(z, lp);
  EXPECT_NEAR(p[0], 0.5, 1e-12);
  EXPECT_NEAR(p[2], 0.0, 1e-12);
  EXPECT_NEAR(lp[0], std::log(0.5), 1e-12);
  EXPECT_NEAR(lp[2], -2000.0 - std::log(2.0), 1e-9);
  EXPECT_EQ(argmax(p), 0);
}

TEST(PolicyModelTest, DefaultLogProbGradientMatchesFiniteDifference) {
  const testing::TanhMlp m(4, 7, 3, 77, 1.5);
  const std::vector<float> obs{0.4f, -0.8f, 0.1f, 1.2f};
  std::vector<float> g(4);
  m.logProbGradient(obs, 1, g);
  for (int j = 0; j < 4; ++j) {
    auto xp = obs, xm = obs;
    const float h = 1e-2f;
    xp[j] += h;
    xm[j] -= h;
    const double fd =
        (std::log(actionProbabilities(m, xp)[1]) - std::log(actionProbabilities(m, xm)[1])) /
        (xp[j] - xm[j]);
    EXPECT_NEAR(g[j], fd, 2e-3);
  }
}

TEST(PolicyModelTest, BatchLogitsMatchesSingleCalls) {
  const testing::TanhMlp m(3, 5, 2, 8);
  const std::vector<float> obs{0.1f, 0.2f, 0.3f, -1.0f, 0.5f, 2.0f};
  std::vector<float> out(4), one(2);
  m.batchLogits(obs, 2, out);
  m.logits(std::span<const float>(obs).subspan(3, 3), one);
  EXPECT_FLOAT_EQ(out[2], one[0]);
  EXPECT_FLOAT_EQ(out[3], one[1]);
  EXPECT_EQ(greedyAction(m, std::span<const float>(obs).subspan(3, 3)), one[0] >= one[1] ? 0 : 1);
}

TEST(DecisionTest, FillValidateAndMean) {
  const testing::LinearModel m(2, 2, {1, 0, 0, 1});
  std::vector<Decision> d(2);
  d[0].obs = {1.0f, 3.0f};
  d[1].obs = {3.0f, -1.0f};
  fillProbabilities(m, d);
  EXPECT_NO_THROW(validateDecisions(m, d));
  EXPECT_NEAR(d[0].probs[1], 1.0 / (1.0 + std::exp(-2.0)), 1e-7);
  EXPECT_EQ(meanObservation(d, 2), (std::vector<float>{2.0f, 1.0f}));
  auto bad = d;
  bad[1].action = 2;
  EXPECT_THROW(validateDecisions(m, bad), std::invalid_argument);
  bad = d;
  bad[0].obs.push_back(0.0f);
  EXPECT_THROW(validateDecisions(m, bad), std::invalid_argument);
  bad = d;
  bad[0].probs = {0.7, 0.7};
  EXPECT_THROW(validateDecisions(m, bad), std::invalid_argument);
  bad = d;
  bad[0].obs[0] = std::nanf("");
  EXPECT_THROW(validateDecisions(m, bad), std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai

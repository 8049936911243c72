#include "xai/integrated_gradients.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/xai/test_models.h"

namespace utm::xai {
namespace {

using testing::LinearModel;
using testing::TanhMlp;

TEST(IntegratedGradientsTest, LinearModelIgIsWeightTimesInputDifference) {
  const LinearModel m(3, 2, {0.5, -2.0, 1.0, 1.5, 0.25, -3.0}, {0.1, -0.2});
  const std::vector<float> x{1.0f, -4.0f, 2.0f};
  const std::vector<float> base{0.5f, 1.0f, -1.0f};
  for (int steps : {1, 16, 128}) {
    const IgResult r = integratedGradients(m, x, base, 1, AttributionTarget::kChosenLogit, steps);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(r.attribution[j], m.weight(1, j) * (x[j] - base[j]), 1e-6);
    }
    EXPECT_LT(r.completeness_gap, 1e-5);
  }
}

TEST(IntegratedGradientsTest, CompletenessErrorShrinksWithSteps) {
  const TanhMlp m(6, 16, 4, 3, 2.5);
  const auto decisions = testing::syntheticDecisions(m, 5, 20, 9);
  IgOptions opt;
  opt.steps = {128, 16, 64, 32};
  opt.max_decisions = 60;
  const IgSummary s = integratedGradientsSummary(m, decisions, {}, opt);
  ASSERT_EQ(s.errors.size(), 4u);
  EXPECT_EQ(s.errors[0].steps, 16);
  EXPECT_EQ(s.errors[3].steps, 128);
  EXPECT_GT(s.errors[0].pooled_error, 0.0);
  for (int i = 1; i < 4; ++i) {
    EXPECT_LT(s.errors[i].pooled_error, s.errors[i - 1].pooled_error);
  }
  EXPECT_LT(s.errors[3].pooled_error, 0.01);
  EXPECT_TRUE(std::isnan(s.spearman_vs_saliency));
  EXPECT_EQ(s.decisions, 60);
}

TEST(IntegratedGradientsTest, ZeroBaselineAndMeanBaseline) {
  const LinearModel m(2, 2, {1.0, 2.0, -1.0, 0.5});
  const auto decisions = testing::syntheticDecisions(m, 5, 4, 2);
  IgOptions opt;
  opt.baseline = IgBaseline::kZeros;
  const auto z = integratedGradientsSummary(m, decisions, std::vector<double>{1.0, 2.0}, opt);
  EXPECT_EQ(z.baseline, (std::vector<float>{0.0f, 0.0f}));
  EXPECT_LT(z.errors.back().pooled_error, 1e-5);
  opt.baseline = IgBaseline::kMeanObservation;
  const auto mn = integratedGradientsSummary(m, decisions, {}, opt);
  EXPECT_EQ(mn.baseline, meanObservation(decisions, 2));
  EXPECT_THROW(
      integratedGradients(m, decisions[0].obs, mn.baseline, 0, AttributionTarget::kChosenLogit, 0),
      std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai

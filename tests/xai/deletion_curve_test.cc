#include "xai/deletion_curve.h"

#include <gtest/gtest.h>

#include "tests/xai/test_models.h"
#include "xai/saliency.h"

namespace utm::xai {
namespace {

TEST(DeletionCurveTest, OneFeatureModelDropsAtFirstDeletionInSaliencyOrder) {
  const int d = 8;
  const auto m = testing::oneFeatureModel(d, 3, 5, 3.0);
  // Feature 5 is +-2 (mean 0), the others noise: the policy is confident and the reference
  // action flips to a tie when feature 5 is set to its mean.
  auto decisions = testing::syntheticDecisions(m, 4, 10, 6);
  for (std::size_t i = 0; i < decisions.size(); ++i) {
    decisions[i].obs[5] = (i % 2 == 0) ? 2.0f : -2.0f;
    decisions[i].probs = actionProbabilities(m, decisions[i].obs);
    decisions[i].action = argmax(decisions[i].probs);
  }
  const auto sal = saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit);
  const auto base = meanObservation(decisions, d);
  ASSERT_FLOAT_EQ(base[5], 0.0f);
  const DeletionCurve c = deletionCurve(m, decisions, sal, base);
  ASSERT_EQ(c.fraction.size(), static_cast<std::size_t>(d + 1));
  const double p0 = c.saliency_prob[0];
  EXPECT_GT(p0, 0.99);
  EXPECT_NEAR(c.saliency_prob[1], 1.0 / 3.0, 1e-6);  // logits all 0 after deleting feature 5
  for (int k = 1; k <= d; ++k) EXPECT_NEAR(c.saliency_prob[k], 1.0 / 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(c.saliency_agreement[0], 1.0);
  // Random order: feature 5 is deleted at a uniformly random position, so the curve declines
  // gradually and its area is clearly larger.
  EXPECT_GT(c.random_prob[1], 0.7);
  EXPECT_LT(c.auc_saliency, c.auc_random - 0.2);
  EXPECT_NEAR(c.random_prob[d], 1.0 / 3.0, 1e-6);
}

TEST(DeletionCurveTest, ValidatesInputs) {
  const auto m = testing::oneFeatureModel(3, 2, 0, 1.0);
  const auto decisions = testing::syntheticDecisions(m, 1, 5, 1);
  const auto sal = saliencyMatrix(m, decisions, AttributionTarget::kChosenLogit);
  EXPECT_THROW(deletionCurve(m, decisions, sal, std::vector<float>{0.0f}), std::invalid_argument);
  DeletionOptions bad;
  bad.random_orders = 0;
  EXPECT_THROW(deletionCurve(m, decisions, sal, std::vector<float>(3, 0.0f), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace utm::xai
